"""The solve pipeline: build the rows, solve, re-check, assemble the report (the layer the API stands on).

:func:`run_solve` is ``admsel.Problem.solve`` (and ``admsel solve``): for ``guarantee="instant"``
the Proposition rows of :mod:`admsel.conditions` (the paper's guarantee, with the sampled no-jam
certificate of ``--no-jam``); for ``"insertion"`` :func:`run_insertion_solve`, the certified set of
:mod:`admsel.insertion`. Both build the NLP (:mod:`admsel.nlp`), run the multistart with its numpy
re-check (:mod:`admsel.solve`), sample the exact conditions (:mod:`admsel.exact`,
:func:`admsel.insertion.check_insertion`), read the optimum as a device (:mod:`admsel.device`) and
return the report as a plain dict (:mod:`admsel.report` has its pieces and writes it). Pure apart
from timing: nothing is written here.
"""

from __future__ import annotations

import json
import platform
import time

import casadi as ca
import numpy as np

from admsel import __version__
from admsel.conditions import census, nojam_samples, solved_rows
from admsel.device import centre_dict, force_scale, rigid_axes
from admsel.exact import check_all
from admsel.nlp import MU, build_nlp, l_to_a, nojam_rows_numpy
from admsel.report import (BINDING_TOL, EXACT_GRID, _active_bounds, constraint_summary, frictionless_summary,
                           paper_comparison, parse_spec_nosub)
from admsel.solve import SQP_OPTIONS, diagnose_infeasible, solve
from admsel.spec import Spec, SpecError


def _solver_keys(sol, method: str, n_starts: int, seed: int) -> dict:
    """``starts`` and ``solver`` of a report: every start's outcome and the options used."""
    return {"starts": [{"index": s.index, "kind": s.kind, "status": s.status, "ipopt_status": s.ipopt_status,
                        "mu_M": s.mu_M, "iterations": s.iterations, "verified": s.verified,
                        "max_row": s.max_row} for s in sol.starts],
            "solver": {"name": method,
                       "options": sol.options if method == "ipopt" else json.loads(json.dumps(SQP_OPTIONS)),
                       "n_starts": n_starts, "seed": seed}}


def _optimum_keys(spec: Spec, sol, nlp) -> dict:
    """``mu_M``, ``A``, ``A_normalized``, ``eigenvalues``, ``active_bounds`` of a solution."""
    a = l_to_a(sol.x, nlp.kappa)
    return {"mu_M": float(sol.x[MU]), "A": a.tolist(), "A_normalized": (a / np.trace(a)).tolist(),
            "eigenvalues": np.linalg.eigvalsh(a).tolist(),
            "active_bounds": _active_bounds(sol.x, spec.options.epsilon_diag, spec.options.mu_max),
            "compliance_center": centre_dict(spec, a / np.trace(a))}


def _nojam_keys(report: dict, nlp, sol, margin: float, n_certificates: int) -> None:
    """The no-jam entries of ``constraints``: count, smallest slack, binding rows."""
    c = report["constraints"]
    c["no_jam_samples"] = n_certificates
    if sol.x is not None and not n_certificates:  # no two-point state: nothing can jam, no rows
        c["no_jam_min_slack"] = None
        c["no_jam_binding"] = []
    elif sol.x is not None:
        nj_rows = nojam_rows_numpy(nlp, sol.x)
        nj_labels = nlp.labels[nlp.n_rows:nlp.n_rows + len(nj_rows)]
        c["no_jam_min_slack"] = float(-nj_rows.max())
        c["no_jam_binding"] = [lab for lab, r in zip(nj_labels, nj_rows)
                               if -r <= margin + BINDING_TOL and not lab.endswith("separation")]


def _finish(report: dict, status: str, t_build: float, sol, t_exact: float) -> dict:
    report["status"] = status
    report["timing"] = {"build_s": t_build, "solver_build_s": sol.build_time_s, "ipopt_s": sol.solver_time_s,
                        "per_start_s": [s.time_s for s in sol.starts], "exact_check_s": t_exact}
    report["versions"] = {"admsel": __version__, "casadi": ca.__version__, "numpy": np.__version__,
                          "python": platform.python_version()}
    return report


def press_warnings(checks) -> list[str]:
    """One warning per contact that the nominal motion does not press everywhere on its box."""
    return [f"state '{g.state}': contact {g.feature}: the nominal motion does not press it "
            f"everywhere on the box (max wn.v0 = {g.max_value:.3g}); the box is wider than the state"
            for g in checks if g.kind == "presses" and not g.ok]


def _warn_mu_max(report: dict, spec: Spec) -> None:
    """The warning of a solve whose mu_M stopped at ``options.mu_max``."""
    if "mu_M = mu_max" in report["active_bounds"]:
        report["warnings"].append(f"mu_M reached options.mu_max = {spec.options.mu_max}: these "
                                  "conditions do not bound mu_M; the true optimum is larger")


def run_solve(spec: Spec, *, n_starts: int = 8, seed: int = 0,
              ipopt_options: dict | None = None, exact_grid: dict | None = None,
              no_jam_grid: int | None = None, method: str = "ipopt", guarantee: str = "instant") -> dict:
    """Build, solve, re-check and report. Pure apart from timing; writes nothing.

    ``guarantee``: ``instant`` (the paper's: every feature point approaches its mated location at
    every configuration of the states' boxes) or ``insertion`` (:func:`run_insertion_solve`).
    ``no_jam_grid`` (instant only): if given, add the sampled no-jam certificate of every two-point
    state on that many values per variable; the guarantee is then for the rigid model (jams count)
    and the exact check uses the rigid model on its (finer) grid.
    """
    if guarantee == "insertion":
        return run_insertion_solve(spec, n_starts=n_starts, seed=seed, ipopt_options=ipopt_options,
                                   exact_grid=exact_grid, method=method)
    t0 = time.perf_counter()
    all_blocks, blocks, checks = solved_rows(spec)  # blocks: the rows imposed (objective margin: mu = 0)
    nojam = nojam_samples(spec, no_jam_grid) if no_jam_grid else None
    nlp = build_nlp(spec, blocks, nojam)
    t_build = time.perf_counter() - t0
    geo_bad = [g for g in checks if g.kind == "no_force" and not g.ok]
    warnings = press_warnings(checks)
    warnings += [f"state '{g.state}': feature {g.feature}: the contact carries no force and d.v0 >= 0 "
                 f"somewhere on the box (max {g.max_value:.3g}): no admittance can be certified"
                 for g in geo_bad]
    sol = solve(nlp, blocks, n_starts=n_starts, seed=seed, ipopt_options=ipopt_options,
                eps=spec.options.epsilon_diag, method=method)
    status = sol.status
    margin_obj = spec.options.objective == "margin"
    if geo_bad:
        status = "infeasible"
    grid = {**EXACT_GRID, **(exact_grid or {})}
    if margin_obj:
        grid["n_mu"] = 1  # mu_M = 0: one friction value
    report: dict = {
        "schema": "admsel.report/1",
        "name": spec.name,
        "spec_file": spec.file,
        "spec_sha256": spec.sha256,
        "guarantee": "instant",
        "model": "rigid" if no_jam_grid else "sliding",
        "objective": spec.options.objective,
        "options": {k: getattr(spec.options, k) for k in spec.options.field_names()},
        "paper": paper_comparison(all_blocks),
        **_solver_keys(sol, method, n_starts, seed),
        "warnings": warnings,
    }
    no_sub = parse_spec_nosub(spec)
    t_exact = 0.0
    if sol.x is not None:
        a = l_to_a(sol.x, nlp.kappa)
        mu = float(sol.x[MU])
        t1 = time.perf_counter()
        model = report["model"]
        exact = check_all(spec, a, mu, **grid, model=model)
        t_exact = time.perf_counter() - t1
        passed = all(e.violations == 0 for e in exact)
        if not passed and no_jam_grid:
            # the no-jam condition is sampled: a jam between samples is a limitation, not a bug
            status = "inaccurate"
            warnings.append("the rigid-model check found jams or sticks between the no-jam samples; "
                            "increase --no-jam-grid")
        elif not passed:
            status = "error"  # a sound certificate cannot be violated: never report it as optimal
        best = next(s for s in sol.starts if s.x is sol.x)
        report.update({
            **_optimum_keys(spec, sol, nlp),
            "constraints": constraint_summary(blocks, checks, a, mu, spec.options.margin,
                                              best.value if margin_obj else None),
            "exact_check": {"model": model, "grid": grid, "passed": passed,
                            "samples": int(sum(e.samples for e in exact)),
                            "states": [e.as_dict() for e in exact]},
        })
        if margin_obj:
            report.update(frictionless_summary(all_blocks, a, best.value))
        report["force_scale"] = force_scale(spec, a, mu, model)
        report["warnings"] += rigid_axes(a, spec.options.epsilon_diag, spec.options.min_eigenvalue)
        _warn_mu_max(report, spec)
        report["solver"]["iterations"] = best.iterations
        report["solver"]["best_start"] = best.index
    else:
        c = census(blocks, checks)
        report.update({"mu_M": None, "A": None, "A_normalized": None, "eigenvalues": None,
                       "constraints": {"total": c["total"], "by_family": c["by_family"]}})
        if margin_obj:
            report.update({"margin_M": None, "largest_mu_satisfied": None})
        if status == "infeasible" and not geo_bad:
            report["diagnosis"] = diagnose_infeasible(nlp, blocks, ipopt_options, spec.options.margin)
    if geo_bad:
        report["diagnosis"] = {"geometric": [f"{g.state}|{g.feature}" for g in geo_bad],
                               "families": ["geometric"]}
    report["constraints"]["census"] = {"as_solved": census(blocks, checks), "without_sub_boxes": no_sub}
    if no_jam_grid:
        report["no_jam"] = "sampled"
        report["no_jam_grid"] = no_jam_grid
        _nojam_keys(report, nlp, sol, spec.options.margin, len(nojam))
    return _finish(report, status, t_build, sol, t_exact)


INSERTION_CHECKS = {
    "free_descent": "the free motion v = v0 of a contact without force does not descend fast enough",
    "free_measure": "the free motion v = v0 of a contact without force lets the measure grow",
    "descends": "the one-degree-of-freedom motion neither rises nor descends consistently over the box",
    "turns": "the descending motion does not turn one way over the box",
    "friction_0": "the descending motion slides contact 1 against its friction direction",
    "friction_1": "the descending motion slides contact 2 against its friction direction",
    "measure": "the descending motion lets the measure grow (tilts more than k per unit of descent)",
}


def run_insertion_solve(spec: Spec, *, n_starts: int = 8, seed: int = 0, ipopt_options: dict | None = None,
                        exact_grid: dict | None = None, method: str = "ipopt") -> dict:
    """``--guarantee insertion``: build the certified set and its rows, solve, re-check, report.

    Pipeline (:mod:`admsel.insertion`): the initial set (its free fall must land on a state, else
    :class:`SpecError`), the states enumerated up to Theta, the measure, the funnel cut, the rows
    and no-jam pieces, the NLP, the multistart (every start re-checked with numpy, no-jam rows
    included), then the sampled rigid-model check of :func:`admsel.insertion.check_insertion`.
    Report keys beyond the instant ones: ``guarantee``, ``initial_set``, ``certified_set``,
    ``measure``, ``no_jam`` (``certified``); ``model`` is ``rigid``.

    Raises:
        SpecError: no ``enumeration`` block, an initial set that lands outside every state, or an
            initial tilt beyond Theta.
    """
    from admsel.insertion import check_insertion, insertion_rows, prepare

    if spec.options.objective != "mu":
        raise SpecError(spec.file, "options.objective", f"is {spec.options.objective!r}",
                        "'mu' with --guarantee insertion (the margin objective is the frictionless instant case)")
    t0 = time.perf_counter()
    cert = prepare(spec)
    spec_c, meas = cert.spec, cert.measure
    blocks, checks, pieces = insertion_rows(spec_c, meas)
    nlp = build_nlp(spec_c, blocks, [(p.label, p.gens) for p in pieces])
    t_build = time.perf_counter() - t0
    geo_bad = [g for g in checks if g.kind == "no_force" and not g.ok]
    warnings = press_warnings(checks)
    warnings += [f"state '{g.state}': {INSERTION_CHECKS.get(g.feature, g.feature)} (largest Bernstein "
                 f"coefficient {g.max_value:.3g}): no admittance can be certified with this Theta"
                 for g in geo_bad]
    sol = solve(nlp, blocks, n_starts=n_starts, seed=seed, ipopt_options=ipopt_options,
                eps=spec.options.epsilon_diag, method=method)
    status = "infeasible" if geo_bad else sol.status
    grid = {**EXACT_GRID, **(exact_grid or {})}
    report: dict = {
        "schema": "admsel.report/1", "name": spec.name, "spec_file": spec.file, "spec_sha256": spec.sha256,
        "guarantee": "insertion", "model": "rigid", "objective": "mu",
        "options": {k: getattr(spec.options, k) for k in spec.options.field_names()},
        "insertion": {"tilt_max_deg": float(np.degrees(meas.tilt_max)), "descent": spec.insertion.descent,
                      "nojam_pieces": spec.insertion.nojam_pieces},
        **cert.as_dict(),
        "paper": paper_comparison(blocks),
        **_solver_keys(sol, method, n_starts, seed),
        "warnings": warnings,
        "no_jam": "certified",
    }
    t_exact = 0.0
    if sol.x is not None:
        a = l_to_a(sol.x, nlp.kappa)
        mu = float(sol.x[MU])
        t1 = time.perf_counter()
        exact = check_insertion(spec_c, meas, a, mu, **grid)
        t_exact = time.perf_counter() - t1
        passed = all(e.violations == 0 for e in exact)
        if not passed:
            status = "error"  # a sound certificate cannot be violated: never report it as optimal
        best = next(s for s in sol.starts if s.x is sol.x)
        report["force_scale"] = force_scale(spec_c, a, mu, "rigid")
        report["warnings"] += rigid_axes(a, spec.options.epsilon_diag, spec.options.min_eigenvalue)
        report.update({
            **_optimum_keys(spec, sol, nlp),
            "constraints": constraint_summary(blocks, checks, a, mu, spec.options.margin),
            "exact_check": {"model": "rigid", "guarantee": "insertion", "grid": grid, "passed": passed,
                            "samples": int(sum(e.samples for e in exact)),
                            "states": [e.as_dict() for e in exact]},
        })
        _warn_mu_max(report, spec)
        report["solver"]["iterations"] = best.iterations
        report["solver"]["best_start"] = best.index
    else:
        c = census(blocks, checks)
        report.update({"mu_M": None, "A": None, "A_normalized": None, "eigenvalues": None,
                       "constraints": {"total": c["total"], "by_family": c["by_family"]}})
        if status == "infeasible" and not geo_bad:
            report["diagnosis"] = diagnose_infeasible(nlp, blocks, ipopt_options, spec.options.margin)
    if geo_bad:
        report["diagnosis"] = {"geometric": [f"{g.state}|{g.feature}" for g in geo_bad],
                               "families": ["geometric"]}
    report["constraints"]["census"] = {"as_solved": census(blocks, checks)}
    _nojam_keys(report, nlp, sol, spec.options.margin, len(pieces))
    return _finish(report, status, t_build, sol, t_exact)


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
    from dataclasses import replace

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
    from admsel.conditions import monomials, sym_vec
    from admsel.printed import printed_values
    from admsel.report import PAPER_A, PAPER_MU, PAPER_ROWS, largest_mu_where

    an = np.array(PAPER_A) / np.trace(PAPER_A)
    live = [r for r in rows if not r.never]

    def vals(rs, mu):
        return printed_values(rs, np.array(monomials(sym_vec(an), mu)))

    at = vals(rows, PAPER_MU)
    fail = np.flatnonzero(at >= 0)

    mu_star = largest_mu_where(lambda mu: bool(vals(live, mu).max() < 0) if live else True, max(mu_max, 10.0), 1e-9)
    lim = vals(live, (mu_star or 0.0) + 1e-8) if live else np.zeros(1)
    return {"mu_M": PAPER_MU, "A": PAPER_A, "A_normalized": an.tolist(), "rows": PAPER_ROWS,
            "at_paper_mu": {"rows_failing": int(fail.size), "failing": [rows[i].label for i in fail[:20]],
                            "worst_row": float(at.max()), "worst_label": rows[int(np.argmax(at))].label,
                            "never_hold_failing": int(sum(rows[i].never is not None for i in fail))},
            "largest_mu_satisfied": mu_star,
            "limited_by": live[int(np.argmax(lim))].label if live else None}


def run_printed_solve(spec: Spec, *, n_starts: int = 8, seed: int = 0, ipopt_options: dict | None = None,
                      exact_grid: dict | None = None, f2p: str = "eq13", rule29: str = "point",
                      repair: str = "none") -> dict:
    """``--conditions printed``: the paper's pipeline as printed (:mod:`admsel.printed`), solved and checked.

    The printed rows (readings :data:`PRINTED_READINGS`), their census, IPOPT with branch
    re-selection and the numpy re-check of every printed expression
    (:func:`admsel.solve.solve_branches`); then what admsel checks of any answer: eq. (7) sampled
    under the sliding model (``exact_check``, the paper's guarantee) and the rigid model
    (``exact_check_rigid``). The printed conditions are not all sound, so a failed exact check
    does not change the status: it is the finding, and the report's warnings say so.
    ``repair="sub-boxes"``: :func:`printed_repair`. Where a printed inequality can never hold
    (``delta_M >= 1`` in (29) or (53)) the problem is infeasible by construction: no solve, and
    ``diagnosis.never_hold`` names the rows.

    Raises:
        SpecError: a state the printed pipeline does not build (Propositions 4, 5; the definite
            cases (55)-(56)).
    """
    from admsel.printed import PrintedError, active_forms, printed_rows
    from admsel.printed import census as printed_census
    from admsel.report import paper_comparison
    from admsel.solve import solve_branches

    if spec.options.objective != "mu":
        raise SpecError(spec.file, "options.objective", f"is {spec.options.objective!r}",
                        "'mu' with --conditions printed")
    if repair not in ("none", "sub-boxes"):
        raise ValueError(f"repair {repair!r}: expected 'none' or 'sub-boxes'")
    t0 = time.perf_counter()
    repaired, repair_notes = printed_repair(spec) if repair == "sub-boxes" else (spec, [])
    try:
        rows, notes = printed_rows(repaired, f2p=f2p, rule29=rule29)
    except PrintedError as err:
        raise SpecError(spec.file, "contact_states", str(err),
                        "{e-v}, {v-e} and {e-v, v-e} states with --conditions printed") from None
    cen = printed_census(rows)
    t_build = time.perf_counter() - t0
    never = [r for r in rows if r.never]
    grid = {**EXACT_GRID, **(exact_grid or {})}
    _, sound_blocks, _ = solved_rows(spec)
    report: dict = {
        "schema": "admsel.report/1", "name": spec.name, "spec_file": spec.file, "spec_sha256": spec.sha256,
        "guarantee": "instant", "model": "sliding", "objective": "mu", "conditions": "printed",
        "options": {k: getattr(spec.options, k) for k in spec.options.field_names()},
        "printed": {"f2p": f2p, "rule29": rule29, "repair": repair, "repair_notes": repair_notes,
                    "readings": PRINTED_READINGS, "census": cen, "notes": notes},
        "paper": printed_paper(rows, spec.options.mu_max),
        "paper_in_sound_rows": {k: v for k, v in paper_comparison(sound_blocks).items()
                                if k in ("largest_mu_satisfied", "limited_by")},
        "warnings": [],
    }
    if never:
        from admsel.solve import Solution

        sol = Solution("infeasible", None, [], {}, 0.0, 0.0)
        rounds: list[int] = []
        reasons = sorted({r.never for r in never})
        report["diagnosis"] = {"never_hold": [r.label for r in never], "reasons": reasons,
                               "families": sorted({r.family for r in never}),
                               "repair": "--printed-repair sub-boxes (the sub-box reading of Section III-D)"}
        report["warnings"].append(f"{len(never)} printed inequalities can never hold for any A ({reasons[0]}"
                                  + (", ..." if len(reasons) > 1 else "") + "): the printed pipeline is "
                                  "infeasible here; --printed-repair sub-boxes applies the sub-box reading")
    else:
        sol, rounds = solve_branches(repaired, rows, n_starts=n_starts, seed=seed, ipopt_options=ipopt_options)
    report.update(_solver_keys(sol, "ipopt", n_starts, seed))
    for s, k in zip(report["starts"], rounds):
        s["branch_rounds"] = k
    t_exact = 0.0
    if sol.x is not None:
        from admsel.conditions import monomials, sym_vec

        a = l_to_a(sol.x, spec.options.min_eigenvalue)
        mu = float(sol.x[MU])
        z = np.array(monomials(sym_vec(a), mu))
        vals, _, _ = active_forms(rows, z)
        slack = -active_forms(rows, z)[0] / active_forms(rows, z)[2]
        t1 = time.perf_counter()
        checks = {}
        for model in ("sliding", "rigid"):
            ex = check_all(spec, a, mu, **grid, model=model)
            checks[model] = {"model": model, "grid": grid, "passed": all(e.violations == 0 for e in ex),
                             "samples": int(sum(e.samples for e in ex)), "states": [e.as_dict() for e in ex]}
        t_exact = time.perf_counter() - t1
        best = next(s for s in sol.starts if s.x is sol.x)
        by_fam: dict[str, float] = {}
        for r, s in zip(rows, slack):
            by_fam[r.family] = min(by_fam.get(r.family, np.inf), float(s))
        nlp_like = type("N", (), {"kappa": spec.options.min_eigenvalue})
        report.update({
            **_optimum_keys(spec, sol, nlp_like),
            "constraints": {"total": cen["total"], "by_family": cen["by_family"], "margin": spec.options.margin,
                            "min_slack": float(slack.min()), "min_slack_by_family": by_fam,
                            "binding": [r.label for r, s in zip(rows, slack)
                                        if s <= spec.options.margin + BINDING_TOL]},
            "exact_check": checks["sliding"], "exact_check_rigid": checks["rigid"],
            "force_scale": force_scale(spec, a, mu, "sliding"),
        })
        report["warnings"] += rigid_axes(a, spec.options.epsilon_diag, spec.options.min_eigenvalue)
        for model, e in checks.items():
            if not e["passed"]:
                bad = [s["state"] for s in e["states"] if s["violations"]]
                report["warnings"].append(
                    f"the printed optimum is not error-reducing under the {model} model at "
                    f"{sum(s['violations'] for s in e['states'])} of {e['samples']} samples ({', '.join(bad)}): "
                    "the printed conditions do not guarantee what they claim there")
        _warn_mu_max(report, spec)
        report["solver"]["iterations"] = best.iterations
        report["solver"]["best_start"] = best.index
    else:
        report.update({"mu_M": None, "A": None, "A_normalized": None, "eigenvalues": None,
                       "constraints": {"total": cen["total"], "by_family": cen["by_family"]}})
    report["constraints"]["census"] = {"as_solved": {"total": cen["total"], "by_family": cen["by_family"],
                                                     "geometric_checks": 0}}
    return _finish(report, sol.status, t_build, sol, t_exact)
