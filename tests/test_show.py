"""`admsel show`: the drawn geometry (every pose touches what its state names), the picture, the CLI."""

import math
import subprocess
import sys

import numpy as np
import pytest
import yaml

from admsel.show import BOX_TOL, boundary_configurations, scene
from admsel.enumerate import expand
from admsel.spec import load_spec, parse_spec
from problems import FAMILIES, PEG, PLANAR_PROBLEMS, ROOT, synthetic

PROBLEMS = PLANAR_PROBLEMS  # the spatial ones: tests/test_spatial.py
DRAWN_ELSEWHERE = {"peg-tolerances-all.yaml"}
"""Problems whose states are drawn through others' (for the CI's 15 minutes: the union over 33 geometries takes a
minute): the walls and chamfers of peg-tolerances-chamfer.yaml, the grip (a change of frame, the same states) of
peg-grip.yaml."""
TOUCH = 1e-9  # a drawn contact holds to this distance


def _seg_dist(x, a, b, segment: bool = True) -> float:
    """Distance from point x to segment ab, or to its line (written here, independent of admsel)."""
    x, a, b = (np.asarray(v, float) for v in (x, a, b))
    t = np.dot(x - a, b - a) / np.dot(b - a, b - a)
    if segment:
        t = np.clip(t, 0.0, 1.0)
    return float(np.linalg.norm(x - (a + t * (b - a))))


def _check_touching(spec, sc, segment: bool = True):
    """Every drawn pose touches the features its state names (``segment``: within the edges)."""
    states = {st.name: st for st in spec.states}
    for row in sc.rows:
        for panel in row:
            st = states[panel.state]
            (part,) = [pl.points for pl in panel.polylines if pl.role == "part"]
            idx = {k: i for i, k in enumerate(spec.part_order)}
            # the drawn outline is the part rotated by the panel's theta
            e0 = part[1] - part[0]
            b0 = np.subtract(spec.part_vertices[spec.part_order[1]], spec.part_vertices[spec.part_order[0]])
            turn = math.atan2(b0[0] * e0[1] - b0[1] * e0[0], b0 @ e0)
            assert math.degrees(turn) == pytest.approx(panel.configuration.theta_deg, abs=1e-9)
            for c, held in zip(st.contacts, panel.configuration.enforced):
                assert held
                if c.kind == "v-e":
                    a, b = (spec.fixture_vertices[v] for v in spec.fixture_edges[c.fixture])
                    assert _seg_dist(part[idx[c.part]], a, b, segment) <= TOUCH
                    hot = [pl for pl in panel.polylines if pl.role == "contact_feature"]
                    assert c.fixture in {pl.label for pl in hot}
                else:
                    qa, qb = c.part.split("-")
                    assert _seg_dist(spec.fixture_vertices[c.fixture], part[idx[qa]], part[idx[qb]],
                                     segment) <= TOUCH
                    assert c.fixture in {m.label for m in panel.markers if m.role == "contact_vertex"}


@pytest.mark.slow
@pytest.mark.parametrize("path", [p for p in PROBLEMS if p.name not in DRAWN_ELSEWHERE], ids=lambda p: p.name)
def test_every_problem_is_drawn_touching_and_unclipped(path, tmp_path):
    from admsel.plot import render_scene

    spec = expand(load_spec(path))
    sc = scene(spec)
    assert len(sc.rows) == len(spec.states)
    # over a tolerance box a state's box reaches as far along an edge as the edge is long at some corner
    # (docs/conditions.md, section 8): drawn at the nominal drawing, it touches the edge's line
    _check_touching(spec, sc, segment=not spec.tolerances)
    png = tmp_path / "p.png"
    limits = render_scene(sc, png)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 50_000
    panels = sc.panels()
    assert len(limits) == len(panels)
    for panel, (x0, x1, y0, y1) in zip(panels, limits):
        bx0, bx1, by0, by1 = panel.bbox()
        assert x0 < bx0 and bx1 < x1 and y0 < by0 and by1 < y1  # nothing drawn is clipped
    # the overview holds the whole fixture and the part at its mated pose
    ov = sc.overview.bbox()
    fv = np.array(list(spec.fixture_vertices.values()))
    pv = np.array(list(spec.part_vertices.values()))
    allp = np.vstack([fv, pv])
    assert ov[0] <= allp[:, 0].min() and ov[1] >= allp[:, 0].max()
    assert ov[2] <= allp[:, 1].min() and ov[3] >= allp[:, 1].max()
    assert {m.label for m in sc.overview.markers if m.role == "feature_point"} == set(spec.feature_points)


def test_one_point_corners_and_two_point_ends():
    spec = load_spec(PEG)
    for st in spec.states:
        confs = boundary_configurations(spec, st)
        if len(st.contacts) == 1:
            got = {(round(c.theta_deg, 9), round(c.deltas[0], 9)) for c in confs}
            want = {(round(math.degrees(t), 9), round(d, 9)) for t in st.theta for d in st.contacts[0].delta}
            assert got == want
        else:
            assert [c.theta_deg for c in confs] == pytest.approx([math.degrees(t) for t in st.theta])
            # the e-v contact (the one the certificate depends on) lies in its geometric box
            assert all(st.contacts[0].delta[0] - 1e-9 <= c.deltas[0] <= st.contacts[0].delta[1] + 1e-9
                       for c in confs)


def test_hand_written_two_point_boxes_hold_their_poses():
    """The peg's two-point boxes start at 4.39 deg (rounded down from 4.3987); their wall deltas
    were widened to hold the wall contact there (0.2947, 2.5285). With the old box [0.3, 0.63] (what
    `admsel enumerate` writes: the state's configurations begin at 4.3987 deg, the box is rounded outward
    past them) the end is drawn where they begin, at the wall delta 0.3, and a note says so; no (!)."""
    assert not scene(load_spec(PEG)).notes
    doc = yaml.safe_load(PEG.read_text())
    doc["contact_states"][6]["contacts"][1]["delta"] = [0.3, 0.63]
    spec = parse_spec(doc, "<old box>")
    sc = scene(spec)
    assert len(sc.notes) == 1 and "end at theta = 4.39865 deg" in sc.notes[0] and "4.39 deg" in sc.notes[0]
    row = sc.rows[6]
    conf = row[0].configuration
    assert conf.in_box and conf.box_end == pytest.approx(4.39, rel=1e-12) and "(!)" not in row[0].title
    assert conf.deltas[1] == pytest.approx(0.3, abs=2 * BOX_TOL * spec.length_scale)  # inside by BOX_TOL
    _check_touching(spec, sc, segment=False)


@pytest.mark.parametrize("family", FAMILIES)
def test_synthetic_states_of_every_type_touch(family):
    """The synthetic states need not be reachable: a two-point pose may put a contact beyond its
    edge (on the edge's line), and then the picture says that delta is outside its box."""
    spec = synthetic(family)
    sc = scene(spec)
    _check_touching(spec, sc, segment=False)
    for row in sc.rows:
        for panel in row:
            if not panel.configuration.in_box:
                assert any(f"theta = {panel.configuration.theta_deg:.6g} deg" in n for n in sc.notes)


def _run(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "admsel.cli", *map(str, args)], capture_output=True, text=True,
                          cwd=cwd)


@pytest.mark.slow
def test_cli_default_path_and_bad_input(tmp_path):
    res = _run("show", PEG, cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    png = tmp_path / "results" / "peg.show.png"
    assert png.stat().st_size > 50_000 and "results/peg.show.png" in res.stdout
    bad = tmp_path / "bad.yaml"
    bad.write_text("schema_version: 1\nname: x\n")
    res = _run("show", bad, "-o", tmp_path / "bad.png", cwd=tmp_path)
    assert res.returncode == 2 and res.stderr.count("\n") == 1 and "Traceback" not in res.stderr
    assert not (tmp_path / "bad.png").exists()
