"""Reachability: the fixture solid, penetration, and the six tests of a configuration.

The tests are numbered as in :mod:`admsel.enumerate`'s docstring.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely

from admsel.enumerate.problem import (EnumerationProblem, Feature, contact_body_point, contact_world_point,
                                      delta_of_pose, orientation, pressing, two_point_pose)
from admsel.geometry import body_pose, rot
from admsel.mechanics import point_velocity

PENETRATION_TOL = 1e-11  # shrink of the part polygon, relative to its diameter (see boxes.MIN_WIDTH)
BOUND_TOL = 1e-9  # slack on the lateral, cut-off, delta and pressing tests, relative to the diameter


def speed_tol(pb: EnumerationProblem) -> float:
    """The slack of a test on a velocity (pressing, sliding direction): ``BOUND_TOL`` of the diameter per time.

    The time is that of moving L (``length_scale``) at the scaled nominal speed ``|(vx, vy, omega L)|``,
    so the slack is the same for the part written in any length unit (for the paper's peg, L = 1
    and ``|v0| = 1``: ``BOUND_TOL`` times the diameter).
    """
    vx, vy, om = pb.v0
    return BOUND_TOL * pb.scale * float(np.linalg.norm([vx, vy, om * pb.length_scale])) / pb.length_scale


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


def fixture_solid(pb: EnumerationProblem):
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


def chain_reversed(pb: EnumerationProblem) -> bool:
    """True if the fixture's edge chain is walked the wrong way round (the free space on its right).

    The solid is the region on the right of the walked chain (:func:`fixture_solid`), so a chain
    written the other way round makes the free space the solid: the part at its mated pose (the
    frame the fixture is given in) then lies inside it, nothing can touch, and the enumerator finds
    no state. (An edge reversed alone breaks the chain itself, which :func:`edge_chain` refuses.)
    """
    centre = np.mean([pb.part[k] for k in pb.order], axis=0)
    return bool(fixture_solid(pb).contains(shapely.Point(*centre)))


def shrunk_part(pb: EnumerationProblem) -> np.ndarray:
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

    pb: EnumerationProblem
    solid: object
    shrunk: np.ndarray


def context(pb: EnumerationProblem) -> Context:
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
    """Tests 2-5 (everything but penetration) at given thetas and deltas; test 1 too (``|theta| <= theta_M``)."""
    pb, tol = ctx.pb, BOUND_TOL * ctx.pb.scale
    m, lat = pb.motion(), pb.lateral_axis()
    vtol = speed_tol(pb)
    ok = np.abs(theta) <= pb.theta_max + 1e-12
    for f, d, carries_cut in zip(fs, deltas, depth_features(fs)):
        ok &= (d >= -tol) & (d <= f.length + tol)
        disp = contact_world_point(f, d) - contact_body_point(f, d)  # from its mated location
        s = disp @ lat
        ok &= (s >= pb.lateral[0] - tol) & (s <= pb.lateral[1] + tol)
        if carries_cut:
            ok &= -(disp @ m) >= pb.cut_off - tol
        ok &= pressing(pb, f, theta, d) <= vtol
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
    """Reachability of the two-point state at ``theta`` and both deltas.

    Returns:
        (tuple[np.ndarray, np.ndarray, np.ndarray]): ``(ok, delta1, delta2)``, each of theta's shape.
    """
    theta = np.asarray(theta, float)
    p, ok = two_point_pose(f1, f2, theta)
    d1, d2 = delta_of_pose(f1, theta, p), delta_of_pose(f2, theta, p)
    ok &= admissible(ctx, (f1, f2), theta, [d1, d2])
    idx = np.nonzero(ok)
    if idx[0].size:
        ok[idx] = ~penetrates(ctx.shrunk, ctx.solid, theta[idx], p[idx])
    return ok, d1, d2


def slide_direction(ctx: Context, f: Feature, theta: np.ndarray, delta: np.ndarray) -> np.ndarray:
    """Tangential part of the contact point's world velocity under v0 (the part's sliding direction)."""
    r = contact_body_point(f, delta)
    v = rot(theta, point_velocity(ctx.pb.v0, r))
    tan = np.array(f.contact.e) if f.kind == "v-e" else rot(theta, np.array(f.contact.re))
    return np.sum(v * tan, axis=-1)
