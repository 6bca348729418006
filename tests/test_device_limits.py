"""Device limits (issue 18 item 3): the condition rows against eigenvalues, the force cones against the sampled motion."""

from __future__ import annotations

import dataclasses
import math

import casadi as ca
import numpy as np
import pytest

import admsel
from admsel.device import condition_number
from admsel.exact import one_point_modes, sample_axis, two_point_modes
from admsel.force_rows import force_rows, unit_speed_v0
from admsel.geometry import two_point_samples, wrenches
from admsel.guarantee.insertion import DEFAULT_MAX_CONDITION, with_default_condition
from admsel.nlp import (N_CONDITION, blend_to_condition, build_nlp, condition_rows, condition_start, psd_factor,
                        with_max_condition)
from admsel.spec import Device
from problems import PEG, peg


def _random_a(rng, spread: float) -> np.ndarray:
    """A random SPD trace-1 A with eigenvalues spread over ``spread`` decades."""
    q, _ = np.linalg.qr(rng.standard_normal((3, 3)))
    lam = 10.0 ** rng.uniform(-spread, 0.0, 3)
    a = q @ np.diag(lam) @ q.T
    return a / np.trace(a)


def _condition_residual(a: np.ndarray, y: np.ndarray) -> float:
    a_s, y_s = ca.SX.sym("a", 3, 3), ca.SX.sym("y", N_CONDITION)
    f = ca.Function("f", [a_s, y_s], [ca.vertcat(*condition_rows(a_s, y_s))])
    return float(np.max(np.abs(np.array(f(a, y)))))


def test_condition_rows_hold_within_the_bound_exactly_when_the_condition_is_within_the_limit():
    """The rows put A's spectrum in [t, s] with s = w t; the limit is the bound w <= C."""
    rng = np.random.default_rng(0)
    for _ in range(40):
        a = _random_a(rng, 3.0)
        lam = np.linalg.eigvalsh(a)
        k = condition_number(a)
        for c in (0.5 * k, 0.999 * k, 1.001 * k, 3.0 * k):
            y = condition_start(a, c)
            t, s, w = y[:3]
            assert _condition_residual(a, y) < 1e-12
            assert t <= lam[0] * (1 + 1e-12) and lam[-1] <= s * (1 + 1e-12) and w >= k * (1 - 1e-12)
            assert (w <= c) == (k <= c), (k, c, w)
        # any solution of the rows bounds the condition by its w: perturb t, s inward and the rows break
        y = condition_start(a, 2 * k)
        for i, f in ((0, 1.01 * lam[0] / y[0]), (1, 0.99 * lam[-1] / y[1])):
            z = y.copy()
            z[i] *= f
            z[2] = z[1] / z[0]
            assert _condition_residual(a, z) > 1e-6


def test_psd_factor_is_lower_triangular_and_exact_also_when_singular():
    rng = np.random.default_rng(1)
    for rank in (3, 2, 1, 0):
        b = rng.standard_normal((3, rank))
        m = b @ b.T
        n = psd_factor(m)
        assert np.allclose(np.triu(n, 1), 0.0) and np.allclose(n @ n.T, m, atol=1e-12)


def test_blending_reaches_the_target_condition_and_keeps_the_trace():
    rng = np.random.default_rng(2)
    for _ in range(20):
        a = _random_a(rng, 5.0)
        for target in (1.0, 7.0, 500.0):
            b = blend_to_condition(a, target)
            assert np.trace(b) == pytest.approx(1.0) and condition_number(b) <= target * (1 + 1e-9)
            if condition_number(a) <= target:
                assert b is a


def _slide_forces(spec, a: np.ndarray, mu: float, n: int = 9) -> dict[str, float]:
    """Per state, the largest sampled contact force of the certified sliding (slide+, slide+/slide+), unit speed."""
    v0 = unit_speed_v0(spec)
    mus = sample_axis(0.0, mu, n)
    out = {}
    for st in spec.states:
        if len(st.contacts) == 1:
            con = spec.contact(st, st.contacts[0])
            th, de, m = np.meshgrid(sample_axis(*st.theta, n), sample_axis(*st.contacts[0].delta, n), mus,
                                    indexing="ij")
            wn, wt, _ = wrenches(con, th, de)
            modes = [x for x in one_point_modes(a, v0, wn, wt, m, stick=False) if x[0] == "slide+"]
        else:
            c1, c2 = (spec.contact(st, c) for c in st.contacts)
            th, _, (m1, m2), (wn1, wt1), (wn2, wt2) = two_point_samples(c1, c2, sample_axis(*st.theta, n * n), mus)
            modes = [x for x in two_point_modes(a, v0, wn1, wt1, wn2, wt2, m1, m2, sliding_only=True)
                     if x[0] == "slide+/slide+"]
        best = 0.0
        for _, ok, v in modes:
            w = np.linalg.solve(a, (v - v0).reshape(-1, 3).T).T.reshape(v.shape)
            f = np.hypot(w[..., 0], w[..., 1])
            best = max(best, float(f[ok].max()) if ok.any() else 0.0)
        out[st.name] = best
    return out


def _certified_force(cones, a: np.ndarray, mu: float) -> dict[str, float]:
    """Per state, the smallest F with which every cone (built with F = 1) holds: max |G z| / (c . z)."""
    out = {}
    for cb in cones:
        r, gap = cb.values(a, mu)
        norm_g = np.sqrt(np.maximum(gap + r * r, 0.0))
        out[cb.state] = float(np.max(norm_g / r)) if np.all(r > 0) else math.inf
    return out


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_force_cones_bound_the_sampled_sliding_forces(seed):
    """Where the cones hold with F, every sampled force of the certified sliding is <= F (and not far below)."""
    spec = peg()
    rows, cones = force_rows(spec, 1.0)
    assert {c.state for c in cones} == {r.state for r in rows}
    rng = np.random.default_rng(seed)
    tested = 0
    for _ in range(6):
        a = _random_a(rng, 2.5)
        mu = float(rng.uniform(0.05, 1.2))
        bound = _certified_force(cones, a, mu)
        sampled = _slide_forces(spec, a, mu)
        for state, f in bound.items():
            if not math.isfinite(f):
                continue  # the cones cannot hold with any F for this A: nothing is claimed
            tested += 1
            assert sampled[state] <= f * (1 + 1e-9), (state, sampled[state], f)
        # a contact that carries no force (the side edges) has no cone and no force
        for state in set(sampled) - set(bound):
            assert sampled[state] <= 1e-12
    assert tested >= 12


def test_force_cones_are_tight_at_the_paper_a():
    """The certificate is not vacuous: for the paper's A its bound is within 30 % of the sampled force."""
    spec = peg()
    _, cones = force_rows(spec, 1.0)
    a = np.array(admsel.PAPER_A) / np.trace(admsel.PAPER_A)
    bound = _certified_force(cones, a, admsel.PAPER_MU)
    sampled = _slide_forces(spec, a, admsel.PAPER_MU, n=13)
    assert max(sampled.values()) <= max(bound.values()) <= 1.3 * max(sampled.values())


def test_the_nlp_carries_the_limits_after_every_other_variable():
    spec = dataclasses.replace(peg(), device=Device(max_condition=250.0, max_force=30.0))
    rows, cones = force_rows(spec, 30.0)
    base = build_nlp(peg(), rows)
    nlp = build_nlp(spec, rows, None, cones)
    assert nlp.i_condition == base.x.shape[0] and nlp.x.shape[0] == base.x.shape[0] + N_CONDITION
    assert nlp.max_condition == 250.0 and nlp.families.count("condition") == 13
    moved = with_max_condition(nlp, 1000.0)  # the limit is a bound only: the same graph serves every C
    assert moved.g is nlp.g and moved.max_condition == 1000.0
    assert moved.ubx[nlp.i_condition + 2] == pytest.approx(1000.0) and nlp.ubx[nlp.i_condition + 2] == pytest.approx(250)
    n_cones = sum(len(c.labels) for c in cones)
    assert nlp.families.count("force") == sum(len(r.labels) for r in rows) + n_cones
    assert nlp.families[-n_cones:] == ("force",) * n_cones and nlp.labels[-1].endswith("|cone")


def test_insertion_defaults_to_a_condition_limit_and_none_lifts_it():
    spec = peg()
    assert with_default_condition(spec).device.max_condition == DEFAULT_MAX_CONDITION == 1000.0
    lifted = admsel.load(PEG).with_device(max_condition="none").spec
    assert with_default_condition(lifted).device.limits() == {}
    given = admsel.load(PEG).with_device(max_condition=250).spec
    assert with_default_condition(given).device.max_condition == 250.0


def test_flags_override_the_device_block_and_bad_values_are_one_line_errors(tmp_path, capsys):
    from admsel.cli import main

    doc = PEG.read_text() + "\ndevice:\n  max_condition: 300\n  max_force: 25\n"
    f = tmp_path / "peg.yaml"
    f.write_text(doc)
    p = admsel.load(f)
    assert p.spec.device == Device(300.0, 25.0)
    q = p.with_device(max_condition=50, max_force=None)
    assert q.spec.device == Device(50.0, 25.0)
    with pytest.raises(admsel.UsageError, match="max_condition 0.5"):
        p.with_device(max_condition=0.5)
    with pytest.raises(admsel.UsageError, match="unknown device limit"):
        p.with_device(max_stiffness=3)
    for flag, value in (("--max-condition", "0.9"), ("--max-force", "-1"), ("--max-force", "x")):
        assert main(["solve", str(f), flag, value, "-o", str(tmp_path / "r.json")]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and err.startswith(f"admsel solve: error: {flag} ")
    assert not (tmp_path / "r.json").exists()


def test_printed_and_sweep_refuse_device_limits(tmp_path):
    p = admsel.load(PEG).with_device(max_condition=100)
    with pytest.raises(admsel.UsageError, match="not with --conditions printed"):
        p.solve(guarantee=admsel.Printed())
    with pytest.raises(admsel.UsageError, match="admsel front"):
        p.sweep([5.0], output=tmp_path / "s.json")


@pytest.mark.slow
def test_solve_with_both_limits_meets_them():
    r = admsel.load(PEG).with_device(max_condition=100, max_force=20).solve(starts=2)
    assert r.status == "optimal" and r["exact_check"]["passed"]
    assert r["condition_number"] <= 100 and r["force_scale"]["max_force"] <= 20
    assert r["device"] == {"max_condition": 100.0, "max_force": 20.0, "max_condition_default": False,
                           "force_cones": r["device"]["force_cones"]} and r["device"]["force_cones"] > 0
    assert r.mu_M > 1.8  # the peg's instant optimum (1.8433) costs almost nothing to make buildable


@pytest.mark.slow
def test_insertion_solve_bounds_the_condition_by_its_default_and_says_so():
    r = admsel.load(PEG).solve(starts=2, guarantee="insertion")
    assert r.status == "optimal" and r["exact_check"]["passed"]
    assert r["device"]["max_condition"] == 1000.0 and r["device"]["max_condition_default"]
    assert r["condition_number"] <= 1000.0
    assert r["force_scale"]["max_force"] < 100  # the unlimited optimum's is 19,385
    text = r.summary()
    assert "condition <= 1000 (the default of --guarantee insertion" in text
    assert not any("condition number" in w for w in r["warnings"])
