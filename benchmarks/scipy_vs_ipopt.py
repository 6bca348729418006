"""The max-mu_M problem as a user without admsel would solve it: scipy.optimize on numpy constraints.

    .venv/bin/pip install scipy   (or: pip install -e '.[bench]')
    .venv/bin/python benchmarks/scipy_vs_ipopt.py [--starts N] [--warm]

Same rows (the certificate rows of problems/peg.yaml, evaluated with numpy), same variables
(L, mu), same starts; SLSQP and trust-constr get the exact gradient of the objective and the
exact constraint Jacobian (analytic, numpy), which is the fair comparison. Prints time and mu_M
per start and the ratio per solve; asserts nothing.

``--warm`` measures the solve a sweep makes most: the generator peg (problems/peg-family.yaml) at
theta_M = 5 deg, every method started from IPOPT's optimum at 4.9 deg (the warm start of a sweep
with a 0.1 deg step), instead of the cold starts.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from scipy.optimize import Bounds, NonlinearConstraint, minimize

from admsel.conditions import build_rows, monomials, sym_vec
from admsel.rows import PAIRS
from admsel.nlp import L_INDEX, MU, build_nlp
from admsel.solve import make_solver, DEFAULT_IPOPT, start_points, verify_point

import admsel

ROOT = Path(__file__).resolve().parents[1]


def _numpy_problem(blocks, margin):
    c = np.concatenate([b.coeffs for b in blocks])

    def a_and_jac(x):
        lm = np.zeros((3, 3))
        for k, (i, j) in enumerate(L_INDEX):
            lm[i, j] = x[k]
        a = lm @ lm.T
        # d a_sym / d L_k: dA = E L^T + L E^T
        da = np.zeros((6, 6))
        for k, (i, j) in enumerate(L_INDEX):
            e = np.zeros((3, 3))
            e[i, j] = 1.0
            d = e @ lm.T + lm @ e.T
            da[:, k] = sym_vec(d)
        return a, da

    def cons(x):
        a, _ = a_and_jac(x)
        z = np.array(monomials(sym_vec(a), x[MU]))
        return np.concatenate([-margin - c @ z, [np.trace(a) - 1.0]])

    def cons_jac(x):
        a, da = a_and_jac(x)
        av = np.array(sym_vec(a))
        mu = x[MU]
        aa = np.array([av[i] * av[j] for i, j in PAIRS])
        daa = np.array([av[i] * da[j] + av[j] * da[i] for i, j in PAIRS])  # (21, 6)
        dz_dl = np.vstack([da, mu * da, daa, mu * daa, mu * mu * daa])  # (75, 6)
        dz_dmu = np.concatenate([np.zeros(6), av, np.zeros(21), aa, 2 * mu * aa])
        jr = -(c @ np.column_stack([dz_dl, dz_dmu]))
        jt = np.concatenate([2 * x[:6], [0.0]])
        return np.vstack([jr, jt])

    return cons, cons_jac


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--starts", type=int, default=8)
    ap.add_argument("--warm", action="store_true", help="warm starts from the 4.9 deg optimum, at 5 deg")
    ap.add_argument("--methods", default="SLSQP,trust-constr", help="scipy methods (comma-separated)")
    args = ap.parse_args()
    if args.warm:
        family = ROOT / "problems" / "peg-family.yaml"
        import yaml

        base = yaml.safe_load(family.read_text())
        spec_prev = admsel.from_document({**base, "theta_max_deg": 4.9}, str(family)).spec
        bl_prev, _ = build_rows(spec_prev)
        nlp_prev = build_nlp(spec_prev, bl_prev)
        r = make_solver(nlp_prev, DEFAULT_IPOPT)(x0=start_points(1, 0)[0][1], lbx=nlp_prev.lbx, ubx=nlp_prev.ubx,
                                                  lbg=nlp_prev.lbg, ubg=nlp_prev.ubg)
        warm = np.array(r["x"]).ravel()
        spec = admsel.from_document({**base, "theta_max_deg": 5.0}, str(family)).spec
        starts = [("warm", warm)] * args.starts
        print(f"warm start: the IPOPT optimum at 4.9 deg (mu_M {warm[MU]:.6f}), solved at 5 deg, {args.starts} repeats")
    else:
        spec = admsel.load(ROOT / "problems" / "peg.yaml").spec
        starts = start_points(args.starts, 0)
    blocks, _ = build_rows(spec)
    nlp = build_nlp(spec, blocks)
    solver = make_solver(nlp, DEFAULT_IPOPT)
    sqp = make_solver(nlp, DEFAULT_IPOPT, "sqp")  # admsel solve --solver sqp
    cons, cons_jac = _numpy_problem(blocks, spec.options.margin)
    lb = np.array([spec.options.epsilon_diag if i == j else -1.0 for i, j in L_INDEX] + [0.0])
    ub = np.array([1.0] * 6 + [spec.options.mu_max])
    n = sum(len(b.labels) for b in blocks)
    nl = NonlinearConstraint(cons, np.concatenate([np.zeros(n), [0.0]]),
                             np.concatenate([np.full(n, np.inf), [0.0]]), jac=cons_jac)
    slsqp_cons = [{"type": "ineq", "fun": lambda x: cons(x)[:-1], "jac": lambda x: cons_jac(x)[:-1]},
                  {"type": "eq", "fun": lambda x: cons(x)[-1:], "jac": lambda x: cons_jac(x)[-1:]}]
    def obj(x):
        return -x[MU]

    def grad(x):
        return -np.eye(7)[MU]

    methods = [m for m in args.methods.split(",") if m]
    totals = {"ipopt": [0.0, []], "admsel sqp": [0.0, []], **{m: [0.0, []] for m in methods}}
    print(f"{'start':>5} {'method':<13} {'time':>8} {'mu_M':>10} {'feasible':>8}")
    for i, (_, x0) in enumerate(starts):
        for name, fn in (("ipopt", solver), ("admsel sqp", sqp)):
            t = time.perf_counter()
            r = fn(x0=x0, lbx=nlp.lbx, ubx=nlp.ubx, lbg=nlp.lbg, ubg=nlp.ubg)
            dt = time.perf_counter() - t
            x = np.array(r["x"]).ravel()
            ok, _ = verify_point(blocks, x, spec.options.epsilon_diag)
            totals[name][0] += dt
            totals[name][1].append(x[MU] if ok else np.nan)
            print(f"{i:>5} {name:<13} {dt:8.3f} {x[MU]:10.6f} {str(ok):>8}")
        for method in methods:
            t = time.perf_counter()
            if method == "SLSQP":
                res = minimize(obj, x0, jac=grad, method="SLSQP", bounds=Bounds(lb, ub), constraints=slsqp_cons,
                               options={"maxiter": 500, "ftol": 1e-10})
            else:
                res = minimize(obj, x0, jac=grad, hess=lambda x: np.zeros((7, 7)), method="trust-constr",
                               bounds=Bounds(lb, ub), constraints=[nl], options={"maxiter": 2000, "gtol": 1e-9})
            dt = time.perf_counter() - t
            ok, _ = verify_point(blocks, res.x, spec.options.epsilon_diag * (1 - 1e-9))
            totals[method][0] += dt
            totals[method][1].append(res.x[MU] if ok else np.nan)
            print(f"{i:>5} {method:<13} {dt:8.3f} {res.x[MU]:10.6f} {str(ok):>8}")
    print()
    t_ip, t_sqp = totals["ipopt"][0], totals["admsel sqp"][0]
    for m, (tt, mus) in totals.items():
        best = np.nanmax(mus) if np.any(np.isfinite(mus)) else float("nan")
        print(f"{m:<13} total {tt:7.2f} s, {tt / args.starts:6.3f} s per solve, best verified mu_M {best:.6f}, "
              f"{int(np.sum(np.isfinite(mus)))}/{args.starts} verified"
              + ("" if m == "ipopt" else f", {tt / t_ip:5.1f}x the IPOPT time")
              + ("" if m in ("ipopt", "admsel sqp") else f", {tt / t_sqp:5.1f}x the admsel sqp time"))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
