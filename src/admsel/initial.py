"""The initial set of an insertion: where the part starts, and where its free fall first touches.

An insertion starts above the fixture at a pose of the *initial set* (the spec's ``initial:``
block, docs/spec.md): a tilt ``theta0`` in ``theta_deg``, a lateral offset ``x0`` of the body
origin from its mated position (along the lateral axis: the direction of insertion turned +90
degrees) in ``lateral``, and the part's lowest point ``height`` above the fixture's highest
point. From there the part falls freely along ``R(theta0) v0`` (no contact: ``v = v0``) until it
first touches the fixture.

What the whole-insertion guarantee needs of the initial set (:func:`landing_problems`): that
first touch is a contact the certified set covers, i.e. a part vertex on a *listed* fixture edge
or a listed fixture vertex on a part edge, with the contact point inside the enumeration's
lateral bound and at least ``LANDING_MARGIN`` (times the spec's ``length_scale``, as every length
below) away from the ends of the fixture's edge chain
(beyond them lies the fixture's top surface, which no state covers: a part landing there sits on
the fixture). Two touches need no margin: a fixture vertex on a part edge inside the box of an
enumerated ``{e-v}`` state (the slot-top corner of a fixture without a chamfer is the end of
the chain, and a state of its own, :func:`corner_boxes`), and a touch whose contact point is
already less than the cut-off above its mated location (the fall has inserted the part). The
first touch is computed exactly (:func:`first_contact`: ray casting of every
part vertex against the fixture solid's boundary and of every solid vertex against the part's
edges), on a grid of the initial set that includes its corners; the landing point moves
continuously with ``x0`` at fixed ``theta0``, so the grid's spacing bounds what it can miss.

The default initial set is what ``admsel simulate`` drew before it had one: ``|theta0| <=
theta_M``, the lowest point ``DEFAULT_HEIGHT`` (0.02 L) above the fixture, and the largest lateral interval whose every
pose lands at least ``LANDING_MARGIN`` inside the chain's ends (the old draw allowed offsets whose
fall drifted a vertex beyond the chamfer's outer end, onto the top surface).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from admsel.enumerate import edge_chain, fixture_solid, problem_of
from admsel.geometry import rot
from admsel.spec import DEFAULT_HEIGHT, Enumeration, Spec

__all__ = ["DEFAULT_HEIGHT", "LANDING_MARGIN", "InitialSet", "covered", "default_lateral", "first_contact", "height",
           "landing_problems", "motion_axes", "start_poses", "top_height"]

LANDING_MARGIN = 0.01  # distance of a first touch from the ends of the fixture's edge chain (times length_scale)
N_THETA, N_LATERAL = 41, 41  # landing check grid (the corners included)
_LAT_STEP = 1e-3  # resolution of the default lateral interval (times length_scale)
_TAU_TOL = 1e-12  # slack of a ray's hit time (times length_scale / |v0|)
_LATERAL_TOL = 1e-9  # slack of the lateral bound on a first touch (times length_scale)


@dataclass(frozen=True)
class InitialSet:
    """The initial set of an insertion: where the part starts, above the fixture (docs/spec.md, ``initial:``).

    Every pose of the set is a tilt ``theta0`` in ``theta`` and a lateral offset ``x0`` in ``lateral``,
    with the part's lowest point ``height`` above the fixture's highest point (:func:`start_poses`).

    Attributes:
        theta: the tilt range ``(lo, hi)`` of theta0, in radians.
        lateral: the range ``(lo, hi)`` of the body origin's offset from its mated position along the
            lateral axis (the direction of insertion turned +90 degrees), in the spec's length unit.
        height: the start height of the part's lowest point above the fixture's highest point, against
            the direction of insertion, in the spec's length unit.
    """

    theta: tuple[float, float]
    lateral: tuple[float, float]
    height: float

    def as_dict(self) -> dict:
        """The report's ``initial_set`` (tilts in degrees).

        Returns:
            ``theta_deg``, ``lateral`` and ``height``, as plain lists and floats.
        """
        return {"theta_deg": [math.degrees(t) for t in self.theta], "lateral": list(self.lateral),
                "height": self.height}


def motion_axes(spec: Spec) -> tuple[np.ndarray, np.ndarray]:
    """``(m, lat)``: the unit direction of insertion (v0's translation, world at theta = 0) and the lateral axis."""
    m = np.array(spec.v0[:2], float)
    m = m / np.linalg.norm(m)
    return m, np.array([-m[1], m[0]])


def height(spec: Spec, p: np.ndarray) -> np.ndarray:
    """Height of world points against the direction of insertion, ``-m . p``."""
    m, _ = motion_axes(spec)
    return -(np.asarray(p) @ m)


def top_height(spec: Spec) -> float:
    """The fixture's highest point (against the direction of insertion)."""
    return float(np.max(height(spec, np.array(list(spec.fixture_vertices.values()), float))))


def start_poses(spec: Spec, init: InitialSet, theta0: np.ndarray, x0: np.ndarray) -> np.ndarray:
    """Poses ``[x, y, theta]`` (world, body origin) at tilt theta0 and lateral offset x0, ``height`` up."""
    m, lat = motion_axes(spec)
    theta0, x0 = np.broadcast_arrays(np.asarray(theta0, float), np.asarray(x0, float))
    body = np.array([spec.part_vertices[k] for k in spec.part_order], float)
    low = np.min(height(spec, rot(theta0[..., None], body)), axis=-1)  # lowest vertex, relative to the origin
    h = top_height(spec) + init.height - low
    p = x0[..., None] * lat - h[..., None] * m
    return np.concatenate([p, theta0[..., None]], axis=-1)


def _solid_boundary(spec: Spec):
    """The fixture solid's boundary as segments, with what each is: ``(a, b, edge_or_None)``, and its vertices."""
    enum = spec.enumeration or Enumeration(lateral=(-1e9, 1e9), cut_off=0.0)  # only the solid is used
    pb = problem_of(spec, enum=enum)
    solid = fixture_solid(pb)
    ring = np.array(solid.exterior.coords)[:-1]
    chain, closed = edge_chain(spec.fixture_edges)
    edge_of = {(tuple(spec.fixture_vertices[a]), tuple(spec.fixture_vertices[b])): nm
               for nm, (a, b) in spec.fixture_edges.items()}
    segs = []
    for i in range(len(ring)):
        a, b = ring[i], ring[(i + 1) % len(ring)]
        nm = edge_of.get((tuple(a), tuple(b))) or edge_of.get((tuple(b), tuple(a)))
        segs.append((a, b, nm))
    ends = [] if closed else [np.array(spec.fixture_vertices[chain[0]]), np.array(spec.fixture_vertices[chain[-1]])]
    return segs, ring, ends


def _ray_segment(o: np.ndarray, d: np.ndarray, a: np.ndarray, b: np.ndarray, tau_tol: float = _TAU_TOL):
    """Hit time ``tau >= 0`` of rays ``o + tau d`` on segment ab (inf where none) and the segment parameter.

    ``tau_tol``: the slack on ``tau >= 0`` (a time: length over speed).
    """
    e = b - a
    den = d[..., 0] * e[..., 1] - d[..., 1] * e[..., 0]
    w = a - o
    with np.errstate(divide="ignore", invalid="ignore"):
        tau = (w[..., 0] * e[..., 1] - w[..., 1] * e[..., 0]) / den
        s = (w[..., 0] * d[..., 1] - w[..., 1] * d[..., 0]) / den
    big = np.linalg.norm(d, axis=-1) * np.linalg.norm(e, axis=-1)
    ok = (np.abs(den) > 1e-14 * big) & (tau >= -tau_tol) & (s >= -1e-12) & (s <= 1 + 1e-12)
    return np.where(ok, tau, np.inf), s


def _tau_tol(spec: Spec) -> float:
    """The slack of a fall time: ``_TAU_TOL`` of the time to fall ``length_scale`` at ``|v0|``."""
    return _TAU_TOL * spec.length_scale / float(np.hypot(spec.v0[0], spec.v0[1]))


def first_contact(spec: Spec, poses: np.ndarray) -> dict:
    """The first touch of the free fall from each pose: time, contact point and what it touches.

    Returns arrays over the poses: ``tau`` (fall distance in units of ``|v0|`` time), ``point``
    (world contact point), ``edge`` (the fixture edge hit by a part vertex, or ``None``: the
    extension of the chain, i.e. the top surface), ``kind`` (``"v-e"`` or ``"e-v"``), ``vertex``
    (the fixture vertex that hit a part edge, for ``e-v``), ``part_edge`` (that part edge as a
    pair of vertex names in polygon order, for ``e-v``) and ``delta`` (the distance of the touch
    from the pair's first vertex along it, for ``e-v``; nan otherwise).
    """
    segs, ring, _ = _solid_boundary(spec)
    body = np.array([spec.part_vertices[k] for k in spec.part_order], float)
    th = poses[:, 2]
    d = rot(th, np.array(spec.v0[:2], float))  # world velocity of free fall (v0 has no rotation)
    world = poses[:, None, :2] + rot(th[:, None], body[None])  # (P, V, 2)
    n = len(poses)
    tol = _tau_tol(spec)
    best = np.full(n, np.inf)
    point = np.zeros((n, 2))
    what = np.full(n, -1)  # segment index for v-e, -(1 + vertex index) for e-v
    for k, (a, b, _) in enumerate(segs):
        tau, _ = _ray_segment(world, d[:, None, :], a, b, tol)
        j = np.argmin(tau, axis=1)
        t = tau[np.arange(n), j]
        take = t < best
        best = np.where(take, t, best)
        hit = world[np.arange(n), j] + np.where(take, t, 0.0)[:, None] * d
        point = np.where(take[:, None], hit, point)
        what = np.where(take, k, what)
    nxt = np.roll(world, -1, axis=1)
    side = np.zeros(n, int)  # e-v: index j of the part edge (part_order[j], part_order[j + 1]) hit
    along = np.zeros(n)  # e-v: its parameter in [0, 1] from part_order[j]
    for q, c in enumerate(ring):
        tau, s = _ray_segment(np.broadcast_to(c, world.shape), -d[:, None, :], world, nxt, tol)
        j = np.argmin(tau, axis=1)
        t = tau[np.arange(n), j]
        take = t < best - tol
        best = np.where(take, t, best)
        point = np.where(take[:, None], np.broadcast_to(c, point.shape), point)
        what = np.where(take, -(1 + q), what)
        side = np.where(take, j, side)
        along = np.where(take, s[np.arange(n), j], along)
    names = {tuple(v): nm for nm, v in spec.fixture_vertices.items()}
    edge = [segs[w][2] if w >= 0 else None for w in what]
    vertex = [names.get(tuple(ring[-w - 1])) if w < 0 else None for w in what]
    kind = ["v-e" if w >= 0 else "e-v" for w in what]
    order = spec.part_order
    part_edge = [(order[j], order[(j + 1) % len(order)]) if w < 0 else None for w, j in zip(what, side)]
    lengths = np.linalg.norm(np.roll(body, -1, axis=0) - body, axis=1)
    return {"tau": best, "point": point, "edge": edge, "kind": kind, "vertex": vertex, "part_edge": part_edge,
            "delta": np.where(what < 0, along * lengths[side], np.nan)}


@dataclass(frozen=True)
class CornerBox:
    """The box of an enumerated ``{e-v}`` state: where a part edge on a fixture vertex is certified.

    Attributes:
        vertex: the fixture vertex.
        part_edge: the part edge ``(A, B)``; ``delta`` is the distance from A along it.
        theta: the state's tilt box ``(lo, hi)``, in radians.
        delta: the state's delta box ``(lo, hi)``.
    """

    vertex: str
    part_edge: tuple[str, str]
    theta: tuple[float, float]
    delta: tuple[float, float]


def corner_boxes(spec_e: Spec) -> tuple[CornerBox, ...]:
    """The boxes of the one-point ``{e-v}`` states of a spec whose states are listed (or enumerated).

    Args:
        spec_e: the spec with its states (for the insertion guarantee: enumerated up to Theta).

    Returns:
        One :class:`CornerBox` per one-point ``{e-v}`` state.
    """
    out = []
    for st in spec_e.states:
        if len(st.contacts) == 1 and st.contacts[0].kind == "e-v":
            c = st.contacts[0]
            a, b = c.part.split("-")
            out.append(CornerBox(c.fixture, (a, b), st.theta, c.delta))
    return tuple(out)


def _in_corner_box(corners: tuple[CornerBox, ...], spec: Spec, vertex: str | None,
                   part_edge: tuple[str, str] | None, theta: float, delta: float, tol: float = 1e-9) -> bool:
    """Whether a touch of fixture vertex ``vertex`` on part edge ``part_edge`` lies in some state's box."""
    if vertex is None or part_edge is None:
        return False
    a, b = (np.array(spec.part_vertices[k], float) for k in part_edge)
    length = float(np.linalg.norm(b - a))
    for cb in corners:
        if cb.vertex != vertex or set(cb.part_edge) != set(part_edge):
            continue
        d = delta if cb.part_edge == part_edge else length - delta
        if cb.theta[0] - tol <= theta <= cb.theta[1] + tol and cb.delta[0] - tol <= d <= cb.delta[1] + tol:
            return True
    return False


def covered(spec: Spec, poses: np.ndarray, margin: float = LANDING_MARGIN,
            corners: tuple[CornerBox, ...] = ()) -> list[str]:
    """Per start pose, why its first touch is not covered by any state (``""``: it is covered).

    A touch is covered if it is a part vertex on a listed fixture edge or a listed fixture vertex
    on a part edge, its point at least ``margin`` times ``length_scale`` from the ends of the edge chain and the lateral
    displacement of the part's contact point from its mated location inside
    ``enumeration.lateral``. A fixture vertex on a part edge inside the box of an ``{e-v}`` state
    of ``corners`` needs no margin (the state covers the corner itself, e.g. a slot's top corner
    at the end of the chain). A touch whose contact point is less than ``enumeration.cut_off``
    above its mated location is covered too: it is past the cut-off of every state of that
    contact (their depth points, the contact's part vertex or contact point, stay at least the
    cut-off short of seating), so the fall has inserted the part.

    Args:
        spec: the spec.
        poses: start poses ``[x, y, theta]`` (world, body origin), shape (n, 3).
        margin: the distance a touch keeps from the ends of the edge chain.
        corners: the ``{e-v}`` states' boxes (:func:`corner_boxes`) whose touches need no margin.

    Returns:
        One reason per pose, ``""`` where the touch is covered.
    """
    ell = spec.length_scale
    fc = first_contact(spec, poses)
    _, _, ends = _solid_boundary(spec)
    _, lat = motion_axes(spec)
    c, tau = fc["point"], fc["tau"]
    finite = np.isfinite(tau)
    off_chain = np.array([k == "v-e" and e is None for k, e in zip(fc["kind"], fc["edge"])])
    odd_corner = np.array([k == "e-v" and v is None for k, v in zip(fc["kind"], fc["vertex"])])
    d_end = (np.min(np.stack([np.linalg.norm(c - e, axis=1) for e in ends]), axis=0) if ends
             else np.full(len(poses), np.inf))
    p = poses[:, :2] + np.where(finite, tau, 0.0)[:, None] * rot(poses[:, 2], np.array(spec.v0[:2], float))
    shift = c - rot(-poses[:, 2], c - p)  # the part's contact point minus its mated location
    s = np.sum(shift * lat, axis=1)
    cut = spec.enumeration.cut_off if spec.enumeration is not None else -np.inf
    inserted = finite & (height(spec, shift) < cut)  # past every state of this contact (the cut-off)
    lo, hi = spec.enumeration.lateral if spec.enumeration is not None else (-np.inf, np.inf)
    out = []
    for i in range(len(poses)):
        if not finite[i]:
            out.append("the part falls past the fixture without touching it")
        elif inserted[i]:
            out.append("")
        elif off_chain[i]:
            out.append(f"a vertex lands beyond the fixture's edge chain (on its top surface) at "
                       f"({c[i, 0]:.4f}, {c[i, 1]:.4f})")
        elif odd_corner[i]:
            out.append("the part lands on a corner of the solid that is not a fixture vertex")
        elif d_end[i] < margin * ell and not (fc["kind"][i] == "e-v" and _in_corner_box(
                corners, spec, fc["vertex"][i], fc["part_edge"][i], float(poses[i, 2]), float(fc["delta"][i]))):
            out.append(f"the first touch ({c[i, 0]:.4f}, {c[i, 1]:.4f}) is {d_end[i]:.4f} from an end of the "
                       f"fixture's edge chain (expected at least {margin * ell:g}, or a part edge on a fixture vertex "
                       "inside a state's box)")
        elif not lo - _LATERAL_TOL * ell <= s[i] <= hi + _LATERAL_TOL * ell:
            out.append(f"the first touch is {s[i]:.4f} off its mated location laterally, outside "
                       f"enumeration.lateral [{lo}, {hi}]")
        else:
            out.append("")
    return out


def landing_problems(spec: Spec, init: InitialSet, n_theta: int = N_THETA, n_lat: int = N_LATERAL,
                     margin: float = LANDING_MARGIN, corners: tuple[CornerBox, ...] = ()) -> list[str]:
    """Where the free fall from the initial set first touches something no state covers (empty: none).

    Checked by :func:`covered` (with the ``{e-v}`` states' boxes ``corners``) on an ``n_theta x
    n_lat`` grid of the set, its corners included.
    """
    if spec.v0[2] != 0.0:
        return ["v0 has a rotation: the free fall is not a translation (expected v0 = [vx, vy, 0])"]
    th, x = np.meshgrid(np.linspace(*init.theta, n_theta), np.linspace(*init.lateral, n_lat), indexing="ij")
    poses = start_poses(spec, init, th.ravel(), x.ravel())
    return [f"theta0 = {math.degrees(t):.3f} deg, lateral {xx:.4f}: {why}"
            for t, xx, why in zip(th.ravel(), x.ravel(), covered(spec, poses, margin, corners)) if why]


def corner_limited(spec: Spec, theta: tuple[float, float], height_: float, lateral: tuple[float, float],
                   margin: float = LANDING_MARGIN) -> bool:
    """Whether a lateral interval ends where a part edge first touches a fixture vertex near a chain end.

    Such a touch is covered only inside an ``{e-v}`` state's box (:func:`covered`), which only the
    enumerated states tell: a caller without them enumerates when this is true (and only then).
    The offsets one ``_LAT_STEP`` beyond each end are tried at ``N_THETA`` tilts.

    Args:
        spec: the spec.
        theta: the initial tilt range (radians).
        height_: the start height.
        lateral: the interval (e.g. :func:`default_lateral` without corners).
        margin: the distance a touch keeps from the ends of the edge chain.

    Returns:
        True if one of those touches is a part edge on a fixture vertex within ``margin`` of a chain end.
    """
    _, _, ends = _solid_boundary(spec)
    if not ends:
        return False
    th, x = np.meshgrid(np.linspace(*theta, N_THETA), [lateral[0] - _LAT_STEP, lateral[1] + _LAT_STEP],
                        indexing="ij")
    fc = first_contact(spec, start_poses(spec, InitialSet(theta, lateral, height_), th.ravel(), x.ravel()))
    d_end = np.min(np.stack([np.linalg.norm(fc["point"] - e, axis=1) for e in ends]), axis=0)
    return any(k == "e-v" and np.isfinite(t) and d < margin for k, t, d in zip(fc["kind"], fc["tau"], d_end))


def default_lateral(spec: Spec, theta: tuple[float, float], height_: float,
                    margin: float = LANDING_MARGIN, corners: tuple[CornerBox, ...] = ()) -> tuple[float, float]:
    """The largest lateral interval around 0 from which every tilt in ``theta`` lands covered.

    Offsets on a grid of ``_LAT_STEP`` times ``length_scale`` at ``N_THETA`` tilts (:func:`covered`, with the ``{e-v}``
    states' boxes ``corners``); the interval of offsets around 0 that land covered at every tilt.
    ``(0, 0)`` if even 0 does not. The grid is scanned coarsely (10 steps) first and finely only
    within a coarse step of the interval's ends, which finds the same interval unless a gap
    narrower than a coarse step lies inside it.
    """
    _, lat = motion_axes(spec)
    step = _LAT_STEP * spec.length_scale
    fv = np.array(list(spec.fixture_vertices.values()), float) @ lat
    k_lo, k_hi = int(np.floor(fv.min() / step)), int(np.ceil(fv.max() / step))
    ths = np.linspace(*theta, N_THETA)

    def ok_at(ks: np.ndarray) -> np.ndarray:
        xs = ks * step
        th, x = np.meshgrid(ths, xs, indexing="ij")
        init = InitialSet(theta, (float(xs.min()), float(xs.max())), height_)
        why = covered(spec, start_poses(spec, init, th.ravel(), x.ravel()), margin, corners)
        return np.all(np.array([w == "" for w in why]).reshape(th.shape), axis=0)

    def run_from_zero(ks: np.ndarray, ok: np.ndarray) -> tuple[int, int] | None:
        i0 = int(np.argmin(np.abs(ks)))
        if not ok[i0]:
            return None
        lo = hi = i0
        while lo > 0 and ok[lo - 1]:
            lo -= 1
        while hi < ks.size - 1 and ok[hi + 1]:
            hi += 1
        return lo, hi

    coarse = np.arange(k_lo - k_lo % 10, k_hi + 10, 10)
    r = run_from_zero(coarse, ok_at(coarse))
    if r is None:
        r = (0, 0)
        fine_lo, fine_hi = -10, 10
    else:
        fine_lo, fine_hi = int(coarse[r[0]]) - 10, int(coarse[r[1]]) + 10
    fine = np.arange(fine_lo, fine_hi + 1)
    ok = ok_at(fine)
    rr = run_from_zero(fine, ok)
    if rr is None:
        return (0.0, 0.0)
    return tuple(round(float(fine[k] * _LAT_STEP), 9) * spec.length_scale for k in rr)
