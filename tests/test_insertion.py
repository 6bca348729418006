"""The whole-insertion guarantee (admsel.insertion): forms against the exact mechanics, every row
family against brute force (wherever the rows hold, the sampled exact condition holds), the
measure and the funnel, the initial set's first touch, and the pipeline end to end."""

from __future__ import annotations

import dataclasses
import json

import casadi as ca
import numpy as np
import pytest

from admsel import insertion as ins
from admsel.exact import _jam
from admsel.geometry import rot, two_point_pose, wrenches
from admsel.initial import InitialSet, first_contact, landing_problems, start_poses
from admsel.nlp import MU, build_nlp, l_to_a
from admsel.rows import max_mu_satisfied
from admsel.solve import solve
from problems import PAPER_A, ROOT, peg

GRID = {"n_theta": 21, "n_delta": 21, "n_mu": 7}
MIN_CASES = 5  # each soundness test must exercise the check this often


@pytest.fixture(scope="module")
def cert():
    return ins.prepare(peg(), funnel="measure")


@pytest.fixture(scope="module")
def solved(cert):
    """The peg's insertion optimum: ``(A, mu_M, z per no-jam piece, blocks, pieces)``."""
    blocks, _, pieces = ins.insertion_rows(cert.spec, cert.measure)
    nlp = build_nlp(cert.spec, blocks, [(p.label, p.gens) for p in pieces])
    sol = solve(nlp, blocks, n_starts=2, seed=0)
    assert sol.status == "optimal"
    z = sol.x[MU + 1:MU + 1 + 3 * len(pieces)].reshape(-1, 3)
    return l_to_a(sol.x), float(sol.x[MU]), z, blocks, pieces


def _near(rng, a, scale):
    """An SPD trace-1 admittance near ``a``."""
    g = rng.standard_normal((3, 3))
    b = a + scale * (g @ g.T) / 3
    return b / np.trace(b)


def _one(spec, st):
    return dataclasses.replace(spec, states=(st,))


# --------------------------------------------------------------------------------------------
# the forms against eqs. (5)-(7) and the exact modes


@pytest.mark.slow
def test_one_point_forms_are_the_sliding_motion(cert):
    """D, N, h'D and omega D against the slide+ motion of admsel.exact at random A, mu, configurations."""
    rng = np.random.default_rng(3)
    spec = cert.spec
    v0 = np.array(spec.v0)
    m = np.array([0.0, -1.0])
    for st in spec.states:
        if len(st.contacts) != 1:
            continue
        con = spec.contact(st, st.contacts[0])
        th = rng.uniform(*st.theta, 50)
        de = rng.uniform(*st.contacts[0].delta, 50)
        for _ in range(5):
            a = _near(rng, np.eye(3) / 3, 1.0)
            lam = rng.uniform(-1.0, 1.0)
            from admsel.conditions import monomials, sym_vec

            zc = np.array(monomials(sym_vec(a), 0.0))[:6]
            f0 = ins.one_point_forms(con, th, de, 0.0, v0, m)
            f1 = ins.one_point_forms(con, th, de, 1.0, v0, m)
            d, n, hd, wd = (x0 @ zc + lam * (x1 - x0) @ zc for x0, x1 in zip(f0, f1))
            wn, wt, _ = wrenches(con, th, de)
            w = wn + lam * wt
            dd = np.einsum("ni,ij,nj->n", wn, a, w)
            np.testing.assert_allclose(d, dd, atol=1e-12)
            phi = -(wn @ v0) / dd
            v = v0 + phi[:, None] * (w @ a.T)  # eq. (5) with (6)
            np.testing.assert_allclose(n, np.sum(v * wt, axis=1) * dd, atol=1e-12)
            np.testing.assert_allclose(wd, v[:, 2] * dd, atol=1e-12)
            hdot = np.sin(th) * v[:, 0] + np.cos(th) * v[:, 1]  # -m . R(theta) v, m = (0, -1)
            np.testing.assert_allclose(hd, hdot * dd, atol=1e-12)


def test_two_point_phi_and_direction_are_eq6_and_the_constraint(cert):
    rng = np.random.default_rng(4)
    spec = cert.spec
    v0 = np.array(spec.v0)
    m = np.array([0.0, -1.0])
    for st in spec.states:
        if len(st.contacts) != 2:
            continue
        c1, c2 = (spec.contact(st, c) for c in st.contacts)
        th = rng.uniform(*st.theta, 40)
        d1 = rng.uniform(*st.contacts[0].delta, 40)
        d2 = rng.uniform(*st.contacts[1].delta, 40)
        t = ins.two_point_direction(c1, c2, th, d1, d2, m)
        wn1, wt1, _ = wrenches(c1, th, d1)
        wn2, wt2, _ = wrenches(c2, th, d2)
        np.testing.assert_allclose(np.sum(t * wn1, 1), 0, atol=1e-12)
        np.testing.assert_allclose(np.sum(t * wn2, 1), 0, atol=1e-12)
        a = _near(rng, np.eye(3) / 3, 1.0)
        mu1, mu2 = 0.4, 0.7
        from admsel.conditions import monomials, sym_vec

        zc = np.array(monomials(sym_vec(a), 0.0))[:6]
        p0 = ins.two_point_phi_forms(c1, c2, th, d1, d2, 0.0, 0.0, v0)
        p1 = ins.two_point_phi_forms(c1, c2, th, d1, d2, 1.0, 1.0, v0)
        # phi1 det is affine in mu2 only, phi2 det in mu1 only: evaluate at (mu1, mu2)
        ph1 = p0[0] @ zc + mu2 * (p1[0] - p0[0]) @ zc
        ph2 = p0[1] @ zc + mu1 * (p1[1] - p0[1]) @ zc
        w1, w2 = wn1 + mu1 * wt1, wn2 + mu2 * wt2
        mm = np.stack([np.stack([np.einsum("ni,ij,nj->n", wn1, a, w1), np.einsum("ni,ij,nj->n", wn1, a, w2)], 1),
                       np.stack([np.einsum("ni,ij,nj->n", wn2, a, w1), np.einsum("ni,ij,nj->n", wn2, a, w2)], 1)], 1)
        phi = -np.linalg.solve(mm, np.stack([wn1 @ v0, wn2 @ v0], 1)[..., None])[..., 0]  # eq. (6)
        det = np.linalg.det(mm)
        np.testing.assert_allclose(ph1, phi[:, 0] * det, atol=1e-12)
        np.testing.assert_allclose(ph2, phi[:, 1] * det, atol=1e-12)
        v = v0 + (phi[:, :1] * w1 + phi[:, 1:] * w2) @ a.T  # eq. (7): parallel to t
        np.testing.assert_allclose(np.cross(v, t), 0, atol=1e-10)


# --------------------------------------------------------------------------------------------
# soundness: rows hold => the sampled exact condition holds


@pytest.mark.slow
def test_one_point_rows_are_sound(cert, solved):
    """Admittances near the optimum: at the largest mu where every row of a one-point state holds,
    every sample of its box has one motion (the state's sliding), descending and decreasing V."""
    a_opt = solved[0]
    blocks_all = solved[3]
    rng = np.random.default_rng(5)
    n = 0
    for st in cert.spec.states:
        if len(st.contacts) != 1:
            continue
        blocks = [b for b in blocks_all if b.state == st.name]
        for scale in (1e-6, 1e-5, 1e-4, 1e-3, 1e-2):
            a = _near(rng, a_opt, scale)
            mu = max_mu_satisfied(blocks, a, hi=3.0)
            if not np.isfinite(mu):
                continue
            res = ins.check_insertion(_one(cert.spec, st), cert.measure, a, mu, **GRID)
            assert res[0].violations == 0, (st.name, a.tolist(), mu, res[0].as_dict())
            n += 1
    assert n >= MIN_CASES, n


def test_one_point_check_fails_where_the_rows_fail(cert, solved):
    """The check can fail: above the state's mu limit the chamfer's exact conditions break too."""
    a = solved[0]
    st = next(s for s in cert.spec.states if "chamfer" in s.name)
    res = ins.check_insertion(_one(cert.spec, st), cert.measure, a, 1.5, **GRID)
    assert res[0].violations > 0


@pytest.mark.slow
def test_two_point_rows_are_sound(cert, solved):
    """At the largest mu where a two-point state's rows (motion, (8), phi) hold, every sample along
    the state has the forward sliding motion as its only sliding solution, descending and decreasing
    V; jams are the no-jam pieces' business (tested below), so only jam-type modes may fail here."""
    a_opt = solved[0]
    rng = np.random.default_rng(6)
    n = 0
    jam_modes = {"stick/stick", "stick/slide+", "stick/slide-", "slide+/stick", "slide-/stick"}
    for st in cert.spec.states:
        if len(st.contacts) != 2:
            continue
        blocks = [b for b in solved[3] if b.state == st.name]
        for scale in (1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1):
            a = _near(rng, a_opt, scale)
            mu = max_mu_satisfied(blocks, a, hi=3.0)
            if not np.isfinite(mu):
                continue
            res = ins.check_insertion(_one(cert.spec, st), cert.measure, a, mu, **GRID)[0]
            assert set(res.failures) <= jam_modes, (st.name, a.tolist(), mu, res.as_dict())
            n += 1
    assert n >= MIN_CASES, n


def _farkas(a: np.ndarray, mu: float, gens: np.ndarray, v0: np.ndarray) -> np.ndarray | None:
    """A certificate z of a no-jam piece for a fixed A (an LP, solved with IPOPT), or None."""
    z = ca.SX.sym("z", 3)
    t = ca.SX.sym("t")
    g = gens[..., 0] + mu * gens[..., 1]
    rows = ca.mtimes(ca.DM(g @ a), z) - t
    solver = ca.nlpsol("lp", "ipopt", {"x": ca.vertcat(z, t), "f": -t, "g": ca.vertcat(rows, ca.dot(ca.DM(v0), z))},
                       {"ipopt": {"print_level": 0, "sb": "yes"}, "print_time": False})
    r = solver(x0=np.zeros(4), lbx=[-10, -10, -10, -1], ubx=[10, 10, 10, 1],
               lbg=np.concatenate([np.zeros(len(g)), [1.0]]), ubg=np.full(len(g) + 1, np.inf))
    x = np.array(r["x"]).ravel()
    zz = x[:3]
    return zz if np.min(g @ a @ zz) > 1e-9 and zz @ v0 >= 1 - 1e-9 else None


def test_nojam_pieces_are_sound(cert, solved):
    """For admittances near the optimum and mu up to 1.2: where a piece has a certificate, no
    configuration along the state's curve in that piece can jam at any mu1, mu2 <= mu."""
    rng = np.random.default_rng(7)
    v0 = np.array(cert.spec.v0)
    pieces = solved[4]
    n = n_none = 0
    for scale in (1e-5, 1e-3, 1e-1):
        a = _near(rng, solved[0], scale)
        for mu in (0.4, 0.8, 1.2):
            for p in pieces[::3]:
                z = _farkas(a, mu, p.gens, v0)
                if z is None:
                    n_none += 1
                    continue
                st = next(s for s in cert.spec.states if p.label.startswith(s.name + "|"))
                c1, c2 = (cert.spec.contact(st, c) for c in st.contacts)
                for th in np.linspace(*p.theta, 7):
                    _, d1, d2 = two_point_pose(c1, c2, float(th))
                    wn1, wt1, _ = wrenches(c1, th, d1)
                    wn2, wt2, _ = wrenches(c2, th, d2)
                    mus = np.linspace(0, mu, 5)
                    m1, m2 = np.meshgrid(mus, mus)
                    jam = _jam(a, v0, *(np.broadcast_to(x, m1.shape + (3,)) for x in (wn1, wt1, wn2, wt2)), m1, m2)
                    assert not jam.any(), (p.label, mu, th)
                n += 1
    assert n >= MIN_CASES and n_none > 0, (n, n_none)  # some pieces do jam at the larger mu


def test_the_solved_certificates_hold_along_the_curve(cert, solved):
    a, mu, z, _, pieces = solved
    v0 = np.array(cert.spec.v0)
    for zi, p in zip(z, pieces):
        g = p.gens[..., 0] + mu * p.gens[..., 1]
        assert np.min(g @ a @ zi) > 0 and zi @ v0 >= 1 - 1e-9, p.label


# --------------------------------------------------------------------------------------------
# measure, funnel, initial set


def test_k_makes_the_initial_measure_fit_theta(cert):
    m = cert.measure
    th0 = np.linspace(*cert.initial.theta, 401)
    h0 = start_poses(cert.spec, cert.initial, th0, np.zeros_like(th0))[:, 1]
    assert np.max(np.abs(th0) + m.k * (h0 - m.h_min)) <= m.tilt_max + 1e-9
    assert np.max(np.abs(th0) + 1.01 * m.k * (h0 - m.h_min)) > m.tilt_max  # the largest such k
    assert m.h_min < min(ins.box_heights(cert.enumerated))


def test_funnel_keeps_every_pose_a_motion_can_reach(cert):
    """Each cut state's tilt bound is V_max - k h over its box: every pose of the enumerated box
    with |theta| <= V_max - k h (the funnel) lies in the cut box."""
    m = cert.measure
    cut = {s.name: s for s in cert.spec.states}
    for st in cert.enumerated.states:
        con1 = cert.enumerated.contact(st, st.contacts[0])
        th = np.linspace(*st.theta, 201)
        if len(st.contacts) == 1:
            d = np.linspace(*st.contacts[0].delta, 41)
            t, dd = np.meshgrid(th, d)
            r, _, _, c = con1.frame(t, dd)
            h = (c - rot(t, r))[..., 1]
        else:
            c2 = cert.enumerated.contact(st, st.contacts[1])
            t = th
            h = np.array([two_point_pose(con1, c2, float(x))[0][1] for x in th])
        inside = np.abs(t) <= m.v_max - m.k * h
        if st.name not in cut:
            assert not inside.any(), st.name
            continue
        lo, hi = cut[st.name].theta
        assert np.all((t[inside] >= lo - 1e-12) & (t[inside] <= hi + 1e-12)), st.name


@pytest.mark.slow
def test_simulated_insertions_never_let_the_measure_grow(cert, solved):
    from admsel.simulate import simulate

    a, mu = solved[0], solved[1]
    r = simulate(peg(), a, mu, trials=40, seed=2, record=40, initial=cert.initial)
    assert r["success_rate"] == 1.0
    k = cert.measure.k
    for tr in r["trajectories"]:
        tr = np.array(tr)
        v = np.abs(tr[:, 2]) + k * tr[:, 1]
        assert np.all(np.diff(v) <= 1e-6)  # one step's integration and push-out error at most
        assert np.abs(tr[:, 2]).max() <= cert.measure.tilt_max


def test_first_contact_is_the_first_touch(cert):
    """Against a brute-force fall: the part moved in small steps until its polygon meets the solid."""
    import shapely

    from admsel.enumerate import fixture_solid
    from admsel.enumerate import enumeration_problem

    spec = cert.spec
    pb = enumeration_problem(spec.part_vertices, spec.part_order, spec.fixture_vertices, spec.fixture_edges,
                             spec.v0, 5.0, spec.enumeration)
    solid = fixture_solid(pb)
    rng = np.random.default_rng(8)
    init = InitialSet(cert.initial.theta, (-0.3, 0.3), 0.05)
    poses = start_poses(spec, init, rng.uniform(*init.theta, 12), rng.uniform(-0.3, 0.3, 12))
    fc = first_contact(spec, poses)
    body = np.array([spec.part_vertices[k] for k in spec.part_order])
    for i, p in enumerate(poses):
        d = rot(p[2], np.array(spec.v0[:2]))
        poly = lambda tau: shapely.Polygon(p[:2] + tau * d + rot(p[2], body))  # noqa: E731
        tau = fc["tau"][i]
        assert not poly(tau - 1e-6).intersects(solid)
        assert poly(tau + 1e-6).intersects(solid)


def test_landing_beyond_the_chamfer_is_refused(cert):
    spec = cert.spec
    wide = InitialSet(cert.initial.theta, (-0.2, 0.2), 0.02)
    probs = landing_problems(spec, wide)
    assert probs and "edge chain" in probs[0]
    assert not landing_problems(spec, cert.initial)


# --------------------------------------------------------------------------------------------
# the pipeline


@pytest.mark.slow
def test_solve_verify_simulate_insertion_end_to_end(tmp_path):
    from admsel.cli import main

    out = tmp_path / "peg-insertion.json"
    assert main(["solve", str(ROOT / "problems" / "peg.yaml"), "--guarantee", "insertion", "--funnel", "measure",
                 "-o", str(out), "--max-condition", "none", "--quiet"]) == 0  # the committed optimum: no condition limit
    rep = json.loads(out.read_text())
    assert rep["status"] == "optimal" and rep["guarantee"] == "insertion" and rep["model"] == "rigid"
    assert rep["mu_M"] == pytest.approx(0.825849, abs=1e-6)
    assert rep["exact_check"]["passed"] and rep["no_jam"] == "certified"
    for key in ("initial_set", "certified_set", "measure"):
        assert key in rep
    ver = tmp_path / "v.json"
    assert main(["verify", str(out), "-o", str(ver), "--grid", "21,21,7", "--quiet"]) == 0
    assert json.loads(ver.read_text())["guarantee"] == "insertion"
    sim = tmp_path / "s.json"
    assert main(["simulate", str(ROOT / "problems" / "peg.yaml"), "--A", str(out), "--mu", str(rep["mu_M"]),
                 "--trials", "200", "--mu-spread", "-o", str(sim), "--quiet"]) == 0
    s = json.loads(sim.read_text())
    assert s["success_rate"] == 1.0 and s["initial_set"] == {k: rep["initial_set"][k]
                                                             for k in ("theta_deg", "lateral", "height")}


def test_the_papers_a_fails_the_insertion_check(cert):
    """The check is not vacuous: the paper's A lets the tilt grow on the chamfers too fast."""
    a = PAPER_A / np.trace(PAPER_A)
    res = ins.check_insertion(cert.spec, cert.measure, a, 0.5, **GRID)
    assert sum(r.violations for r in res) > 0


@pytest.mark.slow
def test_bad_inputs_are_one_line_errors(tmp_path, capsys):
    import yaml

    from admsel.cli import main

    doc = yaml.safe_load((ROOT / "problems" / "peg.yaml").read_text())
    del doc["enumeration"]
    p = tmp_path / "noenum.yaml"
    p.write_text(yaml.safe_dump(doc))
    assert main(["solve", str(p), "--guarantee", "insertion", "-o", str(tmp_path / "x.json")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "enumeration: is missing" in err
    doc = yaml.safe_load((ROOT / "problems" / "peg.yaml").read_text())
    doc["initial"] = {"lateral": [-0.25, 0.25]}
    p.write_text(yaml.safe_dump(doc))
    assert main(["solve", str(p), "--guarantee", "insertion", "-o", str(tmp_path / "x.json")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and ": initial: " in err
    assert main(["solve", str(ROOT / "problems" / "peg.yaml"), "--guarantee", "insertion", "--no-jam",
                 "-o", str(tmp_path / "x.json")]) == 2
    assert main(["solve", str(ROOT / "problems" / "peg.yaml"), "--guarantee", "insertion", "--tilt-max", "4",
                 "-o", str(tmp_path / "x.json")]) == 2
    assert "beyond the certified tilt" in capsys.readouterr().err
    assert not (tmp_path / "x.json").exists()
