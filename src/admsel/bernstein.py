"""Bernstein certificates: "this polynomial is negative on that box" as finitely many linear rows.

A polynomial ``P`` of degree ``n`` on ``[lo, hi]`` written in the Bernstein basis of that interval,
``P = sum_k b_k C(n,k) t^k (1-t)^(n-k)``, ``t = (x - lo)/(hi - lo)``, lies in the convex hull of its
coefficients ``b_k`` (the basis is non-negative and sums to one). Hence ``max_k b_k < 0`` implies
``P < 0`` on the whole interval; ``b_0 = P(lo)`` and ``b_n = P(hi)`` are exact. The same holds for
tensor products over boxes. The coefficients are *linear* in the polynomial's coefficients, so
when those are linear (or quadratic) in the admittance, every certificate row is a smooth
function of ``A``: no max, min or ``|.|`` appears.

Two kinds of axis occur in the paper's error-reduction functions:

* :class:`PolyAxis` - a translation ``delta`` entering polynomially (eqs. (22), (47), (58));
* :class:`TrigAxis` - an orientation ``theta`` entering through ``cos, sin``. A trigonometric
  polynomial of degree ``m`` is written, using ``sin^2 = 1 - cos^2``, as
  ``p1(c) + s p2(c)`` with ``deg p1 <= m``, ``deg p2 <= m - 1`` (the forms (33), (48) and the
  ``{v-e,v-e}`` form of Section V-C). Treating ``c`` and ``s`` as independent on the box
  ``[min cos, max cos] x [min sin, max sin]`` (as the paper does with ``F0``/``FM``, eqs.
  (24)-(26)) is conservative and sound because the box contains the arc.

Values are interpolated at nodes (oversampled; the fit residual is checked, so a wrong degree is
caught rather than silently producing an unsound row).
"""

from __future__ import annotations

from dataclasses import dataclass
from math import comb

import numpy as np

_FIT_RTOL = 1e-8


def monomial_to_bernstein(n: int) -> np.ndarray:
    """Matrix ``M`` with ``b = M q`` for ``P(t) = sum_j q_j t^j`` on ``[0, 1]`` (degree ``n``)."""
    m = np.zeros((n + 1, n + 1))
    for k in range(n + 1):
        for j in range(k + 1):
            m[k, j] = comb(k, j) / comb(n, j)
    return m


def shift_scale(n: int, lo: float, width: float) -> np.ndarray:
    """Matrix ``S`` with ``q = S p``: coefficients in ``t`` of ``sum_j p_j (lo + width t)^j``."""
    s = np.zeros((n + 1, n + 1))
    for j in range(n + 1):
        for i in range(j + 1):
            s[i, j] = comb(j, i) * lo ** (j - i) * width**i
    return s


@dataclass(frozen=True)
class PolyAxis:
    """A polynomial variable on ``[lo, hi]`` of degree ``degree``."""

    lo: float
    hi: float
    degree: int

    def nodes(self) -> np.ndarray:
        """Oversampled Chebyshev-Lobatto nodes in ``[lo, hi]``."""
        k = self.degree + 3
        t = 0.5 - 0.5 * np.cos(np.pi * np.arange(k) / (k - 1))
        return self.lo + (self.hi - self.lo) * t

    def basis(self) -> np.ndarray:
        """Monomials in the local ``t`` at the nodes, (n_nodes, degree + 1)."""
        k = self.degree + 3
        t = 0.5 - 0.5 * np.cos(np.pi * np.arange(k) / (k - 1))
        return t[:, None] ** np.arange(self.degree + 1)

    def to_bernstein(self) -> np.ndarray:
        """Monomial coefficients in ``t`` -> Bernstein coefficients on the box."""
        return monomial_to_bernstein(self.degree)

    def labels(self) -> list[str]:
        return [f"b{k}" for k in range(self.degree + 1)]


@dataclass(frozen=True)
class TrigAxis:
    """An angle on ``[lo, hi]`` (radians, ``|theta| <= pi/2``), trigonometric degree ``degree``."""

    lo: float
    hi: float
    degree: int

    def nodes(self) -> np.ndarray:
        """Equispaced angles on the full circle (the representation is an identity in theta)."""
        k = 2 * self.degree + 3
        return 2.0 * np.pi * np.arange(k) / k

    def basis(self) -> np.ndarray:
        """Columns ``c^0..c^m, s c^0..s c^(m-1)`` at the nodes."""
        th = self.nodes()
        c, s = np.cos(th), np.sin(th)
        m = self.degree
        cols = [c**j for j in range(m + 1)] + [s * c**j for j in range(m)]
        return np.stack(cols, axis=1)

    def cos_sin_box(self) -> tuple[float, float, float, float]:
        """``(c_lo, c_hi, s_lo, s_hi)`` of the box that contains the arc ``[lo, hi]``."""
        c_hi = 1.0 if self.lo <= 0.0 <= self.hi else max(np.cos(self.lo), np.cos(self.hi))
        c_lo = min(np.cos(self.lo), np.cos(self.hi))
        return float(c_lo), float(c_hi), float(np.sin(self.lo)), float(np.sin(self.hi))

    def to_bernstein(self) -> np.ndarray:
        """Coefficients ``(alpha_0..alpha_m, beta_0..beta_(m-1))`` -> tensor Bernstein (c: m, s: 1).

        Output order: index ``2*i + e`` for Bernstein index ``i`` in ``c`` and ``e`` in ``s``.
        """
        m = self.degree
        if m == 0:
            return np.ones((1, 1))
        c_lo, c_hi, s_lo, s_hi = self.cos_sin_box()
        shift = shift_scale(m, c_lo, c_hi - c_lo)
        bern_c = monomial_to_bernstein(m)
        alpha = np.zeros((m + 1, 2 * m + 1))
        beta = np.zeros((m + 1, 2 * m + 1))
        alpha[np.arange(m + 1), np.arange(m + 1)] = 1.0
        beta[np.arange(m), m + 1 + np.arange(m)] = 1.0
        a_u = bern_c @ shift @ alpha  # c-Bernstein coefficients of p1
        b_u = bern_c @ shift @ beta  # c-Bernstein coefficients of p2
        out = np.zeros((2 * (m + 1), 2 * m + 1))
        out[0::2] = a_u + s_lo * b_u  # value at s = s_lo
        out[1::2] = a_u + s_hi * b_u  # value at s = s_hi
        return out

    def labels(self) -> list[str]:
        if self.degree == 0:
            return ["c0"]
        return [f"c{i}s{e}" for i in range(self.degree + 1) for e in range(2)]


Axis = PolyAxis | TrigAxis


def certificate(values: np.ndarray, axes: list[Axis]) -> np.ndarray:
    """Tensor Bernstein coefficients of a polynomial sampled at the axes' node grid.

    Args:
        values: shape ``(n_nodes_1, ..., n_nodes_k, *rest)``: the polynomial (or, along
            ``rest``, its coefficients in some other unknowns such as the entries of A)
            evaluated on the tensor grid of ``axis.nodes()``.
        axes: the axes, in the order of the leading dimensions.

    Returns:
        Array ``(n_bern_1, ..., n_bern_k, *rest)``.

    Raises:
        RuntimeError: the samples are not a polynomial of the declared degrees (an internal
            error: an unsound row must never be produced silently).
    """
    v = np.asarray(values, float)
    scale = max(float(np.max(np.abs(v))) if v.size else 0.0, 1e-12)
    for i, ax in enumerate(axes):
        basis = ax.basis()
        fit = np.linalg.pinv(basis)
        coef = np.tensordot(fit, v, axes=(1, i))
        recon = np.tensordot(basis, coef, axes=(1, 0))
        resid = float(np.max(np.abs(recon - np.moveaxis(v, i, 0)))) if v.size else 0.0
        if resid > _FIT_RTOL * scale and scale > 1e-12:
            raise RuntimeError(f"internal: samples are not of degree {ax.degree} on axis {i} "
                               f"(residual {resid:.3e})")
        v = np.moveaxis(np.tensordot(ax.to_bernstein(), coef, axes=(1, 0)), 0, i)
    return v


def split(lo: float, hi: float, n: int) -> list[tuple[float, float]]:
    """``n`` equal sub-intervals of ``[lo, hi]``."""
    edges = np.linspace(lo, hi, n + 1)
    return [(float(edges[i]), float(edges[i + 1])) for i in range(n)]
