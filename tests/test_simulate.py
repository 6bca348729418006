"""`admsel simulate`: cases with known answers."""

import json

import numpy as np
import pytest

from admsel.cli import main
from admsel.simulate import simulate
from admsel.geometry import rot
from problems import PEG, ROOT, peg


@pytest.mark.slow
def test_frictionless_chamfer_slide_succeeds_without_growing_error():
    spec = peg()
    a = np.array(json.loads((ROOT / "results" / "peg.json").read_text())["A"])
    r = simulate(spec, a, 0.0, trials=40, seed=3)
    assert r["success_rate"] == 1.0 and r["error_grew"] == 0
    assert r["failures"] == {}


@pytest.mark.slow
def test_large_friction_with_a_bad_admittance_wedges():
    spec = peg()
    r = simulate(spec, np.eye(3) / 3, 1.5, trials=40, seed=3)
    assert r["success_rate"] < 0.8
    assert r["failures"].get("jam", 0) > 0
    w = r["worst"]  # the worst failure, replayed from its initial pose
    assert w["outcome"] in r["failures"] and len(w["trajectory"]) > 1
    replay = simulate(spec, np.eye(3) / 3, 1.5, init=[w["initial_pose"]])
    assert replay["outcomes"] == [w["outcome"]]


@pytest.mark.slow
def test_error_never_grows_for_a_verified_case_and_results_are_seeded():
    spec = peg()
    a = np.array(json.loads((ROOT / "results" / "peg-nojam.json").read_text())["A"])
    r1 = simulate(spec, a, 0.2, trials=30, seed=5)
    r2 = simulate(spec, a, 0.2, trials=30, seed=5)
    assert r1["outcomes"] == r2["outcomes"] and r1["trajectories"] == r2["trajectories"]
    assert r1["error_grew"] == 0


@pytest.mark.slow
def test_cli_simulate(tmp_path, capsys):
    out = tmp_path / "s.json"
    assert main(["simulate", str(PEG), "--A", str(ROOT / "results" / "peg.json"), "--mu", "0.1",
                 "--trials", "10", "-o", str(out)]) == 0
    rep = json.loads(out.read_text())
    assert {"success_rate", "trials", "failures", "seed"} <= set(rep) and rep["trials"] == 10
    assert "success" in capsys.readouterr().out
    assert main(["simulate", str(PEG), "--A", "/nonexistent", "--mu", "0.1"]) == 2


@pytest.mark.slow
def test_plot_draws_the_fixture_and_the_trajectories(tmp_path):
    from admsel.plot import plot_simulation

    spec = peg()
    r = simulate(spec, np.eye(3) / 3, 1.5, trials=8, seed=3, history=range(3))
    png = tmp_path / "s.png"
    xmin, xmax, ymin, ymax = plot_simulation(spec, r, png, r["history"])
    assert png.stat().st_size > 10_000
    fv = np.array(list(spec.fixture_vertices.values()))
    assert xmin <= fv[:, 0].min() and xmax >= fv[:, 0].max() and ymin <= fv[:, 1].min()
    assert ymax >= max(p[1] for t in r["trajectories"] for p in t)


def _state_poses(spec, state, n=9):
    """Poses (x, y, theta) inside a state's box, away from the box's ends (there a vertex meets a
    corner, which is the vertex-vertex case), and each contact's delta there, (N, n_contacts)."""
    from admsel.geometry import body_pose, two_point_pose

    cons = [spec.contact(state, c) for c in state.contacts]
    th = np.linspace(*state.theta, n)[1:-1]
    lo, hi = state.contacts[0].delta
    if len(cons) == 1:
        th, d = (x.ravel() for x in np.meshgrid(th, np.linspace(lo, hi, n)[1:-1]))
        return np.column_stack([body_pose(cons[0], th, d), th]), d[:, None]
    # the pose of a two-point state is fixed by theta (geometry.two_point_pose)
    sols = [(t, two_point_pose(*cons, t)) for t in th]
    rows = [(t, p, d1, d2) for t, (p, d1, d2) in sols if lo < d1 < hi]
    return (np.array([[*p, t] for t, p, _, _ in rows]), np.array([[d1, d2] for _, _, d1, d2 in rows]))


def test_contact_detection_finds_each_state_with_its_certified_wrench():
    """Inside every state's box, the simulator sees exactly that state's contacts, and the first
    contact's normal wrench is the one the conditions were certified with."""
    from admsel.geometry import wrenches
    from admsel.simulate import _contacts, _scene

    spec = peg()
    sc = _scene(spec)
    for st in spec.states:
        pose, deltas = _state_poses(spec, st)
        wn1 = wrenches(spec.contact(st, st.contacts[0]), pose[:, 2], deltas[:, 0])[0]
        assert len(pose) > 5, st.name
        gaps, wn, _, _ = _contacts(sc, pose)
        active = np.isfinite(gaps)
        assert np.all(active.sum(axis=1) == len(st.contacts)), st.name
        assert np.all(np.abs(gaps[active]) < 1e-9), st.name
        match = np.any(np.all(np.abs(wn - wn1[:, None, :]) < 1e-9, axis=2) & active, axis=1)
        assert np.all(match), st.name


def _fixture_solids(spec):
    """The peg's fixture as two solid blocks (test-only; the spec gives the boundary polyline)."""
    fv = spec.fixture_vertices
    left = [fv["TL"], fv["LC"], fv["LB"], (fv["LB"][0] - 5, fv["LB"][1] - 1), (fv["TL"][0] - 5, fv["TL"][1])]
    right = [fv["RB"], fv["RC"], fv["TR"], (fv["TR"][0] + 5, fv["TR"][1]), (fv["RB"][0] + 5, fv["RB"][1] - 1)]
    bottom = [fv["LB"], fv["RB"], (fv["RB"][0] + 5, fv["RB"][1] - 1), (fv["LB"][0] - 5, fv["LB"][1] - 1)]
    return [np.array(x, float) for x in (left, right, bottom)]


def _depth_inside(poly, pts):
    """How deep each point lies inside a convex polygon (0 outside), either orientation."""
    poly = np.asarray(poly, float)
    x, y = poly[:, 0], poly[:, 1]
    orient = np.sign(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))  # +1 counter-clockwise
    d = []
    for k in range(len(poly)):
        e = poly[(k + 1) % len(poly)] - poly[k]
        d.append(orient * ((pts - poly[k]) @ np.array([-e[1], e[0]])) / np.linalg.norm(e))
    return np.maximum(np.min(d, axis=0), 0.0)


@pytest.mark.slow
def test_no_trajectory_penetrates_the_fixture():
    """Independent of the contact search: no part vertex inside the fixture's solids and no fixture
    corner inside the part, deeper than a few steps' motion, at any recorded pose of any trial."""
    spec = peg()
    body = np.array([spec.part_vertices[k] for k in spec.part_order])
    solids = _fixture_solids(spec)
    corners = np.array([spec.fixture_vertices[k] for k in ("LC", "RC", "TL", "TR")])
    for a, mu in ((np.array(json.loads((ROOT / "results" / "peg.json").read_text())["A"]), 0.5),
                  (np.eye(3) / 3, 1.0)):
        r = simulate(spec, a, mu, trials=24, seed=11, record=24)
        for traj in r["trajectories"]:
            poses = np.array(traj)
            world = poses[:, None, :2] + rot(poses[:, 2][:, None], body[None])
            for s in solids:
                assert _depth_inside(s, world.reshape(-1, 2)).max() < 0.02
            for pz, w in zip(poses, world):
                assert _depth_inside(w, corners).max() < 0.02, pz


def test_a_vertex_at_a_fixture_corner_is_one_contact_along_the_separating_axis():
    """The peg's lower left vertex B4 at the wall-top corner LC (both ends of the left chamfer's
    and the left wall's interiors): one contact, whose normal is the separating axis of largest
    gap. Just below the corner, tilted counter-clockwise, that is the peg's left edge."""
    from admsel.mechanics import unit_wrench
    from admsel.simulate import _contacts, _scene

    spec = peg()
    sc = _scene(spec)
    b4, lc = np.array(spec.part_vertices["B4"]), np.array(spec.fixture_vertices["LC"])
    for th, drop, normal_body in ((np.radians(2.0), 0.001, np.array([1.0, 0.0])),
                                  (np.radians(-2.0), 0.0, None)):
        p = lc + np.array([0.0, -drop]) - rot(th, b4)
        gaps, wn, _, push = _contacts(sc, np.array([[p[0], p[1], th]]))
        active = np.flatnonzero(np.isfinite(gaps[0]))
        assert active.size == 1
        k = active[0]
        assert -drop - 1e-12 <= gaps[0, k] <= 1e-12
        if normal_body is not None:  # the left edge's inward normal, at the vertex
            np.testing.assert_allclose(wn[0, k], unit_wrench(b4, normal_body), atol=1e-12)
            np.testing.assert_allclose(push[0, k], rot(th, normal_body), atol=1e-12)


def test_simulation_jams_exactly_where_the_exact_rigid_check_finds_a_jam():
    """Started inside a two-point state's box, the first step ends in a jam exactly at the poses
    where the exact rigid model (verify's) says a jam is consistent, with mu1 = mu2 = mu."""
    from admsel.exact import two_point_modes
    from admsel.geometry import wrenches

    spec = peg()
    a = np.array(json.loads((ROOT / "results" / "peg.json").read_text())["A"])
    mu = 1.15  # the sliding optimum jams somewhere above 1.084 (README)
    st = next(s for s in spec.states if len(s.contacts) == 2)
    pose, deltas = _state_poses(spec, st, n=81)
    c1, c2 = (spec.contact(st, c) for c in st.contacts)
    r = simulate(spec, a, mu, init=pose, max_steps=1)
    wn1, wt1, _ = wrenches(c1, pose[:, 2], deltas[:, 0])
    wn2, wt2, _ = wrenches(c2, pose[:, 2], deltas[:, 1])
    m = np.full(len(pose), mu)
    jam = two_point_modes(a, np.array(spec.v0), wn1, wt1, wn2, wt2, m, m)[-1][1]
    assert 0 < jam.sum() < len(pose)  # the case is not trivial: some poses jam, some do not
    assert [o == "jam" for o in r["outcomes"]] == jam.tolist()


@pytest.mark.slow
def test_vectorised_contact_search_equals_the_plain_loop():
    """The vectorised search gives the same candidates, in the same order, with the same values as
    a candidate-by-candidate loop (tests/contacts_reference.py), at poses of real trajectories
    (many contacts, corners, penetrations) and of every state's box: every gap, and the wrenches
    of the active candidates (the search computes no others)."""
    from contacts_reference import contacts_reference

    from admsel.simulate import _contacts, _scene

    spec = peg()
    r = simulate(spec, np.eye(3) / 3, 1.0, trials=12, seed=2, record=12)
    poses = [np.array(t) for t in r["trajectories"]] + [_state_poses(spec, st)[0] for st in spec.states]
    pose = np.concatenate(poses)
    pose = np.concatenate([pose, pose + np.random.default_rng(0).normal(0, 2e-3, pose.shape)])
    got, ref = _contacts(_scene(spec), pose), contacts_reference(spec, pose)
    active = np.isfinite(ref[0])
    assert active.sum() > 1000
    np.testing.assert_allclose(got[0], ref[0], rtol=0, atol=1e-12)  # every gap (inf where inactive)
    for x, y in zip(got[1:], ref[1:]):  # the same wrenches and push directions of the active ones
        assert x.shape == y.shape
        np.testing.assert_allclose(x[active], y[active], rtol=0, atol=1e-12)


def test_max_tilt_includes_the_pose_that_ends_a_tilted_trial():
    spec = peg()
    r = simulate(spec, np.eye(3) / 3, 1.0, trials=12, seed=2, record=12)
    tilted = [i for i, o in enumerate(r["outcomes"]) if o == "tilted"]
    assert tilted
    assert r["max_tilt_deg"] > 30.0
    assert r["max_tilt_deg"] == max(abs(np.degrees(p[2])) for t in r["trajectories"] for p in t)


# Outcomes of two seeded runs (peg.yaml, the committed sliding optimum, 60 trials each): one letter
# per trial, s success, j jam, n no solution, p no progress, t tilted, o timeout. A change to the
# simulator that moves any of them must say why; a speed-up must move none.
PINNED = {(0.5, False): "sjjjssjsjsssssssjjssjssjssssssssjsssjjsjsjsssssssjssjsjsjsjs",
          (1.0, True): "sjssssjsjssjsssstjsjjssjssssssjsjjsssjsjsjsjssssssssjsjssjss"}


@pytest.mark.slow
def test_seeded_outcomes_are_pinned():
    code = {"success": "s", "jam": "j", "no_solution": "n", "no_progress": "p", "tilted": "t", "timeout": "o"}
    spec = peg()
    a = np.array(json.loads((ROOT / "results" / "peg.json").read_text())["A"])
    for (mu, spread), want in PINNED.items():
        r = simulate(spec, a, mu, trials=60, seed=7, mu_spread=spread)
        assert "".join(code[o] for o in r["outcomes"]) == want


@pytest.mark.slow
def test_mu_spread_draws_each_feature_its_own_friction_and_keeps_the_poses():
    spec = peg()
    a = np.eye(3) / 3
    same = simulate(spec, a, 0.8, trials=30, seed=5)
    spread = simulate(spec, a, 0.8, trials=30, seed=5, mu_spread=True)
    assert same["mu_spread"] is False and spread["mu_spread"] is True
    assert same["trajectories"][0][0] == spread["trajectories"][0][0]  # the same initial poses
    assert same["outcomes"] != spread["outcomes"]  # the frictions differ, so some trials end otherwise
    zero = simulate(spec, a, 0.0, trials=30, seed=5, mu_spread=True)
    assert zero["outcomes"] == simulate(spec, a, 0.0, trials=30, seed=5)["outcomes"]  # [0, 0]: no spread


def test_initial_poses_come_from_the_initial_set():
    from admsel.initial import InitialSet

    spec = peg()
    init = InitialSet((0.01, 0.02), (-0.05, -0.04), 0.1)
    r = simulate(spec, np.eye(3) / 3, 0.2, trials=20, seed=1, initial=init, record=20)
    p0 = np.array([t[0] for t in r["trajectories"]])
    assert np.all((p0[:, 2] >= 0.01) & (p0[:, 2] <= 0.02)) and np.all((p0[:, 0] >= -0.05) & (p0[:, 0] <= -0.04))
    body = np.array([spec.part_vertices[k] for k in spec.part_order])
    low = np.min(p0[:, None, 1] + (np.sin(p0[:, 2])[:, None] * body[None, :, 0]
                                   + np.cos(p0[:, 2])[:, None] * body[None, :, 1]), axis=1)
    np.testing.assert_allclose(low, 1.5 + 0.1, atol=1e-12)  # the lowest vertex 0.1 above the fixture
    assert r["initial_set"] == init.as_dict()


def test_a_corner_sliding_off_a_chamfer_does_not_perch_on_the_wall_top_corner():
    """B4 slides down the left chamfer onto its lower corner LC. Within the contact tolerance the
    simulator also saw LC under the peg's bottom edge (an edge that can only reach LC at B4) and held
    both contacts at their gaps, which turned the peg from 4.1 to 8.2 deg about the corner. Only the
    closer of the two is a contact; the tilt then stays at its initial 4.09 deg."""
    spec = peg()
    a = np.array([[0.99517, 0.0, 0.01582], [0.0, 1e-6, 0.0], [0.01582, 0.0, 0.00483]])  # stiff but laterally
    r = simulate(spec, a, 0.5, init=np.array([[-0.00585289, 3.08754161, -0.07142707]]), record=1)
    tilt = np.degrees(np.abs(np.array(r["trajectories"][0])[:, 2]))
    assert r["outcomes"] == ["success"]
    assert tilt.max() < 4.1
