"""The tilt-invariance rows (``options.tilt_invariance``; not a condition of the paper) against the
exact motion: wherever a state's rows hold, the sampled sliding motion on the box edge
|theta| = theta_M never makes the tilt grow."""

import numpy as np
import pytest

from admsel.conditions import build_rows, rows_numpy
from admsel.exact import check_one_point
from problems import peg, random_spd


@pytest.mark.slow
def test_tilt_rows_are_sound_against_the_exact_motion():
    spec = peg({"tilt_invariance": "true"})
    blocks, _ = build_rows(spec)
    tilt = {b.state: b for b in blocks if b.family == "tilt"}
    assert set(tilt) == {"left_chamfer", "right_chamfer", "left_wall", "right_wall"}  # side edges carry no force
    rng = np.random.default_rng(7)
    certified = caught = 0
    for _ in range(300):
        a = random_spd(rng)
        mu = float(rng.uniform(0.0, 1.5))
        for st in spec.states:
            if st.name not in tilt:
                continue
            holds = rows_numpy([tilt[st.name]], a, mu).max() < 0
            grows = check_one_point(spec, st, a, mu, n_theta=3, n_delta=41, n_mu=11).tilt_grows
            if holds:
                certified += 1
                assert grows == 0, (st.name, mu, a)
            elif grows:
                caught += 1
    assert certified > 100 and caught > 100  # neither side of the test is vacuous


def test_tilt_rows_are_off_by_default_and_labelled_by_edge():
    assert not any(b.family == "tilt" for b in build_rows(peg())[0])
    blocks, _ = build_rows(peg({"tilt_invariance": "true"}))
    labels = [lab for b in blocks if b.family == "tilt" for lab in b.labels]
    assert len(labels) == 12
    assert {lab.split("|")[2] for lab in labels if "|left_chamfer|" in lab} == {"theta=-M", "theta=+M"}
    assert {lab.split("|")[2] for lab in labels if "|left_wall|" in lab} == {"theta=-M"}
