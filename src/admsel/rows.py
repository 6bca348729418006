"""The row algebra every certificate shares: the monomial basis, row blocks, Bernstein meshes, the census.

Every certificate row is a polynomial in the admittance and ``mu_M`` that must be negative. It is
stored as a coefficient vector over the monomial vector ``z(A, mu_M)`` of :func:`monomials`::

    z = [a, mu*a, aa, mu*aa, mu^2*aa]      (6 + 6 + 21 + 21 + 21 = 75 entries)

with ``a = (A11, A22, A33, A12, A13, A23)`` and ``aa`` the 21 products ``a_i a_j`` (``i <= j``);
the slices :data:`SL_A` ... :data:`SL_MU2AA` address the five parts. A row is ``C_r . z``:
:func:`admsel.nlp.rows_sx` builds the CasADi rows, :func:`rows_numpy` evaluates the same rows for a
numeric A with plain numpy (how every solution is re-checked independently of the CasADi graph).
The instant conditions (:mod:`admsel.conditions`), the insertion rows (:mod:`admsel.insertion`),
the printed pipeline (:mod:`admsel.printed`), the NLP and the solver all use these.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import product
from typing import Callable

import numpy as np

from admsel.errors import ConditionError

SYM = ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))
PAIRS = tuple((i, j) for i in range(6) for j in range(i, 6))
N_LIN, N_QUAD = 6, len(PAIRS)
K = 2 * N_LIN + 3 * N_QUAD
SL_A, SL_MUA = slice(0, 6), slice(6, 12)
SL_AA, SL_MUAA, SL_MU2AA = slice(12, 33), slice(33, 54), slice(54, 75)

FAMILIES = ("prop1", "prop2", "prop3", "prop4", "prop5", "cond8", "slide", "tilt", "descent", "measure", "tube", "phi",
            "force")


@dataclass(frozen=True)
class RowBlock:
    """Certificate rows of one family for one state: ``coeffs @ z(A, mu_M) < 0`` for every row.

    Rows are scaled to unit largest coefficient. ``labels[i]`` reads
    ``family|state|feature|sub-box|Bernstein index|friction extreme``.
    """

    family: str
    state: str
    coeffs: np.ndarray
    labels: tuple[str, ...]
    scale: np.ndarray  # the positive divisor applied to each row


@dataclass(frozen=True)
class ConeBlock:
    """Second-order cone certificates of one family for one state: ``|G z(A, mu_M)| < c . z(A, mu_M)``.

    Row ``i`` says that the 2-vector ``G[i] @ z`` lies inside the disc of radius ``c[i] @ z``
    (so ``c[i] @ z > 0``). Each row is scaled to unit largest coefficient of ``(c[i], G[i])``
    together; ``labels[i]`` reads like a :class:`RowBlock` label.
    """

    family: str
    state: str
    c: np.ndarray  # (n, K)
    g: np.ndarray  # (n, 2, K)
    labels: tuple[str, ...]

    def values(self, a_mat: np.ndarray, mu: float) -> tuple[np.ndarray, np.ndarray]:
        """``(c . z, |G z|^2 - (c . z)^2)`` at a numeric A: the cone holds where the first is > 0 and the second < 0."""
        z = z_of(a_mat, mu)
        r = self.c @ z
        gz = self.g @ z
        return r, np.sum(gz * gz, axis=-1) - r * r


def cone_block(family: str, state: str, c: np.ndarray, g: np.ndarray, labels: list[str]) -> ConeBlock:
    """A :class:`ConeBlock` with every row scaled to unit largest coefficient of its ``(c, G)``.

    Raises:
        ConditionError: a row whose radius ``c`` is identically zero (the cone can never hold).
    """
    s = np.maximum(np.max(np.abs(c), axis=1), np.max(np.abs(g), axis=(1, 2)))
    bad = np.flatnonzero(np.max(np.abs(c), axis=1) == 0)
    if bad.size:
        raise ConditionError(f"state '{state}': {family} cone {labels[bad[0]]} has radius identically zero, "
                             "so it can never hold")
    return ConeBlock(family, state, c / s[:, None], g / s[:, None, None], tuple(labels))


@dataclass(frozen=True)
class GeometricCheck:
    """A condition that does not involve A.

    ``kind == "no_force"``: a degenerate contact (``wn . v0 = 0``): ``d . v0`` of ``feature`` must
    be negative on the box (its largest Bernstein coefficient ``max_value < 0``), else no
    admittance can be certified. ``kind == "presses"``: ``wn . v0 <= 0`` on the box, i.e. the
    nominal motion pushes into contact ``feature`` (its index); where it does not, the contact
    separates and the state's box is wider than the state (conservative, but worth a look).
    """

    state: str
    feature: str
    max_value: float
    kind: str = "no_force"

    @property
    def ok(self) -> bool:
        """The check holds (``no_force``: strictly negative; ``presses``: nonpositive to 1e-12)."""
        return self.max_value < 0 if self.kind == "no_force" else self.max_value <= 1e-12


# --------------------------------------------------------------------------------------------
# Linear and quadratic forms in the entries of A


def lin(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Coefficients over ``a`` of the linear form ``x^T A y`` (A symmetric), shape (..., 6)."""
    return np.stack([x[..., i] * y[..., j] + (x[..., j] * y[..., i] if i != j else 0.0)
                     for i, j in SYM], axis=-1)


def quad(l1: np.ndarray, l2: np.ndarray) -> np.ndarray:
    """Coefficients over ``aa`` of the product of two linear forms, shape (..., 21)."""
    return np.stack([l1[..., i] * l2[..., j] + (l1[..., j] * l2[..., i] if i != j else 0.0)
                     for i, j in PAIRS], axis=-1)


def sym_vec(a) -> list:
    """``a = (A11, A22, A33, A12, A13, A23)`` of a 3x3 matrix (numpy or CasADi)."""
    return [a[i, j] for i, j in SYM]


def monomials(a: list, mu) -> list:
    """The monomial vector ``z`` of the module docstring, as a list (works for numpy and SX)."""
    aa = [a[i] * a[j] for i, j in PAIRS]
    return a + [mu * x for x in a] + aa + [mu * x for x in aa] + [mu * mu * x for x in aa]


def z_of(a_mat: np.ndarray, mu: float) -> np.ndarray:
    """``z(A, mu)`` of a numeric A as an array."""
    return np.array(monomials(sym_vec(np.asarray(a_mat, float)), float(mu)))


def rows_numpy(blocks: list[RowBlock], a_mat: np.ndarray, mu: float) -> np.ndarray:
    """All rows evaluated for a numeric A (same coefficients as the NLP)."""
    z = z_of(a_mat, mu)
    return np.concatenate([b.coeffs @ z for b in blocks]) if blocks else np.zeros(0)


def labels(blocks: list[RowBlock]) -> list[str]:
    """Every row's label, in row order."""
    return [lab for b in blocks for lab in b.labels]


# --------------------------------------------------------------------------------------------
# Assembling certificates


def mesh(axes):
    """The Bernstein nodes of every axis as an ``ij`` mesh (one array per axis)."""
    nodes = [ax.nodes() for ax in axes]
    return np.meshgrid(*nodes, indexing="ij")


def block(family: str, state: str, rows: list[np.ndarray], labels: list[str],
          col_scale: np.ndarray | None = None) -> RowBlock:
    """One family's rows of one state, duplicates dropped, each scaled to unit largest coefficient.

    ``col_scale``: the factors ``d`` of the monomials in scaled coordinates
    (:func:`admsel.units.monomial_scales`; None: all 1, i.e. L = 1). Duplicates are found and the
    largest coefficient is taken on ``C * d``, the rows as polynomials in the scaled admittance
    A_s, and duplicates are rounded relative to the block's largest coefficient (the rows of one
    family and state carry the same power of length), so that neither depends on the unit the
    lengths are written in; the rows are stored over ``z(A, mu)`` as always.

    Raises:
        ConditionError: a row is identically zero (it can never be negative, whatever A).
    """
    c = np.concatenate(rows)
    cs = c if col_scale is None else c * col_scale
    # rows repeated across sub-boxes of a variable the function does not depend on (e.g. the
    # delta of a v-e contact in (8)) are dropped; the first label is kept
    big = float(np.max(np.abs(cs))) if cs.size else 0.0
    _, first = np.unique(np.round(cs / (big if big > 0 else 1.0), 12), axis=0, return_index=True)
    keep = np.sort(first)
    c = c[keep]
    s = np.max(np.abs(cs[keep]), axis=1)
    labels = [labels[i] for i in keep]
    bad = np.flatnonzero(s == 0)
    if bad.size:
        raise ConditionError(f"state '{state}': {family} row {labels[bad[0]]} is identically zero, "
                             "so it can never be negative (for a two-point state: omega = 0 for "
                             "every A, the instantaneous centre is at infinity)")
    return RowBlock(family, state, c / s[:, None], tuple(labels), s)


def flatten(bern: np.ndarray, axes, prefix: str) -> tuple[np.ndarray, list[str]]:
    """(n_b1, ..., n_bk, nA) -> rows and Bernstein index labels."""
    labs = [",".join(x) for x in product(*[ax.labels() for ax in axes])]
    return bern.reshape(len(labs), -1), [f"{prefix}|{x}" for x in labs]


def census(blocks: list[RowBlock], checks: list[GeometricCheck]) -> dict:
    """Number of rows by family (and of geometric checks), plus the total."""
    by = {f: 0 for f in FAMILIES}
    for b in blocks:
        by[b.family] += len(b.labels)
    by = {k: v for k, v in by.items() if v}
    return {"by_family": by, "total": sum(by.values()),
            "geometric_checks": sum(c.kind == "no_force" for c in checks)}


# --------------------------------------------------------------------------------------------
# The largest friction at which something holds


def largest_mu_where(ok: Callable[[float], bool], hi: float, tol: float) -> float | None:
    """Largest mu in [0, hi] with ``ok(mu)``, by bisection to ``tol``.

    Assumes the failing set grows with mu (checked only at the bisection points). ``None`` if
    ``ok(0)`` is false; ``hi`` if ``ok(hi)`` holds.
    """
    if not ok(0.0):
        return None
    if ok(hi):
        return hi
    lo = 0.0
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if ok(mid) else (lo, mid)
    return lo


def max_mu_satisfied(blocks: list[RowBlock], a: np.ndarray, hi: float = 10.0) -> float:
    """Largest mu at which every certificate row holds for a fixed A (bisection, 1e-9; nan: none)."""
    mu = largest_mu_where(lambda m: bool(rows_numpy(blocks, a, m).max() < 0), hi, 1e-9)
    return float("nan") if mu is None else mu
