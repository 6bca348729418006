"""The hand-written problems/peg.yaml agrees with the geometry it claims (examples.peg_in_hole)."""

import numpy as np
import pytest

from admsel.examples import peg_in_hole
from admsel.spec import parse_spec
from problems import peg

TOL = 0.011  # the YAML's boxes are the derived ones rounded outward to 2 decimals at most


@pytest.mark.parametrize("reading", ["geometric", "paper"])
def test_peg_yaml_matches_the_derived_boxes(reading):
    hand = peg({"two_point_delta_box": reading})
    derived = parse_spec(peg_in_hole(two_point_delta_box=reading), "<derived>")
    assert [s.name for s in hand.states] == [s.name for s in derived.states]
    for h, d in zip(hand.states, derived.states):
        assert h.type == d.type and h.rotation == d.rotation
        # the hand-written box contains the derived one, and is at most TOL wider
        assert h.theta[0] <= d.theta[0] + 1e-9 and h.theta[1] >= d.theta[1] - 1e-9
        assert np.degrees(d.theta[0] - h.theta[0]) < TOL and np.degrees(h.theta[1] - d.theta[1]) < TOL
        for ch, cd in zip(h.contacts, d.contacts):
            assert (ch.part, ch.fixture) == (cd.part, cd.fixture)
            assert ch.delta[0] <= cd.delta[0] + 1e-9 and ch.delta[1] >= cd.delta[1] - 1e-9, h.name
            assert cd.delta[0] - ch.delta[0] < TOL and ch.delta[1] - cd.delta[1] < TOL, h.name
    np.testing.assert_allclose(list(hand.fixture_vertices.values()), list(derived.fixture_vertices.values()),
                               atol=1e-9)


def test_shallow_hole_has_no_two_point_state():
    doc = peg_in_hole(depth=0.6)
    assert not any("," in s["type"] for s in doc["contact_states"])
