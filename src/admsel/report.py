"""The keys of a solve report, built from a solution (the summaries are in :mod:`admsel.summaries`).

Every field is a plain type; the file side (canonical JSON, atomic writes, the header) is
:mod:`admsel.files`.
"""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np

from admsel.conditions import solved_rows
from admsel.device import centre_dict
from admsel.files import header
from admsel.nlp import MU, nojam_rows_numpy
from admsel.rows import RowBlock, census, labels, max_mu_satisfied, rows_numpy
from admsel.solve import SQP_OPTIONS
from admsel.spec import Spec
from admsel.units import normalized, scaled_normalized
from admsel.version import versions

SCHEMA = "admsel.report/1"
BINDING_TOL = 1e-7
EXACT_GRID = {"n_theta": 41, "n_delta": 41, "n_mu": 11}


def constraint_summary(blocks: list[RowBlock], checks, a: np.ndarray, mu: float, margin: float,
                       binding_at: float | None = None) -> dict:
    """Census, smallest slack (overall and per family) and binding rows at the solution.

    A row binds if its slack is within ``BINDING_TOL`` of ``binding_at`` (default: ``margin``;
    for the margin objective, the maximised margin).
    """
    rows = rows_numpy(blocks, a, mu)
    labs = labels(blocks)
    fams = [b.family for b in blocks for _ in b.labels]
    slack = -rows
    by_fam: dict[str, float] = {}
    for f, s in zip(fams, slack):
        by_fam[f] = min(by_fam.get(f, np.inf), float(s))
    at = margin if binding_at is None else binding_at
    binding = [labs[i] for i in np.flatnonzero(slack <= at + BINDING_TOL)]
    c = census(blocks, checks)
    return {
        "total": c["total"],
        "by_family": c["by_family"],
        "margin": margin,
        "min_slack": float(slack.min()),
        "min_slack_by_family": by_fam,
        "binding": binding,
        "geometric_checks": [{"state": g.state, "feature": g.feature, "max_value": g.max_value,
                              "kind": g.kind, "ok": g.ok} for g in checks],
    }


def frictionless_summary(blocks: list[RowBlock], a: np.ndarray, margin_m: float) -> dict:
    """The keys of a margin-objective report (the frictionless special case, Huang & Schimmels 2003).

    ``margin_M``: the maximised margin, re-checked with numpy: every certificate row at mu = 0 is
    ``<= -margin_M`` (rows scaled to unit largest coefficient as polynomials in A_s, trace(A_s) = 1).
    ``largest_mu_satisfied``: the largest mu at which the same A still satisfies every row of the
    friction problem (``blocks``: all rows, (8) and the sliding test included), i.e. how much
    friction the frictionless optimum tolerates (bisection to 1e-9; ``None`` if none).
    """
    mu_star = max_mu_satisfied(blocks, a)
    return {"margin_M": float(margin_m),
            "largest_mu_satisfied": mu_star if np.isfinite(mu_star) else None}


def error_report(spec: Spec, message: str, model: str = "sliding") -> dict:
    """The report of a run that failed with an exception: status ``error`` and the message."""
    return {**header(SCHEMA, spec), "model": model, "status": "error", "error": message,
            "mu_M": None, "A": None, "A_normalized": None, "eigenvalues": None, "condition_number": None, "timing": {},
            "versions": versions()}


def active_bounds(x: np.ndarray, eps: float, mu_max: float) -> list[str]:
    names = ["L11", "L21", "L22", "L31", "L32", "L33"]
    out = [f"{names[k]} = epsilon_diag" for k in (0, 2, 5) if x[k] <= eps * (1 + 1e-6)]
    if x[MU] >= mu_max * (1 - 1e-9):
        out.append("mu_M = mu_max")
    return out


def census_without_sub_boxes(spec: Spec) -> dict:
    """Census of the same spec with every state on a single box (no sub-boxes)."""
    states = tuple(replace(s, theta_sub_boxes=1, delta_sub_boxes=1) for s in spec.states)
    _, blocks, checks = solved_rows(replace(spec, states=states))
    return census(blocks, checks)


def solver_keys(sol, method: str, n_starts: int, seed: int) -> dict:
    """``starts`` and ``solver`` of a report: every start's outcome and the options used."""
    return {"starts": [{"index": s.index, "kind": s.kind, "status": s.status, "ipopt_status": s.ipopt_status,
                        "mu_M": s.mu_M, "iterations": s.iterations, "verified": s.verified,
                        "max_row": s.max_row} for s in sol.starts],
            "solver": {"name": method,
                       "options": sol.options if method == "ipopt" else json.loads(json.dumps(SQP_OPTIONS)),
                       "n_starts": n_starts, "seed": seed}}


def optimum_keys(spec: Spec, x: np.ndarray, a: np.ndarray) -> dict:
    """``mu_M``, ``A``, ``A_normalized``, ``A_scaled``, ``eigenvalues``, ``active_bounds``, ``compliance_center``.

    ``A`` is the solve's ``S A_s S`` (trace(A_s) = 1), ``A_normalized`` ``S A_s S / L`` and
    ``A_scaled`` the trace-1 A_s (:mod:`admsel.units`); for ``length_scale`` 1 all three are A / trace(A).
    """
    an = normalized(a, spec.length_scale)
    return {"mu_M": float(x[MU]), "A": a.tolist(), "A_normalized": an.tolist(),
            "A_scaled": scaled_normalized(a, spec.length_scale).tolist(),
            "eigenvalues": np.linalg.eigvalsh(a).tolist(),
            "active_bounds": active_bounds(x, spec.options.epsilon_diag, spec.options.mu_max),
            "compliance_center": centre_dict(spec, an)}


UNSOLVED = {"mu_M": None, "A": None, "A_normalized": None, "A_scaled": None, "eigenvalues": None,
            "condition_number": None}
"""The optimum keys of a report without a solution."""


def device_keys(asked, built) -> dict:
    """The report's ``device``: the limits solved with (None: no limit) and where the condition limit came from.

    Args:
        asked: the spec's ``device`` as given (:class:`admsel.spec.Device`: the ``device:`` block and
            the flags over it).
        built: what the guarantee built (its spec's ``device`` is what the NLP imposed; its NLP the
            cones of the force limit).
    """
    lim = built.spec.device.limits()
    cones = built.nlp.cones if built.nlp is not None else ()
    return {"max_condition": lim.get("max_condition"), "max_force": lim.get("max_force"),
            "max_condition_default": asked.max_condition is None and "max_condition" in lim,
            "force_cones": int(sum(len(c.labels) for c in cones))}


def nojam_keys(report: dict, nlp, x: np.ndarray | None, margin: float, n_certificates: int) -> None:
    """The no-jam entries of ``constraints``: count, smallest slack, binding rows."""
    c = report["constraints"]
    c["no_jam_samples"] = n_certificates
    if x is not None and not n_certificates:  # no two-point state: nothing can jam, no rows
        c["no_jam_min_slack"] = None
        c["no_jam_binding"] = []
    elif x is not None:
        nj_rows = nojam_rows_numpy(nlp, x)
        nj_labels = nlp.labels[nlp.n_rows:nlp.n_rows + len(nj_rows)]
        c["no_jam_min_slack"] = float(-nj_rows.max())
        c["no_jam_binding"] = [lab for lab, r in zip(nj_labels, nj_rows)
                               if -r <= margin + BINDING_TOL and not lab.endswith("separation")]


def press_warnings(checks) -> list[str]:
    """One warning per contact that the nominal motion does not press everywhere on its box."""
    return [f"state '{g.state}': contact {g.feature}: the nominal motion does not press it "
            f"everywhere on the box (max wn.v0 = {g.max_value:.3g}); the box is wider than the state"
            for g in checks if g.kind == "presses" and not g.ok]


def mu_max_warning(report: dict, spec: Spec) -> list[str]:
    """The warning of a solve whose mu_M stopped at ``options.mu_max`` (empty if it did not)."""
    if "mu_M = mu_max" in report["active_bounds"]:
        return [f"mu_M reached options.mu_max = {spec.options.mu_max}: these "
                "conditions do not bound mu_M; the true optimum is larger"]
    return []
