"""Units: the spec's characteristic length L and the scaled coordinates every normalisation uses.

A twist ``[vx, vy, omega]`` mixes a length per time with an angle per time, a wrench ``[fx, fy,
m]`` a force with a force times a length, so "trace(A) = 1", an eigenvalue bound or a condition
number of A depends on the unit the spec's lengths are written in. admsel measures all of them in
*scaled coordinates* instead: with the spec's ``length_scale`` L (docs/spec.md) and
``S = diag(L, L, 1)``,

    scaled twist   (vx / L, vy / L, omega) = S^-1 v,
    scaled wrench  (fx L, fy L, m)          = S w,
    scaled A       A_s = S^-1 A S^-1        (v = A w  <=>  S^-1 v = A_s S w),

which is the same physical admittance written for the part measured in units of L. The NLP's
variables are A_s (``trace(A_s) = 1``, ``A_s = L L^T + kappa I``) and every certificate row is
scaled to unit largest coefficient *as a polynomial in A_s*. A peg written with every length
times c (and so L times c) then has the same A_s, the same rows up to a positive factor per row,
the same margin and the same mu_M. For L = 1 nothing changes.

Back in the spec's units a solve's A is ``S A_s S`` (trace(A_s) = 1: the matrix the rows and
their slacks are evaluated at), and a report's ``A_normalized`` is ``S A_s S / L``
(:func:`normalized`): written in units c times smaller, the same device has ``A' = T A T / c``
with ``T = diag(c, c, 1)`` (twists ``(c vx, c vy, omega)``, wrenches ``(fx, fy, c m)``), and so has
``A_normalized``; its per-unit-speed forces (``force_scale``) convert as a force per speed does.
For L = 1 both are ``A / trace(A)``.

Everything that maps between the two is here: :func:`scaled` (the one function a condition
number or eigenvalue bound of an admittance is measured with), :func:`scaled_normalized`,
:func:`unscaled`, :func:`normalized`, the monomial scaling of the certificate rows
(:func:`monomial_scales`, :func:`normalized_blocks`) and the no-jam certificate's wrenches and
twist (:func:`scaled_generators`, :func:`scaled_v0`).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from admsel.rows import SYM, RowBlock, monomials


def scaling(length_scale: float) -> np.ndarray:
    """``S = diag(L, L, 1)``: twists are ``S`` times scaled twists, scaled wrenches ``S`` times wrenches.

    Args:
        length_scale: L, in the spec's length unit.

    Returns:
        The diagonal of S, shape (3,).
    """
    return np.array([length_scale, length_scale, 1.0])


def scaled(a: np.ndarray, length_scale: float) -> np.ndarray:
    """The admittance in scaled coordinates, ``A_s = S^-1 A S^-1`` (not normalised).

    Every dimensionless figure of an admittance (trace normalisation, eigenvalue bound, condition
    number) is measured on this matrix.

    Args:
        a: the admittance A of eq. (1), 3x3, in the spec's units.
        length_scale: L.

    Returns:
        A_s, 3x3.
    """
    s = scaling(length_scale)
    return np.asarray(a, float) / np.outer(s, s)


def unscaled(a_s: np.ndarray, length_scale: float) -> np.ndarray:
    """The admittance in the spec's units from its scaled form, ``A = S A_s S``.

    Args:
        a_s: the scaled admittance, 3x3.
        length_scale: L.

    Returns:
        A, 3x3.
    """
    s = scaling(length_scale)
    return np.asarray(a_s, float) * np.outer(s, s)


def scaled_normalized(a: np.ndarray, length_scale: float) -> np.ndarray:
    """The scaled admittance brought to trace 1, ``A_s / trace(A_s)`` (a report's ``A_scaled``).

    Args:
        a: the admittance, 3x3, in the spec's units, any positive scale.
        length_scale: L.

    Returns:
        The trace-1 A_s, dimensionless: the same for the part written in any length unit.
    """
    a_s = scaled(a, length_scale)
    return a_s / np.trace(a_s)


def normalized(a: np.ndarray, length_scale: float) -> np.ndarray:
    """A report's ``A_normalized``: ``S A_s S / L`` with the trace-1 A_s of :func:`scaled_normalized`.

    In the spec's units; the same physical admittance (and force scale) for the part written in
    any length unit (see the module docstring).

    Args:
        a: the admittance, 3x3, in the spec's units, any positive scale.
        length_scale: L.

    Returns:
        The normalised A; for L = 1, ``A / trace(A)``.
    """
    return unscaled(scaled_normalized(a, length_scale), length_scale) / length_scale


def monomial_scales(length_scale: float) -> np.ndarray:
    """The factors ``d`` with ``z(S A_s S, mu) = d * z(A_s, mu)`` for the monomial vector z of :mod:`admsel.rows`.

    ``A_ij = S_i S_j (A_s)_ij``, so each entry of ``a = (A11, A22, A33, A12, A13, A23)`` carries
    ``L^2``, ``L`` or 1, and each product of two entries the product of their factors; mu carries
    none (``monomials(d, 1)`` is exactly that vector).

    Args:
        length_scale: L.

    Returns:
        The 75 factors.
    """
    s = scaling(length_scale)
    return np.array(monomials([s[i] * s[j] for i, j in SYM], 1.0))


def row_scales(coeffs: np.ndarray, length_scale: float) -> np.ndarray:
    """Each row's largest coefficient as a polynomial in A_s (what a row is divided by to be normalised).

    Args:
        coeffs: rows over ``z(A, mu)``, shape (n, 75).
        length_scale: L.

    Returns:
        The positive scale of each row, shape (n,) (0 for a zero row).
    """
    return np.max(np.abs(coeffs * monomial_scales(length_scale)), axis=1) if len(coeffs) else np.zeros(0)


def normalized_blocks(blocks: list[RowBlock], length_scale: float) -> list[RowBlock]:
    """The rows scaled to unit largest coefficient as polynomials in A_s, still stored over ``z(A, mu)``.

    The margin of a row (``C z <= -margin``) is then the same for the part written in any unit.
    Rows already normalised this way are unchanged; for L = 1 every row built by
    :func:`admsel.rows.block` is.

    Args:
        blocks: certificate rows over ``z(A, mu)``, each row with any positive scale.
        length_scale: L.

    Returns:
        The same rows, each divided by its :func:`row_scales` (``scale`` multiplied by it).
    """
    out = []
    for b in blocks:
        t = row_scales(b.coeffs, length_scale)
        if np.all(t == 1.0):
            out.append(b)
            continue
        out.append(replace(b, coeffs=b.coeffs / t[:, None], scale=b.scale * t))
    return out


def scaled_coeffs(coeffs: np.ndarray, length_scale: float) -> np.ndarray:
    """Rows over ``z(A, mu)`` rewritten over ``z(A_s, mu)`` (the NLP's variables): ``C * d``.

    Args:
        coeffs: rows over ``z(A, mu)``, shape (n, 75).
        length_scale: L.

    Returns:
        The same polynomials' coefficients over ``z(A_s, mu)``.
    """
    return coeffs * monomial_scales(length_scale)


def scaled_generators(gens: np.ndarray, length_scale: float) -> np.ndarray:
    """No-jam cone generators (wrenches, shape (..., 3, 2)) as wrenches of the part measured in units of L.

    ``(fx, fy, m / L) = S w / L``: with ``A = S A_s S`` and a certificate ``z`` scaled to ``zeta = S z
    / L``, ``(A z) . g = L^2 (A_s zeta) . (S g / L)`` and ``v0 . z = v0_hat . zeta``
    (:func:`scaled_v0`): the same condition, and the same numbers for the part in any unit.

    Args:
        gens: generators ``(base, slope)`` per wrench row, shape (..., 3, 2).
        length_scale: L.

    Returns:
        The scaled generators, same shape.
    """
    return np.asarray(gens, float) * np.array([1.0, 1.0, 1.0 / length_scale])[:, None]


def scaled_v0(v0, length_scale: float) -> np.ndarray:
    """The nominal twist in scaled coordinates times L, ``(vx, vy, omega L)``: a velocity, unchanged for a translation.

    Args:
        v0: the nominal twist ``[vx, vy, omega]``.
        length_scale: L.

    Returns:
        ``L S^-1 v0``, shape (3,).
    """
    return np.asarray(v0, float) * np.array([1.0, 1.0, length_scale])


def default_length_scale(part: np.ndarray, v0) -> float:
    """Half the part's width across the direction of insertion (v0's translation); half its diameter without one.

    Args:
        part: the part's vertices, body frame, shape (n, 2).
        v0: the nominal twist ``[vx, vy, omega]`` (its translation is the direction of insertion at
            theta = 0).

    Returns:
        L, in the spec's length unit (1.0 for the paper's peg, 2 wide, inserted along -y).
    """
    p = np.asarray(part, float)
    m = np.asarray(v0[:2], float)
    if np.hypot(m[0], m[1]) == 0:
        return 0.5 * float(np.max(np.linalg.norm(p[:, None] - p[None], axis=-1)))
    lat = np.array([-m[1], m[0]]) / np.hypot(m[0], m[1])
    across = p @ lat
    return 0.5 * float(across.max() - across.min())
