"""Benchmark of `admsel solve --conditions printed`: row build, NLP rows per expansion cap, IPOPT with branch rounds.

    .venv/bin/python benchmarks/printed.py [SPEC] [--caps 2,8,32] [--starts N]

For each expansion cap (the conjunctive expansions per printed inequality beyond which the
active branch stands for it; :data:`admsel.printed.EXPAND_CAP` is the default) it prints the
NLP's rows at the first start, the solve time, the rounds per start and the mu_M each start
settles at, with the sub-box repair (the literal peg is infeasible without a solve). Prints
figures; asserts nothing.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import numpy as np

from admsel.conditions import monomials, sym_vec
from admsel.nlp import MU, l_to_a
from admsel.guarantee import printed_repair
from admsel.printed import EXPAND_CAP, census, expanded_forms, printed_rows
from admsel.solve import printed_starts, solve_branches

import admsel

ROOT = Path(__file__).resolve().parents[1]


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("spec", nargs="?", default=str(ROOT / "problems" / "peg.yaml"))
    ap.add_argument("--caps", default=f"{EXPAND_CAP},8,32")
    ap.add_argument("--starts", type=int, default=8)
    args = ap.parse_args()
    spec = admsel.load(args.spec).expanded().spec
    builds = []
    for _ in range(3):
        t0 = time.perf_counter()
        rep, _ = printed_repair(spec)
        rows, _ = printed_rows(rep)
        builds.append(time.perf_counter() - t0)
    print(f"spec                 {args.spec}: {census(rows)['total']} printed inequalities (sub-box repair)")
    print(f"build printed rows   {statistics.median(builds) * 1e3:8.1f} ms (median of 3)")
    kappa = spec.options.min_eigenvalue
    _, x0 = printed_starts(args.starts, 0, kappa)[0]
    z0 = np.array(monomials(sym_vec(l_to_a(x0, kappa)), float(x0[MU])))
    for cap in (int(c) for c in args.caps.split(",")):
        t0 = time.perf_counter()
        forms, _ = expanded_forms(rows, z0, cap)
        t_exp = time.perf_counter() - t0
        t0 = time.perf_counter()
        sol, rounds = solve_branches(rep, rows, n_starts=args.starts, expand_cap=cap)
        wall = time.perf_counter() - t0
        mus = sorted({round(s.value, 4) for s in sol.starts if s.value is not None})
        print(f"cap {cap:4d}             {len(forms):5d} NLP rows at the first start (expanded in "
              f"{t_exp * 1e3:.0f} ms); {wall:6.1f} s for {args.starts} starts, rounds {rounds}; "
              f"mu_M {sol.status} {sol.starts and max((s.value or 0) for s in sol.starts if s.verified):.6f}; "
              f"starts settle at {mus}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
