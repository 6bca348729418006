"""The tilt tube of the insertion guarantee (``--funnel tube``): a tilt bound that may widen with depth.

The certified set is every pose of the enumerated states with ``|theta| <= Theta(h)``, ``h`` the
height of the body origin against the direction of insertion and ``Theta`` piecewise linear in
``h`` through a few knots, nonincreasing in ``h`` (so nondecreasing in depth), constant above the
first knot and below the last, at least the largest initial tilt and at most the enumeration's
Theta (:class:`Tube`). Inside the tube the rows ask for one consistent motion, no stick, no jam
and the descent rate; only on the tube's boundary ``|theta| = Theta(h)`` do they ask that the tilt
does not outgrow the tube: ``sign(theta) omega + s h' < 0`` with ``s = -dTheta/dh`` the tube's slope
per unit of descent (the rate row). The V-measure of :class:`admsel.insertion.Measure` is the
special case of one fixed slope imposed at every pose.

Each one-point state's box is cut into sub-boxes (:func:`classify_boxes`), each classified with
sound bounds of ``|theta|`` and of ``h`` (Bernstein coefficients of the origin height, which is
affine in delta and in (cos, sin) theta): ``out`` (no pose of the box is in the tube: no rows),
``in`` (every pose strictly inside: no rate row) or ``edge`` (the rate row, with the smallest slope
of the tube over the box's heights). Edge boxes are bisected until they are small, so the rate row
is imposed on a thin band around the boundary only. The argument (docs/insertion.md, "The tube"):
``g = |theta| - Theta(h)`` is nonincreasing along every motion near the boundary, so it never
turns positive.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from admsel import bernstein as bz
from admsel.geometry import Contact, two_point_pose
from admsel.initial import height
from admsel.spec import Spec, StateSpec
from admsel.tolerances import corner_specs

EDGE_THETA_DEG = 0.25  # edge boxes are bisected until their theta width is at most this (degrees) ...
PENETRATION_TOL = 1e-9  # a cross product (length^2, over length_scale^2) above this is strictly inside
EDGE_DEPTH = 8  # ... or they have been bisected this many times


@dataclass(frozen=True)
class Tube:
    """``Theta(h)``: the tube's tilt bound (radians) against the origin height ``h``.

    Attributes:
        heights: knot heights, strictly decreasing (``h_0`` the highest).
        tilts: the bound at each knot, nondecreasing (radians): ``Theta`` is linear between knots,
            ``tilts[0]`` above ``heights[0]`` and ``tilts[-1]`` below ``heights[-1]``.
        tilt_max: the enumeration's Theta (the cap), radians.
        h_min: the lowest origin height over the certified states (padded).
        h0_max: the highest start height (padded).
        descent: the certified descent rate ``c`` (a fraction of ``|v0|``).
        v0_norm: ``|v0|`` (its translation).
    """

    heights: tuple[float, ...]
    tilts: tuple[float, ...]
    tilt_max: float
    h_min: float
    h0_max: float
    descent: float
    v0_norm: float

    def __post_init__(self):
        h, t = np.asarray(self.heights, float), np.asarray(self.tilts, float)
        if h.size != t.size or h.size < 1 or np.any(np.diff(h) >= 0) or np.any(np.diff(t) < 0):
            raise ValueError("a tube needs decreasing knot heights and nondecreasing tilts, as many of each")
        if t[-1] > self.tilt_max + 1e-12:
            raise ValueError("a tube's tilts must stay within the enumeration's Theta")

    def bound(self, h):
        """``Theta(h)`` (radians), numpy-vectorised."""
        return np.interp(np.asarray(h, float), self.heights[::-1], self.tilts[::-1])

    def slopes(self) -> np.ndarray:
        """The slope of each segment per unit of descent, ``-dTheta/dh >= 0``."""
        h, t = np.asarray(self.heights), np.asarray(self.tilts)
        return (t[1:] - t[:-1]) / (h[:-1] - h[1:])

    def slope_min(self, h_lo: float, h_hi: float) -> float:
        """The smallest slope of ``Theta`` over heights ``[h_lo, h_hi]`` (0 where it reaches a flat end)."""
        h = self.heights
        if h_hi > h[0] or h_lo < h[-1] or len(h) == 1:
            return 0.0
        s = self.slopes()
        hit = [s[j] for j in range(len(s)) if h[j + 1] <= h_hi and h_lo <= h[j]]
        return float(min(hit)) if hit else 0.0

    def slope_below(self, h):
        """The slope of ``Theta`` just below each height ``h`` (the one a descending part meets), numpy."""
        h = np.asarray(h, float)
        hs, s = np.asarray(self.heights), self.slopes()
        out = np.zeros(h.shape)
        for j in range(len(s)):
            out = np.where((h > hs[j + 1]) & (h <= hs[j]), s[j], out)
        return out

    def classify(self, abs_lo: float, abs_hi: float, h_lo: float, h_hi: float) -> tuple[bool, float | None]:
        """``(in_set, slope)`` of a sub-box with ``|theta|`` in [abs_lo, abs_hi] and ``h`` in [h_lo, h_hi].

        ``(False, None)``: every pose lies outside the tube; ``(True, None)``: every pose lies strictly
        inside (no rate row); ``(True, s)``: the box may meet the boundary: the rate row with slope s.
        ``Theta`` is nonincreasing in h, so over the box it lies in ``[Theta(h_hi), Theta(h_lo)]``.
        """
        if abs_lo > float(self.bound(h_lo)):
            return False, None
        if abs_hi < float(self.bound(h_hi)):
            return True, None
        return True, self.slope_min(h_lo, h_hi)

    def as_dict(self) -> dict:
        """The report's ``certified_set.tube``."""
        return {"Theta": "piecewise linear in h through the knots, constant beyond them",
                "h": "height of the body origin against the direction of insertion",
                "knots": [{"depth": float(self.heights[0] - h), "h": float(h), "theta_deg": math.degrees(t)}
                          for h, t in zip(self.heights, self.tilts)],
                "slopes_deg_per_length": [math.degrees(s) for s in self.slopes()],
                "tilt_max_deg": math.degrees(self.tilt_max), "h_min": self.h_min, "h0_max": self.h0_max,
                "descent_min": self.descent, "descent_min_speed": self.descent * self.v0_norm,
                "time_bound": (self.h0_max - self.h_min) / (self.descent * self.v0_norm)}


def origin_height_bounds(spec: Spec, con: Contact, tb: tuple[float, float], db: tuple[float, float]):
    """Sound ``(min, max)`` of the origin height over a one-point sub-box (Bernstein coefficients).

    The origin is ``c(delta) - R(theta) r(delta)``: affine in delta (degree 1) and in (cos, sin).
    """
    axes = [bz.PolyAxis(*db, 1), bz.TrigAxis(*tb, 1)]
    dg, tg = np.meshgrid(axes[0].nodes(), axes[1].nodes(), indexing="ij")
    r, _, _, c = con.frame(tg, dg)
    cs, sn = np.cos(tg)[..., None], np.sin(tg)[..., None]
    rr = np.stack([cs[..., 0] * r[..., 0] - sn[..., 0] * r[..., 1], sn[..., 0] * r[..., 0] + cs[..., 0] * r[..., 1]],
                  axis=-1)
    b = bz.certificate(height(spec, c - rr), axes)
    return float(np.min(b)), float(np.max(b))


def box_height_bounds(spec: Spec, state: StateSpec, tb: tuple[float, float], db: tuple[float, float]):
    """:func:`origin_height_bounds` of a one-point sub-box over a tolerance box: the extremes over its corners.

    At a fixed ``(theta, delta)`` the origin height is affine in the offsets (the contact point moves
    with its group, the part does not), so its bounds over the box are the corners' extremes. Without
    ``tolerances``, the spec's own bounds.
    """
    b = [origin_height_bounds(g, g.contact(state, state.contacts[0]), tb, db) for g in corner_specs(spec)]
    return min(x[0] for x in b), max(x[1] for x in b)


def _part_polygon(spec: Spec) -> np.ndarray | None:
    """The part's vertices counter-clockwise (body frame), or None if the part is not strictly convex."""
    pts = np.array([spec.part_vertices[k] for k in spec.part_order], float)
    e = np.roll(pts, -1, axis=0) - pts
    cr = e[:, 0] * np.roll(e, -1, axis=0)[:, 1] - e[:, 1] * np.roll(e, -1, axis=0)[:, 0]
    if np.all(cr > 0):
        return pts
    if np.all(cr < 0):
        return pts[::-1]
    return None


def penetrated(spec: Spec, con: Contact, tb: tuple[float, float], db: tuple[float, float]) -> bool:
    """True if at every pose of the one-point sub-box some fixture vertex lies strictly inside the part.

    Such poses cannot occur (the bodies would overlap), so the box needs no rows. The fixture vertex
    ``V`` in the body frame is ``R^T (V - c(delta)) + r(delta)``, affine in delta and in (cos, sin);
    it is strictly inside the (convex) part where it is strictly on the inner side of every edge,
    certified by the Bernstein coefficients of each edge's cross product (all > ``PENETRATION_TOL``
    times ``length_scale`` squared: an e-v state's own fixture vertex lies on the part edge, where
    the cross product is 0 exactly and its coefficients are 0 up to rounding, 1e-17 say, which must
    not count as inside). A part that is not strictly convex is never pruned.
    """
    return bool(penetrating_vertices(spec, con, tb, db))


def penetrating_vertices(spec: Spec, con: Contact, tb: tuple[float, float], db: tuple[float, float]) -> set[str]:
    """The fixture vertices certified strictly inside the part at every pose of a one-point sub-box.

    The test of :func:`penetrated`, vertex by vertex.
    """
    poly = _part_polygon(spec)
    if poly is None:
        return set()
    tol = PENETRATION_TOL * spec.length_scale ** 2  # the contact's own vertex lies on an edge: f = 0 up to rounding
    axes = [bz.PolyAxis(*db, 1), bz.TrigAxis(*tb, 1)]
    dg, tg = np.meshgrid(axes[0].nodes(), axes[1].nodes(), indexing="ij")
    r, _, _, c = con.frame(tg, dg)
    cs, sn = np.cos(tg), np.sin(tg)
    edges = [(poly[i], poly[(i + 1) % len(poly)]) for i in range(len(poly))]
    out = set()
    for name, v in spec.fixture_vertices.items():
        d = np.asarray(v, float) - c
        vb = np.stack([cs * d[..., 0] + sn * d[..., 1], -sn * d[..., 0] + cs * d[..., 1]], axis=-1) + r
        inside = True
        for a, b in edges:
            f = (b[0] - a[0]) * (vb[..., 1] - a[1]) - (b[1] - a[1]) * (vb[..., 0] - a[0])
            if float(np.min(bz.certificate(f, axes))) <= tol:
                inside = False
                break
        if inside:
            out.add(name)
    return out


def box_penetrated(spec: Spec, state: StateSpec, tb: tuple[float, float], db: tuple[float, float]) -> bool:
    """:func:`penetrated` over a tolerance box: one fixture vertex inside the part at every pose and every geometry.

    At a fixed pose the vertex's position in the body frame, hence each edge's cross product and its
    Bernstein coefficients, are affine in the offsets: positive at every corner of the box means
    positive on the whole box. The same vertex must be inside at every corner.
    """
    common = None
    for g in corner_specs(spec):
        names = penetrating_vertices(g, g.contact(state, state.contacts[0]), tb, db)
        common = names if common is None else common & names
        if not common:
            return False
    return True


def abs_theta_bounds(tb: tuple[float, float]) -> tuple[float, float]:
    """``(min, max)`` of ``|theta|`` over ``[lo, hi]``."""
    lo, hi = tb
    if lo <= 0.0 <= hi:
        return 0.0, max(-lo, hi)
    return min(abs(lo), abs(hi)), max(abs(lo), abs(hi))


def classify_boxes(spec: Spec, state: StateSpec, tube: Tube, boxes):
    """The one-point sub-boxes of ``boxes`` (``(tag, theta box, [delta box])``) refined to the tube.

    Yields ``(tag, theta box, [delta box], slope)`` for every box in the tube, ``slope`` None for
    a box strictly inside and the rate row's slope for an edge box. Edge boxes are bisected (in
    theta while wider than EDGE_THETA_DEG, else in delta; at most EDGE_DEPTH times); out boxes are
    dropped. Boxes never straddle theta = 0 if the input boxes do not. Over a tolerance box, the
    heights and the pruning hold for every geometry of the box (:func:`box_height_bounds`,
    :func:`box_penetrated`).
    """
    stack = [(tag, tb, dbs[0], 0) for tag, tb, dbs in boxes][::-1]
    while stack:
        tag, tb, db, depth = stack.pop()
        a_lo, a_hi = abs_theta_bounds(tb)
        h_lo, h_hi = box_height_bounds(spec, state, tb, db)  # over a tolerance box too
        inside, slope = tube.classify(a_lo, a_hi, h_lo, h_hi)
        if not inside or box_penetrated(spec, state, tb, db):
            continue
        if slope is None or depth >= EDGE_DEPTH:
            yield tag, tb, [db], slope
            continue
        wide = (tb[1] - tb[0]) > math.radians(EDGE_THETA_DEG)
        # split theta where the tilt range is the larger ambiguity, else delta (the heights)
        th_var = float(tube.bound(h_lo) - tube.bound(h_hi))
        if wide and (a_hi - a_lo) >= th_var:
            mid = 0.5 * (tb[0] + tb[1])
            kids = [(f"{tag}a", (tb[0], mid), db), (f"{tag}b", (mid, tb[1]), db)]
        elif th_var > 0.0 and db[1] - db[0] > 1e-9:
            mid = 0.5 * (db[0] + db[1])
            kids = [(f"{tag}l", tb, (db[0], mid)), (f"{tag}r", tb, (mid, db[1]))]
        elif wide:
            mid = 0.5 * (tb[0] + tb[1])
            kids = [(f"{tag}a", (tb[0], mid), db), (f"{tag}b", (mid, tb[1]), db)]
        else:
            yield tag, tb, [db], slope
            continue
        stack.extend((t, a, b, depth + 1) for t, a, b in reversed(kids))


def two_point_slack(spec: Spec, c1: Contact, c2: Contact, tube: Tube, t: float) -> float:
    """``Theta(h(theta)) - |theta|`` along a two-point state's curve (> 0 inside the tube)."""
    p = two_point_pose(c1, c2, t)
    return math.inf if p is None else float(tube.bound(height(spec, p[0])) - abs(t))


def two_point_cut(spec: Spec, state: StateSpec, tube: Tube, n: int = 401) -> tuple[float, float, list[float]]:
    """A two-point state's theta range cut to the tube, and the tube-boundary crossings kept.

    Returns ``(lo, hi, crossings)``: the range between the outermost thetas inside the tube (sampled
    at ``n`` thetas, crossings bisected to 1e-12 rad) and the crossings that are its ends (where the
    rate check applies). ``lo >= hi`` if nothing is inside. A range whose inside part is not one
    interval is kept whole between its outermost inside samples, and every crossing is reported.
    """
    c1, c2 = (spec.contact(state, c) for c in state.contacts)
    lo, hi = state.theta
    ts = np.linspace(lo, hi, n)
    sl = np.array([two_point_slack(spec, c1, c2, tube, float(t)) for t in ts])
    ok = sl >= 0
    if not ok.any():
        return lo, lo, []
    idx = np.flatnonzero(ok)
    crossings = []
    for i in range(n - 1):
        if ok[i] != ok[i + 1]:
            a, b = float(ts[i]), float(ts[i + 1])  # a inside-or-not like ok[i]
            inside_a = ok[i]
            for _ in range(60):
                mid = 0.5 * (a + b)
                if (two_point_slack(spec, c1, c2, tube, mid) >= 0) == inside_a:
                    a = mid
                else:
                    b = mid
            crossings.append(b if inside_a else a)
    new_lo = lo if idx[0] == 0 else min(c for c in crossings if c <= ts[idx[0]] + 1e-15)
    new_hi = hi if idx[-1] == n - 1 else max(c for c in crossings if c >= ts[idx[-1]] - 1e-15)
    pad = 1e-9
    return max(lo, new_lo - pad), min(hi, new_hi + pad), crossings


def box_two_point_cut(spec: Spec, state: StateSpec, tube: Tube) -> tuple[float, float]:
    """:func:`two_point_cut`'s range over a tolerance box: the hull of every corner geometry's range.

    At a fixed theta the curve's origin height is affine in the offsets (both contacts' equations
    are linear in the pose with right-hand sides affine in them), so ``Theta(h) - |theta|`` over the
    box lies between the corners' values: a theta inside the tube at some geometry is inside at
    some corner, hence in that corner's range.
    """
    cuts = [two_point_cut(g, state, tube) for g in corner_specs(spec)]
    kept = [(lo, hi) for lo, hi, _ in cuts if hi > lo]
    if not kept:
        return state.theta[0], state.theta[0]
    return min(k[0] for k in kept), max(k[1] for k in kept)


def crossing_bands(spec: Spec, state: StateSpec, tube: Tube) -> list[tuple[float, float]]:
    """The thetas where a two-point state's curve meets the tube's boundary at some geometry of the box.

    Without ``tolerances``: each crossing of :func:`two_point_cut` as ``(t, t)``. Over a box, the
    slack ``g(theta, o) = Theta(h(theta, o)) - |theta|`` lies between its smallest and largest values
    over the corners (``h`` affine in the offsets, ``Theta`` monotone), so a crossing of any
    geometry lies where ``min_corners g <= 0 <= max_corners g``. Between two consecutive corner
    crossings no corner's slack changes sign, so that condition holds on the whole open interval
    or nowhere on it: one midpoint decides. The bands are the corner crossings joined by the
    intervals where it holds.
    """
    geos = corner_specs(spec)
    pairs = [tuple(g.contact(state, c) for c in state.contacts) for g in geos]
    cross = sorted({t for g in geos for t in two_point_cut(g, state, tube)[2]})
    if not cross:
        return []
    bands = [[cross[0], cross[0]]]
    for a, b in zip(cross, cross[1:]):
        sl = [two_point_slack(g, c1, c2, tube, 0.5 * (a + b)) for g, (c1, c2) in zip(geos, pairs)]
        if min(sl) <= 0.0 <= max(sl):
            bands[-1][1] = b
        else:
            bands.append([b, b])
    return [(lo, hi) for lo, hi in bands]


def tube_spec(spec_e: Spec, tube: Tube) -> Spec:
    """The enumerated states cut to the tube's widest extent over each state.

    A one-point state's theta box is cut to ``+-Theta(h_min(state))`` (the tube's largest bound over
    the state's heights; :func:`classify_boxes` then drops the sub-boxes outside); a two-point
    state's range to its part of the curve inside the tube (:func:`two_point_cut`). A state with
    nothing left is dropped. Over a tolerance box, the widest extent at any of its geometries
    (:func:`box_height_bounds`, :func:`box_two_point_cut`).
    """
    out = []
    for st in spec_e.states:
        if len(st.contacts) == 1:
            h_lo, _ = box_height_bounds(spec_e, st, st.theta, st.contacts[0].delta)
            b = float(tube.bound(h_lo))
            lo, hi = max(st.theta[0], -b), min(st.theta[1], b)
        else:
            lo, hi = box_two_point_cut(spec_e, st, tube)
        if hi - lo > 1e-9:
            out.append(dataclasses.replace(st, theta=(lo, hi)))
    return dataclasses.replace(spec_e, states=tuple(out))


def origin_height_at(spec: Spec, con: Contact, theta, delta) -> np.ndarray:
    """The origin height at one-point poses (numpy, broadcast)."""
    r, _, _, c = con.frame(theta, delta)
    th = np.broadcast_to(np.asarray(theta, float), r.shape[:-1])
    cs, sn = np.cos(th), np.sin(th)
    rr = np.stack([cs * r[..., 0] - sn * r[..., 1], sn * r[..., 0] + cs * r[..., 1]], axis=-1)
    return height(spec, c - rr)


def fixture_inside_part(spec: Spec, con: Contact, theta, delta) -> np.ndarray:
    """At one-point poses: True where some fixture vertex lies strictly inside the (convex) part.

    The pointwise version of :func:`penetrated` (such poses cannot occur); all False for a part
    that is not strictly convex.
    """
    r, _, _, c = con.frame(theta, delta)
    th = np.broadcast_to(np.asarray(theta, float), r.shape[:-1])
    poly = _part_polygon(spec)
    out = np.zeros(th.shape, bool)
    if poly is None:
        return out
    cs, sn = np.cos(th), np.sin(th)
    tol = 1e-12 * spec.length_scale ** 2  # floating-point slack only (below PENETRATION_TOL: never prunes more)
    for v in spec.fixture_vertices.values():
        d = np.asarray(v, float) - c
        vb = np.stack([cs * d[..., 0] + sn * d[..., 1], -sn * d[..., 0] + cs * d[..., 1]], axis=-1) + r
        inside = np.ones(th.shape, bool)
        for i in range(len(poly)):
            a, b = poly[i], poly[(i + 1) % len(poly)]
            inside &= (b[0] - a[0]) * (vb[..., 1] - a[1]) - (b[1] - a[1]) * (vb[..., 0] - a[0]) > tol
        out |= inside
    return out


def one_point_boundary(spec: Spec, state: StateSpec, tube: Tube, deltas: np.ndarray, n: int = 201):
    """The tube's boundary in a one-point state: ``(theta, delta)`` with ``|theta| = Theta(h)``.

    For each delta, the sign changes of ``g = |theta| - Theta(h(theta, delta))`` on ``n`` thetas of
    the state's box are bisected (60 halvings, all brackets at once). Returns two flat arrays.
    """
    con = spec.contact(state, state.contacts[0])
    ths = np.linspace(*state.theta, n)
    tg, dg = np.meshgrid(ths, np.asarray(deltas, float), indexing="ij")  # (n, n_delta)

    def g(t, d):
        return np.abs(t) - tube.bound(origin_height_at(spec, con, t, d))

    gv = g(tg, dg)
    i, j = np.nonzero(np.sign(gv[:-1]) * np.sign(gv[1:]) < 0)
    a, b, d = ths[i], ths[i + 1], dg[0, j]
    ga = gv[i, j]
    for _ in range(60):
        mid = 0.5 * (a + b)
        same = np.sign(g(mid, d)) == np.sign(ga)
        a, b = np.where(same, mid, a), np.where(same, b, mid)
    return 0.5 * (a + b), d
