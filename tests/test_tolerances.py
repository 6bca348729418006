"""Tolerances (issue 20): the box of geometries, the affine claim the certificate rests on, and brute force.

The certificate over a tolerance box imposes the Proposition 1 and 2 rows at the box's corners only,
because for fixture groups that translate whole edges those rows are affine in the offsets (and every
other row does not depend on them): :mod:`admsel.tolerances`. These tests check that claim on the
rows themselves, and the certificate against the exact eq. (7) sampled at geometries *inside* the box.
"""

import copy
import json
import subprocess
import sys

import numpy as np
import pytest
import yaml

import admsel
from admsel import exact, insertion, tolerances
from admsel.conditions import AFFINE_FAMILIES, solved_rows
from admsel.enumerate import expand
from admsel.geometry import two_point_pose
from admsel.initial import corner_boxes, landing_problems
from admsel.insertion.tube import origin_height_at, two_point_cut
from admsel.pipeline import geometry_spec
from admsel.spec import load_spec, parse_spec
from problems import ROOT

SPEC = ROOT / "problems" / "peg-tolerances.yaml"


@pytest.fixture(scope="module")
def box():
    return expand(load_spec(SPEC))


def _unscaled(blocks, families):
    return {lab: b.coeffs[i] * b.scale[i] for b in blocks if b.family in families for i, lab in enumerate(b.labels)}


def test_corners_and_geometries():
    spec = load_spec(SPEC)
    cs = tolerances.corners(spec)
    assert len(cs) == 4 and ((-0.02, 0.0), (-0.02, 0.0)) in cs and ((0.02, 0.0), (0.02, 0.0)) in cs
    g = tolerances.at(spec, cs[0])
    assert g.fixture_vertices["RB"] == pytest.approx((1.08, -1.5), rel=1e-12) and not g.tolerances
    assert g.fixture_vertices["LB"] == pytest.approx((-1.12, -1.5), rel=1e-12)
    assert len(tolerances.verify_geometries(spec)) == 9  # a 3-point grid of the two ranges, the nominal at its centre
    assert tolerances.certificate_scope(spec) == []


def test_the_rows_of_propositions_1_and_2_are_affine_in_the_offsets(box):
    """At the centre of the box every Proposition 1-2 row (unscaled) is the mean of its four corner rows,
    and at a random point the bilinear interpolation of them is exact (to 1e-9 relative): the rows are
    affine, so negative at the corners means negative on the whole box. The other families do not move."""
    corner_rows = [_unscaled(solved_rows(tolerances.at(box, c))[0], AFFINE_FAMILIES) for c in tolerances.corners(box)]
    rng = np.random.default_rng(7)
    for u in ([0.5, 0.5], rng.random(2)):
        inner = _unscaled(solved_rows(tolerances.at(box, tolerances.offsets_at(box, u)))[0], AFFINE_FAMILIES)
        assert inner.keys() == corner_rows[0].keys() and len(inner) > 400
        w = [(1 - u[0]) * (1 - u[1]), (1 - u[0]) * u[1], u[0] * (1 - u[1]), u[0] * u[1]]  # corners() order
        for lab, row in inner.items():
            interp = sum(wk * ck[lab] for wk, ck in zip(w, corner_rows))
            assert np.allclose(row, interp, rtol=1e-9, atol=1e-9 * np.max(np.abs(row))), lab
    other = [_unscaled(solved_rows(tolerances.at(box, c))[0], ("prop3", "cond8", "slide")) for c in
             tolerances.corners(box)]
    for lab, row in other[0].items():
        assert np.allclose(other[3][lab], row, rtol=1e-9, atol=1e-12), lab


def test_the_rows_over_the_box_are_the_corners_prop_rows_and_the_rest_once(box):
    blocks = solved_rows(box)[0]
    fam = {}
    for b in blocks:
        fam[b.family] = fam.get(b.family, 0) + len(b.labels)
    nominal = {}
    for b in solved_rows(tolerances.at(box, tolerances.nominal(box)))[0]:
        nominal[b.family] = nominal.get(b.family, 0) + len(b.labels)
    assert fam["prop2"] == 4 * nominal["prop2"] and fam["prop3"] == nominal["prop3"]
    assert fam["cond8"] == nominal["cond8"] and fam["slide"] == nominal["slide"]


@pytest.fixture(scope="module")
def solved():
    """The committed optimum over the box (`make results`: results/peg-tolerances.json), as a solve result."""
    return json.loads((ROOT / "results" / "peg-tolerances.json").read_text())


@pytest.mark.slow
def test_the_certificate_holds_inside_the_box_by_brute_force(solved, box):
    """Wherever the sufficient conditions hold (the toleranced optimum at its mu_M), eq. (7) holds at geometries
    drawn inside the box, each with the states its part reaches there and with the union's (sampled densely)."""
    assert solved["status"] == "optimal" and solved.get("tolerances") is not None
    a, mu = np.array(solved["A_normalized"]), solved["mu_M"]
    for offsets in tolerances.interior(box, 3, seed=11):
        for spec in (geometry_spec(box, offsets), tolerances.at(box, offsets)):
            res = exact.check_all(spec, a, mu, 31, 31, 7, model="sliding")
            assert all(r.violations == 0 for r in res), (tolerances.describe(box, offsets), spec.states)


@pytest.mark.slow
def test_the_nominal_rigid_optimum_jams_inside_the_box(tmp_path):
    """The --no-jam optimum of the nominal drawing fails the rigid check at its own mu_M at some geometry of the
    box (a wall moved by 0.02), never at the nominal one, where its certificate holds (verify exit 1)."""
    nominal = yaml.safe_load(SPEC.read_text())
    nominal.pop("tolerances")
    nom_spec = tmp_path / "nominal.yaml"
    nom_spec.write_text(yaml.safe_dump(nominal))
    run = [sys.executable, "-m", "admsel.cli"]
    rep = tmp_path / "n.json"
    res = subprocess.run(run + ["solve", str(nom_spec), "--no-jam", "--starts", "1", "-o", str(rep), "--quiet"],
                         capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    mu = json.loads(rep.read_text())["mu_M"]
    res = subprocess.run(run + ["verify", str(SPEC), "--A", str(rep), "--mu", repr(mu), "--model", "rigid",
                                "--grid", "17,17,5", "-o", str(tmp_path / "v.json"), "--quiet"],
                         capture_output=True, text=True)
    assert res.returncode == 1, res.stderr
    v = json.loads((tmp_path / "v.json").read_text())
    assert len(v["geometries"]) == 9 and not v["passed"]
    failing = [g for g in v["geometries"] if not g["passed"]]
    assert failing and all(g["geometry"] != "nominal" for g in failing)
    assert v["geometries"][v["worst_geometry"]] in failing


def _with(doc_tolerances, contact_states="auto"):
    doc = yaml.safe_load(SPEC.read_text())
    doc["tolerances"] = doc_tolerances
    doc["contact_states"] = contact_states
    return doc


@pytest.mark.parametrize("tol, words", [
    ([{"name": "side", "vertices": ["B1", "B2"], "dx": [0.0, 0.01]}], "moves some part vertices but not all"),
    ([{"name": "chamfer", "vertices": ["TR"], "dx": [0.0, 0.03]}], "moves one end of the fixture edge right_chamfer"),
])
def test_a_box_outside_the_certificate_is_refused_naming_why(tol, words):
    p = admsel.from_document(_with(tol), "<box>")
    with pytest.raises(admsel.SpecError, match=words):
        p.solve(1)


def test_hand_written_states_are_refused_with_a_box():
    doc = _with(yaml.safe_load(SPEC.read_text())["tolerances"])
    peg = yaml.safe_load((ROOT / "problems" / "peg.yaml").read_text())
    doc["contact_states"] = peg["contact_states"]
    doc["options"] = peg["options"]
    with pytest.raises(admsel.SpecError, match="contact_states: are written by hand"):
        admsel.from_document(doc, "<hand>").solve(1)


def test_a_box_is_refused_by_the_printed_guarantee_and_a_part_shape_by_the_insertion():
    p = admsel.load(SPEC)
    with pytest.raises(admsel.UsageError, match="not with --conditions printed"):
        p.solve(1, guarantee=admsel.Printed())
    shape = admsel.from_document(_with([{"name": "tip", "vertices": ["B1", "B4"], "dy": [-0.01, 0.01]}]), "<tip>")
    with pytest.raises(admsel.SpecError, match=r"tolerances\[0\] \(tip\) moves some part vertices but not all"):
        shape.solve(1, guarantee="insertion")


# --------------------------------------------------------------------------------------------
# The whole-insertion guarantee over the box (docs/insertion.md, "Over a tolerance box"): every row is
# independent of the offsets at a fixed configuration; what moves with them is bounded by its extremes
# over the corners. These tests check each bound against geometries drawn inside the box.


@pytest.fixture(scope="module")
def cert():
    return insertion.prepare(load_spec(SPEC))


def test_the_origin_heights_over_the_box_lie_between_the_corners(cert):
    """At every sampled configuration of every state the origin height of an interior geometry lies between the
    corners' (it is affine in the offsets), and the one-point sub-boxes' bounds contain it."""
    corner = insertion.box_heights(cert.enumerated).reshape(4, -1)
    rng = np.random.default_rng(3)
    for offsets in tolerances.interior(cert.spec, 3, seed=5):
        inner = insertion.box_heights(tolerances.at(cert.enumerated, offsets))
        tol = 1e-12 * (1.0 + np.abs(corner).max())
        assert np.all(inner >= corner.min(axis=0) - tol) and np.all(inner <= corner.max(axis=0) + tol)
        g = tolerances.at(cert.spec, offsets)
        for st in cert.spec.states:
            if len(st.contacts) != 1:
                continue
            con = g.contact(st, st.contacts[0])
            for _tag, tb, dbs, _slope in insertion.classify_boxes(cert.spec, st, cert.tube,
                                                                  [("t", st.theta, [st.contacts[0].delta])]):
                lo, hi = insertion.box_height_bounds(cert.spec, st, tb, dbs[0])
                th, de = rng.uniform(*tb, 50), rng.uniform(*dbs[0], 50)
                h = origin_height_at(g, con, th, de)
                assert np.all(h >= lo - tol) and np.all(h <= hi + tol), st.name


def test_the_two_point_curves_of_interior_geometries_stay_in_what_is_certified(cert):
    """An interior geometry's two-point curve: its tube crossings lie in the crossing bands the rate check covers,
    its part inside the tube within the certified theta range, and its deltas inside the no-jam pieces' ranges."""
    two = [st for st in cert.spec.states if len(st.contacts) == 2]
    assert len(two) == 2
    pieces = insertion.nojam_pieces(cert.spec, cert.spec.insertion.nojam_pieces)
    for offsets in tolerances.interior(cert.spec, 4, seed=9):
        g = tolerances.at(cert.spec, offsets)
        for st in two:
            bands = insertion.crossing_bands(cert.spec, st, cert.tube)
            lo, hi, crossings = two_point_cut(g, st, cert.tube)
            assert crossings and all(any(a - 1e-9 <= t <= b + 1e-9 for a, b in bands) for t in crossings)
            assert st.theta[0] - 1e-9 <= lo and hi <= st.theta[1] + 1e-9
            c1, c2 = (g.contact(st, c) for c in st.contacts)
            for pc in (p for p in pieces if p.label.startswith(st.name + "|")):
                for t in np.linspace(*pc.theta, 23):
                    _, d1, d2 = two_point_pose(c1, c2, float(t))
                    assert pc.deltas[0][0] <= d1 <= pc.deltas[0][1] and pc.deltas[1][0] <= d2 <= pc.deltas[1][1]


def test_the_initial_set_lands_on_a_state_at_interior_geometries(cert):
    """The landing is checked at a 3-point grid of the box; geometries between the grid's land covered too."""
    for offsets in tolerances.interior(cert.spec, 3, seed=13):
        g = tolerances.at(cert.enumerated, offsets)
        assert landing_problems(tolerances.at(load_spec(SPEC), offsets), cert.initial,
                                corners=corner_boxes(g)) == []


@pytest.mark.slow
def test_the_insertion_certificate_holds_inside_the_box():
    """The committed insertion optimum over the box (`make results`: results/peg-tolerances-insertion.json, written
    by this code) passes the rigid insertion check at interior geometries, each with its own states and the
    certified tube (sampled), and its report names the box and its check covers every corner."""
    r = json.loads((ROOT / "results" / "peg-tolerances-insertion.json").read_text())
    assert r["status"] == "optimal" and r["tolerances"]["covers"].startswith("every geometry of the box")
    assert r["exact_check"]["passed"] and {f"(g{k})" for k in range(4)} <= {st["state"][-4:] for st in
                                                                            r["exact_check"]["states"]}
    a = np.array(r["A_normalized"])
    knots = tuple((k["depth"], k["theta_deg"]) for k in r["certified_set"]["tube"]["knots"])
    g = admsel.Insertion(r["insertion"]["tilt_max_deg"], "tube", knots)
    box = load_spec(SPEC)
    for offsets in tolerances.interior(box, 2, seed=17):
        v = g.verify(geometry_spec(box, offsets), a, r["mu_M"], model=None, grid=(17, 17, 5), largest_mu=False)
        assert v["passed"] and v["samples"] > 10000, tolerances.describe(box, offsets)


def test_a_zero_box_is_the_nominal_drawing():
    """A box of zero width: one corner, the nominal geometry; the same rows as without the block."""
    doc = _with([{"name": "w", "vertices": ["RB", "RC", "TR"]}])
    spec = expand(parse_spec(doc, "<zero>"))
    assert tolerances.corners(spec) == [((0.0, 0.0),)]
    plain = copy.deepcopy(doc)
    plain.pop("tolerances")
    a = _unscaled(solved_rows(spec)[0], ("prop2", "prop3", "cond8", "slide"))
    b = _unscaled(solved_rows(expand(parse_spec(plain, "<plain>")))[0], ("prop2", "prop3", "cond8", "slide"))
    assert {k.replace("g0|", "|") for k in a} == set(b)


# --------------------------------------------------------------------------------------------
# Edge offsets ({name, edge, offset}): a chamfer made wider or narrower at its angle


CHAMFER = ROOT / "problems" / "peg-tolerances-chamfer.yaml"


def test_an_edge_offset_moves_a_chamfer_along_its_normal_at_its_angle():
    """At every corner the chamfers keep their 45 degrees and are 0.25 +- 0.05 long, the walls stay vertical (they
    stretch), and nothing turns: the box is inside what the certificate covers."""
    spec = load_spec(CHAMFER)
    assert tolerances.certificate_scope(spec) == [] and len(tolerances.corners(spec)) == 16
    lengths = set()
    for g in tolerances.corner_specs(spec):
        f = g.fixture_vertices
        for a, b in (("TL", "LC"), ("RC", "TR")):
            d = np.subtract(f[b], f[a])
            assert abs(abs(d[0]) - abs(d[1])) < 1e-12  # 45 degrees
            lengths.add(round(float(np.hypot(*d)), 9))
        assert f["LC"][0] == pytest.approx(f["LB"][0], abs=1e-12) and f["RC"][0] == pytest.approx(f["RB"][0], abs=1e-12)
        assert f["TL"][1] == pytest.approx(1.5, abs=1e-12) and f["TR"][1] == pytest.approx(1.5, abs=1e-12)
    assert lengths == {0.2, 0.3}
    turned = yaml.safe_load(CHAMFER.read_text())
    turned["tolerances"].append({"name": "tip", "vertices": ["TR"], "dy": [0.0, 0.01]})  # TR alone: the chamfer turns
    turned["tolerances"][0]["vertices"] = ["RB", "RC"]
    why = tolerances.certificate_scope(parse_spec(turned, "<turned>"))
    assert any("right_chamfer across it" in w for w in why)


def test_the_rows_of_propositions_1_and_2_are_affine_in_an_edge_offset():
    """One chamfer's offset alone: at a random offset every Proposition 1-2 row is the interpolation of its two
    corner rows (to 1e-9 relative), as for a translation."""
    doc = yaml.safe_load(CHAMFER.read_text())
    doc["tolerances"] = [doc["tolerances"][2]]  # left_chamfer
    spec = expand(parse_spec(doc, "<chamfer>"))
    lo, hi = (_unscaled(solved_rows(tolerances.at(spec, c))[0], AFFINE_FAMILIES) for c in tolerances.corners(spec))
    u = float(np.random.default_rng(5).random())
    inner = _unscaled(solved_rows(tolerances.at(spec, tolerances.offsets_at(spec, [u])))[0], AFFINE_FAMILIES)
    assert inner.keys() == lo.keys() and len(inner) > 400
    moved = 0
    for lab, row in inner.items():
        interp = (1 - u) * lo[lab] + u * hi[lab]
        assert np.allclose(row, interp, rtol=1e-9, atol=1e-9 * np.abs(interp).max()), lab
        moved += not np.allclose(lo[lab], hi[lab], rtol=1e-9, atol=1e-12)
    assert moved > 0  # the offset does move them
