"""The V-slot key (problems/vslot-key.yaml): the slot-top corner landing.

Without a chamfer the slot-top corner is the end of the fixture's edge chain, and a first touch
there is covered by the corner's own state (:mod:`admsel.initial`).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from admsel.geometry import rot
from admsel.initial import CornerBox, InitialSet, covered, first_contact, start_poses
from admsel.insertion import initial_set, prepare
from admsel.spec import load_spec
from problems import PEG, ROOT

VSLOT = ROOT / "problems" / "vslot-key.yaml"
DEG = math.pi / 180


@pytest.fixture(scope="module")
def cert():
    """The V-slot's certified set (the enumeration: seconds)."""
    return prepare(load_spec(VSLOT))


# --------------------------------------------------------------------------------------------
# the landing: the slot-top corner is a state of its own


def test_a_first_touch_on_the_slot_top_corner_is_covered_by_its_state():
    spec = load_spec(VSLOT)
    init = InitialSet((-5 * DEG, 5 * DEG), (0.0, 0.0), 0.02)  # only its height is used
    poses = start_poses(spec, init, np.array([-5 * DEG]), np.array([0.2]))
    fc = first_contact(spec, poses)
    assert fc["kind"] == ["e-v"] and fc["vertex"] == ["RC"] and fc["part_edge"] == [("K1", "K2")]
    why = covered(spec, poses)[0]
    assert "from an end of the fixture's edge chain" in why
    corner = CornerBox("RC", ("K1", "K2"), (-6.5 * DEG, 0.0), (0.01, 1.83))
    assert fc["delta"][0] == pytest.approx(1.0, abs=0.8)  # inside the box
    assert covered(spec, poses, corners=(corner,)) == [""]
    reversed_edge = CornerBox("RC", ("K2", "K1"), (-6.5 * DEG, 0.0), (0.01, 1.83))
    length = float(np.linalg.norm(np.subtract(spec.part_vertices["K2"], spec.part_vertices["K1"])))
    inside = 0.01 <= length - fc["delta"][0] <= 1.83
    assert (covered(spec, poses, corners=(reversed_edge,)) == [""]) == inside
    other_tilt = CornerBox("RC", ("K1", "K2"), (-1 * DEG, 0.0), (0.01, 1.83))
    assert covered(spec, poses, corners=(other_tilt,))[0] == why


def test_a_fall_past_the_cut_off_is_an_insertion():
    """theta = 0, offset exactly the clearance: the side slides down the wall untouched; the first touch is seated."""
    spec = load_spec(VSLOT)
    init = InitialSet((-5 * DEG, 5 * DEG), (0.0, 0.0), 0.02)
    poses = start_poses(spec, init, np.array([0.0]), np.array([0.05]))
    fc = first_contact(spec, poses)
    p = poses[0, :2] + fc["tau"][0] * rot(0.0, np.array(spec.v0[:2]))
    assert p[1] == pytest.approx(0.0, abs=1e-9)  # seated
    assert covered(spec, poses) == [""]


def test_the_pegs_default_lateral_set_is_unchanged():
    assert initial_set(load_spec(PEG)).lateral == (-0.125, 0.125)


@pytest.mark.slow
def test_the_vslots_default_lateral_set_reaches_the_clearance(cert):
    lo, hi = initial_set(load_spec(VSLOT)).lateral
    assert (lo, hi) == cert.initial.lateral
    assert lo <= -0.05 and hi >= 0.05
