"""IPOPT on the max-mu_M NLP: a deterministic start plus a seeded multistart, every start kept.

A solver's answer is a claim: each start's point is re-checked with plain numpy
(:func:`admsel.rows.rows_numpy`, independent of the CasADi graph) before it can be called
feasible, and the best verified point is the answer; :mod:`admsel.exact` then samples eq. (7).
"""

from __future__ import annotations

import signal
import threading
import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from admsel.device import condition_number
from admsel.nlp import (CONDITION_SAFETY, L_INDEX, MU, NLP, Z_MAX, a_to_x, blend_to_condition, build_parametric,
                        condition_start, decision_bounds, device_ok, l_to_a, nojam_rows_numpy)
from admsel.paper import paper_a_normalized
from admsel.printed import expanded_forms, printed_values
from admsel.rows import RowBlock, monomials, rows_numpy, sym_vec
from admsel.units import unscaled

DEFAULT_IPOPT: dict[str, object] = {
    "tol": 1e-10,
    "acceptable_tol": 1e-8,
    "constr_viol_tol": 1e-10,
    "max_iter": 500,
    "max_wall_time": 30.0,
    "mu_strategy": "adaptive",
    "linear_solver": "mumps",
    "print_level": 0,
    "sb": "yes",
}

# The alternative backend (``--solver sqp``): CasADi's SQP method with the active-set QP solver
# qpOASES and a BFGS Hessian (the exact Hessian is indefinite here, which a convex QP cannot take).
# On the peg it reaches the IPOPT optimum from every start at about a quarter of the time
# (benchmarks/scipy_vs_ipopt.py); IPOPT stays the default.
SQP_OPTIONS: dict[str, object] = {
    "qpsol": "qpoases",
    "qpsol_options": {"printLevel": "none", "error_on_fail": False},
    "hessian_approximation": "limited-memory",
    "max_iter": 300,
    "tol_pr": 1e-10,
    "tol_du": 1e-10,
    "print_header": False,
    "print_iteration": False,
    "print_status": False,
}
SOLVERS = ("ipopt", "sqp")  # the NLP methods of --solver

_STATUS = {
    "Solve_Succeeded": "optimal",
    "Search_Direction_Becomes_Too_Small": "inaccurate",
    "Solved_To_Acceptable_Level": "inaccurate",
    "Infeasible_Problem_Detected": "infeasible",
    "Maximum_Iterations_Exceeded": "limit",
    "Maximum_CpuTime_Exceeded": "limit",
    "Maximum_WallTime_Exceeded": "limit",
    "Maximum_WallTime_Exceeded_": "limit",
}
STATUSES = ("optimal", "inaccurate", "infeasible", "limit", "error")


@dataclass
class Start:
    """One start's outcome."""

    index: int
    kind: str  # "default" or "random"
    status: str
    ipopt_status: str
    mu_M: float | None
    iterations: int
    time_s: float
    max_row: float | None  # largest certificate row at the returned point (numpy)
    verified: bool = False  # the numpy re-check passed
    x: np.ndarray | None = field(default=None, repr=False)
    value: float | None = None  # the maximised quantity: mu_M, or (objective margin) -max_row

    @staticmethod
    def objective_value(nlp: NLP, x: np.ndarray, max_row: float) -> float:
        """What the start achieved: mu_M, or for the margin objective the re-checked margin ``-max_row``.

        The margin is taken from the numpy rows, not from IPOPT's ``t``: every row is then
        ``<= -value`` by construction.
        """
        return -max_row if nlp.objective == "margin" else float(x[MU])


@dataclass
class Solution:
    """Best verified start and every start."""

    status: str
    x: np.ndarray | None
    starts: list[Start]
    options: dict
    build_time_s: float
    solver_time_s: float
    kappa: float = 0.0  # A_s = L L^T + kappa I (the spec's min_eigenvalue)
    length_scale: float = 1.0  # A = S A_s S (admsel.units)

    @property
    def a(self) -> np.ndarray | None:
        """The admittance of the best point in the spec's units (``A = S A_s S``, trace(A_s) = 1), or None."""
        return None if self.x is None else unscaled(l_to_a(self.x, self.kappa), self.length_scale)

    @property
    def mu(self) -> float | None:
        """mu_M of the best point, or None."""
        return None if self.x is None else float(self.x[MU])

    @property
    def best(self) -> Start | None:
        """The start whose point is the answer, or None."""
        return next((s for s in self.starts if s.x is self.x), None) if self.x is not None else None


def best_of(starts: list[Start], options: dict, build: float, solver_time: float, kappa: float,
            length_scale: float = 1.0) -> Solution:
    """The solution of a multistart: the best verified start, or the status that explains why there is none.

    The largest verified value (mu_M, or the margin); among starts within 1e-7 of it an optimal
    one, then the first (deterministic).
    """
    verified = [s for s in starts if s.verified]
    if not starts:
        return Solution("error", None, starts, options, build, solver_time, kappa, length_scale)
    if not verified:
        worst_first = sorted(starts, key=lambda s: STATUSES.index(s.status))
        status = "infeasible" if any(s.status == "infeasible" for s in starts) else worst_first[-1].status
        return Solution("error" if status == "optimal" else status, None, starts, options, build, solver_time,
                        kappa, length_scale)
    top = max(s.value for s in verified)
    near = [s for s in verified if s.value >= top - 1e-7 * max(1.0, abs(top))]
    best = next((s for s in near if s.status == "optimal"), near[0])
    status = best.status if best.status in ("optimal", "limit") else "inaccurate"
    return Solution(status, best.x, starts, options, build, solver_time, kappa, length_scale)


def start_points(n: int, seed: int, mu0: float = 0.0, kappa: float = 0.0) -> list[tuple[str, np.ndarray]]:
    """The deterministic start ``A_s = I/3`` then ``n - 1`` seeded random SPD starts (trace 1); none for n = 0."""
    if n <= 0:
        return []
    pts = [("default", a_to_x(np.eye(3), mu0, kappa))]
    rng = np.random.default_rng(seed)
    for _ in range(max(n - 1, 0)):
        g = rng.standard_normal((3, 3))
        a = g @ g.T + 0.05 * np.eye(3)
        pts.append(("random", a_to_x(a, mu0, kappa)))
    return pts


def make_solver(nlp: NLP, ipopt: dict[str, object], method: str = "ipopt") -> ca.Function:
    """The CasADi nlpsol object for a built NLP: IPOPT (``ipopt``: its options) or ``sqp`` (:data:`SQP_OPTIONS`)."""
    prob = {"x": nlp.x, "f": nlp.f, "g": nlp.g}
    if method == "sqp":
        return ca.nlpsol("admsel_sqp", "sqpmethod", prob, {**SQP_OPTIONS, "print_time": False, "error_on_fail": False})
    opts = {"ipopt": dict(ipopt), "print_time": False, "error_on_fail": False}
    return ca.nlpsol("admsel", "ipopt", prob, opts)


def make_parametric_solver(n_rows: int, ipopt: dict[str, object],
                           slack: bool = False) -> tuple[ca.Function, ca.MX, ca.MX]:
    """IPOPT on :func:`admsel.nlp.build_parametric`'s graph: ``(solver, x, g)``, reusable for any rows."""
    x, p, f, g = build_parametric(n_rows, slack)
    opts = {"ipopt": dict(ipopt), "print_time": False, "error_on_fail": False}
    return ca.nlpsol("admsel_p1" if slack else "admsel_p", "ipopt", {"x": x, "p": p, "f": f, "g": g}, opts), x, g


def call_solver(solver: ca.Function, **args):
    """``solver(**args)``, with a Ctrl-C during it raised as KeyboardInterrupt once the solver returns.

    CasADi catches the interrupt inside IPOPT: the solve stops (``NonIpopt_Exception_Thrown`` or
    ``User_Requested_Stop``) and would be taken for a failed start, the multistart going on. A SIGINT
    handler that notes the signal (and then runs the previous one) tells an interrupt from a failure.
    Off the main thread (a Dask worker's thread) no handler can be installed; the return status still
    tells ``User_Requested_Stop``.
    """
    seen: list[int] = []
    prev = signal.getsignal(signal.SIGINT)
    install = threading.current_thread() is threading.main_thread() and callable(prev)
    if install:
        def note(signum, frame):
            seen.append(signum)
            prev(signum, frame)

        signal.signal(signal.SIGINT, note)
    try:
        res = solver(**args)
    except BaseException:
        if seen:
            raise KeyboardInterrupt from None
        raise
    finally:
        if install:
            signal.signal(signal.SIGINT, prev)
    if seen or str(solver.stats().get("return_status")) == "User_Requested_Stop":
        raise KeyboardInterrupt
    return res


def phase_one(nlp: NLP, solver: ca.Function, p: np.ndarray, starts: list[tuple[str, np.ndarray]]) -> list[float]:
    """Phase 1: from each start, until one succeeds, the smallest ``s`` with every row ``<= -margin + s``.

    Over the same variables and bounds as the max-mu_M problem (A_s = L L^T, trace 1, any mu_M in
    ``[0, mu_max]``), with the slack ``s`` in ``[-1, 1e3]``, started at the start's A with ``s``
    = its largest row + margin + 1 (a feasible start). A minimum ``s < margin`` is a point whose
    rows are all negative: the max-mu_M problem has a verifiable point, and the caller runs the
    usual multistart. If every start's minimum is ``>= margin``, none of them leads to a point
    the numpy re-check could accept, and the caller reports the problem infeasible without
    running the max-mu_M problem from each start (whose restoration phase costs 5-20x a
    feasible solve). Local, like IPOPT's own infeasibility verdict. Returns the minima in start
    order, up to and including the first success. ``solver``: :func:`make_parametric_solver`
    with ``slack=True``; ``p``: :func:`admsel.nlp.parametric_values`.
    """
    margin = -float(nlp.ubg[0]) if nlp.n_rows else 0.0
    lbx, ubx = np.concatenate([nlp.lbx, [-1.0]]), np.concatenate([nlp.ubx, [1e3]])
    n = nlp.n_rows
    c = p[:-1].reshape(-1, n).T if n else np.zeros((0, 0))  # p holds C column-major
    out: list[float] = []
    for _, x0 in starts:
        z = np.array(monomials(sym_vec(l_to_a(x0, nlp.kappa)), float(x0[MU])))
        s0 = min(float((c @ z).max()) + margin + 1.0, 1e3) if n else 1.0
        try:
            res = call_solver(solver, x0=np.concatenate([x0, [s0]]), lbx=lbx, ubx=ubx, lbg=nlp.lbg, ubg=nlp.ubg,
                              p=p)
            val = float(np.array(res["x"]).ravel()[-1])
        except RuntimeError:  # CasADi raises on evaluation failures
            val = np.inf
        out.append(val)
        if val < margin:
            break
    return out


def _nojam_start(nlp: NLP, a: np.ndarray) -> np.ndarray:
    """A no-jam certificate per sample, feasible at ``mu = 0``.

    At mu = 0 the friction cone is spanned by ``wn1, wn2``; ``q = +-(wn1 x wn2)`` is orthogonal
    to it, so ``z = A^-1 q`` scaled to ``v0 . z = 1`` satisfies every row of the certificate.
    """
    v0 = np.array(nlp.v0)
    q = np.cross([g[0, :, 0] for g in nlp.nojam_gens], [g[-1, :, 0] for g in nlp.nojam_gens])
    z = np.linalg.solve(a, q.T).T
    s = z @ v0
    z = z / np.where(np.abs(s) > 1e-12, s, 1.0)[:, None]
    return np.clip(z, -Z_MAX, Z_MAX).ravel()


def _extend_start(nlp: NLP, x0: np.ndarray) -> np.ndarray:
    """A start of the whole x from a start ``(L, mu_M)``, or from a warm start that carries its no-jam certificates.

    Appends, in the layout of :func:`admsel.nlp.build_nlp`: the no-jam certificates (the warm
    start's, else :func:`_nojam_start`), the margin variable at its lower bound, and the
    condition limit's ``(t, s, w, N1, N2)`` (:func:`admsel.nlp.condition_start`). Under a condition limit
    C, an A with ``cond(A) > C / 2`` is first blended toward ``I / 3`` to condition ``C / 2``
    (:func:`admsel.nlp.blend_to_condition`; its no-jam certificates are then recomputed).
    """
    base, n_z = np.array(x0[:MU + 1], float), 3 * nlp.n_nojam
    z = np.asarray(x0[MU + 1:MU + 1 + n_z], float) if len(x0) >= MU + 1 + n_z else None
    a = l_to_a(base, nlp.kappa)
    if nlp.max_condition is not None and condition_number(a) > nlp.max_condition / 2:
        a = blend_to_condition(a, max(1.0, nlp.max_condition / 2))
        base = a_to_x(a, float(base[MU]), nlp.kappa)
        a, z = l_to_a(base, nlp.kappa), None
    parts = [base]
    if n_z:
        parts.append(z if z is not None else _nojam_start(nlp, a))
    if nlp.objective == "margin":  # the margin variable t at its lower bound
        parts.append(nlp.lbx[nlp.i_obj:nlp.i_obj + 1])
    if nlp.max_condition is not None:
        parts.append(condition_start(a, nlp.max_condition * (1.0 - CONDITION_SAFETY)))
    return np.concatenate(parts)


def verify_point(blocks: list[RowBlock], x: np.ndarray, eps: float, kappa: float = 0.0,
                 length_scale: float = 1.0) -> tuple[bool, float]:
    """Numpy re-check of a point: A_s SPD, trace(A_s) = 1, every certificate row < 0 at ``A = S A_s S``."""
    a_s = l_to_a(x, kappa)
    ok_pd = bool(np.all(np.linalg.eigvalsh(a_s) > 0)) and all(x[k] >= eps * (1 - 1e-9)
                                                            for k, (i, j) in enumerate(L_INDEX) if i == j)
    rows = rows_numpy(blocks, unscaled(a_s, length_scale), float(x[MU]))
    worst = float(rows.max()) if rows.size else -np.inf
    return bool(ok_pd and abs(np.trace(a_s) - 1.0) < 1e-8 and worst < 0.0), worst


def solve(nlp: NLP, blocks: list[RowBlock], *, n_starts: int = 8, seed: int = 0,
          ipopt_options: dict[str, object] | None = None, eps: float = 1e-3,
          extra_starts: list[np.ndarray] | None = None, solver: ca.Function | None = None,
          p: np.ndarray | None = None, method: str = "ipopt") -> Solution:
    """Run every start (``extra_starts`` first, e.g. a warm start) and keep the best verified one.

    ``solver`` and ``p``: a prebuilt parametric IPOPT object (:func:`admsel.nlp.build_parametric`,
    built with the same options) and this problem's parameter vector; by default the solver is
    built here from ``nlp`` with ``method`` (``ipopt`` or ``sqp``, :func:`make_solver`).
    """
    ipopt = {**DEFAULT_IPOPT, **(ipopt_options or {})}
    t0 = time.perf_counter()
    if solver is None:
        solver = make_solver(nlp, ipopt, method)
    call = {} if p is None else {"p": p}
    build = time.perf_counter() - t0
    starts: list[Start] = []
    t1 = time.perf_counter()
    pts = [("warm", x) for x in (extra_starts or [])] + start_points(n_starts, seed, kappa=nlp.kappa)
    for i, (kind, x0) in enumerate(pts):
        ts = time.perf_counter()
        x0 = _extend_start(nlp, x0)
        try:
            res = call_solver(solver, x0=x0, lbx=nlp.lbx, ubx=nlp.ubx, lbg=nlp.lbg, ubg=nlp.ubg, **call)
            stats = solver.stats()
            ipst = str(stats.get("return_status", "unknown"))
            x = np.array(res["x"]).ravel()
            iters = int(stats.get("iter_count", -1))
        except RuntimeError as err:  # CasADi raises on evaluation failures
            starts.append(Start(i, kind, "error", f"exception: {err}".splitlines()[0], None, 0,
                                time.perf_counter() - ts, None))
            continue
        status = _STATUS.get(ipst, "error")
        ok, worst = verify_point(blocks, x, eps, nlp.kappa, nlp.length_scale)
        if ok and nlp.n_nojam:
            ok = bool(nojam_rows_numpy(nlp, x).max() <= 0.0)
        if ok:
            ok = device_ok(nlp, x)
        if status == "optimal" and not ok:
            status = "inaccurate"
        starts.append(Start(i, kind, status, ipst, float(x[MU]), iters,
                            time.perf_counter() - ts, worst, ok, x, Start.objective_value(nlp, x, worst)))
    return best_of(starts, ipopt, build, time.perf_counter() - t1, nlp.kappa, nlp.length_scale)


def diagnose_infeasible(nlp: NLP, blocks: list[RowBlock], ipopt_options: dict[str, object] | None = None,
                        margin: float = 1e-6) -> dict:
    """Which groups of rows conflict: a relaxation with one slack per (family, state).

    Solves ``min sum(s_g)`` over A_s (trace 1, ``diag(L) >= eps``) at ``mu_M = 0`` subject to every
    row of group ``g`` being ``<= -margin + s_g``, ``s_g >= 0``. The groups whose slack exceeds
    twice the margin (they cannot even reach 0) are reported as needed: together they cannot all
    hold for any admittance, even without friction. Every group's slack is reported too. (A local
    solution of a nonconvex problem: the groups named suffice for a conflict at that point; they
    are not proven to be the only ones.)
    """
    groups: list[str] = []
    gidx: list[int] = []
    for b in blocks:
        key = f"{b.family}|{b.state}"
        if key not in groups:
            groups.append(key)
        gidx += [groups.index(key)] * len(b.labels)
    ng = len(groups)
    x = nlp.x
    s = ca.SX.sym("s", ng)
    rows = nlp.g[: nlp.n_rows]
    sel = np.zeros((nlp.n_rows, ng))
    sel[np.arange(nlp.n_rows), gidx] = 1.0
    g = ca.vertcat(rows - ca.mtimes(ca.DM(sel), s), nlp.g[nlp.n_rows:])
    xs = ca.vertcat(x, s)
    opts = {"ipopt": {**DEFAULT_IPOPT, **(ipopt_options or {})}, "print_time": False, "error_on_fail": False}
    solver = ca.nlpsol("admsel_diag", "ipopt", {"x": xs, "f": ca.sum1(s), "g": g}, opts)
    lbx = np.concatenate([nlp.lbx, np.zeros(ng)])
    ubx = np.concatenate([nlp.ubx, np.full(ng, np.inf)])
    lbx[MU] = ubx[MU] = 0.0
    best = None
    for _, x0 in start_points(4, 1, kappa=nlp.kappa):
        res = call_solver(solver, x0=np.concatenate([_extend_start(nlp, x0), np.ones(ng)]), lbx=lbx, ubx=ubx,
                          lbg=nlp.lbg, ubg=nlp.ubg)
        val = float(res["f"])
        if best is None or val < best[0]:
            best = (val, np.array(res["x"]).ravel())
    slacks = best[1][-ng:]
    order = np.argsort(-slacks, kind="stable")
    needed = {groups[i]: float(slacks[i]) for i in order if slacks[i] > 2 * margin}
    return {"relaxation": "one slack per family|state, mu_M = 0", "total_slack": best[0],
            "slack_needed": needed, "slacks": {groups[i]: float(slacks[i]) for i in order},
            "families": sorted({k.split("|")[0] for k in needed})}


MAX_ROUNDS = 12  # branch re-selections per start of the printed pipeline


def printed_starts(n: int, seed: int, kappa: float = 0.0) -> list[tuple[str, np.ndarray]]:
    """:func:`start_points` with the paper's A (normalised, kind ``paper``) second, in place of the last random one.

    The printed rows are not convex (the ``|.|`` that must be large are sign choices), and their
    local optima differ widely (peg, repaired: 0.516, 0.610, 0.878 from 24 starts); the paper's
    published optimum of these very conditions is the natural start for reproducing them.
    """
    pts = start_points(n, seed, kappa=kappa)
    if n >= 2:
        pts = [pts[0], ("paper", a_to_x(paper_a_normalized(), 0.0, kappa))] + pts[1:-1]
    return pts


def solve_branches(spec, rows, *, n_starts: int = 8, seed: int = 0, ipopt_options: dict[str, object] | None = None,
                   expand_cap: int | None = None) -> tuple[Solution, list[int]]:
    """IPOPT on printed rows (:mod:`admsel.printed`), whose max, min and abs are resolved at each point.

    Per start: expand every printed inequality at the current point into linear forms in ``z``
    (:func:`admsel.printed.expanded_forms`: exact for a max that must be small, the active branch
    of a min or an ``|.|`` that must be large), solve the max-mu_M problem on those forms (a
    parametric IPOPT object of :func:`make_parametric_solver`, rebuilt only when the row count
    outgrows it; spare rows repeat the first one, unbounded), and repeat from IPOPT's answer until the
    forms at the answer are the ones it was solved with (at most :data:`MAX_ROUNDS`). The numpy
    re-check evaluates every printed expression (:func:`admsel.printed.printed_values`),
    independently of the CasADi graph and of the expansion. A start whose branches do not settle
    is reported ``limit`` (kept if its re-check passes). ``expand_cap``: the expansion cap
    (default :data:`admsel.printed.EXPAND_CAP`). Returns the solution and each start's number of
    rounds.
    """
    ipopt = {**DEFAULT_IPOPT, **(ipopt_options or {})}
    opt = spec.options
    kappa = opt.min_eigenvalue
    lbx, ubx = decision_bounds(spec)
    cache: dict[int, ca.Function] = {}
    build = 0.0

    def solver_for(n: int) -> tuple[ca.Function, int]:
        nonlocal build
        cap = 256 * -(-n // 256)
        if cap not in cache:
            t0 = time.perf_counter()
            cache[cap] = make_parametric_solver(cap, ipopt)[0]
            build += time.perf_counter() - t0
        return cache[cap], cap

    def z_of(x: np.ndarray) -> np.ndarray:
        return np.array(monomials(sym_vec(l_to_a(x, kappa)), float(x[MU])))

    def key(c: np.ndarray) -> set:
        return {r.tobytes() for r in np.round(c, 12)}

    starts: list[Start] = []
    rounds_of: list[int] = []
    t1 = time.perf_counter()
    for i, (kind, x0) in enumerate(printed_starts(n_starts, seed, kappa)):
        ts = time.perf_counter()
        x, ipst, iters, rounds, settled = x0, "unknown", 0, 0, False
        try:
            c, _ = expanded_forms(rows, z_of(x), expand_cap)
            while rounds < MAX_ROUNDS:
                solver, cap = solver_for(len(c))
                cp = np.vstack([c, np.repeat(c[:1], cap - len(c), axis=0)])
                res = call_solver(solver, x0=x, lbx=lbx, ubx=ubx,
                                  lbg=np.concatenate([np.full(cap, -np.inf), [1.0]]),
                                  ubg=np.concatenate([np.full(len(c), -opt.margin), np.full(cap - len(c), np.inf),
                                                      [1.0]]),
                             p=np.concatenate([cp.ravel(order="F"), [kappa]]))
                stats = solver.stats()
                ipst = str(stats.get("return_status", "unknown"))
                iters += int(stats.get("iter_count", 0))
                x = np.array(res["x"]).ravel()
                rounds += 1
                c_new, _ = expanded_forms(rows, z_of(x), expand_cap)
                if key(c_new) == key(c):
                    settled = True
                    break
                c = c_new
        except RuntimeError as err:  # CasADi raises on evaluation failures
            starts.append(Start(i, kind, "error", f"exception: {err}".splitlines()[0], None, iters,
                                time.perf_counter() - ts, None))
            rounds_of.append(rounds)
            continue
        status = _STATUS.get(ipst, "error")
        if status == "optimal" and not settled:
            status = "limit"
        a = l_to_a(x, kappa)
        vals = printed_values(rows, z_of(x))
        worst = float(vals.max()) if vals.size else -np.inf
        ok = (bool(np.all(np.linalg.eigvalsh(a) > 0)) and abs(np.trace(a) - 1.0) < 1e-8 and worst < 0.0
              and all(x[k] >= opt.epsilon_diag * (1 - 1e-9) for k, (p, q) in enumerate(L_INDEX) if p == q))
        if status == "optimal" and not ok:
            status = "inaccurate"
        starts.append(Start(i, kind, status, ipst, float(x[MU]), iters, time.perf_counter() - ts, worst, ok, x,
                            float(x[MU])))
        rounds_of.append(rounds)
    return best_of(starts, ipopt, build, time.perf_counter() - t1 - build, kappa), rounds_of
