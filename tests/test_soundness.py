"""Soundness: wherever the compiled sufficient conditions hold, the exact condition holds.

For random admittances A we take, per state, the largest mu_M at which every certificate row of
that state holds (the tightest case), then sample eq. (7) with Section II-A's friction rule over
the state's box and mu in [0, mu_M] and require every consistent sliding motion to reduce error.
"""

from dataclasses import replace

import numpy as np
import pytest

from admsel.conditions import PROPOSITIONS, rows_numpy
from admsel.exact import check_all
from admsel.rows import max_mu_satisfied
from problems import FAMILIES, PAPER_A, peg, random_spd, synthetic

GRID = {"n_theta": 31, "n_delta": 31, "n_mu": 9}
N_A = 60
# the sense of rotation that random admittances satisfy often for each synthetic geometry
# (the mirror image then exercises the other sense)
SENSE = {"e-v,v-e": "cw", "e-v,e-v": "ccw", "v-e,v-e": "ccw"}
MIN_CASES = 5  # each family must actually exercise the check


def _cases(spec, n_a, seed):
    rng = np.random.default_rng(seed)
    for st in spec.states:
        blocks, _ = PROPOSITIONS[st.type](spec, st)
        one = replace(spec, states=(st,))
        for _ in range(n_a):
            a = random_spd(rng)
            mu = max_mu_satisfied(blocks, a, hi=3.0)
            if np.isfinite(mu):
                yield one, a, mu


@pytest.mark.slow
@pytest.mark.parametrize("mirror", [False, True])
@pytest.mark.parametrize("family", FAMILIES)
def test_synthetic_family_is_sound(family, mirror):
    """Every family, and its mirror image (which flips every sense of rotation and sliding)."""
    spec = synthetic(family, SENSE.get(family, "cw"), mirror=mirror)
    blocks, _ = PROPOSITIONS[family](spec, spec.states[0])
    rng = np.random.default_rng(11)
    n = 0
    for _ in range(N_A):
        a = random_spd(rng)
        if mirror:  # the mirror image of an admittance: flip the signs coupling x with y and w
            s = np.diag([-1.0, 1.0, -1.0])
            a = s @ a @ s
        mu = max_mu_satisfied(blocks, a, hi=3.0)
        if not np.isfinite(mu):
            continue
        res = check_all(spec, a, mu, **GRID)
        assert all(x.violations == 0 for x in res), (a.tolist(), mu, [x.as_dict() for x in res])
        n += 1
    assert n >= MIN_CASES, n


def test_mirror_image_gives_the_same_mu():
    """A consistency check of every sign convention: mirrored problem, mirrored A, same bound."""
    s = np.diag([-1.0, 1.0, -1.0])
    rng = np.random.default_rng(3)
    for family in FAMILIES:
        b0 = PROPOSITIONS[family](synthetic(family), synthetic(family).states[0])[0]
        m = synthetic(family, mirror=True)
        b1 = PROPOSITIONS[family](m, m.states[0])[0]
        for _ in range(10):
            a = random_spd(rng)
            mu0, mu1 = max_mu_satisfied(b0, a, hi=3.0), max_mu_satisfied(b1, s @ a @ s, hi=3.0)
            assert (np.isnan(mu0) and np.isnan(mu1)) or mu0 == pytest.approx(mu1, abs=1e-7), family


@pytest.mark.slow
def test_peg_states_are_sound_for_random_a():
    spec = peg()
    per_state = {}
    for one, a, mu in _cases(spec, 25, seed=5):
        res = check_all(one, a, mu, **GRID)
        assert all(r.violations == 0 for r in res), (one.states[0].name, a.tolist(), mu)
        per_state[one.states[0].name] = per_state.get(one.states[0].name, 0) + 1
    assert len(per_state) >= 6, per_state


def test_paper_a_at_its_own_mu_is_error_reducing_and_satisfies_our_rows():
    from admsel.conditions import build_rows

    spec = peg()
    blocks, _ = build_rows(spec)
    a = PAPER_A / np.trace(PAPER_A)
    assert rows_numpy(blocks, a, 0.8314).max() < 0
    assert all(r.violations == 0 for r in check_all(spec, a, 0.8314, **GRID))


def test_exact_check_names_a_violation():
    """A deliberately wrong admittance fails, and the failing configuration is reported."""
    spec = peg()
    a = np.diag([1.0, 1.0, 50.0])  # rotationally soft, no coupling: tilts toward the wall
    res = {r.state: r for r in check_all(spec, a / np.trace(a), 1.5, **GRID)}
    bad = [r for r in res.values() if r.violations]
    assert bad, "expected a violation"
    assert set(bad[0].worst_at) == {"theta_deg", "delta", "mu"}
    assert bad[0].worst_margin > 0
