"""Command line: ``admsel solve|verify|bound|sweep|simulate|show ...``.

Exit codes: solve: 0 optimal; 1 solved but not optimal (the report is written with that status) or
a solver failure; verify: 0 error-reducing everywhere on the grid, 1 not; both: 2 bad input (one
line on stderr, nothing written).
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from pathlib import Path

from admsel import __version__

EXIT_OK, EXIT_NOT_OPTIMAL, EXIT_BAD_INPUT = 0, 1, 2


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


def _add_starts(p: argparse.ArgumentParser, default: int, what: str = "starts") -> None:
    p.add_argument("--starts", type=_positive, default=default, metavar="N",
                   help=f"{what}: the deterministic one plus N-1 seeded random ones (default {default})")
    p.add_argument("--seed", type=int, default=0, metavar="S", help="seed of the random starts (default 0)")


def _add_output(p: argparse.ArgumentParser, default: str) -> None:
    p.add_argument("-o", "--output", metavar="PATH", help=f"report path (default {default})")
    p.add_argument("--quiet", action="store_true", help="print nothing but errors")


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="admsel", description="Admittance selection for force-guided assembly of "
                "polygonal parts despite friction (Huang & Schimmels 2004), with sound conditions.")
    p.add_argument("--version", action="version", version=f"admsel {__version__}")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    s = sub.add_parser("solve", help="maximise mu_M over admittances for a spec and write a JSON report",
                       description="Compile the spec's contact states into certificate rows "
                       "(Propositions 1-5, condition (8)), maximise mu_M with IPOPT from several "
                       "starts, re-check the best point with numpy and by sampling eq. (7), and "
                       "write results/<name>.json.")
    s.add_argument("spec", help="problem spec (YAML), e.g. problems/peg.yaml")
    _add_starts(s, 8)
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
    _add_output(s, "results/<name>.json")

    v = sub.add_parser("verify", help="check an admittance against the exact conditions on a dense grid",
                       description="Sample every contact state's box and mu in [0, mu_M] (two-point "
                       "states: mu1, mu2 independently), solve every contact mode, and check that "
                       "every consistent motion reduces error. Reads a solve report (its spec, A and "
                       "mu_M), or a spec with --A and --mu. Writes results/<name>.verify.json.")
    v.add_argument("target", help="a solve report (results/NAME.json) or a spec (YAML)")
    v.add_argument("--spec", metavar="SPEC", help="spec to use instead of the report's spec_file")
    v.add_argument("--A", dest="a_file", metavar="FILE", help="admittance: JSON/YAML 3x3 list or a mapping with 'A'")
    v.add_argument("--mu", type=float, metavar="MU", help="friction bound (default: the report's mu_M)")
    v.add_argument("--model", choices=("rigid", "sliding"), default="rigid",
                   help="rigid (default): sticks and jams are failures; sliding: the paper's eq. (7) only")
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
    _add_output(v, "results/<name>.verify.json")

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
    w.add_argument("--workers", type=_positive, default=os.cpu_count() or 1, metavar="K",
                   help="worker processes (default: the number of cores)")
    w.add_argument("--dask", metavar="ADDRESS",
                   help="run the points on a Dask distributed scheduler at ADDRESS (pip install 'admsel[dask]')")
    w.add_argument("--chain-length", type=_positive, default=8, metavar="N",
                   help="points per warm-start chain along theta_M; 1: every point an independent multistart "
                   "(default 8)")
    w.add_argument("--exact-grid", default="21,21,6", metavar="NT,ND,NMU",
                   help="sampled eq. (7) check of each point (default 21,21,6)")
    w.add_argument("--plot", metavar="PNG", help="also draw mu_M against theta_M (per delta_M), or a heat map "
                   "for a 2-D grid (pip install 'admsel[plot]')")
    _add_starts(w, 8, "starts per multistart")
    _add_output(w, "results/<name>.sweep.json")

    x = sub.add_parser("export", help="write the MuJoCo scene (MJCF) of a spec: fixture, part, damper actuators",
                       description="Write the scene admsel simulate --engine mujoco uses, for one part at its mated "
                       "pose: the fixture as convex prisms, the part on slide-slide-hinge joints, and the admittance "
                       "law as a damper B = (cA)^-1 on three velocity actuators (docs/device.md has the ten-line "
                       "control loop that keeps them in the body frame).")
    x.add_argument("spec", help="problem spec (YAML)")
    x.add_argument("--mjcf", required=True, metavar="FILE", help="the MJCF file to write")
    x.add_argument("--A", dest="a_file", metavar="FILE|REPORT", help="admittance (default: the identity)")
    x.add_argument("--mu", type=float, default=0.5, metavar="MU", help="friction coefficient (default 0.5)")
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
                   help="admittance: a solve report, or JSON/YAML 3x3 list or mapping with 'A'")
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
    m.add_argument("--trials", type=_positive, default=100, metavar="N", help="number of trials (default 100)")
    m.add_argument("--seed", type=int, default=0, metavar="S", help="seed of the initial poses (default 0)")
    m.add_argument("-o", "--output", metavar="PATH", help="report path (default results/<name>.simulate.json)")
    m.add_argument("--plot", metavar="PNG", help="draw the fixture, a few trajectories and the worst failure "
                   "(needs matplotlib: pip install 'admsel[plot]')")
    m.add_argument("--quiet", action="store_true", help="print nothing but errors")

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


def _solve(args) -> int:
    from dataclasses import replace

    from admsel.conditions import ConditionError
    from admsel.report import error_report, run_solve, summary, to_json, write_atomic
    from admsel.solve import parse_ipopt_options
    from admsel.spec import SpecError, load_spec

    overrides = dict(kv.split("=", 1) for kv in args.set_)
    try:
        spec = load_spec(args.spec, overrides)
        ipopt = parse_ipopt_options(args.ipopt_option)
    except (SpecError, ValueError) as err:
        print(f"admsel: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    out = Path(args.output) if args.output else Path("results") / f"{spec.name}.json"
    if args.guarantee == "insertion":
        if args.no_jam:
            print("admsel solve: error: --no-jam: the insertion guarantee certifies no jam itself, over every "
                  "two-point state (drop --no-jam)", file=sys.stderr)
            return EXIT_BAD_INPUT
        if args.tilt_max is not None:
            if not 0 < args.tilt_max < 90:
                print(f"admsel solve: error: --tilt-max {args.tilt_max}: expected degrees in (0, 90)", file=sys.stderr)
                return EXIT_BAD_INPUT
            spec = replace(spec, insertion=replace(spec.insertion, tilt_max_deg=args.tilt_max))
    elif args.tilt_max is not None:
        print("admsel solve: error: --tilt-max: only with --guarantee insertion", file=sys.stderr)
        return EXIT_BAD_INPUT
    try:
        report = run_solve(spec, n_starts=args.starts, seed=args.seed, ipopt_options=ipopt,
                           no_jam_grid=args.no_jam_grid if args.no_jam else None, method=args.solver,
                           guarantee=args.guarantee)
    except ConditionError as err:  # a state whose conditions can never hold: the spec's problem
        print(f"admsel: {spec.file}: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except SpecError as err:  # the insertion guarantee's own checks of the spec (initial set, enumeration)
        print(f"admsel: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except Exception as err:  # a CasADi/IPOPT failure: say so, write a report that says so
        msg = str(err).splitlines()[0] if str(err) else type(err).__name__
        write_atomic(out, to_json(error_report(spec, f"{type(err).__name__}: {msg}")))
        print(f"admsel: solver failure: {type(err).__name__}: {msg} (report: {out})", file=sys.stderr)
        return EXIT_NOT_OPTIMAL
    write_atomic(out, to_json(report))
    if not args.quiet:
        print(summary(report, str(out)))
    return EXIT_OK if report["status"] == "optimal" else EXIT_NOT_OPTIMAL


def _verify(args) -> int:
    from admsel.report import to_json, write_atomic
    from admsel.spec import SpecError
    from admsel.verify import load_target, parse_grid, run_verify, run_verify_insertion, summary, summary_insertion

    try:
        grid = parse_grid(args.grid)
        if args.mu is not None and not (args.mu >= 0 and args.mu < 1e6):
            raise ValueError(f"--mu {args.mu}: expected a number in [0, 1e6)")
        spec, a, mu = load_target(args.target, args.spec, args.a_file, args.mu)
    except (SpecError, ValueError) as err:
        print(f"admsel: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    guarantee, tilt = args.guarantee, args.tilt_max
    if args.target.endswith(".json"):
        import json

        meta = json.loads(Path(args.target).read_text())
        guarantee = guarantee or meta.get("guarantee", "instant")
        if tilt is None and guarantee == "insertion" and isinstance(meta.get("insertion"), dict):
            tilt = meta["insertion"].get("tilt_max_deg")
    guarantee = guarantee or "instant"
    out = Path(args.output) if args.output else Path("results") / f"{spec.name}.verify.json"
    if guarantee == "insertion":
        if tilt is not None and not 0 < tilt < 90:
            print(f"admsel verify: error: --tilt-max {tilt}: expected degrees in (0, 90)", file=sys.stderr)
            return EXIT_BAD_INPUT
        try:
            rep = run_verify_insertion(spec, a, mu, grid, tilt, args.largest_mu)
        except SpecError as err:
            print(f"admsel: {err}", file=sys.stderr)
            return EXIT_BAD_INPUT
        write_atomic(out, to_json(rep))
        if not args.quiet:
            print(summary_insertion(rep, str(out)))
        return EXIT_OK if rep["passed"] else EXIT_NOT_OPTIMAL
    rep = run_verify(spec, a, mu, args.model, grid, args.largest_mu)
    write_atomic(out, to_json(rep))
    if not args.quiet:
        print(summary(rep, str(out)))
    return EXIT_OK if rep["passed"] else EXIT_NOT_OPTIMAL


def _bound(args) -> int:
    from admsel.bound import run_bound
    from admsel.report import to_json, write_atomic
    from admsel.spec import SpecError, load_spec

    try:
        spec = load_spec(args.spec, dict(kv.split("=", 1) for kv in args.set_))
    except SpecError as err:
        print(f"admsel: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    out = Path(args.output) if args.output else Path("results") / f"{spec.name}.bound.json"
    rep = run_bound(spec, grid=args.grid, policy=args.policy, no_jam_grid=args.no_jam_grid,
                    n_starts=args.starts, seed=args.seed)
    write_atomic(out, to_json(rep))
    if not args.quiet:
        mb = "none" if rep["mu_bound"] is None else f"{rep['mu_bound']:.6f}"
        ms = "none" if rep["mu_bound_sliding"] is None else f"{rep['mu_bound_sliding']:.6f}"
        print(f"admsel bound  {rep['name']}  policy {rep['policy']}  grid {rep['grid']} per variable "
              f"({rep['rows']} rows, {rep['no_jam_samples']} no-jam samples)")
        print(f"mu_bound   {mb} ({rep['status']}); sliding policy {ms}")
        print(f"note       {rep['note']}")
        print(f"report     {out}")
    return EXIT_OK if rep["status"] == "optimal" else EXIT_NOT_OPTIMAL


def _sweep(args) -> int:
    from admsel.spec import SpecError, load_document
    from admsel.sweep import run_sweep

    try:
        from admsel.sweep import parse_range, point_document
        from admsel.verify import parse_grid

        if args.theta_max is None and args.delta_max is None:
            raise ValueError("expected --theta-max START:STOP:N, --delta-max START:STOP:N or both")
        thetas = parse_range(args.theta_max, "--theta-max") if args.theta_max else None
        deltas = parse_range(args.delta_max, "--delta-max") if args.delta_max else None
        if deltas is not None and min(deltas) < 0:
            raise ValueError(f"--delta-max {args.delta_max!r}: expected values >= 0")
        exact_grid = parse_grid(args.exact_grid, "--exact-grid")
        base, file, _ = load_document(args.spec)
        name = base.get("name") if isinstance(base, dict) and isinstance(base.get("name"), str) else "sweep"
        if isinstance(base, dict):
            for d in deltas or [None]:  # refuse a point the spec cannot be swept to, before any work
                for th in thetas or [base.get("theta_max_deg")]:
                    point_document(base, file, th, d)
        if args.plot:
            from admsel.plot import PlotUnavailable, _pyplot

            try:
                _pyplot()
            except PlotUnavailable as err:
                raise ValueError(f"--plot: {err}") from None
        if args.dask:
            try:
                import distributed  # noqa: F401
            except ImportError:
                raise ValueError("--dask: dask.distributed is not installed (pip install 'admsel[dask]')") from None
    except (SpecError, ValueError) as err:
        print(f"admsel: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    out = Path(args.output) if args.output else Path("results") / f"{name}.sweep.json"
    bar = None

    def progress(point, n_done, n_all):
        nonlocal bar
        if args.quiet:
            return
        mu = "-" if point["mu_M"] is None else f"{point['mu_M']:.6f}"
        where = f"theta_M = {point['theta_M_deg']:g} deg" + (
            "" if point["delta_M"] is None else f", delta_M = {point['delta_M']:g}")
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
        res = run_sweep(args.spec, thetas, out, deltas=deltas, workers=args.workers, n_starts=args.starts,
                        seed=args.seed, chain_length=args.chain_length, exact_grid=exact_grid, dask=args.dask,
                        progress=progress)
    except SpecError as err:
        print(f"admsel: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    finally:
        if bar is not None:
            bar.close()
    if args.plot:
        from admsel.plot import plot_sweep

        plot_sweep(res, args.plot)
    if not args.quiet:
        extra = f" and {args.plot}" if args.plot else ""
        print(f"sweep      {len(res['points'])} points -> {out} and {out.with_suffix('.csv')}{extra}")
    return EXIT_OK if all(p["status"] == "optimal" for p in res["points"]) else EXIT_NOT_OPTIMAL


def _enumerate(args) -> int:
    import time

    from admsel.enumerate import dump_document, enumerate_states, state_entries, states_document
    from admsel.report import write_atomic
    from admsel.spec import SpecError, enumeration_problem, load_document, parse_spec

    try:
        doc, file, sha = load_document(args.spec)
        if isinstance(doc, dict) and "generator" in doc:
            raise SpecError(file, "generator", "is given", "a spec with fixture and part, not a generator")
        spec = parse_spec(doc, file, sha, with_states=False)
        if spec.enumeration is None:
            raise SpecError(spec.file, "enumeration", "is missing",
                            "lateral and cut_off (docs/spec.md), which the enumerator needs")
    except SpecError as err:
        print(f"admsel: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    pb = enumeration_problem(spec.part_vertices, spec.part_order, spec.fixture_vertices, spec.fixture_edges,
                             spec.v0, math.degrees(spec.theta_max), spec.enumeration)
    t0 = time.perf_counter()
    try:
        states, info = enumerate_states(pb)
    except ValueError as err:
        print(f"admsel: {spec.file}: fixture.edges: {err} (expected one chain of edges)", file=sys.stderr)
        return EXIT_BAD_INPUT
    elapsed = time.perf_counter() - t0
    entries = state_entries(pb, states)
    out = Path(args.output) if args.output else Path("results") / f"{spec.name}.states.yaml"
    header = (f"Contact states of {spec.file} (sha256 {spec.sha256[:16]}), written by admsel enumerate "
              f"{__version__}.\n{len(states)} states from {info['candidates']} candidate contacts; boxes "
              f"rounded outward to {spec.enumeration.round}.\nVerification: {info['verify_samples']} reachable "
              f"samples on an independent grid, {info['outside']} outside every box.\n"
              "Each note gives the unrounded box and the state's flags; docs/spec.md describes the enumeration.")
    edit = [entries[k]["name"] for k in info["needs_editing"]]
    if edit:
        header += ("\nTO EDIT: no fixed friction sign under v0 (give each a slide by hand): " + ", ".join(edit))
    write_atomic(out, dump_document(states_document(doc, entries), header))
    if not args.quiet:
        print(f"admsel enumerate  {spec.name}  ({spec.file})")
        print(f"states     {len(states)}: " + ", ".join(f"{sum(s.type() == t for s in states)} {t}"
                                                     for t in sorted({s.type() for s in states})))
        print(f"verify     {info['verify_samples']} reachable samples, {info['outside']} outside every box")
        if edit:
            print(f"to edit    {len(edit)} state(s) without a fixed friction sign under v0: " + ", ".join(edit))
        print(f"time       {elapsed:.2f} s")
        print(f"states     {out}")
    return EXIT_OK if info["outside"] == 0 and not edit else EXIT_NOT_OPTIMAL


def _simulate(args) -> int:
    from admsel.insertion import initial_set, report_initial_set
    from admsel.report import to_json, write_atomic
    from admsel.simulate import simulate
    from admsel.spec import SpecError, load_spec
    from admsel.verify import load_matrix

    try:
        if not (args.mu >= 0 and args.mu < 1e6):
            raise ValueError(f"--mu {args.mu}: expected a number in [0, 1e6)")
        spec = load_spec(args.spec)
        a = load_matrix(args.a_file)
        initial = report_initial_set(args.a_file)
        if initial is None:
            initial = initial_set(spec)
    except (SpecError, ValueError) as err:
        print(f"admsel: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    out = Path(args.output) if args.output else Path("results") / f"{spec.name}.simulate.json"
    if args.plot:
        from admsel.plot import PlotUnavailable, _pyplot

        try:
            _pyplot()
        except PlotUnavailable as err:
            print(f"admsel: --plot: {err}", file=sys.stderr)
            return EXIT_BAD_INPUT
    if args.engine == "mujoco":
        from admsel.mujoco_engine import MujocoUnavailable, simulate_mujoco
        from admsel.simulate import initial_poses

        if args.mu_spread or args.jam_policy != "any":
            print("admsel simulate: error: --mu-spread and --jam-policy are options of the quasi-static engine "
                  "(MuJoCo has one friction per run, and its soft contacts creep where a rigid jam would hold)",
                  file=sys.stderr)
            return EXIT_BAD_INPUT
        try:
            rep = simulate_mujoco(spec, a, args.mu, initial_poses(spec, initial, args.trials, args.seed))
        except MujocoUnavailable as err:
            print(f"admsel: simulate --engine mujoco: {err}", file=sys.stderr)
            return EXIT_BAD_INPUT
        rep.update({"seed": args.seed, "initial_set": initial.as_dict()})
    else:
        rep = simulate(spec, a, args.mu, trials=args.trials, seed=args.seed, initial=initial,
                       mu_spread=args.mu_spread, jam_policy=args.jam_policy)
    rep = {"schema": "admsel.simulate/1", "name": spec.name, "spec_file": spec.file, "spec_sha256": spec.sha256,
           "A": a.tolist(), **rep}
    write_atomic(out, to_json(rep))
    if args.plot:
        from admsel.plot import plot_simulation

        plot_simulation(spec, rep, args.plot)
    if not args.quiet:
        fails = ", ".join(f"{k} {v}" for k, v in rep["failures"].items()) or "none"
        ini = rep["initial_set"]
        print(f"admsel simulate  {spec.name}  mu = {args.mu:g}{' (spread: each feature uniform in [0, mu])' if args.mu_spread else ''}"
              f"  {args.trials} trials (seed {args.seed})")
        print(f"initial    tilt [{ini['theta_deg'][0]:.4g}, {ini['theta_deg'][1]:.4g}] deg, lateral "
              f"[{ini['lateral'][0]:.4g}, {ini['lateral'][1]:.4g}], {ini['height']:.4g} above the fixture")
        print(f"success    {rep['success_rate']:.3f}; failures: {fails}")
        if args.engine == "mujoco":
            lr = rep["law_residual"]
            print(f"law        |v - v0 - c A' w| / |v0| in contact: median {lr['p50']:.3g}, p90 {lr['p90']:.3g} "
                  f"({lr['samples']} samples; max tilt {rep['max_tilt_deg']:.1f} deg)")
        else:
            pk = rep["peak_force"]
            print(f"force      peak contact force per trial: median {pk['p50']:.4g}, p90 {pk['p90']:.4g}, "
                  f"p99 {pk['p99']:.4g}, max {pk['max']:.4g} (this A at the spec's v0)")
            print(f"tilt       {rep['left_theta_box']} trial(s) tilted beyond theta_M "
                  f"(max {rep['max_tilt_deg']:.1f} deg); {rep['failures_after_leaving_theta_box']} of the failures "
                  f"came after leaving it; error measure grew in {rep['error_grew']} trial(s)")
        print(f"report     {out}")
    return EXIT_OK if rep["success_rate"] == 1.0 else EXIT_NOT_OPTIMAL


def _export(args) -> int:
    import numpy as np

    from admsel.mujoco_engine import MujocoSettings, mjcf
    from admsel.report import write_atomic
    from admsel.spec import SpecError, load_spec
    from admsel.verify import load_matrix

    try:
        if not (args.mu >= 0 and args.mu < 1e6):
            raise ValueError(f"--mu {args.mu}: expected a number in [0, 1e6)")
        spec = load_spec(args.spec)
        a = load_matrix(args.a_file) if args.a_file else np.eye(3)
    except (SpecError, ValueError) as err:
        print(f"admsel: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    from admsel.initial import start_poses
    from admsel.insertion import initial_set

    st = MujocoSettings()
    init = initial_set(spec)
    start = start_poses(spec, init, 0.5 * (init.theta[0] + init.theta[1]), 0.5 * (init.lateral[0] + init.lateral[1]))
    head = (f"<!-- admsel export {spec.name}: the scene of admsel simulate --engine mujoco (docs/device.md). The "
            f"joints j0_k follow the eigen-twists of the damper B = (cA)^-1 of "
            f"{'the identity' if not args.a_file else args.a_file}; after every mj_step move the body to its new "
            "pose and set qpos to 0 (the ten-line loop). Start from the keyframe 'start'. -->\n")
    write_atomic(args.mjcf, head + mjcf(spec, a, args.mu, st, 1, start=start))
    if not args.quiet:
        print(f"admsel export  {spec.name}  mu = {args.mu:g}  MJCF: {args.mjcf}")
    return EXIT_OK


def _show(args) -> int:
    from admsel.spec import SpecError, load_spec

    try:
        spec = load_spec(args.spec)
        from admsel.plot import PlotUnavailable, _pyplot

        _pyplot()
    except SpecError as err:
        print(f"admsel: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except PlotUnavailable as err:
        print(f"admsel: show: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    from admsel.plot import render_scene
    from admsel.show import certified_scene, scene

    out = Path(args.output) if args.output else Path("results") / f"{spec.name}.show.png"
    if args.guarantee == "insertion":
        from admsel.insertion import prepare

        if args.tilt_max is not None and not 0 < args.tilt_max < 90:
            print(f"admsel show: error: --tilt-max {args.tilt_max}: expected degrees in (0, 90)", file=sys.stderr)
            return EXIT_BAD_INPUT
        try:
            sc = certified_scene(prepare(spec, args.tilt_max))
        except SpecError as err:
            print(f"admsel: {err}", file=sys.stderr)
            return EXIT_BAD_INPUT
    else:
        sc = scene(spec)
    if args.a_file:
        from admsel.show import with_centre
        from admsel.verify import load_matrix

        try:
            sc = with_centre(sc, spec, load_matrix(args.a_file))
        except SpecError as err:
            print(f"admsel: {err}", file=sys.stderr)
            return EXIT_BAD_INPUT
    render_scene(sc, out)
    if not args.quiet:
        n = sum(len(r) for r in sc.rows)
        print(f"admsel show  {spec.name}  {len(sc.rows)} contact states, {n} boundary configurations")
        for note in sc.notes:
            print(f"note       {note}")
        print(f"picture    {out}")
    return EXIT_OK


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``admsel`` console script."""
    args = build_parser().parse_args(argv)
    try:
        if args.command == "solve":
            return _solve(args)
        if args.command == "verify":
            return _verify(args)
        if args.command == "bound":
            return _bound(args)
        if args.command == "sweep":
            return _sweep(args)
        if args.command == "simulate":
            return _simulate(args)
        if args.command == "show":
            return _show(args)
        if args.command == "enumerate":
            return _enumerate(args)
        if args.command == "export":
            return _export(args)
    except KeyboardInterrupt:
        print("admsel: interrupted", file=sys.stderr)
        return 130
    except Exception as err:  # never a traceback for the user
        msg = str(err).splitlines()[0] if str(err) else type(err).__name__
        print(f"admsel: internal error: {type(err).__name__}: {msg}", file=sys.stderr)
        return EXIT_NOT_OPTIMAL
    return EXIT_BAD_INPUT


if __name__ == "__main__":
    sys.exit(main())
