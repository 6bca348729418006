"""Planar quasi-static contact mechanics of Huang & Schimmels (2004), Section II.

Everything is in the held body's frame. A wrench is ``[fx, fy, mz]``, a twist ``[vx, vy, w]``.
All functions are pure and vectorised: leading axes broadcast, the last axis is the 2- or
3-vector. They take a concrete (numpy) admittance ``A``; the symbolic condition builder in
:mod:`admsel.conditions` never calls them with CasADi objects.
"""

from __future__ import annotations

import numpy as np

E3 = np.array([0.0, 0.0, 1.0])


def cross2(r: np.ndarray, n: np.ndarray) -> np.ndarray:
    """Planar cross product ``(r x n) . k = rx*ny - ry*nx``."""
    r = np.asarray(r, dtype=float)
    n = np.asarray(n, dtype=float)
    return r[..., 0] * n[..., 1] - r[..., 1] * n[..., 0]


def unit_wrench(r: np.ndarray, n: np.ndarray) -> np.ndarray:
    """Unit wrench ``[n; r x n]`` of a force of direction ``n`` applied at ``r`` (eqs. (3), (14), (15)).

    Args:
        r: contact point in the body frame, shape (..., 2).
        n: force direction in the body frame, shape (..., 2).
    """
    r, n = np.broadcast_arrays(np.asarray(r, float), np.asarray(n, float))
    return np.concatenate([n, cross2(r, n)[..., None]], axis=-1)


def line_vector(d_prime: np.ndarray, r_b: np.ndarray) -> np.ndarray:
    """Line vector ``d = [d'; r_B x d']`` of an error 2-vector ``d'`` at point ``r_B`` (eqs. (21), (32)).

    With this ``d``, ``d . v`` equals ``d' . (velocity of B)`` for a twist ``v`` (Section I, eq. (2)).
    """
    d_prime, r_b = np.broadcast_arrays(np.asarray(d_prime, float), np.asarray(r_b, float))
    return np.concatenate([d_prime, cross2(r_b, d_prime)[..., None]], axis=-1)


def point_velocity(v: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Velocity of the body point ``r`` under the twist ``v``: ``[vx - w*ry, vy + w*rx]``."""
    v = np.asarray(v, float)
    r = np.asarray(r, float)
    return np.stack([v[..., 0] - v[..., 2] * r[..., 1], v[..., 1] + v[..., 2] * r[..., 0]], axis=-1)


def _quad(x: np.ndarray, a: np.ndarray, y: np.ndarray) -> np.ndarray:
    """``x^T A y`` over leading axes."""
    return np.einsum("...i,ij,...j->...", x, a, y)


def constrained_motion(
    a: np.ndarray, v0: np.ndarray, wn: np.ndarray, wt: np.ndarray, mu: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Constrained motion of eqs. (5)-(7) for m contacts that slide.

    ``W = Wn + Wt diag(mu)``, ``phi = -(Wn^T A W)^-1 Wn^T v0`` (6), ``v = v0 + A W phi`` (7).

    Args:
        a: admittance, (3, 3).
        v0: nominal twist, (3,).
        wn: unit normal wrenches, (..., m, 3).
        wt: unit friction wrenches with the friction sign already applied, (..., m, 3).
        mu: friction coefficients, broadcastable to (..., m).

    Returns:
        ``(v, phi, det)``: twist (..., 3), contact force magnitudes (..., m) and
        ``det(Wn^T A W)`` (...,), the quantity of condition (8).
    """
    mu = np.asarray(mu, float)
    w = wn + mu[..., None] * wt
    m_mat = np.einsum("...ik,kl,...jl->...ij", wn, a, w)  # M_ij = wn_i^T A w_j
    rhs = -np.einsum("...ik,k->...i", wn, v0)
    m = m_mat.shape[-1]
    with np.errstate(divide="ignore", invalid="ignore"):
        if m == 1:
            det = m_mat[..., 0, 0]
            phi = rhs / m_mat[..., 0]
        elif m == 2:  # closed form: robust where M is singular (phi becomes inf/nan there)
            det = m_mat[..., 0, 0] * m_mat[..., 1, 1] - m_mat[..., 0, 1] * m_mat[..., 1, 0]
            phi = np.stack([m_mat[..., 1, 1] * rhs[..., 0] - m_mat[..., 0, 1] * rhs[..., 1],
                            -m_mat[..., 1, 0] * rhs[..., 0] + m_mat[..., 0, 0] * rhs[..., 1]],
                           axis=-1) / det[..., None]
        else:
            det = np.linalg.det(m_mat)
            phi = np.linalg.solve(m_mat, rhs[..., None])[..., 0]
    v = v0 + np.einsum("kl,...jl,...j->...k", a, w, phi)
    return v, phi, det


def f1p(a: np.ndarray, v0: np.ndarray, d: np.ndarray, wn: np.ndarray, wt: np.ndarray, mu) -> np.ndarray:
    """Single-point error-reduction function, eq. (10).

    ``F1p = d^T (v0 wn^T - (v0^T wn) I) A (wn + mu wt)``. It equals ``(d^T v) * D`` with
    ``D = wn^T A (wn + mu wt)`` the denominator of eq. (9); under (8) (``D > 0``) its sign is
    the sign of ``d^T v``.
    """
    mu = np.asarray(mu, float)
    w = wn + mu[..., None] * wt
    u = np.einsum("...i,i->...", d, v0)[..., None] * wn - np.einsum("...i,i->...", wn, v0)[..., None] * d
    return _quad(u, a, w)


def f1p_denominator(a: np.ndarray, wn: np.ndarray, wt: np.ndarray, mu) -> np.ndarray:
    """Denominator of eq. (9), ``wn^T A (wn + mu wt)``: condition (8) for one contact."""
    mu = np.asarray(mu, float)
    return _quad(wn, a, wn + mu[..., None] * wt)


def _f2p_terms(a, v0, wn, wt, mu):
    """``M = Wn^T A W``, ``det(M)``, ``wn_i . v0`` and ``a3 . w_i`` for two contacts."""
    mu = np.asarray(mu, float)
    w = wn + mu[..., None] * wt
    m = np.einsum("...ik,kl,...jl->...ij", wn, a, w)
    nv = np.einsum("...ik,k->...i", wn, v0)
    aw = np.einsum("k,...jk->...j", a[:, 2], w)
    det = m[..., 0, 0] * m[..., 1, 1] - m[..., 0, 1] * m[..., 1, 0]
    return m, det, nv, aw


def f2p(a: np.ndarray, v0: np.ndarray, wn: np.ndarray, wt: np.ndarray, mu: np.ndarray) -> np.ndarray:
    """Two-point error-reduction function, derived from eq. (11) (``F2p = det(M) * omega``).

    With ``M = Wn^T A W`` (``M_ij = wn_i^T A w_j``) and ``a3`` the third column of A::

        F2p = det(M) w0 - (wn1.v0)(a3.w1) M22 + (wn2.v0)(a3.w1) M12
                        + (wn1.v0)(a3.w2) M21 - (wn2.v0)(a3.w2) M11

    This differs from the printed eq. (13), which swaps ``M12`` and ``M21`` in its two cross
    terms (the adjugate printed in Section II-C has the same slip); see
    :func:`f2p_printed_eq13`. Because every term holds exactly one factor linear in ``mu1``
    and one linear in ``mu2``, this F2p is *bilinear* in ``(mu1, mu2)``: it has no
    ``mu1**2`` or ``mu2**2`` term, unlike the printed (13) and the paper's eq. (54).

    Args:
        a: admittance, (3, 3).
        v0: nominal twist, (3,).
        wn: unit normal wrenches of the two contacts, (..., 2, 3).
        wt: unit friction wrenches of the two contacts with the friction sign applied, (..., 2, 3).
        mu: friction coefficients, (..., 2).

    Returns:
        F2p, of shape (...,).
    """
    m, det, nv, aw = _f2p_terms(a, v0, wn, wt, mu)
    return (det * v0[2] - nv[..., 0] * aw[..., 0] * m[..., 1, 1] + nv[..., 1] * aw[..., 0] * m[..., 0, 1]
            + nv[..., 0] * aw[..., 1] * m[..., 1, 0] - nv[..., 1] * aw[..., 1] * m[..., 0, 0])


def f2p_printed_eq13(a: np.ndarray, v0: np.ndarray, wn: np.ndarray, wt: np.ndarray, mu) -> np.ndarray:
    """Eq. (13) exactly as printed (kept only to show that it is wrong with friction).

    The printed cross terms use ``wn1^T A w2`` where ``wn2^T A w1`` belongs and vice versa.
    It agrees with :func:`f2p` when ``mu = 0`` (then M is symmetric) and not otherwise.
    """
    m, det, nv, aw = _f2p_terms(a, v0, wn, wt, mu)
    return (det * v0[2] - nv[..., 0] * aw[..., 0] * m[..., 1, 1] + nv[..., 0] * aw[..., 1] * m[..., 0, 1]
            + nv[..., 1] * aw[..., 0] * m[..., 1, 0] - nv[..., 1] * aw[..., 1] * m[..., 0, 0])


def sliding_consistent(
    a: np.ndarray, v0: np.ndarray, wn: np.ndarray, wt: np.ndarray, mu, tol: float = 0.0
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Section II-A's rule for one choice of friction signs (already applied in ``wt``).

    The choice is consistent iff every ``phi_i > 0`` (eq. (6)) and every ``v^T wt_i < 0``
    (friction opposes sliding), with ``det(Wn^T A W) > 0`` (8).

    Returns:
        ``(consistent, v, phi)`` with ``consistent`` boolean of shape (...,).
    """
    v, phi, det = constrained_motion(a, v0, wn, wt, mu)
    slide = np.einsum("...k,...jk->...j", v, wt)
    ok = (det > tol) & np.all(phi > tol, axis=-1) & np.all(slide < -tol, axis=-1)
    return ok, v, phi
