"""Grip offsets (issue 20): the part translated in the gripper is a change of the body frame (:mod:`admsel.grip`).

The certificate over a grip box rests on one identity: the spec at a grip offset ``o`` (every part vertex moved
by ``o``, :func:`admsel.tolerances.at`) has the rows of the part's frame at ``A' = T(o) A T(o)^T``. These tests
check it on the wrenches, error vectors and motions themselves and on every row, the Bernstein rows over the box
against the rows at offsets inside it, and the certified A against the exact eq. (7) at interior offsets.
"""

import dataclasses

import numpy as np
import pytest
import yaml

import admsel
from admsel import exact, grip, insertion, mechanics, tolerances
from admsel.conditions import build_rows, solved_rows
from admsel.enumerate import expand
from admsel.geometry import error_line_vectors, wrenches
from admsel.guarantee.insertion import with_default_condition
from admsel.pipeline import geometry_spec
from admsel.rows import z_of
from problems import ROOT

SPEC = ROOT / "problems" / "peg-grip.yaml"
GRIP = {"name": "grip", "vertices": ["B1", "B2", "B3", "B4"], "dx": [-0.01, 0.01], "dy": [-0.01, 0.01]}


def _doc(tol):
    doc = yaml.safe_load(SPEC.read_text())
    doc["tolerances"] = tol
    return doc


@pytest.fixture(scope="module")
def grip_only():
    """The peg with a grip box in both dx and dy and nominal walls, its states enumerated over the box."""
    return expand(admsel.from_document(_doc([GRIP]), "<grip>").spec)


@pytest.fixture(scope="module")
def mixed():
    return expand(admsel.load(SPEC).spec)


def _unscaled(blocks):
    return {lab: b.coeffs[i] * b.scale[i] for b in blocks for i, lab in enumerate(b.labels)}


def _spd(rng):
    m = rng.normal(size=(3, 3))
    return m @ m.T + 0.1 * np.eye(3)


def test_a_grip_geometry_keeps_the_part_mated_in_the_fixture(grip_only):
    """At a grip offset the part and the fixture move together (the gripper's frame): every feature point keeps
    its place relative to every fixture vertex, so the part is mated where the fixture puts it."""
    o = (0.007, -0.004)
    g, n = tolerances.at(grip_only, (o,)), tolerances.at(grip_only, ((0.0, 0.0),))
    assert g.part_vertices["B1"] == pytest.approx((1.007, -1.504), rel=1e-12)
    for f in n.fixture_vertices:
        rel = np.subtract(g.fixture_vertices[f], g.features()) - np.subtract(n.fixture_vertices[f], n.features())
        assert np.max(np.abs(rel)) < 1e-12


def test_the_frame_change_on_wrenches_error_vectors_and_motions(grip_only):
    """For every contact of every state at random (theta, delta): the wrenches and error line vectors of the
    geometry at ``o`` are ``T^T`` times those of the part's frame, and the constrained motion (7) of A there is
    ``T^-1`` times the motion of ``A' = T A T^T`` in the part's frame (to 1e-9 relative)."""
    rng = np.random.default_rng(3)
    nom = tolerances.at(grip_only, ((0.0, 0.0),))
    for _ in range(3):
        o = tuple(rng.uniform(-0.01, 0.01, 2))
        g = tolerances.at(grip_only, (o,))
        t = grip.twist_map(o)
        a = _spd(rng)
        for st in grip_only.states:
            th = rng.uniform(*st.theta)
            wp, wg = [], []
            for c in st.contacts:
                de = rng.uniform(*c.delta)
                cp, cg = nom.contact(st, c), g.contact(st, c)
                (np_, tp, _), (ng, tg, _) = wrenches(cp, th, de), wrenches(cg, th, de)
                for x, y in ((np_, ng), (tp, tg)):
                    assert np.allclose(t.T @ x, y, rtol=1e-9, atol=1e-12)
                dp, dg = error_line_vectors(cp, th, de, nom.features()), error_line_vectors(cg, th, de, g.features())
                assert np.allclose(dp @ t, dg, rtol=1e-9, atol=1e-12)
                wp.append((np_, tp))
                wg.append((ng, tg))
            mu = rng.uniform(0.0, 1.0, len(wp))
            vp, _, _ = mechanics.constrained_motion(t @ a @ t.T, np.array(nom.v0), np.array([w[0] for w in wp]),
                                                    np.array([w[1] for w in wp]), mu)
            vg, _, _ = mechanics.constrained_motion(a, np.array(g.v0), np.array([w[0] for w in wg]),
                                                    np.array([w[1] for w in wg]), mu)
            assert np.allclose(t @ vg, vp, rtol=1e-9, atol=1e-12 * np.max(np.abs(vp)))


def test_the_rows_at_a_grip_offset_are_the_part_frame_rows_at_the_transformed_admittance(grip_only):
    """Every row of the spec built at a random grip offset equals the part frame's row composed with ``z_map(o)``
    (unscaled, 1e-9 relative to the row's largest coefficient)."""
    rng = np.random.default_rng(5)
    nom = _unscaled(build_rows(tolerances.at(grip_only, ((0.0, 0.0),)))[0])
    for _ in range(2):
        o = tuple(rng.uniform(-0.01, 0.01, 2))
        moved = _unscaled(build_rows(tolerances.at(grip_only, (o,)))[0])
        assert moved.keys() == nom.keys() and len(moved) > 500
        m = grip.z_map(o)
        for lab, row in moved.items():
            assert np.max(np.abs(nom[lab] @ m - row)) <= 1e-9 * np.max(np.abs(row)), lab


def test_the_lin_map_is_the_congruence():
    rng = np.random.default_rng(9)
    a, o, mu = _spd(rng), rng.normal(size=2), 0.7
    t = grip.twist_map(o)
    want = z_of(t @ a @ t.T, mu)
    assert np.allclose(grip.z_map(o) @ z_of(a, mu), want, rtol=1e-12, atol=1e-12 * np.max(np.abs(want)))


def test_the_grip_rows_enclose_the_rows_at_every_offset_of_the_box(grip_only):
    """For a random A, each row's Bernstein coefficients over the grip box are at least its value at any offset
    inside (the enclosure), and the corner coefficients are its values at the box's corners (1e-9 relative)."""
    rng = np.random.default_rng(13)
    a, mu = _spd(rng), 0.6
    z = z_of(a, mu)
    boxed = solved_rows(grip_only)[0]
    nom = {lab: row for lab, row in _unscaled(build_rows(tolerances.at(grip_only, ((0.0, 0.0),)))[0]).items()}
    top = {}
    corner = {}
    for b in boxed:
        vals = (b.coeffs * b.scale[:, None]) @ z
        for lab, v in zip(b.labels, vals):
            f = lab.split("|")
            base, bern = f[3].split("o:")
            f[3] = base.removesuffix("g0")  # the one corner of a box without fixture groups
            key = "|".join(f)
            top[key] = max(top.get(key, -np.inf), v)
            corner.setdefault(key, {})[bern] = v
    assert top.keys() <= nom.keys() and len(top) > 500
    deg = {k: 4 if np.any(nom[k][12:]) else 2 for k in corner}  # rows quadratic in a are of degree 4 in o
    for o in [(-0.01, -0.01), (0.01, 0.01), (-0.01, 0.01)] + [tuple(rng.uniform(-0.01, 0.01, 2)) for _ in range(20)]:
        zo = grip.z_map(o) @ z
        for key, t in top.items():
            v = nom[key] @ zo
            assert v <= t + 1e-9 * max(abs(t), abs(v)), (key, o)
            if abs(o[0]) == 0.01 and abs(o[1]) == 0.01:
                i, j = (0 if x < 0 else deg[key] for x in o)
                c = corner[key].get(f"b{i},b{j}")
                if c is not None:  # a duplicate row may have been dropped
                    assert c == pytest.approx(v, rel=1e-9, abs=1e-12)


def test_the_mixed_box_is_the_walls_corners_times_the_grip_box(mixed):
    """The walls + grip box: the grip's end coefficient at walls corner k is the row of the geometry (corner k,
    grip at its end); the states are those of the walls-only box (a grip offset translates everything)."""
    walls = expand(admsel.load(ROOT / "problems" / "peg-tolerances.yaml").spec)
    assert [s.name for s in mixed.states] == [s.name for s in walls.states]
    for s, w in zip(mixed.states, walls.states):
        assert s.theta == pytest.approx(w.theta, rel=1e-12) and [c.delta for c in s.contacts] == [c.delta for c
                                                                                                  in w.contacts]
    boxed = _unscaled(solved_rows(mixed)[0])
    k, corner = 2, tolerances.corners(walls)[2]
    for end, dy in ((0, -0.01), (2, 0.01)):  # the Proposition 1-2 rows are of degree 2 in dy
        at_end = _unscaled(build_rows(tolerances.at(mixed, corner + ((0.0, dy),)))[0])
        n = 0
        for lab, row in at_end.items():
            f = lab.split("|")
            if f[0] not in ("prop1", "prop2"):
                continue
            f[3] += f"g{k}o:b{end}"
            got = boxed.get("|".join(f))
            if got is not None:
                n += 1
                assert np.max(np.abs(got - row)) <= 1e-9 * np.max(np.abs(row)), lab
        assert n > 100


def test_a_grip_box_is_covered_and_a_turning_v0_is_refused():
    assert tolerances.certificate_scope(admsel.load(SPEC).spec) == []
    doc = _doc([GRIP])
    doc["v0"] = [0.0, -1.0, 0.1]
    with pytest.raises(admsel.SpecError) as err:
        admsel.from_document(doc, "<turning>").solve(1)
    assert str(err.value) == (
        "<turning>: tolerances: tolerances[0] (grip) offsets the part in the gripper while v0 turns (v0[2] = 0.1): "
        "the nominal twist about the part's origin then moves with the offset (expected fixture groups that "
        "translate whole edges and a grip group of every part vertex, for a certificate (admsel verify and admsel "
        "simulate --tolerances sample any tolerance box))")


@pytest.mark.slow
def test_the_grip_certificate_holds_inside_the_box_by_brute_force(mixed):
    """The walls + grip optimum at its mu_M passes the exact eq. (7) check at geometries drawn inside the box,
    each with the states its part reaches there and with the union's (sampled densely)."""
    solved = admsel.load(SPEC).solve(2)
    assert solved.status == "optimal" and len(solved["tolerances"]["corners"]) == 8
    a, mu = np.array(solved["A_normalized"]), solved.mu_M
    for offsets in tolerances.interior(mixed, 3, seed=17):
        for spec in (geometry_spec(mixed, offsets), tolerances.at(mixed, offsets)):
            res = exact.check_all(spec, a, mu, 31, 31, 7, model="sliding")
            assert all(r.violations == 0 for r in res), (tolerances.describe(mixed, offsets), spec.states)


def test_the_spec_at_a_grip_offset_is_the_nominal_one_translated(grip_only):
    """The grip moves the frames, not the geometry: the spec at an offset is the nominal spec with every vertex
    translated by it."""
    o = (-0.003, 0.009)
    g, n = tolerances.at(grip_only, (o,)), tolerances.at(grip_only, ((0.0, 0.0),))
    moved = dataclasses.replace(n, part_vertices={k: (x + o[0], y + o[1]) for k, (x, y) in n.part_vertices.items()},
                                fixture_vertices={k: (x + o[0], y + o[1]) for k, (x, y) in n.fixture_vertices.items()})
    assert g == moved


def test_a_grip_box_under_a_force_limit_is_refused():
    """The force cones are built at the part's frame with the gripper's trace(A): not carried over the grip box."""
    p = admsel.load(SPEC).with_device(max_force=50.0)
    with pytest.raises(admsel.SpecError, match=r"tolerances\[2\] \(grip\) offsets the part in the gripper under a "
                                               r"force limit \(device.max_force, --max-force\)"):
        p.solve(1)


def test_walls_chamfers_and_grip_in_one_box_are_covered_and_move_together():
    """problems/peg-tolerances-all.yaml: the edge offsets of the chamfers and the grip mix (covered, 32 corners),
    and at every corner the geometry is the fixture corner's (grip 0) translated by the grip offset, part and
    fixture alike (the grip a change of frame at every fixture corner, docs/conditions.md section 8.1)."""
    spec = admsel.load(ROOT / "problems" / "peg-tolerances-all.yaml").spec
    assert tolerances.certificate_scope(spec) == [] and grip.grip_entries(spec) == [4]
    corners = tolerances.corners(spec)
    assert len(corners) == 32
    for c in corners:
        g, f = tolerances.at(spec, c), tolerances.at(spec, c[:4] + ((0.0, 0.0),))
        o = c[4]
        for name, got in (*g.part_vertices.items(), *g.fixture_vertices.items()):
            ref = f.part_vertices.get(name, f.fixture_vertices.get(name))
            assert got == pytest.approx((ref[0] + o[0], ref[1] + o[1]), abs=1e-12), (c, name)
    left = tolerances.at(spec, ((0.0, 0.0), (0.0, 0.0), (0.025, 0.0), (0.0, 0.0), (0.0, 0.01)))
    d = np.subtract(left.fixture_vertices["LC"], left.fixture_vertices["TL"])
    assert np.hypot(*d) == pytest.approx(0.25 - 2 * 0.025, rel=1e-9)  # a shorter chamfer, grip or not


def test_the_gripper_cone_at_any_offset_is_spanned_by_its_corners_generators(grip_only):
    """The no-jam pieces over a grip box (:func:`admsel.grip.grip_generators`): the gripper's generator ``T(o)^T g``
    at an offset inside the box is the bilinear blend (weights >= 0) of the generators at the box's four corners,
    so a Farkas certificate against the corners' excludes a jam at every offset."""
    rng = np.random.default_rng(5)
    gens = rng.normal(size=(4, 3, 2))
    corners = grip.grip_corners(grip_only)
    assert corners == [(-0.01, -0.01), (-0.01, 0.01), (0.01, -0.01), (0.01, 0.01)]
    stacked = grip.grip_generators(grip_only, gens).reshape(len(corners), 4, 3, 2)
    for c, o in enumerate(corners):
        t = grip.twist_map(o)
        for n in range(4):
            for k in range(2):
                np.testing.assert_allclose(stacked[c, n, :, k], t.T @ gens[n, :, k], rtol=1e-12, atol=1e-15)
    subs = grip.grip_sub_boxes(grip_only)
    assert len(subs) == grip.NOJAM_SPLITS**2 and all(len(s) == 4 for s in subs)
    lo = sorted({s[0] for s in subs})  # the sub-boxes tile the box: their low corners on a regular grid
    assert lo == [(x, y) for x in np.linspace(-0.01, 0.01, grip.NOJAM_SPLITS + 1)[:-1]
                  for y in np.linspace(-0.01, 0.01, grip.NOJAM_SPLITS + 1)[:-1]]
    for _ in range(20):
        u, v = rng.random(2)
        o = (-0.01 + 0.02 * u, -0.01 + 0.02 * v)
        w = np.array([(1 - u) * (1 - v), (1 - u) * v, u * (1 - v), u * v])
        t = grip.twist_map(o)
        for n in range(4):
            for k in range(2):
                np.testing.assert_allclose(w @ stacked[:, n, :, k], t.T @ gens[n, :, k], rtol=1e-10, atol=1e-14)


@pytest.mark.slow
def test_the_grip_insertion_certificate_holds_at_offsets_inside_the_box():
    """``--guarantee insertion`` over the walls + grip box: optimal, its sampled check run at both grip corners, and
    its A in the part's frame at grip offsets drawn inside the box (``T(o) A T(o)^T``) passes the exact insertion
    check (every contact mode, rigid) of the certified set at every corner of the walls' box."""
    solved = admsel.load(SPEC).solve(1, guarantee="insertion")
    assert solved.status == "optimal" and "grip offset as a change of frame" in solved["tolerances"]["covers"]
    states = [s["state"] for s in solved["exact_check"]["states"]]
    assert any("grip +0,-0.01" in s for s in states) and any("grip +0,+0.01" in s for s in states)
    a, mu = np.array(solved["A_normalized"]), solved.mu_M
    cert = insertion.prepare(with_default_condition(grip.frame_spec(admsel.load(SPEC).spec)))
    rng = np.random.default_rng(3)
    for dy in rng.uniform(-0.01, 0.01, 3):
        t = grip.twist_map((0.0, dy))
        for sp in insertion.corner_sets(cert):
            got = insertion.check_insertion(sp, cert.funnel, t @ a @ t.T, mu, 21, 21, 5)
            assert all(r.violations == 0 for r in got), (dy, [r.state for r in got if r.violations])
