"""Benchmark of a solve over a tolerance box against the nominal drawing's.

    .venv/bin/python benchmarks/tolerances.py [SPEC] [--repeat N] [--no-jam | --insertion]

Solves SPEC (default problems/peg-tolerances.yaml, which has a `tolerances:` block) and the same
spec without the block, each N times (default 3) in a fresh process, and prints the median wall
time, the report's own timing (build, IPOPT, check), the rows and mu_M of each. The box's solve
also enumerates the states at the nominal drawing, at every corner and at four interior
geometries (the union, docs/conditions.md section 8): that is most of the difference. With
``--insertion`` the whole-insertion guarantee (docs/insertion.md, "Over a tolerance box"), whose
box solve also checks the landing at a 3-point grid of the box and samples every corner with its
own states. Asserts nothing; exit 1 if a run failed to write its report.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]


def run(spec: Path, out: Path, flags: list[str]) -> tuple[float, dict | None]:
    """One `admsel solve` in a fresh process: its wall time and its report (None if it wrote none)."""
    out.unlink(missing_ok=True)
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "admsel.cli", "solve", str(spec), "-o", str(out), "--quiet", *flags],
                   check=False)
    wall = time.perf_counter() - t0
    return wall, (json.loads(out.read_text()) if out.exists() else None)


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("spec", nargs="?", default=str(ROOT / "problems" / "peg-tolerances.yaml"))
    ap.add_argument("--repeat", type=int, default=3)
    how = ap.add_mutually_exclusive_group()
    how.add_argument("--no-jam", action="store_true")
    how.add_argument("--insertion", action="store_true", help="--guarantee insertion")
    args = ap.parse_args()
    flags = ["--no-jam"] if args.no_jam else ["--guarantee", "insertion"] if args.insertion else []
    code = 0
    with tempfile.TemporaryDirectory() as tmp:
        doc = yaml.safe_load(Path(args.spec).read_text())
        doc.pop("tolerances", None)
        nominal = Path(tmp) / "nominal.yaml"
        nominal.write_text(yaml.safe_dump(doc, sort_keys=False))
        print(f"{'spec':<12} {'wall (median)':>14} {'build':>7} {'IPOPT':>7} {'check':>7} {'rows':>6} {'mu_M':>9}")
        for label, spec in (("box", Path(args.spec)), ("nominal", nominal)):
            walls, rep = [], None
            for _ in range(args.repeat):
                wall, rep = run(spec, Path(tmp) / f"{label}.json", flags)
                walls.append(wall)
            if rep is None:
                print(f"{label:<12} no report")
                code = 1
                continue
            t = rep["timing"]
            print(f"{label:<12} {statistics.median(walls):>13.1f}s {t['build_s']:>6.2f}s {t['ipopt_s']:>6.2f}s "
                  f"{t['exact_check_s']:>6.2f}s {rep['constraints']['total']:>6} {rep['mu_M']:>9.6f}")
    return code


if __name__ == "__main__":
    sys.exit(main())
