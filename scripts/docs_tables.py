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
    """Paper against admsel on the Section VI peg: certified mu_M, condition, force and simulated insertions."""
    sliding, rigid, whole, unl = (_report(n) for n in ("peg", "peg-nojam", "peg-insertion", "peg-insertion-unlimited"))
    paper = sliding["paper"]
    sim = json.loads((ROOT / "results" / "simulate_table.json").read_text())
    rows = sim["compare"]["rows"]
    names = {"paper": "paper (mu_M 0.8314)", "sliding": "instant, sliding (mu_M 1.843)",
             "rigid": "instant, --no-jam (mu_M 1.085)",
             "whole": f"insertion, tube, condition <= 1000 (mu_M {whole['mu_M']:.3f})",
             "unl": f"insertion, no condition limit (mu_M {unl['mu_M']:.3f})"}
    mus = ("0.5", f"{paper['mu_M']}")
    ours = (sliding, rigid, whole, unl)

    def success(key: str) -> str:
        return " / ".join(f"{rows[names[key]][m]['success_rate']:.3f}" for m in mus)

    def num(x: float) -> str:
        return f"{x:.4f}" if abs(x) >= 5e-5 else ("0" if abs(x) < 1e-9 else f"{x:.1e}")

    def a_str(a) -> str:
        return "[" + ", ".join("[" + ", ".join(num(x) for x in r) + "]" for r in a) + "]"

    def cells(fn) -> str:
        return " | ".join(fn(r) for r in ours)

    def g(x: float) -> str:  # 144, 1000, 3.8e5
        return f"{x:.1e}".replace("e+0", "e") if x >= 1e4 else f"{x:.4g}"

    centre = sliding["compliance_center"]
    tip_y = centre["point"][1] + centre["below_tip"]  # the part's tip in the body frame
    paper_centre = admsel.compliance_center(np.array(paper["A_normalized"]))
    paper_force = rows[names["paper"]].get("force")

    def below(y: float) -> str:
        return f"{tip_y - y:.2f}"

    def checked(r: dict) -> str:
        return f"{r['exact_check']['samples']:,} {'passed' if r['exact_check']['passed'] else 'failed'}"

    def nojam(r: dict) -> str:
        kind = "samples" if r["no_jam"] == "sampled" else "pieces"
        return f"{r['constraints']['total']} + no-jam {'at' if kind == 'samples' else 'on'} " \
               f"{r['constraints']['no_jam_samples']} {kind}"

    lines = [
        "| | paper | admsel, instant (sliding) | admsel, instant (rigid, `--no-jam`) "
        "| admsel, whole insertion (`--guarantee insertion`) "
        "| the same, no condition limit (`--funnel measure --max-condition none`) |",
        "|---|---|---|---|---|---|",
        f"| certified mu_M | {paper['mu_M']} | " + cells(lambda r: f"{r['mu_M']:.4f}") + " |",
        "| what is certified | each contact state in the box moves to reduce misalignment (sliding motions) "
        "| the same, with sound conditions | the same, and no jam (every motion counts) "
        "| every insertion from the initial set: stays in the tube, descends, never jams "
        "| the same, with the V-measure instead of the tube |",
        f"| rows | {paper['rows']} | {sliding['constraints']['total']} | " + " | ".join(nojam(r) for r in ours[1:]) + " |",
        "| exact check (samples) | | " + cells(checked) + " |",
        f"| simulated success at mu = {' / '.join(mus)} ({sim['trials']} trials) | {success('paper')} "
        f"| {success('sliding')} | {success('rigid')} | {success('whole')} | {success('unl')} |",
        f"| condition number of A | {g(admsel.condition_number(paper['A_normalized']))} | "
        + cells(lambda r: g(r["condition_number"])) + " |",
        "| largest contact force per unit speed at mu_M (`force_scale`) | "
        + ("" if paper_force is None else f"{paper_force:,.2f} (at 0.8314)") + " | "
        + cells(lambda r: f"{r['force_scale']['max_force']:,.0f}" if r["force_scale"]["max_force"] >= 1000
                else f"{r['force_scale']['max_force']:.1f}") + " |",
        f"| compliance centre, below the tip | {below(paper_centre.point[1])} | "
        + cells(lambda r: below(r["compliance_center"]["point"][1])) + " |",
        f"| A (trace 1) | {a_str(paper['A_normalized'])} | " + cells(lambda r: a_str(r["A_normalized"])) + " |",
        f"| paper as printed (`--conditions printed`) | {printed_sentence(sim)} | | | | |",
    ]
    return "\n".join(lines) + "\n"


def _a_str(a) -> str:
    def num(x: float) -> str:
        return f"{x:.4f}" if abs(x) >= 5e-5 else ("0" if abs(x) < 1e-9 else f"{x:.1e}")

    return "[" + ", ".join("[" + ", ".join(num(x) for x in r) + "]" for r in a) + "]"


PRINTED_REPORTS = {"peg-printed": "printed (13), boxes as given",
                   "peg-printed-eq11": "printed, F2p of eq. (11), boxes as given",
                   "peg-printed-sub": "printed (13), sub-box repair",
                   "peg-printed-sub-eq11": "printed, F2p of eq. (11), sub-box repair",
                   "peg-printed-sub-r7": "printed (13), sub-box repair, Section VI's two-point delta box (R7)"}
EQUATIONS = {"(17)": "Prop. 1: F1p < 0 at the box centre", "(29)": "Prop. 1: the root bound, {e-v}",
             "(36)": "Prop. 2, mu = 0: a < 0", "(37)": "Prop. 2, mu = 0: a + a+ sin theta_M < 0",
             "(38)": "Prop. 2, mu = 0: a - a- sin theta_M < 0", "(39)": "Prop. 2, mu = mu_M: as (36)",
             "(40)": "Prop. 2, mu = mu_M: as (37)", "(41)": "Prop. 2, mu = mu_M: as (38)",
             "(19)": "Prop. 3: G < 0 at the box centre", "(53)": "Prop. 3: the root bound of (52)",
             "(57)": "Prop. 3: indefinite Hessian, per edge of the friction box", "(8)": "det > 0 (8)"}


def printed_census() -> str:
    """The printed pipeline's rows for the peg, equation by equation (literal and repaired)."""
    lit, sub, e11 = _report("peg-printed"), _report("peg-printed-sub"), _report("peg-printed-eq11")
    cl, cs, c11 = (r["printed"]["census"] for r in (lit, sub, e11))
    never = len(cl["never_hold"])
    lines = ["| equation | what | printed (13), boxes as given | F2p of eq. (11) | sub-box repair |",
             "|---|---|---|---|---|"]
    for eq, what in EQUATIONS.items():
        n = cl["by_equation"].get(eq, 0)
        tag = " (never hold)" if eq == "(29)" and never else ""
        lines.append(f"| {eq} | {what} | {n}{tag} | {c11['by_equation'].get(eq, 0)}{tag} "
                     f"| {cs['by_equation'].get(eq, 0)} |")
    lines.append(f"| **total** | | **{cl['total']}** | **{c11['total']}** | **{cs['total']}** |")
    return "\n".join(lines) + "\n"


def printed_compare() -> str:
    """Printed pipeline against the sound one and the paper: rows, mu_M, A, exact checks, simulation."""
    sound = _report("peg")
    paper = sound["paper"]
    sim = json.loads((ROOT / "results" / "simulate_table.json").read_text())["compare"]["rows"]
    sims = {"paper": "paper (mu_M 0.8314)", "peg": "instant, sliding (mu_M 1.843)",
            "peg-printed-sub": "paper as printed, sub-boxes (mu_M 0.878)",
            "peg-printed-sub-eq11": "printed with eq. (11), sub-boxes (mu_M 1.913)"}
    mus = ("0.5", "0.8314")

    def success(key: str) -> str:
        row = sim.get(sims.get(key, ""))
        return " / ".join(f"{row[m]['success_rate']:.3f}" for m in mus) if row else ""

    def check(rep: dict, key: str) -> str:
        e = rep.get(key)
        return "" if not e else ("passed" if e["passed"] else
                                 f"failed ({sum(s['violations'] for s in e['states']):,} of {e['samples']:,})")

    def held(rep: dict) -> str:
        p = rep["paper"]
        x = p["largest_mu_satisfied"]
        return f"{x:.4f}" if x is not None else f"fails at mu = 0 ({p['limited_by'].split('|')[1]} (29))"

    lines = ["| pipeline | rows | mu_M | A (trace 1) | exact check, sliding | exact check, rigid "
             "| the paper's A holds up to | simulated success at mu = 0.5 / 0.8314 |",
             "|---|---|---|---|---|---|---|---|",
             f"| paper (Section VI) | {paper['rows']} | {paper['mu_M']} | {_a_str(paper['A_normalized'])} | | | "
             f"(its claim: {paper['mu_M']}) | {success('paper')} |"]
    for name, label in PRINTED_REPORTS.items():
        r = _report(name)
        if r["mu_M"] is None:
            mu = f"{r['status']} ({len(r['diagnosis']['never_hold'])} rows never hold)"
            a = ""
        else:
            mu, a = f"{r['mu_M']:.4f}", _a_str(r["A_normalized"])
        lines.append(f"| {label} | {r['constraints']['total']} | {mu} | {a} | {check(r, 'exact_check')} "
                     f"| {check(r, 'exact_check_rigid')} | {held(r)} | {success(name)} |")
    rig = _report("peg.verify")
    lines.append(f"| admsel, sound (`admsel solve`) | {sound['constraints']['total']} | {sound['mu_M']:.4f} "
                 f"| {_a_str(sound['A_normalized'])} | {check(sound, 'exact_check')} "
                 f"| {check({'r': rig}, 'r')} | {paper['largest_mu_satisfied']:.4f} "
                 f"| {success('peg')} |")
    return "\n".join(lines) + "\n"


def printed_sentence(sim: dict) -> str:
    """README's "paper as printed" row: the printed pipeline's numbers in one sentence."""
    lit, sub, e11 = _report("peg-printed"), _report("peg-printed-sub"), _report("peg-printed-eq11")
    row = sim["compare"]["rows"].get("paper as printed, sub-boxes (mu_M 0.878)")
    ok = all(sub[k]["passed"] for k in ("exact_check", "exact_check_rigid"))
    return (f"Built row for row, the printed conditions are {lit['constraints']['total']} inequalities, "
            f"{len(lit['diagnosis']['never_hold'])} of which ((29) on the side edges, delta_M >= 1) no A can satisfy; "
            f"the paper's A meets the rest only up to mu = {lit['paper']['largest_mu_satisfied']:.4f} "
            f"({e11['paper']['largest_mu_satisfied']:.4f} with the F2p of eq. (11)). With the "
            f"sub-box repair ({sub['constraints']['total']} rows) IPOPT finds mu_M = {sub['mu_M']:.4f}, "
            f"A = {_a_str(sub['A_normalized'])}, exact check {'passed under both models' if ok else 'failed'}"
            + (f", simulated {row['0.5']['success_rate']:.3f} / {row['0.8314']['success_rate']:.3f}" if row else "")
            + " (docs/reproduction.md)")


def _section(script: str, report: str, key: str):
    """A table of ``scripts/SCRIPT.py``'s ``print_tables``, for one section of ``results/REPORT.json``."""
    def table() -> str:
        out = json.loads((ROOT / "results" / f"{report}.json").read_text())
        return _printed(_script(script).print_tables, {key: out[key]})

    return table


def problems() -> str:
    return _printed(_script("problems_table").main)


def spatial() -> str:
    """docs/spatial.md's MuJoCo table, from the committed cells in results/spatial/ (nothing is run)."""
    return _script("spatial_table").table()


def cli_reference() -> str:
    """Every subcommand's ``--help`` (tools/mkdocs_hooks.py builds it), under the Python version that formatted it."""
    spec = importlib.util.spec_from_file_location("mkdocs_hooks", ROOT / "tools" / "mkdocs_hooks.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return f"(Generated by `python scripts/docs_tables.py` under {PYTHON}.)\n\n" + mod.cli_reference()


PYTHON = f"Python {sys.version_info.major}.{sys.version_info.minor}"
"""argparse's help layout differs between Python versions: the reference is rebuilt only under the one it names."""

TABLES = {"headline": headline, "problems": problems, "printed-census": printed_census,
          "printed-compare": printed_compare,
          "simulate-compare": _section("simulate_table", "simulate_table", "compare"),
          "simulate-insertion": _section("simulate_table", "simulate_table", "insertion"),
          "engines-compare": _section("engines_table", "engines_table", "compare"),
          "engines-sensitivity": _section("engines_table", "engines_table", "sensitivity"),
          "spatial": spatial, "cli-reference": cli_reference}


def render(text: str, cache: dict[str, str]) -> str:
    """The text with every generated block rebuilt."""
    def block(m: re.Match) -> str:
        name = m.group(2)
        if name not in TABLES:
            raise SystemExit(f"docs_tables: unknown generated block {name!r} (known: {', '.join(TABLES)})")
        if name == "cli-reference" and "under Python " in m.group(3) and f"under {PYTHON}." not in m.group(3):
            return m.group(0)  # formatted by another Python's argparse: left as it is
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
