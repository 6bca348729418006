"""The enumeration problem (part, fixture and motion in plain arrays), its candidate contacts and their pose maths.

A candidate (:class:`Feature`) is one contact between a part feature and a fixture feature; it
carries its :mod:`admsel.geometry` contact (:class:`~admsel.geometry.VertexEdge` or
:class:`~admsel.geometry.EdgeVertex`), whose ``frame`` and :func:`~admsel.geometry.body_pose` give
the one-point pose maths. The world frame is the mated body frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from admsel.geometry import EdgeVertex, VertexEdge, rot, rot_t
from admsel.mechanics import point_velocity


@dataclass(frozen=True)
class Feature:
    """One candidate contact: a part vertex on a fixture edge, or a part edge on a fixture vertex."""

    kind: str  # "v-e" or "e-v"
    part: tuple[str, ...]  # (vertex,) or (first, second) in polygon order
    fixture: str  # edge or vertex name
    contact: VertexEdge | EdgeVertex
    length: float  # of the edge delta runs along

    def label(self) -> str:
        """The contact's name in state names: ``B4_on_left_chamfer`` (v-e), ``B3B4_on_LC`` (e-v)."""
        return f"{self.part[0]}_on_{self.fixture}" if self.kind == "v-e" else \
            f"{''.join(self.part)}_on_{self.fixture}"


@dataclass(frozen=True)
class EnumerationProblem:
    """Everything the enumerator needs, in plain arrays (world frame = mated body frame).

    Not the public :class:`admsel.Problem` (a loaded spec): :func:`problem_of` builds this one from a spec.
    """

    part: dict[str, tuple[float, float]]
    order: tuple[str, ...]
    fixture_vertices: dict[str, tuple[float, float]]
    fixture_edges: dict[str, tuple[str, str]]
    v0: tuple[float, float, float]
    theta_max: float  # radians
    lateral: tuple[float, float]
    cut_off: float
    round_to: float
    length_scale: float = 1.0  # the spec's L: deltas are rounded to round_to * L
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


def orientation(pts: np.ndarray) -> float:
    """+1 for a counter-clockwise polygon, -1 for clockwise (sign of the shoelace area)."""
    return 1.0 if np.sum(pts[:, 0] * np.roll(pts[:, 1], -1) - np.roll(pts[:, 0], -1) * pts[:, 1]) > 0 else -1.0


def features(pb: EnumerationProblem) -> list[Feature]:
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
    _, n, _, _ = f.contact.frame(theta, np.zeros_like(theta))
    return n


def pressing(pb: EnumerationProblem, f: Feature, theta: np.ndarray, delta: np.ndarray) -> np.ndarray:
    """``n . v0(c)`` at the contact (body frame): < 0 the nominal motion presses it, > 0 it separates."""
    r = contact_body_point(f, delta)
    return np.sum(normal_body(f, theta) * point_velocity(pb.v0, r), axis=-1)


def two_point_pose(f1: Feature, f2: Feature, theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Body positions ``p`` (..., 2) for which both contacts touch at ``theta``, and a validity mask.

    Each contact is one linear equation ``a . p = b`` in p: a vertex r on the line through p0
    with normal n: ``n . (p + R r) = n . p0``; a fixture vertex v on the part edge line through
    q0 with body normal n: ``(R n) . p = (R n) . (v - R q0)``. Parallel lines (a singular
    system) are reported invalid. Vectorised over theta, unlike :func:`admsel.geometry.two_point_pose`
    (one theta's four equations in ``p`` and both deltas, by a linear solve).

    Returns:
        ``(p, ok)``: the positions, and False where the system is singular.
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


def enumeration_problem(pverts, order, fverts, fedges, v0, theta_max_deg: float, enum,
                        length_scale: float = 1.0) -> EnumerationProblem:
    """The :class:`EnumerationProblem` of a geometry and its ``enumeration`` block.

    Args:
        pverts (dict[str, Sequence[float]]): part vertices, name -> body coordinates.
        order (Sequence[str]): the part polygon's vertex names in order.
        fverts (dict[str, Sequence[float]]): fixture vertices, name -> world coordinates.
        fedges (dict[str, Sequence[str]]): fixture edges, name -> (first vertex, second vertex).
        v0 (Sequence[float]): the nominal twist ``[vx, vy, omega]``.
        theta_max_deg: theta_M in degrees.
        enum (Enumeration): the ``enumeration`` block (:class:`admsel.spec.Enumeration`).
        length_scale: the spec's L (:mod:`admsel.units`): delta boxes are rounded to ``enum.round * L``.

    Returns:
        The problem, theta_M in radians.
    """
    return EnumerationProblem(part=dict(pverts), order=tuple(order), fixture_vertices=dict(fverts),
                              fixture_edges=dict(fedges), v0=tuple(v0), theta_max=math.radians(theta_max_deg),
                              lateral=enum.lateral, cut_off=enum.cut_off, round_to=enum.round,
                              length_scale=length_scale)


def problem_of(spec, theta_max_deg: float | None = None, enum=None) -> EnumerationProblem:
    """The :class:`EnumerationProblem` of a spec (its geometry, theta_M and ``enumeration`` block).

    Args:
        spec (Spec): the spec (:class:`admsel.spec.Spec`).
        theta_max_deg: theta_M in degrees instead of the spec's.
        enum (Enumeration | None): an ``enumeration`` block instead of the spec's.

    Returns:
        The problem, theta_M in radians.
    """
    tmd = math.degrees(spec.theta_max) if theta_max_deg is None else theta_max_deg
    return enumeration_problem(spec.part_vertices, spec.part_order, spec.fixture_vertices, spec.fixture_edges,
                               spec.v0, tmd, enum or spec.enumeration, spec.length_scale)
