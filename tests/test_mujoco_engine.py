"""admsel simulate --engine mujoco: the scene, the damper joints, and a few trials (needs the extra)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from admsel.mujoco_engine import MujocoSettings, damper, effective_a, fixture_pieces, joint_twists
from problems import ROOT, peg, random_spd

mujoco = pytest.importorskip("mujoco", reason="MuJoCo is not installed (pip install 'admsel[mujoco]')")


def test_fixture_pieces_are_convex_and_cover_the_solid_near_the_fixture():
    import shapely

    from admsel.enumerate import fixture_solid
    from admsel.enumerate import enumeration_problem

    spec = peg()
    pieces = [shapely.Polygon(p) for p in fixture_pieces(spec)]
    assert all(abs(p.convex_hull.area - p.area) < 1e-9 for p in pieces)
    pb = enumeration_problem(spec.part_vertices, spec.part_order, spec.fixture_vertices, spec.fixture_edges,
                             spec.v0, 5.0, spec.enumeration)
    union = shapely.union_all(pieces)
    solid = fixture_solid(pb)
    assert union.difference(solid).area < 1e-9  # nothing outside the solid
    for a, b in spec.fixture_edges.values():  # every fixture edge lies on the union's boundary
        seg = shapely.LineString([spec.fixture_vertices[a], spec.fixture_vertices[b]])
        assert union.boundary.buffer(1e-9).contains(seg)


def test_the_joints_realise_the_damper_in_the_body_frame():
    """Per joint damping d and constant force g along the eigen-twists e give, for any body twist v,
    the body wrench B (v0 - v) with B = (c A')^-1."""
    rng = np.random.default_rng(0)
    st = MujocoSettings(v0=(0.0, -1.0, 0.0))
    for _ in range(20):
        a = random_spd(rng)
        e, d, g = joint_twists(a, st)
        b, u = damper(a, st)
        big_b = u @ np.diag(b) @ u.T
        np.testing.assert_allclose(np.linalg.inv(big_b), effective_a(a, st), rtol=1e-9)
        v = rng.standard_normal(3)
        qdot = np.linalg.solve(e, v)
        wrench = np.linalg.inv(e).T @ (g - d * qdot)
        np.testing.assert_allclose(wrench, big_b @ (np.array(st.v0) - v), rtol=1e-8, atol=1e-8)


@pytest.mark.slow
def test_a_few_insertions_succeed_and_follow_the_law():
    from admsel.insertion import report_initial_set
    from admsel.mujoco_engine import simulate_mujoco
    from admsel.simulate import initial_poses

    spec = peg()
    rep = ROOT / "results" / "peg-insertion.json"
    a = np.array(json.loads(rep.read_text())["A"])
    poses = initial_poses(spec, report_initial_set(str(rep)), 8, 3)
    r = simulate_mujoco(spec, a, 0.5, poses, MujocoSettings(batch=8))
    assert r["success_rate"] == 1.0
    assert r["law_residual"]["p90"] < 1e-2  # v = v0 + c A' w, averaged over 5 ms of contact


def test_the_exported_scene_loads(tmp_path):
    from admsel.cli import main

    out = tmp_path / "peg.xml"
    assert main(["export", str(ROOT / "problems" / "peg.yaml"), "--mjcf", str(out), "--A",
                 str(ROOT / "results" / "peg-insertion.json"), "--quiet"]) == 0
    m = mujoco.MjModel.from_xml_path(str(out))
    assert m.nv == 3 and m.nu == 3 and m.ngeom == 1 + len(fixture_pieces(peg()))


@pytest.mark.slow
def test_a_twist_that_barely_rotates_is_a_slide_not_a_far_hinge():
    """The --no-jam optimum's insertion-axis eigen-twist rotates by 1e-11: as a hinge it sat 1e11 away
    and every MuJoCo trial tilted; as a slide the trials at mu = 0.2 succeed, as in the quasi-static engine."""
    from admsel.insertion import report_initial_set
    from admsel.mujoco_engine import simulate_mujoco
    from admsel.simulate import initial_poses

    a = np.array(json.loads((ROOT / "results" / "peg-nojam.json").read_text())["A"])
    e, _, _ = joint_twists(a, MujocoSettings())
    assert np.sum(e[2] == 0.0) == 1  # one slide, two hinges
    spec = peg()
    poses = initial_poses(spec, report_initial_set(str(ROOT / "results" / "peg-insertion.json")), 8, 0)
    assert simulate_mujoco(spec, a, 0.2, poses, MujocoSettings(batch=8))["success_rate"] == 1.0


def test_export_needs_an_admittance_and_takes_mu_from_the_report(tmp_path, capsys):
    from admsel.cli import main

    spec, rep = str(ROOT / "problems" / "peg.yaml"), ROOT / "results" / "peg-insertion.json"
    out = tmp_path / "peg.xml"
    with pytest.raises(SystemExit) as exit_:  # no --A: no silent identity (argparse: exit 2, one line)
        main(["export", spec, "--mjcf", str(out)])
    err = capsys.readouterr().err
    assert exit_.value.code == 2 and "--A" in err and err.count("\n") == 1 and not out.exists()
    a_file = tmp_path / "a.json"
    a_file.write_text(json.dumps(json.loads(rep.read_text())["A"]))
    assert main(["export", spec, "--mjcf", str(out), "--A", str(a_file)]) == 2  # a bare matrix has no mu_M
    assert "--mu is needed" in capsys.readouterr().err and not out.exists()
    assert main(["export", spec, "--mjcf", str(out), "--A", str(rep)]) == 0
    mu = json.loads(rep.read_text())["mu_M"]
    assert f"mu = {mu:g} (the report's mu_M)" in capsys.readouterr().out
    head = out.read_text().split("\n", 1)[0]
    assert head.startswith("<!-- ") and head.endswith(" -->") and "--" not in head[4:-3]
    m = mujoco.MjModel.from_xml_path(str(out))
    assert m.geom_friction[0][0] == pytest.approx(mu)
