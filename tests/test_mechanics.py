"""Unit tests of the mechanics of Section II against direct linear algebra."""

import numpy as np
import pytest

from admsel import mechanics as mc
from problems import random_spd

RNG_SEED = 7


def _rand_contacts(rng, m, shape=()):
    r = rng.uniform(-2, 2, shape + (m, 2))
    ang = rng.uniform(0, 2 * np.pi, shape + (m,))
    n = np.stack([np.cos(ang), np.sin(ang)], -1)
    t = np.stack([-n[..., 1], n[..., 0]], -1) * rng.choice([-1.0, 1.0], shape + (m, 1))
    return mc.unit_wrench(r, n), mc.unit_wrench(r, t), r


def test_unit_wrench_and_cross():
    assert mc.cross2(np.array([1.0, 0.0]), np.array([0.0, 1.0])) == pytest.approx(1.0)
    w = mc.unit_wrench(np.array([2.0, 1.0]), np.array([0.0, -1.0]))
    np.testing.assert_allclose(w, [0.0, -1.0, -2.0])


def test_line_vector_gives_point_velocity():
    rng = np.random.default_rng(RNG_SEED)
    for _ in range(20):
        dp, rb, v = rng.normal(size=2), rng.normal(size=2), rng.normal(size=3)
        d = mc.line_vector(dp, rb)
        assert d @ v == pytest.approx(dp @ mc.point_velocity(v, rb))


@pytest.mark.parametrize("m", [1, 2])
def test_eq7_maintains_contact(m):
    """(6)-(7): Wn^T v = 0, and v = v0 + A W phi."""
    rng = np.random.default_rng(RNG_SEED + m)
    for _ in range(30):
        a = random_spd(rng)
        wn, wt, _ = _rand_contacts(rng, m)
        mu = rng.uniform(0, 1, m)
        v0 = rng.normal(size=3)
        v, phi, det = mc.constrained_motion(a, v0, wn, wt, mu)
        np.testing.assert_allclose(wn @ v, 0, atol=1e-9)
        w = wn + mu[:, None] * wt
        np.testing.assert_allclose(v, v0 + a @ w.T @ phi, atol=1e-9)
        assert det == pytest.approx(np.linalg.det(wn @ a @ w.T))


def test_f1p_is_dv_times_denominator():
    """F1p (10) = (d^T v) * (denominator of (9))."""
    rng = np.random.default_rng(RNG_SEED)
    for _ in range(50):
        a = random_spd(rng)
        wn, wt, _ = _rand_contacts(rng, 1)
        mu = rng.uniform(0, 1.5)
        v0, d = rng.normal(size=3), rng.normal(size=3)
        v, _, _ = mc.constrained_motion(a, v0, wn, wt, np.array([mu]))
        den = mc.f1p_denominator(a, wn[0], wt[0], mu)
        assert mc.f1p(a, v0, d, wn[0], wt[0], mu) == pytest.approx((d @ v) * den, rel=1e-9, abs=1e-12)


def test_f2p_is_det_times_omega_and_printed_13_is_not():
    """F2p derived from (11) equals det(M) * omega; the printed (13) does not once mu != 0."""
    rng = np.random.default_rng(RNG_SEED)
    worst_printed = 0.0
    for _ in range(50):
        a = random_spd(rng)
        wn, wt, _ = _rand_contacts(rng, 2)
        mu = rng.uniform(0.1, 1.5, 2)
        v0 = rng.normal(size=3)
        v, _, det = mc.constrained_motion(a, v0, wn, wt, mu)
        ref = det * v[2]
        assert mc.f2p(a, v0, wn, wt, mu) == pytest.approx(ref, rel=1e-9, abs=1e-12)
        worst_printed = max(worst_printed, abs(mc.f2p_printed_eq13(a, v0, wn, wt, mu) - ref) / abs(ref))
        # without friction M is symmetric and the printed form is right
        v_0, _, det0 = mc.constrained_motion(a, v0, wn, wt, np.zeros(2))
        assert mc.f2p_printed_eq13(a, v0, wn, wt, np.zeros(2)) == pytest.approx(det0 * v_0[2], rel=1e-9, abs=1e-12)
    assert worst_printed > 1e-2


def test_f2p_is_bilinear_in_the_frictions():
    """No mu1^2 or mu2^2 term: second differences in each mu vanish (they do not for (13))."""
    rng = np.random.default_rng(RNG_SEED)
    printed_curv = 0.0
    for _ in range(30):
        a = random_spd(rng)
        wn, wt, _ = _rand_contacts(rng, 2)
        v0 = rng.normal(size=3)
        for k in range(2):
            e = np.zeros(2)
            e[k] = 0.5
            base = rng.uniform(0, 1, 2)
            f = [mc.f2p(a, v0, wn, wt, base + j * e) for j in range(3)]
            assert f[0] - 2 * f[1] + f[2] == pytest.approx(0.0, abs=1e-12 * (1 + max(map(abs, f))))
            g = [mc.f2p_printed_eq13(a, v0, wn, wt, base + j * e) for j in range(3)]
            printed_curv = max(printed_curv, abs(g[0] - 2 * g[1] + g[2]))
    assert printed_curv > 1e-6


def test_friction_sign_rule():
    """Section II-A: a block pressed on a floor and pushed sideways slides away from friction."""
    a = np.eye(3)
    wn = mc.unit_wrench(np.array([[0.0, -1.0]]), np.array([[0.0, 1.0]]))
    tb = mc.unit_wrench(np.array([[0.0, -1.0]]), np.array([[1.0, 0.0]]))
    v0 = np.array([1.0, -1.0, 0.0])  # pushes right and down
    ok_minus, v, phi = mc.sliding_consistent(a, v0, wn, -tb, np.array([0.3]))
    ok_plus, _, _ = mc.sliding_consistent(a, v0, wn, tb, np.array([0.3]))
    assert ok_minus and not ok_plus  # friction points left, opposing the sliding to the right
    assert phi[0] > 0 and v[0] > 0
    # with mu large enough the block sticks: no sign is consistent
    assert not any(mc.sliding_consistent(a, v0, wn, s * tb, np.array([5.0]))[0] for s in (1, -1))
