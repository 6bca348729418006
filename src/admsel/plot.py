"""Pictures (optional: ``pip install 'admsel[plot]'``, which brings matplotlib).

What is drawn where is decided elsewhere (e.g. :func:`admsel.show.scene`); this module only renders.
"""

from __future__ import annotations

import io
import tempfile
from pathlib import Path

import numpy as np

from admsel.errors import MissingExtra
from admsel.geometry import rot
from admsel.files import write_atomic
from admsel.show import Panel, Scene
from admsel.spec import Spec

# how each role of admsel.show is drawn
_LINE_STYLE = {
    "fixture": {"color": "black", "lw": 1.6},
    "contact_feature": {"color": "tab:red", "lw": 2.6},
    "part": {"color": "tab:blue", "lw": 1.1},
    "mated": {"color": "0.6", "lw": 0.6, "ls": "--"},
    "initial": {"color": "tab:purple", "lw": 0.8, "ls": ":"},
}
_MARKER_STYLE = {
    "fixture_vertex": {"color": "black", "marker": "o", "s": 10},
    "feature_point": {"color": "tab:green", "marker": "s", "s": 16},
    "contact_vertex": {"color": "tab:red", "marker": "o", "s": 22},
    "contact": {"color": "tab:orange", "marker": "x", "s": 22},
    "centre": {"color": "tab:purple", "marker": "P", "s": 40},
}
PAD = 0.06  # margin around a panel's geometry, as a fraction of its larger side
OVERVIEW_PAD = 0.2  # the overview's labels need room


class PlotUnavailable(MissingExtra):
    """matplotlib is not installed."""


def pyplot():
    """matplotlib's pyplot on the Agg backend.

    Raises:
        PlotUnavailable: matplotlib is not installed.
    """
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise PlotUnavailable("matplotlib is not installed (pip install 'admsel[plot]')") from None
    return plt


def _fixture_lines(ax, spec: Spec, **style) -> tuple[list[float], list[float]]:
    """Draw the fixture's edges; returns their x and y coordinates."""
    xs, ys = [], []
    for a, b in spec.fixture_edges.values():
        p, q = np.array(spec.fixture_vertices[a]), np.array(spec.fixture_vertices[b])
        ax.plot([p[0], q[0]], [p[1], q[1]], color="black", lw=2, **style)
        xs += [p[0], q[0]]
        ys += [p[1], q[1]]
    return xs, ys


def _outline(body: np.ndarray, pose) -> np.ndarray:
    """The part's closed outline at ``pose`` (x, y, theta), world."""
    w = np.asarray(pose[:2]) + rot(pose[2], body)
    return np.vstack([w, w[:1]])


def plot_simulation(spec: Spec, rep: dict, path: str | Path, history=None) -> tuple[float, float, float, float]:
    """Fixture, a few trajectories of the part's origin and the worst failure's outlines; against time,
    the recorded trials' height and tilt, and their contact force.

    ``history`` (:class:`admsel.history.History`): the time series of the trials drawn (those of
    ``rep["trajectories"]``); without it the time panels say so. Returns the data bounding box
    ``(xmin, xmax, ymin, ymax)`` of the fixture panel.
    """
    plt = pyplot()
    fig, (ax, axp, axf) = plt.subplots(3, 1, figsize=(6, 11), gridspec_kw={"height_ratios": [3.2, 1.2, 1]})
    xs, ys = _fixture_lines(ax, spec)
    body = np.array([spec.part_vertices[k] for k in spec.part_order])
    shown = range(len(rep["trajectories"]))
    for i in shown:
        t = np.array(rep["trajectories"][i])
        ax.plot(t[:, 0], t[:, 1], lw=1, color=f"C{i % 10}", label=f"trial {i}: {rep['outcomes'][i]}")
        xs += list(t[:, 0])
        ys += list(t[:, 1])
    w = rep.get("worst")
    if w and "trajectory" in w:
        t = np.array(w["trajectory"])
        for pose in t[:: max(1, len(t) // 12)].tolist() + [t[-1].tolist()]:
            closed = _outline(body, pose)
            ax.plot(closed[:, 0], closed[:, 1], color="tab:red", lw=0.7, alpha=0.6)
            xs += list(closed[:, 0])
            ys += list(closed[:, 1])
        ax.plot([], [], color="tab:red", label=f"worst: trial {w['trial']} ({w['outcome']})")
    ax.set_aspect("equal")
    ax.legend(loc="upper right", fontsize=7)
    ax.set_title(f"{spec.name}: mu = {rep['mu']:g}, success {rep['success_rate']:.3f} of {rep['trials']}")
    unit = "s" if rep.get("engine") == "mujoco" else "time of v = v0 + A w"
    axt = axp.twinx()
    kept = set(history.trials().tolist()) if history is not None else set()
    for i in shown:
        if i in kept:
            tt, pose, _, force = history.of(i)
            axp.plot(tt, pose[:, 1], lw=1, color=f"C{i % 10}", label=f"trial {i}: y")
            axt.plot(tt, np.degrees(pose[:, 2]), lw=0.8, ls="--", color=f"C{i % 10}")
            axf.plot(tt, force, lw=1, color=f"C{i % 10}", label=f"trial {i}")
    if not kept & set(shown):
        for a in (axp, axf):
            a.text(0.5, 0.5, "no trial histories recorded", ha="center", va="center", transform=a.transAxes,
                   fontsize=8)
    axp.set_title("origin height y (solid) and tilt theta (dashed) against time", fontsize=8)
    axp.set_ylabel("y", fontsize=8)
    axt.set_ylabel("theta (deg)", fontsize=8)
    pk = rep.get("peak_force")
    axf.set_title("contact force |f| against time" + (
        f" (peak over trials: median {pk['p50']:.3g}, p99 {pk['p99']:.3g}, max {pk['max']:.3g})" if pk else ""),
        fontsize=8)
    axf.set_ylabel("|f|", fontsize=8)
    for a in (axp, axt, axf):
        a.tick_params(labelsize=7)
    for a in (axp, axf):
        a.set_xlabel(f"t ({unit})", fontsize=8)
    fig.tight_layout()
    save_figure(fig, path, dpi=110)
    return float(min(xs)), float(max(xs)), float(min(ys)), float(max(ys))


def animate_simulation(spec: Spec, rep: dict, history, path: str | Path, trials: tuple[int, int],
                       frames: int = 60, dpi: int = 80) -> int:
    """A GIF of two trials side by side (the worst and a typical one), the part and the fixture to scale.

    ``history`` (:class:`admsel.history.History`) must hold both ``trials``. At most ``frames``
    frames, evenly spaced in time up to the later trial's end (each trial shown at its last recorded
    step at or before the frame's time), the time in the title; matplotlib's PillowWriter, written
    atomically. Returns the number of frames.
    """
    plt = pyplot()
    from matplotlib.animation import PillowWriter

    body = np.array([spec.part_vertices[k] for k in spec.part_order])
    series = [history.of(k) for k in trials]
    end = max(float(s[0][-1]) for s in series)
    times = np.linspace(0.0, end, max(2, int(frames)))
    unit = "s" if history.engine == "mujoco" else "time units"
    fig, axes = plt.subplots(1, len(trials), figsize=(3.2 * len(trials), 3.6))
    arts = []
    for ax, k, (tt, pose, _, _), role in zip(axes, trials, series, ("worst", "typical")):
        xs, ys = _fixture_lines(ax, spec)
        outlines = np.concatenate([_outline(body, p) for p in pose[:: max(1, len(pose) // 50)]] + [
            _outline(body, pose[-1])])
        x = np.concatenate([xs, outlines[:, 0]])
        y = np.concatenate([ys, outlines[:, 1]])
        lim = _limits((x.min(), x.max(), y.min(), y.max()))
        ax.set_xlim(lim[0], lim[1])
        ax.set_ylim(lim[2], lim[3])
        ax.set_aspect("equal")
        ax.tick_params(labelsize=7)
        ax.set_title(f"{role}: trial {k} ({history.outcomes[k]})", fontsize=9)
        part, = ax.plot([], [], color="tab:blue", lw=1.4)
        trace, = ax.plot([], [], color="tab:orange", lw=0.8)
        arts.append((tt, pose, part, trace))
    title = fig.suptitle("", fontsize=9)

    def draw(j):
        for tt, pose, part, trace in arts:
            i = max(0, int(np.searchsorted(tt, times[j], side="right")) - 1)
            closed = _outline(body, pose[i])
            part.set_data(closed[:, 0], closed[:, 1])
            trace.set_data(pose[:i + 1, 0], pose[:i + 1, 1])
        title.set_text(f"{spec.name}: mu = {rep['mu']:g}, {history.engine}; t = {times[j]:.3f} {unit}")

    fig.tight_layout()
    writer = PillowWriter(fps=10)
    with tempfile.TemporaryDirectory() as tmp:
        gif = Path(tmp) / "animation.gif"
        try:
            with writer.saving(fig, gif, dpi):  # one draw per frame (FuncAnimation draws each twice more)
                for j in range(len(times)):
                    draw(j)
                    writer.grab_frame()
        finally:
            plt.close(fig)
        write_atomic(path, gif.read_bytes())
    return len(times)


def save_figure(fig, path: str | Path, dpi: int) -> None:
    """Render a figure to PNG in memory, write it atomically, close the figure."""
    buf = io.BytesIO()
    try:
        fig.savefig(buf, format="png", dpi=dpi)
    finally:
        pyplot().close(fig)
    write_atomic(path, buf.getvalue())


def _limits(box: tuple[float, float, float, float], pad: float = PAD) -> tuple[float, float, float, float]:
    xmin, xmax, ymin, ymax = box
    pad = pad * max(xmax - xmin, ymax - ymin, 1e-9)
    return xmin - pad, xmax + pad, ymin - pad, ymax + pad


def _offset(direction: np.ndarray, points: float = 7.0) -> tuple[float, float]:
    n = float(np.linalg.norm(direction))
    return (0.0, points) if n == 0 else (points * direction[0] / n, points * direction[1] / n)


def _draw_panel(ax, panel: Panel, limits, fontsize: float, names: bool) -> None:
    """Draw one panel; with ``names``, label edges and vertices away from the part (vertex labels
    outside it, feature points inside, edge names on the fixture's solid side)."""
    for pl in panel.polylines:
        pts = np.vstack([pl.points, pl.points[:1]]) if pl.closed else pl.points
        if pl.role == "v0":
            ax.annotate("", xy=pts[1], xytext=pts[0], arrowprops={"arrowstyle": "->", "color": "tab:purple"})
            ax.text(*pts[1], " v0", color="tab:purple", fontsize=fontsize, va="center")
            continue
        ax.plot(pts[:, 0], pts[:, 1], **_LINE_STYLE[pl.role])
        if names and pl.label and pl.role in ("fixture", "contact_feature"):
            e = pl.points[1] - pl.points[0]
            solid = np.array([e[1], -e[0]])  # right of the edge: the fixture side
            dx, dy = _offset(solid, 5.0)
            ax.annotate(pl.label, pl.points.mean(axis=0), xytext=(dx, dy), textcoords="offset points",
                        fontsize=fontsize, color="0.3", ha="left" if dx >= 0 else "right", va="center",
                        rotation=0)
    for m in panel.markers:
        ax.scatter(*m.xy, zorder=3, **_MARKER_STYLE[m.role])
        if names and m.label:
            dx, dy = _offset(np.array(m.label_dir))
            ax.annotate(m.label, m.xy, xytext=(dx, dy), textcoords="offset points", fontsize=fontsize,
                        color=_MARKER_STYLE[m.role]["color"], ha="left" if dx >= 0 else "right",
                        va="bottom" if dy >= 0 else "top")
    ax.set_xlim(limits[0], limits[1])
    ax.set_ylim(limits[2], limits[3])
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(panel.title, fontsize=fontsize)


def _legend(ax, notes: tuple[str, ...], ax_panel: Panel) -> None:
    from matplotlib.lines import Line2D

    handles = [Line2D([], [], **_LINE_STYLE["fixture"], label="fixture edge"),
               Line2D([], [], **_LINE_STYLE["contact_feature"], label="fixture edge in contact"),
               Line2D([], [], **_LINE_STYLE["part"], label="part at the configuration"),
               Line2D([], [], **_LINE_STYLE["mated"], label="part at its mated pose")]
    if any(pl.role == "initial" for pl in ax_panel.polylines):
        handles.append(Line2D([], [], **_LINE_STYLE["initial"], label="part at a corner of the initial set"))
    roles = [("contact_vertex", "fixture vertex in contact"), ("contact", "contact point"),
             ("feature_point", "feature point (mated)"), ("fixture_vertex", "fixture vertex")]
    if any(m.role == "centre" for m in ax_panel.markers):
        roles.append(("centre", "compliance centre (mated pose)"))
    for role, text in roles:
        st = _MARKER_STYLE[role]
        handles.append(Line2D([], [], color=st["color"], marker=st["marker"], ls="", label=text))
    ax.legend(handles=handles, loc="upper left", fontsize=7, frameon=False)
    if notes:
        ax.text(0.0, 0.45, "\n".join(_wrap(n, 60) for n in notes), fontsize=6, va="top", transform=ax.transAxes)
    ax.axis("off")


def _wrap(text: str, width: int) -> str:
    import textwrap

    return "\n".join(textwrap.wrap(text, width))


def render_scene(sc: Scene, path: str | Path, dpi: int = 100) -> list[tuple[float, float, float, float]]:
    """Draw a :class:`admsel.show.Scene`: the overview on the left, one row of boundary configurations per state.

    Each state's panels share the limits of that state's geometry. Returns the drawn limits
    ``(xmin, xmax, ymin, ymax)`` of every panel, in the order of ``sc.panels()``.
    """
    plt = pyplot()
    n_rows = max(len(sc.rows), 2)
    n_cols = max((len(r) for r in sc.rows), default=1)
    top = max(1, min(n_rows - 1, round(0.55 * n_rows)))  # rows the overview spans; the legend below
    height = 2.3 * n_rows + 0.5
    fig = plt.figure(figsize=(4.2 + 1.25 * n_cols, height))
    gs = fig.add_gridspec(n_rows, n_cols + 2, width_ratios=[3.0, 0.3] + [1.0] * n_cols, left=0.03, right=0.99,
                          top=1 - 0.45 / height, bottom=0.01, wspace=0.12, hspace=0.3)
    limits = [_limits(sc.overview.bbox(), OVERVIEW_PAD)]
    _draw_panel(fig.add_subplot(gs[:top, 0]), sc.overview, limits[0], 7, names=True)
    _legend(fig.add_subplot(gs[top:, 0]), sc.notes, sc.overview)
    for i, row in enumerate(sc.rows):
        boxes = np.array([p.bbox() for p in row])
        lim = _limits((boxes[:, 0].min(), boxes[:, 1].max(), boxes[:, 2].min(), boxes[:, 3].max()))
        for j, panel in enumerate(row):
            ax = fig.add_subplot(gs[i, j + 2])
            _draw_panel(ax, panel, lim, 5.5, names=False)
            if j == 0:
                ax.set_ylabel(f"{panel.state}\n({panel.state_type})", fontsize=7)
            limits.append(lim)
    fig.text(0.03, 1 - 0.12 / height, f"admsel show {sc.name}\n{sc.heading}", fontsize=8, ha="left", va="top")
    save_figure(fig, path, dpi)
    return limits
def plot_sweep(result: dict, path: str | Path) -> dict:
    """A sweep's mu_M: against theta_M, one line per delta_M; a heat map over a 2-D grid; against the axis of an
    insertion sweep (the initial tilt) or a tolerance sweep (the scale of the box).

    Points without an answer (infeasible, error) are left out of a line (marked x on the axis) and
    grey in a heat map; points where mu_M reached its bound mu_max are drawn hollow (the
    conditions do not bound mu_M there). Returns what was drawn: ``kind`` ("lines" or "heatmap")
    and the plotted mu_M values (NaN for no answer) in grid order.
    """
    plt = pyplot()
    insertion = result.get("axis") == "initial_tilt_deg"  # an insertion sweep: mu_M against the initial tilt
    tolerance = result.get("axis") == "tolerance_scale"  # a tolerance sweep: mu_M against the box's scale
    thetas = result["axes"][result["axis"] if insertion or tolerance else "theta_M_deg"]
    deltas = [None] if insertion or tolerance else result["axes"]["delta_M"]
    pts = result["points"]
    mu = np.array([np.nan if p["mu_M"] is None or p["status"] not in ("optimal", "inaccurate", "limit")
                   else p["mu_M"] for p in pts]).reshape(len(deltas), len(thetas))
    at_bound = np.array(["mu_M = mu_max" in p.get("active_bounds", []) for p in pts]).reshape(mu.shape)
    name = Path(result["spec_file"]).stem
    fig, ax = plt.subplots(figsize=(7, 4.5))
    if len(thetas) > 1 and len(deltas) > 1:
        kind = "heatmap"
        def edges(v):
            v = np.asarray(v, float)
            mid = (v[1:] + v[:-1]) / 2
            return np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])
        cmap = plt.get_cmap("viridis").with_extremes(bad="lightgrey")
        im = ax.pcolormesh(edges(thetas), edges(deltas), np.ma.masked_invalid(mu), cmap=cmap, shading="flat")
        fig.colorbar(im, ax=ax, label="mu_M (grey: infeasible)")
        r, c = np.nonzero(at_bound)
        if r.size:
            ax.plot(np.asarray(thetas)[c], np.asarray(deltas)[r], "w^", ms=4, label="mu_M at mu_max (unbounded)")
            ax.legend(loc="upper right", fontsize=7)
        ax.set_xlabel("theta_M (deg)")
        ax.set_ylabel("delta_M (lateral bound)")
    else:
        kind = "lines"
        one_theta = len(thetas) == 1 and len(deltas) > 1
        xs = np.asarray(deltas if one_theta else thetas, float)
        series = [mu[:, 0]] if one_theta else list(mu)
        bounds = [at_bound[:, 0]] if one_theta else list(at_bound)
        if insertion:
            dev = result.get("device") or {}
            c = dev.get("max_condition")
            labels = ["whole insertion, condition <= " + ("1000 (default)" if c is None else f"{c:g}")]
        elif tolerance:
            labels = ["instant guarantee, " + ("no-jam (rigid model)" if result.get("no_jam") else "sliding model")]
        else:
            labels = [f"theta_M = {thetas[0]:g} deg"] if one_theta else [
                "delta_M: the spec's own boxes" if d is None else f"delta_M = {d:g}" for d in deltas]
        for y, b, lab in zip(series, bounds, labels):
            line, = ax.plot(xs, y, "-", label=lab)
            ok = ~np.isnan(y)
            ax.plot(xs[ok & ~b], y[ok & ~b], "o", color=line.get_color())
            ax.plot(xs[ok & b], y[ok & b], "o", mfc="none", color=line.get_color())
            refused = np.array([p["status"] == "refused" for p in pts]) if tolerance else np.zeros(len(y), bool)
            ax.plot(xs[~ok & ~refused], np.zeros((~ok & ~refused).sum()), "x", color=line.get_color())
            ax.plot(xs[refused], np.zeros(refused.sum()), "s", mfc="none", color=line.get_color())
        ax.plot([], [], "o", mfc="none", color="grey", label="mu_M at mu_max (unbounded)")
        ax.plot([], [], "x", color="grey", label="infeasible")
        if tolerance and any(p["status"] == "refused" for p in pts):
            ax.plot([], [], "s", mfc="none", color="grey", label="refused: the spec at that scale (see the report)")
        ax.set_xlabel("largest initial tilt (deg)" if insertion else
                      f"scale of the tolerance box {result['tolerance']} (0: nominal drawing, 1: as written)"
                      if tolerance else
                      "delta_M (lateral bound)" if one_theta else "theta_M (deg)")
        ax.set_ylabel("mu_M")
        ax.set_ylim(bottom=0)
        ax.legend(fontsize=7)
    ax.set_title(f"{name}: largest certified friction mu_M")
    fig.tight_layout()
    save_figure(fig, path, dpi=110)
    plt.close(fig)
    return {"kind": kind, "mu_M": [float(v) for v in mu.ravel()]}


def plot_front(front: dict, path: str | Path) -> dict:
    """A front: mu_M against the condition number of A (log), the force scale on a second axis.

    Each point is drawn at its limit ``max_condition`` (the answer's condition number is at or below
    it); points without an answer are marked x on the axis. The paper's A is marked where the front
    has it (the spec is Section VI's peg). Returns what was drawn: the limits, mu_M and force values
    (NaN for no answer).
    """
    plt = pyplot()
    pts = front["points"]
    xs = np.array([p["max_condition"] for p in pts], float)
    mu = np.array([np.nan if p["mu_M"] is None else p["mu_M"] for p in pts], float)
    fs = np.array([np.nan if p["force_scale"] is None else p["force_scale"] for p in pts], float)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(xs, mu, "o-", color="C0", label="certified mu_M")
    if np.isnan(mu).any():
        ax.plot(xs[np.isnan(mu)], np.zeros(int(np.isnan(mu).sum())), "x", color="C0", label="no answer")
    ax2 = ax.twinx()
    ax2.plot(xs, fs, "s--", color="C3", ms=4, label="force_scale (largest force per unit speed)")
    paper = front.get("paper")
    if paper and paper.get("mu") is not None:
        ax.plot([paper["condition_number"]], [paper["mu"]], "*", color="k", ms=12, label="the paper's A: mu")
        ax2.plot([paper["condition_number"]], [paper["force_scale"]], "*", mfc="none", color="C3", ms=12,
                 label="the paper's A: force")
    elif paper:
        ax.plot([paper["condition_number"]], [0.0], "*", mfc="none", color="k", ms=12,
                label="the paper's A (fails these rows at mu = 0)")
    ax.set_xscale("log")
    ax2.set_yscale("log")
    ax.set_xlabel("condition limit of A_normalized (--max-condition)")
    ax.set_ylabel("mu_M")
    ax2.set_ylabel("force_scale of A_normalized")
    ax.set_ylim(bottom=0)
    lines = ax.get_legend_handles_labels()
    lines2 = ax2.get_legend_handles_labels()
    ax.legend(lines[0] + lines2[0], lines[1] + lines2[1], fontsize=7, loc="lower right")
    ax.set_title(f"{front['name']}: mu_M against the condition of A ({front['guarantee']} guarantee)")
    fig.tight_layout()
    save_figure(fig, path, dpi=110)
    plt.close(fig)
    return {"max_condition": xs.tolist(), "mu_M": mu.tolist(), "force_scale": fs.tolist()}
