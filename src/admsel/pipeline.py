"""The one solve skeleton and the one verify entry point, for every guarantee (:mod:`admsel.guarantee`).

:func:`run_solve` is ``admsel.Problem.solve`` (and ``admsel solve``): the guarantee builds its rows
and its NLP, solves them (the multistart with its numpy re-check, :mod:`admsel.solve`) and checks
the answer against the exact motion; the skeleton writes the report around them: the header, the
optimum keys, the device reading (:mod:`admsel.device`), the warnings, the timing, and the rule
that a violated sound certificate is never reported as optimal. :func:`run_verify` is
``admsel verify``. Both are pure apart from timing: nothing is written here.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np

from admsel.device import condition_number, force_scale, limit_warnings, rigid_axes
from admsel.enumerate import expand
from admsel.files import header
from admsel.grip import frame_spec, grip_entries, grip_offset, twist_map
from admsel.guarantee import Built, Guarantee, Settings
from admsel.solve import Solution
from admsel.report import EXACT_GRID, SCHEMA, UNSOLVED, device_keys, mu_max_warning, optimum_keys, solver_keys
from admsel.spec import Spec
from admsel.tolerances import at, describe, verify_geometries
from admsel.units import normalized_blocks, scaled
from admsel.version import versions


def run_solve(spec: Spec, guarantee: Guarantee, settings: Settings | None = None) -> dict:
    """Build, solve, re-check and report. Pure apart from timing; writes nothing.

    Raises:
        SpecError: the spec does not fit the guarantee (e.g. an initial set that lands outside
            every state, for the insertion).
        UsageError: the settings do not fit the guarantee.
        ConditionError: a state whose conditions can never hold.
    """
    return solve_report(spec, guarantee, settings)[0]


def solve_report(spec: Spec, guarantee: Guarantee, settings: Settings | None = None,
                 built: Built | None = None) -> tuple[dict, Solution]:
    """:func:`run_solve`, and the solution itself (its ``x`` is what a neighbouring solve warm-starts from).

    ``built``: what ``guarantee.build(spec)`` returns, built already (a front changes only the
    condition limit of its NLP, :func:`admsel.nlp.with_max_condition`).

    Raises:
        SpecError: as for :func:`run_solve`.
        UsageError: as for :func:`run_solve`.
        ConditionError: as for :func:`run_solve`.
    """
    settings = settings or Settings()
    guarantee.validate(spec, settings)
    t0 = time.perf_counter()
    built = built if built is not None else guarantee.build(spec)
    built.blocks = normalized_blocks(built.blocks, built.spec.length_scale)  # rows built without the length scale
    t_build = time.perf_counter() - t0
    if built.geo_bad:  # a geometric check no A can change failed: infeasible whatever IPOPT finds, so it is not run
        sol, start_extra = Solution("infeasible", None, [], dict(settings.ipopt_options or {}), 0.0, 0.0,
                                    built.spec.options.min_eigenvalue, built.spec.length_scale), []
    else:
        sol, start_extra = guarantee.solve(built, settings)
    status = "infeasible" if built.geo_bad else sol.status
    grid = {**EXACT_GRID, **(settings.exact_grid or {})}
    report: dict = {**header(SCHEMA, spec), "guarantee": guarantee.name, "model": guarantee.model,
                    "options": {k: getattr(spec.options, k) for k in spec.options.field_names()},
                    "length_scale": spec.length_scale,
                    **guarantee.report_keys(spec, built), "device": device_keys(spec.device, built),
                    **solver_keys(sol, settings.solver, settings.starts, settings.seed)}
    report["warnings"] = list(built.warnings)
    for s, extra in zip(report["starts"], start_extra):
        s.update(extra)
    t_exact = 0.0
    if sol.x is not None:
        a, mu = sol.a, sol.mu
        t1 = time.perf_counter()
        check = guarantee.check(built, a, mu, grid, status)
        t_exact = time.perf_counter() - t1
        status = check.status
        report.update({**optimum_keys(spec, sol.x, a), **guarantee.solved_keys(built, sol, a, mu), **check.keys,
                       "force_scale": force_scale(built.spec, a, mu, guarantee.model),
                       "condition_number": condition_number(scaled(a, spec.length_scale))})
        report["warnings"] += check.early_warnings
        report["warnings"] += rigid_axes(a, spec.options.epsilon_diag, spec.options.min_eigenvalue, spec.length_scale)
        report["warnings"] += limit_warnings(report["condition_number"], report["force_scale"]["max_force"],
                                             built.spec.device)
        report["warnings"] += check.warnings + mu_max_warning(report, spec)
        report["solver"]["iterations"] = sol.best.iterations
        report["solver"]["best_start"] = sol.best.index
    else:
        report.update({**UNSOLVED, **guarantee.unsolved_keys(built, sol, settings)})
    if built.geo_bad:
        report["diagnosis"] = {"geometric": [f"{g.state}|{g.feature}" for g in built.geo_bad],
                               "families": ["geometric"]}
    report["constraints"]["census"] = guarantee.census_keys(spec, built)
    guarantee.finish(report, built, sol)
    report["status"] = status
    if status == "error" and "error" not in report:
        report["error"] = error_of(report)
    report["timing"] = {"build_s": t_build, "solver_build_s": sol.build_time_s, "ipopt_s": sol.solver_time_s,
                        "per_start_s": [s.time_s for s in sol.starts], "exact_check_s": t_exact}
    report["versions"] = versions()
    return report, sol


def failed_check(exact_check: dict) -> str:
    """The report's ``error`` for a failed sampled check: how many samples failed, where, and how.

    Args:
        exact_check: the report's ``exact_check`` (:func:`admsel.guarantee.base.exact_check_keys`).

    Returns:
        One line: the model, the failing samples of all, each failing state with its failure
        counts, and the first failing sample of the first such state.
    """
    bad = [st for st in exact_check["states"] if st["violations"]]
    per_state = "; ".join(f"'{st['state']}' {st['violations']} ("
                          + ", ".join(f"{k} {v}" for k, v in sorted(st["failures"].items())) + ")" for st in bad)
    first = bad[0].get("first_violation") if bad else None
    at = (f"; first at theta = {first['theta_deg']:.6g} deg, delta {first['delta']}, mu {first['mu']}, "
          f"modes {first['modes']}" if first else "")
    return (f"exact check failed ({exact_check['model']} model): {sum(st['violations'] for st in bad)} of "
            f"{exact_check['samples']} samples violate the certified conditions, in state {per_state}{at}")


def no_start_verified(starts: list[dict]) -> str:
    """The report's ``error`` when no start gave an answer: the starts' outcomes.

    Args:
        starts: the report's ``starts``.

    Returns:
        One line: the counts of the starts' statuses and why none was taken.
    """
    if not starts:
        return "no start was run (--starts 0?)"
    counts: dict[str, int] = {}
    for st in starts:
        counts[st["status"]] = counts.get(st["status"], 0) + 1
    told = ", ".join(f"{n} {k}" for k, n in sorted(counts.items()))
    rows = [st["max_row"] for st in starts if st.get("max_row") is not None]
    best = f"; the smallest largest row was {min(rows):.3g} (expected <= -margin)" if rows else ""
    return f"no start ended with an answer that passes the numpy re-check of its rows ({told}){best}"


def error_of(report: dict) -> str:
    """Which check failed, for a report of status ``error`` (its ``error`` key).

    A failed sampled check of a sound certificate (``exact_check.passed`` false) or, without an
    answer, the multistart in which no start ended verified.

    Args:
        report: the report so far (with ``exact_check`` where an answer was checked, and ``starts``).

    Returns:
        One line.
    """
    ex = report.get("exact_check")
    if isinstance(ex, dict) and not ex.get("passed", True):
        return failed_check(ex)
    if report.get("A") is None:
        return no_start_verified(report.get("starts") or [])
    return "a check of the answer failed (no sampled check reports a failure)"


VERIFY_SCHEMA = "admsel.verify/1"


def unit_scale(a: np.ndarray) -> np.ndarray:
    """``a`` times the power of two that brings its largest entry into [0.5, 1): exact, and the same conditions.

    The conditions are homogeneous in A, so the check may take any positive multiple; this one
    changes no bit of the arithmetic of an A already of order 1 (a trace-1 report's) and keeps
    ``A = 1e308 I`` from overflowing into NaN margins.
    """
    a = np.asarray(a, float)
    _, e = np.frexp(np.abs(a).max())
    return np.ldexp(a, -int(e))


def run_verify(spec: Spec, a: np.ndarray, mu: float, guarantee: Guarantee, *, model: str | None = None,
               grid: tuple[int, int, int] = (41, 41, 11), largest_mu: bool = False) -> dict:
    """The verify report: the exact conditions of ``a`` at ``mu`` sampled on ``grid``, as the guarantee checks them.

    ``model`` (instant guarantees): ``rigid`` or ``sliding``; None: the guarantee's own model.
    ``largest_mu``: also the largest mu at which the check passes on the grid (bisection).
    """
    out = {**header(VERIFY_SCHEMA, spec), "mu_M": mu, "A": np.asarray(a).tolist(),
           "grid": {"n_theta": grid[0], "n_delta": grid[1], "n_mu": grid[2]}}
    a = unit_scale(a)
    if spec.tolerances:  # the insertion's certified set is the part's: a grip offset is verified in its frame
        out.update(verify_over_box(spec, lambda sp, t: guarantee.verify(sp, t @ a @ t.T, mu, model=model, grid=grid,
                                                                        largest_mu=largest_mu),
                                   part_frame=guarantee.name == "insertion"))
    else:
        out.update(guarantee.verify(spec, a, mu, model=model, grid=grid, largest_mu=largest_mu))
    out["versions"] = versions()
    return out


def geometry_spec(spec: Spec, offsets) -> Spec:
    """One geometry of a tolerance box with the states the part can reach *there*.

    An enumerated spec (``contact_states: auto``) is enumerated again at that geometry, so that a
    verify judges the configurations of that part and fixture, not the union over the box (whose
    extra configurations another geometry of the box reaches); hand-written states are kept.
    """
    sp = at(spec, offsets)
    return expand(dataclasses.replace(sp, states=(), box_union=None)) if spec.auto_states else sp


def verify_over_box(spec: Spec, verify_one, part_frame: bool = False) -> dict:
    """A verify of every geometry of a tolerance box (:func:`admsel.tolerances.verify_geometries`), joined.

    ``verify_one(spec_at_geometry, t)`` is a guarantee's verify of ``t A t^T``; ``t`` is the identity
    unless ``part_frame``, where a grip offset ``o`` is verified as the insertion guarantee certifies it: the
    geometry in the part's frame (the grip at its nominal place, :func:`admsel.grip.frame_spec`) and
    ``t = T(o)`` (:func:`admsel.grip.twist_map`). The result has its keys with
    ``samples`` summed, ``passed`` for all, the states of every geometry (named ``state (g<k>)``),
    ``largest_mu`` the smallest per model, and ``geometries`` (each one's ``passed``, ``violations``
    and worst margin: of eq. (7), or for the insertion the worst rate of its funnel) with
    ``worst_geometry``, the one with the most violations, then the worst margin.
    """
    geos = verify_geometries(spec)
    if part_frame and grip_entries(spec):
        frame, g_i = frame_spec(spec), grip_entries(spec)[0]
        specs: dict = {}  # geometries that differ only in the grip share the part's frame (one enumeration)
        outs = []
        for g in geos:
            fixture = tuple((0.0, 0.0) if i == g_i else o for i, o in enumerate(g))
            if fixture not in specs:
                specs[fixture] = geometry_spec(frame, fixture)
            outs.append(verify_one(specs[fixture], twist_map(grip_offset(spec, g))))
    else:
        outs = [verify_one(geometry_spec(spec, g), np.eye(3)) for g in geos]
    joined = dict(outs[0])
    joined["samples"] = int(sum(o["samples"] for o in outs))
    joined["passed"] = all(o["passed"] for o in outs)
    joined["states"] = [{**st, "state": f"{st['state']} (g{k})"} for k, o in enumerate(outs) for st in o["states"]]
    for key in ("not_judged", "tilt_grows_at_theta_max"):
        if key in joined:
            joined[key] = int(sum(o[key] for o in outs))
    if "largest_mu" in joined:
        joined["largest_mu"] = {m: min(o["largest_mu"][m] for o in outs) for m in joined["largest_mu"]}
    rows = []
    for k, (g, o) in enumerate(zip(geos, outs)):
        key = "worst_margin" if "worst_margin" in o["states"][0] else "worst_measure_rate"  # instant / insertion
        margins = [st[key] for st in o["states"] if st.get(key) is not None and np.isfinite(st[key])]
        rows.append({"index": k, "geometry": describe(spec, g), "passed": o["passed"],
                     "violations": int(sum(st["violations"] for st in o["states"])),
                     "worst_margin": max(margins) if margins else None})
    joined["geometries"] = rows
    joined["worst_geometry"] = max(rows, key=lambda r: (r["violations"], -np.inf if r["worst_margin"] is None
                                                        else r["worst_margin"]))["index"]
    joined["timing"] = {"check_s": float(sum(o["timing"].get("check_s", 0.0) for o in outs))}
    return joined
