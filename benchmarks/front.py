"""Benchmark of `admsel front`: the wall time of the condition front of a spec, per guarantee.

    .venv/bin/python benchmarks/front.py [SPEC] [--max-condition LO:HI:N] [--guarantee instant insertion]

Runs `admsel front SPEC --max-condition LO:HI:N --guarantee G` (default: problems/peg.yaml,
100:100000:6, the instant guarantee then the insertion) in a fresh process each, and prints the
wall time, the points' status, mu_M, condition number and force scale, and whether each point came
from its warm start. Asserts nothing; exit 1 if a run failed to write its front.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def run(spec: str, limits: str, guarantee: str, out: Path) -> tuple[float, dict | None]:
    """One `admsel front` in a fresh process: its wall time and its report (None if it wrote none)."""
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "admsel.cli", "front", spec, "--max-condition", limits, "--guarantee",
                    guarantee, "-o", str(out), "--plot", str(out.with_suffix(".png")), "--quiet"], check=False)
    wall = time.perf_counter() - t0
    return wall, (json.loads(out.read_text()) if out.exists() else None)


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("spec", nargs="?", default=str(ROOT / "problems" / "peg.yaml"))
    ap.add_argument("--max-condition", default="100:100000:6", metavar="LO:HI:N")
    ap.add_argument("--guarantee", nargs="+", default=["instant", "insertion"], choices=("instant", "insertion"))
    args = ap.parse_args()
    code = 0
    with tempfile.TemporaryDirectory() as tmp:
        for g in args.guarantee:
            wall, rep = run(args.spec, args.max_condition, g, Path(tmp) / f"{g}.front.json")
            if rep is None:
                print(f"{g:<10} wall {wall:7.1f} s: no front written")
                code = 1
                continue
            n_opt = sum(p["status"] == "optimal" for p in rep["points"])
            print(f"{g:<10} wall {wall:7.1f} s: admsel front {Path(args.spec).name} --max-condition "
                  f"{args.max_condition}: {n_opt}/{len(rep['points'])} points optimal")
            for p in rep["points"]:
                mu = "-" if p["mu_M"] is None else f"{p['mu_M']:.6f}"
                cond = "-" if p["condition_number"] is None else f"{p['condition_number']:.4g}"
                force = "-" if p["force_scale"] is None else f"{p['force_scale']:.4g}"
                print(f"  max_condition {p['max_condition']:>9.4g}  {p['status']:<10} mu_M {mu:>9}  condition "
                      f"{cond:>8}  force {force:>8}  warm {'yes' if p['warm_start'] else 'no ':<3}  "
                      f"{p['time_s']:6.1f} s")
    return code


if __name__ == "__main__":
    sys.exit(main())
