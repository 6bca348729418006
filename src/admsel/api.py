"""The public Python API: :func:`load` a spec into a :class:`Problem`, then solve, verify, simulate...

Everything the CLI does goes through here; the CLI only parses arguments, prints and sets the exit
code. Results are plain dicts (the JSON reports) wrapped in small classes with typed accessors,
``to_dict()``, ``write(path)`` and ``summary()``.
"""

from __future__ import annotations

import copy
import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np

from admsel.conditions import ConditionError
from admsel.device import ComplianceCentre, compliance_centre, rcc
from admsel.initial import InitialSet
from admsel.spec import Spec, SpecError, load_document, parse_spec

__all__ = ["Problem", "Result", "Report", "SolveError", "SpecError", "ConditionError", "load", "from_document",
           "read_report", "write_json", "compliance_centre", "rcc", "ComplianceCentre", "InitialSet"]


class SolveError(RuntimeError):
    """The solver failed with an exception (CasADi/IPOPT). ``report`` is the error report (status ``error``)."""

    def __init__(self, message: str, report: dict):
        super().__init__(message)
        self.report = report


def write_json(path: str | Path, data: dict) -> Path:
    """Write a report as canonical JSON (sorted keys, atomically); returns the path."""
    from admsel.report import to_json, write_atomic

    write_atomic(path, to_json(data))
    return Path(path)


class Report:
    """A report (a plain dict, as written to JSON) with ``to_dict``, ``write`` and ``summary``."""

    _summary: Callable[[dict, str], str] | None = None

    def __init__(self, data: dict):
        self._data = data

    def to_dict(self) -> dict:
        """A deep copy of the report."""
        return copy.deepcopy(self._data)

    def __getitem__(self, key: str) -> Any:
        return self._data[key]

    def get(self, key: str, default: Any = None) -> Any:
        return self._data.get(key, default)

    def write(self, path: str | Path) -> Path:
        """Write the report (canonical JSON, atomically)."""
        return write_json(path, self._data)

    def summary(self, path: str = "") -> str:
        """The terminal summary the CLI prints."""
        return type(self)._summary(self._data, path) if type(self)._summary else str(self._data)


class Result(Report):
    """A solve report: ``status``, ``mu_M``, ``A``, ``A_normalized``, ``constraints`` and the rest of its keys."""

    @staticmethod
    def _summary(data, path):
        from admsel.report import summary

        return summary(data, path)

    @property
    def status(self) -> str:
        """``optimal``, ``inaccurate``, ``infeasible``, ``limit`` or ``error``."""
        return self._data["status"]

    @property
    def mu_M(self) -> float | None:  # noqa: N802 (the paper's name)
        """The certified friction coefficient (``None`` if no admittance was found)."""
        return self._data["mu_M"]

    @property
    def A(self) -> np.ndarray | None:  # noqa: N802
        """The admittance as solved (trace 1; every condition is invariant under ``A -> cA``)."""
        return None if self._data.get("A") is None else np.array(self._data["A"])

    @property
    def A_normalized(self) -> np.ndarray | None:  # noqa: N802
        """``A / trace(A)``."""
        return None if self._data.get("A_normalized") is None else np.array(self._data["A_normalized"])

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
    """A solve report read back from its JSON file."""
    import json

    return Result(json.loads(Path(path).read_text()))


class Verification(Report):
    """A verify report: ``passed``, ``samples``, ``states``."""

    @staticmethod
    def _summary(data, path):
        from admsel.verify import summary, summary_insertion

        return (summary_insertion if data.get("guarantee") == "insertion" else summary)(data, path)

    @property
    def passed(self) -> bool:
        """Error-reducing (or, for ``insertion``, every sampled motion certified) at every sample."""
        return self._data["passed"]


class Simulation(Report):
    """A simulate report: ``success_rate``, ``failures``, ``outcomes``..."""

    def __init__(self, data: dict, spec: Spec | None = None):
        super().__init__(data)
        self._spec = spec

    @property
    def success_rate(self) -> float:
        """The fraction of trials that reached the cut-off depth."""
        return self._data["success_rate"]

    @property
    def failures(self) -> dict:
        """Failed trials by mode (``jam``, ``tilted``, ``timeout``, ...)."""
        return self._data["failures"]

    def plot(self, path: str | Path) -> Path:
        """Draw the fixture, the recorded trajectories and the worst failure (``simulate --plot``)."""
        from admsel.plot import plot_simulation

        if self._spec is None:
            raise ValueError("plot needs the simulation's problem (use Problem.simulate)")
        plot_simulation(self._spec, self._data, path)
        return Path(path)


class Sweep(Report):
    """A sweep report: ``points`` in grid order, each with ``theta_M_deg``, ``delta_M``, ``status``, ``mu_M``."""

    @property
    def points(self) -> list[dict]:
        """The grid points (copies), in grid order."""
        return copy.deepcopy(self._data["points"])

    def plot(self, path: str | Path) -> Path:
        """mu_M against theta_M (one line per delta_M), or a heat map for a 2-D grid (``sweep --plot``)."""
        from admsel.plot import plot_sweep

        plot_sweep(self._data, path)
        return Path(path)


@dataclass(frozen=True)
class Problem:
    """A parsed spec (:class:`admsel.spec.Spec`): immutable; every method returns new objects.

    A ``contact_states: auto`` spec has no states until :meth:`expanded` runs the enumerator
    (methods that need the states call it; :func:`load` never does).
    """

    spec: Spec
    document: dict | None = dataclasses.field(default=None, repr=False, compare=False)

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
        """The problem with its states enumerated (``contact_states: auto``; else itself)."""
        from admsel.enumerate import expand

        return dataclasses.replace(self, spec=expand(self.spec))

    def with_options(self, **options: Any) -> Problem:
        """The problem with spec options overridden (as ``--set KEY=VALUE``; values as for the CLI or typed)."""
        if self.document is None:
            raise ValueError("with_options needs the problem's document (use admsel.load or admsel.from_document)")
        text = {k: (str(v).lower() if isinstance(v, bool) else str(v)) for k, v in options.items()}
        return from_document(self.document, self.file, text, sha256=self.spec.sha256)

    def with_sub_boxes(self, theta: int, delta: int) -> Problem:
        """Every state split into ``theta x delta`` sub-boxes (each certified on its own)."""
        p = self.expanded()
        states = tuple(dataclasses.replace(s, theta_sub_boxes=theta, delta_sub_boxes=delta) for s in p.states)
        return dataclasses.replace(p, spec=dataclasses.replace(p.spec, states=states))

    def with_insertion(self, **fields: Any) -> Problem:
        """The problem with ``insertion:`` fields overridden (``tilt_max_deg``, ``descent``, ``nojam_pieces``)."""
        return dataclasses.replace(self, spec=dataclasses.replace(
            self.spec, insertion=dataclasses.replace(self.spec.insertion, **fields)))

    # -- the pipeline
    def solve(self, starts: int = 8, seed: int = 0, *, guarantee: str = "instant", no_jam: bool = False,
              no_jam_grid: int = 5, solver: str = "ipopt", ipopt_options: dict | None = None,
              tilt_max: float | None = None, exact_grid: dict | None = None, conditions: str = "sound",
              f2p: str = "eq13", rule29: str = "point", repair: str = "none") -> Result:
        """Solve the max-mu_M problem and re-check the answer (:func:`admsel.pipeline.run_solve`).

        ``guarantee``: ``instant`` (the paper's) or ``insertion`` (docs/insertion.md; ``tilt_max``
        overrides Theta). ``no_jam``: also certify no jam at sampled two-point configurations
        (instant only). ``conditions="printed"``: the paper's conditions as printed
        (:func:`admsel.pipeline.run_printed_solve`; instant guarantee, IPOPT) with ``f2p``
        (``eq13`` as printed, ``eq11`` corrected), ``rule29`` (``point`` or ``global``) and
        ``repair`` (``none`` or ``sub-boxes``). Raises :class:`SpecError` or
        :class:`ConditionError` for a spec that cannot be solved, :class:`SolveError` if the
        solver fails.
        """
        from admsel.pipeline import run_printed_solve, run_solve
        from admsel.report import error_report

        if guarantee not in ("instant", "insertion"):
            raise ValueError(f"guarantee {guarantee!r}: expected 'instant' or 'insertion'")
        if guarantee == "insertion" and no_jam:
            raise ValueError("no_jam: the insertion guarantee certifies no jam itself, over every two-point state")
        if conditions not in ("sound", "printed"):
            raise ValueError(f"conditions {conditions!r}: expected 'sound' or 'printed'")
        if conditions == "printed" and (guarantee != "instant" or no_jam or solver != "ipopt"):
            raise ValueError("conditions 'printed': the paper's pipeline is the instant guarantee under the sliding "
                             "model, solved with IPOPT (no --guarantee insertion, --no-jam or --solver sqp)")
        p = self.expanded()
        if tilt_max is not None:
            p = p.with_insertion(tilt_max_deg=tilt_max)
        try:
            if conditions == "printed":
                data = run_printed_solve(p.spec, n_starts=starts, seed=seed, ipopt_options=ipopt_options,
                                         exact_grid=exact_grid, f2p=f2p, rule29=rule29, repair=repair)
            else:
                data = run_solve(p.spec, n_starts=starts, seed=seed, ipopt_options=ipopt_options,
                                 exact_grid=exact_grid, no_jam_grid=no_jam_grid if no_jam else None, method=solver,
                                 guarantee=guarantee)
        except (SpecError, ConditionError):
            raise
        except Exception as err:  # a CasADi/IPOPT failure: say so, with a report that says so
            msg = str(err).splitlines()[0] if str(err) else type(err).__name__
            raise SolveError(f"{type(err).__name__}: {msg}", error_report(p.spec, f"{type(err).__name__}: {msg}")) \
                from err
        return Result(data)

    def verify(self, A, mu: float, *, model: str = "rigid", grid: tuple[int, int, int] = (41, 41, 11),
               largest_mu: bool = False, guarantee: str = "instant", tilt_max: float | None = None,
               states: tuple[str, ...] | None = None) -> Verification:
        """Sample the exact conditions of an admittance (:mod:`admsel.verify`).

        ``instant``: every state's box under ``model`` (``rigid`` or ``sliding``); ``insertion``:
        the certified set under the rigid model. ``states``: only these (instant).
        """
        from admsel.verify import check_matrix, run_verify, run_verify_insertion

        a = check_matrix(A, "A")
        p = self.expanded()
        if guarantee == "insertion":
            return Verification(run_verify_insertion(p.spec, a, float(mu), grid, tilt_max, largest_mu))
        spec = p.spec
        if states is not None:
            spec = dataclasses.replace(spec, states=tuple(s for s in spec.states if s.name in set(states)))
        return Verification(run_verify(spec, a, float(mu), model, grid, largest_mu))

    def bound(self, grid: int = 11, *, policy: str = "rigid", no_jam_grid: int = 5, starts: int = 4,
              seed: int = 0) -> Report:
        """The largest mu any admittance can guarantee on a grid of exact conditions (:mod:`admsel.bound`)."""
        from admsel.bound import run_bound

        return Report(run_bound(self.expanded().spec, grid=grid, policy=policy, no_jam_grid=no_jam_grid,
                                n_starts=starts, seed=seed))

    def initial_set(self) -> InitialSet:
        """The spec's initial set with its defaults resolved (docs/spec.md)."""
        from admsel.insertion import initial_set

        return initial_set(self.spec)

    def start_poses(self, trials: int, seed: int = 0, initial: InitialSet | None = None) -> np.ndarray:
        """The start poses ``(x, y, theta)`` of a seeded run (both engines use these)."""
        from admsel.simulate import initial_poses

        return initial_poses(self.spec, initial or self.initial_set(), trials, seed)

    def simulate(self, A, mu: float, trials: int = 100, seed: int = 0, *, engine: str = "quasi-static",
                 initial: InitialSet | None = None, poses: np.ndarray | None = None, mu_spread: bool = False,
                 jam_policy: str = "any", record: int = 3, mujoco: Any = None) -> Simulation:
        """Quasi-static (rigid contacts, every mode) or MuJoCo insertions from the initial set (or ``poses``).

        ``mujoco``: :class:`admsel.mujoco_engine.MujocoSettings` (default settings if None).
        """
        a = np.asarray(A, float)
        if engine == "mujoco":
            from admsel.mujoco_engine import MujocoSettings, simulate_mujoco

            if mu_spread or jam_policy != "any":
                raise ValueError("mu_spread and jam_policy are options of the quasi-static engine")
            ini = initial or self.initial_set()
            start = poses if poses is not None else self.start_poses(trials, seed, ini)
            data = simulate_mujoco(self.spec, a, float(mu), start, mujoco or MujocoSettings(), record=record)
            data.update({"seed": seed, "initial_set": ini.as_dict()} if poses is None else {})
            return Simulation(data, self.spec)
        if engine != "quasi-static":
            raise ValueError(f"engine {engine!r}: expected 'quasi-static' or 'mujoco'")
        from admsel.simulate import simulate

        return Simulation(simulate(self.spec, a, float(mu), trials=trials, seed=seed, initial=initial,
                                   init=poses, mu_spread=mu_spread, jam_policy=jam_policy, record=record),
                          self.spec)

    def enumerate(self):
        """The contact states the enumerator finds (:class:`admsel.enumerate.Enumeration`)."""
        from admsel.enumerate import enumeration_of

        return enumeration_of(self.spec, self.document)

    def certified(self, tilt_max: float | None = None):
        """The insertion guarantee's certified set (:class:`admsel.insertion.Certified`)."""
        from admsel.insertion import prepare

        return prepare(self.spec, tilt_max)

    def scene(self, *, guarantee: str = "instant", tilt_max: float | None = None, A=None):
        """What ``admsel show`` draws (:class:`admsel.show.Scene`): the states, or the certified set."""
        from admsel.show import certified_scene, scene, with_centre

        sc = certified_scene(self.certified(tilt_max)) if guarantee == "insertion" else scene(self.expanded().spec)
        return with_centre(sc, self.spec, np.asarray(A, float)) if A is not None else sc

    def show(self, path: str | Path, **kw: Any):
        """Draw :meth:`scene` to a PNG (needs matplotlib); returns the scene."""
        from admsel.plot import render_scene

        sc = self.scene(**kw)
        render_scene(sc, path)
        return sc

    def mjcf(self, A=None, mu: float = 0.5) -> str:
        """The MuJoCo scene of ``admsel export`` (one part at the initial set's centre, a keyframe to start)."""
        from admsel.initial import start_poses
        from admsel.mujoco_engine import MujocoSettings, mjcf

        ini = self.initial_set()
        start = start_poses(self.spec, ini, 0.5 * sum(ini.theta), 0.5 * sum(ini.lateral))
        return mjcf(self.spec, np.eye(3) if A is None else np.asarray(A, float), float(mu), MujocoSettings(), 1,
                    start=start)

    def sweep(self, theta_max=None, delta_max=None, *, output: str | Path, workers: int | None = None,
              starts: int = 8, seed: int = 0, chain_length: int = 8, exact_grid=(21, 21, 6), dask=None,
              progress=None, conditions: str = "sound", printed: dict | None = None) -> Sweep:
        """Solve at every point of a theta_M x delta_M grid (:mod:`admsel.sweep`); journaled in ``output``.

        ``conditions="printed"``: the paper's printed rows at every point (``printed``: ``f2p``,
        ``rule29``, ``repair`` as for :meth:`solve`).
        """
        from admsel.sweep import run_sweep

        return Sweep(run_sweep(self.file, theta_max, Path(output), deltas=delta_max, workers=workers,
                               n_starts=starts, seed=seed, chain_length=chain_length, exact_grid=exact_grid,
                               dask=dask, progress=progress, conditions=conditions, printed=printed))


def load(path: str | Path, overrides: dict[str, str] | None = None, *, states: bool = True) -> Problem:
    """Read and validate a spec file into a :class:`Problem` (no enumeration, no solve).

    ``overrides``: spec options as ``--set`` gives them (strings). ``states=False`` leaves the
    contact states unvalidated (the Problem has none): what ``admsel enumerate`` needs.

    Raises:
        SpecError: a one-line message naming the file and the field.
    """
    doc, file, sha = load_document(path)
    return Problem(parse_spec(copy.deepcopy(doc), file, sha, overrides, with_states=states), doc)


def from_document(doc: dict, file: str = "<document>", overrides: dict[str, str] | None = None,
                  sha256: str = "") -> Problem:
    """A :class:`Problem` from a spec document already in memory (e.g. ``admsel.peg_in_hole(...)``)."""
    return Problem(parse_spec(copy.deepcopy(doc), file, sha256, overrides), copy.deepcopy(doc))
