"""``admsel front``: the certified mu_M against the condition limit of A, a chain of solves warm-started in turn.

A device realises an admittance only up to some stiffness ratio, so the question is not the largest
mu_M but the largest mu_M at each condition number a device can build. The front solves the
max-mu_M problem of one guarantee at log-spaced condition limits ``C_1 < ... < C_n``
(:func:`condition_grid`; ``device.max_condition``, :mod:`admsel.nlp`), in one chain:

* ``tight-first`` (the default): from the tightest limit to the loosest. The first point runs the
  full multistart; every later point starts IPOPT from its neighbour's solution, whose A has a
  condition number below the new limit, so the warm start is feasible for it;
* ``loose-first``: the other way; a warm start then has too large a condition number and is first
  blended toward ``I / 3`` (:func:`admsel.solve`'s start extension).

A warm start that does not end optimal and verified is followed by the full multistart (the warm
start kept as one more candidate), and the best verified start wins, as in :mod:`admsel.sweep`. The
rows are built once: the condition limit is only a bound of the NLP (:func:`admsel.nlp.with_max_condition`).
Every point is a whole solve otherwise (:func:`admsel.pipeline.solve_report`): numpy re-check and the
sampled exact check (on ``exact_grid``, coarser than ``admsel solve``'s by default). The report
(``admsel.front/1``) keeps per point ``max_condition``, ``mu_M``, ``condition_number``,
``force_scale`` (its ``max_force``), ``status``, ``exact_check_passed`` and what it cost.
"""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np

from admsel.device import condition_number, force_scale
from admsel.files import header
from admsel.guarantee import Built, Guarantee, Settings
from admsel.nlp import with_max_condition
from admsel.paper import is_paper_example, paper_a_normalized
from admsel.pipeline import solve_report
from admsel.spec import Spec
from admsel.version import versions

SCHEMA = "admsel.front/1"
ORDERS = ("tight-first", "loose-first")
FRONT_EXACT_GRID = (21, 21, 6)
CSV_FIELDS = ("max_condition", "status", "mu_M", "condition_number", "force_scale", "exact_check_passed",
              "warm_start", "ipopt_runs", "time_s")


def condition_grid(lo: float, hi: float, n: int) -> list[float]:
    """``n`` condition limits log-spaced from ``lo`` to ``hi`` (both >= 1; ``n = 1``: ``lo``)."""
    if n == 1:
        return [float(lo)]
    return [float(v) for v in np.geomspace(lo, hi, n)]


def chain_order(limits: list[float], order: str) -> list[int]:
    """The indices of ``limits`` (ascending) in the order the chain solves them."""
    idx = sorted(range(len(limits)), key=lambda i: limits[i])
    return idx if order == "tight-first" else idx[::-1]


def with_condition(spec: Spec, c: float) -> Spec:
    """The spec with its ``device.max_condition`` set to ``c``."""
    return dataclasses.replace(spec, device=dataclasses.replace(spec.device, max_condition=float(c)))


def point_keys(c: float, report: dict, warm: dict | None, runs: int, time_s: float) -> dict:
    """One point of the front: the limit, the answer, its device figures and what it cost.

    ``warm``: the warm start's own outcome (``status``, ``ipopt_status``), None without one.
    """
    ok = report.get("mu_M") is not None
    return {"max_condition": c, "status": report["status"], "mu_M": report.get("mu_M"),
            "condition_number": report.get("condition_number"),
            "force_scale": report["force_scale"]["max_force"] if ok else None,
            "exact_check_passed": report["exact_check"]["passed"] if ok else None,
            "A_normalized": report.get("A_normalized"), "warm_start": bool(warm and warm["used"]),
            "warm": warm, "ipopt_runs": runs, "time_s": time_s}


def built_at(built: Built, c: float) -> Built:
    """A guarantee's build with another condition limit: the same rows, the NLP's bound on ``w`` moved."""
    return dataclasses.replace(built, spec=with_condition(built.spec, c), nlp=with_max_condition(built.nlp, c))


def solve_point(spec: Spec, guarantee: Guarantee, settings: Settings, built: Built, warm: np.ndarray | None):
    """One point: the warm start alone, then (unless it ended optimal) the multistart with it as a candidate.

    Returns ``(report, solution, warm_outcome, ipopt_runs)``; the outcome is None without a warm start.
    """
    outcome = None
    if warm is not None:
        rep, sol = solve_report(spec, guarantee, dataclasses.replace(settings, starts=0, warm=(warm,)), built)
        s = sol.starts[0]
        outcome = {"used": rep["status"] == "optimal", "status": rep["status"], "ipopt_status": s.ipopt_status,
                   "iterations": s.iterations}
        if outcome["used"]:
            return rep, sol, outcome, 1
    rep, sol = solve_report(spec, guarantee, dataclasses.replace(settings, warm=() if warm is None else (warm,)),
                            built)
    return rep, sol, outcome, len(sol.starts) + (outcome is not None)


def paper_point(spec: Spec, guarantee: Guarantee, report: dict) -> dict | None:
    """The paper's A on the front, where the spec is Section VI's peg (:func:`admsel.paper.is_paper_example`).

    Its condition number, the largest mu at which it satisfies the guarantee's rows (the report's
    ``paper.largest_mu_satisfied``) and its ``force_scale`` there.
    """
    if not is_paper_example(spec) or "paper" not in report:
        return None
    a = paper_a_normalized()
    mu = report["paper"]["largest_mu_satisfied"]
    fs = force_scale(spec, a, mu, guarantee.model)["max_force"] if mu is not None else None
    return {"condition_number": condition_number(a), "mu": mu, "force_scale": fs,
            "note": "the paper's A in this guarantee's rows: the largest mu at which it satisfies them"}


def run_front(spec: Spec, guarantee: Guarantee, limits: list[float], settings: Settings,
              order: str = "tight-first", progress=None) -> dict:
    """Solve at every condition limit in one warm-started chain (module docstring); the front report.

    ``progress(point, n_done, n_all)`` is called after each point. Pure apart from timing.

    Raises:
        SpecError: as for :func:`admsel.pipeline.run_solve`.
        UsageError: as for :func:`admsel.pipeline.run_solve`.
        ConditionError: as for :func:`admsel.pipeline.run_solve`.
    """
    t0 = time.perf_counter()
    points: list[dict | None] = [None] * len(limits)
    warm, last = None, None
    built = guarantee.build(with_condition(spec, limits[0]))  # the rows, once: only the NLP's bound moves
    for k, i in enumerate(chain_order(limits, order)):
        ts = time.perf_counter()
        rep, sol, outcome, runs = solve_point(with_condition(spec, limits[i]), guarantee, settings,
                                              built_at(built, limits[i]), warm)
        points[i] = point_keys(limits[i], rep, outcome, runs, time.perf_counter() - ts)
        if sol.x is not None:
            warm = sol.x
        last = rep
        if progress is not None:
            progress(points[i], k + 1, len(limits))
    out = {**header(SCHEMA, spec), "guarantee": guarantee.name, "model": guarantee.model, "order": order,
           "max_condition": {"values": limits, "spacing": "log"},
           "max_force": spec.device.limits().get("max_force"), "starts": settings.starts, "seed": settings.seed,
           "exact_grid": settings.exact_grid, "points": points,
           "paper": paper_point(spec, guarantee, last) if last is not None else None}
    out["timing"] = {"total_s": time.perf_counter() - t0}
    out["versions"] = versions()
    return out


def csv_text(front: dict) -> str:
    """The front as CSV: one row per point, :data:`CSV_FIELDS`."""
    def cell(v):
        if v is None:
            return ""
        if isinstance(v, bool):
            return str(v).lower()
        return f"{v:.10g}" if isinstance(v, float) and math.isfinite(v) else str(v)

    rows = [",".join(CSV_FIELDS)] + [",".join(cell(p[f]) for f in CSV_FIELDS) for p in front["points"]]
    return "\n".join(rows) + "\n"
