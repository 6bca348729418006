"""The hand-written problems/peg.yaml agrees with the geometry it claims (examples.peg_in_hole)."""

import numpy as np
import pytest

from admsel.examples import GeometryError, chamfer_landing_range, peg_in_hole, vertex_reach_x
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


def _landing_deltas(theta_m_deg: float, lateral: float, chamfer: float = 0.25, n: int = 201) -> np.ndarray:
    """Brute force: where B4 = (-1, -1.5) first meets the left chamfer face, over a grid of poses."""
    w = chamfer / np.sqrt(2)
    th = np.radians(np.linspace(-theta_m_deg, theta_m_deg, n))[:, None]
    xc = np.linspace(-lateral, lateral, n)[None, :]
    x = xc - np.cos(th) * 1.0 + np.sin(th) * 1.5  # world x of B4
    on_face = (x >= -1.1 - w - 1e-12) & (x <= -1.1)
    return (x[on_face] + 1.1 + w) * np.sqrt(2)  # distance from the face's outer end TL


@pytest.mark.parametrize("theta_m, lateral", [(5.0, 0.1), (5.0, 0.0), (2.0, 0.2), (10.0, 0.03)])
def test_chamfer_landing_range_is_the_reachable_part_of_the_face(theta_m, lateral):
    lo, hi = chamfer_landing_range(np.radians(theta_m), lateral, 0.25)
    d = _landing_deltas(theta_m, lateral)
    assert hi == 0.25
    assert d.min() >= lo - 1e-12 and d.min() - lo < 2e-3  # the box is the sampled range, tight
    doc = peg_in_hole(theta_max_deg=theta_m, lateral_max=lateral)
    left, right = doc["contact_states"][0], doc["contact_states"][1]
    assert left["contacts"][0]["delta"] == [lo, 0.25]
    assert right["contacts"][0]["delta"] == pytest.approx([0.0, 0.25 - lo])  # RC -> TR runs upward


def test_lateral_bound_limits():
    tm = np.radians(5.0)
    limit = 1.1 + 0.25 / np.sqrt(2) - vertex_reach_x(tm)
    assert chamfer_landing_range(tm, limit, 0.25)[0] == pytest.approx(0.0, abs=1e-9)  # R3: the whole face
    assert chamfer_landing_range(tm, None, 0.25) == (0.0, 0.25)
    with pytest.raises(GeometryError, match="top surface"):
        chamfer_landing_range(tm, limit + 1e-3, 0.25)
    # nearly aligned and centred: the vertices pass inside the hole, the chamfers are never touched
    assert chamfer_landing_range(np.radians(1.0), 0.05, 0.25) is None
    names = [s["name"] for s in peg_in_hole(theta_max_deg=1.0, lateral_max=0.05)["contact_states"]]
    assert "left_chamfer" not in names and "left_wall" in names
    assert vertex_reach_x(np.radians(80)) == pytest.approx(np.hypot(1.0, 1.5))
