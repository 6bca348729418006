"""The solve pipeline's JSON report: build it, write it atomically, summarise it for a human.

Every field is a plain type. Fields that depend on the machine are grouped under ``timing`` and
``versions``; with those two removed, the same spec and options give byte-identical JSON.
"""

from __future__ import annotations

import json
import os
import platform
import tempfile
from pathlib import Path

import casadi as ca
import numpy as np

from admsel import __version__
from admsel.conditions import RowBlock, census, rows_numpy, solved_rows
from admsel.nlp import MU
from admsel.spec import Spec

PAPER_MU = 0.8314
PAPER_A = [[24.2029, -1.6472, -2.6031], [-1.6472, 35.7328, 0.0004], [-2.6031, 0.0004, 0.5331]]
PAPER_ROWS = 296
BINDING_TOL = 1e-7
EXACT_GRID = {"n_theta": 41, "n_delta": 41, "n_mu": 11}
TIMING_KEYS = ("timing", "versions")


def _labels(blocks: list[RowBlock]) -> list[str]:
    return [lab for b in blocks for lab in b.labels]


def largest_mu_where(ok, hi: float, tol: float) -> float | None:
    """Largest mu in [0, hi] with ``ok(mu)``, by bisection to ``tol``.

    Assumes the failing set grows with mu (checked only at the bisection points). ``None`` if
    ``ok(0)`` is false; ``hi`` if ``ok(hi)`` holds.
    """
    if not ok(0.0):
        return None
    if ok(hi):
        return hi
    lo = 0.0
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if ok(mid) else (lo, mid)
    return lo


def max_mu_satisfied(blocks: list[RowBlock], a: np.ndarray, hi: float = 10.0) -> float:
    """Largest mu at which every certificate row holds for a fixed A (bisection, 1e-9; nan: none)."""
    mu = largest_mu_where(lambda m: bool(rows_numpy(blocks, a, m).max() < 0), hi, 1e-9)
    return float("nan") if mu is None else mu


def paper_comparison(blocks: list[RowBlock]) -> dict:
    """The paper's A (normalised) in our rows at mu = 0.8314, and the largest mu it satisfies."""
    a = np.array(PAPER_A)
    an = a / np.trace(a)
    rows = rows_numpy(blocks, an, PAPER_MU)
    labels = _labels(blocks)
    fail = np.flatnonzero(rows >= 0)
    mu_star = max_mu_satisfied(blocks, an)
    at = rows_numpy(blocks, an, mu_star + 1e-8 if np.isfinite(mu_star) else 0.0)
    return {
        "mu_M": PAPER_MU,
        "A": PAPER_A,
        "A_normalized": an.tolist(),
        "rows": PAPER_ROWS,
        "at_paper_mu": {"rows_failing": int(fail.size),
                        "failing": [labels[i] for i in fail[:20]],
                        "worst_row": float(rows.max()),
                        "worst_label": labels[int(np.argmax(rows))]},
        "largest_mu_satisfied": mu_star if np.isfinite(mu_star) else None,  # None: fails at mu = 0
        "limited_by": labels[int(np.argmax(at))],
    }


def constraint_summary(blocks: list[RowBlock], checks, a: np.ndarray, mu: float, margin: float,
                       binding_at: float | None = None) -> dict:
    """Census, smallest slack (overall and per family) and binding rows at the solution.

    A row binds if its slack is within ``BINDING_TOL`` of ``binding_at`` (default: ``margin``;
    for the margin objective, the maximised margin).
    """
    rows = rows_numpy(blocks, a, mu)
    labels = _labels(blocks)
    fams = [b.family for b in blocks for _ in b.labels]
    slack = -rows
    by_fam: dict[str, float] = {}
    for f, s in zip(fams, slack):
        by_fam[f] = min(by_fam.get(f, np.inf), float(s))
    at = margin if binding_at is None else binding_at
    binding = [labels[i] for i in np.flatnonzero(slack <= at + BINDING_TOL)]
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
    ``<= -margin_M`` (rows scaled to unit largest coefficient, trace(A) = 1).
    ``largest_mu_satisfied``: the largest mu at which the same A still satisfies every row of the
    friction problem (``blocks``: all rows, (8) and the sliding test included), i.e. how much
    friction the frictionless optimum tolerates (bisection to 1e-9; ``None`` if none).
    """
    mu_star = max_mu_satisfied(blocks, a)
    return {"margin_M": float(margin_m),
            "largest_mu_satisfied": mu_star if np.isfinite(mu_star) else None}


def error_report(spec: Spec, message: str) -> dict:
    """The report of a run that failed with an exception: status ``error`` and the message."""
    return {"schema": "admsel.report/1", "name": spec.name, "spec_file": spec.file,
            "spec_sha256": spec.sha256, "model": "sliding", "status": "error", "error": message,
            "mu_M": None, "A": None, "A_normalized": None, "eigenvalues": None,
            "timing": {}, "versions": {"admsel": __version__, "casadi": ca.__version__,
                                       "numpy": np.__version__, "python": platform.python_version()}}


def _active_bounds(x: np.ndarray, eps: float, mu_max: float) -> list[str]:
    names = ["L11", "L21", "L22", "L31", "L32", "L33"]
    out = [f"{names[k]} = epsilon_diag" for k in (0, 2, 5) if x[k] <= eps * (1 + 1e-6)]
    if x[MU] >= mu_max * (1 - 1e-9):
        out.append("mu_M = mu_max")
    return out


def parse_spec_nosub(spec: Spec) -> dict:
    """Census of the same spec with every state on a single box (no sub-boxes)."""
    from dataclasses import replace

    states = tuple(replace(s, theta_sub_boxes=1, delta_sub_boxes=1) for s in spec.states)
    _, blocks, checks = solved_rows(replace(spec, states=states))
    return census(blocks, checks)


def to_json(report: dict) -> str:
    """Canonical JSON: sorted keys, two-space indent, trailing newline."""
    return json.dumps(report, indent=2, sort_keys=True, allow_nan=False, default=_plain) + "\n"


def _plain(x):
    if isinstance(x, (np.floating, np.integer, np.bool_)):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    raise TypeError(f"not JSON serialisable: {type(x).__name__}")


def write_atomic(path: str | Path, text: str | bytes) -> None:
    """Write ``text`` (or bytes, e.g. a PNG) to ``path`` via a temporary file in the same folder, fsync and rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)  # an ordinary file, not mkstemp's 0600
    try:
        with (os.fdopen(fd, "wb") if isinstance(text, bytes) else os.fdopen(fd, "w", encoding="utf-8")) as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def strip_timing(report: dict) -> dict:
    """The report without its machine-dependent groups (for byte comparisons)."""
    return {k: v for k, v in report.items() if k not in TIMING_KEYS}


def _centre_text(cc: dict, c) -> str:
    from admsel.device import summary_line_from

    return summary_line_from(cc["below_tip"], cc["lateral"], c)


def summary(report: dict, out_path: str) -> str:
    """A short human summary of a report."""
    lines = [f"admsel {__version__}  {report['name']}  ({report['spec_file']})"]
    n_opt = sum(s["status"] == "optimal" for s in report["starts"])
    lines.append(f"status     {report['status']}  (model: {report['model']}; "
                 f"{n_opt}/{len(report['starts'])} starts optimal)")
    p = report["paper"]
    if report.get("margin_M") is not None:
        lm = report["largest_mu_satisfied"]
        lines.append(f"margin_M   {report['margin_M']:.6e}  (objective margin: mu_M fixed to 0; every row "
                     f"<= -margin_M; the A satisfies every row up to mu = "
                     f"{'none' if lm is None else f'{lm:.4f}'})")
    elif report.get("mu_M") is not None:
        lines.append(f"mu_M       {report['mu_M']:.6f}    paper: {p['mu_M']}")
    if report.get("mu_M") is not None:
        lines.append("A (trace 1)")
        for row in report["A_normalized"]:
            lines.append("  [" + "  ".join(f"{v:+.6f}" for v in row) + "]")
        ev = report["eigenvalues"]
        lines.append("eigenvalues " + "  ".join(f"{v:.3e}" for v in ev)
                     + ("   active: " + ", ".join(report["active_bounds"]) if report["active_bounds"] else ""))
        if "force_scale" in report:
            fs = report["force_scale"]
            lines.append(f"forces     at most {fs['max_force']:.4g} (force), {fs['max_moment']:.4g} (moment) per unit "
                         "speed for A_normalized: choose A = c A_normalized with c >= |v0| * "
                         f"{fs['max_force']:.4g} / F_max")
        if "compliance_center" in report:
            from admsel.device import ComplianceCentre

            cc = report["compliance_center"]
            c = ComplianceCentre(tuple(cc["point"]), cc["axes_deg"], tuple(cc["compliances"]))
            lines.append("device     " + _centre_text(cc, c))
    c = report["constraints"]
    fam = " + ".join(f"{k} {v}" for k, v in c["by_family"].items())
    cen = c["census"]
    nosub = f" {cen['without_sub_boxes']['total']} without sub-boxes;" if "without_sub_boxes" in cen else ""
    lines.append(f"rows       {c['total']} = {fam}  (+{cen['as_solved']['geometric_checks']} geometric checks;"
                 f"{nosub} paper: {p['rows']})")
    if "binding" in c:
        b = c["binding"] + c.get("no_jam_binding", [])
        lines.append(f"binding    {len(b)} row(s)" + (f": {b[0]}" + (" ..." if len(b) > 1 else "") if b else ""))
    if report.get("no_jam") == "certified":
        lines.append(f"no-jam     certified: a Farkas certificate on each of {c['no_jam_samples']} pieces of the "
                     "two-point states (every configuration of each piece)")
    elif "no_jam" in report:
        lines.append(f"no-jam     {report['no_jam']}: a Farkas certificate at {c['no_jam_samples']} two-point "
                     f"configurations ({report['no_jam_grid']} per variable); checked on the finer exact grid")
    if report.get("guarantee") == "insertion":
        ini, cs, me = report["initial_set"], report["certified_set"], report["measure"]
        lines.append(f"initial    tilt [{ini['theta_deg'][0]:.4g}, {ini['theta_deg'][1]:.4g}] deg, lateral "
                     f"[{ini['lateral'][0]:.4g}, {ini['lateral'][1]:.4g}], {ini['height']:.4g} above the fixture")
        lines.append(f"certified  {len(cs['states'])} states up to |theta| <= {cs['tilt_max_deg']:.4g} deg"
                     + (f" ({len(cs['dropped_by_funnel'])} cut away by the funnel)" if cs["dropped_by_funnel"] else ""))
        lines.append(f"measure    V = |theta| + k h decreases, k = {me['k_rad_per_length']:.4g} rad per length; "
                     f"descent >= {me['descent_min']:.3g} |v0|, inserted within {me['time_bound']:.4g} time units")
    at = p["at_paper_mu"]
    held = ("fails even at mu = 0" if p["largest_mu_satisfied"] is None
            else f"holds up to mu = {p['largest_mu_satisfied']:.4f}")
    lines.append(f"paper's A  at mu = {p['mu_M']}: {at['rows_failing']} row(s) fail (worst {at['worst_row']:+.2e});"
                 f" {held} (limited by {p['limited_by']})")
    if "exact_check" in report and report["exact_check"].get("guarantee") == "insertion":
        e = report["exact_check"]
        wm = max((s["worst_measure_rate"] for s in e["states"] if s["worst_measure_rate"] is not None),
                 default=None)
        lines.append(f"exact      {'passed' if e['passed'] else 'FAILED'}: every contact mode (rigid model) sampled at "
                     f"{e['samples']} points: one motion, no jam, dV/dt <= "
                     + ("-" if wm is None else f"{wm:+.2e}") + " |v0|")
    elif "exact_check" in report:
        e = report["exact_check"]
        judged = [s for s in e["states"] if s["worst_margin"] is not None]  # None: no sample judged
        worst = (f"worst margin {max(judged, key=lambda s: s['worst_margin'])['worst_margin']:+.2e} "
                 f"({max(judged, key=lambda s: s['worst_margin'])['state']})" if judged else "no sample judged")
        unjudged = [s["state"] for s in e["states"] if s["worst_margin"] is None]
        lines.append(f"exact      {'passed' if e['passed'] else 'FAILED'}: eq. (7) sampled at {e['samples']} points, "
                     + worst + (f"; not judged anywhere (no sliding motion keeps the contacts): {', '.join(unjudged)}"
                                if unjudged and judged else ""))
    t = report["timing"]
    n_st = len(report["starts"])
    method = "IPOPT" if report["solver"]["name"] == "ipopt" else "SQP"
    lines.append(f"time       build {t['build_s']:.2f} s, {method} {t['ipopt_s']:.2f} s for {n_st} starts,"
                 f" exact check {t['exact_check_s']:.2f} s")
    if "diagnosis" in report:
        d = report["diagnosis"]
        if "never_hold" in d:
            lines.append(f"diagnosis  {len(d['never_hold'])} printed row(s) can never hold, e.g. {d['never_hold'][0]}; "
                         f"repair: {d['repair']}")
        else:
            what = ", ".join(f"{k} ({v:.2g})" for k, v in d.get("slack_needed", {}).items()) or \
                ", ".join(d.get("geometric", []))
            lines.append(f"diagnosis  conflicting: {what}")
    if report.get("conditions") == "printed":
        pr = report["printed"]
        rig = report.get("exact_check_rigid")
        lines.insert(2, f"conditions printed (F2p {pr['f2p']}, (29) per {pr['rule29']}, repair {pr['repair']}): "
                        f"{pr['census']['total']} printed inequalities, by equation "
                        + ", ".join(f"{k} {v}" for k, v in pr["census"]["by_equation"].items()))
        if rig is not None:
            lines.append(f"rigid      {'passed' if rig['passed'] else 'FAILED'}: every contact mode sampled at "
                         f"{rig['samples']} points ({sum(s['violations'] for s in rig['states'])} violations)")
    for w in report.get("warnings", []):
        lines.append(f"warning    {w}")
    if out_path:
        lines.append(f"report     {out_path}")
    return "\n".join(lines)


__all__ = ["to_json", "write_atomic", "summary", "strip_timing", "paper_comparison", "constraint_summary"]
