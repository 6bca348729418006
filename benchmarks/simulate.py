"""Benchmark of `admsel simulate`: trials and trial-steps per second, and the share of the
contact search.

    .venv/bin/python benchmarks/simulate.py

Prints figures; asserts nothing.
"""

from __future__ import annotations

import cProfile
import json
import pstats
import time
from pathlib import Path

import numpy as np

import admsel

ROOT = Path(__file__).resolve().parents[1]


def main() -> int:
    peg = admsel.load(ROOT / "problems" / "peg.yaml")
    a = np.array(json.loads((ROOT / "results" / "peg.json").read_text())["A"])
    for trials in (100, 1000):
        t0 = time.perf_counter()
        r = peg.simulate(a, 0.5, trials=trials, seed=0, trials_detail=True)
        dt = time.perf_counter() - t0
        steps = sum(len(t) for t in r["trajectories"]) / max(len(r["trajectories"]), 1)
        print(f"{trials:5d} trials at mu = 0.5: {dt:6.2f} s, {trials / dt:7.1f} trials/s "
              f"(recorded trials average {steps:.0f} steps)")
    prof = cProfile.Profile()
    prof.runcall(peg.simulate, a, 0.5, trials=100, seed=0)
    st = pstats.Stats(prof)
    total = st.total_tt
    search = sum(v[3] for k, v in st.stats.items() if k[2] == "_contacts")
    print(f"contact search: {search / total:.0%} of the run time (cProfile, 100 trials)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
