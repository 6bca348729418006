"""Contact-state enumeration: from the part polygon and the fixture to every reachable state and its box.

A *candidate* is a set of one or two contacts between a part feature and a fixture feature
(``{v-e}``: a part vertex on a fixture edge; ``{e-v}``: a part edge on a fixture vertex). Its
configurations are parametrised as in :mod:`admsel.geometry`: one-point states by
``(theta, delta)``, two-point states by ``theta`` alone (both contacts' deltas follow from it).

A configuration is *reachable* (docs/spec.md, ``enumeration``) when

1. ``|theta| <= theta_M``;
2. every contact point lies on its feature (``0 <= delta <= length``);
3. every contact point of the part is within the lateral bound: its displacement from its mated
   location (= its body coordinates, the world frame being the mated body frame) along the
   lateral axis lies in ``enumeration.lateral``. The lateral axis is the direction of motion
   (v0's translation) turned +90 degrees;
4. the state is at least ``cut_off`` short of seating: the displacement of its *depth points*
   against the direction of motion is ``>= cut_off``. The depth points are the part vertices of
   its ``{v-e}`` contacts, or, for a state of ``{e-v}`` contacts only, the part's contact points
   (this is reading R4 of ``problems/peg.yaml``, "the contact vertex");
5. every contact is pressed or neutral under the nominal motion: ``n . v0(c) <= 0`` in the body
   frame (n the contact normal on the part, v0(c) the velocity of the contact point). A contact
   that v0 pulls apart is not maintained (the paper's R6: a wall presses only when the part
   tilts toward it); one with ``n . v0(c) = 0`` everywhere is kept and flagged as carrying no
   force;
6. the part does not penetrate the fixture solid except at its contacts: the part polygon,
   shrunk by ``PENETRATION_TOL`` (relative to the part's size), does not intersect the solid
   (shapely). This excludes a pose where another vertex or edge "hits first".

The fixture solid is the region on the right of its edge chain (docs/spec.md): a closed chain is
the boundary of the solid (or of a cavity), an open chain is closed far away by extending its
ends along the lateral axis and joining them behind the chain.

Sampling (what the boxes rest on): one-point states on ``N_THETA`` rows of theta, each row
sampled at ``N_DELTA`` deltas, every change of reachability along a row located by bisection to
``BISECT_STEPS`` halvings; theta ends of a component not at +-theta_M are located by bisection
too. Two-point states on ``N_THETA_2`` thetas with every change bisected; their delta ranges are
the extremes over ``N_ALONG`` thetas of each interval. Each component's box (or, where one box
would be less than ``FILL_MIN`` full, up to ``MAX_SLABS`` theta slabs) is rounded outward to
``enumeration.round`` and then checked against a second, offset sample of ``N_VERIFY`` points
per candidate: a reachable sample outside every box is reported (``outside``). A component is
split where a contact's sliding direction under v0 changes sign (the spec fixes one friction
sign per state); a state without any sliding under v0 is reported (``needs_editing``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import shapely
import yaml

from admsel.geometry import EdgeVertex, VertexEdge, body_pose, rot, rot_t

N_THETA, N_DELTA, N_THETA_2, N_ALONG, N_VERIFY = 81, 81, 1601, 401, 10_000
BISECT_STEPS = 32
FILL_MIN, MAX_SLABS = 0.9, 4
SNAP = 1e-3  # rounding: a bound within SNAP * round of a multiple of round snaps to it
PENETRATION_TOL = 1e-11  # shrink of the part polygon, relative to its diameter (see MIN_WIDTH)
BOUND_TOL = 1e-9  # slack on the lateral, cut-off, delta and pressing tests, relative to the diameter
MIN_EXTENT = 1e-6  # a state whose theta range (rad) or every delta range (relative) is shorter is dropped
MIN_WIDTH = 1e-4  # a delta interval of a row narrower than this (relative to the length) is a tolerance artefact:
# a vertex pinned at an edge's end shows as a sliver ~ PENETRATION_TOL / |theta - theta_aligned| wide, so
# PENETRATION_TOL / MIN_WIDTH (1e-7 rad) must stay below the rounding's snap (SNAP * round degrees)


@dataclass(frozen=True)
class Feature:
    """One candidate contact: a part vertex on a fixture edge, or a part edge on a fixture vertex."""

    kind: str  # "v-e" or "e-v"
    part: tuple[str, ...]  # (vertex,) or (first, second) in polygon order
    fixture: str  # edge or vertex name
    contact: VertexEdge | EdgeVertex
    length: float  # of the edge delta runs along

    def label(self) -> str:
        return f"{self.part[0]}_on_{self.fixture}" if self.kind == "v-e" else \
            f"{''.join(self.part)}_on_{self.fixture}"


@dataclass(frozen=True)
class Problem:
    """Everything the enumerator needs, in plain arrays (world frame = mated body frame)."""

    part: dict[str, tuple[float, float]]
    order: tuple[str, ...]
    fixture_vertices: dict[str, tuple[float, float]]
    fixture_edges: dict[str, tuple[str, str]]
    v0: tuple[float, float, float]
    theta_max: float  # radians
    lateral: tuple[float, float]
    cut_off: float
    round_to: float
    scale: float = field(init=False)

    def __post_init__(self):
        pts = np.array(list(self.part.values()))
        object.__setattr__(self, "scale", float(np.max(np.linalg.norm(pts[:, None] - pts[None], axis=-1))))

    def motion(self) -> np.ndarray:
        """Unit direction of motion (v0's translation), world frame at theta = 0."""
        return np.array(self.v0[:2]) / np.linalg.norm(self.v0[:2])

    def lateral_axis(self) -> np.ndarray:
        """The lateral axis: the direction of motion turned +90 degrees."""
        m = self.motion()
        return np.array([-m[1], m[0]])


# --------------------------------------------------------------------------------------------
# Geometry of the candidates


def orientation(pts: np.ndarray) -> float:
    """+1 for a counter-clockwise polygon, -1 for clockwise (sign of the shoelace area)."""
    return 1.0 if np.sum(pts[:, 0] * np.roll(pts[:, 1], -1) - np.roll(pts[:, 0], -1) * pts[:, 1]) > 0 else -1.0


def features(pb: Problem) -> list[Feature]:
    """Every (part vertex, fixture edge) and (part edge, fixture vertex) pair, in spec order."""
    out = []
    for vn in pb.order:
        for en, (a, b) in pb.fixture_edges.items():
            pa, pbb = np.array(pb.fixture_vertices[a]), np.array(pb.fixture_vertices[b])
            e = (pbb - pa) / np.linalg.norm(pbb - pa)
            out.append(Feature("v-e", (vn,), en, VertexEdge(r=tuple(pb.part[vn]), p0=tuple(pa), e=tuple(e),
                                                            n=(-e[1], e[0]), t=tuple(e)),
                               float(np.linalg.norm(pbb - pa))))
    pts = np.array([pb.part[k] for k in pb.order])
    sgn = orientation(pts)
    used = {v for ab in pb.fixture_edges.values() for v in ab}
    for i, qa in enumerate(pb.order):
        qb = pb.order[(i + 1) % len(pb.order)]
        a, b = np.array(pb.part[qa]), np.array(pb.part[qb])
        re = (b - a) / np.linalg.norm(b - a)
        n = sgn * np.array([-re[1], re[0]])
        for fv in pb.fixture_vertices:
            if fv in used:
                out.append(Feature("e-v", (qa, qb), fv, EdgeVertex(q0=tuple(a), re=tuple(re), n=tuple(n),
                                                                  t=tuple(re), v=tuple(pb.fixture_vertices[fv])),
                                   float(np.linalg.norm(b - a))))
    return out


def contact_body_point(f: Feature, delta: np.ndarray) -> np.ndarray:
    """The part's contact point in the body frame (its mated world location), shape (..., 2)."""
    r, _, _, _ = f.contact.frame(np.zeros_like(delta), delta)
    return r


def contact_world_point(f: Feature, delta: np.ndarray) -> np.ndarray:
    """The contact point in the world frame, shape (..., 2)."""
    _, _, _, c = f.contact.frame(np.zeros_like(delta), delta)
    return c


def normal_body(f: Feature, theta: np.ndarray) -> np.ndarray:
    """Unit contact normal on the part, body frame (eqs. (14), (15))."""
    if f.kind == "v-e":
        return rot_t(theta, np.array(f.contact.n))
    return np.broadcast_to(np.array(f.contact.n), np.shape(theta) + (2,))


def point_velocity(v0: tuple[float, float, float], r: np.ndarray) -> np.ndarray:
    """Body-frame velocity of body point r under the twist v0 = [vx, vy, omega]."""
    vx, vy, w = v0
    return np.stack([vx - w * r[..., 1], vy + w * r[..., 0]], axis=-1)


def pressing(pb: Problem, f: Feature, theta: np.ndarray, delta: np.ndarray) -> np.ndarray:
    """``n . v0(c)`` at the contact (body frame): < 0 the nominal motion presses it, > 0 it separates."""
    r = contact_body_point(f, delta)
    return np.sum(normal_body(f, theta) * point_velocity(pb.v0, r), axis=-1)


def two_point_pose(f1: Feature, f2: Feature, theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Body positions ``p`` (..., 2) for which both contacts touch at ``theta``, and a validity mask.

    Each contact is one linear equation ``a . p = b`` in p: a vertex r on the line through p0
    with normal n: ``n . (p + R r) = n . p0``; a fixture vertex v on the part edge line through
    q0 with body normal n: ``(R n) . p = (R n) . (v - R q0)``. Parallel lines (a singular
    system) are reported invalid.
    """
    rows, rhs = [], []
    for f in (f1, f2):
        c = f.contact
        if f.kind == "v-e":
            n = np.broadcast_to(np.array(c.n), theta.shape + (2,))
            b = np.sum(n * (np.array(c.p0) - rot(theta, np.array(c.r))), axis=-1)
        else:
            n = rot(theta, np.array(c.n))
            b = np.sum(n * (np.array(c.v) - rot(theta, np.array(c.q0))), axis=-1)
        rows.append(n)
        rhs.append(b)
    (a11, a12), (a21, a22) = np.moveaxis(rows[0], -1, 0), np.moveaxis(rows[1], -1, 0)
    det = a11 * a22 - a12 * a21
    ok = np.abs(det) > 1e-9
    d = np.where(ok, det, 1.0)
    p = np.stack([(rhs[0] * a22 - a12 * rhs[1]) / d, (a11 * rhs[1] - rhs[0] * a21) / d], axis=-1)
    return p, ok


def delta_of_pose(f: Feature, theta: np.ndarray, p: np.ndarray) -> np.ndarray:
    """The contact parameter delta of feature f for the body at ``(p, theta)`` (inverse of the pose)."""
    c = f.contact
    if f.kind == "v-e":
        return np.sum((p + rot(theta, np.array(c.r)) - np.array(c.p0)) * np.array(c.e), axis=-1)
    return np.sum((rot_t(theta, np.array(c.v) - p) - np.array(c.q0)) * np.array(c.re), axis=-1)


# --------------------------------------------------------------------------------------------
# The fixture solid and penetration


def edge_chain(fixture_edges: dict[str, tuple[str, str]]) -> tuple[list[str], bool]:
    """The fixture edges as one chain of vertex names ``(vertices, closed)``.

    Raises:
        ValueError: the edges are not one simple chain (the enumerator needs one).
    """
    nxt: dict[str, str] = {}
    prv: dict[str, str] = {}
    for name, (a, b) in fixture_edges.items():
        if a in nxt or b in prv:
            raise ValueError(f"edge {name} branches the fixture's edge chain")
        nxt[a], prv[b] = b, a
    starts = [a for a in nxt if a not in prv]
    if len(starts) > 1:
        raise ValueError("the fixture edges form several chains")
    start = starts[0] if starts else next(iter(nxt))
    chain = [start]
    while chain[-1] in nxt and (nxt[chain[-1]] != start):
        chain.append(nxt[chain[-1]])
        if len(chain) > len(fixture_edges) + 1:
            raise ValueError("the fixture edges do not form a simple chain")
    closed = not starts
    if len(chain) != len(fixture_edges) + (0 if closed else 1):
        raise ValueError("the fixture edges form several chains")
    return chain, closed


def fixture_solid(pb: Problem):
    """The fixture solid (shapely geometry): the region on the right of the walked edge chain."""
    chain, closed = edge_chain(pb.fixture_edges)
    pts = np.array([pb.fixture_vertices[k] for k in chain], float)
    span = float(np.max(np.abs(pts))) + 10.0 * (pb.scale + float(np.ptp(pts)))
    if closed:
        ring = shapely.Polygon(pts)
        if orientation(pts) < 0:  # clockwise: free space outside, the polygon is the solid
            return ring
        return shapely.box(-span, -span, span, span).difference(ring)
    m, lat = pb.motion(), pb.lateral_axis()
    a, b = pts[0], pts[-1]
    s = 1.0 if (b - a) @ lat >= 0 else -1.0  # walking +lat: free space on the -m side, solid toward +m
    far = [b + s * span * lat, b + s * span * lat + s * span * m, a - s * span * lat + s * span * m,
           a - s * span * lat]
    solid = shapely.Polygon(np.vstack([pts, far]))
    if not solid.is_valid:
        raise ValueError("the fixture's edge chain cannot be closed into a solid (it crosses itself)")
    return solid


def shrunk_part(pb: Problem) -> np.ndarray:
    """The part polygon shrunk by PENETRATION_TOL * diameter (mitred), body frame, (n, 2)."""
    poly = shapely.Polygon([pb.part[k] for k in pb.order]).buffer(-PENETRATION_TOL * pb.scale, join_style="mitre")
    return np.array(poly.exterior.coords)[:-1]


def penetrates(shrunk: np.ndarray, solid, theta: np.ndarray, p: np.ndarray) -> np.ndarray:
    """True where the part at ``(p, theta)`` penetrates the solid deeper than the shrink."""
    if theta.size == 0:
        return np.zeros(theta.shape, bool)
    world = rot(theta[..., None], shrunk) + p[..., None, :]
    return shapely.intersects(shapely.polygons(world), solid)


# --------------------------------------------------------------------------------------------
# Reachability


@dataclass
class Context:
    """The problem with its precomputed solid and shrunk part."""

    pb: Problem
    solid: object
    shrunk: np.ndarray


def context(pb: Problem) -> Context:
    """The problem with its fixture solid (prepared for repeated queries) and its shrunk part."""
    solid = fixture_solid(pb)
    shapely.prepare(solid)
    return Context(pb, solid, shrunk_part(pb))


def depth_features(fs: tuple[Feature, ...]) -> tuple[bool, ...]:
    """Which contacts of a state carry the cut-off (reading R4): its v-e contacts, else all."""
    if any(f.kind == "v-e" for f in fs):
        return tuple(f.kind == "v-e" for f in fs)
    return tuple(True for _ in fs)


def admissible(ctx: Context, fs: tuple[Feature, ...], theta: np.ndarray, deltas: list[np.ndarray]) -> np.ndarray:
    """Tests 2-5 of the module docstring (everything but penetration) at given thetas and deltas."""
    pb, tol = ctx.pb, BOUND_TOL * ctx.pb.scale
    m, lat = pb.motion(), pb.lateral_axis()
    ok = np.abs(theta) <= pb.theta_max + 1e-12
    for f, d, carries_cut in zip(fs, deltas, depth_features(fs)):
        ok &= (d >= -tol) & (d <= f.length + tol)
        disp = contact_world_point(f, d) - contact_body_point(f, d)  # from its mated location
        s = disp @ lat
        ok &= (s >= pb.lateral[0] - tol) & (s <= pb.lateral[1] + tol)
        if carries_cut:
            ok &= -(disp @ m) >= pb.cut_off - tol
        ok &= pressing(pb, f, theta, d) <= tol
    return ok


def one_point_reachable(ctx: Context, f: Feature, theta: np.ndarray, delta: np.ndarray) -> np.ndarray:
    """Reachability (all six tests) of a one-point state at arrays ``theta, delta`` (same shape)."""
    theta, delta = np.broadcast_arrays(np.asarray(theta, float), np.asarray(delta, float))
    ok = admissible(ctx, (f,), theta, [delta])
    idx = np.nonzero(ok)
    if idx[0].size:
        th = theta[idx]
        p = body_pose(f.contact, th, delta[idx])
        ok[idx] = ~penetrates(ctx.shrunk, ctx.solid, th, p)
    return ok


def two_point_state(ctx: Context, f1: Feature, f2: Feature, theta: np.ndarray):
    """Reachability of the two-point state at ``theta`` and both deltas: ``(ok, delta1, delta2)``."""
    theta = np.asarray(theta, float)
    p, ok = two_point_pose(f1, f2, theta)
    d1, d2 = delta_of_pose(f1, theta, p), delta_of_pose(f2, theta, p)
    ok &= admissible(ctx, (f1, f2), theta, [d1, d2])
    idx = np.nonzero(ok)
    if idx[0].size:
        ok[idx] = ~penetrates(ctx.shrunk, ctx.solid, theta[idx], p[idx])
    return ok, d1, d2


# --------------------------------------------------------------------------------------------
# Intervals along a line


def bisect_changes(pred, x: np.ndarray, ok: np.ndarray) -> list[tuple[float, float]]:
    """Intervals where ``pred`` holds along the sorted samples x (ok = pred(x)), ends bisected.

    ``pred`` maps an array of x to booleans. Every change of ok between neighbours is located by
    BISECT_STEPS halvings (all at once); the reachable side's end is kept.
    """
    ch = np.nonzero(ok[1:] != ok[:-1])[0]
    lo, hi = x[ch].copy(), x[ch + 1].copy()
    inside_lo = ok[ch].copy()
    for _ in range(BISECT_STEPS if ch.size else 0):
        mid = 0.5 * (lo + hi)
        pm = pred(mid)
        move_lo = pm == inside_lo
        lo = np.where(move_lo, mid, lo)
        hi = np.where(move_lo, hi, mid)
    ends = np.where(inside_lo, lo, hi)  # the last reachable point on each change
    out, start = [], (x[0] if ok[0] else None)
    for k, e in zip(inside_lo, ends):
        if not k:  # entering
            start = e
        else:
            out.append((float(start), float(e)))
            start = None
    if start is not None:
        out.append((float(start), float(x[-1])))
    return out


# --------------------------------------------------------------------------------------------
# Boxes


@dataclass(frozen=True)
class Box:
    """A reachable component's box: theta (rad) and one delta interval per contact."""

    theta: tuple[float, float]
    deltas: tuple[tuple[float, float], ...]
    fill: float = 1.0


def one_point_rows(ctx: Context, f: Feature, thetas: np.ndarray, ds: np.ndarray | None = None
                   ) -> list[list[tuple[float, float]]]:
    """For each theta, the reachable delta intervals (ends bisected), without MIN_WIDTH slivers.

    All rows' changes of reachability are bisected together. Tolerances let a contact pinned
    at a feature's end (a vertex on a vertex) show as a sliver of width ~ PENETRATION_TOL /
    sin(theta); such slivers belong to the neighbouring state and are dropped.
    """
    if ds is None:
        ds = np.linspace(0.0, f.length, N_DELTA)
    nt, nd = thetas.size, ds.size
    grid = one_point_reachable(ctx, f, np.repeat(thetas, nd), np.tile(ds, nt)).reshape(nt, nd)
    r, c = np.nonzero(grid[:, 1:] != grid[:, :-1])
    th = thetas[r]
    lo, hi, inside_lo = ds[c].copy(), ds[c + 1].copy(), grid[r, c]
    for _ in range(BISECT_STEPS if r.size else 0):
        mid = 0.5 * (lo + hi)
        move_lo = one_point_reachable(ctx, f, th, mid) == inside_lo
        lo, hi = np.where(move_lo, mid, lo), np.where(move_lo, hi, mid)
    ends = np.where(inside_lo, lo, hi)
    rows: list[list[tuple[float, float]]] = []
    k = 0
    for i in range(nt):
        start = ds[0] if grid[i, 0] else None
        row = []
        while k < r.size and r[k] == i:
            if not inside_lo[k]:
                start = ends[k]
            else:
                row.append((float(start), float(ends[k])))
                start = None
            k += 1
        if start is not None:
            row.append((float(start), float(ds[-1])))
        rows.append([(a, b) for a, b in row if b - a >= MIN_WIDTH * f.length])
    return rows


def components(rows: list[list[tuple[float, float]]]) -> list[list[tuple[int, float, float]]]:
    """Connected components of the row intervals: intervals of neighbouring rows that overlap join."""
    items = [(i, lo, hi) for i, row in enumerate(rows) for lo, hi in row]
    parent = list(range(len(items)))

    def find(k):
        while parent[k] != k:
            parent[k] = parent[parent[k]]
            k = parent[k]
        return k

    for a, (ia, la, ha) in enumerate(items):
        for b, (ib, lb, hb) in enumerate(items):
            if ib == ia + 1 and la <= hb and lb <= ha:
                parent[find(a)] = find(b)
    groups: dict[int, list] = {}
    for k, it in enumerate(items):
        groups.setdefault(find(k), []).append(it)
    return sorted(groups.values(), key=lambda g: (g[0][0], g[0][1]))


def theta_end(ctx: Context, f: Feature, inside: float, outside: float, dlo: float, dhi: float):
    """Bisect the theta end of a one-point component between a reachable and an unreachable row.

    Returns ``(theta, intervals)``: the last theta whose row (deltas in [dlo, dhi]) has an
    interval that is not a MIN_WIDTH sliver, and those intervals. (A bare reachable sample is not
    enough: a contact pinned at the feature's end is reachable far beyond the state.)
    """
    ds = np.linspace(dlo, dhi, N_DELTA)
    best = one_point_rows(ctx, f, np.array([inside]), ds)[0]
    for _ in range(BISECT_STEPS):
        mid = 0.5 * (inside + outside)
        row = one_point_rows(ctx, f, np.array([mid]), ds)[0]
        if row:
            inside, best = mid, row
        else:
            outside = mid
    return inside, best


def slab_boxes(rows: list[tuple[float, list[tuple[float, float]]]]) -> list[Box]:
    """One box, or up to MAX_SLABS theta slabs where one box would be less than FILL_MIN full.

    ``rows`` are (theta, intervals) sorted by theta; slab boundaries are rows (shared by both).
    The fewest equal slabs that are each FILL_MIN full; if no split achieves that, the fewest
    whose total area is within 5% of the smallest.
    """
    def box(rs):
        th = [r[0] for r in rs]
        lo = min(a for _, iv in rs for a, _ in iv)
        hi = max(b for _, iv in rs for _, b in iv)
        widths = np.array([sum(b - a for a, b in iv) for _, iv in rs])
        area = np.trapezoid(widths, th) if len(th) > 1 else 0.0
        full = (th[-1] - th[0]) * (hi - lo)
        return Box((th[0], th[-1]), ((lo, hi),), float(area / full) if full > 0 else 1.0)

    splits = [[box(rows)]]
    for k in range(2, MAX_SLABS + 1):
        if len(rows) < 2 * k:
            break
        cuts = np.linspace(0, len(rows) - 1, k + 1).round().astype(int)
        splits.append([box(rows[cuts[j]:cuts[j + 1] + 1]) for j in range(k)])
    areas = [sum((b.theta[1] - b.theta[0]) * (b.deltas[0][1] - b.deltas[0][0]) for b in bs) for bs in splits]
    for bs in splits:  # the fewest slabs that are each FILL_MIN full
        if min(b.fill for b in bs) >= FILL_MIN:
            return bs
    best = min(areas)  # else the fewest slabs within 5% of the smallest total area
    return next(bs for bs, a in zip(splits, areas) if a <= 1.05 * best)


def sign_changes(fun, x: np.ndarray, tol: float) -> list[float]:
    """Where ``fun`` (array -> array) changes sign between the sorted samples x, bisected.

    Samples with ``|fun| <= tol`` count as no sign; a change is between the two nearest samples
    of opposite signs.
    """
    val = fun(x)
    idx = np.nonzero(np.abs(val) > tol)[0]
    out = []
    for i, j in zip(idx[:-1], idx[1:]):
        if np.sign(val[i]) != np.sign(val[j]):
            lo, hi = float(x[i]), float(x[j])
            for _ in range(BISECT_STEPS):
                mid = 0.5 * (lo + hi)
                lo, hi = (mid, hi) if np.sign(fun(np.array([mid]))[0]) == np.sign(val[i]) else (lo, mid)
            out.append(0.5 * (lo + hi))
    return out


def split_rows_at_slide_changes(ctx: Context, f: Feature, rs: list, dlo: float, dhi: float) -> list[list]:
    """Split a component's rows where the contact's sliding direction under v0 changes sign.

    The spec fixes one friction sign per state, so such a component becomes one state per side.
    The sliding direction is evaluated along the middle of each row's delta range.
    """
    th = np.array([t for t, _ in rs])
    mid = np.array([0.5 * (iv[0][0] + iv[-1][1]) for _, iv in rs])
    if th.size < 2:
        return [rs]

    def fun(t):
        return slide_direction(ctx, f, t, np.interp(t, th, mid))

    cuts = sign_changes(fun, th, BOUND_TOL * ctx.pb.scale)
    parts, rest = [], rs
    ds = np.linspace(dlo, dhi, N_DELTA)
    for c in cuts:
        row = one_point_rows(ctx, f, np.array([c]), ds)[0]
        left = [r for r in rest if r[0] < c] + ([(c, row)] if row else [])
        rest = ([(c, row)] if row else []) + [r for r in rest if r[0] > c]
        parts.append(left)
    parts.append(rest)
    return [p for p in parts if len(p) >= 2]


def one_point_boxes(ctx: Context, f: Feature) -> list[Box]:
    """The boxes of every reachable component of a one-point candidate (split where sliding turns)."""
    tm = ctx.pb.theta_max
    thetas = np.linspace(-tm, tm, N_THETA)
    ds = np.tile(np.linspace(0, f.length, N_DELTA), N_THETA)
    if not admissible(ctx, (f,), np.repeat(thetas, N_DELTA), [ds]).any():
        return []  # the cheap tests already exclude every sample: no penetration tests needed
    rows = one_point_rows(ctx, f, thetas)
    out = []
    for comp in components(rows):
        by_row: dict[int, list] = {}
        for i, lo, hi in comp:
            by_row.setdefault(i, []).append((lo, hi))
        idx = sorted(by_row)
        rs = [(float(thetas[i]), by_row[i]) for i in idx]
        dlo = min(lo for _, lo, _ in comp) - 2 * f.length / N_DELTA
        dhi = max(hi for _, _, hi in comp) + 2 * f.length / N_DELTA
        dlo, dhi = max(dlo, 0.0), min(dhi, f.length)
        if idx[0] > 0:
            th, iv = theta_end(ctx, f, thetas[idx[0]], thetas[idx[0] - 1], dlo, dhi)
            if iv:
                rs.insert(0, (th, iv))
        if idx[-1] < N_THETA - 1:
            th, iv = theta_end(ctx, f, thetas[idx[-1]], thetas[idx[-1] + 1], dlo, dhi)
            if iv:
                rs.append((th, iv))
        for part in split_rows_at_slide_changes(ctx, f, rs, dlo, dhi):
            out += slab_boxes(part)
    return out


def two_point_boxes(ctx: Context, f1: Feature, f2: Feature) -> list[Box]:
    """The boxes of every reachable theta interval of a two-point candidate.

    Intervals are split at theta = 0 (a two-point box may not contain it) and where a contact's
    sliding direction under v0 changes sign.
    """
    tm = ctx.pb.theta_max
    thetas = np.linspace(-tm, tm, N_THETA_2)
    ok, _, _ = two_point_state(ctx, f1, f2, thetas)
    if not ok.any():
        return []
    out = []
    tol = BOUND_TOL * ctx.pb.scale
    for a, b in bisect_changes(lambda th: two_point_state(ctx, f1, f2, th)[0], thetas, ok):
        cuts = [0.0] if a < 0.0 < b else []
        th = np.linspace(a, b, N_ALONG)
        for k, f in enumerate((f1, f2)):
            def fun(t, k=k, f=f):
                return slide_direction(ctx, f, t, two_point_state(ctx, f1, f2, t)[1 + k])

            cuts += [c for c in sign_changes(fun, th, tol) if a < c < b]
        ends = [a] + sorted(cuts) + [b]
        for lo, hi in zip(ends[:-1], ends[1:]):
            if hi - lo <= MIN_EXTENT:
                continue
            th = np.linspace(lo, hi, N_ALONG)
            okk, d1, d2 = two_point_state(ctx, f1, f2, th)
            if not okk.any():
                continue
            out.append(Box((lo, hi), ((float(d1[okk].min()), float(d1[okk].max())),
                                      (float(d2[okk].min()), float(d2[okk].max())))))
    return out


def round_out(lo: float, hi: float, step: float, lo_min: float, hi_max: float) -> tuple[float, float]:
    """``[lo, hi]`` rounded outward to multiples of step, clipped to ``[lo_min, hi_max]``.

    A value within SNAP * step of a multiple snaps to it first: the tolerances of the tests
    (BOUND_TOL, PENETRATION_TOL) move a bound by far less, and a bound such as theta = 0 or a
    cut-off must not be rounded a whole step out because of them.
    """
    def snap(x):
        k = round(x / step)
        return k * step if abs(x - k * step) <= SNAP * step else x

    lo2 = math.floor(snap(lo) / step + 1e-12) * step
    hi2 = math.ceil(snap(hi) / step - 1e-12) * step
    lo2, hi2 = max(lo2, lo_min), min(hi2, hi_max)
    return round(lo2, 12), round(hi2, 12)


def rounded(pb: Problem, fs: tuple[Feature, ...], box: Box) -> Box:
    """A box rounded outward: theta to ``round`` degrees, deltas to ``round`` lengths, within their ranges.

    A two-point theta box stays on its side of 0.
    """
    tmd = math.degrees(pb.theta_max)
    lo, hi = round_out(math.degrees(box.theta[0]), math.degrees(box.theta[1]), pb.round_to, -tmd, tmd)
    if len(fs) == 2:
        lo, hi = (max(lo, 0.0), hi) if box.theta[0] >= 0 else (lo, min(hi, 0.0))
    deltas = tuple(round_out(a, b, pb.round_to, 0.0, f.length) for f, (a, b) in zip(fs, box.deltas))
    return Box((math.radians(lo), math.radians(hi)), deltas, box.fill)


def degenerate(box: Box, fs: tuple[Feature, ...]) -> bool:
    """A state of negligible extent, or with a contact pinned at an end of its feature (vertex on vertex)."""
    if box.theta[1] - box.theta[0] <= MIN_EXTENT and len(fs) == 1:
        return True
    for f, (a, b) in zip(fs, box.deltas):
        if b - a <= MIN_EXTENT * f.length and len(fs) == 1:
            return True
        if b <= MIN_EXTENT * f.length or a >= f.length * (1 - MIN_EXTENT):
            return True
    return False


# --------------------------------------------------------------------------------------------
# States


@dataclass(frozen=True)
class State:
    """An enumerated state: its contacts, rounded box, the raw box it rounds, and its flags."""

    features: tuple[Feature, ...]
    box: Box
    raw: Box
    flags: tuple[str, ...]
    slide: tuple[float, float]
    contact_slides: tuple[tuple[float, float] | None, ...]

    def type(self) -> str:
        return ",".join(f.kind for f in self.features)


def state_samples(ctx: Context, fs: tuple[Feature, ...], box: Box, n: int = 21):
    """Reachable sample poses of a raw box: ``(theta, [deltas per contact])``."""
    if len(fs) == 1:
        th, d = np.meshgrid(np.linspace(*box.theta, n), np.linspace(*box.deltas[0], n))
        th, d = th.ravel(), d.ravel()
        ok = one_point_reachable(ctx, fs[0], th, d)
        return th[ok], [d[ok]]
    th = np.linspace(*box.theta, n * n)
    ok, d1, d2 = two_point_state(ctx, fs[0], fs[1], th)
    return th[ok], [d1[ok], d2[ok]]


def slide_direction(ctx: Context, f: Feature, theta: np.ndarray, delta: np.ndarray) -> np.ndarray:
    """Tangential part of the contact point's world velocity under v0 (the part's sliding direction)."""
    r = contact_body_point(f, delta)
    v = rot(theta, point_velocity(ctx.pb.v0, r))
    tan = np.array(f.contact.e) if f.kind == "v-e" else rot(theta, np.array(f.contact.re))
    return np.sum(v * tan, axis=-1)


def describe(ctx: Context, fs: tuple[Feature, ...], raw: Box) -> tuple[list[str], tuple, tuple]:
    """Flags, state slide and per-contact slides of a state from its reachable samples."""
    th, ds = state_samples(ctx, fs, raw)
    tol = BOUND_TOL * ctx.pb.scale
    flags = []
    m = ctx.pb.motion()
    slide = (round(float(m[0]), 12) + 0.0, round(float(m[1]), 12) + 0.0)
    cslides: list = []
    for f, d in zip(fs, ds):
        pr = pressing(ctx.pb, f, th, d)
        if th.size and np.all(np.abs(pr) <= tol):
            flags.append(f"{f.label()}: v0 is parallel to the contact, so it carries no force (wn . v0 = 0)")
        elif th.size and np.any(np.abs(pr) <= tol):
            flags.append(f"{f.label()}: pressed except where wn . v0 = 0 (an edge of the box)")
        st = slide_direction(ctx, f, th, d)
        tan_s = (np.array(f.contact.e) if f.kind == "v-e"
                 else rot(0.5 * (raw.theta[0] + raw.theta[1]), np.array(f.contact.re))) @ m
        if th.size and np.all(np.abs(st) <= tol):
            flags.append(f"{f.label()}: v0 has no sliding component along the contact")
            cslides.append(None)
        elif th.size and (np.any(st > tol) and np.any(st < -tol)):
            flags.append(f"{f.label()}: the sliding direction under v0 changes within the box")
            cslides.append(None)
        elif th.size and (abs(tan_s) <= 1e-6 or np.sign(np.median(st)) != np.sign(tan_s)):
            # v0's direction of motion is (nearly) across the contact, or slides it the other way:
            # the contact gets its own slide, along its tangent in the sense v0 moves it
            tan = np.array(f.contact.e) if f.kind == "v-e" else rot(0.5 * (raw.theta[0] + raw.theta[1]),
                                                                      np.array(f.contact.re))
            cslides.append(tuple(round(float(x), 9) + 0.0 for x in np.sign(np.median(st)) * tan))
        else:
            cslides.append(None)
    return flags, slide, tuple(cslides)


NEEDS_EDITING = ("has no sliding component", "changes within the box")


def needs_editing(s: "State") -> list[str]:
    """The flags of a state that the schema cannot express: no fixed friction sign under v0."""
    return [f for f in s.flags if any(k in f for k in NEEDS_EDITING)]


def one_point_candidates(ctx: Context) -> list[tuple[Feature, list[Box]]]:
    """Every feature with a reachable one-point set, and its raw boxes."""
    out = []
    for f in features(ctx.pb):
        boxes = [b for b in one_point_boxes(ctx, f) if not degenerate(b, (f,))]
        if boxes:
            out.append((f, boxes))
    return out


def canonical_pair(f1: Feature, f2: Feature) -> tuple[Feature, Feature]:
    """The two contacts in schema order: e-v before v-e (``e-v,v-e``)."""
    return (f1, f2) if (f1.kind, f2.kind) != ("v-e", "e-v") else (f2, f1)


def enumerate_states(pb: Problem) -> tuple[list[State], dict]:
    """Every reachable one- and two-point state, with rounded boxes, flags and a verification summary."""
    ctx = context(pb)
    singles = one_point_candidates(ctx)
    cands: list[tuple[tuple[Feature, ...], list[Box]]] = [((f,), b) for f, b in singles]
    feats = [f for f, _ in singles]
    for i in range(len(feats)):
        for j in range(i + 1, len(feats)):
            fs = canonical_pair(feats[i], feats[j])
            if set(fs[0].part) & set(fs[1].part) and fs[0].kind == fs[1].kind == "v-e":
                continue  # one vertex on two edges: a corner, not a two-point state
            boxes = [b for b in two_point_boxes(ctx, *fs) if not degenerate(b, fs)]
            if boxes:
                cands.append((fs, boxes))
    states = []
    for fs, boxes in cands:
        for raw in boxes:
            flags, slide, cslides = describe(ctx, fs, raw)
            if len(boxes) > 1 and len(fs) == 1:
                flags.append(f"one of {len(boxes)} boxes of this contact (theta slabs or components)")
            states.append(State(fs, rounded(pb, fs, raw), raw, tuple(flags), slide, cslides))
    outside, n = verify_boxes(ctx, states, cands)
    return states, {"candidates": len(features(pb)), "one_point_features": len(singles),
                    "verify_samples": n, "outside": outside,
                    "needs_editing": [k for k, s in enumerate(states) if needs_editing(s)]}


def verify_boxes(ctx: Context, states: list[State], cands) -> tuple[int, int]:
    """Reachable samples (an offset grid, independent of the enumeration's) outside every rounded box.

    Returns ``(outside, samples)`` over all candidates that produced states.
    """
    tm = ctx.pb.theta_max
    outside = total = 0
    k = int(math.sqrt(N_VERIFY))
    for fs, _ in cands:
        mine = [s.box for s in states if s.features == fs]
        if len(fs) == 1:
            f = fs[0]
            th = (np.arange(k) + 0.5) / k * 2 * tm - tm
            ds = (np.arange(k) + 0.37) / k * f.length
            th, ds = (a.ravel() for a in np.meshgrid(th, ds))
            ok = one_point_reachable(ctx, f, th, ds)
            inside = np.zeros_like(ok)
            for b in mine:
                inside |= (th >= b.theta[0] - 1e-12) & (th <= b.theta[1] + 1e-12) & \
                    (ds >= b.deltas[0][0] - 1e-12) & (ds <= b.deltas[0][1] + 1e-12)
        else:
            th = (np.arange(k * k) + 0.5) / (k * k) * 2 * tm - tm
            ok, d1, d2 = two_point_state(ctx, fs[0], fs[1], th)
            inside = np.zeros_like(ok)
            for b in mine:
                inside |= (th >= b.theta[0] - 1e-12) & (th <= b.theta[1] + 1e-12) & \
                    (d1 >= b.deltas[0][0] - 1e-12) & (d1 <= b.deltas[0][1] + 1e-12) & \
                    (d2 >= b.deltas[1][0] - 1e-12) & (d2 <= b.deltas[1][1] + 1e-12)
        total += int(ok.sum())
        outside += int((ok & ~inside).sum())
    return outside, total


# --------------------------------------------------------------------------------------------
# Output in the spec schema


def _theta_entry(deg: float, tmd: float):
    """A theta bound as the spec writes it: 'theta_max' / '-theta_max' at +-theta_M, else degrees."""
    if abs(deg - tmd) < 1e-9:
        return "theta_max"
    if abs(deg + tmd) < 1e-9:
        return "-theta_max"
    return round(deg, 10) + 0.0


def state_name(fs: tuple[Feature, ...], taken: set[str]) -> str:
    """``B4_on_left_chamfer``, ``B3B4_on_LC+B1_on_right_wall``; a suffix ``_2``, ... if taken."""
    base = "+".join(f.label() for f in fs)
    name, k = base, 2
    while name in taken:
        name, k = f"{base}_{k}", k + 1
    taken.add(name)
    return name


def state_entries(pb: Problem, states: list[State]) -> list[dict]:
    """The states as ``contact_states`` entries (docs/spec.md), in enumeration order."""
    tmd = math.degrees(pb.theta_max)
    taken: set[str] = set()
    out = []
    for s in states:
        contacts = []
        for f, (a, b), cs in zip(s.features, s.box.deltas, s.contact_slides):
            c = ({"part_vertex": f.part[0], "fixture_edge": f.fixture} if f.kind == "v-e"
                 else {"part_edge": list(f.part), "fixture_vertex": f.fixture})
            c["delta"] = [a + 0.0, b + 0.0]
            if cs is not None:
                c["slide"] = list(cs)
            contacts.append(c)
        lo, hi = (math.degrees(t) for t in s.box.theta)
        e = {"name": state_name(s.features, taken), "type": s.type(), "contacts": contacts,
             "theta_deg": [_theta_entry(lo, tmd), _theta_entry(hi, tmd)], "slide": list(s.slide)}
        if len(s.features) == 2:
            e["rotation"] = "cw" if s.box.theta[0] >= 0 else "ccw"  # error-reducing: |theta| decreases
        e["note"] = "; ".join((raw_box_text(s),) + s.flags)
        out.append(e)
    return out


def raw_box_text(s: State) -> str:
    """The unrounded box a state's rounded box comes from, for its note."""
    def fmt(x: float) -> str:
        return f"{round(x, 5) + 0.0:.5f}"  # no "-0.00000"

    th = ", ".join(fmt(math.degrees(t)) for t in s.raw.theta)
    ds = "; ".join(f"[{fmt(a)}, {fmt(b)}]" for a, b in s.raw.deltas)
    return f"enumerated box: theta [{th}] deg, delta {ds}"


def states_document(doc: dict, entries: list[dict]) -> dict:
    """The spec document ``doc`` with its ``contact_states`` replaced by the enumerated entries."""
    out = {k: v for k, v in doc.items() if k != "contact_states"}
    out["contact_states"] = entries
    return out


def dump_document(doc: dict, header: str) -> str:
    """YAML text of a spec document: a comment header, then the document in the spec's key order."""
    comment = "".join(f"# {line}\n" if line else "#\n" for line in header.splitlines())
    return comment + yaml.safe_dump(doc, sort_keys=False, default_flow_style=None, width=110, allow_unicode=True)


# --------------------------------------------------------------------------------------------
# The explicit stage of ``contact_states: auto``


def enumeration_problem(pverts, order, fverts, fedges, v0, theta_max_deg: float, enum) -> Problem:
    """The :class:`Problem` of a geometry and its ``enumeration`` block (:class:`admsel.spec.Enumeration`)."""
    return Problem(part=dict(pverts), order=tuple(order), fixture_vertices=dict(fverts),
                   fixture_edges=dict(fedges), v0=tuple(v0), theta_max=math.radians(theta_max_deg),
                   lateral=enum.lateral, cut_off=enum.cut_off, round_to=enum.round)


def problem_of(spec, theta_max_deg: float | None = None, enum=None) -> Problem:
    """The enumeration :class:`Problem` of a spec (its geometry, theta_M and ``enumeration`` block)."""
    tmd = math.degrees(spec.theta_max) if theta_max_deg is None else theta_max_deg
    return enumeration_problem(spec.part_vertices, spec.part_order, spec.fixture_vertices, spec.fixture_edges,
                               spec.v0, tmd, enum or spec.enumeration)


def auto_entries(spec, theta_max_deg: float | None = None) -> list[dict]:
    """The enumerator's states of a spec as ``contact_states`` entries (what ``contact_states: auto`` means).

    Raises:
        SpecError: no ``enumeration`` block; a fixture that is not one chain of edges; a state
            without a fixed friction sign; no state at all.
    """
    from admsel.spec import SpecError

    if spec.enumeration is None:
        raise SpecError(spec.file, "enumeration", "is missing", "lateral and cut_off, which contact_states: auto "
                        "needs")
    pb = problem_of(spec, theta_max_deg)
    try:
        states, info = enumerate_states(pb)
    except ValueError as err:
        raise SpecError(spec.file, "fixture.edges", str(err),
                        "one chain of edges, walked with the free space on the left") from None
    entries = state_entries(pb, states)
    for k in info["needs_editing"]:
        raise SpecError(spec.file, "contact_states (auto)", f"state {entries[k]['name']}, contact "
                        f"{needs_editing(states[k])[0]}", "a state with a fixed friction sign; write the states with "
                        "admsel enumerate and give this one its slide by hand")
    if not entries:
        raise SpecError(spec.file, "contact_states (auto)", "the enumerator found no reachable state",
                        "a fixture the part can touch within enumeration.lateral and short of enumeration.cut_off")
    return entries


def expand(spec):
    """The explicit stage of ``contact_states: auto``: the spec with its enumerated states.

    A spec with hand-written states (or already expanded) is returned unchanged. Parsing a spec
    (:func:`admsel.spec.parse_spec`) never runs the enumerator; this does.
    """
    from admsel.spec import with_states

    if not spec.auto_states or spec.states:
        return spec
    return with_states(spec, auto_entries(spec), "contact_states (auto)")



@dataclass(frozen=True)
class Enumeration:
    """What ``admsel enumerate`` finds: the states, the verification summary and the spec document to write."""

    spec_name: str
    spec_file: str
    states: tuple
    entries: tuple
    info: dict
    text: str
    time_s: float

    @property
    def outside(self) -> int:
        """Reachable verification samples outside every box (0: the boxes hold every sample)."""
        return int(self.info["outside"])

    @property
    def to_edit(self) -> list[str]:
        """States without a fixed friction sign under v0 (give each a slide by hand)."""
        return [self.entries[k]["name"] for k in self.info["needs_editing"]]

    def write(self, path) -> None:
        """Write the spec document with the enumerated states (YAML, atomically)."""
        from admsel.report import write_atomic

        write_atomic(path, self.text)


def enumeration_of(spec, document: dict | None) -> Enumeration:
    """Enumerate a spec's states and build the spec document with them (``admsel enumerate``).

    Raises:
        SpecError: a generator spec, no ``enumeration`` block, a fixture that is not one chain.
    """
    import time

    from admsel import __version__
    from admsel.spec import SpecError

    if isinstance(document, dict) and "generator" in document:
        raise SpecError(spec.file, "generator", "is given", "a spec with fixture and part, not a generator")
    if spec.enumeration is None:
        raise SpecError(spec.file, "enumeration", "is missing",
                        "lateral and cut_off (docs/spec.md), which the enumerator needs")
    pb = problem_of(spec)
    t0 = time.perf_counter()
    try:
        states, info = enumerate_states(pb)
    except ValueError as err:
        raise SpecError(spec.file, "fixture.edges", str(err), "one chain of edges") from None
    elapsed = time.perf_counter() - t0
    entries = state_entries(pb, states)
    header = (f"Contact states of {spec.file} (sha256 {spec.sha256[:16]}), written by admsel enumerate "
              f"{__version__}.\n{len(states)} states from {info['candidates']} candidate contacts; boxes "
              f"rounded outward to {spec.enumeration.round}.\nVerification: {info['verify_samples']} reachable "
              f"samples on an independent grid, {info['outside']} outside every box.\n"
              "Each note gives the unrounded box and the state's flags; docs/spec.md describes the enumeration.")
    edit = [entries[k]["name"] for k in info["needs_editing"]]
    if edit:
        header += ("\nTO EDIT: no fixed friction sign under v0 (give each a slide by hand): " + ", ".join(edit))
    text = dump_document(states_document(document or {}, entries), header)
    return Enumeration(spec.name, spec.file, tuple(states), tuple(entries), info, text, elapsed)
