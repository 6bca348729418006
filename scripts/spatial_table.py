"""The 3-D MuJoCo table of docs/spatial.md: success over seeded starts of problems/peg3d.yaml, per A and mu.

    .venv/bin/python scripts/spatial_table.py [TRIALS]     # default 1000; one report per cell, resumable

Each cell is ``admsel simulate problems/peg3d.yaml --A ... --mu MU --engine mujoco --trials TRIALS``
(seed 0: every cell the same starts), written to ``results/spatial/<A>-mu<MU>.json``; a cell whose
report exists with the same number of trials and the same A is not run again. Prints the Markdown table.

The admittances: the 3-D solve's optimum (``results/peg3d.json``), the paper's A (Section VI) lifted
to 6x6, the planar whole-insertion optimum (``results/peg-insertion.json``) lifted, and a
remote-centre compliance with that optimum's compliances (its device reading: lateral, axial, rotational; yaw = rotational) about a centre at the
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
    opt3d = json.loads((ROOT / "results" / "peg3d.json").read_text())
    return {"peg3d-optimum": (f"results/peg3d.json's A (the 3-D solve, mu_M {opt3d['mu_M']:.4f})", np.array(opt3d["A"])),
            "paper-lifted": ("the paper's A, lifted", admsel.lift_planar(np.array(admsel.PAPER_A))),
            "insertion-lifted": ("results/peg-insertion.json's A, lifted", admsel.lift_planar(np.array(rep["A"]))),
            "rcc-tip": (f"RCC at the tip (lateral {lat:.4g}, axial {axial:.4g}, rotational = yaw {rot:.4g})",
                        admsel.rcc_spatial(lat, rot, axial, rot, -1.5))}


def same_a(cell_a, a: np.ndarray) -> bool:
    """Whether a cell's A is this A (to 1e-12 of its largest entry: the same JSON, read back)."""
    cell_a = np.asarray(cell_a, float)
    return cell_a.shape == a.shape and bool(np.abs(cell_a - a).max() <= 1e-12 * np.abs(a).max())


def cells(trials: int | None = None):
    """Every cell's report, by admittance: ``{key: (what, [report per mu])}``.

    With ``trials``, a cell whose report is missing or has another number of trials is run (and
    written); without, the committed reports are read as they are (docs_tables: nothing is run).
    """
    OUT.mkdir(parents=True, exist_ok=True)
    out = {}
    for key, (what, a) in admittances().items():
        reps = []
        for mu in MUS:
            path = OUT / f"{key}-mu{mu:g}.json"
            rep = json.loads(path.read_text()) if path.exists() else None
            if rep is not None and not same_a(rep["A"], a):
                rep = None  # a cell of another A (results/peg3d.json solved again, say): stale, run again
            if trials is not None and (rep is None or rep["trials"] != trials):
                rep = admsel.simulate_spatial(SPEC, a.tolist(), mu, trials, seed=0).to_dict()
                rep.pop("versions")  # machine-dependent; the committed cell is the numbers
                rep["spec_file"] = str(SPEC.relative_to(ROOT))  # as the other committed reports name it
                admsel.write_json(path, rep)
            reps.append(rep)
        out[key] = (what, reps)
    return out


def table(trials: int | None = None) -> str:
    """The Markdown table of the cells (:func:`cells`); a cell not yet run reads ``not run``."""
    rows = []
    for what, reps in cells(trials).values():
        row = []
        for rep in reps:
            if rep is None:
                row.append("not run")
                continue
            fails = ", ".join(f"{k} {v}" for k, v in sorted(rep["failures"].items())) or "none"
            row.append(f"{rep['success_rate']:.3f} of {rep['trials']} ({fails})")
        rows.append(f"| {what} | " + " | ".join(row) + " |")
    head = "| A (seeded starts, seed 0) | " + " | ".join(f"success at mu = {mu:g}" for mu in MUS) + " |"
    return "\n".join([head, "| --- | " + " | ".join("---" for _ in MUS) + " |", *rows]) + "\n"


if __name__ == "__main__":
    print(table(int(sys.argv[1]) if len(sys.argv) > 1 else 1000), end="")
