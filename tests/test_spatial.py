"""3-D specs (dimension: 3), the lift of a planar law to 6x6 and the spatial RCC (issue 21)."""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest
import yaml

from admsel.cli import main
from admsel.errors import SpecError
from admsel.paper import PAPER_A
from admsel.spatial.lift import lift_planar, rcc_spatial, section, skew
from admsel.spatial.spec import load_spatial, parse_spatial, polyhedron, rotation, spec_dimension, start_poses
from admsel.spec import load_spec, parse_spec
from problems import PEG, ROOT, SPATIAL_PROBLEMS

PEG3D = ROOT / "problems" / "peg3d.yaml"
ROUND = ROOT / "problems" / "roundpeg3d.yaml"
REL = 1e-12  # relative tolerance of exact arithmetic up to rounding


def test_both_spatial_problems_are_shipped_and_load():
    assert SPATIAL_PROBLEMS == [PEG3D, ROUND]
    for path in SPATIAL_PROBLEMS:
        s = load_spatial(path)
        assert s.dimension == 3 and s.v0 == (0.0, 0.0, -1.0, 0.0, 0.0, 0.0)
        assert s.fixture_top() == 1.5 and s.fixture_bottom() == -1.5 and s.cut_off == 0.3


def test_the_extruded_peg_is_the_paper_peg_in_both_sections():
    s = load_spatial(PEG3D)
    assert len(s.part.faces) == 6 and s.part.volume == pytest.approx(12.0, rel=REL)
    planar = load_spec(PEG)
    wall = s.fixture["wall_px"].array()
    # the +x wall's section at y = 0 has the planar peg's right wall, wall-top corner and chamfer top
    xz = {(round(x, 9), round(z, 9)) for x, y, z in wall if abs(abs(y) - x) < 1e-12 and x < 1.3}
    expected = {(round(x, 9), round(y, 9)) for x, y in (planar.fixture_vertices[k] for k in ("RB", "RC", "TR"))}
    assert {(1.1, -1.5), (1.1, 1.323223305), (1.276776695, 1.5)} == xz and expected == xz
    # the pieces tile the region around the hole: four walls of equal volume and the bottom plate
    vols = [s.fixture[k].volume for k in ("wall_px", "wall_py", "wall_mx", "wall_my")]
    assert max(vols) == pytest.approx(min(vols), rel=1e-12)
    chamfer = 0.5 * (0.25 / math.sqrt(2)) ** 2  # the bevelled triangle's area
    frame = (5.0**2 - 2.2**2) * 3.0 - chamfer * (4 * 2.2 + 4 * 0.25 / math.sqrt(2))  # mitred: each edge's prism
    assert sum(vols) == pytest.approx(frame, rel=1e-3)


def test_faces_are_counter_clockwise_seen_from_outside():
    s = load_spatial(ROUND)
    assert len(s.part.faces) == 18  # 16 flats, top, bottom
    for poly in [s.part, *s.fixture.values()]:
        p = poly.array()
        for face, n, off in zip(poly.faces, poly.normals, poly.offsets):
            q = p[list(face)]
            area = sum(np.cross(q[i] - q[0], q[i + 1] - q[0]) for i in range(1, len(q) - 1))
            assert area @ np.array(n) > 0
            # the spec's vertices carry 10 significant digits: planes within 1e-8 of the piece's size (2.5)
            np.testing.assert_allclose(q @ np.array(n), off, atol=1e-8)
            assert np.all(p @ np.array(n) <= off + 1e-8)


def test_a_point_inside_the_hull_is_refused():
    cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
    with pytest.raises(ValueError, match="vertex 8 is not a corner"):
        polyhedron(np.vstack([cube, [0.5, 0.5, 0.5]]))
    with pytest.raises(ValueError, match="flat"):
        polyhedron(cube[cube[:, 2] == 0].tolist() + [[0.5, 0.5, 0.0]])


def test_starts_lie_in_the_initial_set_just_above_the_fixture():
    s = load_spatial(PEG3D)
    poses = start_poses(s, 50, seed=3)
    np.testing.assert_array_equal(poses, start_poses(s, 50, seed=3))
    ini = s.initial
    for (lo, hi), col in ((ini.x, 0), (ini.y, 1)):
        assert np.all((lo <= poses[:, col]) & (poses[:, col] <= hi))
    for (lo, hi), col in ((ini.tilt_x_deg, 3), (ini.tilt_y_deg, 4), (ini.yaw_deg, 5)):
        assert np.all((lo <= np.degrees(poses[:, col])) & (np.degrees(poses[:, col]) <= hi))
    for p in poses:
        low = (s.part.array() @ rotation(*p[3:]).T)[:, 2].min() + p[2]
        assert low == pytest.approx(s.fixture_top() + ini.height, rel=REL)


def test_rotation_is_rz_ry_rx():
    r = rotation(0.1, 0.0, 0.0)
    np.testing.assert_allclose(r @ [0, 1, 0], [0, math.cos(0.1), math.sin(0.1)], rtol=REL)
    r = rotation(0.0, 0.2, 0.3)
    np.testing.assert_allclose(r.T @ r, np.eye(3), atol=1e-15)
    np.testing.assert_allclose(r @ [0, 0, 1], [math.cos(0.3) * math.sin(0.2), math.sin(0.3) * math.sin(0.2),
                                               math.cos(0.2)], rtol=REL)


def test_the_planar_loader_refuses_a_spatial_spec_in_one_line(tmp_path, monkeypatch, capsys):
    with pytest.raises(SpecError) as err:
        load_spec(PEG3D)
    assert str(err.value) == (f"{PEG3D}: dimension: is 3 (expected 2 for this command; 3-D specs run with admsel "
                              "solve, admsel verify, admsel simulate --engine mujoco and admsel export --mjcf "
                              "(docs/spatial.md))")
    monkeypatch.chdir(tmp_path)
    for argv in (["bound", str(PEG3D)], ["enumerate", str(PEG3D)], ["sweep", str(ROUND)], ["show", str(ROUND)],
                 ["front", str(ROUND), "--max-condition", "10:100:2"]):
        assert main(argv) == 2, argv
        err_text = capsys.readouterr().err
        assert err_text.count("\n") == 1 and "dimension: is 3" in err_text and "Traceback" not in err_text
    assert not (tmp_path / "results").exists()


def test_a_planar_spec_may_say_dimension_2():
    doc = yaml.safe_load(PEG.read_text())
    plain = parse_spec(copy.deepcopy(doc), "peg")
    doc["dimension"] = 2
    assert parse_spec(doc, "peg") == plain and spec_dimension(doc) == 2
    doc["dimension"] = 4
    with pytest.raises(SpecError, match=r"^peg: dimension: is 4 \(expected 2 \(planar\) or 3 \(spatial\)\)$"):
        parse_spec(doc, "peg")


def _doc():
    return yaml.safe_load(PEG3D.read_text())


def _set(doc, path, value):
    *head, last = path
    node = doc
    for k in head:
        node = node[k]
    if value is KeyError:
        del node[last]
    else:
        node[last] = value
    return doc


BAD = [
    (("dimension",), 2, "dimension: is 2 (expected 3 for a spatial spec)"),
    (("v0",), [0, 0, -1], "v0: is a list (expected a list of 6 numbers)"),
    (("v0",), [0.1, 0, -1, 0, 0, 0], "v0: is [0.1, 0.0, -1.0, 0.0, 0.0, 0.0] (expected [0, 0, vz, 0, 0, 0] with "
     "vz < 0: 3-D specs insert along -z, the axis the misalignment's tilts and offsets are named about)"),
    (("part", "vertices", "B1"), [1, -1], "part.vertices.B1: is a list (expected a list of 3 numbers)"),
    (("part", "vertices", "B1"), [0.0, 0.0, 0.0], "part.vertices: vertex B1 is not a corner of the convex hull "
     "(expected the corners of a convex polyhedron, each once)"),
    (("part", "vertices", "B1"), [1.0, 1.0, -1.5], "part.vertices: repeats a vertex (B1 and B2) (expected distinct "
     "vertices)"),
    (("part", "feature_points", 0), "B9", "part.feature_points[0]: 'B9' is not a part vertex (expected one of "
     "B1, B2, B3, B4, T1, T2, T3, T4)"),
    (("fixture", "pieces", "bottom"), [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]],
     "fixture.pieces.bottom: is flat or degenerate (expected vertices that span a solid)"),
    (("fixture", "pieces", "bottom"), "plate", "fixture.pieces.bottom: is the string 'plate' (expected a list of "
     "[x, y, z] vertices of a convex piece)"),
    (("misalignment", "tilt_x_deg"), 95, "misalignment.tilt_x_deg: is 95 (expected a number in (0, 90))"),
    (("misalignment", "yaw_deg"), KeyError, "misalignment.yaw_deg: is missing (expected a value)"),
    (("misalignment", "lateral_y"), -0.1, "misalignment.lateral_y: is -0.1 (expected a number in [0, 1e+09] "
     "(the largest |error|))"),
    (("initial", "x"), [-0.5, 0.5], "initial.x: [-0.5, 0.5] leaves the misalignment's [-0.11, 0.11] "
     "(expected an interval within misalignment.lateral_x)"),
    (("initial", "tilt_y_deg"), [2, 1], "initial.tilt_y_deg: [2.0, 1.0] is reversed (expected [lo, hi] with "
     "lo <= hi)"),
    (("cut_off",), 3.5, "cut_off: is 3.5 (expected a distance >= 0 short of seating, less than the hole's depth 3)"),
    (("theta_max_deg",), 5, "theta_max_deg: unknown key (expected one of cut_off, description, dimension, fixture, "
     "initial, length_scale, misalignment, name, part, schema_version, v0)"),
]


@pytest.mark.parametrize("path, value, message", BAD, ids=[".".join(map(str, b[0])) for b in BAD])
def test_a_bad_spatial_spec_gives_one_line_naming_the_field(path, value, message):
    with pytest.raises(SpecError) as err:
        parse_spatial(_set(_doc(), path, value), "FILE")
    assert str(err.value) == f"FILE: {message}"


# --------------------------------------------------------------------------------------------
# The lift and the RCC

def _planar_spd(rng):
    g = rng.standard_normal((3, 3))
    a = g @ g.T + 0.2 * np.eye(3)
    a[1, 1] += 3.0 * abs(a[0, 1]) + 3.0 * abs(a[1, 2])  # a strong axial compliance: the lift is SPD
    return a


def test_the_lift_of_the_paper_a_is_spd_and_recovers_it_in_both_sections():
    a = np.array(PAPER_A)
    a6 = lift_planar(a)
    assert np.allclose(a6, a6.T, rtol=0, atol=0) and np.linalg.eigvalsh(a6).min() > 0
    for plane in ("xz", "yz"):
        e = section(plane)
        np.testing.assert_array_equal(e.T @ a6 @ e, a)  # exactly: each entry is copied, signs squared
    assert a6[5, 5] == a[2, 2] and lift_planar(a, yaw=0.7)[5, 5] == 0.7


def test_a_wrench_in_a_section_plane_moves_the_part_in_it_as_the_planar_law():
    rng = np.random.default_rng(7)
    for _ in range(20):
        a = _planar_spd(rng)
        a6 = lift_planar(a)
        assert np.linalg.eigvalsh(a6).min() > 0
        for plane in ("xz", "yz"):
            e = section(plane)
            w = rng.standard_normal(3)
            np.testing.assert_allclose(e.T @ a6 @ (e @ w), a @ w, rtol=1e-12)


def test_the_section_maps_follow_the_right_hand_rule():
    """A planar ccw rotation of the x-z drawing (x toward the insertion axis' up, y) is about -y."""
    e = section("xz")
    omega = e @ np.array([0.0, 0.0, 1.0])
    np.testing.assert_array_equal(omega, [0, 0, 0, 0, -1, 0])
    # x turned toward z by a rotation about -y: (1, 0, 0) x-velocity of a point at z... check with cross products
    w = omega[3:]
    assert np.cross(w, [1.0, 0.0, 0.0]) @ [0, 0, 1] > 0  # a point on +x moves up (+z): ccw in the (x, z) drawing
    w = section("yz")[3:, 2]
    assert np.cross(w, [0.0, 1.0, 0.0]) @ [0, 0, 1] > 0  # a point on +y moves up in the (y, z) drawing


def test_a_lift_that_is_not_positive_definite_is_refused():
    a = np.array([[1.0, 0.9, 0.0], [0.9, 1.0, 0.0], [0.0, 0.0, 1.0]])  # SPD, but 1 < 2 * 0.81
    assert np.linalg.eigvalsh(a).min() > 0
    with pytest.raises(ValueError, match="not positive definite"):
        lift_planar(a)
    with pytest.raises(ValueError, match="symmetric positive definite"):
        lift_planar(-np.eye(3))


def test_the_rcc_is_spd_and_diagonal_about_its_centre():
    c = np.array([0.0, 0.0, -2.0])
    a6 = rcc_spatial(1.0, 0.1, 0.5, 0.3, c[2])
    assert np.linalg.eigvalsh(a6).min() > 0
    # a force at the centre translates the part without turning it
    f = np.array([0.3, -0.2, 0.1])
    twist = a6 @ np.r_[f, np.cross(c, f)]
    np.testing.assert_allclose(twist, np.r_[[0.3, -0.2, 0.05], [0, 0, 0]], atol=1e-15)
    # a moment turns it about the centre: the centre does not move
    m = np.array([0.1, 0.2, 0.3])
    twist = a6 @ np.r_[[0, 0, 0], m]
    w = twist[3:]
    np.testing.assert_allclose(w, [0.01, 0.02, 0.09], rtol=1e-12)
    np.testing.assert_allclose(twist[:3] + np.cross(w, c), 0.0, atol=1e-15)  # the centre's velocity
    np.testing.assert_array_equal(skew([1, 2, 3]) @ [4, 5, 6], np.cross([1, 2, 3], [4, 5, 6]))
    with pytest.raises(ValueError):
        rcc_spatial(1.0, 0.0, 1.0, 1.0, 0.0)


# --------------------------------------------------------------------------------------------
# MuJoCo (the mujoco extra is part of the test extra)

def test_the_scene_realises_the_damper_b_times_v0_minus_v():
    """At zero joint position the actuators' generalized force is ``B (v0 - v)``, B = (c A')^-1 (rel 1e-9)."""
    import mujoco

    from admsel.mujoco_engine import MujocoSettings
    from admsel.spatial.mujoco3d import effective_a6, mjcf_spatial

    s = load_spatial(PEG3D)
    a6 = lift_planar(np.array(PAPER_A))
    st = MujocoSettings()
    m = mujoco.MjModel.from_xml_string(mjcf_spatial(s, a6, 0.3, st, n_parts=2))
    d = mujoco.MjData(m)
    rng = np.random.default_rng(1)
    v = rng.standard_normal(12)
    d.qvel[:] = v
    d.ctrl[:] = np.tile(np.linalg.eigh(a6 / np.trace(a6))[1].T @ np.array(s.v0), 2)
    mujoco.mj_forward(m, d)
    b = np.linalg.inv(effective_a6(a6, st))
    for i in range(2):
        np.testing.assert_allclose(d.qfrc_actuator[6 * i:6 * i + 6], b @ (np.array(s.v0) - v[6 * i:6 * i + 6]),
                                   rtol=1e-9, atol=1e-9 * np.abs(b).max())
    an = a6 / np.trace(a6)  # no eigenvalue below min_eig: A' is A / trace(A), up to rounding
    np.testing.assert_allclose(effective_a6(a6, st), an, rtol=1e-9, atol=1e-12 * np.abs(an).max())


def test_examples_copies_a_3d_spec_and_names_its_next_command(tmp_path, capsys):
    assert main(["examples", "roundpeg3d", "-o", str(tmp_path)]) == 0
    assert "--engine mujoco" in capsys.readouterr().out
    assert load_spatial(tmp_path / "roundpeg3d.yaml").name == "roundpeg3d"


def test_simulate_and_export_a_3d_spec_through_the_cli(tmp_path, capsys):
    import mujoco

    out = tmp_path / "sim.json"
    code = main(["simulate", str(PEG3D), "--A", str(ROOT / "results" / "peg-insertion.json"), "--mu", "0.2",
                 "--engine", "mujoco", "--trials", "2", "-o", str(out)])
    rep = yaml.safe_load(out.read_text())
    assert code == 0 and rep["success_rate"] == 1.0 and rep["dimension"] == 3 and rep["trials"] == 2
    assert rep["A_source"]["lifted"] and np.shape(rep["A"]) == (6, 6) and "outcomes" not in rep
    assert rep["law_residual"]["p50"] < 0.05  # the law is realised within 5% of |v0| in contact
    assert "(3-D)" in capsys.readouterr().out
    xml = tmp_path / "scene.xml"
    assert main(["export", str(PEG3D), "--A", str(ROOT / "results" / "peg-insertion.json"), "--mjcf", str(xml)]) == 0
    m = mujoco.MjModel.from_xml_string(xml.read_text())
    assert (m.nq, m.nu, m.nkey) == (6, 6, 1)


@pytest.mark.parametrize("flags, message", [
    ([], "--engine quasi-static: "),
    (["--engine", "mujoco", "--mu-spread"], "--mu-spread: not for a 3-D spec yet"),
    (["--engine", "mujoco", "--tolerances"], "--tolerances: not for a 3-D spec yet"),
])
def test_what_a_3d_simulate_cannot_do_is_refused_in_one_line(flags, message, tmp_path, capsys):
    out = tmp_path / "sim.json"
    a = tmp_path / "a.json"
    a.write_text("[[1, 0, 0], [0, 1, 0], [0, 0, 1]]")
    assert main(["simulate", str(ROUND), "--A", str(a), "--mu", "0.2", *flags, "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err and not out.exists()


def test_a_6x6_a_file_is_taken_as_it_is_and_a_bad_one_refused(tmp_path):
    from admsel.spatial.api import spatial_matrix

    a6 = rcc_spatial(1.0, 0.1, 0.5, 0.3, -2.0)
    f = tmp_path / "a.yaml"
    f.write_text(yaml.safe_dump({"A": a6.tolist()}))
    got, src = spatial_matrix(f)
    np.testing.assert_array_equal(got, a6)
    assert src == {"file": str(f), "shape": [6, 6], "lifted": False}
    bad = a6.copy()
    bad[0, 1] += 1.0
    f.write_text(yaml.safe_dump({"A": bad.tolist()}))
    with pytest.raises(SpecError, match=r"A: is not symmetric"):
        spatial_matrix(f)
    f.write_text(yaml.safe_dump({"A": (-a6).tolist()}))
    with pytest.raises(SpecError, match=r"A: is not positive definite"):
        spatial_matrix(f)
    f.write_text(yaml.safe_dump({"A": [[1.0, 0.9, 0.0], [0.9, 1.0, 0.0], [0.0, 0.0, 1.0]]}))
    with pytest.raises(SpecError, match=r"A: the lift is not positive definite"):
        spatial_matrix(f)


# --------------------------------------------------------------------------------------------
# The 3-D quasi-static model of one and two point contacts

def _planar_wrench(r, d):
    return np.array([d[0], d[1], r[0] * d[1] - r[1] * d[0]])


PLANAR_NAMES = {"free": "free/free", "slide+": "slide/slide", "slide-": "slide/slide", "stick": "stick/stick"}
OUT_OF_PLANE = np.zeros((6, 3))
OUT_OF_PLANE[[1, 3, 5], [0, 1, 2]] = 1.0  # vy, wx, wz: what the x-z section does not see


@pytest.mark.parametrize("r, n, mu", [
    ((1.0, -1.5), (-1.0, 1.0), 0.0),   # the bottom-right vertex on the right chamfer, frictionless
    ((1.0, -1.5), (-1.0, 1.0), 0.3),
    ((1.0, -1.5), (-1.0, 1.0), 1.5),   # sticks
    ((-1.0, -1.5), (1.0, 1.0), 0.5),   # the bottom-left vertex on the left chamfer
    ((1.0, -1.2), (-1.0, 0.0), 0.4),   # on the right wall: v0 along the wall
    ((-1.0, 1.0), (0.3, -1.0), 0.2),   # an upper vertex pressed from below: the contact opens
])
def test_the_3d_model_gives_the_planar_motions_on_the_extruded_peg(r, n, mu):
    """At zero out-of-plane misalignment a planar vertex-edge contact of the extruded peg is a line contact: two
    point contacts at the edge's ends (y = -1 and 1). With an A that keeps the x-z section's wrenches in it (the
    planar A there, anything SPD out of it), every planar mode (admsel.exact) is a 3-D mode with the same motion,
    and every 3-D mode that stays in the section is a planar one (rel 1e-9)."""
    from admsel.exact import one_point_modes
    from admsel.spatial.quasistatic import two_contact_modes

    e = section("xz")
    for a in (np.array(PAPER_A), _planar_spd(np.random.default_rng(11))):
        a6 = e @ a @ e.T + OUT_OF_PLANE @ np.diag([20.0, 0.5, 0.7]) @ OUT_OF_PLANE.T
        rr, nn = np.array(r), np.array(n) / np.linalg.norm(n)
        tt = np.array([nn[1], -nn[0]])
        v0 = np.array([0.0, -1.0, 0.0])
        planar = [(PLANAR_NAMES[nm], v) for nm, ok, v in one_point_modes(a, v0, _planar_wrench(rr, nn),
                                                                          _planar_wrench(rr, tt), np.array(mu)) if ok]
        ps = [np.array([rr[0], y, rr[1]]) for y in (-1.0, 1.0)]
        ns = [np.array([nn[0], 0.0, nn[1]])] * 2
        spatial = two_contact_modes(a6, e @ v0, ps, ns, mu)
        in_plane = [(m.name, e.T @ m.twist) for m in spatial if np.linalg.norm(OUT_OF_PLANE.T @ m.twist) <= 1e-12]
        assert planar
        for name, v in planar:
            assert any(nm == name and np.allclose(w, v, rtol=1e-9, atol=1e-12) for nm, w in in_plane), (name, v)
        for name, w in in_plane:
            assert any(nm == name and np.allclose(w, v, rtol=1e-9, atol=1e-12) for nm, v in planar), (name, w)


def test_a_sliding_contact_obeys_coulomb_and_maximum_dissipation():
    """Brute force: of every friction force in the cone's disk (2000 samples), the model's dissipates the most."""
    from admsel.spatial.quasistatic import jacobian, one_contact_modes

    rng = np.random.default_rng(5)
    checked = 0
    for _ in range(6):
        g = rng.standard_normal((6, 6))
        a = g @ g.T + 0.3 * np.eye(6)
        n = rng.standard_normal(3)
        n[2] = abs(n[2]) + 0.5
        n /= np.linalg.norm(n)
        p = rng.uniform(-1.5, 1.5, 3)
        v0 = np.array([0.0, 0.0, -1.0, 0.0, 0.0, 0.0])
        mu = float(rng.uniform(0.1, 0.8))
        for m in one_contact_modes(a, v0, p, n, mu):
            u = jacobian(p) @ m.twist
            f = m.forces[0]
            fn = f @ n
            np.testing.assert_allclose(m.twist, v0 + a @ jacobian(p).T @ f, rtol=1e-12, atol=1e-12)
            if m.name == "slide":
                checked += 1
                ut, ft = u - (u @ n) * n, f - fn * n
                assert abs(u @ n) <= 1e-9 * np.linalg.norm(u) and fn > 0
                assert np.linalg.norm(ft) == pytest.approx(mu * fn, rel=1e-9)
                e1 = np.cross(n, [1.0, 0.0, 0.0])
                e1 /= np.linalg.norm(e1)
                e2 = np.cross(n, e1)
                ang = rng.uniform(0, 2 * np.pi, 2000)
                rad = mu * fn * np.sqrt(rng.uniform(0, 1, 2000))
                disk = rad[:, None] * (np.cos(ang)[:, None] * e1 + np.sin(ang)[:, None] * e2)
                assert np.all(disk @ ut >= ft @ ut - 1e-12)
            elif m.name == "stick":
                np.testing.assert_allclose(u, 0.0, atol=1e-12)
                assert np.linalg.norm(f - fn * n) <= mu * fn
            else:
                assert m.name == "free" and n @ u >= 0
    assert checked >= 3


def test_two_contacts_sticking_pivot_about_the_line_through_them():
    from admsel.spatial.quasistatic import jacobian, two_contact_modes

    a6 = lift_planar(np.array(PAPER_A))
    ps = [np.array([1.0, -1.0, -1.5]), np.array([1.0, 1.0, -1.5])]
    ns = [np.array([-1.0, 0.0, 1.0]) / math.sqrt(2)] * 2
    modes = {m.name: m for m in two_contact_modes(a6, np.array([0, 0, -1.0, 0, 0, 0]), ps, ns, 2.0)}
    assert "stick/stick" in modes
    m = modes["stick/stick"]
    for p in ps:
        np.testing.assert_allclose(jacobian(p) @ m.twist, 0.0, atol=1e-12)
    w = m.twist[3:]
    assert np.linalg.norm(np.cross(w, ps[1] - ps[0])) <= 1e-12 * max(np.linalg.norm(w), 1.0)  # about that line
