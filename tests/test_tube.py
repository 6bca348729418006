"""The tilt tube of the insertion guarantee (admsel.insertion.tube): its bound and slopes, the sound
classification of sub-boxes (height bounds, penetration), the rate rows against the exact
mechanics, the boundary samples, and the sampled check of a tube-certified admittance."""

from __future__ import annotations

import math

import numpy as np
import pytest

from admsel import insertion as ins
from admsel.exact import one_point_modes
from admsel.geometry import wrenches
from admsel.initial import motion_axes
from admsel.insertion import tube as tb
from admsel.insertion.rows import _sub_boxes_split_at_zero, one_point_forms, one_point_rows
from admsel.rows import max_mu_satisfied, sym_vec
from problems import peg

KNOTS = ((0.0, 5.0), (0.4, 5.8), (2.9, 6.4))


@pytest.fixture(scope="module")
def cert():
    return ins.prepare(peg(), funnel="tube", tube=KNOTS)


def _one_point_states(cert):
    return [st for st in cert.spec.states if len(st.contacts) == 1]


def test_bound_and_slopes():
    t = tb.Tube((3.0, 2.0, 0.0), (math.radians(5), math.radians(6), math.radians(6.5)), math.radians(6.5),
                0.0, 3.1, 0.05, 1.0)
    assert float(t.bound(3.5)) == pytest.approx(math.radians(5))
    assert float(t.bound(2.5)) == pytest.approx(math.radians(5.5))
    assert float(t.bound(-1.0)) == pytest.approx(math.radians(6.5))
    s = t.slopes()
    assert s == pytest.approx([math.radians(1), math.radians(0.25)])
    assert t.slope_min(2.1, 2.9) == pytest.approx(s[0])
    assert t.slope_min(1.0, 2.5) == pytest.approx(s[1])  # both segments: the smaller
    assert t.slope_min(2.5, 3.2) == 0.0  # reaches the flat top
    assert t.slope_below(np.array([2.5, 1.0, 3.5])) == pytest.approx([s[0], s[1], 0.0])
    with pytest.raises(ValueError):
        tb.Tube((2.0, 3.0), (0.1, 0.1), 0.2, 0.0, 3.0, 0.05, 1.0)  # heights must decrease
    with pytest.raises(ValueError):
        tb.Tube((3.0, 2.0), (0.1, 0.05), 0.2, 0.0, 3.0, 0.05, 1.0)  # tilts must not decrease


def test_height_bounds_contain_every_sampled_height(cert):
    rng = np.random.default_rng(1)
    for st in _one_point_states(cert):
        con = cert.spec.contact(st, st.contacts[0])
        for _ in range(20):
            t0, t1 = np.sort(rng.uniform(*st.theta, 2))
            d0, d1 = np.sort(rng.uniform(*st.contacts[0].delta, 2))
            lo, hi = tb.origin_height_bounds(cert.spec, con, (t0, t1), (d0, d1))
            th, de = np.meshgrid(np.linspace(t0, t1, 15), np.linspace(d0, d1, 15))
            h = tb.origin_height_at(cert.spec, con, th, de)
            assert lo - 1e-12 <= h.min() and h.max() <= hi + 1e-12


def test_classification_is_sound(cert):
    """An 'out' box has no sample inside the tube, an 'in' box none outside; edge boxes get a slope
    no larger than the tube's slope anywhere over the box's heights."""
    tube = cert.tube
    seen = {"out": 0, "in": 0, "edge": 0}
    for st in _one_point_states(cert):
        con = cert.spec.contact(st, st.contacts[0])
        enum_st = next(s for s in cert.enumerated.states if s.name == st.name)
        for _, (t0, t1), (db,) in _boxes(enum_st, 12, 6):
            a_lo, a_hi = tb.abs_theta_bounds((t0, t1))
            h_lo, h_hi = tb.origin_height_bounds(cert.spec, con, (t0, t1), db)
            inside, slope = tube.classify(a_lo, a_hi, h_lo, h_hi)
            th, de = np.meshgrid(np.linspace(t0, t1, 9), np.linspace(*db, 9))
            g = np.abs(th) - tube.bound(tb.origin_height_at(cert.spec, con, th, de))
            if not inside:
                seen["out"] += 1
                assert np.all(g > 0)
            elif slope is None:
                seen["in"] += 1
                assert np.all(g < 0)
            else:
                seen["edge"] += 1
                h = tb.origin_height_at(cert.spec, con, th, de)
                assert slope <= np.min(tube.slope_below(h)) + 1e-12 or slope == 0.0
    assert min(seen.values()) >= 3, seen


def _boxes(st, n_theta, n_delta):
    """A state's box cut into n_theta x n_delta sub-boxes, split at theta = 0."""
    tbs = [(float(a), float(b)) for a, b in zip(np.linspace(*st.theta, n_theta + 1)[:-1],
                                                 np.linspace(*st.theta, n_theta + 1)[1:])]
    tbs = [p for lo, hi in tbs for p in (((lo, 0.0), (0.0, hi)) if lo < 0.0 < hi else ((lo, hi),))]
    dl = np.linspace(*st.contacts[0].delta, n_delta + 1)
    for i, t in enumerate(tbs):
        for k in range(n_delta):
            yield f"{i}.{k}", t, [(float(dl[k]), float(dl[k + 1]))]


def test_penetrated_boxes_overlap_everywhere(cert):
    """A box certified as penetrated has a fixture vertex inside the part at every sample; the test
    finds such boxes (the wall states at large tilt deep in the hole) and kept ones."""
    n_pen = n_kept = 0
    for st in cert.enumerated.states:
        if len(st.contacts) != 1:
            continue
        con = cert.enumerated.contact(st, st.contacts[0])
        for _, t, (db,) in _boxes(st, 16, 16):
            th, de = np.meshgrid(np.linspace(*t, 7), np.linspace(*db, 7))
            if tb.penetrated(cert.enumerated, con, t, db):
                n_pen += 1
                assert np.all(tb.fixture_inside_part(cert.enumerated, con, th, de))
            else:
                n_kept += 1
    assert n_pen >= 3 and n_kept >= 3, (n_pen, n_kept)


def test_the_contact_vertex_on_its_edge_is_not_a_penetration():
    """An {e-v} state's own fixture vertex lies on the part edge (cross product 0 up to rounding): a
    box is pruned only if some vertex is strictly inside at every pose, corners included. The V-slot
    key's K3K4_on_LC box at theta [4.877, 5.089] deg, delta [1.1, 1.16] was pruned on a 1e-17 and
    its tube boundary went uncertified (the sampled check found the tilt outgrowing the tube there)."""
    from admsel.spec import load_spec
    from problems import ROOT

    cert = ins.prepare(load_spec(ROOT / "problems" / "vslot-key.yaml"), funnel="measure")
    for st in cert.enumerated.states:
        if len(st.contacts) != 1 or st.contacts[0].kind != "e-v":
            continue
        con = cert.enumerated.contact(st, st.contacts[0])
        for _, t, (db,) in _boxes(st, 24, 16):
            if tb.penetrated(cert.enumerated, con, t, db):
                th, de = np.meshgrid(np.linspace(*t, 5), np.linspace(*db, 5))
                assert np.all(tb.fixture_inside_part(cert.enumerated, con, th, de)), (st.name, t, db)
    box = ((math.radians(4.8773), math.radians(5.0894)), (1.1, 1.16))
    st = next(s for s in cert.enumerated.states if s.name == "K3K4_on_LC")
    assert not tb.penetrated(cert.enumerated, cert.enumerated.contact(st, st.contacts[0]), *box)


def test_rate_rows_are_sound(cert):
    """At the largest mu where every row of a one-point state holds (cond8, slide, descent, tube), the
    exact sliding motion at every sample of every edge box has sign(theta) omega + s h' < 0 with the
    box's slope s: random admittances near a lateral-compliant one."""
    rng = np.random.default_rng(3)
    m, _ = motion_axes(cert.spec)
    v0 = np.array(cert.spec.v0)
    n = 0
    for st in _one_point_states(cert):
        blocks, _ = one_point_rows(cert.spec, st, cert.tube)
        con = cert.spec.contact(st, st.contacts[0])
        edges = [(t, d[0], s) for _, t, d, s in
                 tb.classify_boxes(cert.spec, st, cert.tube, _sub_boxes_split_at_zero(st, True)) if s is not None]
        for _ in range(4):
            g = rng.standard_normal((3, 3))
            a = np.diag([1.0, 1e-3, 1e-3]) + 0.02 * (g @ g.T)
            a /= np.trace(a)
            mu = max_mu_satisfied(blocks, a, hi=2.0)
            if not np.isfinite(mu) or mu <= 0:
                continue
            av = np.array(sym_vec(a))
            for t, db, s in edges:
                th, de = (x.ravel() for x in np.meshgrid(np.linspace(*t, 7), np.linspace(*db, 5)))
                for lm in np.linspace(0.0, mu, 5):
                    d, _, hd, wd = one_point_forms(con, th, de, float(lm), v0, m)
                    dd, hh, ww = d @ av, hd @ av, wd @ av
                    sg = np.where(th > 0, 1.0, np.where(th < 0, -1.0, 1.0 if t[0] >= 0 else -1.0))
                    assert np.all(dd > 0)
                    rate = sg * ww / dd + s * hh / dd
                    assert np.all(rate < 1e-12), (st.name, t, float(rate.max()))
            n += 1
    assert n >= 4, n


def test_boundary_samples_lie_on_the_boundary(cert):
    for st in _one_point_states(cert):
        con = cert.spec.contact(st, st.contacts[0])
        t, d = tb.one_point_boundary(cert.spec, st, cert.tube, np.linspace(*st.contacts[0].delta, 9))
        if t.size:
            g = np.abs(t) - cert.tube.bound(tb.origin_height_at(cert.spec, con, t, d))
            assert np.max(np.abs(g)) < 1e-10


def test_two_point_cut_keeps_the_inside_of_the_curve(cert):
    for st in cert.enumerated.states:
        if len(st.contacts) != 2:
            continue
        c1, c2 = (cert.enumerated.contact(st, c) for c in st.contacts)
        lo, hi, _ = tb.two_point_cut(cert.enumerated, st, cert.tube)
        for t in np.linspace(*st.theta, 301):
            if tb.two_point_slack(cert.enumerated, c1, c2, cert.tube, float(t)) >= 0:
                assert lo - 1e-9 <= t <= hi + 1e-9


def test_tube_check_can_fail(cert):
    """The sampled check is not vacuous: a rotation-compliant A lets the tilt outgrow the tube."""
    a = np.diag([0.4, 0.2, 0.4])
    res = ins.check_insertion(cert.spec, cert.tube, a, 0.3, 15, 15, 5)
    fails = {k for r in res for k in r.failures}
    assert "tube_grows" in fails, fails


def test_exact_modes_agree_with_the_forms_on_the_boundary(cert):
    """At boundary samples the slide+ motion of admsel.exact is the forms' motion (one contact)."""
    st = next(s for s in _one_point_states(cert) if "chamfer" in s.name)
    con = cert.spec.contact(st, st.contacts[0])
    t, d = tb.one_point_boundary(cert.spec, st, cert.tube, np.linspace(*st.contacts[0].delta, 5))
    assert t.size
    a = np.diag([0.9, 0.05, 0.05])
    wn, wt, _ = wrenches(con, t, d)
    modes = {nm: (ok, v) for nm, ok, v in one_point_modes(a, np.array(cert.spec.v0), wn, wt, np.full(t.shape, 0.3))}
    ok, v = modes["slide+"]
    m, _ = motion_axes(cert.spec)
    dd, _, _, wd = one_point_forms(con, t, d, 0.3, np.array(cert.spec.v0), m)
    av = np.array(sym_vec(a))
    assert np.allclose(v[ok, 2], (wd @ av / (dd @ av))[ok], rtol=1e-9, atol=1e-12)
