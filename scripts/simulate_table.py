"""The simulation tables of README and docs/insertion.md, 1000 trials per cell (seed 0).

    .venv/bin/python scripts/simulate_table.py [--trials N] [--only compare|insertion] [--print]

1. *compare*: the peg, eleven admittances, mu in {0.2, 0.5, 0.8314, 1.0} at every contact, with each
   A's condition number (of A_scaled) and largest contact force per unit speed at mu = 0.8314 over
   the spec's hand-written states (``force_scale``, rigid model): the insertion optimum (the
   default: the tube, condition <= 1000), the tube's at condition <= 250, the one without the
   limit (the V-measure, as it was committed before the tube), the instant optima (--no-jam and sliding), the paper's A, the printed
   pipeline's optima (sub-box repair; F2p of (13) and of eq. (11)), a remote-centre
   compliance after Whitney (centre at the tip, the best of a small grid at mu = 0.5 on 300 trials
   of another seed), the identity and diag(1, 1, 0.1);
2. *insertion*: each problem's insertion optimum at mu in {0.2, 0.5, mu_M}, equal frictions and
   spread frictions (every fixture edge and corner its own, uniform in [0, mu]); a problem whose
   insertion report is not optimal is left out.

Every trial starts in the spec's initial set (the insertion report's). Writes
results/simulate_table.json (every cell: success rate, failures, largest tilt) and prints the
tables as markdown.
"""

from __future__ import annotations

import argparse
import json
import time
from itertools import product
from pathlib import Path

import numpy as np

import admsel

ROOT = Path(__file__).resolve().parents[1]
PAPER_A = [[24.2029, -1.6472, -2.6031], [-1.6472, 35.7328, 0.0004], [-2.6031, 0.0004, 0.5331]]
MUS = (0.2, 0.5, 0.8314, 1.0)
L_TIP = 1.5  # the peg's tip is 1.5 below its body origin


def rcc(ax: float, ay: float, at: float, length: float = L_TIP) -> np.ndarray:
    """A remote-centre compliance with its centre on the body's y axis, ``length`` below the origin (Whitney)."""
    return np.array([[ax + length**2 * at, 0.0, -length * at], [0.0, ay, 0.0], [-length * at, 0.0, at]])


def best_rcc(spec, initial) -> tuple[np.ndarray, dict]:
    """The best of a small grid of tip-centred compliances: success at mu = 0.5, 300 trials, seed 1."""
    best = None
    for ay, at in product((0.01, 0.1, 1.0), (0.01, 0.1, 1.0)):
        a = rcc(1.0, ay, at)
        r = spec.simulate(a / np.trace(a), 0.5, trials=300, seed=1, initial=initial, record=0)
        if best is None or r["success_rate"] > best[0]:
            best = (r["success_rate"], a, {"a_x": 1.0, "a_y": ay, "a_t": at, "L": L_TIP,
                                           "success_at_0.5_300_trials_seed_1": r["success_rate"]})
    return best[1], best[2]


def cell(spec, a, mu, trials, initial, spread=False) -> dict:
    t0 = time.perf_counter()
    r = spec.simulate(a / np.trace(a), mu, trials=trials, seed=0, initial=initial, mu_spread=spread, record=0)
    return {"success_rate": r["success_rate"], "failures": r["failures"], "max_tilt_deg": r["max_tilt_deg"],
            "time_s": time.perf_counter() - t0}


def device_figures(spec, a: np.ndarray) -> dict:
    """``condition`` (of A_scaled) and ``force`` (``force_scale.max_force`` at mu = 0.8314, rigid model)."""
    return {"condition": admsel.condition_number(a, spec.spec.length_scale),
            "force": spec.force_scale(a, 0.8314, "rigid")["max_force"]}


def row_line(name: str, row: dict) -> str:
    dev = f"{row['condition']:.3g} | {row['force']:.3g}" if "condition" in row else "- | -"
    return f"| {name} | {dev} | " + " | ".join(fmt(row[str(m)]) for m in MUS) + " |"


def fmt(c: dict) -> str:
    fails = ", ".join(f"{k} {v}" for k, v in c["failures"].items())
    return f"{c['success_rate']:.3f}" + (f" ({fails})" if fails else "")


def print_tables(out: dict) -> None:
    """The two markdown tables of a results/simulate_table.json."""
    if "compare" in out:
        print("| A | condition | force | " + " | ".join(f"mu = {m}" for m in MUS) + " |")
        print("|---|---|---|" + "---|" * len(MUS))
        for name, row in out["compare"]["rows"].items():
            print(row_line(name, row))
    if "insertion" in out:
        keys = ("0.2", "0.5", "mu_M", "0.2 spread", "0.5 spread", "mu_M spread")
        print("\n| problem | mu_M | " + " | ".join(keys) + " |")
        print("|---|---|" + "---|" * len(keys))
        for name, t in out["insertion"].items():
            print(f"| {name} | {t['mu_M']:.4f} | " + " | ".join(fmt(t["cells"][k]) for k in keys) + " |")


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--trials", type=int, default=1000)
    ap.add_argument("--only", choices=("compare", "insertion"))
    ap.add_argument("--print", dest="print_only", action="store_true",
                    help="print the tables from the committed results/simulate_table.json, run nothing")
    args = ap.parse_args()
    out_path = ROOT / "results" / "simulate_table.json"
    out = json.loads(out_path.read_text()) if out_path.exists() else {}
    if args.print_only:
        print_tables(out)
        return 0
    out["trials"], out["seed"] = args.trials, 0
    if args.only in (None, "compare"):
        spec = admsel.load(ROOT / "problems" / "peg.yaml")
        rep = ROOT / "results" / "peg-insertion.json"
        initial = admsel.read_report(rep).initial_set
        a_rcc, rcc_info = best_rcc(spec, initial)

        def report(name: str) -> dict:
            return json.loads((ROOT / "results" / name).read_text())

        ins, i250, unl = (report(f"peg-insertion{s}.json") for s in ("", "-250", "-unlimited"))
        admittances = {
            f"insertion, tube, condition <= 1000 (mu_M {ins['mu_M']:.3f})": np.array(ins["A"]),
            f"insertion, tube, condition <= 250 (mu_M {i250['mu_M']:.3f})": np.array(i250["A"]),
            f"insertion, no condition limit (mu_M {unl['mu_M']:.3f})": np.array(unl["A"]),
            "instant, --no-jam (mu_M 1.085)": np.array(
                json.loads((ROOT / "results" / "peg-nojam.json").read_text())["A"]),
            "instant, sliding (mu_M 1.843)": np.array(json.loads((ROOT / "results" / "peg.json").read_text())["A"]),
            "paper (mu_M 0.8314)": np.array(PAPER_A),
            "paper as printed, sub-boxes (mu_M 0.878)": np.array(
                json.loads((ROOT / "results" / "peg-printed-sub.json").read_text())["A"]),
            "printed with eq. (11), sub-boxes (mu_M 1.913)": np.array(
                json.loads((ROOT / "results" / "peg-printed-sub-eq11.json").read_text())["A"]),
            f"RCC at the tip (a_y {rcc_info['a_y']}, a_t {rcc_info['a_t']})": a_rcc,
            "identity": np.eye(3),
            "diag(1, 1, 0.1)": np.diag([1.0, 1.0, 0.1]),
        }
        rows = {}
        print("| A | condition | force | " + " | ".join(f"mu = {m}" for m in MUS) + " |")
        print("|---|---|---|" + "---|" * len(MUS))
        for name, a in admittances.items():
            rows[name] = {str(m): cell(spec, a, m, args.trials, initial) for m in MUS}
            rows[name].update(device_figures(spec, a))
            print(row_line(name, rows[name]), flush=True)
        out["compare"] = {"problem": "peg", "initial_set": initial.as_dict(), "rcc": rcc_info, "rows": rows}
    if args.only in (None, "insertion"):
        table = {}
        print("\n| problem | mu_M | " + " | ".join(f"{x}" for x in ("0.2", "0.5", "mu_M", "0.2 spread", "0.5 spread",
                                                                     "mu_M spread")) + " |")
        print("|---|---|" + "---|" * 6)
        for name in ("peg", "peg-asymmetric", "hexagon"):
            spec = admsel.load(ROOT / "problems" / f"{name}.yaml")
            rep = admsel.read_report(ROOT / "results" / f"{name}-insertion.json")
            if rep.status != "optimal":  # the hexagon: no face-contact certificate (docs/limitations.md)
                print(f"| {name} | {rep.status} | " + " | ".join("-" for _ in range(6)) + " |", flush=True)
                continue
            a, mu_m, initial = rep.A, rep.mu_M, rep.initial_set
            cells = {}
            for spread in (False, True):
                for m in (0.2, 0.5, mu_m):
                    key = ("mu_M" if m == mu_m else str(m)) + (" spread" if spread else "")
                    cells[key] = cell(spec, a, m, args.trials, initial, spread)
            table[name] = {"mu_M": mu_m, "cells": cells}
            print(f"| {name} | {mu_m:.4f} | " + " | ".join(fmt(c) for c in cells.values()) + " |", flush=True)
        out["insertion"] = table
    admsel.write_json(out_path, out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
