"""Brute force behind README's "Tilt invariance": random admittances, exact conditions, no friction.

    .venv/bin/python scripts/tilt_conflict.py [--samples N]

For N random SPD admittances (trace 1, seed 1) it samples the peg's two chamfer states exactly
(eq. (7), 7 x 5 grid, mu = 0) and counts those that reduce every feature point's error on both,
and among them on which chamfers the tilt still grows at |theta| = theta_M.
"""

from __future__ import annotations

import argparse
from collections import Counter
from pathlib import Path

import numpy as np

import admsel

ROOT = Path(__file__).resolve().parents[1]


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=3000)
    args = ap.parse_args()
    peg = admsel.load(ROOT / "problems" / "peg.yaml")
    chamfers = ("left_chamfer", "right_chamfer")
    rng = np.random.default_rng(1)
    reducing, grows = 0, Counter()
    for _ in range(args.samples):
        g = rng.standard_normal((3, 3))
        a = g @ g.T + 1e-3 * np.eye(3)
        a /= np.trace(a)
        v = peg.verify(a, 1e-9, model="sliding", grid=(7, 5, 1), states=chamfers)
        if v.passed:
            reducing += 1
            grows[", ".join(s["state"] for s in v["states"] if s["tilt_grows_at_theta_max"]) or "none"] += 1
    print(f"{reducing} of {args.samples} random admittances reduce every error on both chamfers (mu = 0)")
    for k, v in grows.most_common():
        print(f"  tilt grows at theta_M on: {k}: {v}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
