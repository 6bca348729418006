"""The public Python API: :func:`load` a spec into a :class:`Problem`, then solve, verify, simulate...

Everything the CLI does goes through here; the CLI only parses arguments, prints and sets the exit
code. Every rule about which options go together, and every reading of an input file (specs,
reports, A files), is here. Results are plain dicts (the JSON reports) wrapped in small classes
with typed accessors, ``to_dict()``, ``write(path)`` and ``summary()``.
"""

from __future__ import annotations

import copy
import dataclasses
import json
import math
import numbers
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np

from admsel import summaries
from admsel.bound import POLICIES, run_bound
from admsel.conditions import MAX_NOJAM_GRID
from admsel.device import ComplianceCenter, compliance_center, rcc
from admsel.enumerate import Enumeration, enumeration_of, expand
from admsel.errors import ConditionError, MissingExtra, SolveError, SpecError, UsageError
from admsel.files import header, report_document, write_atomic, write_json
from admsel.guarantee import Guarantee, Insertion, Instant, Printed, Settings, as_guarantee
from admsel.history import History
from admsel.initial import InitialSet, start_poses
from admsel.insertion import initial_set, report_initial_set
from admsel.mujoco_engine import MujocoSettings, export_start, mjcf, mujoco_module, simulate_mujoco
from admsel.pipeline import run_solve, run_verify
from admsel.front import ORDERS, FRONT_EXACT_GRID, run_front
from admsel.front import csv_text as front_csv
from admsel.plot import animate_simulation, plot_front, plot_simulation, plot_sweep, pyplot, render_scene
from admsel.report import error_report
from admsel.show import certified_scene, scene, with_centre
from admsel.simulate import initial_poses, simulate
from admsel.solve import SOLVERS
from admsel.spec import DEVICE_BOUNDS, MAX_ABS, Spec, device_limit, load_document, parse_spec
from admsel.sweep import run_sweep, tolerance_names
from admsel.tolerances import DRAWS, drawn, simulate_keys
from admsel.verify import DEFAULT_GRID, check_matrix, load_matrix, load_target, report_funnel, report_guarantee
from admsel.version import versions

__all__ = ["Problem", "Result", "Report", "Bound", "Verification", "Simulation", "Sweep", "Front", "load", "from_document",
           "read_report", "write_json", "verify", "check_extra", "check_output_path", "compliance_center", "rcc",
           "ComplianceCenter",
           "InitialSet", "Instant", "Insertion", "Printed", "Guarantee", "SolveError", "SpecError",
           "ConditionError", "UsageError", "MissingExtra"]

SIMULATE_SCHEMA = "admsel.simulate/1"
ENGINES = ("quasi-static", "mujoco")
TRIALS_DETAIL = ("outcomes", "trajectories", "force_trajectories")
"""The per-trial keys of a simulate report, written only with ``trials_detail`` (and ``worst.trajectory``, and
``geometries`` of a ``tolerances`` run)."""


class Report:
    """A report (a plain dict, as written to JSON) with ``to_dict``, ``write`` and ``summary``.

    ``report[key]`` reads a key of the report itself; :meth:`to_dict` is a copy.

    Args:
        data: the report.
    """

    _summary: Callable[[dict, str], str] | None = None

    def __init__(self, data: dict):
        self._data = data

    def to_dict(self) -> dict:
        """A deep copy of the report.

        Returns:
            The report as plain types.
        """
        return copy.deepcopy(self._data)

    def __getitem__(self, key: str) -> Any:
        return self._data[key]

    def get(self, key: str, default: Any = None) -> Any:
        """A key of the report, or ``default``.

        Args:
            key: the report key.
            default: what to return if the key is missing.

        Returns:
            The value.
        """
        return self._data.get(key, default)

    def write(self, path: str | Path) -> Path:
        """Write the report (canonical JSON, atomically).

        Args:
            path: the file to write.

        Returns:
            The path written.

        Raises:
            UsageError: a path where no file can be written (:func:`check_output_path`).
        """
        check_output_path(path, "path")
        return write_json(path, self._data)

    def summary(self, path: str = "") -> str:
        """The terminal summary the CLI prints.

        Args:
            path: the path the report was written to (printed last; empty: no path line).

        Returns:
            The text.
        """
        fn = type(self)._summary
        return fn(self._data, path) if fn else json.dumps(self._data, sort_keys=True)


class Result(Report):
    """A solve report: ``status``, ``mu_M``, ``A``, ``A_normalized``, ``constraints`` and the rest of its keys.

    What :meth:`Problem.solve` returns and :func:`read_report` reads back; :meth:`to_dict` is the
    report ``admsel solve`` writes (docs/reports.md).

    Args:
        data: the solve report (schema ``admsel.report/1``).
    """

    _summary = staticmethod(summaries.solve_summary)

    @property
    def status(self) -> str:
        """``optimal``, ``inaccurate``, ``infeasible``, ``limit`` or ``error``."""
        return self._data["status"]

    @property
    def mu_M(self) -> float | None:  # noqa: N802 (the paper's name)
        """The certified friction coefficient mu_M, dimensionless (``None`` if no admittance was found)."""
        return self._data["mu_M"]

    @property
    def A(self) -> np.ndarray | None:  # noqa: N802
        """The admittance A of eq. (1) as solved (trace(A_s) = 1, :mod:`admsel.units`; invariant under ``A -> cA``)."""
        return None if self._data.get("A") is None else np.array(self._data["A"])

    @property
    def A_normalized(self) -> np.ndarray | None:  # noqa: N802
        """A normalised to ``trace(A_s) = 1`` (:func:`admsel.units.normalized`; ``A / trace(A)`` for length_scale 1)."""
        return None if self._data.get("A_normalized") is None else np.array(self._data["A_normalized"])

    @property
    def condition_number(self) -> float | None:
        """Largest over smallest eigenvalue of ``A_normalized`` (``None`` if no admittance was found)."""
        return self._data.get("condition_number")

    @property
    def constraints(self) -> dict:
        """The rows: ``total``, ``by_family``, ``binding``, ``min_slack`` and the census."""
        return self._data["constraints"]

    @property
    def guarantee(self) -> str:
        """``instant`` (the paper's) or ``insertion`` (the whole insertion, docs/insertion.md)."""
        return self._data.get("guarantee", "instant")

    @property
    def timing(self) -> dict:
        """Seconds per stage (the only machine-dependent group, with ``versions``)."""
        return self._data.get("timing", {})

    @property
    def initial_set(self) -> InitialSet | None:
        """The initial set of an insertion report (``None`` for the instant guarantee)."""
        ini = self._data.get("initial_set")
        if ini is None:
            return None
        return InitialSet(tuple(math.radians(t) for t in ini["theta_deg"]), tuple(ini["lateral"]), ini["height"])


def read_report(path: str | Path) -> Result:
    """A solve report read back from its JSON file.

    Args:
        path: the report (``results/<name>.json``).

    Returns:
        The report.

    Raises:
        SpecError: the file cannot be read, is not JSON, or is not a solve report.
    """
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, ValueError) as err:  # UnicodeDecodeError is a ValueError
        raise SpecError(str(path), "", f"cannot be read as a report ({type(err).__name__})") from None
    if not isinstance(data, dict) or not str(data.get("schema", "")).startswith("admsel.report/"):
        raise SpecError(str(path), "schema", "is missing or not admsel.report/1", "an admsel solve report")
    return Result(data)


class Verification(Report):
    """A verify report: ``passed``, ``samples``, ``states``.

    What :meth:`Problem.verify` and :func:`verify` return.

    Args:
        data: the verify report (schema ``admsel.verify/1``).
    """

    _summary = staticmethod(summaries.verify_summary)

    @property
    def passed(self) -> bool:
        """Error-reducing (or, for ``insertion``, every sampled motion certified) at every sample."""
        return self._data["passed"]


class Simulation(Report):
    """A simulate report: ``success_rate``, ``failures``, ``outcomes``...

    What :meth:`Problem.simulate` returns. The report (``to_dict``, ``write``, ``report[key]``) has the
    per-trial keys (:data:`TRIALS_DETAIL`) only if it was simulated with ``trials_detail``; the
    object keeps them either way (:attr:`outcomes`, :meth:`plot`), and the trials' histories
    (:attr:`history`: every step of the first ``record`` trials, of all with ``history``).

    Args:
        data (dict): the simulate report (schema ``admsel.simulate/1``).
        spec (Spec | None): the problem's spec (what :meth:`plot` draws the fixture from).
        full (dict | None): the report with its per-trial keys (default ``data``).
        history (History | None): the trials' histories (:class:`admsel.history.History`).
    """

    _summary = staticmethod(summaries.simulate_summary)

    def __init__(self, data: dict, spec: Spec | None = None, full: dict | None = None, history: History | None = None):
        super().__init__(data)
        self._spec = spec
        self._full = data if full is None else full
        self._history = history

    @property
    def outcomes(self) -> list[str]:
        """The outcome of every trial (kept whether or not the report has them)."""
        return list(self._full["outcomes"])

    @property
    def history(self) -> History | None:
        """The recorded steps of the kept trials (:class:`admsel.history.History`), or None."""
        return self._history

    def _every_history(self, what: str) -> History:
        """The histories of every trial, or a UsageError naming ``what`` needs them."""
        h = self._history
        if self._spec is None or h is None or len(h.trials()) < self._full["trials"]:
            raise UsageError(f"{what} needs every trial's history (Problem.simulate(..., history=True))")
        return h

    def write_trajectories(self, path: str | Path) -> Path:
        """Write every recorded step as CSV (``simulate --trajectories``; :meth:`admsel.history.History.csv`).

        Args:
            path (str | Path): the CSV to write (atomically).

        Returns:
            The path written.

        Raises:
            UsageError: simulated without ``history`` (or not by :meth:`Problem.simulate`).
        """
        h = self._every_history("trajectories")
        write_atomic(path, h.csv())
        return Path(path)

    def animate(self, path: str | Path, frames: int = 60) -> Path:
        """A GIF of the worst trial and a typical one (``simulate --animate``), part and fixture to scale.

        Args:
            path (str | Path): the GIF to write (atomically).
            frames (int): the most frames (evenly spaced in time).

        Returns:
            The path written.

        Raises:
            MissingExtra: matplotlib (or pillow) is not installed.
            UsageError: simulated without ``history``.
        """
        h = self._every_history("animate")
        worst = self._full.get("worst")
        animate_simulation(self._spec, self._full, h, path, h.worst_and_typical(worst["trial"] if worst else None),
                           frames=_integer(frames, "frames", 2, 1000))
        return Path(path)

    @property
    def success_rate(self) -> float:
        """The fraction of trials seated inside the fixture at the cut-off depth (:func:`admsel.simulate.seated`)."""
        return self._data["success_rate"]

    @property
    def failures(self) -> dict:
        """Failed trials by mode (``jam``, ``tilted``, ``timeout``, ...)."""
        return self._data["failures"]

    def plot(self, path: str | Path) -> Path:
        """Draw the fixture, the recorded trajectories and the worst failure (``simulate --plot``).

        Args:
            path: the PNG to write.

        Returns:
            The path written.

        Raises:
            MissingExtra: matplotlib is not installed.
            UsageError: the simulation has no problem attached.
        """
        if self._spec is None:
            raise UsageError("plot needs the simulation's problem (use Problem.simulate)")
        check_output_path(path, "path")
        plot_simulation(self._spec, self._full, path, self._history)
        return Path(path)


class Bound(Report):
    """A bound report: ``mu_bound`` (the estimate from above), ``mu_bound_sliding``, ``status``, ``A``.

    What :meth:`Problem.bound` returns.

    Args:
        data: the bound report.
    """

    _summary = staticmethod(summaries.bound_summary)

    @property
    def mu_bound(self) -> float | None:
        """The largest mu the multistart found any admittance to guarantee on the grid (``None``: none)."""
        return self._data["mu_bound"]


class PointsReport(Report):
    """A report of many solves (a sweep, a front): ``points``, and a picture of them.

    Args:
        data: the report.
    """

    _plotter: Callable[[dict, str | Path], Any] | None = None

    @property
    def points(self) -> list[dict]:
        """The points (copies), in the report's order."""
        return copy.deepcopy(self._data["points"])

    def plot(self, path: str | Path) -> Path:
        """Draw the points (``sweep --plot``, the front's picture; :mod:`admsel.plot`).

        Args:
            path: the PNG to write.

        Returns:
            The path written.

        Raises:
            MissingExtra: matplotlib is not installed.
            UsageError: a path where no file can be written (:func:`check_output_path`).
        """
        check_output_path(path, "path")
        type(self)._plotter(self._data, path)
        return Path(path)


class Sweep(PointsReport):
    """A sweep report: ``points`` in grid order, each with ``theta_M_deg``, ``delta_M``, ``status``, ``mu_M``.

    What :meth:`Problem.sweep` returns; :meth:`plot` draws mu_M against theta_M (one line per
    delta_M), or a heat map for a 2-D grid.

    Args:
        data: the sweep report.
    """

    _summary = staticmethod(summaries.sweep_summary)
    _plotter = staticmethod(plot_sweep)


class Front(PointsReport):
    """A front report: ``points``, one per condition limit (ascending).

    Each point has ``max_condition``, ``mu_M``, ``condition_number``, ``force_scale``, ``status`` and
    ``exact_check_passed``. What :meth:`Problem.front` returns; :meth:`plot` draws mu_M against the
    condition limit, the force scale on a second axis, the paper's A where it applies.

    Args:
        data: the front report (schema ``admsel.front/1``).
    """

    _summary = staticmethod(summaries.front_summary)
    _plotter = staticmethod(plot_front)

    def csv(self) -> str:
        """The points as CSV (``admsel front`` writes it beside the JSON).

        Returns:
            The text, one row per point.
        """
        return front_csv(self._data)


def check_extra(name: str) -> None:
    """Check that an optional extra is installed, before any work that needs it.

    Args:
        name: ``plot`` (matplotlib), ``mujoco`` or ``dask``.

    Raises:
        MissingExtra: it is not installed (the message names the ``pip install``).
        UsageError: an unknown extra.
    """
    if name == "plot":
        pyplot()
    elif name == "mujoco":
        mujoco_module()
    elif name == "dask":
        try:
            import distributed  # noqa: F401
        except ImportError:
            raise MissingExtra("dask.distributed is not installed (pip install 'admsel[dask]')") from None
    else:
        raise UsageError(f"extra {name!r}: expected 'plot', 'mujoco' or 'dask'")


def check_output_path(path: str | Path, flag: str = "output") -> Path:
    """Check, before any work, that a file can be written at ``path`` (what every output path of the CLI gets).

    A folder that does not exist yet is fine (the write creates it, as the default ``results/``); a
    path that is a folder or not a regular file, a parent that is a file, or a location where no
    file can be created is not. The check creates and removes a temporary file where the write
    would create its own, named as the write names it (so a name too long for it is refused too).

    Args:
        path (str | Path): the file to be written.
        flag (str): what the message calls it (``-o``, ``--plot``...).

    Returns:
        The path.

    Raises:
        UsageError: the one-line reason, naming ``flag`` and ``path``.
    """
    if not isinstance(path, (str, Path)) or not str(path):
        raise UsageError(f"{flag} {path!r}: expected a file path")
    p = Path(path)
    if p.is_dir():
        raise UsageError(f"{flag} {path}: is a folder (expected a file path)")
    if p.exists() and not p.is_file():
        raise UsageError(f"{flag} {path}: is not a regular file (expected a file path)")
    folder = p.parent
    while not (folder.exists() or folder.is_symlink()):
        folder = folder.parent
    if not folder.is_dir():
        raise UsageError(f"{flag} {path}: {folder} is not a folder (expected a path in a folder)")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=folder)  # as the atomic write's
        os.close(fd)
        os.unlink(tmp)
    except OSError as err:
        raise UsageError(f"{flag} {path}: cannot write in {folder} ({err.strerror or type(err).__name__})") from None
    return p


def _matrix(A, what: str = "A") -> tuple[np.ndarray, InitialSet | None]:  # noqa: N803
    """An admittance given as an array or as a file (an A file or a solve report), and the report's initial set."""
    if isinstance(A, (str, Path)):
        return load_matrix(str(A)), report_initial_set(str(A))
    return check_matrix(A, what), None


@dataclass(frozen=True)
class Problem:
    """A parsed spec (:class:`admsel.spec.Spec`): immutable; every method returns new objects.

    A ``contact_states: auto`` spec has no states until :meth:`expanded` runs the enumerator
    (methods that need the states call it; :func:`load` never does).

    Attributes:
        spec: the validated spec.
        document: the YAML document it was parsed from (what sweeps and overrides re-parse).
        overrides: the ``--set KEY=VALUE`` options applied to the document.
    """

    spec: Spec
    document: dict | None = dataclasses.field(default=None, repr=False, compare=False)
    overrides: dict | None = dataclasses.field(default=None, repr=False, compare=False)

    # -- what it is
    @property
    def name(self) -> str:
        """The spec's ``name`` (the stem of its reports)."""
        return self.spec.name

    @property
    def file(self) -> str:
        """The spec file it was loaded from (``<document>`` for :func:`from_document`)."""
        return self.spec.file

    @property
    def states(self) -> tuple:
        """The contact states (empty until :meth:`expanded` when ``contact_states: auto``)."""
        return self.spec.states

    @property
    def auto(self) -> bool:
        """``contact_states: auto``: the states come from the enumerator."""
        return self.spec.auto_states

    def expanded(self) -> Problem:
        """The problem with its states enumerated (``contact_states: auto``; else itself).

        Returns:
            A new problem.

        Raises:
            SpecError: the enumerator cannot expand the spec (no ``enumeration`` block, no reachable state).
        """
        return dataclasses.replace(self, spec=expand(self.spec))

    def force_scale(self, A, mu: float, model: str = "rigid") -> dict:  # noqa: N803
        """The largest contact force and moment per unit nominal speed of ``A`` over this problem's states.

        The report's ``force_scale`` figure (docs/device.md) for any A: ``A_normalized`` at unit speed
        ``|v0| = 1``, over every state's box and friction up to ``mu`` (two-point states: both
        frictions independently), every motion the ``model`` allows.

        Args:
            A (np.ndarray): the admittance, 3x3 symmetric positive definite, in the spec's units (any scale).
            mu: the friction bound.
            model: ``rigid`` (every contact mode) or ``sliding`` (eq. (7)'s sliding motions).

        Returns:
            ``{"states": {...}, "max_force": ..., "max_moment": ..., "per": ..., "formula": ...}``.

        Raises:
            SpecError: the enumerator cannot expand the spec, or a bad A.
            UsageError: a bad mu or model.
        """
        from admsel.device import force_scale

        a, mu = _matrix(A)[0], _friction(mu)
        if model not in ("rigid", "sliding"):
            raise UsageError(f"model {model!r}: expected 'rigid' or 'sliding'")
        return force_scale(expand(self.spec), a, mu, model)

    def with_options(self, **options: Any) -> Problem:
        """The problem with spec options overridden (as ``--set KEY=VALUE``; values as for the CLI or typed).

        Args:
            **options: option names and values (earlier overrides are kept unless replaced).

        Returns:
            A new problem.

        Raises:
            SpecError: an unknown option or a bad value.
            UsageError: the problem has no document to re-parse.
        """
        if self.document is None:
            raise UsageError("with_options needs the problem's document (use admsel.load or admsel.from_document)")
        text = {k: (str(v).lower() if isinstance(v, bool) else str(v)) for k, v in options.items()}
        return from_document(self.document, self.file, {**(self.overrides or {}), **text}, sha256=self.spec.sha256)

    def with_sub_boxes(self, theta: int, delta: int) -> Problem:
        """Every state split into ``theta x delta`` sub-boxes (each certified on its own).

        Args:
            theta: sub-intervals of each theta range.
            delta: sub-intervals of each delta range.

        Returns:
            A new problem.

        Raises:
            SpecError: as for :meth:`expanded`.
            UsageError: a count not an integer in [1, 64] (as the spec's ``sub_boxes``).
        """
        theta, delta = _integer(theta, "theta", 1, 64), _integer(delta, "delta", 1, 64)
        p = self.expanded()
        states = tuple(dataclasses.replace(s, theta_sub_boxes=theta, delta_sub_boxes=delta) for s in p.states)
        return dataclasses.replace(p, spec=dataclasses.replace(p.spec, states=states))

    def with_insertion(self, **fields: Any) -> Problem:
        """The problem with ``insertion:`` fields overridden (``tilt_max_deg``, ``descent``, ``nojam_pieces``).

        Args:
            **fields: the fields and their values (``tilt_max_deg``: Theta in degrees).

        Returns:
            A new problem.
        """
        return dataclasses.replace(self, spec=dataclasses.replace(
            self.spec, insertion=dataclasses.replace(self.spec.insertion, **fields)))

    def with_device(self, **limits: Any) -> Problem:
        """The problem with ``device:`` limits overridden (``--max-condition``, ``--max-force``).

        Args:
            **limits: ``max_condition`` (the condition number of the trace-1 A, >= 1) and/or ``max_force``
                (the contact force per unit speed of the trace-1 A, > 0); a number, ``"none"`` or
                ``math.inf`` for no limit (which also lifts the default of ``--guarantee insertion``),
                or None to keep the spec's.

        Returns:
            A new problem.

        Raises:
            UsageError: an unknown limit or a bad value.
        """
        given = {}
        for k, v in limits.items():
            if k not in DEVICE_BOUNDS:
                raise UsageError(f"{k}: unknown device limit (expected max_condition or max_force)")
            try:
                given[k] = device_limit(k, v)
            except ValueError as err:
                raise UsageError(f"{k} {v!r}: expected {err}") from None
        kept = {k: v for k, v in given.items() if v is not None}
        return dataclasses.replace(self, spec=dataclasses.replace(
            self.spec, device=dataclasses.replace(self.spec.device, **kept)))

    # -- the pipeline
    def solve(self, starts: int = 8, seed: int = 0, *, guarantee: Guarantee | str | None = None,
              solver: str = "ipopt", ipopt_options: dict | None = None, exact_grid: dict | None = None) -> Result:
        """Solve the max-mu_M problem and re-check the answer (:func:`admsel.pipeline.run_solve`).

        The spec's device limits (``device:``, :meth:`with_device`) are imposed by every guarantee's
        NLP (``Insertion``: a condition limit of 1000 unless they give one).

        Args:
            starts: the multistart size: the deterministic start plus ``starts - 1`` seeded random ones.
            seed: seed of the random starts.
            guarantee: :class:`Instant` (default; ``Instant(no_jam=True)`` for the rigid model),
                :class:`Insertion` (the whole insertion; ``Insertion(tilt_max=DEG)``) or
                :class:`Printed` (the paper's conditions as printed), or their names.
            solver: ``ipopt`` or ``sqp`` (the printed pipeline: ``ipopt`` only).
            ipopt_options: IPOPT options over the defaults.
            exact_grid: the sampled check's grid (``n_theta``, ``n_delta``, ``n_mu``) over the defaults.

        Returns:
            The report; its ``status`` is ``optimal`` only if the numpy re-check and the sampled
            exact check both passed.

        Raises:
            SpecError: a spec the guarantee cannot solve (e.g. an initial set that lands outside
                every state), or an enumeration that fails (:meth:`expanded`).
            ConditionError: a state whose conditions can never hold.
            UsageError: bad arguments (an unknown guarantee or solver, ``starts < 1``).
            SolveError: the solver failed (its ``report`` says so).
        """
        g = as_guarantee(guarantee)
        starts, seed = _integer(starts, "starts", 1), _integer(seed, "seed", 0)
        if solver not in SOLVERS:
            raise UsageError(f"solver {solver!r}: expected 'ipopt' or 'sqp'")
        if ipopt_options is not None and (not isinstance(ipopt_options, dict)
                                          or not all(isinstance(k, str) for k in ipopt_options)):
            raise UsageError(f"ipopt_options {ipopt_options!r}: expected a mapping of IPOPT option names to values")
        if exact_grid is not None and (not isinstance(exact_grid, dict)
                                       or set(exact_grid) - {"n_theta", "n_delta", "n_mu"}):
            raise UsageError(f"exact_grid {exact_grid!r}: expected a mapping with n_theta, n_delta, n_mu")
        if exact_grid:
            _grid(tuple(exact_grid.get(k, d) for k, d in zip(("n_theta", "n_delta", "n_mu"), DEFAULT_GRID)),
                  "exact_grid")
        g.validate(self.spec, Settings(solver=solver))  # before the enumeration: the guarantee's own refusals
        p = self.expanded()
        settings = Settings(starts, seed, solver, ipopt_options, exact_grid)
        try:
            data = run_solve(p.spec, g, settings)
        except (SpecError, ConditionError, UsageError):
            raise
        except Exception as err:  # a CasADi/IPOPT failure: say so, with a report that says so
            msg = str(err).splitlines()[0] if str(err) else type(err).__name__
            raise SolveError(f"{type(err).__name__}: {msg}", error_report(p.spec, f"{type(err).__name__}: {msg}",
                                                                           g.model)) from err
        return Result(data)

    def front(self, max_condition, *, guarantee: Guarantee | str | None = None, starts: int = 8, seed: int = 0,
              exact_grid=FRONT_EXACT_GRID, order: str = "tight-first", progress=None) -> Front:
        """mu_M against the condition limit of A: one warm-started chain of solves (:mod:`admsel.front`).

        The spec's other device limit (``max_force``, :meth:`with_device`) holds at every point.

        Args:
            max_condition (Sequence[float]): the condition limits, each >= 1 (e.g.
                :func:`admsel.front.condition_grid`).
            guarantee: :class:`Instant` (default) or :class:`Insertion`, or their names.
            starts: the multistart size of the chain's first point and of any point whose warm start fails.
            seed: seed of the random starts.
            exact_grid (tuple[int, int, int]): the sampled check of each point (``n_theta``, ``n_delta``,
                ``n_mu``).
            order: ``tight-first`` (warm starts feasible for the next, looser limit) or ``loose-first``.
            progress (Callable[[dict, int, int], None] | None): called with ``(point, n_done, n_all)``
                after each point.

        Returns:
            The front report (``points`` by ascending limit).

        Raises:
            UsageError: bad arguments (no limit, a limit below 1, an unknown order, the printed guarantee).
            SpecError: as for :meth:`solve`.
            ConditionError: as for :meth:`solve`.
        """
        g = as_guarantee(guarantee)
        if isinstance(g, Printed):
            raise UsageError("front: not with --conditions printed (the paper's rows have no device limits)")
        limits = list(max_condition)
        if not limits or any(isinstance(c, bool) or not isinstance(c, numbers.Real) or not 1 <= c < 1e9
                             for c in limits):
            raise UsageError(f"--max-condition {limits}: expected condition limits in [1, 1e9)")
        if order not in ORDERS:
            raise UsageError(f"order {order!r}: expected 'tight-first' or 'loose-first'")
        starts, seed = _integer(starts, "starts", 1), _integer(seed, "seed", 0)
        _grid(exact_grid)
        g.validate(self.spec, Settings())
        grid = dict(zip(("n_theta", "n_delta", "n_mu"), exact_grid))
        return Front(run_front(self.expanded().spec, g, [float(c) for c in limits],
                               Settings(starts, seed, exact_grid=grid), order, progress))

    def verify(self, A, mu: float, *, guarantee: Guarantee | str | None = None, model: str = "rigid",  # noqa: N803
               grid: tuple[int, int, int] = DEFAULT_GRID, largest_mu: bool = False,
               states: tuple[str, ...] | None = None) -> Verification:
        """Sample the exact conditions of an admittance (:func:`admsel.pipeline.run_verify`).

        Args:
            A (np.ndarray | str | Path): the admittance of eq. (1): a 3x3 SPD matrix, or the path of
                an A file or a solve report.
            mu: the friction bound (dimensionless, >= 0).
            guarantee: :class:`Instant` (every state's box under ``model``) or :class:`Insertion`
                (the certified set, rigid model), or their names.
            model: ``rigid`` (sticks and jams fail) or ``sliding`` (eq. (7) only); instant only.
            grid: points per theta, delta and mu axis.
            largest_mu: also bisect for the largest mu that passes on the grid.
            states: only these states (instant).

        Returns:
            The verify report.

        Raises:
            SpecError: a bad A (or an enumeration that fails, :meth:`expanded`).
            UsageError: bad arguments (an unknown guarantee, model or state, a bad grid or mu).
        """
        g = as_guarantee(guarantee)
        a, _ = _matrix(A)
        mu = _friction(mu)
        _grid(grid)
        largest_mu = _flag(largest_mu, "largest_mu")
        if model not in ("rigid", "sliding"):
            raise UsageError(f"model {model!r}: expected 'rigid' or 'sliding'")
        p = self.expanded()
        spec = p.spec
        if states is not None:
            unknown = sorted(set(states) - {s.name for s in spec.states})
            if unknown:
                raise UsageError(f"states: unknown state {unknown[0]!r} (the spec has "
                                 + ", ".join(s.name for s in spec.states) + ")")
            spec = dataclasses.replace(spec, states=tuple(s for s in spec.states if s.name in set(states)))
        return Verification(run_verify(spec, a, mu, g, model=model, grid=tuple(grid), largest_mu=largest_mu))

    def bound(self, grid: int = 11, *, policy: str = "rigid", no_jam_grid: int = 5, starts: int = 4,
              seed: int = 0) -> Bound:
        """The largest mu any admittance can guarantee on a grid of exact conditions (:mod:`admsel.bound`).

        Args:
            grid: values per variable of each state's box.
            policy: ``rigid`` (a jam counts as a failure) or ``sliding``.
            no_jam_grid: no-jam samples per variable of each two-point state (rigid policy).
            starts: multistart size.
            seed: seed of the random starts.

        Returns:
            The bound report (``summary()`` prints it).

        Raises:
            UsageError: an unknown policy.
            SpecError: as for :meth:`expanded`.
        """
        if policy not in POLICIES:
            raise UsageError(f"policy {policy!r}: expected 'rigid' or 'sliding'")
        grid = _integer(grid, "grid (--grid)", 1, MAX_BOUND_GRID)
        no_jam_grid = _integer(no_jam_grid, "no_jam_grid (--no-jam-grid)", 1, MAX_NOJAM_GRID)
        starts, seed = _integer(starts, "starts", 1), _integer(seed, "seed", 0)
        return Bound(run_bound(self.expanded().spec, grid=grid, policy=policy, no_jam_grid=no_jam_grid,
                               n_starts=starts, seed=seed))

    def initial_set(self) -> InitialSet:
        """The spec's initial set with its defaults resolved (docs/spec.md).

        Returns:
            The initial set (tilts in radians).
        """
        return initial_set(self.spec)

    def start_poses(self, trials: int, seed: int = 0, initial: InitialSet | None = None) -> np.ndarray:
        """The start poses ``(x, y, theta)`` of a seeded run (both engines use these).

        Args:
            trials: number of poses.
            seed: their seed.
            initial: the initial set (default: the spec's).

        Returns:
            An array (trials, 3).

        Raises:
            UsageError: ``trials`` or ``seed`` not a non-negative integer, ``initial`` not an InitialSet.
        """
        trials, seed = _integer(trials, "trials", 1, 1_000_000), _integer(seed, "seed", 0)
        if initial is not None:
            if not isinstance(initial, InitialSet):
                raise UsageError(f"initial {initial!r}: expected an admsel.InitialSet")
            _check_initial(initial, self.spec, "initial")
        return initial_poses(self.spec, initial or self.initial_set(), trials, seed)

    def simulate(self, A, mu: float, trials: int = 100, seed: int = 0, *, engine: str = "quasi-static",  # noqa: N803
                 initial: InitialSet | None = None, poses: np.ndarray | None = None, mu_spread: bool = False,
                 jam_policy: str = "any", record: int = 3, mujoco: Any = None, trials_detail: bool = False,
                 history: bool = False, tolerances: str | None = None) -> Simulation:
        """Quasi-static (rigid contacts, every mode) or MuJoCo insertions from the initial set (or ``poses``).

        Args:
            A (np.ndarray | str | Path): the admittance of eq. (1): a 3x3 SPD matrix, or the path of
                an A file or a solve report (whose initial set is then the default).
            mu: the friction coefficient at every contact (``mu_spread``: the bound of each feature's).
            trials: number of insertions.
            seed: seed of the start poses (and of the spread frictions).
            engine: ``quasi-static`` or ``mujoco``.
            initial: the initial set (default: the report's, else the spec's).
            poses: explicit start poses (trials x 3) instead of drawn ones.
            mu_spread: each fixture feature its own friction, uniform in [0, mu] (quasi-static).
            jam_policy: ``any`` or ``if_no_slide`` (quasi-static).
            record: trajectories to keep in the report (and histories, for :meth:`Simulation.plot`).
            mujoco: :class:`admsel.MujocoSettings` (default settings if None).
            trials_detail (bool): the report keeps its per-trial keys (:data:`TRIALS_DETAIL`, the
                worst failure's trajectory); by default it has the summary only (``simulate --trials-detail``).
            history (bool): record every step of every trial (:attr:`Simulation.history`, for
                :meth:`Simulation.write_trajectories` and :meth:`Simulation.animate`; memory grows with
                trials times steps); by default only the first ``record`` trials'.
            tolerances (str | None): draw every trial's geometry from the spec's tolerance box as well
                as its start: ``uniform`` (each offset uniform in its range, from a stream of ``seed``
                of its own, so the starts are those of the run without it) or ``corners`` (the trials
                cycle over the box's corners); the initial set stays the one of the spec as written
                (``simulate --tolerances``). Default: every trial at the nominal drawing.

        Returns:
            The simulate report, with its header (schema, name, spec file and hash, A).

        Raises:
            MissingExtra: ``engine="mujoco"`` without MuJoCo installed.
            SpecError: a bad A file or report.
            UsageError: bad arguments.
        """
        a, report_initial = _matrix(A)
        mu = _friction(mu)
        if engine not in ENGINES:
            raise UsageError(f"engine {engine!r}: expected 'quasi-static' or 'mujoco'")
        trials = _integer(trials, "trials", 1, 1_000_000)
        seed, record = _integer(seed, "seed", 0), _integer(record, "record", 0, 1_000_000)
        mu_spread = _flag(mu_spread, "mu_spread")
        if initial is not None and not isinstance(initial, InitialSet):
            raise UsageError(f"initial {initial!r}: expected an admsel.InitialSet")
        if jam_policy not in ("any", "if_no_slide"):
            raise UsageError(f"jam_policy {jam_policy!r}: expected 'any' or 'if_no_slide'")
        if poses is not None:
            poses = np.asarray(poses, float)
            if poses.ndim != 2 or poses.shape[1] != 3 or not np.all(np.isfinite(poses)):
                raise UsageError(f"poses: shape {poses.shape}: expected finite (trials, 3) rows of x, y, theta")
        if initial is not None:
            _check_initial(initial, self.spec, "initial")
        elif report_initial is not None:
            _check_initial(report_initial, self.spec, str(A))
        initial = initial or report_initial
        if tolerances is not None:
            if tolerances not in DRAWS:
                raise UsageError(f"tolerances {tolerances!r}: expected one of {', '.join(DRAWS)}")
            if not self.spec.tolerances:
                raise UsageError(f"--tolerances: the spec {self.spec.name} has no tolerances: block to draw "
                                 "geometries from (docs/spec.md)")
        n = trials if poses is None else len(poses)
        geometry = None if tolerances is None else drawn(self.spec, n, seed, tolerances)
        head = {**header(SIMULATE_SCHEMA, self.spec), "A": a.tolist(), "versions": versions()}
        if engine == "mujoco":
            if mu_spread or jam_policy != "any":
                raise UsageError("--mu-spread and --jam-policy are options of the quasi-static engine (MuJoCo has "
                                 "one friction per run, and its soft contacts creep where a rigid jam would hold)")
            check_extra("mujoco")
            ini = initial or self.initial_set()
            start = poses if poses is not None else self.start_poses(trials, seed, ini)
            data = simulate_mujoco(self.spec, a, mu, start, mujoco or MujocoSettings(), record=record,
                                   history=range(len(start) if history else min(record, len(start))),
                                   geometry=geometry)
            data.update({"seed": seed, "initial_set": ini.as_dict()} if poses is None else {})
        else:
            data = simulate(self.spec, a, mu, trials=trials, seed=seed, initial=initial, init=poses,
                            mu_spread=mu_spread, jam_policy=jam_policy, record=record,
                            history=range(n if history else min(record, n)), geometry=geometry)
        if geometry is not None:
            keys, per = simulate_keys(self.spec, tolerances, seed, geometry)
            data.update(keys, **per)
            if data.get("worst"):
                data["worst"]["offsets"] = per["geometries"][data["worst"]["trial"]]
        hist = data.pop("history")
        full = {**head, **data, "trials_detail": bool(trials_detail)}
        return Simulation(full if trials_detail else _summary_only(full), self.spec, full, hist)

    def enumerate(self) -> Enumeration:
        """The contact states the enumerator finds (:class:`admsel.enumerate.Enumeration`).

        Returns:
            The enumeration (its states, their names, the YAML document).

        Raises:
            SpecError: no ``enumeration`` block, a generator spec, a fixture that is not one chain.
        """
        return enumeration_of(self.spec, self.document)

    def certified(self, tilt_max: float | None = None):
        """The insertion guarantee's certified set (:class:`admsel.insertion.Certified`).

        Args:
            tilt_max: Theta in degrees (default: the spec's).

        Returns:
            (Certified): The initial set, the states enumerated up to Theta and cut to the funnel, the measure.

        Raises:
            SpecError: no ``enumeration`` block; an initial set whose free fall lands outside every state.
            UsageError: ``tilt_max`` not in (0, 90).
        """
        return Insertion(tilt_max).certified(self.spec)

    def scene(self, *, guarantee: Guarantee | str | None = None, A=None):  # noqa: N803
        """What ``admsel show`` draws (:class:`admsel.show.Scene`): the states, or the certified set.

        Args:
            guarantee: :class:`Instant` (the spec's states) or :class:`Insertion` (its certified set).
            A (np.ndarray | str | Path | None): also mark this admittance's compliance centre (an
                array or a file).

        Returns:
            (Scene): The scene (no drawing: :meth:`show` draws it).

        Raises:
            SpecError: a bad A file, or a spec the guarantee cannot enumerate.
            UsageError: an unknown guarantee.
        """
        g = as_guarantee(guarantee)
        sc = certified_scene(g.certified(self.spec)) if isinstance(g, Insertion) else scene(self.expanded().spec)
        return with_centre(sc, self.spec, _matrix(A)[0]) if A is not None else sc

    def show(self, path: str | Path, **kw: Any):
        """Draw :meth:`scene` to a PNG (needs matplotlib).

        Args:
            path: the PNG to write.
            **kw: as for :meth:`scene` (``guarantee``, ``A``).

        Returns:
            (Scene): The scene drawn.

        Raises:
            MissingExtra: matplotlib is not installed.
            SpecError: as for :meth:`scene`.
            UsageError: as for :meth:`scene`.
        """
        check_output_path(path, "path")
        sc = self.scene(**kw)
        render_scene(sc, path)
        return sc

    def mjcf(self, A=None, mu: float = 0.5, start: str = "worst") -> str:  # noqa: N803
        """The MuJoCo scene of ``admsel export``: one part at a start of the initial set, a keyframe ``start``.

        Args:
            A (np.ndarray | str | Path | None): the admittance of eq. (1) (an array or a file; default
                the identity). A report's initial set is used if it has one, else the spec's.
            mu (float): the friction coefficient.
            start (str): where the part starts (:func:`admsel.mujoco_engine.export_start`): ``worst``
                (the default: the corner of the initial set farthest from mated), ``centre`` (the initial
                set's centre, where it started before ``start`` existed), ``corner:K`` (K = 0..3) or
                ``X,Y,THETA_DEG``.

        Returns:
            The MJCF text.

        Raises:
            SpecError: a bad A (array, file or report).
            UsageError: a bad mu or start.
        """
        a, report_initial = (np.eye(3), None) if A is None else _matrix(A)
        pose = export_start(self.spec, report_initial or self.initial_set(), start)
        return mjcf(self.spec, a, _friction(mu), MujocoSettings(), 1, start=pose)

    def sweep(self, theta_max=None, delta_max=None, *, output: str | Path, workers: int | None = None,
              starts: int = 8, seed: int = 0, chain_length: int = 8, exact_grid=(21, 21, 6), dask=None,
              progress=None, guarantee: Guarantee | str | None = None, initial_tilt=None, tolerance=None,
              scale=None) -> Sweep:
        """Solve at every point of a theta_M x delta_M grid (:mod:`admsel.sweep`); journaled in ``output``.

        With ``guarantee="insertion"`` (:class:`Insertion`) the axis is the largest initial tilt
        (``initial_tilt``) instead, each point a whole insertion solve with this problem's device
        limits (:meth:`with_device`; the condition limit 1000 by default). With ``tolerance`` the
        axis is the scale of that entry's tolerance box (``scale``), each point a whole solve over the
        scaled box of the instant guarantee (:class:`Instant`, ``no_jam`` too) or of the insertion
        guarantee (:class:`Insertion`), with this problem's device limits.

        Args:
            theta_max (Sequence[float] | None): the theta_M values in degrees (default: the spec's).
            delta_max (Sequence[float] | None): the delta_M values, in the spec's length unit (a
                generator or ``contact_states: auto`` spec).
            output: the sweep JSON (its journal and CSV beside it).
            workers: worker processes (default 1).
            starts: multistart size of a chain's first point.
            seed: seed of the random starts.
            chain_length: points per warm-start chain.
            exact_grid (tuple[int, int, int]): the sampled check of each point (``n_theta``,
                ``n_delta``, ``n_mu``).
            dask (str | distributed.Client | None): a Dask scheduler address or ``distributed.Client``.
            progress (Callable[[dict, int, int], None] | None): called with ``(point, n_done, n_all)``
                after each point.
            guarantee: :class:`Instant`, :class:`Printed` (the paper's rows at every point) or
                :class:`Insertion` (over ``initial_tilt``, or over ``scale`` with ``tolerance``).
            initial_tilt (Sequence[float] | None): the largest initial tilts in degrees (the initial
                set's ``theta_deg`` is ``[-t, t]`` at each point), for the insertion guarantee (default:
                the spec's own).
            tolerance (str | None): an entry of the spec's ``tolerances`` whose box is scaled, or
                ``all`` (every entry, unless one is so named).
            scale (Sequence[float] | None): the factors (``>= 0``) the box's ``dx`` and ``dy`` are
                scaled by, with ``tolerance`` (0: the nominal drawing for it, 1: the spec's box).

        Returns:
            The sweep report.

        Raises:
            SpecError: a point the spec cannot be swept to.
            UsageError: no axis, a negative delta_M, an unsupported guarantee, device limits (the sweep's
                parametric NLP has none: :meth:`front` solves along a condition limit); with
                ``tolerance``: a spec without that entry, a negative scale, another axis too.
            MissingExtra: ``dask`` without dask.distributed.
        """
        g = as_guarantee(guarantee)
        insert = isinstance(g, Insertion)
        if tolerance is not None or scale is not None:
            self._check_tolerance_sweep(g, tolerance, scale, theta_max, delta_max, initial_tilt)
        elif self.spec.device.limits() and not insert:
            raise UsageError("sweep: the device limits (device: max_condition, max_force) are not imposed by the "
                             "sweep's parametric NLP of the instant guarantee; sweep --guarantee insertion, solve "
                             "each point with admsel solve, or along a condition limit with admsel front")
        if tolerance is None and insert and (theta_max is not None or delta_max is not None):
            raise UsageError("--guarantee insertion sweeps the initial tilt (--initial-tilt START:STOP:N), not "
                             "--theta-max or --delta-max")
        if not insert and initial_tilt is not None:
            raise UsageError("--initial-tilt sweeps the insertion guarantee: add --guarantee insertion")
        if insert and tolerance is None and initial_tilt is None:
            raise UsageError("expected --initial-tilt START:STOP:N (or --tolerance NAME --scale START:STOP:N) with "
                             "--guarantee insertion")
        if tolerance is None and not insert and theta_max is None and delta_max is None:
            raise UsageError("expected --theta-max START:STOP:N, --delta-max START:STOP:N or both")
        if insert and initial_tilt is not None and any(
                isinstance(t, bool) or not isinstance(t, numbers.Real) or not 0 < t < 90 for t in initial_tilt):
            raise UsageError(f"--initial-tilt {list(initial_tilt)}: expected degrees in (0, 90)")
        if delta_max is not None and min(delta_max) < 0:
            raise UsageError(f"--delta-max {list(delta_max)}: expected values >= 0")
        n_points = (len(scale) if tolerance is not None else
                    (1 if theta_max is None else len(theta_max)) * (1 if delta_max is None else len(delta_max)))
        if n_points > MAX_SWEEP_POINTS:
            raise UsageError(f"sweep: {n_points} points: expected at most {MAX_SWEEP_POINTS} (theta_M values times "
                             "delta_M values, or scales)")
        for axis, vals in (("theta_max", theta_max), ("delta_max", delta_max)):
            if vals is not None and (not list(vals) or not all(
                    isinstance(v, numbers.Real) and not isinstance(v, bool) and math.isfinite(v) for v in vals)):
                raise UsageError(f"{axis} {vals!r}: expected finite numbers")
        workers = None if workers is None else _integer(workers, "workers", 1, 1024)
        starts, seed = _integer(starts, "starts", 1), _integer(seed, "seed", 0)
        chain_length = _integer(chain_length, "chain_length", 1)
        _grid(exact_grid, "exact_grid")
        if dask is not None and isinstance(dask, str):
            check_extra("dask")
        if self.document is None:
            raise UsageError("sweep needs the problem's document (use admsel.load or admsel.from_document)")
        out = check_output_path(output, "output")
        for companion in (out.with_name(out.name + ".journal.jsonl"), out.with_suffix(".csv")):
            check_output_path(companion, "output")
        return Sweep(run_sweep(self.document, self.file, self.spec.sha256, theta_max, Path(output),
                               overrides=self.overrides, deltas=delta_max, workers=workers or 1, n_starts=starts,
                               seed=seed, chain_length=chain_length, exact_grid=tuple(exact_grid), dask=dask,
                               progress=progress, guarantee=g,
                               tilts=None if initial_tilt is None else [float(t) for t in initial_tilt],
                               device=self.spec.device if insert or tolerance is not None else None,
                               tolerance=tolerance, scales=None if scale is None else [float(v) for v in scale]))

    def _check_tolerance_sweep(self, g: Guarantee, tolerance, scale, theta_max, delta_max, initial_tilt) -> None:
        """Refuse a tolerance sweep that cannot run, before any work (:meth:`sweep`'s ``tolerance`` and ``scale``)."""
        if tolerance is None:
            raise UsageError("--scale scales a tolerance box: add --tolerance NAME")
        if not isinstance(tolerance, str):
            raise UsageError(f"--tolerance {tolerance!r}: expected the name of a tolerances: entry, or all")
        if theta_max is not None or delta_max is not None or initial_tilt is not None:
            raise UsageError("--tolerance sweeps the scale of a tolerance box (--scale START:STOP:N), not "
                             "--theta-max, --delta-max or --initial-tilt")
        if scale is None:
            raise UsageError("expected --scale START:STOP:N with --tolerance")
        if not list(scale) or not all(isinstance(v, numbers.Real) and not isinstance(v, bool) and math.isfinite(v)
                                      and 0 <= v <= MAX_ABS for v in scale):
            raise UsageError(f"--scale {list(scale)}: expected factors in [0, {MAX_ABS:g}]")
        if self.document is None:
            raise UsageError("sweep needs the problem's document (use admsel.load or admsel.from_document)")
        tolerance_names(self.document, tolerance)
        g.validate(self.spec, Settings())  # a guarantee that refuses a tolerance box says so, as its solve does
        if not isinstance(g, (Instant, Insertion)):
            raise UsageError(f"--tolerance: a tolerance sweep solves the instant or the insertion guarantee, not the "
                             f"{g.label()}")


def _summary_only(report: dict) -> dict:
    """A simulate report without its per-trial keys (:data:`TRIALS_DETAIL`, ``geometries``, ``worst.trajectory``)."""
    out = {k: v for k, v in report.items() if k not in TRIALS_DETAIL and k != "geometries"}
    if out.get("worst"):
        out["worst"] = {k: v for k, v in out["worst"].items() if k != "trajectory"}
    return out


def _check_initial(ini: InitialSet, spec: Spec, source: str) -> None:
    """An initial set's tilts within the spec's theta_M and its numbers finite, as the spec's ``initial:`` gets.

    ``source``: ``initial`` (the argument: UsageError) or the report it came from (SpecError naming it).
    """
    lim = spec.theta_max + 1e-9
    vals = (*ini.theta, *ini.lateral, ini.height)
    ok = (all(isinstance(v, numbers.Real) and not isinstance(v, bool) and math.isfinite(v) for v in vals)
          and ini.theta[0] <= ini.theta[1] and ini.lateral[0] <= ini.lateral[1] and 0 < ini.height <= MAX_ABS
          and all(abs(v) <= MAX_ABS for v in ini.lateral))
    deg = [round(math.degrees(t), 6) if isinstance(t, numbers.Real) else t for t in ini.theta]
    if ok and not (-lim <= ini.theta[0] and ini.theta[1] <= lim):
        what, field = f"tilts {deg} deg leave [-theta_max_deg, theta_max_deg]", "initial_set.theta_deg"
    elif not ok:
        what, field = "is malformed", "initial_set"
    else:
        return
    expected = (f"tilts within [{-math.degrees(spec.theta_max):g}, {math.degrees(spec.theta_max):g}] deg, lateral "
                f"[lo, hi] and height in (0, {MAX_ABS:g}]")
    if source == "initial":
        raise UsageError(f"initial: {what} (expected {expected})")
    raise SpecError(source, field, what, expected)


def _friction(mu) -> float:
    if isinstance(mu, bool) or not isinstance(mu, numbers.Real) or not 0 <= mu < 1e6:
        raise UsageError(f"mu {mu!r}: expected a number in [0, 1e6)")
    return float(mu)


def _integer(n, what: str, lo: int, hi: int | None = None) -> int:
    if isinstance(n, bool) or not isinstance(n, numbers.Integral) or n < lo or (hi is not None and n > hi):
        raise UsageError(f"{what} {n!r}: expected an integer >= {lo}" + (f" and <= {hi}" if hi else ""))
    return int(n)


MAX_GRID_SAMPLES = 1_000_000
"""The largest ``n_theta * n_delta * n_mu**2`` of a sampled check (two-point states sample both frictions)."""
MAX_BOUND_GRID = 101
"""The largest ``grid`` of :meth:`Problem.bound` (its NLP has ``grid**2`` configurations per state)."""
MAX_SWEEP_POINTS = 10_000
"""The largest number of points of a sweep (theta_M values times delta_M values)."""


def _grid(grid, what: str = "grid") -> None:
    if (not isinstance(grid, (tuple, list)) or len(grid) != 3
            or any(isinstance(n, bool) or not isinstance(n, numbers.Integral) or not 2 <= n <= 2001 for n in grid)):
        raise UsageError(f"{what} {grid!r}: expected three integers in [2, 2001] (theta, delta, mu)")
    if grid[0] * grid[1] * grid[2] ** 2 > MAX_GRID_SAMPLES:
        raise UsageError(f"{what} {tuple(grid)}: n_theta * n_delta * n_mu**2 = {grid[0] * grid[1] * grid[2] ** 2} "
                         f"samples per state: expected at most {MAX_GRID_SAMPLES}")


def _flag(value, what: str) -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise UsageError(f"{what} {value!r}: expected True or False")
    return bool(value)


def load(path: str | Path, overrides: dict[str, str] | None = None, *, states: bool = True) -> Problem:
    """Read and validate a spec file into a :class:`Problem` (no enumeration, no solve).

    Args:
        path: the YAML spec.
        overrides: spec options as ``--set`` gives them (strings).
        states: ``False`` leaves the contact states unvalidated (the Problem has none): what
            ``admsel enumerate`` needs.

    Returns:
        The problem.

    Raises:
        SpecError: a one-line message naming the file and the field.
    """
    doc, file, sha = load_document(path)
    return Problem(parse_spec(copy.deepcopy(doc), file, sha, overrides, with_states=states), doc,
                   dict(overrides) if overrides else None)


def from_document(doc: dict, file: str = "<document>", overrides: dict[str, str] | None = None,
                  sha256: str = "") -> Problem:
    """A :class:`Problem` from a spec document already in memory (e.g. ``admsel.peg_in_hole(...)``).

    Args:
        doc: the spec document.
        file: what error messages call it.
        overrides: spec options as ``--set`` gives them.
        sha256: its hash, if it came from a file.

    Returns:
        The problem.

    Raises:
        SpecError: a one-line message naming the field.
    """
    return Problem(parse_spec(copy.deepcopy(doc), file, sha256, overrides), copy.deepcopy(doc),
                   dict(overrides) if overrides else None)


def condition_number(A, length_scale: float = 1.0) -> float:  # noqa: N803
    """The condition number of an admittance as every report gives it: of ``A_s = S^-1 A S^-1``.

    ``S = diag(L, L, 1)`` with the spec's ``length_scale`` L (docs/spec.md, *Frames and units*), so
    the figure is the same for the part written in any length unit: the largest over the smallest
    eigenvalue (``inf`` if A is not positive definite).

    Args:
        A (np.ndarray): the admittance, 3x3 symmetric, in the spec's units.
        length_scale: L (1 for the paper's peg).

    Returns:
        The condition number (>= 1).

    Raises:
        UsageError: A not a finite symmetric 3x3 matrix of numbers, or a length scale not a positive number.
    """
    from admsel.device import condition_number as cond
    from admsel.units import scaled

    try:
        a = check_matrix(A, "A") if not isinstance(A, (str, Path)) else None
    except SpecError as err:
        if "positive definite" not in str(err):
            raise UsageError(f"A: {err.what} (expected {err.expected})") from None
        a = np.asarray(A, float)  # symmetric, not positive definite: inf, as documented
    if a is None:
        raise UsageError(f"A {A!r}: expected a 3x3 array (condition_number takes no file)")
    if isinstance(length_scale, bool) or not isinstance(length_scale, numbers.Real) or not 0 < length_scale < MAX_ABS:
        raise UsageError(f"length_scale {length_scale!r}: expected a positive number")
    return cond(scaled(a, float(length_scale)))


def target_guarantee(target: str | Path, guarantee: Guarantee | str | None = None,
                     tilt_max: float | None = None) -> Guarantee:
    """The guarantee ``admsel verify`` checks: the given one, else the report's (instant for a spec).

    An insertion check takes Theta from ``tilt_max``, else from the report's
    ``insertion.tilt_max_deg``, else from the spec; ``tilt_max`` does not apply to instant checks.

    Args:
        target: a solve report or a spec.
        guarantee: the guarantee asked for (None: the report's).
        tilt_max: Theta in degrees for an insertion check.

    Returns:
        The guarantee object.

    Raises:
        UsageError: ``tilt_max`` out of (0, 90), or an unknown guarantee.
    """
    if tilt_max is not None:
        Insertion(tilt_max)  # checks the range
    name, tilt = report_guarantee(str(target))
    g = as_guarantee(guarantee if guarantee is not None else ("insertion" if name == "insertion" else "instant"))
    if isinstance(g, Insertion) and g.tilt_max is None:  # Theta: the flag's, else the report's, else the spec's
        funnel, knots = report_funnel(str(target)) if name == "insertion" else (None, None)
        g = Insertion(tilt_max if tilt_max is not None else tilt if name == "insertion" else None,
                      g.funnel or funnel, g.tube or knots)
    return g


def verify(target: str | Path, *, spec: str | Path | None = None, A=None, mu: float | None = None,  # noqa: N803
           guarantee: Guarantee | str | None = None, model: str | None = None,
           grid: tuple[int, int, int] = DEFAULT_GRID, largest_mu: bool = False,
           tilt_max: float | None = None) -> Verification:
    """``admsel verify``: check a solve report's A (or an A given for a spec) against the exact conditions.

    Args:
        target: a solve report (its spec, A and mu_M; the spec's hash must match) or a spec.
        spec: a spec to use instead of the report's ``spec_file``.
        A (np.ndarray | str | Path | None): the admittance of eq. (1) (an array or a file);
            required for a spec target.
        mu: the friction bound (default: the report's mu_M); required for a spec target.
        guarantee: what to check (default: the report's guarantee with its Theta, instant for a spec).
        model: ``rigid`` or ``sliding`` (instant); default: the report's ``model`` (what its solve
            certified: ``sliding`` for an instant report, ``rigid`` for ``--no-jam`` and insertion
            reports), ``rigid`` for a spec. The verify report's ``model_from`` says which
            (``argument``, ``report`` or ``default``).
        grid: points per theta, delta and mu axis.
        largest_mu: also bisect for the largest mu that passes on the grid.
        tilt_max: Theta in degrees for an insertion check (default: the report's, else the spec's).

    Returns:
        The verify report.

    Raises:
        SpecError: an unreadable or mismatched report, spec or A file.
        UsageError: bad arguments.
    """
    if mu is not None:
        mu = _friction(mu)
    if A is None or isinstance(A, (str, Path)):
        spec_obj, a, mu_v = load_target(str(target), None if spec is None else str(spec),
                                        None if A is None else str(A), mu)
    else:
        a = check_matrix(A, "A")
        if str(target).endswith(".json"):
            spec_obj, _, mu_v = load_target(str(target), None if spec is None else str(spec), None, mu)
        elif mu is None:
            raise UsageError(f"{target}: a spec: mu is needed (and A)")
        else:
            spec_obj, mu_v = expand(load(spec or target).spec), mu
    g = target_guarantee(target, guarantee, tilt_max)
    model, model_from = target_model(target, model)
    v = Problem(spec_obj).verify(a, mu_v, guarantee=g, model=model, grid=grid, largest_mu=largest_mu)
    v._data["model_from"] = model_from
    return v


def target_model(target: str | Path, model: str | None) -> tuple[str, str]:
    """``(model, model_from)`` of ``admsel verify``: the given model, else the report's, else ``rigid``.

    Args:
        target: a solve report or a spec.
        model: ``rigid``, ``sliding`` or None.

    Returns:
        The model and where it came from: ``argument``, ``report`` or ``default``.

    Raises:
        SpecError: a report whose ``model`` is neither.
    """
    if model is not None:
        return model, "argument"
    rep = report_document(target)
    if rep is not None and "model" in rep:
        if rep["model"] not in ("rigid", "sliding"):
            raise SpecError(str(target), "model", f"is {rep['model']!r}", "rigid or sliding, or --model")
        return rep["model"], "report"
    return "rigid", "default"
