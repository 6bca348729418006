"""Benchmark of `admsel solve --guarantee insertion`: where the time goes, and the CLI wall time.

    .venv/bin/python benchmarks/insertion.py [SPEC] [--repeat N]

Stages: the certified set (initial set and its landing check, the enumeration up to Theta, the
measure, the funnel), the rows and no-jam pieces, the NLP and its IPOPT object, the multistart,
the sampled rigid check; then the whole CLI in a fresh process. Prints figures; asserts nothing.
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

from admsel.insertion import check_insertion, insertion_rows
from admsel.nlp import MU, build_nlp, l_to_a
from admsel.solve import DEFAULT_IPOPT, make_solver, solve

import admsel

ROOT = Path(__file__).resolve().parents[1]


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("spec", nargs="?", default=str(ROOT / "problems" / "peg.yaml"))
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    problem = admsel.load(args.spec)
    spec = problem.spec
    stages: dict[str, list[float]] = {"certified set": [], "rows + pieces": [], "NLP": [], "IPOPT object": []}
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        cert = problem.certified()
        t1 = time.perf_counter()
        blocks, _, pieces = insertion_rows(cert.spec, cert.measure)
        t2 = time.perf_counter()
        nlp = build_nlp(cert.spec, blocks, [(p.label, p.gens) for p in pieces])
        t3 = time.perf_counter()
        make_solver(nlp, DEFAULT_IPOPT)
        t4 = time.perf_counter()
        for k, dt in zip(stages, (t1 - t0, t2 - t1, t3 - t2, t4 - t3)):
            stages[k].append(dt)
    print(f"spec                 {args.spec}: {len(cert.spec.states)} certified states, {nlp.n_rows} rows, "
          f"{len(pieces)} no-jam pieces, {nlp.x.shape[0]} variables")
    for k, v in stages.items():
        print(f"{k:<20} {statistics.median(v) * 1e3:8.1f} ms (median of {args.repeat})")
    sol = solve(nlp, blocks, n_starts=8, eps=spec.options.epsilon_diag)
    per = [s.time_s for s in sol.starts]
    its = [s.iterations for s in sol.starts]
    print(f"IPOPT per start      mean {statistics.mean(per) * 1e3:7.1f} ms, max {max(per) * 1e3:7.1f} ms "
          f"over {len(per)} starts ({min(its)}-{max(its)} iterations); mu_M {sol.x[MU]:.6f}")
    t0 = time.perf_counter()
    res = check_insertion(cert.spec, cert.measure, l_to_a(sol.x), float(sol.x[MU]))
    print(f"sampled check        {time.perf_counter() - t0:8.2f} s ({sum(r.samples for r in res)} samples)")
    walls = []
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            subprocess.run([sys.executable, "-m", "admsel.cli", "solve", args.spec, "--guarantee", "insertion",
                            "-o", str(Path(tmp) / "r.json"), "--quiet"], check=False)
            walls.append(time.perf_counter() - t0)
    peak_kib = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    print(f"CLI wall time        {statistics.median(walls):8.2f} s (median of {args.repeat}; 8 starts, "
          f"sampled check included; target 15 s)")
    print(f"CLI peak memory      {peak_kib / 1024:8.1f} MiB (max RSS of the child processes)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
