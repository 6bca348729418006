"""Pictures (optional: ``pip install 'admsel[plot]'``, which brings matplotlib)."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from admsel.geometry import rot
from admsel.spec import Spec


class PlotUnavailable(RuntimeError):
    """matplotlib is not installed."""


def _pyplot():
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise PlotUnavailable("matplotlib is not installed (pip install 'admsel[plot]')") from None
    return plt


def _save_atomic(fig, path: str | Path) -> None:
    """Save a PNG through a temporary file in the same folder and a rename: never half a file."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        fig.savefig(tmp, dpi=110, format="png")
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def plot_simulation(spec: Spec, rep: dict, path: str | Path) -> tuple[float, float, float, float]:
    """Fixture, a few trajectories of the part's origin, and the worst failure's part outlines.

    Returns the data bounding box ``(xmin, xmax, ymin, ymax)`` of what was drawn.
    """
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6, 7))
    xs, ys = [], []
    for a, b in spec.fixture_edges.values():
        p, q = np.array(spec.fixture_vertices[a]), np.array(spec.fixture_vertices[b])
        ax.plot([p[0], q[0]], [p[1], q[1]], color="black", lw=2)
        xs += [p[0], q[0]]
        ys += [p[1], q[1]]
    body = np.array([spec.part_vertices[k] for k in spec.part_order])
    for i, tr in enumerate(rep["trajectories"]):
        t = np.array(tr)
        ax.plot(t[:, 0], t[:, 1], lw=1, label=f"trial {i}: {rep['outcomes'][i]}")
        xs += list(t[:, 0])
        ys += list(t[:, 1])
    w = rep.get("worst")
    if w:
        t = np.array(w["trajectory"])
        for pose in t[:: max(1, len(t) // 12)].tolist() + [t[-1].tolist()]:
            outline = pose[:2] + rot(pose[2], body)
            closed = np.vstack([outline, outline[:1]])
            ax.plot(closed[:, 0], closed[:, 1], color="tab:red", lw=0.7, alpha=0.6)
            xs += list(closed[:, 0])
            ys += list(closed[:, 1])
        ax.plot([], [], color="tab:red", label=f"worst: trial {w['trial']} ({w['outcome']})")
    ax.set_aspect("equal")
    ax.legend(loc="upper right", fontsize=7)
    ax.set_title(f"{spec.name}: mu = {rep['mu']:g}, success {rep['success_rate']:.3f} of {rep['trials']}")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return float(min(xs)), float(max(xs)), float(min(ys)), float(max(ys))


def plot_sweep(result: dict, path: str | Path) -> dict:
    """A sweep's mu_M: against theta_M, one line per delta_M; a heat map over a 2-D grid.

    Points without an answer (infeasible, error) are left out of a line (marked x on the axis) and
    grey in a heat map; points where mu_M reached its bound mu_max are drawn hollow (the
    conditions do not bound mu_M there). Returns what was drawn: ``kind`` ("lines" or "heatmap")
    and the plotted mu_M values (NaN for no answer) in grid order.
    """
    plt = _pyplot()
    thetas = result["axes"]["theta_M_deg"]
    deltas = result["axes"]["delta_M"]
    pts = result["points"]
    mu = np.array([np.nan if p["mu_M"] is None or p["status"] not in ("optimal", "inaccurate", "limit")
                   else p["mu_M"] for p in pts]).reshape(len(deltas), len(thetas))
    at_bound = np.array(["mu_M = mu_max" in p["active_bounds"] for p in pts]).reshape(mu.shape)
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
        labels = [f"theta_M = {thetas[0]:g} deg"] if one_theta else [
            "delta_M: whole chamfer face (R3)" if d is None else f"delta_M = {d:g}" for d in deltas]
        for y, b, lab in zip(series, bounds, labels):
            line, = ax.plot(xs, y, "-", label=lab)
            ok = ~np.isnan(y)
            ax.plot(xs[ok & ~b], y[ok & ~b], "o", color=line.get_color())
            ax.plot(xs[ok & b], y[ok & b], "o", mfc="none", color=line.get_color())
            ax.plot(xs[~ok], np.zeros((~ok).sum()), "x", color=line.get_color())
        ax.plot([], [], "o", mfc="none", color="grey", label="mu_M at mu_max (unbounded)")
        ax.plot([], [], "x", color="grey", label="infeasible")
        ax.set_xlabel("delta_M (lateral bound)" if one_theta else "theta_M (deg)")
        ax.set_ylabel("mu_M")
        ax.set_ylim(bottom=0)
        ax.legend(fontsize=7)
    ax.set_title(f"{name}: largest certified friction mu_M")
    fig.tight_layout()
    _save_atomic(fig, path)
    plt.close(fig)
    return {"kind": kind, "mu_M": [float(v) for v in mu.ravel()]}
