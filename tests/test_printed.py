"""Each printed condition that admsel replaces: a case where it fails and the sound one holds."""

from dataclasses import replace

import numpy as np

from admsel import bernstein as bz
from admsel import mechanics as mc
from admsel import printed
from admsel.pipeline import run_solve
from problems import synthetic


def test_29_can_never_hold_for_wide_boxes_but_the_certificate_can():
    """(29) needs s0/(sM+s0) > delta_M with a left side < 1: impossible once delta_M >= 1.
    The synthetic {e-v} state on the whole edge (delta in [0, 2], delta_M = 1) is certified."""
    rng = np.random.default_rng(0)
    for _ in range(200):
        f = rng.normal(size=(8, 4))
        assert printed.cond29_lhs(f) < 1.0 and not printed.cond29(f, 1.0)
    spec = synthetic("e-v")
    st = spec.states[0]
    whole = replace(spec, states=(replace(st, contacts=(replace(st.contacts[0], delta=(0.0, 2.0)),)),))
    rep = run_solve(whole, n_starts=2, exact_grid={"n_theta": 21, "n_delta": 21, "n_mu": 7})
    assert rep["status"] == "optimal" and rep["mu_M"] > 0.1 and rep["exact_check"]["passed"]


def test_29_implies_the_bernstein_certificate():
    """Where the printed (29) holds (with f0 < 0), so does the certificate: it is weaker, never stronger."""
    rng = np.random.default_rng(1)
    hits = 0
    for _ in range(2000):
        g = rng.normal(size=4) * np.array([3.0, 0.3, 0.3, 0.3])
        g[0] = -abs(g[0])
        dm = 0.4
        if printed.cond29(g[None, :], dm):
            hits += 1
            ax = bz.PolyAxis(-dm, dm, 3)
            assert bz.certificate(np.polyval(g[::-1], ax.nodes()), [ax]).max() < 0
    assert hits > 50


def test_p_i2_printed_bounds_fail_for_negative_theta():
    theta_m, b = np.radians(5.0), 2.0
    lo, hi = printed.p_i2_printed(b, theta_m)
    th = np.linspace(-theta_m, theta_m, 1001)
    vals = b * np.cos(th) * np.sin(th)
    assert vals.min() < lo - 1e-3  # the printed lower bound is violated
    cert = bz.certificate(b * np.cos(bz.TrigAxis(-theta_m, theta_m, 2).nodes())
                          * np.sin(bz.TrigAxis(-theta_m, theta_m, 2).nodes()),
                          [bz.TrigAxis(-theta_m, theta_m, 2)])
    assert cert.min() <= vals.min() + 1e-12 and cert.max() >= vals.max() - 1e-12


def test_56_is_not_sufficient():
    """A concave quadratic in (mu1, mu2), negative at the four corners, with its stationary point
    beyond mu_M in both coordinates (so (56) holds), is positive on an edge."""
    rng = np.random.default_rng(2)
    for _ in range(20000):
        l = rng.normal(size=(2, 2))
        h = -(l @ l.T + 0.01 * np.eye(2))  # negative definite Hessian
        ms = rng.uniform(1.0, 3.0, 2)  # stationary point, >= mu_M = 1 in both coordinates
        corners = [(x, y) for x in (0, 1) for y in (0, 1)]

        def f(p):
            d = np.array(p) - ms
            return 0.5 * d @ h @ d

        edge = max(f((x, y)) for x in np.linspace(0, 1, 101) for y in (0.0, 1.0))
        edge = max(edge, max(f((x, y)) for y in np.linspace(0, 1, 101) for x in (0.0, 1.0)))
        c = -(max(f(p) for p in corners) + edge) / 2  # shift: corners < 0 < edge maximum
        if edge > max(f(p) for p in corners) + 1e-3:
            assert printed.cond56(tuple(ms), (1.0, 1.0))
            assert all(f(p) + c < 0 for p in corners) and edge + c > 0
            return
    raise AssertionError("no counterexample found")


def test_printed_13_gives_the_wrong_sense():
    """With friction, the printed (13) can predict the wrong sense of rotation."""
    rng = np.random.default_rng(3)
    for _ in range(5000):
        g = rng.normal(size=(3, 3))
        a = g @ g.T + 0.05 * np.eye(3)
        r = rng.uniform(-2, 2, (2, 2))
        ang = rng.uniform(0, 2 * np.pi, 2)
        n = np.stack([np.cos(ang), np.sin(ang)], -1)
        t = np.stack([-n[:, 1], n[:, 0]], -1)
        wn, wt = mc.unit_wrench(r, n), mc.unit_wrench(r, t)
        mu = np.array([0.8, 0.8])
        v0 = rng.normal(size=3)
        v, _, det = mc.constrained_motion(a, v0, wn, wt, mu)
        if det > 0 and np.sign(mc.f2p_printed_eq13(a, v0, wn, wt, mu)) != np.sign(v[2]):
            assert np.sign(mc.f2p(a, v0, wn, wt, mu)) == np.sign(v[2])
            return
    raise AssertionError("no case found")


def test_solve_on_a_wide_edge_vertex_box_succeeds():
    """End to end: a state with delta_M > 1 (where (29) is impossible) is solved and verified."""
    spec = synthetic("e-v")
    rep = run_solve(spec, n_starts=2, exact_grid={"n_theta": 21, "n_delta": 21, "n_mu": 7})
    assert rep["status"] == "optimal" and rep["exact_check"]["passed"] and rep["mu_M"] > 0
