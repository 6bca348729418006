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
from admsel import exact, tolerances
from admsel.conditions import AFFINE_FAMILIES, solved_rows
from admsel.enumerate import expand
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
    return admsel.load(SPEC).solve(2)


@pytest.mark.slow
def test_the_certificate_holds_inside_the_box_by_brute_force(solved, box):
    """Wherever the sufficient conditions hold (the toleranced optimum at its mu_M), eq. (7) holds at geometries
    drawn inside the box, each with the states its part reaches there and with the union's (sampled densely)."""
    assert solved.status == "optimal" and solved.get("tolerances") is not None
    a, mu = np.array(solved["A_normalized"]), solved.mu_M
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


def test_a_box_is_refused_by_the_insertion_and_printed_guarantees():
    p = admsel.load(SPEC)
    with pytest.raises(admsel.UsageError, match="not certified yet"):
        p.solve(1, guarantee="insertion")
    with pytest.raises(admsel.UsageError, match="not with --conditions printed"):
        p.solve(1, guarantee=admsel.Printed())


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
