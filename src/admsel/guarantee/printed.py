"""The paper's pipeline as printed (:mod:`admsel.printed`) as a guarantee object, with its readings and repair."""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import ClassVar

import numpy as np

from admsel import exact
from admsel.conditions import solved_rows
from admsel.errors import SpecError, UsageError
from admsel.guarantee.base import Built, Check, Guarantee, Settings, exact_check_keys, verify_instant
from admsel.paper import PAPER_A, PAPER_MU, PAPER_ROWS, paper_a_normalized, paper_comparison
from admsel.printed import PrintedError, active_forms, printed_rows, printed_values
from admsel.printed import census as printed_census
from admsel.report import BINDING_TOL
from admsel.rows import largest_mu_where, z_of
from admsel.solve import Solution, solve_branches
from admsel.spec import Spec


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
        """Refuse the margin objective, device limits and a solver other than ``ipopt``.

        Args:
            spec: the spec.
            settings: the multistart and the solver.

        Raises:
            SpecError: ``options.objective`` is not ``mu``.
            UsageError: a solver other than ``ipopt``, device limits (the printed rows are solved in
                branch rounds on a parametric NLP that has none), or ``tolerances``.
        """
        super().validate(spec, settings)
        if spec.options.objective != "mu":
            raise SpecError(spec.file, "options.objective", f"is {spec.options.objective!r}",
                            "'mu' with --conditions printed")
        if spec.device.limits():
            raise UsageError("--max-condition/--max-force (or device:): not with --conditions printed (the paper's "
                             "rows are solved as printed, without device limits)")
        if spec.tolerances:
            raise UsageError("tolerances: not with --conditions printed (the paper's rows are for one drawing; the "
                             "sound instant guarantee certifies a tolerance box)")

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
        warnings = []
        if never:
            reasons = sorted({r.never for r in never})
            warnings.append(f"{len(never)} printed inequalities can never hold for any A ({reasons[0]}"
                            + (", ..." if len(reasons) > 1 else "") + "): the printed pipeline is "
                            "infeasible here; --printed-repair sub-boxes applies the sub-box reading")
        return Built(spec, [], [], None, warnings, [],
                     {"rows": rows, "notes": notes, "repair_notes": repair_notes, "never": never,
                      "census": printed_census(rows), "repaired": repaired})

    def report_keys(self, spec: Spec, built: Built) -> dict:
        """``objective``, ``conditions``, ``printed``, ``paper``, ``paper_in_sound_rows`` and ``diagnosis``.

        ``diagnosis.never_hold`` names the printed rows that can never hold.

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
                "paper_in_sound_rows": {k: v for k, v in paper_comparison(sound_blocks, spec.length_scale).items()
                                        if k in ("largest_mu_satisfied", "limited_by")}}
        never = built.extra["never"]
        if never:
            reasons = sorted({r.never for r in never})
            keys["diagnosis"] = {"never_hold": [r.label for r in never], "reasons": reasons,
                                 "families": sorted({r.family for r in never}),
                                 "repair": "--printed-repair sub-boxes (the sub-box reading of Section III-D)"}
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
            checks[model] = exact_check_keys(model, grid, ex)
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
        return verify_instant(spec, a, mu, model or self.model, grid, largest_mu)


