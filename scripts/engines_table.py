"""The two-engine tables of docs/device.md: MuJoCo beside the quasi-static engine, and MuJoCo's sensitivity.

    .venv/bin/python scripts/engines_table.py [--trials N] [--sens-trials N] [--only compare|sensitivity] [--print]

*compare*: the admittances and frictions of README's comparison table (scripts/simulate_table.py),
the same starts (the insertion report's initial set, seed 0) in the quasi-static engine with both
jam policies and in MuJoCo (``pip install 'admsel[mujoco]'``). *sensitivity*: MuJoCo's outcomes
with each setting at its default and at one other value, on three cells. Writes
results/engines_table.json and prints markdown; ``--print`` re-prints the committed file.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time
from pathlib import Path

import numpy as np

import admsel
from admsel import MujocoSettings

ROOT = Path(__file__).resolve().parents[1]
MUS = (0.2, 0.5, 0.8314, 1.0)
VARIANTS = {"timestep": 1.25e-4, "solref": (1e-3, 1.0), "solimp": (0.9, 0.95, 0.001), "impratio": 1.0,
            "cone": "pyramidal", "scale": 10.0, "min_eig": 1e-5, "armature": 1e-3, "margin": 0.005}


def _simulate_table():
    """scripts/simulate_table.py as a module (the admittances and the cell format are its)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("simulate_table", ROOT / "scripts" / "simulate_table.py")
    st = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(st)
    return st


ST = _simulate_table()
fmt = ST.fmt


def load_admittances() -> dict[str, np.ndarray]:
    """Seven admittances of README's comparison table, as scripts/simulate_table.py builds them.

    The insertion optimum is the one without the condition limit (results/peg-insertion-unlimited.json,
    the one committed when this table was measured); the tube's, under the default limit, is not in it.
    """
    rcc = json.loads((ROOT / "results" / "simulate_table.json").read_text())["compare"]["rcc"]
    return {
        "insertion (mu_M 0.826)": np.array(
            json.loads((ROOT / "results" / "peg-insertion-unlimited.json").read_text())["A"]),
        "instant, --no-jam (mu_M 1.085)": np.array(json.loads((ROOT / "results" / "peg-nojam.json").read_text())["A"]),
        "instant, sliding (mu_M 1.843)": np.array(json.loads((ROOT / "results" / "peg.json").read_text())["A"]),
        "paper (mu_M 0.8314)": np.array(ST.PAPER_A),
        f"RCC at the tip (a_y {rcc['a_y']}, a_t {rcc['a_t']})": ST.rcc(rcc["a_x"], rcc["a_y"], rcc["a_t"]),
        "identity": np.eye(3),
        "diag(1, 1, 0.1)": np.diag([1.0, 1.0, 0.1]),
    }


def print_tables(out: dict) -> None:
    if "compare" in out:
        print("| A | " + " | ".join(f"mu = {m}: quasi-static any / if_no_slide / MuJoCo" for m in MUS) + " |")
        print("|---|" + "---|" * len(MUS))
        for name, row in out["compare"]["rows"].items():
            cells = [" / ".join(fmt(row[str(m)][e]) for e in ("any", "if_no_slide", "mujoco")) for m in MUS]
            print(f"| {name} | " + " | ".join(cells) + " |")
    if "sensitivity" in out:
        cells = out["sensitivity"]["cells"]
        print("\n| setting | " + " | ".join(cells) + " |")
        print("|---|" + "---|" * len(cells))
        for name, row in out["sensitivity"]["rows"].items():
            print(f"| {name} | " + " | ".join(f"{fmt(row[c])}; law {row[c]['law_residual']['p50']:.2g}"
                                            for c in cells) + " |")


def _merge_write(path: Path, out: dict, key: str) -> None:
    """Write ``out[key]`` into the file as it is now (another run may have written the other table)."""
    now = json.loads(path.read_text()) if path.exists() else {}
    now[key] = out[key]
    out.update(now)
    admsel.write_json(path, now)


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--trials", type=int, default=1000)
    ap.add_argument("--sens-trials", type=int, default=200)
    ap.add_argument("--only", choices=("compare", "sensitivity"))
    ap.add_argument("--print", dest="print_only", action="store_true")
    args = ap.parse_args()
    out_path = ROOT / "results" / "engines_table.json"
    out = json.loads(out_path.read_text()) if out_path.exists() else {}
    if args.print_only:
        print_tables(out)
        return 0
    prob = admsel.load(ROOT / "problems" / "peg.yaml")
    initial = admsel.read_report(ROOT / "results" / "peg-insertion.json").initial_set
    adm = load_admittances()
    if args.only in (None, "sensitivity"):
        poses = prob.start_poses(args.sens_trials, 0, initial)
        names = list(adm)
        cells = {"insertion at mu_M": (adm[names[0]], 0.8258), "sliding at 0.5": (adm[names[2]], 0.5),
                 "paper at 0.8314": (adm[names[3]], 0.8314)}
        rows = {}
        base = MujocoSettings()
        for setting, value in [("defaults", None)] + list(VARIANTS.items()):
            st = base if value is None else dataclasses.replace(base, **{setting: value})
            label = "defaults" if value is None else f"{setting} {getattr(base, setting)} -> {value}"
            rows[label] = {}
            for cname, (a, mu) in cells.items():
                t0 = time.perf_counter()
                r = prob.simulate(a, mu, engine="mujoco", poses=poses, mujoco=st, record=0)
                rows[label][cname] = {"success_rate": r["success_rate"], "failures": r["failures"],
                                      "law_residual": r["law_residual"], "time_s": time.perf_counter() - t0}
            print(label, {c: fmt(v) for c, v in rows[label].items()}, flush=True)
        out["sensitivity"] = {"trials": args.sens_trials, "cells": list(cells), "defaults": base.as_dict(),
                              "rows": rows}
        _merge_write(out_path, out, "sensitivity")
    if args.only in (None, "compare"):
        poses = prob.start_poses(args.trials, 0, initial)
        rows = {}
        for name, a in adm.items():
            a = a / np.trace(a)
            rows[name] = {}
            for mu in MUS:
                cell = {}
                for pol in ("any", "if_no_slide"):
                    r = prob.simulate(a, mu, poses=poses, jam_policy=pol, record=0)
                    cell[pol] = {"success_rate": r["success_rate"], "failures": r["failures"]}
                r = prob.simulate(a, mu, engine="mujoco", poses=poses, record=0)
                cell["mujoco"] = {"success_rate": r["success_rate"], "failures": r["failures"],
                                  "law_residual": r["law_residual"]}
                rows[name][str(mu)] = cell
                print(name, mu, {e: fmt(v) for e, v in cell.items()}, flush=True)
        out["compare"] = {"trials": args.trials, "seed": 0, "settings": MujocoSettings().as_dict(), "rows": rows}
        _merge_write(out_path, out, "compare")
    print_tables(out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
