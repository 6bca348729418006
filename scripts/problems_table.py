"""The problems table of docs/results.md, from the committed reports in results/.

    .venv/bin/python scripts/problems_table.py

For each problem NAME it reads results/NAME.json (solve, sliding model), results/NAME.verify.json
(rigid) and NAME.verify-sliding.json, results/NAME-nojam.json (solve --no-jam, rigid model) and
NAME-nojam.verify.json; the states are counted from the spec (enumerated again if
``contact_states: auto``). Missing reports are shown as "-". No timing: the table is generated
(scripts/docs_tables.py) and must not change when a solve is re-run.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import admsel

ROOT = Path(__file__).resolve().parents[1]
PROBLEMS = ("peg", "peg-auto", "peg-asymmetric", "hexagon")


def _read(name: str) -> dict | None:
    path = ROOT / "results" / f"{name}.json"
    return json.loads(path.read_text()) if path.exists() else None


def _mu(rep: dict | None) -> str:
    if rep is None:
        return "-"
    if rep.get("mu_M") is None:
        return rep["status"]
    bound = " (at mu_max)" if any("mu" in b for b in rep.get("active_bounds", [])) else ""
    return f"{rep['mu_M']:.6f}{bound}"


def _verified(rep: dict | None) -> str:
    if rep is None:
        return "-"
    return "passed" if rep["passed"] else f"failed ({sum(s['violations'] for s in rep['states'])} of {rep['samples']})"


def main() -> int:
    print("| problem | states (1-pt / 2-pt) | rows | mu_M sliding | verify sliding / rigid | mu_M rigid (--no-jam) "
          "| verify rigid |")
    print("|---|---|---|---|---|---|---|")
    for name in PROBLEMS:
        spec = admsel.load(ROOT / "problems" / f"{name}.yaml").expanded()
        one = sum(len(s.contacts) == 1 for s in spec.states)
        two = len(spec.states) - one
        sl, nj = _read(name), _read(f"{name}-nojam")
        rows = sl["constraints"]["total"] if sl else "-"
        auto = " (auto)" if spec.auto else ""
        print(f"| {name} | {one} / {two}{auto} | {rows} | {_mu(sl)} | {_verified(_read(f'{name}.verify-sliding'))} / "
              f"{_verified(_read(f'{name}.verify'))} | {_mu(nj)} | {_verified(_read(f'{name}-nojam.verify'))} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
