"""Benchmark of `admsel solve`: NLP build time, IPOPT time per start, CLI wall time, peak memory.

    .venv/bin/python benchmarks/solve.py [SPEC] [--repeat N]

Prints figures; asserts nothing (tests never depend on wall time).
"""

from __future__ import annotations

import argparse
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from admsel.conditions import build_rows
from admsel.nlp import build_nlp
from admsel.solve import DEFAULT_IPOPT, make_solver, solve

import admsel

ROOT = Path(__file__).resolve().parents[1]


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("spec", nargs="?", default=str(ROOT / "problems" / "peg.yaml"))
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    spec = admsel.load(args.spec).expanded().spec

    builds, solvers = [], []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        blocks, _ = build_rows(spec)
        nlp = build_nlp(spec, blocks)
        t1 = time.perf_counter()
        make_solver(nlp, DEFAULT_IPOPT)
        builds.append(t1 - t0)
        solvers.append(time.perf_counter() - t1)
    print(f"spec                 {args.spec}: {nlp.n_rows} rows, 7 variables")
    print(f"build rows + NLP     {statistics.median(builds) * 1e3:8.1f} ms (median of {args.repeat})")
    print(f"build IPOPT solver   {statistics.median(solvers) * 1e3:8.1f} ms (nlpsol: derivatives, sparsity)")

    sol = solve(nlp, blocks, n_starts=8, eps=spec.options.epsilon_diag)
    per = [s.time_s for s in sol.starts]
    its = [s.iterations for s in sol.starts]
    print(f"IPOPT per start      mean {statistics.mean(per) * 1e3:7.1f} ms, max {max(per) * 1e3:7.1f} ms "
          f"over {len(per)} starts ({min(its)}-{max(its)} iterations)")

    walls = []
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            subprocess.run([sys.executable, "-m", "admsel.cli", "solve", args.spec, "-o",
                            str(Path(tmp) / "r.json"), "--quiet"], check=False)
            walls.append(time.perf_counter() - t0)
    peak_kib = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    print(f"CLI wall time        {statistics.median(walls):8.2f} s (median of {args.repeat}; 8 starts, "
          f"exact check included)")
    print(f"CLI peak memory      {peak_kib / 1024:8.1f} MiB (max RSS of the child processes)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
