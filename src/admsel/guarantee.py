"""The seam every guarantee plugs into: what it certifies, its rows, its solve, its check, its report keys.

A guarantee is a small frozen object, and it is also the API's option object::

    admsel.load("problems/peg.yaml").solve(guarantee=admsel.Instant(no_jam=True))

* :class:`Instant`: the paper's guarantee (every feature point approaches its mated location at
  every configuration of the states' boxes), with the sound conditions of :mod:`admsel.conditions`;
  ``no_jam=True`` adds the sampled no-jam certificate (the rigid model, jams counted).
* :class:`Insertion`: the whole insertion from the spec's initial set (:mod:`admsel.insertion`).
* :class:`Printed`: the paper's conditions as printed (:mod:`admsel.printed`), with its readings.

The solve skeleton (:func:`admsel.pipeline.run_solve`) asks the guarantee to :meth:`~Guarantee.build`
its rows, to :meth:`~Guarantee.solve` them (default: the IPOPT multistart), to
:meth:`~Guarantee.check` the answer against the exact motion, and for the report keys that are its
own; the rest of the report (header, versions, optimum keys, warnings, and the rule that a violated
certificate is never reported as optimal) is the skeleton's, once for every guarantee. Verify
(:meth:`~Guarantee.verify`), sweep and bound use the same objects.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace
from typing import Any, ClassVar

import numpy as np

from admsel import exact, insertion
from admsel.conditions import nojam_samples, solved_rows
from admsel.errors import SpecError, UsageError
from admsel.nlp import NLP, build_nlp
from admsel.paper import PAPER_A, PAPER_MU, PAPER_ROWS, paper_a_normalized, paper_comparison
from admsel.printed import PrintedError, active_forms, printed_rows, printed_values
from admsel.printed import census as printed_census
from admsel.report import (BINDING_TOL, census_without_sub_boxes, constraint_summary, frictionless_summary,
                           nojam_keys, press_warnings)
from admsel.rows import GeometricCheck, RowBlock, census, largest_mu_where, z_of
from admsel.solve import Solution, diagnose_infeasible, solve, solve_branches
from admsel.spec import Spec

MODELS = ("rigid", "sliding")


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
    """The exact check of an answer: the report keys, whether it passed, and the status it leaves."""

    passed: bool
    keys: dict
    status: str
    warnings: list[str] = field(default_factory=list)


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
        conditions: ``sound`` or ``printed`` (a class variable).
        solvers: the solvers this guarantee is solved with (a class variable).
    """

    name: ClassVar[str] = ""
    conditions: ClassVar[str] = "sound"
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
                    method=settings.solver)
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


def _geo_warnings(checks: list[GeometricCheck], what) -> tuple[list[str], list[GeometricCheck]]:
    geo_bad = [g for g in checks if g.kind == "no_force" and not g.ok]
    return press_warnings(checks) + [what(g) for g in geo_bad], geo_bad


def _verify_instant(spec: Spec, a: np.ndarray, mu: float, model: str, grid: tuple[int, int, int],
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
            for m in MODELS[::-1]}
        out["largest_mu_note"] = ("bisection on [0, 4] to 1e-3 on the same grid; 4 means no failure up to 4; "
                                  "the sliding model does not judge sticking or jamming samples")
        timing["largest_mu_s"] = time.perf_counter() - t1
    out["timing"] = timing
    return out


@dataclass(frozen=True)
class Instant(Guarantee):
    """The paper's instantaneous guarantee, with sound conditions (Propositions 1-5 and (8)).

    Every feature point approaches its mated location at every configuration of the states'
    boxes, for every friction up to mu_M.

    Attributes:
        no_jam: also certify that no two-point state jams (a Farkas certificate at sampled
            configurations); the guarantee is then for the rigid model, jams counted.
        no_jam_grid: values per variable of the no-jam samples of each two-point state.

    Raises:
        UsageError: ``no_jam_grid`` is not an integer >= 1.
    """

    no_jam: bool = False
    no_jam_grid: int = 5
    name: ClassVar[str] = "instant"

    def __post_init__(self):
        if isinstance(self.no_jam_grid, bool) or not isinstance(self.no_jam_grid, int) or self.no_jam_grid < 1:
            raise UsageError(f"no_jam_grid {self.no_jam_grid!r}: expected an integer >= 1")

    @property
    def model(self) -> str:
        """``rigid`` with ``no_jam``, else ``sliding`` (the paper's eq. (7) only)."""
        return "rigid" if self.no_jam else "sliding"

    def build(self, spec: Spec) -> Built:
        """The sound rows of Propositions 1-5 and (8) (:func:`admsel.conditions.solved_rows`), the no-jam samples.

        Args:
            spec: the spec (its states expanded).

        Returns:
            The rows, the NLP, the geometric checks and their warnings.

        Raises:
            ConditionError: a state whose conditions can never hold.
        """
        all_blocks, blocks, checks = solved_rows(spec)  # blocks: the rows imposed (objective margin: mu = 0)
        nojam = nojam_samples(spec, self.no_jam_grid) if self.no_jam else None
        warnings, geo_bad = _geo_warnings(
            checks, lambda g: f"state '{g.state}': feature {g.feature}: the contact carries no force and d.v0 >= 0 "
            f"somewhere on the box (max {g.max_value:.3g}): no admittance can be certified")
        return Built(spec, blocks, checks, build_nlp(spec, blocks, nojam), warnings, geo_bad,
                     {"all_blocks": all_blocks, "n_nojam": len(nojam or [])})

    def report_keys(self, spec: Spec, built: Built) -> dict:
        """``objective`` and ``paper`` (the paper's A in these rows, :func:`admsel.paper.paper_comparison`).

        Args:
            spec: the spec.
            built: what :meth:`build` returned.

        Returns:
            The keys.
        """
        return {"objective": spec.options.objective, "paper": paper_comparison(built.extra["all_blocks"])}

    def exact_grid(self, spec: Spec, grid: dict) -> dict:
        """The sampled check's grid for this spec: one friction (mu = 0) for the margin objective.

        Args:
            spec: the spec.
            grid: the grid (``n_theta``, ``n_delta``, ``n_mu``).

        Returns:
            The grid to check on.
        """
        return {**grid, "n_mu": 1} if spec.options.objective == "margin" else grid  # mu_M = 0: one friction

    def check(self, built: Built, a: np.ndarray, mu: float, grid: dict, status: str) -> Check:
        """The exact eq. (7) check on every state's box (:func:`admsel.exact.check_all`), under :attr:`model`.

        A violated sound certificate leaves status ``error``; with ``no_jam`` a jam between the
        sampled no-jam configurations leaves ``inaccurate``.

        Args:
            built: what :meth:`build` returned.
            a: the admittance as solved (3x3, trace 1).
            mu: the certified friction coefficient mu_M.
            grid: the sampled check's grid (``n_theta``, ``n_delta``, ``n_mu``).
            status: the solve's status so far.

        Returns:
            The check (``exact_check``).
        """
        grid = self.exact_grid(built.spec, grid)
        ex = exact.check_all(built.spec, a, mu, **grid, model=self.model)
        passed = all(e.violations == 0 for e in ex)
        warnings = []
        if not passed and self.no_jam:
            # the no-jam condition is sampled: a jam between samples is a limitation, not a bug
            status = "inaccurate"
            warnings.append("the rigid-model check found jams or sticks between the no-jam samples; "
                            "increase --no-jam-grid")
        elif not passed:
            status = "error"  # a sound certificate cannot be violated: never report it as optimal
        keys = {"exact_check": {"model": self.model, "grid": grid, "passed": passed,
                                "samples": int(sum(e.samples for e in ex)), "states": [e.as_dict() for e in ex]}}
        return Check(passed, keys, status, warnings)

    def solved_keys(self, built: Built, sol: Solution, a: np.ndarray, mu: float) -> dict:
        """``constraints`` (and, for the margin objective, ``margin_M`` and the frictionless keys).

        Args:
            built: what :meth:`build` returned.
            sol: the multistart's solution.
            a: the admittance as solved (3x3, trace 1).
            mu: the certified friction coefficient mu_M.

        Returns:
            The keys.
        """
        spec = built.spec
        margin_obj = spec.options.objective == "margin"
        out = {"constraints": constraint_summary(built.blocks, built.checks, a, mu, spec.options.margin,
                                                 sol.best.value if margin_obj else None)}
        if margin_obj:
            out.update(frictionless_summary(built.extra["all_blocks"], a, sol.best.value))
        return out

    def unsolved_keys(self, built: Built, sol: Solution, settings: Settings) -> dict:
        """As :meth:`Guarantee.unsolved_keys`, with ``margin_M`` and ``largest_mu_satisfied`` None (margin objective).

        Args:
            built: what :meth:`build` returned.
            sol: the multistart's solution (none verified).
            settings: the multistart and the solver.

        Returns:
            The keys.
        """
        out = super().unsolved_keys(built, sol, settings)
        if built.spec.options.objective == "margin":
            out.update({"margin_M": None, "largest_mu_satisfied": None})
        return out

    def census_keys(self, spec: Spec, built: Built) -> dict:
        """``constraints.census``: the rows as solved and as they would be without sub-boxes.

        Args:
            spec: the spec.
            built: what :meth:`build` returned.

        Returns:
            The census.
        """
        return {**super().census_keys(spec, built), "without_sub_boxes": census_without_sub_boxes(spec)}

    def finish(self, report: dict, built: Built, sol: Solution) -> None:
        """With ``no_jam``: the report's ``no_jam``, ``no_jam_grid`` and no-jam counts, in place.

        Args:
            report: the report so far.
            built: what :meth:`build` returned.
            sol: the multistart's solution.
        """
        if self.no_jam:
            report["no_jam"] = "sampled"
            report["no_jam_grid"] = self.no_jam_grid
            nojam_keys(report, built.nlp, sol.x, built.spec.options.margin, built.extra["n_nojam"])

    def verify(self, spec, a, mu, *, model, grid, largest_mu):
        """Sample eq. (7) (and, under the rigid model, sticks and jams) of ``a`` on every state's box.

        Args:
            spec (Spec): the spec (its states expanded).
            a (np.ndarray): the admittance (3x3 SPD; its scale does not matter).
            mu (float): the friction bound.
            model (str | None): ``rigid`` or ``sliding`` (None: :attr:`model`).
            grid (tuple[int, int, int]): points per theta, delta and mu axis.
            largest_mu (bool): also bisect for the largest mu that passes on the grid, per model.

        Returns:
            (dict): The keys ``model``, ``samples``, ``passed``, ``not_judged``, ``states``, ``timing``, ...
        """
        return _verify_instant(spec, a, mu, model or self.model, grid, largest_mu)


INSERTION_CHECKS = {
    "free_descent": "the free motion v = v0 of a contact without force does not descend fast enough",
    "free_measure": "the free motion v = v0 of a contact without force lets the measure grow",
    "descends": "the one-degree-of-freedom motion neither rises nor descends consistently over the box",
    "turns": "the descending motion does not turn one way over the box",
    "friction_0": "the descending motion slides contact 1 against its friction direction",
    "friction_1": "the descending motion slides contact 2 against its friction direction",
    "measure": "the descending motion lets the measure grow (tilts more than k per unit of descent)",
}


@dataclass(frozen=True)
class Insertion(Guarantee):
    """The whole-insertion guarantee (docs/insertion.md), under the rigid model (jams count).

    From every start in the spec's initial set, with any friction up to mu_M, the part stays in
    the certified set, descends at a certified rate and never jams.

    Attributes:
        tilt_max: Theta in degrees, the largest tilt of the certified set (default: the spec's
            ``insertion.tilt_max_deg``, else the initial tilts + 1.5 deg).

    Raises:
        UsageError: ``tilt_max`` is not in (0, 90) degrees.
    """

    tilt_max: float | None = None
    name: ClassVar[str] = "insertion"

    def __post_init__(self):
        if self.tilt_max is not None and not (isinstance(self.tilt_max, (int, float)) and 0 < self.tilt_max < 90):
            raise UsageError(f"--tilt-max {self.tilt_max}: expected degrees in (0, 90)")

    @property
    def model(self) -> str:
        """``rigid``: every contact mode, jams counted."""
        return "rigid"

    def validate(self, spec: Spec, settings: Settings) -> None:
        """Refuse the margin objective and a solver other than ``ipopt`` or ``sqp``.

        Args:
            spec: the spec.
            settings: the multistart and the solver.

        Raises:
            SpecError: ``options.objective`` is not ``mu``.
            UsageError: an unknown solver.
        """
        super().validate(spec, settings)
        if spec.options.objective != "mu":
            raise SpecError(spec.file, "options.objective", f"is {spec.options.objective!r}",
                            "'mu' with --guarantee insertion (the margin objective is the frictionless instant case)")

    def certified(self, spec: Spec) -> insertion.Certified:
        """The certified set (:func:`admsel.insertion.prepare`) with this Theta.

        Args:
            spec: the spec (with its ``initial`` and ``enumeration`` blocks).

        Returns:
            The initial set, the states enumerated up to Theta and cut to the funnel, the measure.

        Raises:
            SpecError: no ``enumeration`` block; an initial set whose free fall lands outside every
                state; an initial tilt beyond Theta; v0 with a rotation.
        """
        return insertion.prepare(spec if self.tilt_max is None else
                                 replace(spec, insertion=replace(spec.insertion, tilt_max_deg=self.tilt_max)))

    def build(self, spec: Spec) -> Built:
        """The certified set's rows (:func:`admsel.insertion.insertion_rows`) and the no-jam pieces.

        Args:
            spec: the spec.

        Returns:
            The rows (on the certified set's spec), the NLP, the geometric checks and their warnings.

        Raises:
            SpecError: as for :meth:`certified`.
            ConditionError: a state whose conditions can never hold.
        """
        cert = self.certified(spec)
        blocks, checks, pieces = insertion.insertion_rows(cert.spec, cert.measure)
        warnings, geo_bad = _geo_warnings(
            checks, lambda g: f"state '{g.state}': {INSERTION_CHECKS.get(g.feature, g.feature)} (largest Bernstein "
            f"coefficient {g.max_value:.3g}): no admittance can be certified with this Theta")
        nlp = build_nlp(cert.spec, blocks, [(p.label, p.gens) for p in pieces])
        return Built(cert.spec, blocks, checks, nlp, warnings, geo_bad, {"cert": cert, "n_pieces": len(pieces)})

    def report_keys(self, spec: Spec, built: Built) -> dict:
        """``objective``, ``no_jam``, ``insertion``, the certified set's keys and ``paper``.

        Args:
            spec: the spec.
            built: what :meth:`build` returned.

        Returns:
            The keys.
        """
        cert = built.extra["cert"]
        return {"objective": "mu", "no_jam": "certified",
                "insertion": {"tilt_max_deg": float(np.degrees(cert.measure.tilt_max)),
                              "descent": spec.insertion.descent, "nojam_pieces": spec.insertion.nojam_pieces},
                **cert.as_dict(), "paper": paper_comparison(built.blocks)}

    def check(self, built: Built, a: np.ndarray, mu: float, grid: dict, status: str) -> Check:
        """The exact insertion check over the certified set (:func:`admsel.insertion.check_insertion`).

        Args:
            built: what :meth:`build` returned.
            a: the admittance as solved (3x3, trace 1).
            mu: the certified friction coefficient mu_M.
            grid: the sampled check's grid (``n_theta``, ``n_delta``, ``n_mu``).
            status: the solve's status so far.

        Returns:
            The check (``exact_check``); status ``error`` if it failed.
        """
        ex = insertion.check_insertion(built.spec, built.extra["cert"].measure, a, mu, **grid)
        passed = all(e.violations == 0 for e in ex)
        keys = {"exact_check": {"model": "rigid", "guarantee": "insertion", "grid": grid, "passed": passed,
                                "samples": int(sum(e.samples for e in ex)), "states": [e.as_dict() for e in ex]}}
        return Check(passed, keys, status if passed else "error")

    def solved_keys(self, built: Built, sol: Solution, a: np.ndarray, mu: float) -> dict:
        """``constraints``: the rows' census, slacks and binding rows at the answer.

        Args:
            built: what :meth:`build` returned.
            sol: the multistart's solution.
            a: the admittance as solved (3x3, trace 1).
            mu: the certified friction coefficient mu_M.

        Returns:
            The keys.
        """
        return {"constraints": constraint_summary(built.blocks, built.checks, a, mu, built.spec.options.margin)}

    def finish(self, report: dict, built: Built, sol: Solution) -> None:
        """The no-jam counts of the report, in place.

        Args:
            report: the report so far.
            built: what :meth:`build` returned.
            sol: the multistart's solution.
        """
        nojam_keys(report, built.nlp, sol.x, built.spec.options.margin, built.extra["n_pieces"])

    def verify(self, spec, a, mu, *, model, grid, largest_mu):
        """The insertion check of A at mu over the certified set, rebuilt from the spec with this Theta.

        ``passed``: at every sample of every state, under the rigid model, the motion is unique
        (or a separation), nothing jams or sticks, and the measure decreases while the part
        descends at least as fast as certified.

        Args:
            spec (Spec): the spec.
            a (np.ndarray): the admittance (3x3 SPD; its scale does not matter).
            mu (float): the friction bound.
            model (str | None): ``rigid`` or None.
            grid (tuple[int, int, int]): points per theta, delta and mu axis.
            largest_mu (bool): also bisect for the largest mu that passes on the grid.

        Returns:
            (dict): The keys ``guarantee``, ``model``, ``samples``, ``passed``, ``states``, the certified set's, ...

        Raises:
            UsageError: a model other than ``rigid``.
            SpecError: as for :meth:`certified`.
        """
        if model not in (None, "rigid"):
            raise UsageError(f"--model {model}: the insertion guarantee is checked under the rigid model")
        t0 = time.perf_counter()
        cert = self.certified(spec)
        states = insertion.check_insertion(cert.spec, cert.measure, a, mu, *grid)
        t1 = time.perf_counter()
        out = {"guarantee": "insertion", "model": "rigid", "samples": int(sum(st.samples for st in states)),
               "passed": all(st.violations == 0 for st in states), "states": [st.as_dict() for st in states],
               **cert.as_dict()}
        timing = {"check_s": t1 - t0}
        if largest_mu:
            best = largest_mu_where(lambda m: all(st.violations == 0 for st in insertion.check_insertion(
                cert.spec, cert.measure, a, m, *grid)), 4.0, 1e-3)
            out["largest_mu"] = {"insertion": best}
            out["largest_mu_note"] = "bisection on [0, 4] to 1e-3 on the same grid; 4 means no failure up to 4"
            timing["largest_mu_s"] = time.perf_counter() - t1
        out["timing"] = timing
        return out


PRINTED_READINGS = {
    "P1": "each state's (sub-)box centred on its own origin: theta = theta_c + theta', delta = delta_c + u (III-D)",
    "P2": "(29) at each of the 8 boundary points (F0/FM, theta' = +-theta_M, mu = 0/mu_M; (29) does not depend on "
          "delta, so F0/FM stands for Section VI's +-delta_M): 8 per feature point (rule29 'point', Section VI's "
          "count), or over all of them at once (rule29 'global', (27)-(28))",
    "P3": "the printed F2p < 0 of (64) read as -sigma F2p < 0, sigma the state's error-reducing sense; contact 1 "
          "is the {v-e} contact, contact 2 the {e-v} one (Section V-A)",
    "P4": "(17) of Proposition 1 and (19) of Proposition 3 at the box centre, at every friction extreme used",
    "P5": "(8) at the same boundary configurations and nonzero friction extremes as the state's proposition",
    "P6": "(57) on the edges L3, L4: the mu coefficient h4 + mu_M h2 (h5 + mu_M h2) bounded through S as one form",
    "P7": "the boxes are the spec's (theta and delta ranges per state; two_point_delta_box=paper for Section VI's "
          "width-1 box)",
}


def printed_repair(spec: Spec) -> tuple[Spec, list[str]]:
    """The minimal repair the text allows where (29) or (53) can never hold: sub-boxes (Section III-D).

    A state whose {e-v} contact has a delta half-width ``delta_M >= 1`` is split into the fewest
    delta sub-boxes that bring every sub-box below 1 (``n = floor(width / 2) + 1``); nothing else
    changes ({v-e} states need no repair: (36)-(41) hold on boxes of any width).
    """
    states, notes = [], []
    for st in spec.states:
        # the root bounds (29), (53) are in the delta of an {e-v} contact; (36)-(41) need no repair
        widths = [c.delta[1] - c.delta[0] for c in st.contacts if c.kind == "e-v"]
        n = max((int(np.floor(w / (2.0 * st.delta_sub_boxes))) + 1 for w in widths), default=1)
        if n > 1:
            n_sub = st.delta_sub_boxes * n
            notes.append(f"state '{st.name}': delta split into {n_sub} sub-boxes (delta_M "
                         f"{max(widths) / 2 / st.delta_sub_boxes:.4g} -> {max(widths) / 2 / n_sub:.4g})")
            st = replace(st, delta_sub_boxes=n_sub)
        states.append(st)
    return replace(spec, states=tuple(states)), notes


def printed_paper(rows, mu_max: float) -> dict:
    """The paper's A (normalised) in the printed rows: at 0.8314 and the largest mu it satisfies.

    Rows that can never hold (``never``) fail for every A; they are counted, and the largest mu
    is over the others.
    """
    an = paper_a_normalized()
    live = [r for r in rows if not r.never]

    def vals(rs, mu):
        return printed_values(rs, z_of(an, mu))

    at = vals(rows, PAPER_MU)
    fail = np.flatnonzero(at >= 0)

    mu_star = largest_mu_where(lambda mu: bool(vals(live, mu).max() < 0) if live else True, max(mu_max, 10.0), 1e-9)
    lim = vals(live, (mu_star or 0.0) + 1e-8) if live else np.zeros(1)
    return {"mu_M": PAPER_MU, "A": PAPER_A,
            "A_normalized": an.tolist(), "rows": PAPER_ROWS,
            "at_paper_mu": {"rows_failing": int(fail.size), "failing": [rows[i].label for i in fail[:20]],
                            "worst_row": float(at.max()), "worst_label": rows[int(np.argmax(at))].label,
                            "never_hold_failing": int(sum(rows[i].never is not None for i in fail))},
            "largest_mu_satisfied": mu_star,
            "limited_by": live[int(np.argmax(lim))].label if live else None}


F2P_CHOICES, RULE29_CHOICES, REPAIR_CHOICES = ("eq13", "eq11"), ("point", "global"), ("none", "sub-boxes")


@dataclass(frozen=True)
class Printed(Guarantee):
    """The paper's pipeline as printed (:mod:`admsel.printed`): the instant guarantee, the sliding model.

    The printed conditions are not all sound, so a failed exact check does not change the status:
    it is the finding, and the report's warnings say so. Where a printed inequality can never
    hold (``delta_M >= 1`` in (29) or (53)) the problem is infeasible by construction: no solve,
    and ``diagnosis.never_hold`` names the rows.

    Attributes:
        f2p: ``eq13`` (F2p as printed in (13)) or ``eq11`` (derived from eq. (11)).
        rule29: ``point`` ((29) at each boundary point) or ``global`` (once over all of them).
        repair: ``none`` or ``sub-boxes`` (:func:`printed_repair`, the sub-box reading of III-D).

    Raises:
        UsageError: a value not among those above.
    """

    f2p: str = "eq13"
    rule29: str = "point"
    repair: str = "none"
    name: ClassVar[str] = "instant"
    conditions: ClassVar[str] = "printed"
    solvers: ClassVar[tuple[str, ...]] = ("ipopt",)

    def __post_init__(self):
        for key, val, ok in (("f2p", self.f2p, F2P_CHOICES), ("rule29", self.rule29, RULE29_CHOICES),
                             ("repair", self.repair, REPAIR_CHOICES)):
            if val not in ok:
                raise UsageError(f"{key} {val!r}: expected " + " or ".join(repr(o) for o in ok))

    def label(self) -> str:
        """A short description for messages.

        Returns:
            The description.
        """
        return "paper's pipeline as printed (the instant guarantee under the sliding model)"

    @property
    def model(self) -> str:
        """``sliding``: the paper's eq. (7) only."""
        return "sliding"

    def options(self) -> dict:
        """The readings as the report's ``printed`` key gives them.

        Returns:
            ``f2p``, ``rule29`` and ``repair``.
        """
        return {"f2p": self.f2p, "rule29": self.rule29, "repair": self.repair}

    def validate(self, spec: Spec, settings: Settings) -> None:
        """Refuse the margin objective and a solver other than ``ipopt``.

        Args:
            spec: the spec.
            settings: the multistart and the solver.

        Raises:
            SpecError: ``options.objective`` is not ``mu``.
            UsageError: a solver other than ``ipopt``.
        """
        super().validate(spec, settings)
        if spec.options.objective != "mu":
            raise SpecError(spec.file, "options.objective", f"is {spec.options.objective!r}",
                            "'mu' with --conditions printed")

    def build(self, spec: Spec) -> Built:
        """The printed rows (:func:`admsel.printed.printed_rows`), after the repair if one is asked for.

        Args:
            spec: the spec.

        Returns:
            The printed rows (no NLP: :meth:`solve` builds one per branch round).

        Raises:
            SpecError: a state the printed conditions do not cover.
        """
        repaired, repair_notes = printed_repair(spec) if self.repair == "sub-boxes" else (spec, [])
        try:
            rows, notes = printed_rows(repaired, f2p=self.f2p, rule29=self.rule29)
        except PrintedError as err:
            raise SpecError(spec.file, "contact_states", str(err),
                            "{e-v}, {v-e} and {e-v, v-e} states with --conditions printed") from None
        never = [r for r in rows if r.never]
        return Built(spec, [], [], None, [], [],
                     {"rows": rows, "notes": notes, "repair_notes": repair_notes, "never": never,
                      "census": printed_census(rows), "repaired": repaired})

    def report_keys(self, spec: Spec, built: Built) -> dict:
        """``objective``, ``conditions``, ``printed``, ``paper``, ``paper_in_sound_rows`` and ``diagnosis``.

        ``diagnosis.never_hold`` names the printed rows that can never hold (and a warning is added to
        ``built``).

        Args:
            spec: the spec.
            built: what :meth:`build` returned.

        Returns:
            The keys.
        """
        rows, cen = built.extra["rows"], built.extra["census"]
        _, sound_blocks, _ = solved_rows(spec)
        keys = {"objective": "mu", "conditions": "printed",
                "printed": {**self.options(), "repair_notes": built.extra["repair_notes"],
                            "readings": PRINTED_READINGS, "census": cen, "notes": built.extra["notes"]},
                "paper": printed_paper(rows, spec.options.mu_max),
                "paper_in_sound_rows": {k: v for k, v in paper_comparison(sound_blocks).items()
                                        if k in ("largest_mu_satisfied", "limited_by")}}
        never = built.extra["never"]
        if never:
            reasons = sorted({r.never for r in never})
            keys["diagnosis"] = {"never_hold": [r.label for r in never], "reasons": reasons,
                                 "families": sorted({r.family for r in never}),
                                 "repair": "--printed-repair sub-boxes (the sub-box reading of Section III-D)"}
            built.warnings.append(f"{len(never)} printed inequalities can never hold for any A ({reasons[0]}"
                                  + (", ..." if len(reasons) > 1 else "") + "): the printed pipeline is "
                                  "infeasible here; --printed-repair sub-boxes applies the sub-box reading")
        return keys

    def solve(self, built: Built, settings: Settings) -> tuple[Solution, list[dict]]:
        """The branch rounds of the printed max terms (:func:`admsel.solve.solve_branches`).

        No solve where a printed row can never hold: the problem is infeasible by construction.

        Args:
            built: what :meth:`build` returned.
            settings: the multistart (the solver is IPOPT).

        Returns:
            The solution and, per start, its ``branch_rounds``.
        """
        if built.extra["never"]:
            return Solution("infeasible", None, [], {}, 0.0, 0.0), []
        sol, rounds = solve_branches(built.extra["repaired"], built.extra["rows"], n_starts=settings.starts,
                                     seed=settings.seed, ipopt_options=settings.ipopt_options)
        return sol, [{"branch_rounds": k} for k in rounds]

    def check(self, built: Built, a: np.ndarray, mu: float, grid: dict, status: str, rigid: bool = True) -> Check:
        """The exact check under the sliding (and rigid) model; a failure is the finding, not a status.

        Args:
            built: what :meth:`build` returned.
            a: the admittance as solved (3x3, trace 1).
            mu: the friction coefficient mu_M.
            grid: the sampled check's grid (``n_theta``, ``n_delta``, ``n_mu``).
            status: the solve's status (left as it is).
            rigid: also check under the rigid model (``exact_check_rigid``).

        Returns:
            The check (``exact_check``, ``exact_check_rigid``) and its warnings.
        """
        spec = built.spec
        checks = {}
        for model in ("sliding", "rigid") if rigid else ("sliding",):
            ex = exact.check_all(spec, a, mu, **grid, model=model)
            checks[model] = {"model": model, "grid": grid, "passed": all(e.violations == 0 for e in ex),
                             "samples": int(sum(e.samples for e in ex)), "states": [e.as_dict() for e in ex]}
        warnings = []
        for model, e in checks.items():
            if not e["passed"]:
                bad = [s["state"] for s in e["states"] if s["violations"]]
                warnings.append(
                    f"the printed optimum is not error-reducing under the {model} model at "
                    f"{sum(s['violations'] for s in e['states'])} of {e['samples']} samples ({', '.join(bad)}): "
                    "the printed conditions do not guarantee what they claim there")
        keys = {"exact_check": checks["sliding"]}
        if rigid:
            keys["exact_check_rigid"] = checks["rigid"]
        return Check(checks["sliding"]["passed"], keys, status, warnings)  # the finding, not a status

    def solved_keys(self, built: Built, sol: Solution, a: np.ndarray, mu: float) -> dict:
        """``constraints``: the printed rows' census, slacks (by family) and binding rows at the answer.

        Args:
            built: what :meth:`build` returned.
            sol: the solution.
            a: the admittance as solved (3x3, trace 1).
            mu: the friction coefficient mu_M.

        Returns:
            The keys.
        """
        rows, cen, margin = built.extra["rows"], built.extra["census"], built.extra["repaired"].options.margin
        vals, _, scale = active_forms(rows, z_of(a, mu))
        slack = -vals / scale
        by_fam: dict[str, float] = {}
        for r, s in zip(rows, slack):
            by_fam[r.family] = min(by_fam.get(r.family, np.inf), float(s))
        return {"constraints": {"total": cen["total"], "by_family": cen["by_family"], "margin": margin,
                                "min_slack": float(slack.min()), "min_slack_by_family": by_fam,
                                "binding": [r.label for r, s in zip(rows, slack) if s <= margin + BINDING_TOL]}}

    def unsolved_keys(self, built: Built, sol: Solution, settings: Settings) -> dict:
        """``constraints``: the printed rows' census (no diagnosis solve).

        Args:
            built: what :meth:`build` returned.
            sol: the solution (none verified).
            settings: the multistart.

        Returns:
            The keys.
        """
        cen = built.extra["census"]
        return {"constraints": {"total": cen["total"], "by_family": cen["by_family"]}}

    def census_keys(self, spec: Spec, built: Built) -> dict:
        """``constraints.census``: the printed rows by family.

        Args:
            spec: the spec.
            built: what :meth:`build` returned.

        Returns:
            The census.
        """
        cen = built.extra["census"]
        return {"as_solved": {"total": cen["total"], "by_family": cen["by_family"], "geometric_checks": 0}}

    def verify(self, spec, a, mu, *, model, grid, largest_mu):
        """Sample eq. (7) (and, under the rigid model, sticks and jams) of ``a`` on every state's box.

        Args:
            spec (Spec): the spec (its states expanded).
            a (np.ndarray): the admittance (3x3 SPD; its scale does not matter).
            mu (float): the friction bound.
            model (str | None): ``rigid`` or ``sliding`` (None: ``sliding``).
            grid (tuple[int, int, int]): points per theta, delta and mu axis.
            largest_mu (bool): also bisect for the largest mu that passes on the grid, per model.

        Returns:
            (dict): The keys ``model``, ``samples``, ``passed``, ``not_judged``, ``states``, ``timing``, ...
        """
        return _verify_instant(spec, a, mu, model or self.model, grid, largest_mu)


def as_guarantee(g: Guarantee | str | None) -> Guarantee:
    """A guarantee object from itself, ``"instant"``, ``"insertion"``, ``"printed"`` or None (instant).

    Args:
        g: the guarantee, its name or None.

    Returns:
        The guarantee (a name gives its defaults).

    Raises:
        UsageError: an unknown name or type.
    """
    if g is None:
        return Instant()
    if isinstance(g, Guarantee):
        return g
    named = {"instant": Instant, "insertion": Insertion, "printed": Printed}
    if isinstance(g, str) and g in named:
        return named[g]()
    raise UsageError(f"guarantee {g!r}: expected 'instant', 'insertion', 'printed' or an admsel.Instant(), "
                     "admsel.Insertion() or admsel.Printed()")


PRINTED_ONLY = "the paper's pipeline is the instant guarantee under the sliding model, solved with IPOPT"


def from_flags(guarantee: str = "instant", *, no_jam: bool = False, no_jam_grid: int = 5,
               tilt_max: float | None = None, conditions: str = "sound", f2p: str | None = None,
               rule29: str | None = None, repair: str | None = None, solver: str = "ipopt") -> Guarantee:
    """The guarantee that the command line's flags describe; every rule about which flags go together.

    ``--conditions printed`` gives :class:`Printed` (only with the instant guarantee, without
    ``--no-jam``, ``--tilt-max`` or ``--solver sqp``); ``--guarantee insertion`` gives
    :class:`Insertion` (without ``--no-jam``); else :class:`Instant`.

    Args:
        guarantee: ``--guarantee`` (``instant`` or ``insertion``).
        no_jam: ``--no-jam``.
        no_jam_grid: ``--no-jam-grid``.
        tilt_max: ``--tilt-max``, Theta in degrees (insertion only; None: the spec's).
        conditions: ``--conditions`` (``sound`` or ``printed``).
        f2p: ``--printed-f2p`` (None: not given).
        rule29: ``--printed-29`` (None: not given).
        repair: ``--printed-repair`` (None: not given).
        solver: ``--solver``.

    Returns:
        The guarantee object.

    Raises:
        UsageError: flags that cannot go together, named as the user wrote them.
    """
    given = [flag for flag, v in (("--printed-f2p", f2p), ("--printed-29", rule29), ("--printed-repair", repair))
             if v is not None]
    if conditions not in ("sound", "printed"):
        raise UsageError(f"--conditions {conditions}: expected sound or printed")
    if conditions != "printed" and given:
        raise UsageError(f"{given[0]}: only with --conditions printed")
    if conditions == "printed":
        bad = ("--guarantee insertion" if guarantee != "instant" else "--no-jam" if no_jam
               else "--solver sqp" if solver != "ipopt" else None)
        if bad:
            raise UsageError(f"{bad}: not with --conditions printed ({PRINTED_ONLY})")
        if tilt_max is not None:
            raise UsageError("--tilt-max: only with --guarantee insertion")
        return Printed(f2p or "eq13", rule29 or "point", repair or "none")
    if guarantee == "insertion":
        if no_jam:
            raise UsageError("--no-jam: the insertion guarantee certifies no jam itself, over every two-point state "
                             "(drop --no-jam)")
        return Insertion(tilt_max)
    if guarantee != "instant":
        raise UsageError(f"--guarantee {guarantee}: expected instant or insertion")
    if tilt_max is not None:
        raise UsageError("--tilt-max: only with --guarantee insertion")
    return Instant(no_jam, no_jam_grid)
