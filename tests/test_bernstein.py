"""The Bernstein certificate engine: exact at corners, an upper bound inside, degree checked."""

import numpy as np
import pytest

from admsel import bernstein as bz


def test_poly_axis_bounds_and_corners():
    rng = np.random.default_rng(1)
    for _ in range(50):
        coef = rng.normal(size=4)
        lo, hi = sorted(rng.uniform(-3, 3, 2))
        ax = bz.PolyAxis(lo, hi, 3)
        b = bz.certificate(np.polyval(coef[::-1], ax.nodes()), [ax])
        xs = np.linspace(lo, hi, 2001)
        vals = np.polyval(coef[::-1], xs)
        assert b[0] == pytest.approx(vals[0]) and b[-1] == pytest.approx(vals[-1])
        assert vals.max() <= b.max() + 1e-9 and vals.min() >= b.min() - 1e-9


@pytest.mark.parametrize("box", [(-0.2, 0.3), (0.05, 0.4), (-0.5, -0.1)])
def test_trig_axis_bounds_the_arc(box):
    rng = np.random.default_rng(2)
    ax = bz.TrigAxis(*box, 3)
    th = np.linspace(*box, 2001)
    for _ in range(50):
        k = rng.normal(size=7)

        def f(t):
            c, s = np.cos(t), np.sin(t)
            return (k[0] + k[1] * c + k[2] * s + k[3] * np.cos(2 * t) + k[4] * np.sin(2 * t)
                    + k[5] * c**3 + k[6] * s * c * c)

        b = bz.certificate(f(ax.nodes()), [ax])
        assert f(th).max() <= b.max() + 1e-9
        assert f(th).min() >= b.min() - 1e-9


def test_literal_corner_forms_are_reproduced():
    """Degree 1 in every variable: the certificate is exactly the corner values (the literal
    max of (26) and (42), and Prop. 2's delta extremes), nothing more conservative."""
    rng = np.random.default_rng(3)
    axes = [bz.PolyAxis(0.2, 1.4, 1), bz.TrigAxis(-0.1, 0.2, 1)]
    d, t = np.meshgrid(axes[0].nodes(), axes[1].nodes(), indexing="ij")
    for _ in range(20):
        k = rng.normal(size=6)
        vals = (k[0] + k[1] * d + (k[2] + k[3] * d) * np.cos(t)
                + (k[4] + k[5] * d) * np.sin(t))
        b = bz.certificate(vals, axes)
        c_lo, c_hi, s_lo, s_hi = axes[1].cos_sin_box()
        corners = [k[0] + k[1] * dd + (k[2] + k[3] * dd) * cc + (k[4] + k[5] * dd) * ss
                   for dd in (0.2, 1.4) for cc in (c_lo, c_hi) for ss in (s_lo, s_hi)]
        assert sorted(b.ravel()) == pytest.approx(sorted(corners))


def test_subdivision_tightens():
    coef = np.array([0.0, 0.0, -1.0, 0.1])  # maximum inside the interval, at x = 0
    true_max = np.polyval(coef[::-1], np.linspace(-2, 2, 20001)).max()
    gaps = []
    for n in (1, 2, 4, 8):
        m = max(bz.certificate(np.polyval(coef[::-1], ax.nodes()), [ax]).max()
                for ax in (bz.PolyAxis(lo, hi, 3) for lo, hi in bz.split(-2, 2, n)))
        gaps.append(m - true_max)
    assert all(g >= -1e-9 for g in gaps) and gaps[-1] < gaps[0] / 10


def test_wrong_degree_is_caught():
    ax = bz.PolyAxis(0.0, 1.0, 2)
    with pytest.raises(RuntimeError, match="not of degree 2"):
        bz.certificate(ax.nodes() ** 3, [ax])
