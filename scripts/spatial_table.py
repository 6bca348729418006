"""The 3-D MuJoCo table of docs/spatial.md: success over seeded starts of problems/peg3d.yaml, per A and mu.

    .venv/bin/python scripts/spatial_table.py [TRIALS]     # default 1000; one report per cell, resumable

Each cell is ``admsel simulate problems/peg3d.yaml --A ... --mu MU --engine mujoco --trials TRIALS``
(seed 0: every cell the same starts), written to ``results/spatial/<A>-mu<MU>.json``; a cell whose
report exists with the same number of trials is not run again. Prints the Markdown table.

The admittances: the paper's A (Section VI) lifted to 6x6, the planar whole-insertion optimum
(``results/peg-insertion.json``) lifted, and a remote-centre compliance with that optimum's
compliances (its device reading: lateral, axial, rotational; yaw = rotational) about a centre at the
peg's tip (z = -1.5, the classical RCC's place) rather than the optimum's 13.7 below it.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

import admsel

ROOT = Path(__file__).resolve().parents[1]
SPEC = ROOT / "problems" / "peg3d.yaml"
OUT = ROOT / "results" / "spatial"
MUS = (0.2, 0.5, 0.8)


def admittances() -> dict[str, tuple[str, np.ndarray]]:
    """Name -> (what it is, the 6x6 A)."""
    rep = json.loads((ROOT / "results" / "peg-insertion.json").read_text())
    lat, axial, rot = rep["compliance_center"]["compliances"]
    return {"paper-lifted": ("the paper's A, lifted", admsel.lift_planar(np.array(admsel.PAPER_A))),
            "insertion-lifted": ("results/peg-insertion.json's A, lifted", admsel.lift_planar(np.array(rep["A"]))),
            "rcc-tip": (f"RCC at the tip (lateral {lat:.4g}, axial {axial:.4g}, rotational = yaw {rot:.4g})",
                        admsel.rcc_spatial(lat, rot, axial, rot, -1.5))}


def main(trials: int) -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    rows = []
    for key, (what, a) in admittances().items():
        cells = []
        for mu in MUS:
            out = OUT / f"{key}-mu{mu:g}.json"
            rep = json.loads(out.read_text()) if out.exists() else None
            if rep is None or rep["trials"] != trials:
                rep = admsel.simulate_spatial(SPEC, a.tolist(), mu, trials, seed=0).to_dict()
                rep.pop("versions")
                admsel.write_json(out, rep)
            fails = ", ".join(f"{k} {v}" for k, v in rep["failures"].items()) or "none"
            cells.append(f"{rep['success_rate']:.3f} ({fails})")
        rows.append(f"| {what} | " + " | ".join(cells) + " |")
    print(f"| A ({trials} starts, seed 0) | " + " | ".join(f"mu = {mu:g}" for mu in MUS) + " |")
    print("| --- | " + " | ".join("---" for _ in MUS) + " |")
    print("\n".join(rows))


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 1000)
