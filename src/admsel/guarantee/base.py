"""The protocol every guarantee implements, the solve settings, and what a guarantee builds and checks."""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

from admsel import exact
from admsel.errors import UsageError
from admsel.nlp import NLP
from admsel.report import press_warnings
from admsel.rows import GeometricCheck, RowBlock, census, largest_mu_where
from admsel.solve import Solution, diagnose_infeasible, solve
from admsel.spec import Spec



@dataclass(frozen=True)
class Settings:
    """How to solve: the multistart and the solver (the same for every guarantee).

    Attributes:
        starts: the deterministic start plus ``starts - 1`` seeded random ones.
        seed: seed of the random starts.
        solver: ``ipopt`` or ``sqp`` (CasADi sqpmethod with qpOASES).
        ipopt_options: IPOPT options merged into the defaults.
        exact_grid: the sampled eq. (7) check's grid (``n_theta``, ``n_delta``, ``n_mu``) over the defaults.
    """

    starts: int = 8
    seed: int = 0
    solver: str = "ipopt"
    ipopt_options: dict | None = None
    exact_grid: dict | None = None
    warm: tuple = ()


@dataclass
class Built:
    """What a guarantee builds for a spec before any solve.

    Attributes:
        spec: the spec the rows and the check are for (for the insertion, the certified set's).
        blocks: the rows the NLP imposes.
        checks: the geometric checks (conditions that do not involve A).
        nlp: the NLP (None for the printed pipeline, which builds its own per round).
        warnings: warnings known before the solve.
        geo_bad: the geometric checks that fail (no admittance can be certified).
        extra: anything else the guarantee needs later.
    """

    spec: Spec
    blocks: list[RowBlock]
    checks: list[GeometricCheck]
    nlp: NLP | None
    warnings: list[str] = field(default_factory=list)
    geo_bad: list[GeometricCheck] = field(default_factory=list)
    extra: dict = field(default_factory=dict)


@dataclass
class Check:
    """The exact check of an answer: the report keys, whether it passed, and the status it leaves.

    Attributes:
        passed: the sampled check passed.
        keys: its report keys (``exact_check``, ...).
        status: the status after the check (a violated sound certificate is ``error``).
        warnings: what the check found, placed after the rigid-axes warnings in the report.
        early_warnings: the same, placed before them (the no-jam sampling limitation).
    """

    passed: bool
    keys: dict
    status: str
    warnings: list[str] = field(default_factory=list)
    early_warnings: list[str] = field(default_factory=list)


class Guarantee:
    """The protocol every guarantee implements (see the module docstring).

    Subclasses (:class:`Instant`, :class:`Insertion`, :class:`Printed`) are frozen dataclasses:
    a guarantee is an immutable option object, passed as ``guarantee=`` to :meth:`admsel.Problem.solve`,
    :meth:`admsel.Problem.verify` and :func:`admsel.verify` (which also accept the names ``"instant"``,
    ``"insertion"`` and ``"printed"``). The solve skeleton (:func:`admsel.pipeline.run_solve`) calls
    :meth:`validate`, :meth:`build`, :meth:`solve`, :meth:`report_keys`, then :meth:`check` and
    :meth:`solved_keys` (a solution) or :meth:`unsolved_keys` (none), then :meth:`census_keys` and
    :meth:`finish`; :func:`admsel.pipeline.run_verify` calls :meth:`verify`.

    Attributes:
        name: the report's ``guarantee`` key, ``instant`` or ``insertion`` (a class variable).
        solvers: the solvers this guarantee is solved with (a class variable).
    """

    name: ClassVar[str] = ""
    solvers: ClassVar[tuple[str, ...]] = ("ipopt", "sqp")

    @property
    def model(self) -> str:
        """``sliding`` (the paper's eq. (7) only) or ``rigid`` (every contact mode; jams count)."""
        raise NotImplementedError

    def validate(self, spec: Spec, settings: Settings) -> None:
        """Refuse a spec or settings this guarantee cannot solve.

        Args:
            spec: the spec (its states expanded).
            settings: the multistart and the solver.

        Raises:
            SpecError: the spec's options do not fit.
            UsageError: the settings do not fit (e.g. a solver this guarantee does not use).
        """
        if settings.solver not in self.solvers:
            raise UsageError(f"solver {settings.solver!r}: the {self.label()} is solved with "
                             + " or ".join(self.solvers))

    def label(self) -> str:
        """A short description for messages.

        Returns:
            The description, e.g. ``instant guarantee``.
        """
        return f"{self.name} guarantee"

    def build(self, spec: Spec) -> Built:
        """The rows, the NLP and the geometric checks of a spec, before any solve.

        Args:
            spec: the spec (its states expanded).

        Returns:
            What the solve, the check and the report keys need.

        Raises:
            SpecError: a spec this guarantee cannot build rows for.
            ConditionError: a state whose conditions can never hold.
        """
        raise NotImplementedError

    def build_from(self, spec: Spec, blocks: list[RowBlock], checks: list[GeometricCheck]) -> Built:
        """A :class:`Built` around rows built elsewhere (a sweep's parametric NLP), for :meth:`check`.

        Args:
            spec: the spec the rows are for.
            blocks: the rows.
            checks: the geometric checks.

        Returns:
            The built rows, without an NLP.
        """
        return Built(spec, blocks, checks, None)

    def solve(self, built: Built, settings: Settings) -> tuple[Solution, list[dict]]:
        """The multistart on the built NLP (:func:`admsel.solve.solve`).

        Args:
            built: what :meth:`build` returned.
            settings: the multistart and the solver.

        Returns:
            The solution and, per start, the extra keys of its ``starts`` entry (empty: none).
        """
        sol = solve(built.nlp, built.blocks, n_starts=settings.starts, seed=settings.seed,
                    ipopt_options=settings.ipopt_options, eps=built.spec.options.epsilon_diag,
                    extra_starts=list(settings.warm), method=settings.solver)
        return sol, []

    def report_keys(self, spec: Spec, built: Built) -> dict:
        """The report keys of this guarantee known before the solve (``paper`` included).

        Args:
            spec: the spec.
            built: what :meth:`build` returned.

        Returns:
            The keys.
        """
        raise NotImplementedError

    def check(self, built: Built, a: np.ndarray, mu: float, grid: dict, status: str) -> Check:
        """Sample the exact conditions of the answer; a failed sound certificate is status ``error``.

        Args:
            built: what :meth:`build` returned.
            a: the admittance as solved (3x3, trace 1).
            mu: the certified friction coefficient mu_M.
            grid: the sampled check's grid (``n_theta``, ``n_delta``, ``n_mu``).
            status: the solve's status so far.

        Returns:
            The check: its report keys, whether it passed and the status it leaves.
        """
        raise NotImplementedError

    def solved_keys(self, built: Built, sol: Solution, a: np.ndarray, mu: float) -> dict:
        """The ``constraints`` key (and others) of a solved report.

        Args:
            built: what :meth:`build` returned.
            sol: the multistart's solution.
            a: the admittance as solved (3x3, trace 1).
            mu: the certified friction coefficient mu_M.

        Returns:
            The keys.
        """
        raise NotImplementedError

    def unsolved_keys(self, built: Built, sol: Solution, settings: Settings) -> dict:
        """The keys of a report without a solution (``constraints``, ``diagnosis``).

        Args:
            built: what :meth:`build` returned.
            sol: the multistart's solution (none verified).
            settings: the multistart and the solver (the diagnosis re-solves with its IPOPT options).

        Returns:
            The keys.
        """
        c = census(built.blocks, built.checks)
        out: dict[str, Any] = {"constraints": {"total": c["total"], "by_family": c["by_family"]}}
        if sol.status == "infeasible" and not built.geo_bad and built.nlp is not None:
            out["diagnosis"] = diagnose_infeasible(built.nlp, built.blocks, settings.ipopt_options,
                                                   built.spec.options.margin)
        return out

    def census_keys(self, spec: Spec, built: Built) -> dict:
        """``constraints.census``: the rows as solved, by family and kind.

        Args:
            spec: the spec.
            built: what :meth:`build` returned.

        Returns:
            The census.
        """
        return {"as_solved": census(built.blocks, built.checks)}

    def finish(self, report: dict, built: Built, sol: Solution) -> None:
        """Add the last keys (no-jam counts) to the report, in place.

        Args:
            report: the report so far.
            built: what :meth:`build` returned.
            sol: the multistart's solution.
        """

    def verify(self, spec: Spec, a: np.ndarray, mu: float, *, model: str | None, grid: tuple[int, int, int],
               largest_mu: bool) -> dict:
        """The verify report's own keys: sample the exact conditions of ``a`` at ``mu`` (see :mod:`admsel.verify`).

        Args:
            spec: the spec (its states expanded).
            a: the admittance (3x3 SPD; its scale does not matter).
            mu: the friction bound.
            model: ``rigid`` or ``sliding`` (None: the guarantee's own).
            grid: points per theta, delta and mu axis.
            largest_mu: also bisect for the largest mu that passes on the grid.

        Returns:
            The keys (``passed``, ``samples``, ``states``, ...).

        Raises:
            UsageError: a model this guarantee is not checked under.
        """
        raise NotImplementedError


def exact_check_keys(model: str, grid: dict, states: list, **extra) -> dict:
    """A report's ``exact_check``: the model, the grid, whether every sampled state passed, the samples, the states.

    Args:
        model: ``sliding`` or ``rigid``.
        grid: the sample grid (``n_theta``, ``n_delta``, ``n_mu``).
        states: the per-state check results (each with ``samples``, ``violations`` and ``as_dict()``).
        **extra: more keys (e.g. ``guarantee``).

    Returns:
        The dict.
    """
    return {"model": model, **extra, "grid": grid, "passed": all(s.violations == 0 for s in states),
            "samples": int(sum(s.samples for s in states)), "states": [s.as_dict() for s in states]}


def geo_warnings(checks: list[GeometricCheck], what) -> tuple[list[str], list[GeometricCheck]]:
    geo_bad = [g for g in checks if g.kind == "no_force" and not g.ok]
    return press_warnings(checks) + [what(g) for g in geo_bad], geo_bad


def verify_instant(spec: Spec, a: np.ndarray, mu: float, model: str, grid: tuple[int, int, int],
                    find_largest: bool) -> dict:
    t0 = time.perf_counter()
    states = exact.check_all(spec, a, mu, *grid, model=model)
    t1 = time.perf_counter()
    out = {"model": model, "samples": int(sum(s.samples for s in states)),
           "passed": all(s.violations == 0 for s in states),
           "not_judged": int(sum(s.no_sliding_solution for s in states)),
           "tilt_grows_at_theta_max": int(sum(s.tilt_grows or 0 for s in states)),
           "states": [s.as_dict() for s in states]}
    timing = {"check_s": t1 - t0}
    if find_largest:
        out["largest_mu"] = {m: largest_mu_where(
            lambda mu_, m=m: all(r.violations == 0 for r in exact.check_all(spec, a, mu_, *grid, model=m)), 4.0, 1e-3)
            for m in exact.MODELS}
        out["largest_mu_note"] = ("bisection on [0, 4] to 1e-3 on the same grid; 4 means no failure up to 4; "
                                  "the sliding model does not judge sticking or jamming samples")
        timing["largest_mu_s"] = time.perf_counter() - t1
    out["timing"] = timing
    return out


