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

from admsel.exact import check_one_point
from admsel.spec import load_spec

ROOT = Path(__file__).resolve().parents[1]


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=3000)
    args = ap.parse_args()
    spec = load_spec(ROOT / "problems" / "peg.yaml")
    chamfers = [s for s in spec.states if s.name in ("left_chamfer", "right_chamfer")]
    rng = np.random.default_rng(1)
    reducing, grows = 0, Counter()
    for _ in range(args.samples):
        g = rng.standard_normal((3, 3))
        a = g @ g.T + 1e-3 * np.eye(3)
        a /= np.trace(a)
        res = [check_one_point(spec, st, a, 1e-9, n_theta=7, n_delta=5, n_mu=1) for st in chamfers]
        if all(r.violations == 0 for r in res):
            reducing += 1
            grows[", ".join(r.state for r in res if r.tilt_grows) or "none"] += 1
    print(f"{reducing} of {args.samples} random admittances reduce every error on both chamfers (mu = 0)")
    for k, v in grows.most_common():
        print(f"  tilt grows at theta_M on: {k}: {v}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
