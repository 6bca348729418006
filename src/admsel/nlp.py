"""The max-mu_M nonlinear program, built symbolically once (no solving here).

Decision variables ``x = (L11, L21, L22, L31, L32, L33, mu_M)`` with ``A = L L^T``:

* ``A`` is symmetric positive definite because ``diag(L) >= epsilon_diag > 0``; with the option
  ``min_eigenvalue = kappa > 0`` the parametrisation is ``A = L L^T + kappa I``, which bounds
  every eigenvalue of the trace-1 A below by kappa (a well-conditioned admittance);
* the scale of A is fixed by ``trace(A) = ||L||_F^2 = 1``: every condition is invariant under
  ``A -> cA`` (F1p is linear, F2p and det(M) quadratic in A), so without it the problem has a
  flat direction (math-notes, "Scale invariance");
* every certificate row of :mod:`admsel.conditions` must be ``<= -margin``;
* objective: maximise ``mu_M``.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from admsel.conditions import RowBlock, monomials, sym_vec
from admsel.spec import Spec

L_INDEX = ((0, 0), (1, 0), (1, 1), (2, 0), (2, 1), (2, 2))
N_X = len(L_INDEX) + 1


@dataclass(frozen=True)
class NLP:
    """A built problem: the CasADi pieces, bounds and one label per constraint row."""

    x: ca.SX
    f: ca.SX
    g: ca.SX
    lbx: np.ndarray
    ubx: np.ndarray
    lbg: np.ndarray
    ubg: np.ndarray
    labels: tuple[str, ...]
    families: tuple[str, ...]
    n_rows: int  # certificate rows (the trace equality is the last row of g)
    kappa: float = 0.0  # A = L L^T + kappa I


def l_to_a(x: np.ndarray, kappa: float = 0.0) -> np.ndarray:
    """``A = L L^T + kappa I`` from the first six decision variables (numpy)."""
    lm = np.zeros((3, 3))
    for k, (i, j) in enumerate(L_INDEX):
        lm[i, j] = x[k]
    return lm @ lm.T + kappa * np.eye(3)


def a_to_x(a: np.ndarray, mu: float, kappa: float = 0.0) -> np.ndarray:
    """Decision vector of a positive definite A (scaled to trace 1) and mu.

    With ``kappa > 0`` the scaled A is first blended with the identity so that
    ``A - kappa I`` is positive definite.
    """
    an = a / np.trace(a)
    an = (1 - 3 * kappa) * an + kappa * np.eye(3)
    lm = np.linalg.cholesky(an - kappa * np.eye(3))
    return np.array([lm[i, j] for i, j in L_INDEX] + [mu])


def rows_sx(blocks: list[RowBlock], a_sym: ca.SX, mu: ca.SX) -> ca.SX:
    """The certificate rows as one SX column: ``C z(A, mu)``."""
    z = ca.vertcat(*monomials(sym_vec(a_sym), mu))
    c = np.concatenate([b.coeffs for b in blocks])
    return ca.mtimes(ca.DM(c), z)


def build_nlp(spec: Spec, blocks: list[RowBlock]) -> NLP:
    """Assemble the NLP of the module docstring from a spec's certificate rows."""
    x = ca.SX.sym("x", N_X)
    lm = ca.SX.zeros(3, 3)
    for k, (i, j) in enumerate(L_INDEX):
        lm[i, j] = x[k]
    kappa = spec.options.min_eigenvalue
    a_sym = ca.mtimes(lm, lm.T) + kappa * ca.SX.eye(3)
    mu = x[N_X - 1]
    rows = rows_sx(blocks, a_sym, mu)
    g = ca.vertcat(rows, ca.trace(a_sym))
    n = rows.shape[0]
    opt = spec.options
    lbx = np.array([opt.epsilon_diag if i == j else -1.0 for i, j in L_INDEX] + [0.0])
    ubx = np.array([1.0] * len(L_INDEX) + [opt.mu_max])
    lbg = np.concatenate([np.full(n, -np.inf), [1.0]])
    ubg = np.concatenate([np.full(n, -opt.margin), [1.0]])
    labels = tuple(lab for b in blocks for lab in b.labels)
    families = tuple(b.family for b in blocks for _ in b.labels)
    return NLP(x=x, f=-mu, g=g, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg, labels=labels,
               families=families, n_rows=n, kappa=kappa)
