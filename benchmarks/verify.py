"""Benchmark of the exact check (`admsel verify`): samples per second, both models.

    .venv/bin/python benchmarks/verify.py

Prints figures; asserts nothing. Target: at least 10^6 exact samples in under 10 s on 2 cores.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np

import admsel

ROOT = Path(__file__).resolve().parents[1]


def main() -> int:
    peg = admsel.load(ROOT / "problems" / "peg.yaml")
    rep = json.loads((ROOT / "results" / "peg.json").read_text())
    a, mu = np.array(rep["A"]), rep["mu_M"]
    for grid in ((41, 41, 11), (57, 57, 15)):
        for model in ("sliding", "rigid"):
            t0 = time.perf_counter()
            res = peg.verify(a, mu, model=model, grid=grid)["states"]
            dt = time.perf_counter() - t0
            n = sum(r["samples"] for r in res)
            print(f"grid {grid[0]}x{grid[1]}x{grid[2]:<3} {model:<8} {n:>9} samples in {dt:6.2f} s "
                  f"= {n / dt / 1e6:5.2f} M samples/s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
