"""Contact geometry: from a contact state's parameters (theta, delta) to body-frame wrenches and error vectors.

Frames. The world frame is the held part's body frame at the properly mated configuration, so
a feature point's mated location ``B_h`` has the same coordinates as the point in the body
frame. At a configuration, the body is rotated by ``theta`` (counter-clockwise, radians) and
translated; ``R(theta)`` maps body to world (eq. (16)).

Parametrisation (Section III-B, Fig. 3):

* ``{v-e}``: part vertex ``r`` (body) on fixture edge ``p0 + e*delta`` (world, ``delta`` is the
  distance from the edge's first vertex). In the body frame the normal and friction directions
  rotate with ``theta`` (eq. (15)); the contact point is fixed.
* ``{e-v}``: part edge ``q0 + re*delta`` (body, ``delta`` from the edge's first vertex) on fixture
  vertex ``v`` (world). In the body frame the directions are fixed and the contact point moves
  with ``delta`` (eq. (14)).

For either, with contact point ``c`` (world) and ``r`` (body), the body sits at
``p = c - R r`` and a feature point ``B`` (body ``r_B``) has error vector, in the body frame,
``d' = R^T (c - B_h) + r_B - r`` (eqs. (21), (31) in their exact form).

All functions accept arrays and broadcast; they are algebraic in ``cos theta, sin theta`` and
``delta``, so they may be evaluated at any angle (the interpolation in :mod:`admsel.bernstein`
uses the full circle).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from admsel.mechanics import line_vector, unit_wrench


def rot_t(theta: np.ndarray, x: np.ndarray) -> np.ndarray:
    """``R(theta)^T x``: a world vector expressed in the body frame."""
    c, s = np.cos(theta), np.sin(theta)
    x = np.asarray(x, float)
    return np.stack([c * x[..., 0] + s * x[..., 1], -s * x[..., 0] + c * x[..., 1]], axis=-1)


def rot(theta: np.ndarray, x: np.ndarray) -> np.ndarray:
    """``R(theta) x``: a body vector expressed in the world frame."""
    c, s = np.cos(theta), np.sin(theta)
    x = np.asarray(x, float)
    return np.stack([c * x[..., 0] - s * x[..., 1], s * x[..., 0] + c * x[..., 1]], axis=-1)


@dataclass(frozen=True)
class VertexEdge:
    """A part vertex on a fixture edge ({v-e}). World vectors ``p0, e, n, t``; body ``r``.

    ``n`` is the fixture edge's unit normal pointing toward the part (the force direction on
    the part), ``t`` the unit friction direction on the part (``+-e``, opposing sliding).
    """

    r: tuple[float, float]
    p0: tuple[float, float]
    e: tuple[float, float]
    n: tuple[float, float]
    t: tuple[float, float]
    kind: str = "v-e"

    def frame(self, theta, delta):
        """Return ``(r_body, n_body, t_body, c_world)`` at ``(theta, delta)``."""
        theta = np.asarray(theta, float)
        delta = np.asarray(delta, float)
        shape = np.broadcast_shapes(theta.shape, delta.shape)
        r = np.broadcast_to(np.array(self.r), shape + (2,))
        n = np.broadcast_to(rot_t(theta, np.array(self.n)), shape + (2,))
        t = np.broadcast_to(rot_t(theta, np.array(self.t)), shape + (2,))
        c = np.array(self.p0) + delta[..., None] * np.array(self.e)
        return r, n, t, np.broadcast_to(c, shape + (2,))


@dataclass(frozen=True)
class EdgeVertex:
    """A part edge on a fixture vertex ({e-v}). Body vectors ``q0, re, n, t``; world ``v``.

    ``n`` is the part edge's inward unit normal (the force direction on the part), ``t`` the
    unit friction direction on the part (``+-re``, opposing sliding).
    """

    q0: tuple[float, float]
    re: tuple[float, float]
    n: tuple[float, float]
    t: tuple[float, float]
    v: tuple[float, float]
    kind: str = "e-v"

    def frame(self, theta, delta):
        """Return ``(r_body, n_body, t_body, c_world)`` at ``(theta, delta)``."""
        theta = np.asarray(theta, float)
        delta = np.asarray(delta, float)
        shape = np.broadcast_shapes(theta.shape, delta.shape)
        r = np.array(self.q0) + delta[..., None] * np.array(self.re)
        return (
            np.broadcast_to(r, shape + (2,)),
            np.broadcast_to(np.array(self.n), shape + (2,)),
            np.broadcast_to(np.array(self.t), shape + (2,)),
            np.broadcast_to(np.array(self.v), shape + (2,)),
        )


Contact = VertexEdge | EdgeVertex


def wrenches(contact: Contact, theta, delta) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unit normal and friction wrenches ``(wn, wt)`` (eqs. (14), (15)) and contact point (world)."""
    r, n, t, c = contact.frame(theta, delta)
    return unit_wrench(r, n), unit_wrench(r, t), c


def error_line_vectors(contact: Contact, theta, delta, features: np.ndarray) -> np.ndarray:
    """Line vectors ``d`` (eqs. (21), (32)) of all feature points, shape (..., n_features, 3).

    ``d' = R^T (c - B_h) + r_B - r`` with ``B_h = r_B`` (mated frame = world frame).
    """
    r, _, _, c = contact.frame(theta, delta)
    theta = np.asarray(theta, float)
    feats = np.asarray(features, float)  # (nf, 2)
    th = np.broadcast_to(theta, c.shape[:-1])[..., None]
    d_prime = rot_t(th, c[..., None, :] - feats) + feats - r[..., None, :]
    return line_vector(d_prime, feats)


def body_pose(contact: Contact, theta, delta) -> np.ndarray:
    """World position of the body origin, ``p = c - R r``."""
    r, _, _, c = contact.frame(theta, delta)
    return c - rot(np.broadcast_to(np.asarray(theta, float), c.shape[:-1]), r)


def contact_equations(contact: Contact, theta: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The contact as two linear equations in the body position ``p`` and its ``delta``, at ``theta``.

    ``{v-e}``: ``p + R r = p0 + e delta``; ``{e-v}``: ``p + R (q0 + re delta) = v``. Returned as
    ``(I, b, rhs)`` with ``p + b delta = rhs`` (world frame).
    """
    if contact.kind == "v-e":
        return np.eye(2), -np.array(contact.e), np.array(contact.p0) - rot(theta, np.array(contact.r))
    return np.eye(2), rot(theta, np.array(contact.re)), np.array(contact.v) - rot(theta, np.array(contact.q0))


def two_point_pose(c1: Contact, c2: Contact, theta: float) -> tuple[np.ndarray, float, float] | None:
    """The pose of a two-point state at ``theta``: ``(p, delta1, delta2)`` with both contacts held.

    Two contacts fix the position and both deltas at a given orientation (four linear equations,
    :func:`contact_equations`). ``None`` where they do not (the contact directions are parallel,
    e.g. a vertex on each of two parallel walls: then the contacts hold only at isolated theta).
    """
    i1, b1, r1 = contact_equations(c1, theta)
    i2, b2, r2 = contact_equations(c2, theta)
    m = np.zeros((4, 4))
    m[:2, :2], m[:2, 2], m[2:, :2], m[2:, 3] = i1, b1, i2, b2
    if abs(np.linalg.det(m)) < 1e-12:
        return None
    x = np.linalg.solve(m, np.concatenate([r1, r2]))
    return x[:2], float(x[2]), float(x[3])


def two_point_samples(c1: Contact, c2: Contact, thetas: np.ndarray, mus: np.ndarray):
    """A two-point state sampled along theta, with both contacts held, crossed with (mu1, mu2) grids.

    Thetas at which the contacts do not fix the pose (:func:`two_point_pose` is None) are dropped.
    Returns ``(th, (delta1, delta2), (mu1, mu2), (wn1, wt1), (wn2, wt2))``, every array of shape
    ``(n_kept, n_mu, n_mu)`` (the wrenches with a trailing axis of 3).
    """
    poses = [two_point_pose(c1, c2, float(t)) for t in thetas]
    keep = [i for i, p in enumerate(poses) if p is not None]
    d = np.array([[poses[i][1], poses[i][2]] for i in keep]).reshape(-1, 2)
    th, m1, m2 = np.meshgrid(np.asarray(thetas)[keep], mus, mus, indexing="ij")
    g1 = np.broadcast_to(d[:, 0, None, None], th.shape)
    g2 = np.broadcast_to(d[:, 1, None, None], th.shape)
    wn1, wt1, _ = wrenches(c1, th, g1)
    wn2, wt2, _ = wrenches(c2, th, g2)
    return th, (g1, g2), (m1, m2), (wn1, wt1), (wn2, wt2)
