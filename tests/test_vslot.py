"""The V-slot key (problems/vslot-key.yaml): a face contact on a loaded wall, and the slot-top corner landing.

The key's side lies flush on the slot wall at theta = 0, a line contact that carries force; the
insertion guarantee certifies it as a state of its own (:mod:`admsel.insertion.face`). Without a
chamfer the slot-top corner is the end of the fixture's edge chain, and a first touch there is
covered by the corner's own state (:mod:`admsel.initial`).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from admsel.geometry import rot, wrenches
from admsel.initial import CornerBox, InitialSet, covered, first_contact, start_poses
from admsel.insertion import initial_set, prepare
from admsel.insertion.face import face_contacts, face_forms, face_rows, face_samples, flush_tilt, off_face
from admsel.rows import rows_numpy, z_of
from admsel.spec import load_spec, with_states
from problems import PEG, ROOT

VSLOT = ROOT / "problems" / "vslot-key.yaml"
DEG = math.pi / 180


def _vslot_states(spec, states):
    """The V-slot spec with these one-point states (boxes chosen here, no enumeration)."""
    return with_states(spec, states, "contact_states (test)", 6.5)


ONE_POINT = [
    {"name": "K1_on_right_wall", "type": "v-e", "theta_deg": [0.0, 6.5], "slide": [0.0, -1.0],
     "contacts": [{"part_vertex": "K1", "fixture_edge": "right_wall", "delta": [0.3, 1.5]}]},
    {"name": "K1K2_on_RC", "type": "e-v", "theta_deg": [-6.5, 0.0], "slide": [0.0, -1.0],
     "contacts": [{"part_edge": ["K1", "K2"], "fixture_vertex": "RC", "delta": [0.5, 1.7]}]},
]


@pytest.fixture(scope="module")
def cert():
    """The V-slot's certified set under the V-measure (the enumeration: seconds)."""
    return prepare(load_spec(VSLOT), funnel="measure")


# --------------------------------------------------------------------------------------------
# finding the face contact


def test_the_keys_side_is_flush_on_its_wall_at_theta_zero():
    spec = load_spec(VSLOT)
    assert flush_tilt(spec, ("K1", "K2"), "right_wall") == pytest.approx(0.0, abs=1e-12)
    assert flush_tilt(spec, ("K3", "K4"), "left_wall") == pytest.approx(0.0, abs=1e-12)
    assert abs(flush_tilt(spec, ("K4", "K1"), "right_wall")) > 1.0  # the bottom is not parallel to a wall


def test_a_face_contact_is_the_segments_two_ends_on_one_line():
    spec = _vslot_states(load_spec(VSLOT), ONE_POINT)
    (fc,) = face_contacts(spec)
    assert fc.state.name == "K1K2_flush_on_right_wall" and fc.theta == 0.0
    assert fc.states == ("K1_on_right_wall", "K1K2_on_RC") and fc.state.type == "v-e,e-v"
    wall = float(np.linalg.norm(np.subtract(spec.fixture_vertices["RC"], spec.fixture_vertices["RB"])))
    # the hull of both boxes: K1 at 0.3..1.5 up the wall, RC at 0.5..1.7 along the side (K1 at wall - 1.7 .. wall - 0.5)
    assert fc.state.contacts[0].delta == pytest.approx((0.3, wall - 0.5))
    assert fc.state.contacts[1].delta == pytest.approx((0.5, wall - 0.3))
    c1, c2 = (spec.contact(fc.state, c) for c in fc.state.contacts)
    for s in np.linspace(*fc.s_range, 5):
        d1, d2 = fc.deltas(s)
        p1 = wrenches(c1, 0.0, d1)[2]  # K1 on the wall
        body = np.array(spec.part_vertices["K1"])
        origin = p1 - body
        on_side = origin + np.array(c2.q0) + d2 * np.array(c2.re)  # the side's point at delta 2 ...
        assert on_side == pytest.approx(np.array(spec.fixture_vertices["RC"]), abs=1e-12)  # ... is RC


def test_a_flush_edge_without_force_is_no_face_contact():
    """The peg's side on its wall at theta = 0: v0 is parallel to it, the free motion covers it."""
    peg = load_spec(PEG)
    assert flush_tilt(peg, ("B1", "B2"), "right_wall") == pytest.approx(0.0, abs=1e-12)
    states = [{"name": "B1_on_right_wall", "type": "v-e", "theta_deg": [0.0, 5.0], "slide": [0.0, -1.0],
               "contacts": [{"part_vertex": "B1", "fixture_edge": "right_wall", "delta": [0.3, 2.5]}]},
              {"name": "B1B2_on_RC", "type": "e-v", "theta_deg": [-5.0, 0.0], "slide": [0.0, -1.0],
               "contacts": [{"part_edge": ["B1", "B2"], "fixture_vertex": "RC", "delta": [0.0, 2.5]}]}]
    assert face_contacts(with_states(peg, states, "contact_states (test)")) == ()


def test_states_that_do_not_meet_make_no_face_contact():
    far = [dict(ONE_POINT[0]), {**ONE_POINT[1], "contacts": [{**ONE_POINT[1]["contacts"][0], "delta": [1.8, 1.9]}]}]
    assert face_contacts(_vslot_states(load_spec(VSLOT), far)) == ()
    tilted = [dict(ONE_POINT[0]), {**ONE_POINT[1], "theta_deg": [-6.5, -1.0]}]
    assert face_contacts(_vslot_states(load_spec(VSLOT), tilted)) == ()


# --------------------------------------------------------------------------------------------
# the forms, against the linear algebra they stand for


def _random_spd(rng):
    m = rng.normal(size=(3, 3))
    a = m @ m.T + 0.05 * np.eye(3)
    return a / np.trace(a)


def test_the_face_forms_are_the_two_contact_motion():
    """``v det M`` and ``det M`` of :func:`face_forms` are eqs. (5)-(6) solved, and the motion is a translation."""
    spec = _vslot_states(load_spec(VSLOT), ONE_POINT)
    (fc,) = face_contacts(spec)
    c1, c2 = (spec.contact(fc.state, c) for c in fc.state.contacts)
    v0 = np.array(spec.v0)
    rng = np.random.default_rng(3)
    zq = slice(12, 33)
    for _ in range(20):
        a = _random_spd(rng)
        s = rng.uniform(*fc.s_range)
        d1, d2 = fc.deltas(np.array([s]))
        lam1, lam2 = rng.uniform(-1, 1, 2)
        v_det, det, p1, p2 = face_forms(c1, c2, 0.0, d1, d2, lam1, lam2, v0)
        (wn1, wt1, _), (wn2, wt2, _) = wrenches(c1, 0.0, d1), wrenches(c2, 0.0, d2)
        wn, w = np.stack([wn1[0], wn2[0]]), np.stack([wn1[0] + lam1 * wt1[0], wn2[0] + lam2 * wt2[0]])
        m = wn @ a @ w.T
        phi = -np.linalg.solve(m, wn @ v0)
        v = v0 + a @ (w.T @ phi)
        zz = z_of(a, 0.0)[zq]
        assert float(det[0] @ zz) == pytest.approx(np.linalg.det(m), rel=1e-9)
        assert v_det[0] @ zz == pytest.approx(v * np.linalg.det(m), rel=1e-8, abs=1e-12)
        assert np.array([p1[0] @ z_of(a, 0.0)[:6], p2[0] @ z_of(a, 0.0)[:6]]) == pytest.approx(
            phi * np.linalg.det(m), rel=1e-8, abs=1e-12)
        assert abs(v[2]) < 1e-12 and abs(wn[0] @ v) < 1e-12  # both contacts held: a translation along the wall


def test_the_face_samples_are_flush_poses_and_the_one_point_states_leave_them_out():
    spec = _vslot_states(load_spec(VSLOT), ONE_POINT)
    (fc,) = face_contacts(spec)
    th, (g1, g2), _, (wn1, _), (wn2, _), kw = face_samples(spec, fc, 9, np.array([0.0, 0.3]))
    assert kw == {}
    assert np.all(th == 0.0) and np.allclose(wn1[..., :2], wn2[..., :2])  # one normal
    st = spec.states[0]
    t, d, mu = np.meshgrid(np.linspace(*st.theta, 5), np.linspace(*st.contacts[0].delta, 7), [0.0, 0.5],
                           indexing="ij")
    kt, kd, _ = off_face((fc,), st, t, d, mu)
    assert kt.size == t.size - 7 * 2 and np.all(kt > 0.0)  # exactly the theta = 0 row, every delta in the range
    (k2,) = off_face((), st, t, d, mu)[:1]
    assert k2.size == t.size


# --------------------------------------------------------------------------------------------
# the landing: the slot-top corner is a state of its own


def test_a_first_touch_on_the_slot_top_corner_is_covered_by_its_state():
    spec = load_spec(VSLOT)
    init = InitialSet((-5 * DEG, 5 * DEG), (0.0, 0.0), 0.02)  # only its height is used
    poses = start_poses(spec, init, np.array([-5 * DEG]), np.array([0.2]))
    fc = first_contact(spec, poses)
    assert fc["kind"] == ["e-v"] and fc["vertex"] == ["RC"] and fc["part_edge"] == [("K1", "K2")]
    why = covered(spec, poses)[0]
    assert "from an end of the fixture's edge chain" in why
    corner = CornerBox("RC", ("K1", "K2"), (-6.5 * DEG, 0.0), (0.01, 1.83))
    assert fc["delta"][0] == pytest.approx(1.0, abs=0.8)  # inside the box
    assert covered(spec, poses, corners=(corner,)) == [""]
    reversed_edge = CornerBox("RC", ("K2", "K1"), (-6.5 * DEG, 0.0), (0.01, 1.83))
    length = float(np.linalg.norm(np.subtract(spec.part_vertices["K2"], spec.part_vertices["K1"])))
    inside = 0.01 <= length - fc["delta"][0] <= 1.83
    assert (covered(spec, poses, corners=(reversed_edge,)) == [""]) == inside
    other_tilt = CornerBox("RC", ("K1", "K2"), (-1 * DEG, 0.0), (0.01, 1.83))
    assert covered(spec, poses, corners=(other_tilt,))[0] == why


def test_a_fall_past_the_cut_off_is_an_insertion():
    """theta = 0, offset exactly the clearance: the side slides down the wall untouched; the first touch is seated."""
    spec = load_spec(VSLOT)
    init = InitialSet((-5 * DEG, 5 * DEG), (0.0, 0.0), 0.02)
    poses = start_poses(spec, init, np.array([0.0]), np.array([0.05]))
    fc = first_contact(spec, poses)
    p = poses[0, :2] + fc["tau"][0] * rot(0.0, np.array(spec.v0[:2]))
    assert p[1] == pytest.approx(0.0, abs=1e-9)  # seated
    assert covered(spec, poses) == [""]


def test_the_pegs_default_lateral_set_is_unchanged():
    assert initial_set(load_spec(PEG)).lateral == (-0.125, 0.125)


@pytest.mark.slow
def test_the_vslots_default_lateral_set_reaches_the_clearance(cert):
    lo, hi = initial_set(load_spec(VSLOT)).lateral
    assert (lo, hi) == cert.initial.lateral
    assert lo <= -0.05 and hi >= 0.05


# --------------------------------------------------------------------------------------------
# the certified set and its rows


def test_the_certified_set_has_both_face_contacts(cert):
    names = [fc.state.name for fc in face_contacts(cert.spec)]
    assert names == ["K1K2_flush_on_right_wall", "K3K4_flush_on_left_wall"]
    d = cert.as_dict()["certified_set"]["face_contacts"]
    assert [x["name"] for x in d] == names and all(x["theta_deg"] == 0.0 for x in d)


# the V slot's optimum under the V-measure (problems/vslot-key.yaml, --guarantee insertion --funnel measure
# --max-condition none, 4 starts: mu_M = 0.700681; length_scale 1.3527, the key's half width)
A_OPT = [[9.09785643e-01, 1.34784477e-02, 9.13853305e-02], [1.34784477e-02, 2.06864609e-04, -5.28670841e-04],
         [9.13853305e-02, -5.28670841e-04, 5.02647393e-01]]


def test_the_face_rows_and_the_face_check_hold_and_fail_together(cert):
    """At mu_M the face rows hold and the sampled face poses have one good motion; at 1.5 both fail."""
    from admsel.insertion import check_insertion

    a = np.array(A_OPT)
    blocks, checks, pieces = face_rows(cert.spec, cert.measure)
    assert all(g.ok for g in checks) and len(pieces) == 2
    faces = ("K1K2_flush_on_right_wall", "K3K4_flush_on_left_wall")
    for mu, holds in ((0.7005, True), (1.5, False)):
        assert (rows_numpy(blocks, a, mu).max() < 0) == holds
        res = {r.state: r for r in check_insertion(cert.spec, cert.measure, a, mu, 21, 21, 5)}
        assert all((res[f].violations == 0) == holds and res[f].samples == 441 * 25 for f in faces)
    # beyond mu_M several motions are consistent at once at a face pose (det M < 0 at unequal frictions)
    assert len(res["K3K4_flush_on_left_wall"].first_violation["modes"]) > 1


def test_the_paper_a_fails_at_a_face_pose_where_its_one_point_rows_fail(cert):
    """The separating motion at a face pose is the one-point state's: the paper's A fails both (Lemma 4)."""
    import admsel
    from admsel.insertion import check_insertion, insertion_rows

    a = np.array(admsel.PAPER_A) / np.trace(admsel.PAPER_A)
    blocks, _, _ = insertion_rows(cert.spec, cert.measure)
    face_blocks, _, _ = face_rows(cert.spec, cert.measure)
    assert rows_numpy(face_blocks, a, 0.3).max() < 0
    failing = {b.state for b in blocks if b.family == "measure" and rows_numpy([b], a, 0.3).max() >= 0}
    assert "K1_on_right_wall" in failing
    res = {r.state: r for r in check_insertion(cert.spec, cert.measure, a, 0.3, 21, 21, 5)}
    assert res["K1K2_flush_on_right_wall"].first_violation["modes"] == ["slide+/free"]


@pytest.mark.slow
def test_the_vslot_is_certified_and_checked_end_to_end(tmp_path):
    from admsel.cli import main

    out = tmp_path / "vslot.json"
    assert main(["solve", str(VSLOT), "--guarantee", "insertion", "--starts", "1", "-o", str(out), "--quiet"]) == 0
    rep = json.loads(out.read_text())
    assert rep["status"] == "optimal" and "error" not in rep and rep["exact_check"]["passed"]
    # the default: the tube and the condition limit 1000 (0.703125 with the tube and no limit)
    assert rep["mu_M"] == pytest.approx(0.686876, rel=1e-4)
    assert [x["name"] for x in rep["certified_set"]["face_contacts"]] == ["K1K2_flush_on_right_wall",
                                                                          "K3K4_flush_on_left_wall"]
    faces = [s for s in rep["exact_check"]["states"] if "flush" in s["state"]]
    assert len(faces) == 2 and all(s["samples"] > 0 and s["violations"] == 0 for s in faces)
    ver = tmp_path / "v.json"
    assert main(["verify", str(out), "-o", str(ver), "--grid", "21,21,7", "--quiet"]) == 0
