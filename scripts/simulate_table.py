"""The simulation table of README: five admittances, four frictions, 1000 trials each.

    .venv/bin/python scripts/simulate_table.py [--trials N]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from admsel.simulate import simulate
from admsel.spec import load_spec

ROOT = Path(__file__).resolve().parents[1]
PAPER_A = [[24.2029, -1.6472, -2.6031], [-1.6472, 35.7328, 0.0004], [-2.6031, 0.0004, 0.5331]]


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--trials", type=int, default=1000)
    args = ap.parse_args()
    spec = load_spec(ROOT / "problems" / "peg.yaml")
    admittances = {
        "ours (sliding, mu_M 1.843)": np.array(json.loads((ROOT / "results" / "peg.json").read_text())["A"]),
        "ours (--no-jam, mu_M 1.085)": np.array(json.loads((ROOT / "results" / "peg-nojam.json").read_text())["A"]),
        "paper": np.array(PAPER_A),
        "identity": np.eye(3),
        "diagonal diag(1, 1, 0.1)": np.diag([1.0, 1.0, 0.1]),
    }
    mus = (0.2, 0.5, 0.8314, 1.0)
    print("| A | " + " | ".join(f"mu = {m}" for m in mus) + " |")
    print("|---|" + "---|" * len(mus))
    for name, a in admittances.items():
        cells = []
        for mu in mus:
            r = simulate(spec, a / np.trace(a), mu, trials=args.trials, seed=0)
            fails = ", ".join(f"{k} {v}" for k, v in r["failures"].items())
            cells.append(f"{r['success_rate']:.3f}" + (f" ({fails})" if fails else "")
                         + f"; tilt > theta_M: {r['left_theta_box']}")
        print(f"| {name} | " + " | ".join(cells) + " |", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
