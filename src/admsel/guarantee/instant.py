"""The paper's instantaneous guarantee with sound conditions (:mod:`admsel.conditions`), and its no-jam variant."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from admsel import exact
from admsel.conditions import MAX_NOJAM_GRID, nojam_samples, solved_rows
from admsel.force_rows import with_force_limit
from admsel.errors import UsageError
from admsel.guarantee.base import (Built, Check, Guarantee, Settings, exact_check_keys, geo_warnings,
                                   verify_instant)
from admsel.nlp import build_nlp
from admsel.paper import is_paper_example, paper_comparison
from admsel.report import census_without_sub_boxes, constraint_summary, frictionless_summary, nojam_keys
from admsel.solve import Solution
from admsel.spec import Spec
from admsel.tolerances import over_box, require_covered
from admsel.tolerances import report_keys as tolerance_keys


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
        if (isinstance(self.no_jam_grid, bool) or not isinstance(self.no_jam_grid, int)
                or not 1 <= self.no_jam_grid <= MAX_NOJAM_GRID):
            raise UsageError(f"no_jam_grid (--no-jam-grid) {self.no_jam_grid!r}: expected an integer in "
                             f"[1, {MAX_NOJAM_GRID}]")

    @property
    def model(self) -> str:
        """``rigid`` with ``no_jam``, else ``sliding`` (the paper's eq. (7) only)."""
        return "rigid" if self.no_jam else "sliding"

    def validate(self, spec: Spec, settings: Settings) -> None:
        """Refuse a solver other than ``ipopt``/``sqp`` and a tolerance box the certificate does not cover.

        Args:
            spec: the spec.
            settings: the multistart and the solver.

        Raises:
            SpecError: ``tolerances`` outside :func:`admsel.tolerances.certificate_scope`, or with hand-written states.
            UsageError: an unknown solver.
        """
        super().validate(spec, settings)
        require_covered(spec)  # before the union over the box is enumerated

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
        blocks, cones = with_force_limit(spec, blocks)
        warnings, geo_bad = geo_warnings(
            checks, lambda g: f"state '{g.state}': feature {g.feature}: the contact carries no force and d.v0 >= 0 "
            f"somewhere on the box (max {g.max_value:.3g}): no admittance can be certified")
        return Built(spec, blocks, checks, build_nlp(spec, blocks, nojam, cones), warnings, geo_bad,
                     {"all_blocks": all_blocks, "n_nojam": len(nojam or [])})

    def report_keys(self, spec: Spec, built: Built) -> dict:
        """``objective`` and ``paper`` (the paper's A in these rows, :func:`admsel.paper.paper_comparison`).

        Args:
            spec: the spec.
            built: what :meth:`build` returned.

        Returns:
            The keys.
        """
        return {"objective": spec.options.objective,
                "paper": {**paper_comparison(built.extra["all_blocks"], spec.length_scale),
                          "example": is_paper_example(spec)}, **tolerance_keys(spec)}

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
        ex = over_box(built.spec, lambda sp: exact.check_all(sp, a, mu, **grid, model=self.model))
        passed = all(e.violations == 0 for e in ex)
        warnings = []
        if not passed and self.no_jam:
            # the no-jam condition is sampled: a jam between samples is a limitation, not a bug
            status = "inaccurate"
            warnings.append("the rigid-model check found jams or sticks between the no-jam samples; "
                            "increase --no-jam-grid")
        elif not passed:
            status = "error"  # a sound certificate cannot be violated: never report it as optimal
        keys = {"exact_check": exact_check_keys(self.model, grid, ex)}
        return Check(passed, keys, status, early_warnings=warnings)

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
        return verify_instant(spec, a, mu, model or self.model, grid, largest_mu)


