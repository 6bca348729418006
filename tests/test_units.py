"""Units: the same part written with every length times c gives the same certified mu_M and scaled A.

The spec's ``length_scale`` L (default: half the part's width across the direction of insertion)
fixes the scaled coordinates of :mod:`admsel.units`; every normalisation and every tolerance is
taken in them, so a spec scaled by c (and with it its default L) has the same rows up to a
positive factor per row, the same NLP and the same answer.
"""

from __future__ import annotations

import copy

import numpy as np
import pytest
import yaml

from admsel.conditions import build_rows
from admsel.enumerate import auto_entries
from admsel.guarantee import Insertion, Instant
from admsel.initial import default_lateral
from admsel.insertion import initial_set
from admsel.pipeline import run_solve
from admsel.rows import z_of
from admsel.spec import load_spec, parse_spec
from admsel.units import (monomial_scales, normalized, normalized_blocks, scaled, scaled_coeffs, scaled_normalized,
                          unscaled)
from problems import PEG, PLANAR_PROBLEMS, ROOT

PROBLEMS = PLANAR_PROBLEMS  # the spatial ones: tests/test_spatial.py
C = 1000.0  # every length of the peg times this (millimetres for the paper's unit, say)


def _times(xs, c: float) -> list[float]:
    return [c * x for x in xs]


def scaled_document(doc: dict, c: float) -> dict:
    """The spec document with every length times ``c``; angles, v0 (a direction) and fractions as they are."""
    d = copy.deepcopy(doc)
    for block in ("part", "fixture"):
        d[block]["vertices"] = {k: _times(v, c) for k, v in d[block]["vertices"].items()}
    if "enumeration" in d:
        d["enumeration"]["lateral"] = _times(d["enumeration"]["lateral"], c)
        d["enumeration"]["cut_off"] = c * d["enumeration"]["cut_off"]
    ini = d.get("initial") or {}
    if "lateral" in ini:
        ini["lateral"] = _times(ini["lateral"], c)
    if "height" in ini:
        ini["height"] = c * ini["height"]
    if "length_scale" in d:
        d["length_scale"] = c * d["length_scale"]
    if isinstance(d.get("contact_states"), list):
        for st in d["contact_states"]:
            for con in st["contacts"]:
                box = con["delta"]
                con["delta"] = ({k: _times(v, c) for k, v in box.items()} if isinstance(box, dict)
                                else _times(box, c))
    return d


@pytest.fixture(scope="module")
def pegs():
    doc = yaml.safe_load(PEG.read_text())
    return parse_spec(doc, str(PEG)), parse_spec(scaled_document(doc, C), f"{PEG} x {C:g}")


@pytest.mark.parametrize("path", PROBLEMS, ids=lambda p: p.stem)
def test_default_length_scale_is_half_the_width_across_the_insertion(path):
    spec = load_spec(path)
    lat = np.array([-spec.v0[1], spec.v0[0]]) / np.hypot(spec.v0[0], spec.v0[1])
    across = np.array(list(spec.part_vertices.values())) @ lat
    assert spec.length_scale == pytest.approx(0.5 * (across.max() - across.min()))
    # the paper's peg and its variants keep every figure: L = 1; the hexagon (2.4 wide at the top) has 1.2
    if path.stem.startswith("peg"):
        assert spec.length_scale == 1.0
    elif path.stem == "hexagon":
        assert spec.length_scale == pytest.approx(1.2, rel=1e-12)


def test_length_scale_scales_with_the_part(pegs):
    peg, big = pegs
    assert big.length_scale == C * peg.length_scale
    assert big.initial.height == pytest.approx(C * peg.initial.height)


def test_scaled_and_unscaled_are_inverse_and_scale_the_monomials():
    rng = np.random.default_rng(3)
    g = rng.standard_normal((3, 3))
    a_s = g @ g.T + 0.1 * np.eye(3)
    for ell in (1.0, 1e-3, 2.5, C):
        a = unscaled(a_s, ell)
        np.testing.assert_allclose(scaled(a, ell), a_s, rtol=1e-14)
        np.testing.assert_allclose(z_of(a, 0.7), monomial_scales(ell) * z_of(a_s, 0.7), rtol=1e-13)
        assert np.trace(scaled_normalized(a, ell)) == pytest.approx(1.0)
        np.testing.assert_allclose(normalized(a, ell), unscaled(scaled_normalized(a, ell), ell) / ell, rtol=1e-14)
    np.testing.assert_array_equal(normalized(a_s, 1.0), a_s / np.trace(a_s))  # L = 1: A / trace(A), to the bit


@pytest.mark.parametrize("c", [C, 1e-3])
def test_rows_are_the_same_polynomials_in_scaled_coordinates(pegs, c):
    peg = pegs[0]
    big = parse_spec(scaled_document(yaml.safe_load(PEG.read_text()), c), "scaled")
    (b1, _), (b2, _) = build_rows(peg), build_rows(big)
    assert [lab for b in b1 for lab in b.labels] == [lab for b in b2 for lab in b.labels]
    c1 = np.concatenate([scaled_coeffs(b.coeffs, peg.length_scale) for b in b1])
    c2 = np.concatenate([scaled_coeffs(b.coeffs, big.length_scale) for b in b2])
    np.testing.assert_allclose(c2, c1, atol=1e-12)
    assert np.abs(c2).max(axis=1) == pytest.approx(1.0)  # unit largest coefficient over z(A_s)
    again = normalized_blocks(b2, big.length_scale)  # already normalised: unchanged (to the last bits)
    np.testing.assert_allclose(np.concatenate([b.coeffs for b in again]), np.concatenate([b.coeffs for b in b2]),
                               rtol=1e-15)
    assert all(x is y for x, y in zip(normalized_blocks(b1, 1.0), b1))  # L = 1: the very same blocks


def test_default_initial_set_scales(pegs):
    peg, big = pegs
    i1, i2 = initial_set(peg), initial_set(big)
    assert i2.theta == i1.theta
    np.testing.assert_allclose(i2.lateral, np.array(i1.lateral) * C, rtol=1e-12)
    assert i1.lateral == (-0.125, 0.125)
    assert default_lateral(big, i1.theta, i2.height) == pytest.approx(tuple(C * x for x in i1.lateral))


@pytest.mark.slow
def test_enumerated_boxes_scale_with_the_part():
    """The enumerator rounds deltas to ``round`` times L: the x1000 peg's boxes are the peg's times 1000."""
    doc = yaml.safe_load((ROOT / "problems" / "peg-auto.yaml").read_text())
    small, big = auto_entries(parse_spec(doc, "peg-auto")), auto_entries(parse_spec(scaled_document(doc, C), "x"))
    assert [e["name"] for e in small] == [e["name"] for e in big]
    for e1, e2 in zip(small, big):
        assert e1["theta_deg"] == e2["theta_deg"]
        for c1, c2 in zip(e1["contacts"], e2["contacts"]):
            assert c2["delta"] == pytest.approx([C * x for x in c1["delta"]], rel=1e-12, abs=1e-9)


def _same_answer(r1: dict, r2: dict) -> None:
    assert r1["status"] == r2["status"] == "optimal"
    assert r2["mu_M"] == pytest.approx(r1["mu_M"], rel=1e-6)
    np.testing.assert_allclose(r2["A_scaled"], r1["A_scaled"], atol=1e-8)
    assert r1["exact_check"]["passed"] and r2["exact_check"]["passed"]
    assert r1["constraints"]["total"] == r2["constraints"]["total"]
    assert r1["constraints"]["binding"] == r2["constraints"]["binding"]
    # the same device in the other unit: A' = T A T / c, T = diag(c, c, 1), and forces per unit speed / c
    t = np.diag([C, C, 1.0])
    np.testing.assert_allclose(r2["A_normalized"], t @ np.array(r1["A_normalized"]) @ t / C, atol=1e-8 * C)
    assert r2["force_scale"]["max_force"] == pytest.approx(r1["force_scale"]["max_force"] / C, rel=1e-5)


@pytest.mark.slow
def test_instant_guarantee_is_the_same_in_any_unit(pegs):
    peg, big = pegs
    r1, r2 = run_solve(peg, Instant()), run_solve(big, Instant())
    _same_answer(r1, r2)
    assert r1["length_scale"] == 1.0 and r2["length_scale"] == C


@pytest.mark.slow
def test_insertion_guarantee_is_the_same_in_any_unit(pegs):
    peg, big = pegs
    r1, r2 = run_solve(peg, Insertion()), run_solve(big, Insertion())
    _same_answer(r1, r2)
    np.testing.assert_allclose(r2["initial_set"]["lateral"], np.array(r1["initial_set"]["lateral"]) * C)
    k1, k2 = r1["certified_set"]["tube"]["knots"], r2["certified_set"]["tube"]["knots"]  # the default funnel
    assert [k["depth"] for k in k2] == pytest.approx([C * k["depth"] for k in k1], rel=1e-9)
    assert [k["theta_deg"] for k in k2] == pytest.approx([k["theta_deg"] for k in k1], rel=1e-12)
    assert r1["condition_number"] == pytest.approx(r2["condition_number"], rel=1e-6)
    th1 = [s["theta_deg"] for s in r1["certified_set"]["states"]]
    th2 = [s["theta_deg"] for s in r2["certified_set"]["states"]]
    np.testing.assert_allclose(th2, th1, atol=1e-9)


@pytest.mark.slow
def test_device_limits_are_the_same_in_any_unit(pegs):
    """The condition limit bounds A_scaled and the force limit bounds force_scale (A_normalized's,
    per unit speed), so the same device limits in the other unit (forces / C) give the same answer."""
    import dataclasses

    from admsel.spec import Device

    peg, big = pegs
    r1 = run_solve(dataclasses.replace(peg, device=Device(max_condition=100.0, max_force=20.0)), Instant())
    r2 = run_solve(dataclasses.replace(big, device=Device(max_condition=100.0, max_force=20.0 / C)), Instant())
    assert r1["status"] == r2["status"] == "optimal" and r1["exact_check"]["passed"] and r2["exact_check"]["passed"]
    assert r2["mu_M"] == pytest.approx(r1["mu_M"], rel=1e-6)
    # the optimum lies on the force cones' curved boundary, where IPOPT's tolerance (1e-8 on the scaled rows)
    # moves A by up to ~3e-7 relative between the two units (measured 5.3e-8 absolute), not to 1e-8 as on the
    # rows alone (_same_answer)
    np.testing.assert_allclose(r2["A_scaled"], r1["A_scaled"], rtol=1e-6, atol=1e-7)
    assert r1["constraints"]["total"] == r2["constraints"]["total"]
    assert r1["condition_number"] <= 100 and r2["condition_number"] <= 100
    assert r1["force_scale"]["max_force"] <= 20.0 and r2["force_scale"]["max_force"] <= 20.0 / C
