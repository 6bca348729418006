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

Device limits (the spec's ``device:`` block, ``--max-condition``, ``--max-force``) add, after every
variable above (x: L, mu_M, the no-jam certificates, the margin variable, then these):

* ``max_condition = C``: 15 variables ``(t, s, w, N1, N2)`` (two lower-triangular factors), 13
  equality rows ``A_s - t I = N1 N1^T``, ``s I - A_s = N2 N2^T``, ``s = w t`` and the bound ``w <= C' = C (1 -
  CONDITION_SAFETY)`` (:func:`condition_rows`): exactly ``cond(A_s) <= C'``, the condition in scaled
  coordinates (:func:`admsel.units.scaled`). The limit is only a bound,
  so one built NLP serves every C (:func:`with_max_condition`, the front);
* ``max_force = F``: the second-order cone certificates of :mod:`admsel.force_rows` (each ``|G z|^2 -
  (c . z)^2 + margin (c . z) <= 0``, with ``c . z >= margin`` among the certificate rows).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import casadi as ca
import numpy as np

from admsel.conditions import RowBlock, monomials, sym_vec
from admsel.device import condition_number
from admsel.rows import ConeBlock
from admsel.spec import Spec
from admsel.units import normalized_blocks, scaled_coeffs, scaled_generators, scaled_v0

L_INDEX = ((0, 0), (1, 0), (1, 1), (2, 0), (2, 1), (2, 2))
Z_MAX = 10.0  # bound on each entry of a no-jam certificate z (with v0 . z >= 1: a scale for the margin)
N_X = len(L_INDEX) + 1
MU = N_X - 1  # index of mu_M in x; no-jam variables (u, y) follow it
N_CONDITION = 3 + 2 * len(L_INDEX)  # t, s, w, N1, N2 of the condition limit
CONDITION_SAFETY = 1e-6  # the NLP bounds cond(A) by C (1 - CONDITION_SAFETY); the numpy re-check by C itself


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
    i_obj: int = MU  # index in x of the maximised variable (mu_M, or the margin variable t)
    length_scale: float = 1.0  # the spec's L: A = S A_s S (admsel.units)
    max_condition: float | None = None  # the device's condition limit C on A_s (None: none)
    i_condition: int = -1  # index in x of the condition limit's t (s, w, N1, N2 follow it); -1: none
    cones: tuple[ConeBlock, ...] = ()  # the force limit's cone certificates, over z(A_s, mu_M)


def l_to_a(x: np.ndarray, kappa: float = 0.0) -> np.ndarray:
    """``A_s = L L^T + kappa I`` from the first six decision variables (numpy): the NLP's scaled admittance."""
    lm = lower_np(x[:len(L_INDEX)])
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


def lower_sx(v) -> ca.SX:
    """The lower-triangular 3x3 matrix of six entries in :data:`L_INDEX` order (CasADi)."""
    m = ca.SX.zeros(3, 3)
    for k, (i, j) in enumerate(L_INDEX):
        m[i, j] = v[k]
    return m


def lower_np(v: np.ndarray) -> np.ndarray:
    """The lower-triangular 3x3 matrix of six entries in :data:`L_INDEX` order (numpy)."""
    m = np.zeros((3, 3))
    for k, (i, j) in enumerate(L_INDEX):
        m[i, j] = v[k]
    return m


def condition_rows(a_sym: ca.SX, y: ca.SX) -> list:
    """The 13 equality rows (each ``= 0``) of a condition limit: ``A - t I = N1 N1^T``, ``s I - A = N2 N2^T``, ``s = w t``.

    ``y = (t, s, w, N1, N2)``, the factors lower triangular (:data:`L_INDEX` order); the limit C is
    the bound ``w <= C`` (:func:`build_nlp`), so the rows do not depend on it. Exact: if the rows hold,
    ``A - t I`` and ``s I - A`` are positive semidefinite, so every eigenvalue of A lies in ``[t, s]``;
    ``s >= lambda_max > 0`` and ``s = w t`` give ``t > 0`` and ``cond(A) <= s / t = w <= C``.
    Conversely, if ``cond(A) <= C``, ``t = lambda_min``, ``s = lambda_max``, ``w = cond(A)`` make both
    matrices positive semidefinite, and every positive semidefinite matrix is ``N N^T`` with N lower
    triangular (:func:`psd_factor`): the rows have a solution within the bound. Every row is a
    quadratic polynomial (no eigenvalue appears), so the limit is smooth, and every matrix in it is
    of the size of A whatever C is.
    """
    t, s, w = y[0], y[1], y[2]
    n1, n2 = lower_sx(y[3:9]), lower_sx(y[9:15])
    eye = ca.SX.eye(3)
    lo = a_sym - t * eye - ca.mtimes(n1, n1.T)
    hi = s * eye - a_sym - ca.mtimes(n2, n2.T)
    return sym_vec(lo) + sym_vec(hi) + [s - w * t]


def psd_factor(m: np.ndarray) -> np.ndarray:
    """A lower-triangular N with ``N N^T = m`` for a symmetric positive semidefinite m (negative eigenvalues clipped).

    From ``m = B B^T`` (``B = V diag(sqrt(lambda))``) and ``B^T = Q R``: ``N = R^T``, diagonal made >= 0.
    """
    lam, vec = np.linalg.eigh(0.5 * (m + m.T))
    b = vec * np.sqrt(np.clip(lam, 0.0, None))
    r = np.linalg.qr(b.T, mode="r")
    n = r.T * np.where(np.diag(r) < 0, -1.0, 1.0)[None, :]
    return n


def blend_to_condition(a: np.ndarray, target: float) -> np.ndarray:
    """``(1 - beta) A + beta trace(A) I / 3`` with the smallest ``beta`` in [0, 1] whose condition is ``<= target``.

    The eigenvalues move linearly toward ``trace(A) / 3``, keeping the trace; ``target >= 1``.
    """
    lam = np.linalg.eigvalsh(a)
    if lam[0] > 0 and lam[-1] <= target * lam[0]:
        return a
    m = np.trace(a) / 3.0
    gap = lam[-1] - target * lam[0]  # > 0
    beta = min(1.0, gap / (gap + (target - 1.0) * m)) if target > 1.0 else 1.0
    return (1.0 - beta) * a + beta * m * np.eye(3)


def condition_start(a: np.ndarray, c: float) -> np.ndarray:
    """Start values ``(t, s, w, N1, N2)`` of :func:`condition_rows` for an A with ``cond(A) <= c``.

    ``w = min(1.1 cond(A), sqrt(cond(A) c))``: just above the start's own condition, within the
    limit, and ``[t, s]`` the eigenvalue interval of A widened by the same factor at both ends, so both
    factors are nonsingular when ``cond(A) < c``. (Close to the start's own condition rather than the
    geometric mean with c: a warm start of the front then needs fewer iterations, 112 + 126 against
    159 + 500 on the peg's insertion from 6310 to 25119 to 1e5.)
    """
    lam = np.linalg.eigvalsh(a)
    k = lam[-1] / lam[0]
    w = float(min(1.1 * k, np.sqrt(k * c))) if k <= c else k
    gamma = float(np.sqrt(w / k))
    t, s = lam[0] / gamma, lam[-1] * gamma
    n1 = psd_factor(a - t * np.eye(3))
    n2 = psd_factor(s * np.eye(3) - a)
    return np.concatenate([[t, s, w], [n1[i, j] for i, j in L_INDEX], [n2[i, j] for i, j in L_INDEX]])


def with_max_condition(nlp: NLP, c: float) -> NLP:
    """The same NLP with another condition limit: only the bound of ``w`` changes (the rows do not depend on C).

    Raises:
        ValueError: the NLP was built without a condition limit.
    """
    if nlp.i_condition < 0:
        raise ValueError("the NLP has no condition limit to change")
    ubx = nlp.ubx.copy()
    ubx[nlp.i_condition + 2] = c * (1.0 - CONDITION_SAFETY)
    return dataclasses.replace(nlp, ubx=ubx, max_condition=c)


def cone_rows_sx(cones: tuple[ConeBlock, ...], z: ca.SX, margin: float) -> list:
    """``|G z|^2 - (c . z)^2 + margin (c . z)`` of every cone row (each must be ``<= 0``)."""
    out = []
    for cb in cones:
        r = ca.mtimes(ca.DM(cb.c), z)
        gx, gy = ca.mtimes(ca.DM(cb.g[:, 0, :]), z), ca.mtimes(ca.DM(cb.g[:, 1, :]), z)
        out.append(gx * gx + gy * gy - r * r + margin * r)
    return out


def device_ok(nlp: NLP, x: np.ndarray) -> bool:
    """The numpy re-check of the device limits at a point: ``cond(A) <= C`` and every force cone strictly inside."""
    a = l_to_a(x, nlp.kappa)
    if nlp.max_condition is not None and not condition_number(a) <= nlp.max_condition:
        return False
    for cb in nlp.cones:
        r, gap = cb.values(a, float(x[MU]))
        if not (np.all(r > 0) and np.all(gap < 0)):
            return False
    return True


def scaled_matrix(blocks: list[RowBlock], length_scale: float) -> np.ndarray:
    """Every row, normalised as a polynomial in A_s, over ``z(A_s, mu)``: the NLP's coefficient matrix (n, 75)."""
    blocks = normalized_blocks(blocks, length_scale)
    return scaled_coeffs(np.concatenate([b.coeffs for b in blocks]), length_scale)


def rows_sx(blocks: list[RowBlock], a_sym: ca.SX, mu: ca.SX, length_scale: float = 1.0) -> ca.SX:
    """The certificate rows as one SX column: ``C_s z(A_s, mu)`` (:func:`scaled_matrix`) for the scaled ``a_sym``."""
    z = ca.vertcat(*monomials(sym_vec(a_sym), mu))
    return ca.mtimes(ca.DM(scaled_matrix(blocks, length_scale)), z)


def build_nlp(spec: Spec, blocks: list[RowBlock], nojam: list | None = None,
              cones: list[ConeBlock] | None = None) -> NLP:
    """Assemble the NLP of the module docstring from a spec's certificate rows.

    The device limits of ``spec.device`` are imposed too: the condition limit here
    (:func:`condition_rows`), the force limit by ``cones`` (:func:`admsel.force_rows.force_rows`).

    Args:
        spec: the spec (its options, v0, length scale and device limits).
        blocks: the certificate rows (each ``<= -margin``), over ``z(A, mu)`` in the spec's units.
        cones: the force limit's cone certificates (:class:`admsel.rows.ConeBlock`), over ``z(A_s, mu)``
            (:func:`admsel.force_rows.with_force_limit`).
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
    cones = tuple(cones or ())
    ns = len(nojam)
    opt = spec.options
    margin_obj = opt.objective == "margin"
    cond = spec.device.limits().get("max_condition")
    i_margin = N_X + 3 * ns
    i_cond = i_margin + int(margin_obj)
    x = ca.SX.sym("x", i_cond + (N_CONDITION if cond else 0))
    lm = lower_sx(x[:len(L_INDEX)])
    kappa = spec.options.min_eigenvalue
    ell = spec.length_scale
    a_sym = ca.mtimes(lm, lm.T) + kappa * ca.SX.eye(3)
    mu = x[MU]
    rows = rows_sx(blocks, a_sym, mu, ell)
    n = rows.shape[0]
    if margin_obj:  # rows + t <= 0 with t >= margin: the same bound as below when t = margin
        rows = rows + x[i_margin]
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
    if cond:
        eq = condition_rows(a_sym, x[i_cond:i_cond + N_CONDITION])
        extra += eq
        lb_extra += [0.0] * len(eq)
        ub_extra += [0.0] * len(eq)
        labels += [f"condition|{side}|A{i + 1}{j + 1}" for side in ("A-tI", "sI-A") for i, j in L_INDEX]
        labels.append("condition|s=wt")
        families += ["condition"] * len(eq)
    if cones:
        z = ca.vertcat(*monomials(sym_vec(a_sym), mu))
        cr = cone_rows_sx(cones, z, opt.margin)
        extra += cr
        n_c = sum(len(cb.labels) for cb in cones)
        lb_extra += [-np.inf] * n_c
        ub_extra += [0.0] * n_c
        labels += [f"{lab}|cone" for cb in cones for lab in cb.labels]
        families += [cb.family for cb in cones for _ in cb.labels]
    g = ca.vertcat(rows, *extra, ca.trace(a_sym))
    lbx, ubx = decision_bounds(spec, 3 * ns)
    lbg = np.concatenate([np.full(n, -np.inf), lb_extra, [1.0]])
    ubg = np.concatenate([np.full(n, -opt.margin), ub_extra, [1.0]])
    i_obj = MU
    if margin_obj:
        ubx[MU] = 0.0  # mu_M = 0: frictionless
        lbx, ubx = np.append(lbx, opt.margin), np.append(ubx, np.inf)
        ubg[:n] = 0.0
        i_obj = i_margin
    if cond:  # 0 <= t, s <= 2 and |N_ij| <= 2 (loose: A_s has trace 1, so t <= 1/3, s >= 1/3
        # suffice, and s <= 1 for s = lambda_max); 1 <= w <= C (1 - CONDITION_SAFETY): the limit is a bound
        lbx = np.concatenate([lbx, [0.0, 0.0, 1.0], np.full(N_CONDITION - 3, -2.0)])
        ubx = np.concatenate([ubx, [2.0, 2.0, cond * (1.0 - CONDITION_SAFETY)], np.full(N_CONDITION - 3, 2.0)])
    return NLP(x=x, f=-x[i_obj], g=g, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg, labels=tuple(labels),
               families=tuple(families), n_rows=n, kappa=kappa, n_nojam=ns, v0=tuple(float(v) for v in v0_s),
               nojam_gens=tuple(np.asarray(g) for _, g in nojam) if ns else None,
               objective=opt.objective, i_obj=i_obj, length_scale=ell, max_condition=cond,
               i_condition=i_cond if cond else -1, cones=cones)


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
