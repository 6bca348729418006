"""Command line: ``admsel solve|verify|bound|sweep|simulate|show ...``.

Exit codes: solve: 0 optimal; 1 solved but not optimal (the report is written with that status) or
a solver failure; verify: 0 error-reducing everywhere on the grid, 1 not; every command: 2 bad input
(one line on stderr, nothing written), 130 interrupted (:data:`EXIT_CODES`).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

import numpy as np

import admsel

EXIT_OK, EXIT_NOT_OPTIMAL, EXIT_BAD_INPUT, EXIT_INTERRUPTED = 0, 1, 2, 130
SPATIAL_STARTS = 2  # default starts of a 3-D solve (each a scenario program of thousands of rows)

EXIT_CODES: tuple[tuple[type[BaseException], int], ...] = (
    (admsel.SpecError, EXIT_BAD_INPUT),
    (admsel.ConditionError, EXIT_BAD_INPUT),
    (admsel.UsageError, EXIT_BAD_INPUT),
    (admsel.MissingExtra, EXIT_BAD_INPUT),
    (admsel.SolveError, EXIT_NOT_OPTIMAL),
    (KeyboardInterrupt, EXIT_INTERRUPTED),
)
"""Exception type -> exit code, first match wins; anything else is an internal error (exit 1)."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # one line, exit 2
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


def _kv(text: str) -> str:
    if "=" not in text or text.startswith("="):
        raise argparse.ArgumentTypeError(f"{text!r} is not KEY=VALUE")
    return text


def _positive(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if n < 1:
        raise argparse.ArgumentTypeError(f"{n} is not >= 1")
    return n


def _seed(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if not 0 <= n < 2**63:
        raise argparse.ArgumentTypeError(f"{n} is not in [0, 2**63)")
    return n


def _add_starts(p: argparse.ArgumentParser, default: int, what: str = "starts", spatial: int | None = None) -> None:
    also = "" if spatial is None else f"; {spatial} for a 3-D spec"
    p.add_argument("--starts", type=_positive, default=None if spatial else default, metavar="N",
                   help=f"{what}: the deterministic one plus N-1 seeded random ones (default {default}{also})")
    p.add_argument("--seed", type=_seed, default=0, metavar="S", help="seed of the random starts (default 0)")


def _add_output(p: argparse.ArgumentParser, default: str) -> None:
    p.add_argument("-o", "--output", metavar="PATH", help=f"report path (default {default})")
    p.add_argument("--quiet", action="store_true", help="print nothing but errors")


def _add_conditions(p: argparse.ArgumentParser) -> None:
    p.add_argument("--conditions", choices=("sound", "printed"), default="sound",
                   help="sound (default): admsel's conditions; printed: the paper's Propositions 1-3 and (8) as "
                   "printed, row for row (docs/reproduction.md, 'The printed pipeline')")
    p.add_argument("--printed-f2p", choices=("eq13", "eq11"), default=None,
                   help="--conditions printed: F2p of the printed (13) (default) or derived from eq. (11)")
    p.add_argument("--printed-29", choices=("point", "global"), default=None,
                   help="--conditions printed: (29) at each boundary point (default, 8 per feature point) or "
                   "once over all of them")
    p.add_argument("--printed-repair", choices=("none", "sub-boxes"), default=None,
                   help="--conditions printed: where (29) or (53) can never hold (delta_M >= 1), split those "
                   "states' delta boxes (the sub-box reading; default none: the problem is then infeasible)")


def _add_limits(p: argparse.ArgumentParser, condition: bool = True) -> None:
    if condition:
        p.add_argument("--max-condition", metavar="C", default=None,
                       help="bound the condition number of the trace-1 A by C >= 1, or none (overrides the spec's "
                       "device.max_condition; --guarantee insertion defaults to 1000)")
    p.add_argument("--max-force", metavar="F", default=None,
                   help="bound the largest contact force per unit speed of the trace-1 A (the report's "
                   "force_scale) of the certified motion by F > 0, or none (overrides device.max_force)")


def _limit(text: str | None, flag: str) -> float | str | None:
    """A ``--max-condition``/``--max-force`` value: a number, ``none``, or None (not given)."""
    if text is None or text.strip().lower() == "none":
        return text
    try:
        return float(text)
    except ValueError:
        raise admsel.UsageError(f"{flag} {text!r}: expected a number or none") from None


def _limits(p, args, condition: bool = True):
    """The problem with the ``--max-condition`` (``condition``) and ``--max-force`` flags over its ``device:`` block."""
    try:
        return p.with_device(max_condition=_limit(args.max_condition, "--max-condition") if condition else None,
                             max_force=_limit(args.max_force, "--max-force"))
    except admsel.UsageError as err:  # name the flag, not the API's argument
        msg = str(err)
        for arg, flag in (("max_condition", "--max-condition"), ("max_force", "--max-force")):
            msg = msg.replace(arg, flag, 1) if msg.startswith(arg) else msg
        raise admsel.UsageError(msg) from None


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="admsel", description="Admittance selection for force-guided assembly of "
                "polygonal parts despite friction (Huang & Schimmels 2004), with sound conditions.")
    p.add_argument("--version", action="version", version=f"admsel {admsel.__version__}")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    s = sub.add_parser("solve", help="maximise mu_M over admittances for a spec and write a JSON report",
                       description="Compile the spec's contact states into certificate rows "
                       "(Propositions 1-5, condition (8)), maximise mu_M with IPOPT from several "
                       "starts, re-check the best point with numpy and by sampling eq. (7), and "
                       "write results/<name>.json.")
    s.add_argument("spec", help="problem spec (YAML), e.g. problems/peg.yaml")
    _add_starts(s, 8, spatial=SPATIAL_STARTS)
    s.add_argument("--ipopt-option", type=_kv, action="append", default=[], metavar="KEY=VALUE",
                   help="IPOPT option, repeatable (e.g. max_iter=100)")
    s.add_argument("--solver", choices=("ipopt", "sqp"), default="ipopt",
                   help="NLP method: ipopt (default) or sqp (CasADi sqpmethod, qpOASES, BFGS; faster, "
                        "re-checked the same way)")
    s.add_argument("--set", type=_kv, action="append", default=[], metavar="KEY=VALUE", dest="set_",
                   help="override a spec option, repeatable (e.g. two_point_delta_box=paper)")
    s.add_argument("--no-jam", action="store_true",
                   help="also exclude jamming in two-point states (rigid model; sampled condition)")
    s.add_argument("--no-jam-grid", type=_positive, default=5, metavar="N",
                   help="values per variable of the no-jam samples of each two-point state (default 5)")
    s.add_argument("--guarantee", choices=("instant", "insertion"), default="instant",
                   help="instant (default, the paper's): every feature point approaches its mated location at "
                   "every configuration of the states' boxes; insertion: every insertion from the spec's initial "
                   "set reaches the inserted depth under the rigid model, jams counted (docs/insertion.md)")
    s.add_argument("--tilt-max", type=float, default=None, metavar="DEG",
                   help="--guarantee insertion: Theta, the largest tilt of the certified set (default: "
                   "insertion.tilt_max_deg of the spec, else the initial tilts + 1.5 deg)")
    s.add_argument("--funnel", choices=("tube", "measure"), default=None,
                   help="--guarantee insertion: what bounds the tilt: tube (a tilt bound widening with depth, "
                   "checked on its boundary) or measure (V = |theta| + k h never grows); default: the spec's "
                   "insertion.funnel, tube")
    _add_limits(s)
    _add_conditions(s)
    s.add_argument("--lift", metavar="FILE", default=None,
                   help="3-D spec: also lift this planar design (a 3x3 A file or a planar solve report) to 6x6, "
                   "start from it, and say in the report whether it passes the re-check at the 3-D optimum's mu_M")
    _add_output(s, "results/<name>.json, <name>-nojam.json, <name>-insertion.json or <name>-printed.json by guarantee")

    v = sub.add_parser("verify", help="check an admittance against the exact conditions on a dense grid",
                       description="Sample every contact state's box and mu in [0, mu_M] (two-point "
                       "states: mu1, mu2 independently), solve every contact mode, and check that "
                       "every consistent motion reduces error. Reads a solve report (its spec, A and "
                       "mu_M), or a spec with --A and --mu. Writes results/<name>.verify.json.")
    v.add_argument("target", help="a solve report (results/NAME.json) or a spec (YAML)")
    v.add_argument("--spec", metavar="SPEC", help="spec to use instead of the report's spec_file")
    v.add_argument("--A", dest="a_file", metavar="FILE", help="admittance: JSON/YAML 3x3 list or a mapping with 'A'")
    v.add_argument("--mu", type=float, metavar="MU", help="friction bound (default: the report's mu_M)")
    v.add_argument("--model", choices=("rigid", "sliding"), default=None,
                   help="rigid: sticks and jams are failures; sliding: the paper's eq. (7) only; default: the "
                   "report's model (what its solve certified), rigid for a spec")
    v.add_argument("--grid", default="41,41,11", metavar="NT,ND,NMU",
                   help="grid points per theta, delta and mu axis (default 41,41,11)")
    v.add_argument("--largest-mu", action="store_true",
                   help="also find by bisection the largest mu error-reducing on the grid (both models)")
    v.add_argument("--guarantee", choices=("instant", "insertion"), default=None,
                   help="what to check: instant (error reduction over the spec's states, --model) or insertion "
                   "(the whole-insertion conditions over the certified set, rigid model); default: the report's "
                   "guarantee, instant for a spec")
    v.add_argument("--tilt-max", type=float, default=None, metavar="DEG",
                   help="insertion: Theta of the certified set (default: the report's, else the spec's)")
    v.add_argument("--walks", type=_positive, default=None, metavar="N",
                   help="3-D: walks of the sampled check (default 400)")
    v.add_argument("--seed", type=_seed, default=None, metavar="S",
                   help="3-D: seed of the walks (default 2: neither the solve's design, 0, nor its re-check, 1)")
    v.add_argument("--funnel", choices=("tube", "measure"), default=None,
                   help="insertion: what bounds the tilt, tube or measure (implies --guarantee insertion; default: "
                   "the report's funnel and tube knots, else the spec's insertion.funnel)")
    _add_output(v, "results/<report stem>.verify.json beside a report, results/<name>.verify.json for a spec")

    b = sub.add_parser("bound", help="the largest mu any admittance can guarantee on a grid (exact conditions)",
                       description="Maximise mu over admittances subject to the exact conditions at "
                       "sampled configurations: an estimate from above of what any A can guarantee "
                       "on that grid. The gap to `admsel solve` is the price of the sufficient conditions.")
    b.add_argument("spec", help="problem spec (YAML)")
    b.add_argument("--grid", type=_positive, default=11, metavar="N",
                   help="values per variable of each state's box (default 11)")
    b.add_argument("--policy", choices=("rigid", "sliding"), default="rigid",
                   help="rigid (default): a jam counts as a failure; sliding: the paper's model")
    b.add_argument("--no-jam-grid", type=_positive, default=5, metavar="N",
                   help="no-jam samples per variable of each two-point state (rigid policy; default 5)")
    _add_starts(b, 4)
    b.add_argument("--set", type=_kv, action="append", default=[], metavar="KEY=VALUE", dest="set_",
                   help="override a spec option, repeatable")
    b.add_argument("--conditions", choices=("sound", "printed"), default="sound",
                   help="accepted for symmetry with solve and sweep; bound solves the exact conditions, so "
                   "'printed' is refused (exit 2)")
    _add_output(b, "results/<name>.bound.json")

    w = sub.add_parser("sweep", help="solve the max-mu_M problem over a grid of theta_M and delta_M (resumable)",
                       description="Solve every point of a theta_M grid, a delta_M grid or both (delta_M "
                       "outer, theta_M inner), in worker processes or on a Dask cluster, each point "
                       "warm-started from its predecessor in a fixed chain (multistart where that fails), "
                       "appending each finished point to a journal; started again, a sweep skips the "
                       "journaled points. Writes results/<name>.sweep.json and .csv.")
    w.add_argument("spec", help="problem spec (YAML); a generator spec regenerates its boxes per point")
    w.add_argument("--theta-max", metavar="START:STOP:N", help="theta_M grid in degrees (default: the spec's)")
    w.add_argument("--delta-max", metavar="START:STOP:N",
                   help="delta_M grid: the lateral bound parameters.lateral_max of a generator spec "
                   "(default: the spec's)")
    w.add_argument("--guarantee", choices=("instant", "insertion"), default="instant",
                   help="instant (default): the max-mu_M problem over theta_M / delta_M; insertion: the "
                   "whole-insertion guarantee over the largest initial tilt (--initial-tilt) or the scale of a "
                   "tolerance box (--tolerance), each point a whole solve")
    w.add_argument("--initial-tilt", metavar="START:STOP:N",
                   help="--guarantee insertion: the largest initial tilts in degrees (the initial set's theta_deg is "
                   "[-t, t] at each point; Theta follows unless --tilt-max or insertion.tilt_max_deg fixes it)")
    w.add_argument("--tilt-max", type=float, default=None, metavar="DEG",
                   help="--guarantee insertion: a fixed Theta at every point (default: the initial tilt + the margin)")
    w.add_argument("--funnel", choices=("tube", "measure"), default=None,
                   help="--guarantee insertion: tube or measure, as for solve")
    w.add_argument("--tolerance", metavar="NAME",
                   help="sweep the scale of the spec's tolerances: entry NAME (all: every entry), each point a whole "
                   "solve over the scaled box (with --scale) of the instant guarantee, or of the insertion guarantee "
                   "with --guarantee insertion")
    w.add_argument("--scale", metavar="START:STOP:N",
                   help="--tolerance: the factors its dx and dy are scaled by (0: the nominal drawing for that "
                   "entry, 1: the spec's box, 2: twice it)")
    w.add_argument("--no-jam", action="store_true",
                   help="--tolerance: also exclude jams (rigid model), as for solve")
    w.add_argument("--no-jam-grid", type=_positive, default=5, metavar="N",
                   help="--tolerance --no-jam: no-jam samples per variable of each two-point state (default 5)")
    _add_limits(w)
    w.add_argument("--workers", type=_positive, default=os.cpu_count() or 1, metavar="K",
                   help="worker processes (default: the number of cores)")
    w.add_argument("--dask", metavar="ADDRESS",
                   help="run the points on a Dask distributed scheduler at ADDRESS (pip install 'admsel[dask]')")
    w.add_argument("--chain-length", type=_positive, default=8, metavar="N",
                   help="points per warm-start chain along theta_M; 1: every point an independent multistart "
                   "(default 8)")
    w.add_argument("--exact-grid", default="21,21,6", metavar="NT,ND,NMU",
                   help="sampled eq. (7) check of each point (default 21,21,6)")
    w.add_argument("--plot", metavar="PNG", help="also draw mu_M against theta_M (per delta_M), a heat map "
                   "for a 2-D grid, or against the initial tilt or the tolerance scale (pip install 'admsel[plot]')")
    _add_starts(w, 8, "starts per multistart")
    _add_conditions(w)
    _add_output(w, "results/<name>.sweep.json")

    fr = sub.add_parser("front", help="mu_M against the condition limit of A: a warm-started chain of solves",
                        description="Solve the max-mu_M problem at log-spaced condition limits of the trace-1 A "
                        "(--max-condition LO:HI:N), each point warm-started from its neighbour's solution (the "
                        "multistart where that fails), with the numpy re-check and a sampled exact check per point. "
                        "Writes results/<name>.front.json, .front.csv and a picture (.front.png, if matplotlib is "
                        "installed).")
    fr.add_argument("spec", help="problem spec (YAML)")
    fr.add_argument("--max-condition", required=True, metavar="LO:HI:N",
                    help="N condition limits, log-spaced from LO to HI (each >= 1)")
    fr.add_argument("--guarantee", choices=("instant", "insertion"), default="instant",
                    help="instant (default) or insertion, as for solve")
    fr.add_argument("--no-jam", action="store_true", help="instant: also exclude jams (rigid model), as for solve")
    fr.add_argument("--tilt-max", type=float, default=None, metavar="DEG", help="insertion: Theta, as for solve")
    _add_limits(fr, condition=False)
    fr.add_argument("--order", choices=("tight-first", "loose-first"), default="tight-first",
                    help="which end of the chain is solved first (default tight-first: every warm start is "
                    "feasible for the next, looser limit)")
    fr.add_argument("--exact-grid", default="21,21,6", metavar="NT,ND,NMU",
                    help="sampled exact check of each point (default 21,21,6)")
    fr.add_argument("--plot", metavar="PNG", help="picture path (default: results/<name>.front.png when matplotlib "
                    "is installed; given, it is required: pip install 'admsel[plot]')")
    _add_starts(fr, 8, "starts of the first point and of any point whose warm start fails")
    _add_output(fr, "results/<name>.front.json")

    x = sub.add_parser("export", help="write the MuJoCo scene (MJCF) of a spec: fixture, part, damper actuators",
                       description="Write the scene admsel simulate --engine mujoco uses, for one part at its mated "
                       "pose: the fixture as convex prisms, the part on three hinge joints along the eigen-twists of "
                       "the damper B = (cA)^-1, driven by three motors (docs/device.md has the control loop "
                       "that keeps them in the body frame).")
    x.add_argument("spec", help="problem spec (YAML)")
    x.add_argument("--mjcf", required=True, metavar="FILE", help="the MJCF file to write")
    x.add_argument("--A", dest="a_file", required=True, metavar="FILE|REPORT",
                   help="admittance: a solve report or a JSON/YAML 3x3 list or mapping with 'A' (required; a 3-D "
                   "spec: a 6x6 one, or a planar 3x3 one lifted)")
    x.add_argument("--mu", type=float, default=None, metavar="MU",
                   help="friction coefficient (default: the report's mu_M; required when --A is not a solve report)")
    x.add_argument("--start", default="worst", metavar="worst|centre|corner:K|X,Y,THETA_DEG",
                   help="where the part starts (the keyframe 'start'): worst (default), the corner of the initial set "
                   "(the report's, else the spec's) farthest from mated; centre, its centre; corner:K, corner K = 0..3 "
                   "(theta lo/lo/hi/hi, lateral lo/hi/lo/hi); or a pose X,Y,THETA_DEG of the body origin (a 3-D spec: "
                   "worst or centre of its initial set)")
    x.add_argument("--quiet", action="store_true", help="print nothing but errors")

    e = sub.add_parser("enumerate", help="list every reachable contact state and its box (YAML spec out)",
                       description="Enumerate the one- and two-point contact states a misaligned part can "
                       "reach (|theta| <= theta_M, within enumeration.lateral, at least enumeration.cut_off "
                       "short of seating, pressed by v0, not penetrating the fixture), with each state's "
                       "box rounded outward, its sliding direction, error-reducing rotation and flags. "
                       "Writes the spec with these states as its contact_states.")
    e.add_argument("spec", help="problem spec (YAML) with an enumeration: block")
    _add_output(e, "results/<name>.states.yaml")

    m = sub.add_parser("simulate", help="quasi-static insertions with rigid contact, many random trials",
                       description="Start each trial at a random misalignment above the fixture and move "
                       "by v = v0 + A w with Coulomb friction at every active contact (all contact modes "
                       "solved; a consistent jam ends the trial). Reports the success rate and the "
                       "failure modes.")
    m.add_argument("spec", help="problem spec (YAML)")
    m.add_argument("--A", dest="a_file", required=True, metavar="FILE|REPORT",
                   help="admittance: a solve report, or JSON/YAML 3x3 list or mapping with 'A' (a 3-D spec: a 6x6 "
                   "one, or a planar 3x3 one lifted to both section planes; docs/spatial.md)")
    m.add_argument("--mu", type=float, required=True, metavar="MU", help="friction coefficient at every contact")
    m.add_argument("--mu-spread", action="store_true",
                   help="unequal frictions: every fixture edge and corner gets its own coefficient in each trial, "
                   "uniform in [0, MU]")
    m.add_argument("--engine", choices=("quasi-static", "mujoco"), default="quasi-static",
                   help="quasi-static (default): rigid contacts, every contact mode solved; mujoco: the same starts "
                   "in MuJoCo, the law realised as a damper (pip install 'admsel[mujoco]'; docs/device.md)")
    m.add_argument("--jam-policy", choices=("any", "if_no_slide"), default="any",
                   help="any (default): a consistent jam ends the trial, also where sliding is consistent too; "
                   "if_no_slide: only where no sliding or free motion is consistent")
    m.add_argument("--tolerances", nargs="?", const="uniform", choices=("uniform", "corners"), default=None,
                   help="draw every trial's geometry from the spec's tolerances: box as well as its start: uniform "
                   "(the default of the flag; the same starts as without it) or corners (the trials cycle over the "
                   "box's corners); one initial set for every geometry: the report's, else the box's (the landing "
                   "covered at the nominal drawing and at every corner)")
    m.add_argument("--trials", type=_positive, default=100, metavar="N", help="number of trials (default 100)")
    m.add_argument("--seed", type=_seed, default=0, metavar="S", help="seed of the initial poses (default 0)")
    m.add_argument("-o", "--output", metavar="PATH", help="report path (default results/<name>.simulate.json)")
    m.add_argument("--plot", metavar="PNG", help="draw the fixture, a few trajectories and the worst failure, and "
                   "their height, tilt and contact force against time (needs matplotlib: pip install 'admsel[plot]')")
    m.add_argument("--trials-detail", action="store_true",
                   help="keep the per-trial keys in the report (outcomes, trajectories, force_trajectories, the worst "
                   "failure's trajectory); by default it has the summary only")
    m.add_argument("--trajectories", metavar="CSV", help="write every trial's every step: trial, t, x, y, theta, "
                   "contacts, force, outcome (t: the simulation's time; docs/cli.md)")
    m.add_argument("--animate", metavar="GIF", help="write a GIF of the worst trial and a typical one, to scale "
                   "(needs matplotlib: pip install 'admsel[plot]')")
    m.add_argument("--quiet", action="store_true", help="print nothing but errors")

    ex = sub.add_parser("examples", help="list the example problems shipped with admsel, or copy one to start from",
                        description="Without NAME, list the example specs the package ships (the repository's "
                        "problems/). With NAME, write NAME.yaml into DIR (default: the current directory; an existing "
                        "file is not overwritten), ready for admsel solve NAME.yaml.")
    ex.add_argument("name", nargs="?", help="an example's name, e.g. peg (the paper's Section VI peg-in-hole)")
    ex.add_argument("-o", "--output", metavar="DIR", default=".", help="folder to copy it into (default .)")
    ex.add_argument("--quiet", action="store_true", help="print nothing but errors")

    sh = sub.add_parser("show", help="draw the problem: fixture, part, feature points, every state's boundary "
                        "configurations", description="Draw the fixture (edges and vertices named), the part at "
                        "its mated pose with its feature points and v0, and for every contact state the part at "
                        "the corners of its (theta, delta) box (two-point states: at the ends of its theta box, "
                        "both contacts held). Needs matplotlib: pip install 'admsel[plot]'.")
    sh.add_argument("spec", help="problem spec (YAML)")
    sh.add_argument("-o", "--output", metavar="PNG", help="picture path (default results/<name>.show.png)")
    sh.add_argument("--guarantee", choices=("instant", "insertion"), default="instant",
                    help="insertion: draw the certified set of --guarantee insertion (its states up to Theta, cut "
                    "to the funnel) and the initial set, instead of the spec's states")
    sh.add_argument("--tilt-max", type=float, default=None, metavar="DEG",
                    help="insertion: Theta (default: the spec's insertion.tilt_max_deg, else initial tilts + 1.5)")
    sh.add_argument("--A", dest="a_file", metavar="FILE|REPORT",
                    help="also mark this admittance's compliance centre on the overview (docs/device.md)")
    sh.add_argument("--quiet", action="store_true", help="print nothing but errors")
    return p


def parse_grid(text: str, flag: str = "--grid") -> tuple[int, int, int]:
    """``"NT,ND,NMU"`` -> three integers in [2, 2001]."""
    try:
        vals = tuple(int(p) for p in text.split(","))
    except ValueError:
        vals = ()
    if len(vals) != 3 or min(vals) < 2 or max(vals) > 2001:
        raise admsel.UsageError(f"{flag} {text!r}: expected N_THETA,N_DELTA,N_MU, integers in [2, 2001]")
    if vals[0] * vals[1] * vals[2] ** 2 > 1_000_000:  # the API's limit (admsel.api.MAX_GRID_SAMPLES), by flag
        raise admsel.UsageError(f"{flag} {text!r}: N_THETA * N_DELTA * N_MU**2 = {vals[0] * vals[1] * vals[2] ** 2} "
                                "samples per state: expected at most 1000000")
    return vals  # type: ignore[return-value]


def parse_range(text: str, flag: str) -> list[float]:
    """``START:STOP:N`` -> N evenly spaced values (N = 1 gives START)."""
    parts = text.split(":")
    try:
        start, stop, n = float(parts[0]), float(parts[1]), int(parts[2])
        if len(parts) != 3 or n < 1 or n > 10_000:
            raise ValueError
    except (ValueError, IndexError):
        raise admsel.UsageError(f"{flag} {text!r}: expected START:STOP:N with N in [1, 10000]") from None
    return [float(v) for v in np.linspace(start, stop, n)] if n > 1 else [start]


def parse_options(items: list[str]) -> dict[str, object]:
    """``KEY=VALUE`` strings to a dict (ints and floats converted)."""
    out: dict[str, object] = {}
    for it in items:
        key, _, val = it.partition("=")
        for conv in (int, float):
            try:
                out[key] = conv(val)
                break
            except ValueError:
                continue
        else:
            out[key] = val
    return out


def _mu(value: float | None) -> float | None:
    """``--mu`` checked with the flag's name in the message (the API checks it again, as ``mu``)."""
    if value is not None and not (value >= 0 and value < 1e6):
        raise admsel.UsageError(f"--mu {value}: expected a number in [0, 1e6)")
    return value


def _need(extra: str, flag: str) -> None:
    """The optional extra a flag needs, checked before any work (the message names the flag)."""
    try:
        admsel.check_extra(extra)
    except admsel.MissingExtra as err:
        raise admsel.MissingExtra(f"{flag}: {err}") from None


def _writable(args, out: Path, *more: tuple[str, str | Path | None]) -> Path:
    """Check the report path and any further ``(flag, path)`` outputs before any work (exit 2, one line)."""
    admsel.check_output_path(out, "-o" if getattr(args, "output", None) else "report path")
    for flag, path in more:
        if path:
            admsel.check_output_path(path, flag)
    return out


def report_suffix(g) -> str:
    """The default report name's suffix of a guarantee: ``""`` (instant), ``-nojam``, ``-insertion``, ``-printed``.

    So that solves of one spec under different guarantees do not overwrite each other, named as the
    committed reports in results/ are.
    """
    if isinstance(g, admsel.Printed):
        return "-printed"
    if isinstance(g, admsel.Insertion):
        return "-insertion"
    return "-nojam" if getattr(g, "no_jam", False) else ""


def _solve(args) -> int:
    if admsel.dimension_of(args.spec) == 3:
        return _solve_spatial(args)
    if args.lift:
        raise admsel.UsageError(f"--lift: for a 3-D spec only ({args.spec} is planar)")
    args.starts = 8 if args.starts is None else args.starts
    g = admsel.from_flags(args.guarantee, no_jam=args.no_jam, no_jam_grid=args.no_jam_grid, tilt_max=args.tilt_max,
                          conditions=args.conditions, f2p=args.printed_f2p, rule29=args.printed_29,
                          repair=args.printed_repair, solver=args.solver, funnel=args.funnel)
    p = _limits(admsel.load(args.spec, dict(kv.split("=", 1) for kv in args.set_)), args)
    out = _writable(args, Path(args.output) if args.output else Path("results") / f"{p.name}{report_suffix(g)}.json")
    try:
        r = p.solve(args.starts, args.seed, guarantee=g, solver=args.solver,
                    ipopt_options=parse_options(args.ipopt_option))
    except admsel.SolveError as err:  # the solver failed: a report that says so
        admsel.write_json(out, err.report)
        raise admsel.SolveError(f"{err} (report: {out})", err.report) from err
    r.write(out)
    _say(args, r.summary(str(out)))
    return EXIT_OK if r.status == "optimal" else EXIT_NOT_OPTIMAL


def _spatial_refuse(args, flags) -> None:
    """Refuse, by name, a flag a 3-D spec does not take yet."""
    for flag, given in flags:
        if given:
            raise admsel.UsageError(f"{flag}: not for a 3-D spec yet (dimension: 3; docs/spatial.md)")


def _solve_spatial(args) -> int:
    """``admsel solve`` of a 3-D spec: the scenario program, re-checked by sampling (docs/spatial.md)."""
    _spatial_refuse(args, (("--guarantee insertion", args.guarantee != "instant"), ("--no-jam", args.no_jam),
                           ("--set", args.set_), ("--solver sqp", args.solver != "ipopt"),
                           ("--conditions printed", args.conditions != "sound"), ("--max-force", args.max_force),
                           ("--ipopt-option", args.ipopt_option), ("--tilt-max", args.tilt_max is not None),
                           ("--funnel", args.funnel)))
    s = admsel.load_spatial(args.spec)
    out = _writable(args, Path(args.output) if args.output else Path("results") / f"{s.name}.json")
    cond = _limit(args.max_condition, "--max-condition")
    if cond == "none" or cond is None:
        cond = 1000.0
    log = None if args.quiet else (lambda line: print(line, file=sys.stderr, flush=True))
    r = admsel.solve_spatial(args.spec, SPATIAL_STARTS if args.starts is None else args.starts, args.seed,
                             lift=args.lift, max_condition=float(cond), log=log)
    r.write(out)
    _say(args, r.summary(str(out)))
    return EXIT_OK if r.status == "optimal" else EXIT_NOT_OPTIMAL


def _verify_spatial(args) -> int:
    """``admsel verify`` of a 3-D report or spec: the sampled 3-D check on fresh walks."""
    _spatial_refuse(args, (("--guarantee", args.guarantee), ("--funnel", args.funnel), ("--spec", args.spec),
                           ("--largest-mu", args.largest_mu), ("--tilt-max", args.tilt_max is not None),
                           ("--grid", args.grid != "41,41,11")))
    stem = Path(args.target).stem if args.target.endswith(".json") else admsel.load_spatial(args.target).name
    out = _writable(args, Path(args.output) if args.output else Path("results") / f"{stem}.verify.json")
    v = admsel.verify_spatial(args.target, A=args.a_file, mu=_mu(args.mu), model=args.model,
                              walks=400 if args.walks is None else args.walks,
                              seed=2 if args.seed is None else args.seed)
    v.write(out)
    chk = v["exact_check"]
    _say(args, f"admsel verify  {v['name']} (3-D, {chk['model']}: sampled, not a certificate)  mu = {v['mu']:g}\n"
               f"samples    {chk['samples']} at {chk['configurations']} configurations ({chk['walks']} walks, seed "
               f"{chk['seed']}; {chk['unjudged']} at three contacts or more, not judged)\n"
               f"result     {'passed' if v['passed'] else 'FAILED'}: {chk['violations']} violating "
               f"({chk['guarantee']} model)\n{_spatial_worst(chk)}report     {out}")
    return EXIT_OK if v["passed"] else EXIT_NOT_OPTIMAL


def _spatial_worst(chk: dict) -> str:
    """The summary line of a failed 3-D check's worst sample (a stick before any margin), or nothing."""
    w = chk["worst"]
    if not (w and w.get("violating")):
        return ""
    how = "sticks" if w["margin"] is None else f"margin {w['margin']:+.3g}"
    ang, pos = w["angles_deg"], w["position"]
    return (f"worst      {w['state']} {w['mode']} ({how}) at mu {w['mu']:.4g}: tilt ({ang[0]:.3g}, {ang[1]:.3g}) deg, "
            f"yaw {ang[2]:.3g} deg, at ({pos[0]:.4g}, {pos[1]:.4g}, {pos[2]:.4g})\n")


def _verify(args) -> int:
    if _is_spatial_target(args.target):
        return _verify_spatial(args)
    for flag, given in (("--walks", args.walks), ("--seed", args.seed)):
        if given is not None:
            raise admsel.UsageError(f"{flag}: for a 3-D target only (a planar check is a grid: --grid)")
    grid = parse_grid(args.grid)
    if args.funnel and args.guarantee == "instant":
        raise admsel.UsageError("--funnel applies to --guarantee insertion only")
    g = (admsel.from_flags("insertion", funnel=args.funnel) if args.funnel
         else admsel.from_flags(args.guarantee) if args.guarantee else None)
    # beside a report, named after it (results/peg-nojam.json -> results/peg-nojam.verify.json); for a spec, by name
    stem = Path(args.target).stem if args.target.endswith(".json") else admsel.load(args.spec or args.target).name
    out = _writable(args, Path(args.output) if args.output else Path("results") / f"{stem}.verify.json")
    v = admsel.verify(args.target, spec=args.spec, A=args.a_file, mu=_mu(args.mu), guarantee=g, model=args.model,
                      grid=grid, largest_mu=args.largest_mu, tilt_max=args.tilt_max)
    v.write(out)
    _say(args, v.summary(str(out)))
    return EXIT_OK if v.passed else EXIT_NOT_OPTIMAL


def _bound(args) -> int:
    if args.conditions == "printed":
        raise admsel.UsageError("--conditions printed: bound maximises mu over the exact conditions at sampled "
                                "configurations, not over sufficient ones, so there are no printed conditions to "
                                "use (compare with admsel solve --conditions printed)")
    p = admsel.load(args.spec, dict(kv.split("=", 1) for kv in args.set_))
    out = _writable(args, Path(args.output) if args.output else Path("results") / f"{p.name}.bound.json")
    rep = p.bound(args.grid, policy=args.policy, no_jam_grid=args.no_jam_grid, starts=args.starts, seed=args.seed)
    rep.write(out)
    _say(args, rep.summary(str(out)))
    return EXIT_OK if rep["status"] == "optimal" else EXIT_NOT_OPTIMAL


def _point_words(point: dict) -> tuple[str, str]:
    """A sweep point's place and its mu_M, as a progress line says them (the cap mu_max named as such)."""
    if "initial_tilt_deg" in point:
        where = f"initial tilt {point['initial_tilt_deg']:g} deg"
    elif "scale" in point:
        where = f"tolerance scale {point['scale']:g}"
    else:
        where = f"theta_M = {point['theta_M_deg']:g} deg" + (
            "" if point["delta_M"] is None else f", delta_M = {point['delta_M']:g}")
    mu = "-" if point["mu_M"] is None else f"{point['mu_M']:.6f}"
    if "mu_M = mu_max" in point.get("active_bounds", []):
        mu += " (the cap options.mu_max: the conditions do not bound mu_M here)"
    return where, mu


def _sweep(args) -> int:
    insertion = args.guarantee == "insertion"
    tolerance = args.tolerance is not None
    if not tolerance and (args.no_jam or args.scale):
        raise admsel.UsageError("--no-jam and --scale apply to --tolerance NAME sweeps only (the theta_M/delta_M "
                                "sweep's parametric NLP has no no-jam rows)")
    if not insertion and (args.initial_tilt or args.tilt_max is not None or args.funnel):
        raise admsel.UsageError("--initial-tilt, --tilt-max and --funnel apply to --guarantee insertion only")
    if insertion and args.conditions == "printed":
        raise admsel.UsageError("--conditions printed: the paper's conditions are instant ones (not with "
                                "--guarantee insertion)")
    g = (admsel.from_flags("insertion", tilt_max=args.tilt_max, funnel=args.funnel) if insertion else
         admsel.from_flags(conditions=args.conditions, no_jam=args.no_jam, no_jam_grid=args.no_jam_grid,
                           f2p=args.printed_f2p, rule29=args.printed_29, repair=args.printed_repair))
    scales = parse_range(args.scale, "--scale") if args.scale else None
    tilts = parse_range(args.initial_tilt, "--initial-tilt") if args.initial_tilt else None
    thetas = parse_range(args.theta_max, "--theta-max") if args.theta_max else None
    deltas = parse_range(args.delta_max, "--delta-max") if args.delta_max else None
    exact_grid = parse_grid(args.exact_grid, "--exact-grid")
    if args.plot:
        _need("plot", "--plot")
    if args.dask:
        _need("dask", "--dask")
    p = admsel.load(args.spec)
    p = _limits(p, args) if insertion or tolerance else p
    if not (insertion or tolerance) and (args.max_condition is not None or args.max_force is not None):
        raise admsel.UsageError("--max-condition and --max-force apply to --guarantee insertion and --tolerance "
                                "sweeps (the instant sweep's parametric NLP has no device limits: use admsel front)")
    if tolerance and not (args.tolerance and all(ch.isalnum() or ch in "-_" for ch in args.tolerance)):
        raise admsel.UsageError(f"--tolerance {args.tolerance!r}: expected the name of a tolerances: entry (letters, "
                                "digits, '-' or '_'), or all")
    stem = (f"{p.name}-tolerance-{args.tolerance}{report_suffix(g)}" if tolerance
            else f"{p.name}{'-insertion' * insertion}")
    out = Path(args.output) if args.output else Path("results") / f"{stem}.sweep.json"
    _writable(args, out, ("journal", out.with_name(out.name + ".journal.jsonl")), ("csv", out.with_suffix(".csv")),
              ("--plot", args.plot))
    bar = None

    def progress(point, n_done, n_all):
        nonlocal bar
        if args.quiet:
            return
        where, mu = _point_words(point)
        if sys.stderr.isatty():  # a bar on a terminal; plain lines in a log
            from tqdm import tqdm

            if bar is None:
                bar = tqdm(total=n_all, initial=n_done - 1, unit="point", file=sys.stderr)
            bar.set_postfix_str(f"{where}: {point['status']}, mu_M = {mu}", refresh=False)
            bar.update(n_done - bar.n)
        else:
            print(f"[{n_done}/{n_all}] {where}: {point['status']}, mu_M = {mu} ({point['time_s']:.1f} s)",
                  flush=True)

    try:
        res = p.sweep(thetas, deltas, output=out, workers=args.workers, starts=args.starts, seed=args.seed,
                      chain_length=args.chain_length, exact_grid=exact_grid, dask=args.dask, progress=progress,
                      guarantee=g, initial_tilt=tilts, tolerance=args.tolerance, scale=scales)
    finally:
        if bar is not None:
            bar.close()
    if args.plot:
        res.plot(args.plot)
    _say(args, res.summary(str(out)) + (f" and {args.plot}" if args.plot else ""))
    return EXIT_OK if all(pt["status"] == "optimal" for pt in res["points"]) else EXIT_NOT_OPTIMAL


def parse_log_range(text: str, flag: str) -> list[float]:
    """``LO:HI:N`` -> N log-spaced values from LO to HI (both >= 1)."""
    parts = text.split(":")
    try:
        lo, hi, n = float(parts[0]), float(parts[1]), int(parts[2])
        if len(parts) != 3 or not (1 <= lo <= hi < 1e9) or not 1 <= n <= 1000:
            raise ValueError
    except (ValueError, IndexError):
        raise admsel.UsageError(f"{flag} {text!r}: expected LO:HI:N with 1 <= LO <= HI < 1e9 and N in [1, 1000]") \
            from None
    return [float(v) for v in np.geomspace(lo, hi, n)] if n > 1 else [lo]


def _front(args) -> int:
    g = admsel.from_flags(args.guarantee, no_jam=args.no_jam, tilt_max=args.tilt_max)
    limits = parse_log_range(args.max_condition, "--max-condition")
    grid = parse_grid(args.exact_grid, "--exact-grid")
    plot = args.plot
    if plot:
        _need("plot", "--plot")
    p = _limits(admsel.load(args.spec), args, condition=False)
    out = Path(args.output) if args.output else Path("results") / f"{p.name}.front.json"
    if plot is None:
        try:
            admsel.check_extra("plot")
            plot = str(out.with_suffix(".png"))
        except admsel.MissingExtra:
            plot = None
    _writable(args, out, ("csv", out.with_suffix(".csv")), ("--plot" if args.plot else "picture", plot))

    def progress(point, n_done, n_all):
        if not args.quiet:
            mu = "-" if point["mu_M"] is None else f"{point['mu_M']:.6f}"
            print(f"[{n_done}/{n_all}] max_condition {point['max_condition']:.4g}: {point['status']}, mu_M = {mu} "
                  f"({point['time_s']:.1f} s)", file=sys.stderr, flush=True)

    res = p.front(limits, guarantee=g, starts=args.starts, seed=args.seed, exact_grid=grid, order=args.order,
                  progress=progress)
    res.write(out)
    admsel.write_text(out.with_suffix(".csv"), res.csv())
    if plot:
        res.plot(plot)
    _say(args, res.summary(str(out)) + (f"\npicture    {plot}" if plot else
                                        "\npicture    none (pip install 'admsel[plot]')"))
    return EXIT_OK if all(pt["status"] == "optimal" for pt in res["points"]) else EXIT_NOT_OPTIMAL


def _enumerate(args) -> int:
    p = admsel.load(args.spec, states=False)
    out = _writable(args, Path(args.output) if args.output else Path("results") / f"{p.name}.states.yaml")
    en = p.enumerate()
    en.write(out)
    _say(args, admsel.summaries.enumerate_summary(en, str(out)))
    return EXIT_OK if en.outside == 0 and not en.to_edit else EXIT_NOT_OPTIMAL


def _is_spatial_target(path: str) -> bool:
    """True for a 3-D spec or a report of one (``dimension: 3``)."""
    if path.endswith(".json"):
        try:
            doc = json.loads(Path(path).read_text())
        except (OSError, ValueError):
            return False
        return isinstance(doc, dict) and doc.get("dimension") == 3
    try:
        return admsel.dimension_of(path) == 3
    except admsel.SpecError:
        return False


def _simulate(args) -> int:
    _mu(args.mu)
    if admsel.dimension_of(args.spec) == 3:
        return _simulate_spatial(args)
    p = admsel.load(args.spec)
    out = _writable(args, Path(args.output) if args.output else Path("results") / f"{p.name}.simulate.json",
                    ("--plot", args.plot), ("--trajectories", args.trajectories), ("--animate", args.animate))
    for flag, path in (("--plot", args.plot), ("--animate", args.animate)):
        if path:
            _need("plot", flag)
    if args.engine == "mujoco":
        _need("mujoco", "--engine mujoco")
    sim = p.simulate(args.a_file, args.mu, args.trials, args.seed, engine=args.engine, mu_spread=args.mu_spread,
                     jam_policy=args.jam_policy, trials_detail=args.trials_detail,
                     history=bool(args.trajectories or args.animate), tolerances=args.tolerances)
    sim.write(out)
    if args.plot:
        sim.plot(args.plot)
    if args.trajectories:
        sim.write_trajectories(args.trajectories)
    if args.animate:
        sim.animate(args.animate)
    _say(args, sim.summary(str(out)) + "".join(f"\n{what:<10} {path}" for what, path in (
        ("picture", args.plot), ("steps", args.trajectories), ("animation", args.animate)) if path))
    return EXIT_OK if sim.success_rate == 1.0 else EXIT_NOT_OPTIMAL


def _simulate_spatial(args) -> int:
    """``admsel simulate`` of a 3-D spec: MuJoCo only, the planar engine's extras refused by name."""
    if args.engine != "mujoco":
        raise admsel.UsageError(f"--engine {args.engine}: {args.spec} is a 3-D spec (dimension: 3), which only "
                                "--engine mujoco simulates (docs/spatial.md)")
    for flag, given in (("--mu-spread", args.mu_spread), ("--jam-policy", args.jam_policy != "any"),
                        ("--tolerances", args.tolerances), ("--plot", args.plot), ("--trajectories", args.trajectories),
                        ("--animate", args.animate)):
        if given:
            raise admsel.UsageError(f"{flag}: not for a 3-D spec yet ({args.spec}: dimension: 3; docs/spatial.md)")
    _need("mujoco", "--engine mujoco")
    s = admsel.load_spatial(args.spec)
    out = _writable(args, Path(args.output) if args.output else Path("results") / f"{s.name}.simulate.json")
    sim = admsel.simulate_spatial(args.spec, args.a_file, args.mu, args.trials, args.seed,
                                  trials_detail=args.trials_detail)
    sim.write(out)
    _say(args, sim.summary(str(out)))
    return EXIT_OK if sim.success_rate == 1.0 else EXIT_NOT_OPTIMAL


def _report_mu(path: str) -> float | None:
    """The ``mu_M`` of a solve report (None for a file that is not one).

    (The package's ``admsel.files.report_document``; the CLI stands on the package's face only.)
    """
    if not path.endswith(".json"):
        return None
    try:
        rep = json.loads(Path(path).read_text())
    except (OSError, ValueError):
        return None
    mu = rep.get("mu_M") if isinstance(rep, dict) else None
    return float(mu) if isinstance(mu, (int, float)) and not isinstance(mu, bool) else None


def _export(args) -> int:
    mu = args.mu if args.mu is not None else _report_mu(args.a_file)
    if mu is None:
        raise admsel.UsageError(f"--mu is needed: {args.a_file} is not a solve report with a mu_M")
    _mu(mu)
    if admsel.dimension_of(args.spec) == 3:
        _need("mujoco", "export --mjcf")
        admsel.check_output_path(args.mjcf, "--mjcf")
        text = admsel.mjcf_spatial_text(args.spec, args.a_file, mu, start=args.start)
        note = (f"admsel export {args.spec} (3-D): the scene of admsel simulate with the MuJoCo engine "
                f"(docs/spatial.md), A from {args.a_file}, at mu = {mu:g}. After every mj_step move each part body "
                "to its new pose and set its qpos to 0 (the control loop); start from the keyframe 'start' "
                f"(start {args.start}).")
        admsel.write_text(args.mjcf, "<!-- " + note.replace("--", "- -") + " -->\n" + text)
        _say(args, f"admsel export  {args.spec} (3-D)  mu = {mu:g}  MJCF: {args.mjcf}")
        return EXIT_OK
    p = admsel.load(args.spec)
    admsel.check_output_path(args.mjcf, "--mjcf")
    note = (f"admsel export {p.name}: the scene of admsel simulate with the MuJoCo engine (docs/device.md). "
            f"The joints j0_k follow the eigen-twists of the damper B = (cA)^-1 of {args.a_file}, at mu = {mu:g}; "
            "after every mj_step move the body to its new pose and set qpos to 0 (the control loop). Start from "
            f"the keyframe 'start' (start {args.start}); stop when the part's lowest point is within the custom "
            "numeric cut_off of bottom.")
    while "--" in note:  # XML forbids a double hyphen inside a comment (a path may have one)
        note = note.replace("--", "- -")
    admsel.write_text(args.mjcf, f"<!-- {note} -->\n" + p.mjcf(args.a_file, mu, start=args.start))
    _say(args, f"admsel export  {p.name}  mu = {mu:g}" + (" (the report's mu_M)" if args.mu is None else "")
         + f"  MJCF: {args.mjcf}")
    return EXIT_OK


def _examples(args) -> int:
    if args.name is None:
        print("\n".join(admsel.example_names()))
        return EXIT_OK
    text = admsel.example_text(args.name)
    folder = Path(args.output)
    if folder.exists() and not folder.is_dir():
        raise admsel.UsageError(f"-o {folder}: is a file, expected a folder")
    out = folder / f"{args.name}.yaml"
    if out.exists():
        raise admsel.UsageError(f"{out} exists: not overwritten (remove it, or give -o DIR)")
    admsel.write_text(out, text)
    nxt = (f"admsel simulate {out} --A A.json --mu MU --engine mujoco" if admsel.dimension_of(out) == 3
           else f"admsel solve {out}")
    _say(args, f"admsel examples  {args.name} -> {out}  (next: {nxt})")
    return EXIT_OK


def _show(args) -> int:
    p = admsel.load(args.spec)
    _need("plot", "show")
    tilt = admsel.Insertion(args.tilt_max).tilt_max  # range-checked; Theta of the insertion's certified set only
    g = admsel.Insertion(tilt) if args.guarantee == "insertion" else admsel.Instant()
    out = _writable(args, Path(args.output) if args.output else Path("results") / f"{p.name}.show.png")
    sc = p.show(out, guarantee=g, A=args.a_file)
    _say(args, admsel.summaries.show_summary(p.name, sc, str(out)))
    return EXIT_OK


def _say(args, text: str) -> None:
    if not args.quiet:
        print(text)


COMMANDS = {"solve": _solve, "verify": _verify, "bound": _bound, "sweep": _sweep, "simulate": _simulate,
            "show": _show, "enumerate": _enumerate, "export": _export, "front": _front, "examples": _examples}


def _message(err: BaseException, args) -> str:
    """The one line printed for an expected error."""
    command = args.command
    if isinstance(err, admsel.SpecError):
        return f"admsel: {err}"
    if isinstance(err, admsel.ConditionError):  # a state whose conditions can never hold: the spec's problem
        return f"admsel: {getattr(args, 'spec', None) or command}: {err}"
    if isinstance(err, admsel.SolveError):
        return f"admsel: solver failure: {err}"
    if isinstance(err, KeyboardInterrupt):
        return "admsel: interrupted"
    return f"admsel {command}: error: {err}"


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``admsel`` console script.

    Args:
        argv: the arguments (default ``sys.argv[1:]``).

    Returns:
        The exit code (:data:`EXIT_CODES`).
    """
    args = build_parser().parse_args(argv)
    try:
        return COMMANDS[args.command](args)
    except BaseException as err:  # never a traceback for the user
        if isinstance(err, SystemExit):
            raise
        code = next((c for kind, c in EXIT_CODES if isinstance(err, kind)), None)
        if code is None:
            msg = str(err).splitlines()[0] if str(err) else type(err).__name__
            print(f"admsel: internal error: {type(err).__name__}: {msg}", file=sys.stderr)
            return EXIT_NOT_OPTIMAL
        print(_message(err, args).splitlines()[0], file=sys.stderr)
        return code


if __name__ == "__main__":
    sys.exit(main())
