"""Each printed condition that admsel replaces: a case where it fails and the sound one holds."""

import json
from dataclasses import replace
from pathlib import Path

import numpy as np

from admsel import bernstein as bz
from admsel import mechanics as mc
from admsel import printed
from admsel.conditions import K, monomials, sym_vec
from admsel.geometry import error_line_vectors, wrenches
from admsel.guarantee import Instant, Settings
from admsel.pipeline import run_solve
from admsel.spec import load_spec
from problems import PEG, synthetic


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
    rep = run_solve(whole, Instant(), Settings(starts=2, exact_grid={"n_theta": 21, "n_delta": 21, "n_mu": 7}))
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
    rep = run_solve(spec, Instant(), Settings(starts=2, exact_grid={"n_theta": 21, "n_delta": 21, "n_mu": 7}))
    assert rep["status"] == "optimal" and rep["exact_check"]["passed"] and rep["mu_M"] > 0


# --------------------------------------------------------------------------------------------
# The printed pipeline (--conditions printed): its expression trees, its coefficient fits, each
# row family against the paper's formulas worked by hand, the peg's census and optimum.


E0 = np.eye(6)[0]  # a form over A that reads A11 alone: with A11 = 1 its value is the number itself


def _z(a, mu):
    return np.array(monomials(sym_vec(np.asarray(a, float)), float(mu)))


def _num(x):
    """A linear form in the A slot whose value at :data:`_A11` is ``x``."""
    return printed.Lin(printed.z_form(a=x * E0))


_A11 = np.diag([1.0, 0.0, 0.0])  # sym_vec = (1, 0, 0, 0, 0, 0): every A-slot form reads its first entry


def _random_spd(rng):
    g = rng.normal(size=(3, 3))
    a = g @ g.T + 0.05 * np.eye(3)
    return a / np.trace(a)


def _random_tree(rng, depth=3):
    if depth == 0 or rng.random() < 0.2:
        return printed.Lin(printed.z_form(a=rng.normal(size=6), aa=rng.normal(size=21)))
    kind = rng.integers(5)
    kids = tuple(_random_tree(rng, depth - 1) for _ in range(rng.integers(2, 4)))
    if kind == 0:
        return printed.Max(kids)
    if kind == 1:
        return printed.Min(kids)
    if kind == 2:
        return printed.Abs(kids[0])
    if kind == 3:
        return printed.MulMu(printed.Lin(printed.z_form(a=rng.normal(size=6), aa=rng.normal(size=21))))
    return printed.Sum(kids, tuple(rng.normal(size=len(kids))))


def test_every_tree_value_is_its_active_form():
    """The value of a printed expression is the linear form of its active branch, at that z."""
    rng = np.random.default_rng(10)
    for _ in range(300):
        e = _random_tree(rng)
        z = _z(_random_spd(rng), rng.uniform(0, 2))
        v, f = e.evaluate(z)
        assert f.shape == (K,) and np.isclose(v, f @ z, rtol=1e-12, atol=1e-12)


def test_max_and_abs_expand_exactly_and_min_by_its_active_branch():
    """bound_forms: for a tree of max, |.| and positive sums (a conjunction) the forms give the
    expression exactly, max_f f.z' = e(z') at every z'; with a min inside (a disjunction) they
    bound it from above everywhere (a restriction) and are exact at the expansion point."""
    rng = np.random.default_rng(11)

    def leaf():
        return printed.Lin(printed.z_form(a=rng.normal(size=6), aa=rng.normal(size=21)))

    for _ in range(100):
        conj = printed.Sum((printed.Max((leaf(), leaf(), printed.Abs(leaf()))), printed.Abs(leaf()), leaf()),
                           (0.7, 1.3, 1.0))
        disj = printed.Sum((conj, printed.Min((leaf(), leaf()))), (1.0, 2.0))
        z0 = _z(_random_spd(rng), rng.uniform(0, 2))
        fc = printed.bound_forms(conj, z0, cap=10_000)
        fd = printed.bound_forms(disj, z0, cap=10_000)
        assert np.isclose(max(f @ z0 for f in fd), disj.evaluate(z0)[0])
        for _ in range(10):
            z1 = _z(_random_spd(rng), rng.uniform(0, 2))
            assert np.isclose(max(f @ z1 for f in fc), conj.evaluate(z1)[0])
            # a min is at most its active branch anywhere: the forms are an upper bound everywhere
            assert max(f @ z1 for f in fd) >= disj.evaluate(z1)[0] - 1e-9
        # past the cap, the active form stands for the node (exact at z0)
        one = printed.bound_forms(conj, z0, cap=1)
        assert len(one) == 1 and np.isclose(one[0] @ z0, conj.evaluate(z0)[0])


def _peg_state(name):
    spec = load_spec(PEG)
    st = next(s for s in spec.states if s.name == name)
    return spec, st


def test_ev_coefficients_reproduce_f1p_of_eq_10():
    """(22)-(23): F1p of an {e-v} contact is sum_j u^j (a_j cos theta' + b_j sin theta' + c_j)."""
    spec, st = _peg_state("left_side")
    contact = spec.contact(st, st.contacts[0])
    v0, feats = np.array(spec.v0), spec.features()
    tc, dc = 0.04, 1.7
    c0 = printed.ev_coefficients(contact, tc, dc, 0.0, v0, feats)
    c1 = printed.ev_coefficients(contact, tc, dc, 1.0, v0, feats) - c0
    rng = np.random.default_rng(12)
    for _ in range(50):
        a, mu = _random_spd(rng), rng.uniform(0, 1.5)
        th, u = rng.uniform(-0.05, 0.05), rng.uniform(-1.2, 1.2)
        wn, wt, _ = wrenches(contact, tc + th, dc + u)
        d = error_line_vectors(contact, tc + th, dc + u, feats)
        exact = mc.f1p(a, v0, d, wn, wt, mu)
        basis = np.array([[u ** j * x for x in (np.cos(th), np.sin(th), 1.0)] for j in range(4)])
        fit = np.einsum("jt,fjtk,k->f", basis, c0 + mu * c1, sym_vec(a))
        assert np.allclose(fit, exact, rtol=1e-9, atol=1e-12)


def test_ve_coefficients_reproduce_f1p_of_eq_33():
    """(33): F1p of a {v-e} contact at fixed delta is c1 cos^3 + c2 sin cos^2 + ... + c7."""
    spec, st = _peg_state("left_chamfer")
    contact = spec.contact(st, st.contacts[0])
    v0, feats = np.array(spec.v0), spec.features()
    rng = np.random.default_rng(13)
    for _ in range(30):
        d, tc = rng.uniform(0.0, 0.25), rng.uniform(-0.05, 0.05)
        c0 = printed.ve_coefficients(contact, tc, d, 0.0, v0, feats)
        c1 = printed.ve_coefficients(contact, tc, d, 1.0, v0, feats) - c0
        a, mu, th = _random_spd(rng), rng.uniform(0, 1.5), rng.uniform(-0.09, 0.09)
        wn, wt, _ = wrenches(contact, tc + th, d)
        exact = mc.f1p(a, v0, error_line_vectors(contact, tc + th, d, feats), wn, wt, mu)
        c, s = np.cos(th), np.sin(th)
        basis = np.array([c ** 3, s * c ** 2, c ** 2, s * c, s, c, 1.0])
        assert np.allclose(np.einsum("j,fjk,k->f", basis, c0 + mu * c1, sym_vec(a)), exact, rtol=1e-9, atol=1e-12)


def test_h_coefficients_reproduce_f2p_printed_and_corrected():
    """(54) with (47)-(48): sum of h_i (mu monomials), h_i = sum_j u^j (a cos^2 + b cos sin + c),
    equals -sigma F2p of the printed (13) (``eq13``) and of eq. (11) (``eq11``), contact 1 = {v-e}."""
    spec, st = _peg_state("two_point_ccw_tilt")
    i_ve, i_ev = [c.kind for c in st.contacts].index("v-e"), [c.kind for c in st.contacts].index("e-v")
    cve, cev = (spec.contact(st, st.contacts[i]) for i in (i_ve, i_ev))
    v0 = np.array(spec.v0)
    tc, dc, dve = 0.082, 0.46, 0.4
    sigma = float(st.rotation)
    rng = np.random.default_rng(14)
    for form, exact_f in (("eq13", mc.f2p_printed_eq13), ("eq11", mc.f2p)):
        h = printed.h_coefficients(cve, cev, tc, dc, dve, v0, form, -sigma)
        for _ in range(30):
            a = _random_spd(rng)
            th, u = rng.uniform(-0.005, 0.005), rng.uniform(-0.15, 0.15)
            m1, m2 = rng.uniform(0, 1.5, 2)
            w1, w2 = wrenches(cve, tc + th, dve), wrenches(cev, tc + th, dc + u)
            wn, wt = np.stack([w1[0], w2[0]]), np.stack([w1[1], w2[1]])
            exact = -sigma * exact_f(a, v0, wn, wt, np.array([m1, m2]))
            basis = np.array([[u ** j * x for x in (np.cos(th) ** 2, np.cos(th) * np.sin(th), 1.0)]
                              for j in range(3)])
            aa = np.array(monomials(sym_vec(a), 0.0))[2 * 6:2 * 6 + 21]
            hv = np.einsum("jt,ijtk,k->i", basis, h, aa)
            mono = np.array([m1 ** 2, m1 * m2, m2 ** 2, m1, m2, 1.0])
            assert np.isclose(hv @ mono, exact, rtol=1e-8, atol=1e-12)
        if form == "eq11":  # eq. (11) is bilinear in (mu1, mu2): no mu1^2, mu2^2 terms
            assert not np.any(h[0]) and not np.any(h[2])


def test_29_rows_match_the_paper_worked_by_hand():
    """(24)-(29) for one feature point, numbers in, numbers out: f_i = (a_i or a_i cos theta_M)
    + b_i sin(+-theta_M) + c_i (+ mu times the slopes), then delta_M max_i |f_i| - (1 - delta_M) |f_0|
    at each point (reading P2), or with s_M = max over all points and s_0 = min (27)-(28)."""
    a, b, c = [-2.0, 0.3, -0.1, 0.05], [0.5, 0.2, 0.1, 0.0], [0.4, -0.1, 0.05, 0.02]
    da, db, dc = [0.3, 0.0, 0.1, 0.0], [0.0, 0.1, 0.0, 0.0], [0.1, 0.0, 0.0, 0.2]
    c0 = np.array([[x * E0 for x in t] for t in zip(a, b, c)])
    c1 = np.array([[x * E0 for x in t] for t in zip(da, db, dc)])
    tm, dm, mu = 0.1, 0.4, 0.5
    z = _z(_A11, mu)
    rows = printed.cond29_rows("s", "P", "t0d0", c0, c1, tm, dm, "point")
    assert len(rows) == 8 and all(r.equation == "(29)" and r.never is None for r in rows)
    got = {(r.config, r.friction): r.expr.evaluate(z)[0] for r in rows}
    s, kap = np.sin(tm), np.cos(tm)
    # F0 at theta' = +theta_M, mu = 0: f_i = a_i + s b_i + c_i
    f = [-2.0 + s * 0.5 + 0.4, 0.3 + s * 0.2 - 0.1, -0.1 + s * 0.1 + 0.05, 0.05 + 0.0 + 0.02]
    assert np.isclose(got[("F0,theta'=+M", "mu=0")], 0.4 * max(abs(x) for x in f[1:]) - 0.6 * abs(f[0]))
    # FM at theta' = -theta_M, mu = mu_M: f_i = kap a_i - s b_i + c_i + mu (kap da_i - s db_i + dc_i)
    g = [kap * -2.0 - s * 0.5 + 0.4 + mu * (kap * 0.3 + 0.1), kap * 0.3 - s * 0.2 - 0.1 + mu * (-s * 0.1),
         kap * -0.1 - s * 0.1 + 0.05 + mu * (kap * 0.1), kap * 0.05 + 0.02 + mu * 0.2]
    want = 0.4 * max(abs(x) for x in g[1:]) - 0.6 * abs(g[0])
    assert np.isclose(got[("FM,theta'=-M", "mu=M")], want)
    # (29) in the paper's form, s0 / (sM + s0) > delta_M, agrees in sign
    assert (abs(g[0]) / (max(abs(x) for x in g[1:]) + abs(g[0])) > dm) == (want < 0)
    # the global rule: one row with s_M over every point and s_0 the least |f_0|
    (glob,) = printed.cond29_rows("s", "P", "t0d0", c0, c1, tm, dm, "global")
    pts = [r.expr.terms[0].evaluate(z)[0] for r in rows]  # each point's max_i |f_i|
    f0s = [r.expr.terms[1].evaluate(z)[0] for r in rows]
    assert np.isclose(glob.expr.evaluate(z)[0], 0.4 * max(pts) - 0.6 * min(f0s))
    # delta_M >= 1: flagged, never holds
    assert all(r.never for r in printed.cond29_rows("s", "P", "t0d0", c0, c1, tm, 1.2, "point"))


def test_36_to_41_match_the_paper_worked_by_hand():
    """(34)-(38): a = sum of max(c_k, c_k cos^k theta_M) over the cos-only terms + c7, a+ (a-) the
    max (min) over the terms with sin; (36) a, (37) a + a+ sin theta_M, (38) a - a- sin theta_M."""
    cs = [-1.0, 0.5, 0.3, -0.2, 0.1, -0.4, 0.2]
    tm = 0.1
    kap, s = np.cos(tm), np.sin(tm)
    e = printed.prop2_exprs([_num(x) for x in cs], tm)
    z = _z(_A11, 0.0)
    a = -1.0 * kap ** 3 + 0.3 + -0.4 * kap + 0.2
    a_plus = 0.5 + -0.2 * kap + 0.1
    a_minus = 0.5 * kap ** 2 + -0.2 + 0.1
    assert np.isclose(e["a"].evaluate(z)[0], a)
    assert np.isclose(e["a+a+ sin"].evaluate(z)[0], a + a_plus * s)
    assert np.isclose(e["a-a- sin"].evaluate(z)[0], a - a_minus * s)


def test_printed_proposition_2_is_sound_by_brute_force():
    """Where (36)-(38) hold, F1p of (33) is negative on the whole theta' range (a dense grid)."""
    rng = np.random.default_rng(15)
    tm = np.radians(5.0)
    th = np.linspace(-tm, tm, 2001)
    c, s = np.cos(th), np.sin(th)
    basis = np.stack([c ** 3, s * c ** 2, c ** 2, s * c, s, c, np.ones_like(c)], -1)
    z = _z(_A11, 0.0)
    held = 0
    for _ in range(3000):
        cs = rng.normal(size=7) * np.array([1, 3, 1, 3, 3, 1, 1])
        e = printed.prop2_exprs([_num(x) for x in cs], tm)
        if all(x.evaluate(z)[0] < 0 for x in e.values()):
            held += 1
            assert (basis @ cs).max() < 0
    assert held > 100


def test_q_and_h_bounds_match_the_paper_worked_by_hand():
    """(49)-(51): q_M = max(a cos^2 theta_M, a) + max(0, b sin, b cos sin) + c and q_m with min;
    Section V-A3a: S = {q_2 delta_M^2 +- q_1 delta_M + q_0 : q_j in {q_Mj, q_mj}}, h_M = max S."""
    tm, dm = 0.1, 0.3
    kap, s = np.cos(tm), np.sin(tm)
    z = _z(_A11, 0.0)
    q = (_num(-0.7), _num(-2.0), _num(0.4))
    qM, qm = printed.q_bounds(q, tm)
    assert np.isclose(qM.evaluate(z)[0], -0.7 * kap ** 2 + 0.0 + 0.4)
    assert np.isclose(qm.evaluate(z)[0], -0.7 + -2.0 * s + 0.4)
    hs = [(_num(1.0), _num(0.5), _num(-0.2)), (_num(-0.3), _num(0.0), _num(0.1)), (_num(0.2), _num(-1.0), _num(0.0))]
    hM, hm = printed.h_bounds(hs, tm, dm)
    qb = [(x * kap ** 2 if x < 0 else x) + max(0, y * s, y * kap * s) + w for x, y, w in
          [(1.0, 0.5, -0.2), (-0.3, 0.0, 0.1), (0.2, -1.0, 0.0)]]
    qn = [(x if x < 0 else x * kap ** 2) + min(0, y * s, y * kap * s) + w for x, y, w in
          [(1.0, 0.5, -0.2), (-0.3, 0.0, 0.1), (0.2, -1.0, 0.0)]]
    S = [q2 * dm ** 2 + sg * q1 * dm + q0 for sg in (1, -1) for q2 in (qb[2], qn[2]) for q1 in (qb[1], qn[1])
         for q0 in (qb[0], qn[0])]
    assert np.isclose(hM.evaluate(z)[0], max(S)) and np.isclose(hm.evaluate(z)[0], min(S))


def test_condition_8_rows_are_the_denominators_at_their_configurations():
    """(8): every printed (8) row is -D (one point, eq. (9)) or -det(Wn^T A W) (two points) at
    the boundary configuration and friction extreme its label names."""
    spec = load_spec(PEG)
    rng = np.random.default_rng(16)
    a, mu = _random_spd(rng), 0.7
    z = _z(a, mu)
    for name in ("left_side", "left_chamfer"):
        st = next(s for s in spec.states if s.name == name)
        contact = spec.contact(st, st.contacts[0])
        (tag, (tc, tm), [(dc, dm)]), = printed.local_boxes(st)
        rows = [r for r in (printed.prop1_printed(spec, st) if name == "left_side" else printed.prop2_printed(spec, st))
                if r.family == "cond8"]
        assert len(rows) == 2
        for r in rows:
            th = tc + (tm if "theta'=+M" in r.config else -tm if "theta'=-M" in r.config else 0.0)
            d = dc + (dm if "u=+M" in r.config else -dm if "u=-M" in r.config else 0.0)
            wn, wt, _ = wrenches(contact, th, d)
            assert np.isclose(r.expr.evaluate(z)[0], -mc.f1p_denominator(a, wn, wt, mu), rtol=1e-9)
    st = next(s for s in spec.states if s.name == "two_point_ccw_tilt")
    kinds = [c.kind for c in st.contacts]
    cve, cev = spec.contact(st, st.contacts[kinds.index("v-e")]), spec.contact(st, st.contacts[kinds.index("e-v")])
    dve = 0.5 * sum(st.contacts[kinds.index("v-e")].delta)
    (tag, (tc, tm), dboxes), = printed.local_boxes(st)
    dc, dm = dboxes[kinds.index("e-v")]
    rows, _ = printed.prop3_printed(spec, st, "eq11")
    rows = [r for r in rows if r.family == "cond8"]
    assert len(rows) == 12
    for r in rows:
        th = tc + (tm if "theta'=+M" in r.config else -tm)
        d = dc + (dm if "u=+M" in r.config else -dm)
        m1, m2 = {"mu=(M,0)": (mu, 0.0), "mu=(0,M)": (0.0, mu), "mu=(M,M)": (mu, mu)}[r.friction]
        w1, w2 = wrenches(cve, th, dve), wrenches(cev, th, d)
        _, _, det = mc.constrained_motion(a, np.array(spec.v0), np.stack([w1[0], w2[0]]), np.stack([w1[1], w2[1]]),
                                          np.array([m1, m2]))
        assert np.isclose(r.expr.evaluate(z)[0], -det, rtol=1e-9)


def test_56_fails_on_a_real_f2p_of_the_printed_13():
    """(56) on an actual two-point F2p: with the printed (13) (the only F2p with mu^2 terms, so the
    only one whose Hessian can be definite; eq. (11) is bilinear) the Hessian is negative definite,
    the stationary point lies beyond mu_M in both coordinates (56), the four corners are negative,
    and yet sigma F2p is positive on the edge mu1 = mu_M."""
    d = json.loads((Path(__file__).parent / "data" / "printed_56_counterexample.json").read_text())
    a, v0, wn, wt = (np.array(d[k]) for k in ("A", "v0", "wn", "wt"))
    mu_m, sg = d["mu_M"], d["sense_sign"]

    def g(m1, m2):
        return sg * float(mc.f2p_printed_eq13(a, v0, wn, wt, np.array([m1, m2])))

    # the quadratic (54) from 6 evaluations
    h6 = g(0, 0)
    h4, h1 = 0.5 * (g(1, 0) - g(-1, 0)), 0.5 * (g(1, 0) + g(-1, 0)) - h6
    h5, h3 = 0.5 * (g(0, 1) - g(0, -1)), 0.5 * (g(0, 1) + g(0, -1)) - h6
    h2 = g(1, 1) - h1 - h3 - h4 - h5 - h6
    hess = np.array([[2 * h1, h2], [h2, 2 * h3]])
    assert np.all(np.linalg.eigvalsh(hess) < 0)
    mu_s = np.linalg.solve(hess, -np.array([h4, h5]))
    assert printed.cond56(tuple(mu_s), (mu_m, mu_m))
    assert all(g(x, y) < 0 for x in (0.0, mu_m) for y in (0.0, mu_m))
    edge = max(g(mu_m, y) for y in np.linspace(0.0, mu_m, 201))
    assert edge > 1e-4
    # the corrected F2p of eq. (11) at the same configuration is bilinear: no definite case at all
    f11 = [float(mc.f2p(a, v0, wn, wt, np.array(m))) for m in ((1, 0), (-1, 0), (0, 0))]
    assert np.isclose(f11[0] + f11[1] - 2 * f11[2], 0.0, atol=1e-15)
