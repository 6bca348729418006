"""Every terminal summary, in one place: what ``admsel`` prints after each command.

Each function takes a report (a plain dict, as written to JSON) and the path it was written to
(empty: no path line) and returns the text; nothing here computes anything the report lacks.
"""

from __future__ import annotations

from pathlib import Path

from admsel.device import ComplianceCenter, summary_line_from
from admsel.version import __version__


def solve_summary(report: dict, out_path: str) -> str:
    """The terminal summary of a solve report.

    Args:
        report: the solve report (a plain dict, as written to JSON).
        out_path: the path the report was written to (printed last; empty: no path line).

    Returns:
        The text.
    """
    lines = [f"admsel {__version__}  {report['name']}  ({report['spec_file']})"]
    n_opt = sum(s["status"] == "optimal" for s in report["starts"])
    lines.append(f"status     {report['status']}  (model: {report['model']}; "
                 f"{n_opt}/{len(report['starts'])} starts optimal)")
    if report.get("error"):
        lines.append(f"error      {report['error']}")
    p = report["paper"]
    example = p.get("example", True)  # Section VI's peg: the paper's figures and its A are worth a line
    if report.get("margin_M") is not None:
        lm = report["largest_mu_satisfied"]
        lines.append(f"margin_M   {report['margin_M']:.6e}  (objective margin: mu_M fixed to 0; every row "
                     f"<= -margin_M; the A satisfies every row up to mu = "
                     f"{'none' if lm is None else f'{lm:.4f}'})")
    elif report.get("mu_M") is not None:
        lines.append(f"mu_M       {report['mu_M']:.6f}" + (f"    paper: {p['mu_M']}" if example else ""))
    if report.get("mu_M") is not None:
        ell = report.get("length_scale", 1.0)
        if ell == 1.0:
            lines.append("A (trace 1)")
        else:
            lines.append(f"A_scaled (trace 1 in the scaled coordinates (vx/L, vy/L, omega), L = {ell:g})")
        for row in report["A_normalized" if ell == 1.0 else "A_scaled"]:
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
            cc = report["compliance_center"]
            c = ComplianceCenter(tuple(cc["point"]), cc["axes_deg"], tuple(cc["compliances"]))
            cond = report.get("condition_number")
            lines.append("device     " + summary_line_from(cc["below_tip"], cc["lateral"], c)
                         + ("" if cond is None else f"; condition number {cond:.4g}"))
    if "tolerances" in report:
        tb = report["tolerances"]
        box = "; ".join(f"{e['name']} " + ", ".join(f"{ax} [{e[ax][0]:g}, {e[ax][1]:g}]"
                                                    for ax in ("dx", "dy", "offset") if e.get(ax, [0.0, 0.0]) != [0.0, 0.0])
                        for e in tb["entries"])
        lines.append(f"tolerances {box}: certified at every geometry of the box ({len(tb['corners'])} corners)")
    if report.get("device") is not None and limits_line(report["device"]):
        lines.append("limits     " + limits_line(report["device"]))
    c = report["constraints"]
    fam = " + ".join(f"{k} {v}" for k, v in c["by_family"].items())
    cen = c["census"]
    notes = [f"+{cen['as_solved']['geometric_checks']} geometric checks"]
    notes += [f"{cen['without_sub_boxes']['total']} without sub-boxes"] if "without_sub_boxes" in cen else []
    notes += [f"paper: {p['rows']}"] if example else []
    lines.append(f"rows       {c['total']} = {fam}  ({'; '.join(notes)})")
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
        ini, cs = report["initial_set"], report["certified_set"]
        lines.append(f"initial    tilt [{ini['theta_deg'][0]:.4g}, {ini['theta_deg'][1]:.4g}] deg, lateral "
                     f"[{ini['lateral'][0]:.4g}, {ini['lateral'][1]:.4g}], {ini['height']:.4g} above the fixture")
        lines.append(f"certified  {len(cs['states'])} states up to |theta| <= {cs['tilt_max_deg']:.4g} deg"
                     + (f" ({len(cs['dropped_by_funnel'])} cut away by the funnel)" if cs["dropped_by_funnel"] else "")
                     + (f"; face contacts: {', '.join(f['name'] for f in cs['face_contacts'])}"
                        if cs.get("face_contacts") else ""))
        lines.append(funnel_line(report))
    at = p["at_paper_mu"]
    held = ("fails even at mu = 0" if p["largest_mu_satisfied"] is None
            else f"holds up to mu = {p['largest_mu_satisfied']:.4f}")
    if example:
        lines.append(f"paper's A  at mu = {p['mu_M']}: {at['rows_failing']} row(s) fail (worst "
                     f"{at['worst_row']:+.2e}); {held} (limited by {p['limited_by']})")
    if "exact_check" in report and report["exact_check"].get("guarantee") == "insertion":
        e = report["exact_check"]
        wm = max((s["worst_measure_rate"] for s in e["states"] if s["worst_measure_rate"] is not None),
                 default=None)
        lines.append(f"exact      {'passed' if e['passed'] else 'FAILED'}: every contact mode (rigid model) sampled at "
                     f"{e['samples']} points: one motion, no jam, "
                     + ("tilt rate at the tube's boundary" if "tube" in report.get("certified_set", {}) else "dV/dt")
                     + " <= " + ("-" if wm is None else f"{wm:+.2e}") + " |v0|")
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
            if what:
                lines.append(f"diagnosis  conflicting: {what}")
            else:  # every family needs less slack than the threshold: the rows miss by about the margin
                near = sorted(((v, k) for k, v in d.get("slacks", {}).items() if v > 0), reverse=True)[:4]
                lines.append("diagnosis  no family stands out: at mu_M = 0 the rows miss by a total slack of "
                             f"{d.get('total_slack', 0.0):.2g} (" + ", ".join(f"{k} {v:.2g}" for v, k in near)
                             + "), about the margin; finer sub-boxes (--set theta_sub_boxes=N) or admsel bound "
                             "may tell more")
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
    advice = recommendation(report)
    if advice:
        lines.append(f"use        {advice}")
    if out_path:
        lines.append(f"report     {out_path}")
    return "\n".join(lines)


def recommendation(report: dict) -> str:
    """One line: whether to use this report's A for an insertion, and why, from its own figures.

    The whole-insertion guarantee with a condition a device can build (<= 1000) is the A to use;
    an instant guarantee holds only inside its boxes (the part may tilt out and wedge), so the line
    points to ``--guarantee insertion``; an insertion optimum above condition 1000 points to the
    limit. Empty for a report that is not optimal.

    Args:
        report: a solve report.

    Returns:
        The line, or ``""``.
    """
    if report.get("status") != "optimal" or report.get("mu_M") is None:
        return ""
    cond = report.get("condition_number")
    if report.get("guarantee") != "insertion":
        what = "and no jam (--no-jam)" if report.get("no_jam") == "sampled" else "(sliding motions only)"
        return (f"for an insertion, solve with --guarantee insertion: this A is certified instant by instant inside "
                f"its boxes {what}, and the part may tilt out of them and wedge")
    if cond is not None and cond <= 1000 * (1 + 1e-6):
        return (f"this A for an insertion: every insertion from the initial set is certified up to mu = "
                f"{report['mu_M']:.4g}, and its condition ({cond:.4g}) is one a device can build")
    return (f"with care: every insertion is certified up to mu = {report['mu_M']:.4g}, but condition "
            f"{cond:.3g} is beyond what a device builds; the default limit (--max-condition 1000) trades a little "
            "mu_M for it")


def limits_line(device: dict) -> str:
    """What a report's ``device`` limits say, e.g. ``condition <= 1000 (the default of --guarantee insertion)``.

    Args:
        device: the report's ``device`` key.

    Returns:
        The text (empty: no limit).
    """
    parts = []
    if device.get("max_condition") is not None:
        parts.append(f"condition <= {device['max_condition']:g}" + (
            " (the default of --guarantee insertion; --max-condition C to change it, none to lift it)"
            if device.get("max_condition_default") else ""))
    if device.get("max_force") is not None:
        parts.append(f"force <= {device['max_force']:g} per unit speed ({device['force_cones']} cone certificates)")
    return ", ".join(parts)


def verify_insertion_summary(rep: dict, out_path: str) -> str:
    """The terminal table of an insertion check.

    Args:
        rep: the verify report of the insertion guarantee.
        out_path: the path the report was written to (printed last; empty: no path line).

    Returns:
        The text.
    """
    g = rep["grid"]
    lines = [f"admsel verify  {rep['name']}  guarantee insertion (rigid model)  mu_M = {rep['mu_M']:.6g}  "
             f"grid {g['n_theta']}x{g['n_delta']}x{g['n_mu']}  Theta = {rep['certified_set']['tilt_max_deg']:.4g} deg"]
    rate = "rate max" if "tube" in rep.get("certified_set", {}) else "dV/dt max"
    lines.append(f"{'state':<30} {'samples':>8} {'violations':>10} {rate:>11} {'dh/dt max':>11}"
                 "  failures / first violation")
    for st in rep["states"]:
        fails = ", ".join(f"{k} {v}" for k, v in st["failures"].items())
        fv = st["first_violation"]
        where = (f"  at theta={fv['theta_deg']:.4g} delta={_g(fv['delta'])} mu={_g(fv['mu'])} "
                 f"({', '.join(fv['modes'])})") if fv else ""
        wv = "n/a" if st["worst_measure_rate"] is None else f"{st['worst_measure_rate']:+.3e}"
        wh = "n/a" if st["worst_descent_rate"] is None else f"{st['worst_descent_rate']:+.3e}"
        lines.append(f"{st['state']:<30} {st['samples']:>8} {st['violations']:>10} {wv:>11} {wh:>11}  {fails}{where}")
    lines.append(f"result     {'PASSED' if rep['passed'] else 'FAILED'}: {rep['samples']} samples, "
                 f"{sum(st['violations'] for st in rep['states'])} violating (rates per unit |v0|; certified: "
                 f"{_rate_words(rep)}, dh/dt <= -{_funnel(rep)['descent_min']:g})")
    if "largest_mu" in rep:
        v = rep["largest_mu"]["insertion"]
        lines.append(f"largest mu for the insertion guarantee on the grid: {'fails at 0' if v is None else f'{v:.4f}'}")
    if out_path:
        lines.append(f"report     {out_path}")
    return "\n".join(lines)


def _g(x) -> str:
    return "[" + ", ".join(f"{v:.4g}" for v in x) + "]" if isinstance(x, list) else f"{x:.4g}"


MODEL_FROM = {"argument": "as asked", "report": "the report's, what its solve certified",
              "default": "the default for a spec"}


def _model_from(rep: dict) -> str:
    """`` (the report's, ...)``: why a verify report checked its model (empty for a report without ``model_from``)."""
    return f" ({MODEL_FROM[rep['model_from']]})" if rep.get("model_from") in MODEL_FROM else ""


def verify_instant_summary(rep: dict, out_path: str) -> str:
    """The terminal table of an instant check.

    Args:
        rep: the verify report of an instant guarantee.
        out_path: the path the report was written to (printed last; empty: no path line).

    Returns:
        The text.
    """
    lines = [f"admsel verify  {rep['name']}  model {rep['model']}{_model_from(rep)}  mu_M = {rep['mu_M']:.6g}  "
             f"grid {rep['grid']['n_theta']}x{rep['grid']['n_delta']}x{rep['grid']['n_mu']}"]
    lines.append(f"{'state':<22} {'samples':>8} {'violations':>10} {'not judged':>10} {'worst margin':>13}"
                 "  failures / first violation")
    for s in rep["states"]:
        fails = ", ".join(f"{k} {v}" for k, v in s["failures"].items())
        fv = s["first_violation"]
        where = ""
        if fv:
            where = (f"  at theta={fv['theta_deg']:.4g} delta={_g(fv['delta'])} mu={_g(fv['mu'])}"
                     f" ({', '.join(fv['modes'])})")
            if fv.get("features"):
                where += f" features {','.join(fv['features'])}"
        wm = "n/a" if s["worst_margin"] is None else f"{s['worst_margin']:+.3e}"
        lines.append(f"{s['state']:<22} {s['samples']:>8} {s['violations']:>10} {s['no_sliding_solution']:>10} "
                     f"{wm:>13}  {fails}{where}")
    unjudged = sum(s["no_sliding_solution"] for s in rep["states"])
    note = f", {unjudged} not judged (no {'sliding ' if rep['model'] == 'sliding' else ''}solution there)" \
        if unjudged else ""
    lines.append(f"result     {'PASSED' if rep['passed'] else 'FAILED'}: {rep['samples']} samples, "
                 f"{sum(s['violations'] for s in rep['states'])} violating{note}")
    grows = [f"{s['state']} {s['tilt_grows_at_theta_max']}" for s in rep["states"]
             if s.get("tilt_grows_at_theta_max")]
    if grows:
        shown = ", ".join(grows[:4]) + (f", and {len(grows) - 4} more states" if len(grows) > 4 else "")
        lines.append(f"note       the tilt grows at |theta| = theta_M ({shown} samples): motions leave "
                     "the certified box there (not a condition of the paper; see README)")
    if "largest_mu" in rep:
        lm = rep["largest_mu"]
        fmt = {k: ("fails at 0" if v is None else f"{v:.4f}") for k, v in lm.items()}
        lines.append(f"largest mu error-reducing on the grid: sliding {fmt['sliding']}, rigid {fmt['rigid']}")
    if out_path:
        lines.append(f"report     {out_path}")
    return "\n".join(lines)


def simulate_summary(rep: dict, out_path: str) -> str:
    """The terminal summary of a simulate report.

    Args:
        rep: the simulate report.
        out_path: the path the report was written to (printed last; empty: no path line).

    Returns:
        The text.
    """
    fails = ", ".join(f"{k} {v}" for k, v in rep["failures"].items()) or "none"
    ini = rep["initial_set"]
    lines = [f"admsel simulate  {rep['name']}  mu = {rep['mu']:g}"
             f"{' (spread: each feature uniform in [0, mu])' if rep.get('mu_spread') else ''}"
             f"  {rep['trials']} trials (seed {rep.get('seed', 0)})",
             f"initial    tilt [{ini['theta_deg'][0]:.4g}, {ini['theta_deg'][1]:.4g}] deg, lateral "
             f"[{ini['lateral'][0]:.4g}, {ini['lateral'][1]:.4g}], {ini['height']:.4g} above the fixture",
             f"success    {rep['success_rate']:.3f}; failures: {fails}"]
    tol = rep.get("tolerances")
    if tol:
        how = ("uniformly from the tolerance box" if tol["drawn"] == "uniform" else "over the tolerance box's corners")
        lines.insert(2, f"geometry   each trial's own, drawn {how} ({', '.join(e['name'] for e in tol['entries'])}; "
                        f"seed {tol['seed']}); one initial set for every geometry")
    if rep.get("engine") == "mujoco":
        lr = rep["law_residual"]
        lines.append(f"law        |v - v0 - c A' w| / |v0| in contact: median {lr['p50']:.3g}, p90 {lr['p90']:.3g} "
                     f"({lr['samples']} samples; max tilt {rep['max_tilt_deg']:.1f} deg)")
    else:
        pk = rep["peak_force"]
        lines.append(f"force      peak contact force per trial: median {pk['p50']:.4g}, p90 {pk['p90']:.4g}, "
                     f"p99 {pk['p99']:.4g}, max {pk['max']:.4g} (this A at the spec's v0)")
        lines.append(f"tilt       {rep['left_theta_box']} trial(s) tilted beyond theta_M "
                     f"(max {rep['max_tilt_deg']:.1f} deg); {rep['failures_after_leaving_theta_box']} of the failures "
                     f"came after leaving it; error measure grew in {rep['error_grew']} trial(s)")
    if out_path:
        lines.append(f"report     {out_path}")
    return "\n".join(lines)


def verify_summary(rep: dict, out_path: str) -> str:
    """The terminal table of a verify report (instant or insertion).

    Args:
        rep: the verify report.
        out_path: the path the report was written to (printed last; empty: no path line).

    Returns:
        The text.
    """
    text = (verify_insertion_summary if rep.get("guarantee") == "insertion" else verify_instant_summary)(rep, "")
    lines = text.splitlines() + geometry_lines(rep)
    if out_path:
        lines.append(f"report     {out_path}")
    return "\n".join(lines)


def geometry_lines(rep: dict) -> list[str]:
    """A verify over a tolerance box: one line per geometry, then the worst (none without ``geometries``).

    Args:
        rep: the verify report.

    Returns:
        The lines.
    """
    if "geometries" not in rep:
        return []
    out = []
    for g in rep["geometries"]:
        wm = "n/a" if g["worst_margin"] is None else f"{g['worst_margin']:+.3e}"
        out.append(f"geometry   g{g['index']} {'passed' if g['passed'] else 'FAILED'}: {g['violations']} violating, "
                   f"worst margin {wm}  ({g['geometry']})")
    w = rep["geometries"][rep["worst_geometry"]]
    out.append(f"worst      g{w['index']} of {len(rep['geometries'])} geometries of the tolerance box: {w['geometry']}")
    return out


def bound_summary(rep: dict, out_path: str) -> str:
    """The terminal summary of a bound report.

    Args:
        rep: the bound report.
        out_path: the path the report was written to (printed last; empty: no path line).

    Returns:
        The text.
    """
    mb = "none" if rep["mu_bound"] is None else f"{rep['mu_bound']:.6f}"
    ms = "none" if rep["mu_bound_sliding"] is None else f"{rep['mu_bound_sliding']:.6f}"
    lines = [f"admsel bound  {rep['name']}  policy {rep['policy']}  grid {rep['grid']} per variable "
             f"({rep['rows']} rows, {rep['no_jam_samples']} no-jam samples)",
             f"mu_bound   {mb} ({rep['status']}); sliding policy {ms}",
             f"note       {rep['note']}"]
    if out_path:
        lines.append(f"report     {out_path}")
    return "\n".join(lines)


def enumerate_summary(en, out_path: str) -> str:
    """The terminal summary of an enumeration.

    Args:
        en (Enumeration): the enumeration (:class:`admsel.enumerate.Enumeration`).
        out_path: the states file written (empty: no path line).

    Returns:
        The text.
    """
    types = sorted({s.type() for s in en.states})
    lines = [f"admsel enumerate  {en.spec_name}  ({en.spec_file})",
             f"states     {len(en.states)}: " + ", ".join(f"{sum(s.type() == t for s in en.states)} {t}"
                                                     for t in types),
             f"verify     {en.info['verify_samples']} reachable samples, {en.outside} outside every box"]
    if en.to_edit:
        lines.append(f"to edit    {len(en.to_edit)} state(s) without a fixed friction sign under v0: "
                     + ", ".join(en.to_edit))
    lines.append(f"time       {en.time_s:.2f} s")
    if out_path:
        lines.append(f"states     {out_path}")
    return "\n".join(lines)


def show_summary(name: str, sc, out_path: str) -> str:
    """The terminal summary of ``admsel show``.

    Args:
        name: the problem's name.
        sc (Scene): the scene drawn (:class:`admsel.show.Scene`).
        out_path: the picture written.

    Returns:
        The text.
    """
    n = sum(len(r) for r in sc.rows)
    lines = [f"admsel show  {name}  {len(sc.rows)} contact states, {n} boundary configurations"]
    lines += [f"note       {note}" for note in sc.notes]
    lines.append(f"picture    {out_path}")
    return "\n".join(lines)


_CHAIN_HEAD = f"{'status':<11} {'mu_M':>9} {'condition':>10} {'force':>10} {'exact':>7} {'warm':>5} {'time':>7}"


def _chain_cells(p: dict) -> str:
    """A point of a warm-started chain (a front, an insertion sweep) as the cells under :data:`_CHAIN_HEAD`."""
    def num(v, fmt):
        return "-" if v is None else format(v, fmt)

    ex = "-" if p["exact_check_passed"] is None else ("passed" if p["exact_check_passed"] else "FAILED")
    return (f"{p['status']:<11} {num(p['mu_M'], '.6f'):>9} {num(p['condition_number'], '.4g'):>10} "
            f"{num(p['force_scale'], '.4g'):>10} {ex:>7} {'yes' if p['warm_start'] else 'no':>5} {p['time_s']:>6.1f}s")


CLIFF_RATIO = 0.25
"""A sweep point whose mu_M is below this fraction of a neighbour's (in theta_M; not one at the cap mu_max) is a
cliff."""


def cliff_lines(rep: dict) -> list[str]:
    """One line per cliff of an instant sweep: a point whose mu_M falls below :data:`CLIFF_RATIO` of a neighbour's.

    Such a fall is usually the sufficient conditions' (a box too wide for Propositions 1-3), not the
    problem's: sub-boxes may recover it, and ``admsel bound`` says what any A could reach.

    Args:
        rep: the sweep report.

    Returns:
        The lines (none without a cliff).
    """
    thetas = rep["axes"]["theta_M_deg"]
    out = []
    for r in range(len(rep["axes"]["delta_M"])):
        row = rep["points"][r * len(thetas):(r + 1) * len(thetas)]
        mus = [p["mu_M"] if p["status"] == "optimal" and "mu_M = mu_max" not in p["active_bounds"] else None
               for p in row]
        for i, pt in enumerate(row):
            best = max((mus[j] for j in (i - 1, i + 1) if 0 <= j < len(row) and mus[j] is not None), default=None)
            if "mu_M = mu_max" in pt["active_bounds"]:
                continue
            mine = mus[i] if mus[i] is not None else 0.0
            if best is not None and best > 0 and mine < CLIFF_RATIO * best:
                at = f"theta_M = {pt['theta_M_deg']:g} deg" + (
                    "" if pt["delta_M"] is None else f", delta_M = {pt['delta_M']:g}")
                out.append(f"cliff      at {at} mu_M falls to {mine:.4g} ({pt['status']}) from {best:.4g} beside it: "
                           "the sufficient conditions may be loose there; sub-boxes may recover it (admsel solve "
                           "--set theta_sub_boxes=4 --set delta_sub_boxes=4), and admsel bound estimates what any "
                           "A can reach")
    return out


def sweep_summary(rep: dict, out_path: str) -> str:
    """The terminal summary of a sweep report.

    Args:
        rep: the sweep report.
        out_path: where it was written (its CSV beside it).

    Returns:
        The text.
    """
    head = f"sweep      {len(rep['points'])} points" + (
        f" -> {out_path} and {Path(out_path).with_suffix('.csv')}" if out_path else "")
    if rep.get("axis") == "tolerance_scale":
        model = ("insertion guarantee" if rep.get("guarantee") == "insertion" else "instant guarantee (no-jam, "
                 "rigid model)" if rep.get("no_jam") else "instant guarantee (sliding model)")
        lines = [f"admsel {__version__}  {rep['name']}  sweep of the {model} over the scale of the tolerance box "
                 f"{rep['tolerance']}", f"{'scale':>6} {_CHAIN_HEAD}  box"]
        lines += [f"{pt['scale']:>6.3g} {_chain_cells(pt)}  {_box_words(pt['box'])}" for pt in rep["points"]]
        lines += [f"refused    {pt['error']}" for pt in rep["points"] if pt.get("error")]
        return "\n".join(lines + [head])
    if rep.get("axis") != "initial_tilt_deg":
        return "\n".join(cliff_lines(rep) + [head])
    lines = [f"admsel {__version__}  {rep['name']}  sweep of the insertion guarantee over the initial tilt",
             f"{'tilt':>6} {'Theta':>6} {_CHAIN_HEAD}"]
    lines += [f"{pt['initial_tilt_deg']:>6.3g} {pt['tilt_max_deg']:>6.3g} {_chain_cells(pt)}" for pt in rep["points"]]
    return "\n".join(lines + [head])


def _box_words(box: dict) -> str:
    """A tolerance sweep point's box in words: ``right_wall dx [-0.02, 0.02]`` per non-zero range."""
    words = [f"{name} {ax} [{r[ax][0]:g}, {r[ax][1]:g}]" for name, r in box.items() for ax in ("dx", "dy", "offset")
             if r.get(ax, [0.0, 0.0]) != [0.0, 0.0]]
    return ", ".join(words) or "nominal"


def _funnel(report: dict) -> dict:
    """The report's funnel: ``certified_set.tube`` for the tube, ``measure`` for the V-measure."""
    return report["certified_set"]["tube"] if "tube" in report.get("certified_set", {}) else report["measure"]


def _rate_words(report: dict) -> str:
    return ("the tilt stays in the tube at its boundary" if "tube" in report.get("certified_set", {})
            else "dV/dt < 0")


def funnel_line(report: dict) -> str:
    """One summary line: what bounds the tilt (the tube's knots, or the measure's k) and the time bound.

    Args:
        report: an insertion solve report (``certified_set`` with ``tube``, or ``measure``).

    Returns:
        The line.
    """
    f = _funnel(report)
    tail = f"descent >= {f['descent_min']:.3g} |v0|, inserted within {f['time_bound']:.4g} time units"
    if "tube" in report["certified_set"]:
        knots = ", ".join(f"{k['theta_deg']:.3g} deg at h = {k['h']:.4g}" for k in f["knots"])
        return f"tube       |theta| <= Theta(h) through {knots}; {tail}"
    return f"measure    V = |theta| + k h decreases, k = {f['k_rad_per_length']:.4g} rad per length; {tail}"


def front_summary(rep: dict, out_path: str) -> str:
    """The terminal summary of a front report: one line per condition limit, the paper's A, the files.

    Args:
        rep: the front report.
        out_path: where it was written (its CSV beside it; empty: no path line).

    Returns:
        The text.
    """
    lines = [f"admsel {__version__}  {rep['name']}  front of the {rep['guarantee']} guarantee ({rep['order']}"
             + (f", force <= {rep['max_force']:g}" if rep.get("max_force") is not None else "") + ")",
             f"{'limit':>10} {_CHAIN_HEAD}"]
    lines += [f"{p['max_condition']:>10.4g} {_chain_cells(p)}" for p in rep["points"]]
    pa = rep.get("paper")
    if pa:
        lines.append(f"paper's A  condition {pa['condition_number']:.4g}, satisfies these rows up to mu = "
                     + ("none" if pa["mu"] is None else f"{pa['mu']:.4f}")
                     + ("" if pa["force_scale"] is None else f", force {pa['force_scale']:.4g}"))
    lines.append(f"time       {rep['timing']['total_s']:.1f} s")
    if out_path:
        lines.append(f"report     {out_path} and {Path(out_path).with_suffix('.csv')}")
    return "\n".join(lines)
