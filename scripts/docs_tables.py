"""The generated tables of README.md and docs/, rebuilt from the committed reports in results/.

    .venv/bin/python scripts/docs_tables.py           # rewrite every generated block in place
    .venv/bin/python scripts/docs_tables.py --check   # exit 1 if a block is stale (a test runs this)

A generated block is the text between ``<!-- generated: NAME -->`` and ``<!-- end generated -->``;
NAME is one of :data:`TABLES`. The numbers in these blocks are never typed by hand: change the
reports (``make results``, the table scripts), then run this.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib.util
import io
import json
import re
import sys
from pathlib import Path

import numpy as np

import admsel

ROOT = Path(__file__).resolve().parents[1]
FILES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
BLOCK = re.compile(r"(<!-- generated: ([\w-]+) -->\n)(.*?)(<!-- end generated -->)", re.S)


def _script(name: str):
    """scripts/NAME.py as a module (its table printers)."""
    spec = importlib.util.spec_from_file_location(name, ROOT / "scripts" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _printed(fn, *args) -> str:
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        fn(*args)
    return buf.getvalue().strip("\n") + "\n"


def _report(name: str) -> dict:
    return json.loads((ROOT / "results" / f"{name}.json").read_text())


def headline() -> str:
    """Paper against admsel on the Section VI peg: certified mu_M and simulated insertions."""
    sliding, rigid, whole = _report("peg"), _report("peg-nojam"), _report("peg-insertion")
    paper = sliding["paper"]
    sim = json.loads((ROOT / "results" / "simulate_table.json").read_text())
    rows = sim["compare"]["rows"]
    names = {"paper": "paper (mu_M 0.8314)", "sliding": "instant, sliding (mu_M 1.843)",
             "rigid": "instant, --no-jam (mu_M 1.085)", "whole": "insertion (mu_M 0.826)"}
    mus = ("0.5", f"{paper['mu_M']}")

    def success(key: str) -> str:
        return " / ".join(f"{rows[names[key]][m]['success_rate']:.3f}" for m in mus)

    def num(x: float) -> str:
        return f"{x:.4f}" if abs(x) >= 5e-5 else ("0" if abs(x) < 1e-9 else f"{x:.1e}")

    def a_str(a) -> str:
        return "[" + ", ".join("[" + ", ".join(num(x) for x in r) + "]" for r in a) + "]"

    centre = sliding["compliance_center"]
    tip_y = centre["point"][1] + centre["below_tip"]  # the part's tip in the body frame
    paper_centre = admsel.compliance_centre(np.array(paper["A_normalized"]))

    def below(y: float) -> str:
        return f"{tip_y - y:.2f}"

    lines = [
        "| | paper | admsel, instant (sliding) | admsel, instant (rigid, `--no-jam`) "
        "| admsel, whole insertion (`--guarantee insertion`) |",
        "|---|---|---|---|---|",
        f"| certified mu_M | {paper['mu_M']} | {sliding['mu_M']:.4f} | {rigid['mu_M']:.4f} | {whole['mu_M']:.4f} |",
        "| what is certified | each contact state in the box moves to reduce misalignment (sliding motions) "
        "| the same, with sound conditions | the same, and no jam (every motion counts) "
        "| every insertion from the initial set: stays in the certified set, descends, never jams |",
        f"| rows | {paper['rows']} | {sliding['constraints']['total']} | {rigid['constraints']['total']} "
        f"+ no-jam at {rigid['constraints']['no_jam_samples']} samples | {whole['constraints']['total']} "
        f"+ no-jam on {whole['constraints']['no_jam_samples']} pieces |",
        f"| exact check (samples) | | {sliding['exact_check']['samples']:,} "
        f"{'passed' if sliding['exact_check']['passed'] else 'failed'} "
        f"| {rigid['exact_check']['samples']:,} {'passed' if rigid['exact_check']['passed'] else 'failed'} "
        f"| {whole['exact_check']['samples']:,} {'passed' if whole['exact_check']['passed'] else 'failed'} |",
        f"| simulated success at mu = {' / '.join(mus)} ({sim['trials']} trials) | {success('paper')} "
        f"| {success('sliding')} | {success('rigid')} | {success('whole')} |",
        f"| compliance centre, below the tip | {below(paper_centre.point[1])} "
        f"| {below(sliding['compliance_center']['point'][1])} | {below(rigid['compliance_center']['point'][1])} "
        f"| {below(whole['compliance_center']['point'][1])} |",
        f"| largest contact force per unit speed (`force_scale`) | | {sliding['force_scale']['max_force']:,.1f} "
        f"| {rigid['force_scale']['max_force']:,.1f} | {whole['force_scale']['max_force']:,.0f} |",
        f"| A (trace 1) | {a_str(paper['A_normalized'])} | {a_str(sliding['A_normalized'])} "
        f"| {a_str(rigid['A_normalized'])} | {a_str(whole['A_normalized'])} |",
    ]
    return "\n".join(lines) + "\n"


def _section(script: str, report: str, key: str):
    """A table of ``scripts/SCRIPT.py``'s ``print_tables``, for one section of ``results/REPORT.json``."""
    def table() -> str:
        out = json.loads((ROOT / "results" / f"{report}.json").read_text())
        return _printed(_script(script).print_tables, {key: out[key]})

    return table


def problems() -> str:
    return _printed(_script("problems_table").main)


TABLES = {"headline": headline, "problems": problems,
          "simulate-compare": _section("simulate_table", "simulate_table", "compare"),
          "simulate-insertion": _section("simulate_table", "simulate_table", "insertion"),
          "engines-compare": _section("engines_table", "engines_table", "compare"),
          "engines-sensitivity": _section("engines_table", "engines_table", "sensitivity")}


def render(text: str, cache: dict[str, str]) -> str:
    """The text with every generated block rebuilt."""
    def block(m: re.Match) -> str:
        name = m.group(2)
        if name not in TABLES:
            raise SystemExit(f"docs_tables: unknown generated block {name!r} (known: {', '.join(TABLES)})")
        if name not in cache:
            cache[name] = TABLES[name]().strip("\n") + "\n"
        return m.group(1) + cache[name] + m.group(4)

    return BLOCK.sub(block, text)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="only report stale blocks (exit 1 if any)")
    args = ap.parse_args(argv)
    cache: dict[str, str] = {}
    stale = []
    for f in FILES:
        text = f.read_text()
        new = render(text, cache)
        if new != text:
            stale.append(f.relative_to(ROOT))
            if not args.check:
                f.write_text(new)
    for f in stale:
        print(f"{'stale' if args.check else 'rewrote'}: {f}")
    return 1 if (stale and args.check) else 0


if __name__ == "__main__":
    sys.exit(main())
