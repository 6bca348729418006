"""The 3-D contact search, the sampled 3-D check and the scenario program (issue 21 items 2-4).

Brute force where there is one: the translation to the next contact against a bisection on the
separating-axis penetration; the closed-form worst friction of a one-contact row against a dense
sample of the cone; the two-contact rows' bordered determinant against a direct solve; and the
one-contact rows, where they hold, against every exact mode of the contact (the sufficient
condition implies the exact one); the no-stick row against the exact solver's sticking mode.
Floats are compared with a relative tolerance REL.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from admsel.spatial import check as K
from admsel.spatial import design as D
from admsel.spatial.contact import (Solid, contacts_at, degenerate, drop, next_contact, penetration,
                                    placed_fixture)
from admsel.spatial.lift import lift_planar, rcc_spatial
from admsel.spatial.quasistatic import jacobian, one_contact_modes
from admsel.spatial.spec import load_spatial, rotation

ROOT = Path(__file__).resolve().parents[1]
PEG3D = ROOT / "problems" / "peg3d.yaml"
REPORT = ROOT / "results" / "peg3d.json"
REL = 1e-9
PAPER_A = np.array([[24.2029, -1.6472, -2.6031], [-1.6472, 35.7328, 0.0004], [-2.6031, 0.0004, 0.5331]])


@pytest.fixture(scope="module")
def spec():
    return load_spatial(PEG3D)


@pytest.fixture(scope="module")
def confs(spec):
    return K.configurations(spec, 40, 7)


def test_a_square_peg_offset_along_x_lands_with_two_corners_on_the_chamfer(spec):
    # zero rotation, origin at x = 0.105: B1 and B2 (x = 1.105) land on wall_px's chamfer, the plane through
    # (1.1, ., 1.3232233) and (1.2767767, ., 1.5), so at z = 1.3282233: the origin 1.5 higher
    first = drop(spec, (0.0, 0.0, 0.0), (0.105, 0.0))[0]
    assert first.state == "{v-f,v-f}"
    np.testing.assert_allclose(first.position, [0.105, 0.0, 1.323223305 + 0.005 + 1.5], rtol=REL)
    for c in first.contacts:
        np.testing.assert_allclose(c.normal, [-math.sqrt(0.5), 0.0, math.sqrt(0.5)], rtol=REL, atol=1e-12)


def test_every_configuration_touches_without_penetrating(spec, confs):
    fx = placed_fixture(spec)
    assert len(confs) > 40 and {c.state for c in confs} >= {"{v-f}", "{e-e}", "{e-e,v-f}"}
    for c in confs:
        part = Solid.of(spec.part, c.rotation(), np.array(c.position))
        assert penetration(part, fx) <= 1e-9
        assert not degenerate(c.contacts, 1e-9)
        for k in c.contacts:
            x, n = np.array(k.point), np.array(k.normal)
            # the point is on both surfaces: inside neither solid by more than the tolerance, on a face of each
            for s in (part, fx[k.key[2]]):
                dist = x @ s.normals.T - s.offsets
                assert dist.max() <= 1e-8 and abs(dist.max()) <= 1e-8
            assert abs(np.linalg.norm(n) - 1) < 1e-12
            # the normal points into the part: moving the part along it opens the contact
            assert ((part.vertices - x) @ n >= -1e-8).all()


def _bisect(part, fx, u, lo, hi):
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if penetration(part.moved(mid * u), fx) <= 1e-12 else (lo, mid)
    return hi


def test_the_next_contact_is_where_a_bisection_on_penetration_puts_it(spec):
    fx = placed_fixture(spec)
    rng = np.random.default_rng(3)
    for _ in range(12):
        r = rotation(*np.radians(rng.uniform(-5, 5, 3)))
        part = Solid.of(spec.part, r, [rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), 3.2])
        u = np.array([rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), -1.0])
        u /= np.linalg.norm(u)
        lam = next_contact(part, fx, u, set(), 1e-9)
        assert penetration(part.moved(lam * u), fx) <= 1e-9
        assert math.isclose(lam, _bisect(part, fx, u, 0.0, lam + 1.0), rel_tol=1e-7)
        assert contacts_at(part.moved(lam * u), fx, 1e-9)


def test_line_vectors_give_the_rate_of_each_feature_points_squared_error(spec):
    r, p = rotation(0.03, -0.05, 0.02), np.array([0.04, -0.07, 2.5])
    d, dist = K.line_vectors(spec.features(), r, p)
    t = np.array([0.1, -0.2, -1.0, 0.05, 0.02, -0.03])
    h = 1e-6
    for i, q in enumerate(spec.features()):
        # move the body by the body twist t for h: x(h) = R (q + h (v + w x q)) + p to first order
        x0 = r @ q + p
        x1 = r @ (q + h * (jacobian(q) @ t)) + p
        rate = (np.sum((x1 - q) ** 2) - np.sum((x0 - q) ** 2)) / (2 * h)
        assert math.isclose(d[i] @ t, rate, rel_tol=1e-5)
        assert math.isclose(dist[i], np.linalg.norm(x0 - q), rel_tol=REL)


def _x_of(a_scaled):
    return D.a_to_x(a_scaled, 0.0, 1.0 / 999)


def test_one_contact_rows_take_the_worst_friction_of_the_whole_cone(spec, confs):
    """``c . n + mu |P c|`` is the largest ``c . f`` over ``f = n + mu s``, ``|s| <= 1``: against 4000 sampled s."""
    fun = D.one_contact_rows(len(spec.feature_points))
    x = _x_of(lift_planar(PAPER_A))
    x[-1] = 0.6
    p1, _ = D.design_data(spec, confs, D.x_to_a(x, 1.0 / 999), 0.6)
    rows = np.array(fun.map(p1.shape[1])(x, 1.0 / 999, p1))
    a = D.x_to_a(x, 1.0 / 999)
    rng = np.random.default_rng(1)
    nf = len(spec.feature_points)
    for col in range(p1.shape[1]):
        p = p1[:, col]
        n, d, v0, q = p[:3], p[3:3 + 6 * nf].reshape(nf, 6), p[3 + 6 * nf:9 + 6 * nf], p[9 + 6 * nf:]
        j = jacobian(q)
        u0 = n @ j @ v0
        tang = rng.standard_normal((4000, 3))
        tang -= np.outer(tang @ n, n)
        tang /= np.linalg.norm(tang, axis=1, keepdims=True)
        tang[2000:] *= np.sqrt(rng.uniform(0, 1, (2000, 1)))  # half on the cone's edge, half inside
        fs = n + 0.6 * tang
        g = j @ a @ j.T
        assert (-(fs @ g @ n) + D.MARGIN <= rows[0, col] + 1e-9).all()
        for i in range(nf):
            c = (d[i] @ v0) * (g @ n) - u0 * (j @ a @ d[i])
            worst = (fs @ c).max() + D.MARGIN
            assert worst <= rows[1 + i, col] + 1e-9 and rows[1 + i, col] - worst < 1e-5 * np.linalg.norm(c) + 1e-6


def test_two_contact_rows_are_the_bordered_determinant_of_the_sliding_motion(spec, confs):
    """Each row ``(d . t) det M`` against the motion solved directly for the same friction directions."""
    fun = D.two_contact_rows(len(spec.feature_points))
    x = _x_of(lift_planar(PAPER_A))
    x[-1] = 0.4
    a = D.x_to_a(x, 1.0 / 999)
    _, p2 = D.design_data(spec, confs, a, 0.4)
    assert p2.shape[1] > 20
    rows = np.array(fun.map(p2.shape[1])(x, 1.0 / 999, p2))
    nf = len(spec.feature_points)
    for col in range(0, p2.shape[1], 7):
        p = p2[:, col]
        ns, ss, qs = [p[0:3], p[9:12]], [p[3:6], p[12:15]], [p[6:9], p[15:18]]
        d, v0 = p[18:18 + 6 * nf].reshape(nf, 6), p[18 + 6 * nf:]
        js = [jacobian(q) for q in qs]
        cols = [a @ js[k].T @ (ns[k] + 0.4 * ss[k]) for k in range(2)]
        m = np.array([[ns[i] @ js[i] @ cols[k] for k in range(2)] for i in range(2)])
        phi = np.linalg.solve(m, -np.array([ns[i] @ js[i] @ v0 for i in range(2)]))
        t = v0 + phi[0] * cols[0] + phi[1] * cols[1]
        for i in range(2):  # both contacts keep touching
            assert abs(ns[i] @ js[i] @ t) < 1e-9
        assert math.isclose(-rows[0, col] + D.MARGIN, np.linalg.det(m), rel_tol=1e-9, abs_tol=1e-12)
        for i in range(nf):
            assert math.isclose(rows[1 + i, col] - D.MARGIN, (d[i] @ t) * np.linalg.det(m), rel_tol=1e-8,
                                abs_tol=1e-12)


def test_where_the_one_contact_rows_hold_every_exact_mode_reduces_error(spec):
    """The sufficient condition implies the exact one: every consistent free or sliding mode (exact cone)."""
    confs = [c for c in K.configurations(spec, 40, 11) if len(c.contacts) == 1]
    fun = D.one_contact_rows(len(spec.feature_points))
    v0 = np.array(spec.v0, float)
    held = 0
    for a6, mu in ((lift_planar(PAPER_A), 0.3), (rcc_spatial(1.0, 1.0, 1.0, 1.0, -1.5), 0.5),
                   (np.diag([1.0, 1.0, 0.05, 0.2, 0.2, 1.0]), 0.8)):
        x = _x_of(a6)
        x[-1] = mu
        a = D.x_to_a(x, 1.0 / 999)
        for c in confs:
            p1, _ = D.design_data(spec, [c], a, mu)
            if not p1.shape[1] or np.array(fun(x, 1.0 / 999, p1)).max() > 0:
                continue
            held += 1
            d, dist = K.line_vectors(spec.features(), c.rotation(), np.array(c.position))
            for m in (0.0, mu / 2, mu):
                for mo in one_contact_modes(a, v0, *K.body_contacts(c)[0], *K.body_contacts(c)[1], m):
                    if mo.name != "stick":
                        assert K.margin(d, dist, mo.twist, 1.0) < 0, (mo.name, m)
    assert held >= 10


def test_the_check_finds_an_admittance_that_steers_the_part_away(spec):
    # lateral motion coupled to the axial force: a chamfer contact pushes the part sideways, off its mate
    a = np.eye(6) * 0.2
    a[0, 2] = a[2, 0] = 0.19
    a[1, 2] = a[2, 1] = 0.19
    a[2, 2] = 0.4
    rep = K.check_spatial(spec, a, 0.3, walks=10, n_mu=2)
    assert not rep["passed"] and rep["violations"] > 0 and rep["worst"]["margin"] > 0 and rep["worst"]["violating"]
    assert rep["model"] == "sampled-3d"


def test_the_compliance_centre_of_an_rcc_is_its_centre():
    for z in (-1.5, 0.0, 2.0):
        np.testing.assert_allclose(D.compliance_centre(rcc_spatial(0.7, 0.3, 1.1, 0.5, z)), [0, 0, z], atol=1e-12)


def test_a_small_solve_is_re_checked_and_reports_a_6x6_spd_a():
    from admsel import solve_spatial

    r = solve_spatial(PEG3D, starts=1, design_walks=6, check_walks=6, n_mu=2).to_dict()
    assert r["dimension"] == 3 and r["exact_check"]["model"] == "sampled-3d"
    a = np.array(r["A"])
    assert a.shape == (6, 6) and np.allclose(a, a.T) and np.linalg.eigvalsh(a).min() > 0
    assert r["status"] == ("optimal" if r["exact_check"]["passed"] else "recheck_failed")
    assert 0 < r["mu_M"] < 5 and len(r["compliance_center"]) == 3


@pytest.mark.skipif(not REPORT.exists(), reason="results/peg3d.json not generated")
def test_the_committed_3d_optimum_passes_a_fresh_sample():
    from admsel import verify_spatial

    rep = json.loads(REPORT.read_text())
    assert rep["status"] == "optimal" and rep["exact_check"]["passed"]
    v = verify_spatial(REPORT, walks=15, n_mu=3, seed=9)
    assert v["passed"], v["exact_check"]["worst"]


def test_the_no_stick_row_holds_exactly_where_the_contact_cannot_stick(spec, confs):
    """Row ``< 0`` iff the exact one-contact solver finds no sticking mode (its force outside the cone)."""
    fun = D.no_stick_row()
    nf = len(spec.feature_points)
    seen = {True: 0, False: 0}
    for a6, mu in ((lift_planar(PAPER_A), 0.3), (rcc_spatial(1.0, 1.0, 1.0, 1.0, -1.5), 0.5),
                   (np.diag([1.0, 1.0, 0.05, 0.2, 0.2, 1.0]), 0.8), (lift_planar(PAPER_A), 1.5)):
        x = _x_of(a6)
        x[-1] = mu
        a = D.x_to_a(x, 1.0 / 999)
        p1, _ = D.design_data(spec, confs, a, mu)
        for col in range(p1.shape[1]):
            p = p1[:, col]
            n, v0, q = p[:3], p[3 + 6 * nf:9 + 6 * nf], p[9 + 6 * nf:]
            row = float(fun(x, 1.0 / 999, np.concatenate([n, jacobian(q) @ v0, q])))
            if abs(row) < 1e-6 * np.abs(a).max() ** 3:  # on the cone's edge: either answer is right
                continue
            sticks = any(mo.name == "stick" for mo in one_contact_modes(a, v0, q, n, mu))
            assert sticks == (row > 0), (row, mu)
            seen[sticks] += 1
    assert seen[True] >= 5 and seen[False] >= 5, seen


def test_the_back_off_finds_the_largest_friction_the_check_passes():
    """A check that passes below 0.3137 (and a noisy one that fails everywhere): the bisection's answer."""
    lines = []
    mu, rep = D.back_off(lambda m: {"passed": m <= 0.3137, "violations": int(m > 0.3137)}, 0.5, lines.append)
    assert 0.3137 - 0.5 / 2**D.BACKOFF_STEPS <= mu <= 0.3137 and rep["passed"] and len(lines) == D.BACKOFF_STEPS
    assert D.back_off(lambda m: {"passed": False, "violations": 1}, 0.5, lines.append) == (0.5, None)


def test_verify_of_a_3d_spec_through_the_cli_takes_walks_and_seed(tmp_path, capsys):
    from admsel.cli import main

    out = tmp_path / "v.json"
    a = lift_planar(PAPER_A)
    af = tmp_path / "a.json"
    af.write_text(json.dumps(a.tolist()))
    code = main(["verify", str(PEG3D), "--A", str(af), "--mu", "0.2", "--walks", "3", "--seed", "5", "-o", str(out)])
    rep = json.loads(out.read_text())
    assert code == (0 if rep["passed"] else 1)
    assert (rep["exact_check"]["walks"], rep["exact_check"]["seed"], rep["exact_check"]["guarantee"]) == (3, 5, "rigid")
    assert "sampled, not a certificate" in capsys.readouterr().out
    planar = tmp_path / "p.json"
    assert main(["verify", str(ROOT / "results" / "peg.json"), "--walks", "3", "-o", str(planar)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--walks: for a 3-D target only" in err and not planar.exists()


def test_a_stick_certificate_is_never_found_where_two_contacts_can_both_stick(spec, confs):
    """Farkas: a certificate (margin > 0) implies the exact two-contact solver finds no stick/stick mode.

    And where the certificate has a margin, the design's rows (:func:`no_stick_pair_rows`) hold at it.
    """
    from admsel.spatial.quasistatic import two_contact_modes

    pp = D.pair_data(spec, [c for c in confs if len(c.contacts) == 2])
    v0 = np.array(spec.v0, float) / np.linalg.norm(spec.v0)
    rows = D.no_stick_pair_rows()
    seen = {"certified": 0, "sticks": 0}
    for a6 in (lift_planar(PAPER_A), rcc_spatial(1.0, 1.0, 1.0, 1.0, -1.5), np.diag([1.0, 1.0, 0.05, 0.2, 0.2, 1.0])):
        x = _x_of(a6)
        a = D.x_to_a(x, 1.0 / 999)
        for mu in (0.3, 0.8, 1.5):
            x[-1] = mu
            for k in range(pp.shape[1]):
                p = pp[:, k]
                z, t = D.stick_certificate(a, p, mu)
                if t > D.MARGIN:  # the design's rows hold at the certificate
                    assert np.array(rows(x, 1.0 / 999, z, p)).max() <= 1e-12, (mu, k, t)
                modes = two_contact_modes(a, v0, (p[3:6], p[9:12]), (p[0:3], p[6:9]), mu)
                sticks = any(m.name == "stick/stick" for m in modes)
                assert not (t > 0 and sticks), (mu, k, t)
                assert np.linalg.norm(z) <= 1 + 1e-12
                seen["certified"] += t > 0
                seen["sticks"] += sticks
    assert seen["certified"] >= 20 and seen["sticks"] >= 10, seen


def test_a_failed_rigid_check_names_a_stick_as_its_worst_sample(spec):
    """The lifted planar insertion optimum sticks on two chamfers at mu 0.5: the worst is that stick, not a margin."""
    a = lift_planar(np.array(json.loads((ROOT / "results" / "peg-insertion.json").read_text())["A"]))
    rep = K.check_spatial(spec, a, 0.5, walks=20, n_mu=3, seed=1, model="rigid")
    w = rep["worst"]
    assert rep["violations"] > 0 and w["violating"] and w["margin"] is None and "stick" in w["mode"], w
    assert K.check_spatial(spec, a, 0.5, walks=20, n_mu=3, seed=1, model="sliding")["worst"]["violating"] is False
