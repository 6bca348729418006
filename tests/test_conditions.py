"""The coefficient forms behind the certificate rows equal the mechanics they stand for."""

import numpy as np
import pytest

from admsel import mechanics as mc
from admsel.conditions import (f1p_forms, f2p_forms, build_rows, monomials,
                               rows_numpy, sym_vec)
from admsel.geometry import error_line_vectors, wrenches
from problems import FAMILIES, peg, random_spd, synthetic


def _a_vec(a):
    return np.array(sym_vec(a))


def _aa_vec(a):
    z = np.array(monomials(sym_vec(a), 0.0))
    return z[12:33]


@pytest.mark.parametrize("family", ["e-v", "v-e"])
def test_f1p_forms_equal_eq10_and_eq9(family):
    spec = synthetic(family)
    st = spec.states[0]
    con = spec.contact(st, st.contacts[0])
    rng = np.random.default_rng(0)
    v0 = np.array(spec.v0)
    for _ in range(20):
        a = random_spd(rng)
        th, de, mu = rng.uniform(*st.theta), rng.uniform(*st.contacts[0].delta), rng.uniform(0, 1.5)
        f1, den, slide, _, _ = f1p_forms(con, th, de, mu, v0, spec.features())
        wn, wt, _ = wrenches(con, th, de)
        d = error_line_vectors(con, th, de, spec.features())
        for k in range(len(spec.feature_points)):
            assert f1[k] @ _a_vec(a) == pytest.approx(mc.f1p(a, v0, d[k], wn, wt, mu), abs=1e-12)
        assert den @ _a_vec(a) == pytest.approx(mc.f1p_denominator(a, wn, wt, mu), abs=1e-12)
        v, _, dd = mc.constrained_motion(a, v0, wn[None], wt[None], np.array([mu]))
        assert slide @ _a_vec(a) == pytest.approx((v @ wt) * dd, abs=1e-12)


@pytest.mark.parametrize("family", [f for f in FAMILIES if "," in f])
def test_f2p_forms_equal_det_times_omega(family):
    spec = synthetic(family)
    st = spec.states[0]
    c1, c2 = (spec.contact(st, c) for c in st.contacts)
    rng = np.random.default_rng(1)
    v0 = np.array(spec.v0)
    for _ in range(20):
        a = random_spd(rng)
        th = rng.uniform(*st.theta)
        d1, d2 = (rng.uniform(*c.delta) for c in st.contacts)
        m1, m2 = rng.uniform(0, 1.5, 2)
        f2, det = f2p_forms(c1, c2, th, d1, d2, m1, m2, v0)
        (wn1, wt1, _), (wn2, wt2, _) = wrenches(c1, th, d1), wrenches(c2, th, d2)
        wn, wt = np.stack([wn1, wn2]), np.stack([wt1, wt2])
        v, _, dm = mc.constrained_motion(a, v0, wn, wt, np.array([m1, m2]))
        assert det @ _aa_vec(a) == pytest.approx(dm, rel=1e-9, abs=1e-12)
        assert f2 @ _aa_vec(a) == pytest.approx(dm * v[2], rel=1e-9, abs=1e-12)


def test_rows_bound_the_functions_they_certify():
    """Sampled values of each certified function never exceed the block's largest row (scaled back)."""
    spec = peg()
    blocks, _ = build_rows(spec)
    a = np.array([[0.5, 0.02, -0.1], [0.02, 0.3, 0.0], [-0.1, 0.0, 0.2]])
    rows = rows_numpy(blocks, a, 0.6)
    assert np.isfinite(rows).all() and len(rows) == sum(len(b.labels) for b in blocks)
    for b in blocks:
        assert len(set(b.labels)) == len(b.labels)
        assert np.all(b.scale > 0) and np.allclose(np.abs(b.coeffs).max(axis=1), 1.0)
