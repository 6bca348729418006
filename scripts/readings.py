"""Solve the peg example under each open reading and print the table of docs/reproduction.md.

    .venv/bin/python scripts/readings.py            # markdown table on stdout

Each row switches one reading away from problems/peg.yaml (the baseline).
"""

from __future__ import annotations

import math
import sys

import admsel

ROOT = __file__.rsplit("/scripts/", 1)[0]


def _problem(doc_kwargs=None, overrides=None, subs=None):
    if doc_kwargs is None:
        p = admsel.load(f"{ROOT}/problems/peg.yaml", overrides)
    else:
        p = admsel.from_document(admsel.peg_in_hole(**doc_kwargs), "<peg_in_hole>", overrides)
    return p.with_sub_boxes(*subs) if subs else p


VARIANTS = [
    ("baseline (problems/peg.yaml)", {}),
    ("R7 two-point delta box = paper (width 1)", {"overrides": {"two_point_delta_box": "paper"}}),
    ("sub-boxes theta x delta = 2 x 2", {"subs": (2, 2)}),
    ("sub-boxes theta x delta = 4 x 4", {"subs": (4, 4)}),
    ("sliding-direction rows off", {"overrides": {"sliding_consistency": "false"}}),
    ("R1 hole depth 1.5 (instead of 3)", {"doc_kwargs": {"depth": 1.5}}),
    ("R1 hole depth 1.0", {"doc_kwargs": {"depth": 1.0}}),
    ("R4 cut-off 0.1 (instead of 0.3)", {"doc_kwargs": {"cut": 0.1}}),
    ("R4 cut-off 0.6", {"doc_kwargs": {"cut": 0.6}}),
    ("R2 chamfer 0.25 wide (face 0.354)", {"doc_kwargs": {"chamfer": 0.25 * math.sqrt(2)}}),
    ("margin 1e-4 (instead of 1e-6)", {"overrides": {"margin": "1e-4"}}),
    ("epsilon_diag 1e-2 (instead of 1e-3)", {"overrides": {"epsilon_diag": "1e-2"}}),
    ("min_eigenvalue 0.01 (A - 0.01 I PSD)", {"overrides": {"min_eigenvalue": "0.01"}}),
    ("min_eigenvalue 0.05", {"overrides": {"min_eigenvalue": "0.05"}}),
    ("min_eigenvalue 0.1", {"overrides": {"min_eigenvalue": "0.1"}}),
]


def main() -> int:
    print("| reading | rows | mu_M (ours) | A (trace 1): A11 A22 A33 A12 A13 A23 | binding families |"
          " paper's A holds up to | limited by | exact check |")
    print("|---|---|---|---|---|---|---|---|")
    for label, kw in VARIANTS:
        rep = _problem(**kw).solve(8).to_dict()
        p = rep["paper"]
        if rep["mu_M"] is None:
            held = "fails at 0" if p["largest_mu_satisfied"] is None else f"{p['largest_mu_satisfied']:.4f}"
            conflict = ", ".join(rep.get("diagnosis", {}).get("slack_needed", {}))
            print(f"| {label} | {rep['constraints']['total']} | {rep['status']} | | conflict: {conflict} | "
                  f"{held} | {p['limited_by'].split('|')[0]}:{p['limited_by'].split('|')[1]} | |")
            continue
        a = rep["A_normalized"]
        ent = " ".join(f"{a[i][j]:.4f}" for i, j in ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)))
        fams = sorted({b.split("|")[0] + ":" + b.split("|")[1] for b in rep["constraints"]["binding"]})
        lim = p["limited_by"].split("|")
        print(f"| {label} | {rep['constraints']['total']} | {rep['mu_M']:.4f} ({rep['status']}) | {ent} | "
              f"{', '.join(fams)} | {p['largest_mu_satisfied']:.4f} | {lim[0]}:{lim[1]} | "
              f"{'passed' if rep['exact_check']['passed'] else 'FAILED'} |")
        sys.stdout.flush()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
