"""The max-mu_M nonlinear program, built symbolically once (no solving here).

Decision variables ``x = (L11, L21, L22, L31, L32, L33, mu_M)`` with ``A_s = L L^T``, the admittance in
the scaled coordinates of :mod:`admsel.units` (``A = S A_s S``, ``S = diag(L, L, 1)`` with the spec's
``length_scale``; for ``length_scale = 1``, ``A_s = A``):

* ``A_s`` is symmetric positive definite because ``diag(L) >= epsilon_diag > 0``; with the option
  ``min_eigenvalue = kappa > 0`` the parametrisation is ``A_s = L L^T + kappa I``, which bounds
  every eigenvalue of the trace-1 A_s below by kappa (a well-conditioned admittance);
* the scale of A is fixed by ``trace(A_s) = ||L||_F^2 = 1``: every condition is invariant under
  ``A -> cA`` (F1p is linear, F2p and det(M) quadratic in A), so without it the problem has a
  flat direction (math-notes, "Scale invariance");
* every certificate row of :mod:`admsel.conditions`, scaled to unit largest coefficient as a
  polynomial in A_s (:func:`admsel.units.normalized_blocks`), must be ``<= -margin``; the rows are
  imposed over ``z(A_s, mu)`` (:func:`admsel.units.scaled_coeffs`), so a part written in another
  length unit gives the same NLP;
* objective (``options.objective``): ``mu`` (default) maximises ``mu_M``; ``margin`` is the
  frictionless special case (Huang & Schimmels 2003): ``mu_M`` is fixed to 0 and a last decision
  variable ``t >= margin`` is maximised subject to every row ``C z(A, 0) <= -t``, i.e. the smallest
  distance of any certificate row from 0 (rows scaled to unit largest coefficient, trace(A_s) = 1).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from admsel.conditions import RowBlock, monomials, sym_vec
from admsel.spec import Spec
from admsel.units import normalized_blocks, scaled_coeffs, scaled_generators, scaled_v0

L_INDEX = ((0, 0), (1, 0), (1, 1), (2, 0), (2, 1), (2, 2))
Z_MAX = 10.0  # bound on each entry of a no-jam certificate z (with v0 . z >= 1: a scale for the margin)
N_X = len(L_INDEX) + 1
MU = N_X - 1  # index of mu_M in x; no-jam variables (u, y) follow it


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
    n_rows: int  # certificate rows (the first n_rows rows of g)
    kappa: float = 0.0  # A_s = L L^T + kappa I
    n_nojam: int = 0  # number of no-jam samples (a certificate z, 3 variables, per sample after mu)
    v0: tuple[float, float, float] = (0.0, -1.0, 0.0)  # scaled: (vx, vy, omega L) (admsel.units.scaled_v0)
    nojam_gens: tuple[np.ndarray, ...] | None = None  # per certificate (n_gen, 3, 2): scaled cone generators
    objective: str = "mu"  # "mu": maximise mu_M; "margin": mu_M = 0, maximise the row margin t
    i_obj: int = MU  # index in x of the maximised variable (mu_M, or t: the last variable)
    length_scale: float = 1.0  # the spec's L: A = S A_s S (admsel.units)


def l_to_a(x: np.ndarray, kappa: float = 0.0) -> np.ndarray:
    """``A_s = L L^T + kappa I`` from the first six decision variables (numpy): the NLP's scaled admittance."""
    lm = np.zeros((3, 3))
    for k, (i, j) in enumerate(L_INDEX):
        lm[i, j] = x[k]
    return lm @ lm.T + kappa * np.eye(3)


def a_to_x(a: np.ndarray, mu: float, kappa: float = 0.0) -> np.ndarray:
    """Decision vector of a positive definite A_s (the NLP's scaled admittance, brought to trace 1) and mu.

    An admittance in the spec's units is passed as ``admsel.units.scaled(a, length_scale)``. With
    ``kappa > 0`` the trace-1 matrix is first blended with the identity so that ``A_s - kappa I`` is
    positive definite.
    """
    an = a / np.trace(a)
    an = (1 - 3 * kappa) * an + kappa * np.eye(3)
    lm = np.linalg.cholesky(an - kappa * np.eye(3))
    return np.array([lm[i, j] for i, j in L_INDEX] + [mu])


def nojam_rows_numpy(nlp: NLP, x: np.ndarray) -> np.ndarray:
    """The no-jam certificate rows at a point, with numpy (each must be <= 0)."""
    if not nlp.n_nojam:
        return np.zeros(0)
    a = l_to_a(x, nlp.kappa)
    mu = x[MU]
    z = x[N_X:N_X + 3 * nlp.n_nojam].reshape(-1, 3)
    out = []
    for zi, gens in zip(z, nlp.nojam_gens):
        g = gens[..., 0] + mu * gens[..., 1]  # (n_gen, 3)
        out.append(-(g @ (a @ zi)))
        out.append([1.0 - zi @ np.array(nlp.v0)])
    return np.concatenate(out)


def scaled_matrix(blocks: list[RowBlock], length_scale: float) -> np.ndarray:
    """Every row, normalised as a polynomial in A_s, over ``z(A_s, mu)``: the NLP's coefficient matrix (n, 75)."""
    blocks = normalized_blocks(blocks, length_scale)
    return scaled_coeffs(np.concatenate([b.coeffs for b in blocks]), length_scale)


def rows_sx(blocks: list[RowBlock], a_sym: ca.SX, mu: ca.SX, length_scale: float = 1.0) -> ca.SX:
    """The certificate rows as one SX column: ``C_s z(A_s, mu)`` (:func:`scaled_matrix`) for the scaled ``a_sym``."""
    z = ca.vertcat(*monomials(sym_vec(a_sym), mu))
    return ca.mtimes(ca.DM(scaled_matrix(blocks, length_scale)), z)


def build_nlp(spec: Spec, blocks: list[RowBlock], nojam: list | None = None) -> NLP:
    """Assemble the NLP of the module docstring from a spec's certificate rows.

    Args:
        nojam: optional no-jam samples ``(label, g)`` with ``g`` of shape (n_gen, 3, 2) (in the spec's
            units; imposed as :func:`admsel.units.scaled_generators` with :func:`admsel.units.scaled_v0`): at one
            two-point configuration (n_gen = 4), or at the corners of a piece of a two-point state
            (:class:`admsel.insertion.NoJamPiece`), the friction-cone generators ``wn_i + s mu wt_i``
            as ``g[k] = (base, slope)`` pairs (``wn_i``, ``s wt_i``), contact 1's first and contact
            2's last. For each sample a Farkas certificate ``y`` is added: ``y . (base + mu_M slope) >= 0``
            for the four generators and
            ``y . u <= -1`` with ``A u = -v0``: then ``u = -A^-1 v0`` is outside the composite
            friction cone at ``(mu_M, mu_M)``, hence at every ``mu1, mu2 <= mu_M`` (the cone grows
            with mu), i.e. the configuration cannot jam. Written without ``A^-1``: by Farkas'
            lemma ``A G lambda = -v0, lambda >= 0`` (a jam: ``v = v0 + A w = 0`` with ``w`` in the
            cone of the generators G) has no solution iff some ``z`` has ``(A z) . g_k >= 0`` for
            every generator and ``v0 . z > 0``; one ``z`` per sample, ``v0 . z >= 1``,
            ``|z_i| <= Z_MAX`` and ``(A z) . g_k >= margin``: with z bounded, the margin is a
            relative one (``u`` is kept a finite angle away from the cone), robust to the
            solver's tolerance even when A is nearly singular.
    """
    nojam = nojam or []
    ns = len(nojam)
    opt = spec.options
    margin_obj = opt.objective == "margin"
    x = ca.SX.sym("x", N_X + 3 * ns + int(margin_obj))
    lm = ca.SX.zeros(3, 3)
    for k, (i, j) in enumerate(L_INDEX):
        lm[i, j] = x[k]
    kappa = spec.options.min_eigenvalue
    ell = spec.length_scale
    a_sym = ca.mtimes(lm, lm.T) + kappa * ca.SX.eye(3)
    mu = x[MU]
    rows = rows_sx(blocks, a_sym, mu, ell)
    n = rows.shape[0]
    if margin_obj:  # rows + t <= 0 with t >= margin: the same bound as below when t = margin
        rows = rows + x[-1]
    labels = [lab for b in blocks for lab in b.labels]
    families = [b.family for b in blocks for _ in b.labels]
    extra, lb_extra, ub_extra = [], [], []
    v0_s = scaled_v0(spec.v0, ell)
    nojam = [(label, scaled_generators(gen, ell)) for label, gen in nojam]
    if ns:
        v0 = ca.DM(list(v0_s))
        for s_i, (label, gen) in enumerate(nojam):
            z = x[N_X + 3 * s_i:N_X + 3 + 3 * s_i]
            az = ca.mtimes(a_sym, z)
            for k in range(gen.shape[0]):
                extra.append(-ca.dot(az, ca.DM(gen[k, :, 0]) + mu * ca.DM(gen[k, :, 1])))
                lb_extra.append(-np.inf)
                ub_extra.append(-opt.margin)  # strictly positive: robust to solver tolerance
                labels.append(f"nojam|{label}|cone{k}")
                families.append("nojam")
            extra.append(1.0 - ca.dot(v0, z))
            lb_extra.append(-np.inf)
            ub_extra.append(0.0)
            labels.append(f"nojam|{label}|separation")
            families.append("nojam")
    g = ca.vertcat(rows, *extra, ca.trace(a_sym))
    lbx, ubx = decision_bounds(spec, 3 * ns)
    lbg = np.concatenate([np.full(n, -np.inf), lb_extra, [1.0]])
    ubg = np.concatenate([np.full(n, -opt.margin), ub_extra, [1.0]])
    i_obj = MU
    if margin_obj:
        ubx[MU] = 0.0  # mu_M = 0: frictionless
        lbx, ubx = np.append(lbx, opt.margin), np.append(ubx, np.inf)
        ubg[:n] = 0.0
        i_obj = x.shape[0] - 1
    return NLP(x=x, f=-x[i_obj], g=g, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg, labels=tuple(labels),
               families=tuple(families), n_rows=n, kappa=kappa, n_nojam=ns, v0=tuple(float(v) for v in v0_s),
               nojam_gens=tuple(np.asarray(g) for _, g in nojam) if ns else None,
               objective=opt.objective, i_obj=i_obj, length_scale=ell)


def decision_bounds(spec: Spec, n_extra: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Bounds of x: ``diag(L) >= epsilon_diag``, ``|L_ij| <= 1``, ``0 <= mu_M <= mu_max``, ``|z| <= Z_MAX``."""
    opt = spec.options
    lbx = np.array([opt.epsilon_diag if i == j else -1.0 for i, j in L_INDEX] + [0.0] + [-Z_MAX] * n_extra)
    ubx = np.array([1.0] * len(L_INDEX) + [opt.mu_max] + [Z_MAX] * n_extra)
    return lbx, ubx


def build_parametric(n_rows: int, slack: bool = False) -> tuple[ca.MX, ca.MX, ca.MX, ca.MX]:
    """The NLP of :func:`build_nlp` (without no-jam rows) with its data as a CasADi parameter.

    Returns ``(x, p, f, g)``: the rows are ``C z(A(x), mu_M)`` with ``C`` (n_rows x 75) and
    ``kappa`` read from ``p = [vec(C) column-major, kappa]`` (:func:`parametric_values`), so one
    IPOPT object serves every problem with the same number of rows (a sweep builds it once per
    worker instead of once per point). Same rows, same bounds, same objective as
    :func:`build_nlp`; only the evaluation graph differs (MX, a dense product ``C z``).

    ``slack``: the phase-1 problem instead: one more variable ``s`` appended to x, every row
    shifted to ``C z - s``, objective ``min s`` (:func:`admsel.solve.phase_one`).
    """
    xs = ca.SX.sym("x", N_X)
    kap = ca.SX.sym("kappa")
    lm = ca.SX.zeros(3, 3)
    for k, (i, j) in enumerate(L_INDEX):
        lm[i, j] = xs[k]
    a_sym = ca.mtimes(lm, lm.T) + kap * ca.SX.eye(3)
    zf = ca.Function("z", [xs, kap], [ca.vertcat(*monomials(sym_vec(a_sym), xs[MU])), ca.trace(a_sym)])
    nk = len(monomials(list(range(6)), 0))
    x = ca.MX.sym("x", N_X + int(slack))
    p = ca.MX.sym("p", n_rows * nk + 1)
    z, tr = zf(x[:N_X], p[n_rows * nk])
    rows = ca.mtimes(ca.reshape(p[: n_rows * nk], n_rows, nk), z)
    if slack:
        return x, p, x[N_X], ca.vertcat(rows - x[N_X], tr)
    return x, p, -x[MU], ca.vertcat(rows, tr)


def parametric_values(blocks: list[RowBlock], kappa: float, length_scale: float = 1.0) -> np.ndarray:
    """The parameter vector ``p`` of :func:`build_parametric` for a problem's rows (:func:`scaled_matrix`)."""
    c = scaled_matrix(blocks, length_scale)
    return np.concatenate([c.ravel(order="F"), [kappa]])


def parametric_nlp(spec: Spec, blocks: list[RowBlock], x: ca.MX, g: ca.MX) -> NLP:
    """The :class:`NLP` record (bounds, labels) of a problem solved with :func:`build_parametric`'s graph."""
    opt = spec.options
    n = sum(len(b.labels) for b in blocks)
    lbx, ubx = decision_bounds(spec)
    return NLP(x=x, f=-x[MU], g=g, lbx=lbx, ubx=ubx, lbg=np.concatenate([np.full(n, -np.inf), [1.0]]),
               ubg=np.concatenate([np.full(n, -opt.margin), [1.0]]),
               labels=tuple(lab for b in blocks for lab in b.labels),
               families=tuple(b.family for b in blocks for _ in b.labels), n_rows=n,
               kappa=opt.min_eigenvalue, v0=tuple(float(v) for v in scaled_v0(spec.v0, spec.length_scale)),
               length_scale=spec.length_scale)
