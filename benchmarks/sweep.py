"""Throughput of `admsel sweep`: points per second with 1 and 2 workers, and warm against cold.

    .venv/bin/python benchmarks/sweep.py [--theta-max 4.6:8.5:100] [--workers 1,2] [--cold]
                                         [--spec SPEC] [--extra-args "..."] [--python PYTHON]

Runs the CLI as a user would (a fresh process, workers spawned, journal written) in a temporary
folder, and prints wall time, points per second and the per-point time split (warm-started points,
IPOPT runs). With --cold it also runs `--chain-length 1` (every point an independent multistart)
and prints the largest difference in mu_M between the two, which is how "warm start does not make
results worse" is checked on a whole grid. Prints figures; asserts nothing.
"""

from __future__ import annotations

import argparse
import json
import shlex
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def run(python: str, spec: str, grid: str, workers: int, extra: list[str], out: Path) -> tuple[float, list[dict]]:
    cmd = [python, "-m", "admsel.cli", "sweep", spec, "--theta-max", grid, "--workers", str(workers),
           "--quiet", "-o", str(out), *extra]
    t0 = time.perf_counter()
    res = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if res.returncode not in (0, 1):
        sys.exit(f"sweep failed ({res.returncode}): {res.stderr.strip()}")
    return wall, json.loads(out.read_text())["points"]


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--spec", default=str(ROOT / "problems" / "peg-family.yaml"))
    ap.add_argument("--theta-max", default="4.6:8.5:100")
    ap.add_argument("--workers", default="1,2")
    ap.add_argument("--cold", action="store_true", help="also run --chain-length 1 and compare mu_M")
    ap.add_argument("--extra-args", default="", help="more sweep flags, e.g. '--exact-grid 41,41,11'")
    ap.add_argument("--python", default=sys.executable, help="interpreter (e.g. another checkout's venv)")
    args = ap.parse_args()
    extra = shlex.split(args.extra_args)
    print(f"grid       --theta-max {args.theta_max} on {args.spec} {' '.join(extra)}")
    with tempfile.TemporaryDirectory() as tmp:
        results = {}
        for w in [int(v) for v in args.workers.split(",")]:
            wall, pts = run(args.python, args.spec, args.theta_max, w, extra, Path(tmp) / f"w{w}.json")
            results[w] = pts
            n = len(pts)
            status = {s: sum(p["status"] == s for p in pts) for s in sorted({p["status"] for p in pts})}
            warm = sum(bool(p.get("warm_start")) for p in pts)
            runs = sum(p.get("ipopt_runs", 0) for p in pts)
            cpu = sum(p["time_s"] for p in pts)
            print(f"workers {w}  {n} points in {wall:6.2f} s = {n / wall:6.2f} points/s; statuses {status}; "
                  f"{warm} warm-started, {runs} IPOPT runs; per point {cpu / n:.3f} s inside the worker")
        if args.cold:
            w = max(results)
            wall, cold = run(args.python, args.spec, args.theta_max, w, [*extra, "--chain-length", "1"],
                             Path(tmp) / "cold.json")
            n = len(cold)
            print(f"cold (--chain-length 1), workers {w}: {n} points in {wall:6.2f} s = {n / wall:6.2f} points/s")
            warm_pts = results[w]
            diffs = [(a["mu_M"] - b["mu_M"], a["theta_M_deg"]) for a, b in zip(warm_pts, cold)
                     if a["mu_M"] is not None and b["mu_M"] is not None]
            same_status = sum(a["status"] == b["status"] for a, b in zip(warm_pts, cold))
            worst = min(diffs) if diffs else (0.0, None)
            print(f"warm - cold mu_M: smallest {worst[0]:+.3e} (at theta_M {worst[1]}), largest "
                  f"{max(diffs)[0] if diffs else 0.0:+.3e}; same status at {same_status}/{n} points")
    return 0


if __name__ == "__main__":
    sys.exit(main())
