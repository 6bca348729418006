"""The whole-insertion guarantee (:mod:`admsel.insertion`, docs/insertion.md) as a guarantee object."""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from typing import ClassVar

import numpy as np

from admsel import insertion
from admsel.errors import SpecError, UsageError
from admsel.force_rows import with_force_limit
from admsel.grip import frame_spec, grip_blocks, grip_corners, grip_entries, grip_generators, grip_sub_boxes, twist_map
from admsel.guarantee.base import Built, Check, Guarantee, Settings, exact_check_keys, geo_warnings
from admsel.nlp import build_nlp
from admsel.paper import is_paper_example, paper_comparison
from admsel.report import constraint_summary, nojam_keys
from admsel.rows import largest_mu_where
from admsel.solve import Solution
from admsel.spec import FUNNELS, Spec
from admsel.tolerances import report_keys as tolerance_keys
from admsel.units import monomial_scales

COVERS = ("every geometry of the box: the states are the union over the box's corners (and the nominal drawing), "
          "every row is independent of the offsets at a fixed configuration, and what moves with them (the origin "
          "heights of the tube and the measure, the two-point curves and their deltas, the pruning, the initial set's "
          "lateral range) is bounded by its extremes over the corners, where an affine function of the offsets "
          "takes them (docs/insertion.md, \"Over a tolerance box\"); the landing checked at a 3-point grid of the box; "
          "the sampled check at every corner, each with its own states")

GRIP_COVERS = ("; a grip offset as a change of frame (admsel.grip): the certified set (states, initial set, measure "
               "or tube) is the part's, at the grip's nominal place, every row in that frame is replaced by its "
               "Bernstein coefficients over the grip box (A -> T A T^T), and the no-jam cones take the gripper's "
               "generators at the corners of each sub-box of the grip box (affine in the offset: a certificate per "
               "sub-box); the sampled check at each grip corner in the part's frame")


DEFAULT_MAX_CONDITION = 1000.0
"""The condition limit of ``--guarantee insertion`` where neither ``--max-condition`` nor ``device.max_condition``
gives one: an admittance a device can realise (stiffness ratios up to 1000)."""


def with_default_condition(spec: Spec) -> Spec:
    """The spec with ``device.max_condition`` set to :data:`DEFAULT_MAX_CONDITION` where it is not given.

    Args:
        spec: the spec.

    Returns:
        The spec (itself if its ``device`` gives a condition limit, or ``none``).
    """
    if spec.device.max_condition is not None:
        return spec
    return replace(spec, device=replace(spec.device, max_condition=DEFAULT_MAX_CONDITION))


INSERTION_CHECKS = {
    "free_descent": "the free motion v = v0 of a contact without force does not descend fast enough",
    "free_measure": "the free motion v = v0 of a contact without force lets the measure grow",
    "descends": "the one-degree-of-freedom motion neither rises nor descends consistently over the box",
    "turns": "the descending motion does not turn one way over the box",
    "segment": "the flush segment shrinks to a point at an end of its slide (both contacts meet there; with each "
               "contact's own friction, det M > 0 fails as the segment vanishes, so no motion is certified)",
    "friction_0": "the descending motion slides contact 1 against its friction direction",
    "friction_1": "the descending motion slides contact 2 against its friction direction",
    "measure": "the descending motion lets the measure grow (tilts more than k per unit of descent)",
    "tube": "the descending motion tilts out of the tube where the state's curve meets its boundary",
}


@dataclass(frozen=True)
class Insertion(Guarantee):
    """The whole-insertion guarantee (docs/insertion.md), under the rigid model (jams count).

    From every start in the spec's initial set, with any friction up to mu_M, the part stays in
    the certified set, descends at a certified rate and never jams.

    Attributes:
        tilt_max: Theta in degrees, the largest tilt of the certified set (default: the spec's
            ``insertion.tilt_max_deg``, else the initial tilts + 1.5 deg).
        funnel: what bounds the tilt: ``tube`` (a tilt bound widening with depth, checked on its
            boundary; :mod:`admsel.insertion.tube`) or ``measure`` (``V = |theta| + k h`` never
            grows); default the spec's ``insertion.funnel`` (``tube``).
        tube: the tube's knots ``(depth, theta_deg)`` (default: the spec's ``insertion.tube``, else
            :data:`admsel.insertion.DEFAULT_TUBE`).

    Raises:
        UsageError: ``tilt_max`` is not in (0, 90) degrees, or an unknown funnel.
    """

    tilt_max: float | None = None
    funnel: str | None = None
    tube: tuple[tuple[float, float], ...] | None = None
    name: ClassVar[str] = "insertion"

    def __post_init__(self):
        if self.tilt_max is not None and not (isinstance(self.tilt_max, (int, float)) and 0 < self.tilt_max < 90):
            raise UsageError(f"--tilt-max {self.tilt_max}: expected degrees in (0, 90)")
        if self.funnel is not None and self.funnel not in FUNNELS:
            raise UsageError(f"--funnel {self.funnel}: expected one of {', '.join(FUNNELS)}")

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
            SpecError: ``options.objective`` is not ``mu``; ``tolerances`` outside what the certificate
                covers (:func:`admsel.tolerances.certificate_scope`).
            UsageError: an unknown solver.
        """
        super().validate(spec, settings)
        if spec.options.objective != "mu":
            raise SpecError(spec.file, "options.objective", f"is {spec.options.objective!r}",
                            "'mu' with --guarantee insertion (the margin objective is the frictionless instant case)")
        if spec.tolerances:  # before any work (certified_spec refuses it too, for a direct caller)
            insertion.require_box_covered(spec)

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
                                 replace(spec, insertion=replace(spec.insertion, tilt_max_deg=self.tilt_max)),
                                 funnel=self.funnel, tube=self.tube)

    def build(self, spec: Spec) -> Built:
        """The certified set's rows (:func:`admsel.insertion.insertion_rows`) and the no-jam pieces.

        The condition number of A is bounded by the spec's ``device.max_condition``, else by
        :data:`DEFAULT_MAX_CONDITION` (:func:`with_default_condition`).

        Args:
            spec: the spec.

        Returns:
            The rows (on the certified set's spec), the NLP, the geometric checks and their warnings.

        Raises:
            SpecError: as for :meth:`certified`.
            ConditionError: a state whose conditions can never hold.
        """
        cert = self.certified(with_default_condition(frame_spec(spec)))
        blocks, checks, pieces = insertion.insertion_rows(cert.spec, cert.funnel)
        grips = grip_entries(spec)
        if grips:  # the rows of the part's frame over the grip box, the cones as the gripper's (admsel.grip)
            blocks = grip_blocks(spec, blocks, grips[0], monomial_scales(spec.length_scale))
            pieces = [replace(p, label=f"{p.label}|grip{j}", gens=grip_generators(spec, p.gens, box))
                      for p in pieces for j, box in enumerate(grip_sub_boxes(spec))]
        blocks, cones = with_force_limit(cert.spec, blocks)
        warnings, geo_bad = geo_warnings(
            checks, lambda g: f"state '{g.state}': {INSERTION_CHECKS.get(g.feature, g.feature)} (largest Bernstein "
            f"coefficient {g.max_value:.3g}): no admittance can be certified with this Theta")
        nlp = build_nlp(cert.spec, blocks, [(p.label, p.gens) for p in pieces], cones)
        return Built(cert.spec, blocks, checks, nlp, warnings, geo_bad,
                     {"cert": cert, "n_pieces": len(pieces), "grip_corners": grip_corners(spec),
                      "tolerances": spec.tolerances})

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
                              "descent": spec.insertion.descent, "nojam_pieces": spec.insertion.nojam_pieces,
                              "funnel": "tube" if cert.tube is not None else "measure"},
                **cert.as_dict(), "paper": {**paper_comparison(built.blocks), "example": is_paper_example(spec)},
                **tolerance_keys(replace(cert.spec, tolerances=built.extra["tolerances"]),
                                 COVERS + (GRIP_COVERS if grip_entries(spec) else ""))}

    def check(self, built: Built, a: np.ndarray, mu: float, grid: dict, status: str) -> Check:
        """The exact insertion check over the certified set (:func:`admsel.insertion.check_insertion`).

        Args:
            built: what :meth:`build` returned.
            a: the admittance as solved (3x3, trace 1).
            mu: the certified friction coefficient mu_M.
            grid: the sampled check's grid (``n_theta``, ``n_delta``, ``n_mu``).
            status: the solve's status so far.

        Over a tolerance box, at every corner of it, each with its own states cut to the common
        funnel (:func:`admsel.insertion.corner_sets`), the states named ``state (g<k>)``; with a grip
        box, at every corner of that too, in the part's frame with ``T(o) A T(o)^T`` (``state (g<k>,
        grip dx,dy)``).

        Returns:
            The check (``exact_check``); status ``error`` if it failed.
        """
        cert = built.extra["cert"]
        ex = []
        grips = built.extra["grip_corners"]
        for j, o in enumerate(grips):  # a grip box: the part's frame at each of its corners, A -> T A T^T
            t = twist_map(o)
            for k, sp in enumerate(insertion.corner_sets(cert)):  # a tolerance box: every corner, its own states
                got = insertion.check_insertion(sp, cert.funnel, t @ a @ t.T, mu, **grid)
                tag = f"g{k}" + (f", grip {o[0]:+.6g},{o[1]:+.6g}" if len(grips) > 1 else "")
                ex += [replace(e, state=f"{e.state} ({tag})") for e in got] if built.spec.tolerances else got
        passed = all(e.violations == 0 for e in ex)
        keys = {"exact_check": exact_check_keys("rigid", grid, ex, guarantee="insertion")}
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
            model (str | None): ignored: the insertion guarantee is always checked under the rigid model.
            grid (tuple[int, int, int]): points per theta, delta and mu axis.
            largest_mu (bool): also bisect for the largest mu that passes on the grid.

        Returns:
            (dict): The keys ``guarantee``, ``model``, ``samples``, ``passed``, ``states``, the certified set's, ...

        Raises:
            SpecError: as for :meth:`certified`.
        """
        t0 = time.perf_counter()
        cert = self.certified(spec)
        states = insertion.check_insertion(cert.spec, cert.funnel, a, mu, *grid)
        t1 = time.perf_counter()
        out = {"guarantee": "insertion", "model": "rigid", "samples": int(sum(st.samples for st in states)),
               "passed": all(st.violations == 0 for st in states), "states": [st.as_dict() for st in states],
               **cert.as_dict()}
        timing = {"check_s": t1 - t0}
        if largest_mu:
            best = largest_mu_where(lambda m: all(st.violations == 0 for st in insertion.check_insertion(
                cert.spec, cert.funnel, a, m, *grid)), 4.0, 1e-3)
            out["largest_mu"] = {"insertion": best}
            out["largest_mu_note"] = "bisection on [0, 4] to 1e-3 on the same grid; 4 means no failure up to 4"
            timing["largest_mu_s"] = time.perf_counter() - t1
        out["timing"] = timing
        return out


