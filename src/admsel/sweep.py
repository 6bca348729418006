"""``admsel sweep``: the max-mu_M problem over a grid of theta_M and delta_M values, resumable.

Grid order: delta_M outer, theta_M inner (theta_M varies fastest); a one-axis sweep has one row.

Warm start, deterministically. Each row is cut into *chains* of ``chain_length`` consecutive
theta_M points, a fixed partition of the grid that does not depend on the number of workers. The
first point of a chain is solved by the full multistart (the default start plus seeded random
ones). Every later point starts IPOPT from its predecessor's solution, as recorded in the journal;
if that warm start does not end optimal and verified, the point runs the full multistart too
(with the warm start kept as one more candidate) and the best verified start wins. A point's
inputs are thus its spec, the options and its predecessor's journaled result, and nothing about
scheduling: the result is the same for any number of workers, on Dask or locally, and after any
interruption (a resumed chain warm-starts from the journal's copy of its predecessor, which JSON
round-trips exactly). ``chain_length = 1`` makes every point an independent multistart.

Every finished point is appended to a journal (``<out>.journal.jsonl``, flushed and fsynced); a
sweep started again with the same command skips the points already in the journal.

How a point's spec is made from the base spec:

* a spec file with ``generator: peg_in_hole`` (see ``problems/peg-family.yaml``) is regenerated
  from the geometry at each theta_M and lateral bound delta_M (``parameters.lateral_max``), so
  every box follows both;
* any other spec keeps its boxes: ``theta_max`` tokens follow theta_M, numeric theta bounds are
  clipped to ``[-theta_M, theta_M]``, and a state whose theta range becomes empty is dropped (a
  two-point state that only exists above some tilt). Theta_M above the spec's own is refused for
  such specs, because boxes derived from the geometry at the spec's theta_M (delta ranges of
  two-point states, say) would no longer cover the reachable configurations; a delta_M axis
  needs a generator spec.

Per point the answer is re-checked with numpy (every certificate row) and by sampling eq. (7)
on ``exact_grid`` (coarser by default than ``admsel solve``'s: the sampled check guards a proven
certificate against bugs, and at 41x41x11 it would cost more than the solve).

The whole-insertion guarantee (``--guarantee insertion``, docs/insertion.md) is swept over the
largest initial tilt instead (``--initial-tilt``, :func:`tilt_document`): each point is a whole
insertion solve (its own certified set, tube and rows: there is no parametric NLP), with the
problem's device limits (the condition limit 1000 by default), warm-started along the chain from
its predecessor's solution as :mod:`admsel.front` does, journaled and resumable the same way.

A tolerance box (``--tolerance NAME --scale START:STOP:N``) is swept the same way: each point's
document is the spec's with the entry's ``dx``/``dy`` scaled by the point's factor
(:func:`tolerance_document`: 0 the nominal drawing for that entry, 1 the spec's box), each point a
whole solve over that box of the instant guarantee (``no_jam`` too) or of the insertion guarantee
(its certified set, tube and rows over the box, docs/insertion.md "Over a tolerance box"; the
states are the union over the box, so their number, and the rows', changes from point to point),
with the problem's device limits, warm-started along the chain (:func:`solve_tolerance_point`).
"""

from __future__ import annotations

import concurrent.futures as cf
import copy
import dataclasses
import json
import multiprocessing as mp
import os
import threading
import time
from pathlib import Path

import numpy as np

from admsel.conditions import build_rows
from admsel.enumerate import expand
from admsel.errors import SpecError, UsageError
from admsel.files import header, to_json, write_atomic
from admsel.front import solve_point as solve_chained
from admsel.guarantee import Guarantee, Insertion, Instant, Printed, Settings
from admsel.nlp import parametric_nlp, parametric_values
from admsel.report import active_bounds
from admsel.solve import DEFAULT_IPOPT, make_parametric_solver, phase_one, solve, start_points
from admsel.spec import Device, parse_spec
from admsel.units import normalized
from admsel.version import versions

CSV_FIELDS = ("theta_M_deg", "delta_M", "status", "mu_M", "mu_M_at_bound", "A11", "A22", "A33", "A12", "A13",
              "A23", "time_s", "warm_start", "ipopt_runs")
INSERTION_CSV_FIELDS = ("initial_tilt_deg", "tilt_max_deg", "status", "mu_M", "condition_number", "force_scale",
                        "exact_check_passed", "A11", "A22", "A33", "A12", "A13", "A23", "time_s", "warm_start",
                        "ipopt_runs")
TOLERANCE_CSV_FIELDS = ("scale", "status", "mu_M", "condition_number", "force_scale", "exact_check_passed", "A11",
                        "A22", "A33", "A12", "A13", "A23", "time_s", "warm_start", "ipopt_runs")
CHAIN_LENGTH = 8
SWEEP_EXACT_GRID = (21, 21, 6)
WARM_MAX_ITER = 60
ORDER = "delta_M outer, theta_M inner"
DASK_TIMEOUT_S = 5.0


def grid_points(thetas: list[float], deltas: list[float | None]) -> list[tuple[float, float | None]]:
    """The grid in sweep order: delta_M outer, theta_M inner."""
    return [(th, d) for d in deltas for th in thetas]


def chains(n_theta: int, n_delta: int, length: int) -> list[list[int]]:
    """Point indices in warm-start chains: runs of ``length`` consecutive theta_M within one delta_M row."""
    out = []
    for r in range(n_delta):
        row = list(range(r * n_theta, (r + 1) * n_theta))
        out += [row[i:i + length] for i in range(0, n_theta, length)]
    return out


def point_document(base: dict, file: str, theta_deg: float, delta: float | None = None) -> tuple[dict, list[str]]:
    """The spec document of one sweep point and the names of the states it drops."""
    if "generator" in base:
        doc = copy.deepcopy(base)
        doc["theta_max_deg"] = theta_deg
        if delta is not None:
            params = doc.get("parameters")
            doc["parameters"] = {**(params if isinstance(params, dict) else {}), "lateral_max": delta}
        return doc, []
    if base.get("contact_states") == "auto":  # enumerated again at load time, for this theta_M
        doc = copy.deepcopy(base)
        doc["theta_max_deg"] = theta_deg
        if delta is not None:  # delta_M: the enumeration's lateral bound, symmetric
            enum = doc.get("enumeration")
            doc["enumeration"] = {**(enum if isinstance(enum, dict) else {}), "lateral": [-delta, delta]}
        return doc, []
    if delta is not None:
        raise SpecError(file, "generator", "is missing: --delta-max sets parameters.lateral_max of a generator spec "
                        "or enumeration.lateral of a contact_states: auto spec",
                        "a spec with 'generator: peg_in_hole' (e.g. problems/peg-family.yaml) or "
                        "'contact_states: auto'")
    spec_max = base.get("theta_max_deg")
    if isinstance(spec_max, (int, float)) and theta_deg > spec_max + 1e-12:
        raise SpecError(file, "theta_max_deg", f"is {spec_max}, below the sweep's {theta_deg}",
                        "a sweep within the spec's theta_max_deg (or a generator spec)")
    doc = copy.deepcopy(base)
    doc["theta_max_deg"] = theta_deg
    kept, dropped = [], []
    for st in doc.get("contact_states", []):
        th = st.get("theta_deg")
        if isinstance(th, list) and len(th) == 2:
            vals = []
            for v in th:
                if v == "theta_max":
                    vals.append(theta_deg)
                elif v == "-theta_max":
                    vals.append(-theta_deg)
                elif isinstance(v, (int, float)) and not isinstance(v, bool):
                    vals.append(min(max(float(v), -theta_deg), theta_deg))
                else:
                    vals.append(v)
            if all(isinstance(v, float) for v in vals) and vals[0] >= vals[1]:
                dropped.append(str(st.get("name")))
                continue
            st["theta_deg"] = vals
        kept.append(st)
    doc["contact_states"] = kept
    return doc, dropped


def tilt_document(base: dict, tilt_deg: float) -> dict:
    """The spec document of one point of an insertion sweep: the initial tilts ``[-tilt_deg, tilt_deg]``.

    Everything else is the spec's: its initial lateral range and height (or their defaults, which
    follow the tilts), its enumeration, its ``insertion:`` block (Theta defaults to the initial
    tilts plus the funnel's margin, so it follows the point; a ``tilt_max_deg`` written there stays
    and refuses a point beyond it). ``theta_max_deg`` is raised to ``tilt_deg`` where it is below,
    since the initial tilts must lie within it (the insertion enumerates its own states up to Theta).
    """
    doc = copy.deepcopy(base)
    ini = doc.get("initial")
    doc["initial"] = {**(ini if isinstance(ini, dict) else {}), "theta_deg": [-float(tilt_deg), float(tilt_deg)]}
    spec_max = doc.get("theta_max_deg")
    if isinstance(spec_max, (int, float)) and not isinstance(spec_max, bool) and spec_max < tilt_deg:
        doc["theta_max_deg"] = float(tilt_deg)
    return doc


def tolerance_names(base: dict, name: str) -> list[str]:
    """The ``tolerances`` entries a tolerance sweep scales: the one named ``name``, or every one for ``all``.

    ``all`` means every entry unless an entry is itself named ``all``.

    Args:
        base (dict): the spec document.
        name (str): an entry's name, or ``all``.

    Returns:
        The entries' names, in the spec's order.

    Raises:
        UsageError: the spec has no ``tolerances`` block, or no entry of that name.
    """
    entries = base.get("tolerances") if isinstance(base, dict) else None
    names = [e.get("name") for e in entries if isinstance(e, dict)] if isinstance(entries, list) else []
    if not names:
        raise UsageError(f"--tolerance {name}: the spec has no tolerances: block to scale")
    if name in names:
        return [name]
    if name == "all":
        return names
    raise UsageError(f"--tolerance {name}: the spec's tolerances are " + ", ".join(map(str, names))
                     + " (or all)")


def tolerance_document(base: dict, name: str, scale: float) -> dict:
    """The spec document of one point of a tolerance sweep: the entry ``name``'s box scaled by ``scale``.

    ``dx: [lo, hi]`` becomes ``[scale * lo, scale * hi]``, ``dy`` the same (an axis not written stays
    ``[0, 0]``); ``scale = 0`` is the nominal drawing for that entry, 1 the spec's box. Every other
    entry is as written; ``name = "all"`` scales every entry (:func:`tolerance_names`).

    Args:
        base (dict): the spec document (not modified).
        name (str): the entry's name, or ``all``.
        scale (float): the factor, ``>= 0``.

    Returns:
        The point's document.

    Raises:
        UsageError: as :func:`tolerance_names`.
    """
    names = set(tolerance_names(base, name))
    doc = copy.deepcopy(base)
    for e in doc["tolerances"]:
        if isinstance(e, dict) and e.get("name") in names:
            for axis in ("dx", "dy", "offset"):
                if isinstance(e.get(axis), list):
                    e[axis] = [float(scale) * v + 0.0 if _number(v) else v for v in e[axis]]  # + 0.0: no -0.0
    return doc


def tolerance_box(doc: dict, names: list[str]) -> dict:
    """The boxes of the entries ``names`` in a point's document: ``{name: {"dx": [lo, hi], "dy": [lo, hi]}}``.

    An edge offset (``{name, edge, offset}``) has ``dx`` and ``dy`` ``[0, 0]`` and its ``offset`` too.
    """
    out = {}
    for e in doc["tolerances"]:
        if isinstance(e, dict) and e.get("name") in names:
            axes = ("dx", "dy", "offset") if "edge" in e else ("dx", "dy")
            out[e["name"]] = {axis: [float(v) for v in e.get(axis, (0.0, 0.0))] for axis in axes}
    return out


def spec_delta(base: dict) -> float | None:
    """The lateral bound a generator spec states itself (``parameters.lateral_max``), if any."""
    params = base.get("parameters") if "generator" in base else None
    val = params.get("lateral_max") if isinstance(params, dict) else None
    return float(val) if isinstance(val, (int, float)) and not isinstance(val, bool) else None


# ------------------------------------------------------------------------------------------------
# One point (runs in a worker: a process of the local pool, a Dask worker, or inline)

_CACHE = threading.local()  # per thread: Dask's in-process workers are threads, and an IPOPT object is not re-entrant


def _parametric_solver(n_rows: int, kind: str = "main"):
    """This thread's IPOPT object for problems with ``n_rows`` rows, built on first use.

    ``kind``: ``main`` (the solve's IPOPT options), ``warm`` (the same with ``max_iter =
    WARM_MAX_ITER``: a warm start that needs more is not warm, and the multistart takes over) or
    ``phase1`` (:func:`admsel.solve.phase_one`).
    """
    cache = getattr(_CACHE, "solvers", None)
    if cache is None:
        cache = _CACHE.solvers = {}
    if (n_rows, kind) not in cache:
        opts = {**DEFAULT_IPOPT, "max_iter": WARM_MAX_ITER} if kind == "warm" else DEFAULT_IPOPT
        cache[n_rows, kind] = make_parametric_solver(n_rows, opts, slack=kind == "phase1")
    return cache[n_rows, kind]


def _better(first, second):
    """The better of two solutions, by :func:`admsel.solve.solve`'s rule.

    The larger verified mu_M; within ``1e-7`` relative of each other the optimal one, then ``first``.
    """
    if first is None or first.x is None:
        return second
    if second is None or second.x is None:
        return first
    m1, m2 = float(first.x[-1]), float(second.x[-1])
    if abs(m1 - m2) <= 1e-7 * max(1.0, abs(m1), abs(m2)):
        return second if first.status != "optimal" and second.status == "optimal" else first
    return first if m1 > m2 else second


def point_spec(task: dict):
    """The spec of one grid point (overrides applied, states enumerated)."""
    return expand(parse_spec(copy.deepcopy(task["doc"]), task["file"], task["sha"], task.get("overrides")))


def _check(g: Guarantee, built, a: np.ndarray, mu: float, task: dict, status: str):
    nt, nd, nm = task["exact_grid"]
    grid = {"n_theta": nt, "n_delta": nd, "n_mu": nm}
    if isinstance(g, Printed):  # the sliding model only: the finding, not a status
        return g.check(built, a, mu, grid, status, rigid=False)
    return g.check(built, a, mu, grid, status)


def solve_point(task: dict) -> dict:
    """Solve one grid point: warm start (if the task has one), multistart where it fails.

    The guarantee (``task["guarantee"]``, :class:`admsel.guarantee.Instant` or
    :class:`admsel.guarantee.Printed`) builds the rows and checks the answer, as in a solve.
    Before a multistart with no verified point in hand, phase 1 (:func:`admsel.solve.phase_one`)
    from the same starts: if no start can reach a point with every row negative, the point is
    infeasible and the multistart is skipped. Returns ``{"point": ..., "x": decision vector or
    None}``; ``x`` is what a successor warm-starts from. Pure apart from ``time_s``.
    """
    t0 = time.perf_counter()
    spec = point_spec(task)
    g: Guarantee = task.get("guarantee") or Instant()
    if isinstance(g, Printed):
        return _solve_point_printed(task, g, spec, t0)
    blocks, checks = build_rows(spec)
    geo_bad = any(g_.kind == "no_force" and not g_.ok for g_ in checks)
    n_rows = sum(len(b.labels) for b in blocks)
    solver, xs, gs = _parametric_solver(n_rows)
    nlp = parametric_nlp(spec, blocks, xs, gs)
    p = parametric_values(blocks, nlp.kappa, spec.length_scale)
    eps = spec.options.epsilon_diag
    warm = [np.array(task["warm"], float)] if task.get("warm") is not None else []
    runs = 0
    sol = None
    if warm:
        sol = solve(nlp, blocks, n_starts=0, extra_starts=warm, eps=eps, solver=_parametric_solver(n_rows, "warm")[0],
                    p=p)
        runs += len(sol.starts)
    warm_used = sol is not None and sol.status == "optimal"
    p1 = None
    if not warm_used:
        if sol is None or sol.x is None:
            vals = phase_one(nlp, _parametric_solver(n_rows, "phase1")[0], p,
                             start_points(task["starts"], task["seed"], kappa=nlp.kappa))
            runs += len(vals)
            p1 = min(vals)
        if p1 is None or p1 < spec.options.margin:
            multi = solve(nlp, blocks, n_starts=task["starts"], seed=task["seed"], eps=eps, solver=solver, p=p)
            runs += len(multi.starts)
            sol = _better(sol, multi)  # a verified warm start stays a candidate
        else:
            sol = None
    status = "infeasible" if geo_bad or sol is None else sol.status
    a_norm, mu, active, x_out = None, None, [], None
    if sol is not None and sol.x is not None:
        a, mu = sol.a, sol.mu
        built = g.build_from(spec, blocks, checks)
        status = _check(g, built, a, mu, task, status).status  # a violated certificate is never optimal
        a_norm = normalized(a, spec.length_scale).tolist()
        active = active_bounds(sol.x, eps, spec.options.mu_max)
        x_out = [float(v) for v in sol.x]
    point = {"index": task["index"], "theta_M_deg": task["theta"], "delta_M": task["delta"], "status": status,
             "mu_M": mu, "A_normalized": a_norm, "dropped_states": task["dropped"], "rows": n_rows,
             "active_bounds": active, "warm_start": warm_used, "ipopt_runs": runs, "phase_one_min": p1,
             "time_s": time.perf_counter() - t0}
    return {"point": point, "x": x_out}


def _solve_point_printed(task: dict, g: Printed, spec, t0: float) -> dict:
    """One grid point with the printed conditions: the printed rows, the branch-iterating multistart.

    No warm start and no phase 1 (the rows' branches depend on the point); a point whose printed
    rows include one that can never hold is infeasible without a solve. The sampled eq. (7) check
    is reported (``exact_check_passed``), not enforced: the printed conditions are not all sound.
    """
    built = g.build(spec)
    rows = built.extra["rows"]
    sol, extra = g.solve(built, Settings(starts=task["starts"], seed=task["seed"]))
    never = bool(built.extra["never"])
    status = "infeasible" if never else sol.status
    a_norm, mu, active, x_out, passed = None, None, [], None, None
    if sol.x is not None:
        a, mu = sol.a, sol.mu
        passed = _check(g, built, a, mu, task, status).passed
        a_norm = normalized(a, spec.length_scale).tolist()
        active = active_bounds(sol.x, spec.options.epsilon_diag, spec.options.mu_max)
        x_out = [float(v) for v in sol.x]
    point = {"index": task["index"], "theta_M_deg": task["theta"], "delta_M": task["delta"], "status": status,
             "mu_M": mu, "A_normalized": a_norm, "dropped_states": task["dropped"], "rows": len(rows),
             "active_bounds": active, "warm_start": False, "ipopt_runs": sum(e["branch_rounds"] for e in extra),
             "phase_one_min": None, "exact_check_passed": passed, "never_hold": sum(r.never is not None for r in rows),
             "time_s": time.perf_counter() - t0}
    return {"point": point, "x": x_out}


def _whole_point(task: dict) -> tuple[dict, dict, list | None]:
    """A whole solve of one point (:func:`admsel.front.solve_point`), warm-started from the predecessor's ``x``.

    The point's spec gets the problem's device limits (``task["device"]``); the warm start alone
    first, then (unless it ended optimal and verified) the multistart with it as one more candidate.
    Returns ``(report, the point's keys common to every whole-solve sweep, x)``.
    """
    t0 = time.perf_counter()
    spec = dataclasses.replace(point_spec(task), device=task["device"])
    g: Guarantee = task["guarantee"]
    nt, nd, nm = task["exact_grid"]
    settings = Settings(task["starts"], task["seed"], exact_grid={"n_theta": nt, "n_delta": nd, "n_mu": nm})
    g.validate(spec, settings)  # before the build: a spec the guarantee refuses is refused as its solve does
    warm = np.array(task["warm"], float) if task.get("warm") is not None else None
    rep, sol, outcome, runs = solve_chained(spec, g, settings, g.build(spec), warm)
    ok = rep.get("mu_M") is not None
    point = {"status": rep["status"], "mu_M": rep.get("mu_M"), "A_normalized": rep.get("A_normalized"),
             "condition_number": rep.get("condition_number"),
             "force_scale": rep["force_scale"]["max_force"] if ok else None,
             "exact_check_passed": rep["exact_check"]["passed"] if ok else None,
             "rows": rep["constraints"]["total"] if ok and "constraints" in rep else None,
             "active_bounds": rep.get("active_bounds", []), "warm_start": bool(outcome and outcome["used"]),
             "ipopt_runs": runs, "time_s": time.perf_counter() - t0}
    return rep, point, None if sol.x is None else [float(v) for v in sol.x]


def solve_insertion_point(task: dict) -> dict:
    """One point of an insertion sweep: a whole insertion solve, warm-started from the predecessor's ``x``.

    The point's spec gets the problem's device limits (``task["device"]``); the warm start alone
    first, then (unless it ended optimal and verified) the multistart with it as one more candidate
    (:func:`admsel.front.solve_point`). Returns ``{"point": ..., "x": ...}`` as :func:`solve_point`.
    """
    rep, keys, x = _whole_point(task)
    point = {"index": task["index"], "initial_tilt_deg": task["tilt"],
             "tilt_max_deg": rep["insertion"]["tilt_max_deg"], **keys}
    return {"point": point, "x": x}


REFUSED = {"status": "refused", "mu_M": None, "A_normalized": None, "condition_number": None, "force_scale": None,
           "exact_check_passed": None, "rows": None, "active_bounds": [], "warm_start": False, "ipopt_runs": 0,
           "time_s": 0.0}
"""The keys of a tolerance sweep's point whose spec is refused at its scale (nothing is solved)."""


def refused_at(err: SpecError, scale: float, tolerance: str) -> SpecError:
    """A spec's refusal at one scale of a tolerance sweep, the scale and the entry named in its one line.

    Args:
        err (SpecError): the refusal of the point's spec (or of its guarantee's build).
        scale (float): the point's factor.
        tolerance (str): the scaled entry's name, or ``all``.

    Returns:
        The same error, its ``what`` prefixed ``at the scale S of the tolerance box NAME:``.
    """
    return SpecError(err.file, err.path, f"at the scale {scale:g} of the tolerance box {tolerance}: {err.what}",
                     err.expected)


def solve_tolerance_point(task: dict) -> dict:
    """One point of a tolerance sweep: a whole solve of the instant or insertion guarantee over the scaled box.

    As :func:`solve_insertion_point` (the device limits, the warm start from the predecessor's
    ``x``, the multistart where it fails); the point is its ``scale`` and its ``box``
    (:func:`tolerance_box`), with the insertion guarantee its ``tilt_max_deg`` (Theta) too. A point
    whose spec is refused at that scale (``task["refused"]``, a :class:`admsel.errors.SpecError`: the
    box breaks the part or the fixture, lets the part land where the enumerator refuses, or its corners
    do not span the states of its interior), or whose guarantee refuses it when it builds its rows (the
    insertion's certified set: its enumeration up to Theta, the landing of its initial set at every
    geometry of the box), is ``status: "refused"`` with the one-line ``error`` and nothing solved; its
    successor starts cold. Returns ``{"point": ..., "x": ...}`` as :func:`solve_point`.
    """
    place = {"index": task["index"], "scale": task["scale"], "box": task["box"]}
    if task.get("refused") is not None:
        return {"point": {**place, **REFUSED, "error": str(task["refused"])}, "x": None}
    try:
        rep, keys, x = _whole_point(task)
    except SpecError as err:  # refused by the guarantee at this scale (the spec itself was accepted)
        return {"point": {**place, **REFUSED, "error": str(refused_at(err, task["scale"], task["tolerance"]))},
                "x": None}
    if isinstance(task["guarantee"], Insertion):
        place["tilt_max_deg"] = rep["insertion"]["tilt_max_deg"] if "insertion" in rep else None
    return {"point": {**place, **keys}, "x": x}


# ------------------------------------------------------------------------------------------------
# Executors: where the points run. Each has submit(fn, arg) -> future and wait(futures) -> done.


class _Inline:
    """Runs each point at once in this process (one worker)."""

    def submit(self, fn, arg):
        fut: cf.Future = cf.Future()
        fut.set_result(fn(arg))
        return fut

    @staticmethod
    def wait(futures):
        return list(futures)

    def close(self):
        pass


class _Pool:
    """Worker processes (spawned: CasADi objects do not pickle, so each worker builds its own)."""

    def __init__(self, workers: int):
        self.ex = cf.ProcessPoolExecutor(workers, mp_context=mp.get_context("spawn"), initializer=_exit_with_parent,
                                         initargs=(os.getpid(),))
        self.submit = self.ex.submit

    @staticmethod
    def wait(futures):
        return list(cf.wait(futures, return_when=cf.FIRST_COMPLETED).done)

    def close(self):
        self.ex.shutdown(cancel_futures=True)


_PR_SET_PDEATHSIG = 1
PARENT_POLL_S = 1.0


def _exit_with_parent(parent: int) -> None:
    """A pool worker's initializer: end the worker when the sweep's process dies (a kill -9 too).

    On Linux the kernel sends SIGKILL when the parent dies (``prctl(PR_SET_PDEATHSIG)``); everywhere
    a daemon thread also polls the parent's pid and ends the process once it has gone (the
    worker is then re-parented). With the workers gone, multiprocessing's resource tracker, which
    lives as long as a process holds its pipe, ends too.
    """
    try:
        import ctypes
        import signal

        ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0)
    except (OSError, AttributeError, ImportError):  # not Linux: the poll alone
        pass

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(PARENT_POLL_S)
        os._exit(1)

    if os.getppid() != parent:
        os._exit(1)
    threading.Thread(target=watch, name="admsel-parent-watch", daemon=True).start()


class _Dask:
    """A Dask distributed cluster (``pip install 'admsel[dask]'``); ``address`` or a Client."""

    def __init__(self, address):
        from distributed import Client

        self.own = not isinstance(address, Client)
        if self.own:
            try:
                self.client = Client(address, timeout=DASK_TIMEOUT_S)
            except (OSError, TimeoutError, ValueError, TypeError) as err:
                raise UsageError(f"--dask {address}: no Dask scheduler answered there within {DASK_TIMEOUT_S:g} s "
                                 f"({type(err).__name__})") from None
        else:
            self.client = address

    def submit(self, fn, arg):
        return self.client.submit(fn, arg, pure=False)

    @staticmethod
    def wait(futures):
        from distributed import wait

        return list(wait(list(futures), return_when="FIRST_COMPLETED").done)

    def close(self):
        if self.own:
            self.client.close()


POINT_KEYS = ("index", "theta_M_deg", "delta_M", "status", "mu_M", "A_normalized", "active_bounds", "warm_start",
              "ipopt_runs", "time_s")
AXIS_KEYS = {"theta_M_deg": ("theta_M_deg", "delta_M"), "initial_tilt_deg": ("initial_tilt_deg", "tilt_max_deg"),
             "tolerance_scale": ("scale", "box")}
"""Per sweep axis, the keys that place a point on it (the rest of :data:`POINT_KEYS` every point has)."""


def _number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _placed(pt: dict, axis: str) -> bool:
    """The point's place on the sweep's ``axis`` is well formed (:data:`AXIS_KEYS`)."""
    if axis == "theta_M_deg":
        return _number(pt["theta_M_deg"]) and (pt["delta_M"] is None or _number(pt["delta_M"]))
    if axis == "initial_tilt_deg":
        return _number(pt["initial_tilt_deg"]) and _number(pt["tilt_max_deg"])
    return _number(pt["scale"]) and isinstance(pt["box"], dict) and all(
        isinstance(b, dict) and all(isinstance(b.get(k), list) and len(b[k]) == 2 and all(map(_number, b[k]))
                                    for k in ("dx", "dy")) for b in pt["box"].values())


def _journal_point(pt, x, n_points: int, axis: str = "theta_M_deg") -> bool:
    """A journaled point and decision vector as the sweep's point solver returns them (what its JSON and CSV use).

    ``axis``: the sweep's (:data:`AXIS_KEYS`): which keys place the point.
    """
    common = [k for k in POINT_KEYS if k not in AXIS_KEYS["theta_M_deg"]]
    if not isinstance(pt, dict) or any(k not in pt for k in (*common, *AXIS_KEYS[axis])):
        return False
    a = pt["A_normalized"]
    return (isinstance(pt["index"], int) and not isinstance(pt["index"], bool) and 0 <= pt["index"] < n_points
            and isinstance(pt["status"], str) and _placed(pt, axis) and _number(pt["time_s"])
            and (pt["mu_M"] is None or _number(pt["mu_M"]))
            and isinstance(pt["active_bounds"], list) and isinstance(pt["warm_start"], bool)
            and _number(pt["ipopt_runs"])
            and (a is None or (isinstance(a, list) and len(a) == 3 and all(
                isinstance(r, list) and len(r) == 3 and all(map(_number, r)) for r in a)))
            and (x is None or (isinstance(x, list) and all(map(_number, x)))))


def _read_journal(path: Path, key: dict, n_points: int, axis: str = "theta_M_deg") -> dict[int, dict]:
    """The journaled points of this sweep (``key``, along ``axis``: :data:`AXIS_KEYS`), by index.

    A line that is not JSON is skipped (a line cut by a kill); a record of another sweep (another
    key) too. A line that is JSON but not a record, or a record of this sweep whose point is not
    one, is refused: resuming from it would write a broken point into the sweep.

    Raises:
        SpecError: naming the journal and the line.
    """
    done: dict[int, dict] = {}
    if not path.exists():
        return done
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as err:
        raise SpecError(str(path), "", f"cannot be read as a sweep journal ({type(err).__name__})",
                        "the journal of a sweep, or remove it") from None
    for n, line in enumerate(text.splitlines(), 1):
        try:
            rec = json.loads(line)
        except ValueError:
            continue  # a line cut by a kill
        if not isinstance(rec, dict) or "key" not in rec:
            raise SpecError(str(path), f"line {n}", "is not a sweep journal record",
                            "{\"key\": ..., \"point\": ..., \"x\": ...} per line, or remove the line")
        if rec["key"] != key:
            continue
        pt, x = rec.get("point"), rec.get("x")
        if not _journal_point(pt, x, n_points, axis):
            raise SpecError(str(path), f"line {n}", "is a record of this sweep whose point is malformed",
                            "a point as the sweep journals it, or remove the line")
        done[pt["index"]] = {"point": pt, "x": x}
    return done


def run_sweep(base: dict, file: str, sha: str, thetas: list[float] | None, out: Path, *,
              overrides: dict[str, str] | None = None, deltas: list[float] | None = None, workers: int = 1,
              n_starts: int = 8, seed: int = 0, chain_length: int = CHAIN_LENGTH,
              exact_grid: tuple[int, int, int] = SWEEP_EXACT_GRID, dask=None, progress=None,
              guarantee: Guarantee | None = None, tilts: list[float] | None = None, device=None,
              tolerance: str | None = None, scales: list[float] | None = None) -> dict:
    """Solve every point (skipping journaled ones) and write the sweep JSON and CSV.

    ``base``, ``file``, ``sha``: the spec document, its name and hash (``overrides``: ``--set``
    options applied at every point). ``thetas`` None: the spec's own theta_max_deg; ``deltas``
    None: the spec's own lateral bound (``delta_M`` is then the spec's ``parameters.lateral_max``,
    or None for reading R3). ``dask``: a scheduler address (or a ``distributed.Client``) to run the
    points on. ``guarantee``: :class:`admsel.guarantee.Instant` (default) or
    :class:`admsel.guarantee.Printed` (every point with the paper's printed rows; the JSON then
    says ``"conditions": "printed"``), or :class:`admsel.guarantee.Insertion` over the largest initial
    tilts ``tilts`` (degrees; None: the spec's own), with the ``device`` limits
    (:class:`admsel.spec.Device`) of the problem at every point (the axes checked by
    :meth:`admsel.Problem.sweep`). ``tolerance`` (an entry of the spec's ``tolerances``, or ``all``)
    with ``scales``: the entry's box scaled by each factor (:func:`tolerance_document`), each point a
    whole solve of the instant guarantee (``no_jam`` too) or of :class:`admsel.guarantee.Insertion`
    over that box with the ``device`` limits, warm-started along the chain (:func:`solve_tolerance_point`).
    """
    g = guarantee or Instant()
    tol = tolerance is not None
    insert = isinstance(g, Insertion) and not tol  # the initial-tilt axis
    if tol and not (isinstance(g, (Instant, Insertion)) and scales):
        raise UsageError("a tolerance sweep solves the instant guarantee (sound conditions, no-jam or not) or the "
                         "insertion guarantee at the scales given")
    if not tol and (not isinstance(g, (Instant, Printed, Insertion)) or (isinstance(g, Instant) and g.no_jam)):
        raise UsageError("a sweep solves the instant guarantee (sound or printed conditions, without no-jam) or the "
                         "insertion guarantee")
    printed = g.options() if isinstance(g, Printed) else None
    if not isinstance(base, dict):
        parse_spec(base, file, sha)  # raises the one-line error
    if insert:
        axis = "initial_tilt_deg"
        if tilts is None:
            ini = base.get("initial")
            th0 = ini.get("theta_deg") if isinstance(ini, dict) else None
            tilts = [float(max(map(abs, th0)))] if isinstance(th0, list) else [float(base.get("theta_max_deg", 0.0))]
        grid: list = [(t, None) for t in tilts]
        th_axis, d_axis = list(tilts), [None]
    elif tol:
        axis = "tolerance_scale"
        names = tolerance_names(base, tolerance)
        grid = [(float(v), None) for v in scales]
        th_axis, d_axis = [float(v) for v in scales], [None]
    else:
        axis = "theta_M_deg"
        th_axis = thetas if thetas is not None else [float(base.get("theta_max_deg", 0.0))]
        d_axis = list(deltas) if deltas is not None else [spec_delta(base)]
        grid = grid_points(th_axis, d_axis)
    tasks = []
    first = None
    for i, (th, d) in enumerate(grid):
        if insert:
            doc, dropped = tilt_document(base, th), []
        elif tol:
            doc, dropped = tolerance_document(base, tolerance, th), []
        else:
            doc, dropped = point_document(base, file, th, d if deltas is not None else None)
        task = {"index": i, "doc": doc, "file": file, "sha": sha, "theta": th, "delta": d, "dropped": dropped,
                "starts": n_starts, "seed": seed, "exact_grid": list(exact_grid), "warm": None, "guarantee": g,
                "overrides": overrides}
        if insert or tol:
            task["device"] = device if device is not None else Device()
            task.update({"tilt": th} if insert else {"scale": th, "tolerance": tolerance})
        try:
            spec = point_spec(task)  # every point's spec is valid before anything runs
        except SpecError as err:
            if not tol:
                raise
            # a box too large for the spec (its geometry, its states): the point says so; the others run
            spec, task["refused"] = None, refused_at(err, th, tolerance)
        if tol:
            task["box"] = tolerance_box(doc, names)
        first = first or spec
        if spec is not None and spec.options.objective != "mu":
            raise SpecError(file, "options.objective", f"is {spec.options.objective!r}; a sweep maximises mu_M",
                            "objective: mu (solve the frictionless case point by point with admsel solve)")
        tasks.append(task)
    if first is None:  # (a tolerance sweep) no point can be solved: the first refusal, before any work
        raise tasks[0]["refused"]
    key = {"spec_sha256": sha, "thetas": th_axis, "deltas": d_axis, "starts": n_starts, "seed": seed,
           "chain_length": chain_length, "exact_grid": list(exact_grid), "warm_start": "chain"}
    if printed:  # (sound journals keep their key, so they resume as before)
        key.update({"conditions": "printed", "printed": printed})
    if insert:
        key.update({"guarantee": "insertion", "tilt_max": g.tilt_max, "funnel": g.funnel,
                    "tube": None if g.tube is None else [list(k) for k in g.tube],
                    "device": dataclasses.asdict(task["device"]) if tasks else None})
    if tol and isinstance(g, Insertion):
        key.update({"axis": axis, "tolerance": tolerance, "entries": names, "guarantee": "insertion",
                    "tilt_max": g.tilt_max, "funnel": g.funnel,
                    "tube": None if g.tube is None else [list(k) for k in g.tube],
                    "device": dataclasses.asdict(task["device"]) if tasks else None})
    elif tol:  # (the instant guarantee's key as it was, so its journals resume)
        key.update({"axis": axis, "tolerance": tolerance, "entries": names, "no_jam": g.no_jam,
                    "no_jam_grid": g.no_jam_grid if g.no_jam else None,
                    "device": dataclasses.asdict(task["device"]) if tasks else None})
    if overrides:
        key["overrides"] = dict(sorted(overrides.items()))
    journal = out.with_name(out.name + ".journal.jsonl")
    done = _read_journal(journal, key, len(tasks), axis)
    out.parent.mkdir(parents=True, exist_ok=True)
    if journal.exists() and journal.stat().st_size and not journal.read_bytes().endswith(b"\n"):
        with open(journal, "a", encoding="utf-8") as fh:
            fh.write("\n")  # end a line cut by a kill, so the next record starts on its own line
    all_chains = chains(len(th_axis), len(d_axis), chain_length)
    ex = _Dask(dask) if dask is not None else (_Pool(workers) if workers > 1 and len(tasks) > 1 else _Inline())
    try:
        with open(journal, "a", encoding="utf-8") as fh:
            def record(res: dict) -> None:
                done[res["point"]["index"]] = res
                fh.write(json.dumps({"key": key, **res}, sort_keys=True) + "\n")
                fh.flush()
                os.fsync(fh.fileno())
                if progress:
                    progress(res["point"], len(done), len(tasks))

            pending = {}  # future -> (chain, position in it)

            def advance(ch: list[int], pos: int) -> None:
                """Submit the first unfinished point of a chain from ``pos`` on, warm from its predecessor."""
                while pos < len(ch) and ch[pos] in done:
                    pos += 1
                if pos < len(ch):
                    task = dict(tasks[ch[pos]])
                    task["warm"] = done[ch[pos - 1]]["x"] if pos > 0 else None
                    fn = solve_insertion_point if insert else solve_tolerance_point if tol else solve_point
                    pending[ex.submit(fn, task)] = (ch, pos)

            def drain() -> None:
                while pending:
                    for fut in ex.wait(list(pending)):
                        ch, pos = pending.pop(fut)
                        record(fut.result())
                        advance(ch, pos + 1)

            for ch in all_chains:
                advance(ch, 0)
                if isinstance(ex, _Inline):  # its points are done at submit: journal each before the next
                    drain()
            drain()
    finally:
        ex.close()
    points = [done[i]["point"] for i in range(len(tasks))]
    axes = {axis: th_axis} if insert or tol else {"theta_M_deg": th_axis, "delta_M": d_axis}
    result = {**header("admsel.sweep/1", first), "versions": versions(), "axis": axis, "axes": axes,
              "order": axis if insert or tol else ORDER, "starts": n_starts, "seed": seed,
              "chain_length": chain_length, "exact_grid": list(exact_grid), "points": points}
    if insert:
        result.update({"guarantee": "insertion", "model": "rigid", "funnel": g.funnel or first.insertion.funnel,
                       "device": key["device"]})
    if tol and isinstance(g, Insertion):
        result.update({"guarantee": "insertion", "model": "rigid", "funnel": g.funnel or first.insertion.funnel,
                       "tolerance": tolerance, "tolerance_entries": names, "device": key["device"]})
    elif tol:
        result.update({"guarantee": "instant", "model": g.model, "no_jam": g.no_jam, "tolerance": tolerance,
                       "tolerance_entries": names, "device": key["device"]})
    if printed:
        result.update({"conditions": "printed", "printed": printed})
    if overrides:
        result["overrides"] = dict(sorted(overrides.items()))
    write_atomic(out, to_json(result))
    write_atomic(out.with_suffix(".csv"), _insertion_csv(points) if insert else _tolerance_csv(points, names) if tol
                 else _csv(points))
    return result


def _csv(points: list[dict]) -> str:
    lines = [",".join(CSV_FIELDS)]
    for p in points:
        a = p["A_normalized"]
        ent = ["" if a is None else repr(a[i][j]) for i, j in ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))]
        vals = [repr(p["theta_M_deg"]), "" if p["delta_M"] is None else repr(p["delta_M"]), p["status"],
                "" if p["mu_M"] is None else repr(p["mu_M"]), str("mu_M = mu_max" in p["active_bounds"]).lower(),
                *ent, f"{p['time_s']:.3f}", str(p["warm_start"]).lower(), str(p["ipopt_runs"])]
        lines.append(",".join(vals))
    return "\n".join(lines) + "\n"


def _cell(v) -> str:
    """A CSV cell: empty for None, ``true``/``false``, a string as it is, a number as ``repr`` (exact)."""
    return "" if v is None else str(v).lower() if isinstance(v, bool) else v if isinstance(v, str) else repr(v)


def _chain_row(p: dict, lead: tuple[str, ...]) -> list[str]:
    """A whole-solve point's CSV cells: ``lead`` keys, A's six entries, ``time_s``, ``warm_start``, ``ipopt_runs``."""
    a = p["A_normalized"]
    ent = ["" if a is None else repr(a[i][j]) for i, j in ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))]
    return [_cell(p[k]) for k in lead] + ent + [f"{p['time_s']:.3f}", _cell(p["warm_start"]), str(p["ipopt_runs"])]


def _insertion_csv(points: list[dict]) -> str:
    """An insertion sweep's points as CSV, :data:`INSERTION_CSV_FIELDS`."""
    lines = [",".join(INSERTION_CSV_FIELDS)] + [",".join(_chain_row(p, INSERTION_CSV_FIELDS[:7])) for p in points]
    return "\n".join(lines) + "\n"


def _tolerance_csv(points: list[dict], names: list[str]) -> str:
    """A tolerance sweep's points as CSV: :data:`TOLERANCE_CSV_FIELDS`, then each scaled entry's box.

    The box columns are ``<entry>_dx_lo``, ``<entry>_dx_hi``, ``<entry>_dy_lo``, ``<entry>_dy_hi`` per entry.
    """
    offset = {n for p in points for n in names if "offset" in p["box"][n]}  # edge offsets: their offset too
    axes = {n: ("dx", "dy", "offset") if n in offset else ("dx", "dy") for n in names}
    box = [f"{n}_{ax}_{end}" for n in names for ax in axes[n] for end in ("lo", "hi")]
    lines = [",".join((*TOLERANCE_CSV_FIELDS, *box))]
    for p in points:
        cells = [repr(v) for n in names for ax in axes[n] for v in p["box"][n][ax]]
        lines.append(",".join(_chain_row(p, TOLERANCE_CSV_FIELDS[:6]) + cells))
    return "\n".join(lines) + "\n"
