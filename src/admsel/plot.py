"""Pictures (optional: ``pip install 'admsel[plot]'``, which brings matplotlib)."""

from __future__ import annotations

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
