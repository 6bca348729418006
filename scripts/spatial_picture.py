"""docs/spatial-worst.png: three views of the worst trial of the 3-D MuJoCo table (scripts/spatial_table.py).

    .venv/bin/python scripts/spatial_picture.py

Takes the cell of results/spatial/ with the lowest success rate (the first on a tie), replays its
worst trial (the report's ``worst.start``) alone with its trajectory, and draws the part's outline
(its projection) every 200 steps over the fixture's sections at y = 0, at x = 0 and just below its top.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

import admsel

ROOT = Path(__file__).resolve().parents[1]
SPEC = ROOT / "problems" / "peg3d.yaml"
OUT = ROOT / "docs" / "spatial-worst.png"
VIEWS = (("x-z: the fixture cut at y = 0", 0, 2, 1, 0.0), ("y-z: the fixture cut at x = 0", 1, 2, 0, 0.0),
         ("x-y: the fixture cut 0.05 below its top", 0, 1, 2, 1.45))
"""Each view: its title, the two coordinates drawn, the coordinate the fixture is cut across and where."""


def _section(points: np.ndarray, axis: int, at: float) -> np.ndarray:
    """The points where the segments between a convex piece's vertices cross the plane ``x[axis] = at``
    (their convex hull is the piece's section: every such point lies in the piece), (k, 3)."""
    d = points[:, axis] - at
    out = [p for p, di in zip(points, d) if abs(di) < 1e-12]
    for i in range(len(points)):
        for j in range(i + 1, len(points)):
            if d[i] * d[j] < 0:
                out.append(points[i] + d[i] / (d[i] - d[j]) * (points[j] - points[i]))
    return np.array(out).reshape(-1, 3)


def _outline(points: np.ndarray) -> np.ndarray:
    """The convex outline of 2-D points, closed (shapely's convex hull)."""
    import shapely

    return np.array(shapely.MultiPoint([tuple(p) for p in points]).convex_hull.exterior.coords)


def main() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cells = sorted((ROOT / "results" / "spatial").glob("*.json"))
    reps = [json.loads(c.read_text()) for c in cells]
    worst_cell = min(range(len(reps)), key=lambda i: reps[i]["success_rate"])
    rep = reps[worst_cell]
    w = rep["worst"]
    sim = admsel.simulate_spatial(SPEC, rep["A"], rep["mu"], poses=np.array([w["start"]]), trials_detail=True,
                                  record=1).to_dict()
    path = np.array(sim["worst"]["trajectory"])
    spec = admsel.load_spatial(SPEC)
    body = spec.part.array()
    fig, axes = plt.subplots(1, 3, figsize=(13, 5))
    for ax, (title, i, j, axis, at) in zip(axes, VIEWS):
        for piece in spec.fixture.values():
            cut = _section(piece.array(), axis, at)
            if len(cut) >= 3:
                o = _outline(cut[:, [i, j]])
                ax.fill(o[:, 0], o[:, 1], color="0.85", edgecolor="0.5", lw=0.6)
        for k, row in enumerate(path):
            pos, rot = row[:3], row[3:].reshape(3, 3)
            o = _outline((body @ rot.T + pos)[:, [i, j]])
            ax.plot(o[:, 0], o[:, 1], color=plt.cm.viridis(k / max(len(path) - 1, 1)), lw=0.8)
        ax.set_title(title)
        ax.set_aspect("equal")
        ax.set_xlim(-2.8, 2.8)
        ax.set_ylim(*((-2.2, 4.8) if j == 2 else (-2.8, 2.8)))
    fig.suptitle(f"{cells[worst_cell].stem}: trial {w['trial']} ({sim['worst']['outcome']} when replayed alone; "
                 f"{w['outcome']} in the batch), the part every 200 steps, dark to light")
    fig.tight_layout()
    fig.savefig(OUT, dpi=110)
    print(OUT)


if __name__ == "__main__":
    main()
