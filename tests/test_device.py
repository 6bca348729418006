"""The physical reading of an admittance (admsel.device): compliance centre and force scale."""

from __future__ import annotations

import json

import numpy as np
import pytest

from admsel.device import (ComplianceCenter, compliance_center, force_scale, rcc, rigid_axes, state_forces,
                           transfer)
from admsel.exact import one_point_modes
from admsel.geometry import wrenches
from problems import PAPER_A, ROOT, peg, random_spd


def test_the_decomposition_reproduces_a():
    rng = np.random.default_rng(0)
    for _ in range(200):
        a = random_spd(rng) * rng.uniform(0.1, 10.0)
        c = compliance_center(a)
        np.testing.assert_allclose(rcc(c), a, atol=1e-12 * np.abs(a).max(), rtol=0)
        ap = transfer(a, c.point)
        assert abs(ap[0, 2]) < 1e-12 * np.abs(a).max() and abs(ap[1, 2]) < 1e-12 * np.abs(a).max()
        assert c.compliances[0] >= c.compliances[1] > 0 and -90 < c.axes_deg <= 90


def test_a_pure_rcc_is_recovered():
    rng = np.random.default_rng(1)
    for _ in range(50):
        c0 = ComplianceCenter((rng.uniform(-3, 3), rng.uniform(-6, 3)), rng.uniform(-89, 89),
                              tuple(sorted(rng.uniform(0.01, 2.0, 2), reverse=True)) + (rng.uniform(0.01, 1.0),))
        c = compliance_center(rcc(c0))
        np.testing.assert_allclose(c.point, c0.point, atol=1e-10)
        np.testing.assert_allclose(c.compliances, c0.compliances, rtol=1e-10)
        assert c.axes_deg == pytest.approx(c0.axes_deg, abs=1e-8)


def test_whitneys_tip_centred_rcc_has_its_centre_at_the_tip():
    at, length = 0.1, 1.5
    a = np.array([[1 + length**2 * at, 0, -length * at], [0, 0.5, 0], [-length * at, 0, at]])
    c = compliance_center(a)
    np.testing.assert_allclose(c.point, (0.0, -length), atol=1e-14)
    np.testing.assert_allclose(c.compliances, (1.0, 0.5, at), atol=1e-14)


def test_the_committed_optima_and_the_papers_a_as_rccs():
    """The figures of issue 11: on the peg's axis 0.40 (sliding) and 0.22 (no-jam) below the tip, the
    paper's A 3.38 below it."""
    got = {}
    for name in ("peg", "peg-nojam"):
        r = json.loads((ROOT / "results" / f"{name}.json").read_text())
        got[name] = r["compliance_center"]
    assert got["peg"]["below_tip"] == pytest.approx(0.401, abs=1e-3)
    assert got["peg-nojam"]["below_tip"] == pytest.approx(0.223, abs=1e-3)
    c = compliance_center(PAPER_A)
    assert c.point[1] + 1.5 == pytest.approx(-3.383, abs=1e-3) and abs(c.point[0]) < 1e-3


def test_forces_are_the_contact_wrench_of_the_sliding_motion():
    """One-point states: the reported largest force is max phi |n + mu t| over the samples (eq. (6))."""
    spec = peg()
    a = random_spd(np.random.default_rng(2))
    st = next(s for s in spec.states if s.name == "left_chamfer")
    one = __import__("dataclasses").replace(spec, states=(st,))
    got = state_forces(one, a, 0.3, "sliding", 11, 11, 4)[0]
    con = spec.contact(st, st.contacts[0])
    th, de, mu = np.meshgrid(np.linspace(*st.theta, 11), np.linspace(*st.contacts[0].delta, 11),
                             np.linspace(0, 0.3, 4), indexing="ij")
    wn, wt, _ = wrenches(con, th, de)
    v0 = np.array(spec.v0)
    best = 0.0
    for sgn in (1.0, -1.0):
        w = wn + (sgn * mu)[..., None] * wt
        d = np.einsum("...i,ij,...j->...", wn, a, w)
        phi = -(wn @ v0) / d
        ok = one_point_modes(a, v0, wn, wt, mu, stick=False)[1 if sgn > 0 else 2][1]
        best = max(best, float(np.max(np.where(ok, phi * np.hypot(w[..., 0], w[..., 1]), 0.0))))
    assert got["max_force"] == pytest.approx(best, rel=1e-10)


def test_force_scale_is_per_unit_speed_and_scale_free():
    spec = peg()
    r = json.loads((ROOT / "results" / "peg.json").read_text())
    a = np.array(r["A"])
    f1 = force_scale(spec, a, r["mu_M"], "sliding")
    f2 = force_scale(spec, 7.0 * a, r["mu_M"], "sliding")  # the scale of A does not matter: it is normalised
    assert f1["max_force"] == pytest.approx(f2["max_force"], rel=1e-9) and f1["max_force"] > 0
    # and the force of A_normalized itself at twice the speed is twice as large
    two = __import__("dataclasses").replace(spec, v0=(0.0, -2.0, 0.0))
    s1 = state_forces(spec, a / np.trace(a), r["mu_M"], "sliding")
    s2 = state_forces(two, a / np.trace(a), r["mu_M"], "sliding")
    assert max(x["max_force"] for x in s2) == pytest.approx(2 * max(x["max_force"] for x in s1), rel=1e-9)


def test_rigid_axes_are_flagged():
    r = json.loads((ROOT / "results" / "peg.json").read_text())
    w = rigid_axes(np.array(r["A"]), 1e-3)
    assert len(w) == 1 and "[+0.000, +1.000, +0.000]" in w[0]  # the insertion axis
    assert not rigid_axes(np.eye(3), 1e-3) and not rigid_axes(np.array(r["A"]), 1e-3, min_eigenvalue=0.01)


def test_show_marks_the_centre_or_says_where_it_is():
    from admsel.show import scene, with_centre

    spec = peg()
    near = with_centre(scene(spec), spec, np.array(json.loads((ROOT / "results" / "peg.json").read_text())["A"]))
    mark = [m for m in near.overview.markers if m.role == "centre"]
    assert len(mark) == 1 and mark[0].xy == pytest.approx((0.0, -1.9013), abs=1e-4)
    far = with_centre(scene(spec), spec,
                      np.array(json.loads((ROOT / "results" / "peg-insertion-unlimited.json").read_text())["A"]))
    assert not [m for m in far.overview.markers if m.role == "centre"] and "off the picture" in far.notes[-1]
