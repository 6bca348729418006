"""The contact-state enumerator: its pure geometry, the peg against the hand-written states, the CLI."""

import copy
import json
import math
import subprocess
import sys

import numpy as np
import pytest
import shapely
import yaml

from admsel.enumerate import (EnumerationProblem, bisect_changes, context, edge_chain, enumerate_states, features,
                              fixture_solid, one_point_reachable, pressing, round_out, two_point_pose,
                              two_point_state)
from admsel.examples import _two_point
from admsel.guarantee import Instant, Settings
from admsel.pipeline import run_solve
from admsel.enumerate import enumeration_problem, expand
from admsel.spec import SpecError, load_spec, parse_spec
from problems import ROOT, peg

PEG_AUTO = ROOT / "problems" / "peg-auto.yaml"
BOX_TOL = 0.011  # the hand-written boxes are the derived ones rounded outward to at most 2 decimals
MU_REL = 1e-6


def _auto_doc() -> dict:
    return yaml.safe_load(PEG_AUTO.read_text())


def _problem(doc: dict) -> EnumerationProblem:
    spec = parse_spec(doc, "<doc>", with_states=False)
    return enumeration_problem(spec.part_vertices, spec.part_order, spec.fixture_vertices, spec.fixture_edges,
                               spec.v0, math.degrees(spec.theta_max), spec.enumeration)


def _key(st):
    return (st.type, tuple((c.part, c.fixture) for c in st.contacts))


@pytest.fixture(scope="module")
def enumerated():
    return enumerate_states(_problem(_auto_doc()))


@pytest.fixture(scope="module")
def auto():
    return expand(load_spec(PEG_AUTO))


# ---------------------------------------------------------------------------------------------
# Pure functions


def test_round_out_is_outward_and_snaps():
    assert round_out(0.3149, 0.6172, 0.01, 0.0, 3.0) == (0.31, 0.62)
    assert round_out(0.3 - 1e-9, 2.5232, 0.01, 0.0, 2.53) == (0.3, 2.53)  # snapped, then clipped
    assert round_out(-1e-9, 4.99, 0.01, -5.0, 5.0) == (0.0, 4.99)
    assert round_out(-0.004, 0.5, 0.01, -5.0, 5.0) == (-0.01, 0.5)


def test_bisect_changes_finds_interval_ends():
    x = np.linspace(0.0, 1.0, 11)

    def pred(t):
        return (t >= 0.234) & (t <= 0.777)

    (a, b), = bisect_changes(pred, x, pred(x))
    assert a == pytest.approx(0.234, abs=1e-9) and b == pytest.approx(0.777, abs=1e-9)
    assert pred(np.array([a, b])).all()


def test_edge_chain_and_solid():
    doc = _auto_doc()
    chain, closed = edge_chain({k: tuple(v) for k, v in doc["fixture"]["edges"].items()})
    assert chain == ["TL", "LC", "LB", "RB", "RC", "TR"] and not closed
    solid = fixture_solid(_problem(doc))
    assert solid.contains(shapely.Point(-1.2, 0.0)) and solid.contains(shapely.Point(0.0, -1.6))
    assert not solid.contains(shapely.Point(0.0, 0.0)) and not solid.contains(shapely.Point(0.0, 2.0))
    with pytest.raises(ValueError, match="branches"):
        edge_chain({"a": ("P", "Q"), "b": ("P", "R")})
    with pytest.raises(ValueError, match="several chains"):
        edge_chain({"a": ("P", "Q"), "b": ("R", "S")})


def test_two_point_pose_touches_both():
    pb = _problem(_auto_doc())
    fs = {(f.kind, f.part, f.fixture): f for f in features(pb)}
    ev, ve = fs[("e-v", ("B3", "B4"), "LC")], fs[("v-e", ("B1",), "right_wall")]
    th = np.radians(np.array([4.5, 5.0]))
    p, ok = two_point_pose(ev, ve, th)
    assert ok.all()
    c, s = np.cos(th), np.sin(th)
    b1 = p + np.stack([c * 1.0 - s * -1.5, s * 1.0 + c * -1.5], -1)
    np.testing.assert_allclose(b1[:, 0], 1.1, atol=1e-12)  # B1 on the right wall
    lc = np.array([-1.1, 1.3232233047]) - p  # LC on the left edge x_body = -1
    np.testing.assert_allclose(c * lc[:, 0] + s * lc[:, 1], -1.0, atol=1e-12)


def test_pressing_is_r6():
    """A wall presses only when the peg tilts toward it (wn . v0 < 0); the side edges carry nothing."""
    pb = _problem(_auto_doc())
    fs = {(f.kind, f.part, f.fixture): f for f in features(pb)}
    th = np.radians(np.array([-3.0, 3.0]))
    left = pressing(pb, fs[("v-e", ("B4",), "left_wall")], th, np.array([1.0, 1.0]))
    assert left[0] < 0 < left[1]
    side = pressing(pb, fs[("e-v", ("B3", "B4"), "LC")], th, np.array([1.0, 1.0]))
    np.testing.assert_allclose(side, 0.0, atol=1e-15)


def test_penetration_excludes_the_other_vertex_hitting_first():
    """B4 on the left wall tilted away from it (theta > 0) pushes its left edge into the wall."""
    ctx = context(_problem(_auto_doc()))
    f = next(f for f in features(ctx.pb) if f.kind == "v-e" and f.part == ("B4",) and f.fixture == "left_wall")
    ok = one_point_reachable(ctx, f, np.radians(np.array([-2.0, 0.0, 2.0])), np.array([1.0, 1.0, 1.0]))
    assert ok.tolist() == [True, True, False]


def test_two_point_threshold_matches_the_generator():
    """The ccw two-point state exists from theta = 4.3987 deg (R5, examples.peg_in_hole) with the cut-off."""
    ctx = context(_problem(_auto_doc()))
    fs = {(f.kind, f.part, f.fixture): f for f in features(ctx.pb)}
    pair = (fs[("e-v", ("B3", "B4"), "LC")], fs[("v-e", ("B1",), "right_wall")])
    th = np.radians(np.array([4.39, 4.40, 5.0]))
    ok, d1, d2 = two_point_state(ctx, *pair, th)
    assert ok.tolist() == [False, True, True]
    for k in (1, 2):  # both contacts' deltas agree with the hand derivation of examples.py
        d_ev, b1_y = _two_point(th[k], 1.3232233047)
        assert d1[k] == pytest.approx(d_ev, abs=1e-9) and d2[k] == pytest.approx(b1_y + 1.5, abs=1e-9)


# ---------------------------------------------------------------------------------------------
# The peg: the same states as problems/peg.yaml, the same mu_M


@pytest.mark.slow
def test_peg_states_agree_with_the_hand_written_ones(auto):
    hand = {_key(s): s for s in peg().states}
    got = {_key(s): s for s in auto.states}
    assert set(got) == set(hand)
    for k, h in hand.items():
        a = got[k]
        assert a.rotation == h.rotation, k
        assert np.max(np.abs(np.degrees(np.subtract(a.theta, h.theta)))) <= BOX_TOL, k
        for ca, ch in zip(a.contacts, h.contacts):
            assert np.max(np.abs(np.subtract(ca.delta, ch.delta))) <= BOX_TOL, (k, ca.delta, ch.delta)
            assert np.sign(np.dot(ca.slide, [0, -1])) == np.sign(np.dot(ch.slide, [0, -1]))


@pytest.mark.slow
def test_peg_flags_the_forceless_side_contacts(tmp_path):
    out = tmp_path / "s.yaml"
    subprocess.run([sys.executable, "-m", "admsel.cli", "enumerate", str(PEG_AUTO), "-o", str(out), "--quiet"],
                   check=True)
    doc = yaml.safe_load(out.read_text())
    notes = {s["name"]: s["note"] for s in doc["contact_states"]}
    assert "carries no force" in notes["B3B4_on_LC"] and "carries no force" in notes["B1B2_on_RC"]
    assert "carries no force" not in notes["B4_on_left_chamfer"]


@pytest.mark.slow
def test_peg_enumeration_verifies(enumerated):
    states, info = enumerated
    assert len(states) == 8 and info["outside"] == 0 and info["verify_samples"] > 30_000


@pytest.mark.slow
def test_peg_auto_gives_the_same_mu(auto):
    ref = json.loads((ROOT / "results" / "peg.json").read_text())["mu_M"]
    rep = run_solve(auto, Instant(), Settings(starts=2))
    assert rep["status"] == "optimal"
    assert rep["mu_M"] == pytest.approx(ref, rel=MU_REL)
    assert rep["mu_M"] == pytest.approx(1.843285, rel=MU_REL)


# ---------------------------------------------------------------------------------------------
# Properties


@pytest.mark.slow
def test_mirror_image_mirrors_the_states():
    doc = _auto_doc()
    mirrored = copy.deepcopy(doc)
    fv = {k: [-x, y] for k, (x, y) in doc["fixture"]["vertices"].items()}
    mirrored["fixture"]["vertices"] = fv
    mirrored["fixture"]["edges"] = {k: [b, a] for k, (a, b) in doc["fixture"]["edges"].items()}
    mirrored["part"]["vertices"] = {k: [-x, y] for k, (x, y) in reversed(doc["part"]["vertices"].items())}
    mirrored["enumeration"]["lateral"] = [-0.2, 0.2767767]
    doc["enumeration"]["lateral"] = [-0.2767767, 0.2]
    a, _ = enumerate_states(_problem(doc))
    b, _ = enumerate_states(_problem(mirrored))
    assert len(a) == len(b)
    ta = sorted((round(-s.raw.theta[1], 9), round(-s.raw.theta[0], 9)) for s in a)
    tb = sorted((round(s.raw.theta[0], 9), round(s.raw.theta[1], 9)) for s in b)
    np.testing.assert_allclose(ta, tb, atol=1e-7)


@pytest.mark.slow
def test_asymmetric_lateral_cuts_one_chamfer():
    """lateral >= -0.2: B4 lands on the left chamfer only where x >= -1.2, i.e. delta >= 0.0768 sqrt 2."""
    doc = _auto_doc()
    doc["enumeration"]["lateral"] = [-0.2, 0.2767767]
    states, _ = enumerate_states(_problem(doc))
    left = next(s for s in states if s.features[0].fixture == "left_chamfer")
    right = next(s for s in states if s.features[0].fixture == "right_chamfer")
    assert left.raw.deltas[0][0] == pytest.approx((1.2767766953 - 1.2) * math.sqrt(2), abs=1e-7)
    assert right.raw.deltas[0] == pytest.approx((0.0, 0.25), abs=1e-7)


# ---------------------------------------------------------------------------------------------
# Spec fields and CLI


@pytest.mark.parametrize("edit, message", [
    (lambda d: d.pop("enumeration"), "enumeration: is missing"),
    (lambda d: d["enumeration"].update(lateral=[0.2, -0.2]), "enumeration.lateral: [0.2, -0.2] is empty"),
    (lambda d: d["enumeration"].update(cut_off=-0.1), "enumeration.cut_off: is -0.1"),
    (lambda d: d["enumeration"].update(round=0), "enumeration.round: is 0 "),
    (lambda d: d["enumeration"].update(lateral_max=1), "enumeration.lateral_max: unknown key"),
    (lambda d: d.update(v0=[0.0, 0.0, 1.0]), "v0: has no translation"),
    (lambda d: d["fixture"]["edges"].update(extra=["LC", "TR"]), "fixture.edges: edge extra branches"),
    (lambda d: d["enumeration"].update(lateral=[5.0, 6.0]), "the enumerator found no reachable state"),
])
def test_bad_enumeration_fields(edit, message):
    doc = _auto_doc()
    edit(doc)
    with pytest.raises(SpecError) as err:
        expand(parse_spec(doc, "F.yaml"))
    assert message in str(err.value) and str(err.value).startswith("F.yaml: ") and "\n" not in str(err.value)


@pytest.mark.slow
def test_cli_enumerate_writes_a_spec_that_loads_to_the_same_states(tmp_path, auto):
    out = tmp_path / "states.yaml"
    res = subprocess.run([sys.executable, "-m", "admsel.cli", "enumerate", str(PEG_AUTO), "-o", str(out)],
                         capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    assert "0 outside every box" in res.stdout and str(out) in res.stdout
    written = load_spec(out)
    assert not written.auto_states and auto.auto_states
    assert [(_key(s), s.theta, [c.delta for c in s.contacts]) for s in written.states] == \
        [(_key(s), s.theta, [c.delta for c in s.contacts]) for s in auto.states]
    again = tmp_path / "again.yaml"
    subprocess.run([sys.executable, "-m", "admsel.cli", "enumerate", str(PEG_AUTO), "-o", str(again), "--quiet"],
                   check=True)
    assert again.read_bytes() == out.read_bytes()  # deterministic


def test_cli_enumerate_bad_input(tmp_path):
    out = tmp_path / "s.yaml"
    doc = yaml.safe_load((ROOT / "problems" / "peg.yaml").read_text())
    del doc["enumeration"]
    spec = tmp_path / "noenum.yaml"
    spec.write_text(yaml.safe_dump(doc))
    res = subprocess.run([sys.executable, "-m", "admsel.cli", "enumerate", str(spec),
                          "-o", str(out)], capture_output=True, text=True)
    assert res.returncode == 2 and res.stderr.count("\n") == 1 and "enumeration: is missing" in res.stderr
    assert not out.exists()


@pytest.mark.slow
def test_hexagon_side_contacts_carry_force():
    """v0 is parallel to no edge of the tapered hexagon: no {e-v} state is flagged forceless."""
    spec = expand(load_spec(ROOT / "problems" / "hexagon.yaml"))
    pb = enumeration_problem(spec.part_vertices, spec.part_order, spec.fixture_vertices, spec.fixture_edges,
                             spec.v0, math.degrees(spec.theta_max), spec.enumeration)
    states, info = enumerate_states(pb)
    ev = [s for s in states if s.type() == "e-v"]
    assert len(ev) == 4 and info["outside"] == 0
    assert not any("carries no force" in f for s in states for f in s.flags)
    for s in ev:
        th, d = (np.linspace(*s.raw.theta, 5), np.full(5, np.mean(s.raw.deltas[0])))
        assert np.all(pressing(pb, s.features[0], th, d) < -0.05)


def test_sweep_re_enumerates_an_auto_spec_beyond_its_theta_max():
    from admsel.sweep import point_document

    doc, dropped = point_document(_auto_doc(), "F.yaml", 7.0)
    assert doc["theta_max_deg"] == 7.0 and doc["contact_states"] == "auto" and dropped == []
    assert parse_spec(doc, "F.yaml").theta_max == pytest.approx(math.radians(7.0))


def _with_top_surfaces() -> dict:
    """The peg with the top surfaces as fixture edges and a lateral bound that reaches them."""
    doc = _auto_doc()
    fx = doc["fixture"]
    fx["vertices"] = {"OL": [-2.5, 1.5], **fx["vertices"], "OR": [2.5, 1.5]}
    fx["edges"] = {"left_top": ["OL", "TL"], **fx["edges"], "right_top": ["TR", "OR"]}
    doc["enumeration"]["lateral"] = [-0.45, 0.45]
    return doc


@pytest.mark.slow
def test_a_horizontal_edge_is_split_where_the_sliding_turns():
    """B4 on the top surface slides left for theta < 0 and right for theta > 0 (v0 across the edge)."""
    states, info = enumerate_states(_problem(_with_top_surfaces()))
    top = [s for s in states if s.features[0].fixture == "left_top"]
    assert len(top) == 1 and top[0].raw.theta[0] >= -1e-9  # tilted cw, its bottom edge would hit TL
    assert top[0].contact_slides == ((1.0, 0.0),)  # ccw tilt: the vertex moves right under v0
    right = [s for s in states if s.features[0].fixture == "right_top"]
    assert len(right) == 1 and right[0].contact_slides == ((-1.0, 0.0),) and right[0].raw.theta[1] <= 1e-9
    stuck = [states[k] for k in info["needs_editing"]]
    assert sorted(s.features[0].label() for s in stuck) == ["B4B1_on_TL", "B4B1_on_TR"]


@pytest.mark.slow
def test_auto_refuses_a_state_without_a_friction_sign_and_enumerate_writes_it(tmp_path):
    doc = _with_top_surfaces()
    with pytest.raises(SpecError) as err:
        expand(parse_spec(doc, "F.yaml"))
    msg = str(err.value)
    assert msg.startswith("F.yaml: contact_states (auto): state B4B1_on_TL, contact B4B1_on_TL: v0 has no sliding")
    assert "give this one its slide by hand" in msg and "\n" not in msg
    spec = tmp_path / "top.yaml"
    spec.write_text(yaml.safe_dump(doc, sort_keys=False))
    out = tmp_path / "states.yaml"
    res = subprocess.run([sys.executable, "-m", "admsel.cli", "enumerate", str(spec), "-o", str(out)],
                         capture_output=True, text=True)
    assert res.returncode == 1 and "to edit" in res.stdout and "B4B1_on_TL" in res.stdout
    assert "TO EDIT" in out.read_text()
    written = yaml.safe_load(out.read_text())
    assert len(written["contact_states"]) == 12


@pytest.mark.slow
@pytest.mark.parametrize("chamfer, cut, theta_max, exact", [(0.25, 0.3, 5.0, True), (0.35, 0.2, 7.0, True),
                                                            (0.15, 0.5, 3.0, True), (0.3, 0.4, 8.0, False)])
def test_enumeration_reproduces_the_generator(chamfer, cut, theta_max, exact):
    """examples.peg_in_hole derives the peg's boxes by hand (R1-R8); the enumerator's unrounded boxes agree.

    The {e-v} side states differ by design: the generator stops them when B4 is ``cut`` above the
    bottom, the enumerator when the contact point is (docs/spec.md, cut_off). At theta_M = 8 deg
    the generator's wall boxes also hold poses where the far edge would be in the opposite wall
    (the peg tilted far needs its contact vertex higher); the enumerator splits them into theta
    slabs that lie inside the generator's box.
    """
    from admsel.examples import peg_in_hole

    gen = peg_in_hole(chamfer=chamfer, cut=cut, theta_max_deg=theta_max)
    doc = copy.deepcopy(gen)
    w = chamfer / math.sqrt(2)
    doc["enumeration"] = {"lateral": [-0.1 - w, 0.1 + w], "cut_off": cut}
    states, info = enumerate_states(_problem(doc))
    assert info["outside"] == 0
    want = {_key(s): s for s in parse_spec(gen, "<gen>").states}
    got: dict = {}
    for s in states:
        got.setdefault((s.type(), tuple(("-".join(f.part), f.fixture) for f in s.features)), []).append(s)
    assert set(got) == set(want)
    for k, w_state in want.items():
        theta = (min(g.raw.theta[0] for g in got[k]), max(g.raw.theta[1] for g in got[k]))
        deltas = [(min(g.raw.deltas[j][0] for g in got[k]), max(g.raw.deltas[j][1] for g in got[k]))
                  for j in range(len(w_state.contacts))]
        expect = [c.delta for c in w_state.contacts]
        if k[0] == "e-v":  # from the cut-off to the edge's end, measured at the contact point
            expect = [(cut + w, 3.0)] if k[1][0][0] == "B3-B4" else [(0.0, 3.0 - w - cut)]
        np.testing.assert_allclose(theta, w_state.theta, atol=1e-6, err_msg=str(k))  # slivers: docs/spec.md
        for (a, b), (lo, hi) in zip(deltas, expect):
            if exact or not k[1][0][1].endswith("_wall") or "," in k[0]:
                assert (a, b) == pytest.approx((lo, hi), abs=1e-8), k
            else:
                assert lo - 1e-8 <= a and b <= hi + 1e-8 and len(got[k]) > 1, k


_SQUARE = {"vertices": {"P1": [1.0, -1.0], "P2": [1.0, 1.0], "P3": [-1.0, 1.0], "P4": [-1.0, -1.0]},
           "feature_points": ["P1", "P2", "P3", "P4"]}
_DIAMOND = {"vertices": {"D1": [0.0, -1.0], "D2": [1.0, 0.0], "D3": [0.0, 1.0], "D4": [-1.0, 0.0]},
            "feature_points": ["D1", "D2", "D3", "D4"]}
_V_GROOVE = {"vertices": {"A": [-3.0, 2.0], "V": [0.0, -1.0], "B": [3.0, 2.0]}, "edges": {"left": ["A", "V"],
                                                                                        "right": ["V", "B"]}}
_SLOT = {"vertices": {"A": [-2.0, 0.6], "L": [-0.6, 0.6], "LB": [-0.6, -3.0], "RB": [0.6, -3.0], "R": [0.6, 0.6],
                      "B": [2.0, 0.6]},
         "edges": {"top_l": ["A", "L"], "wall_l": ["L", "LB"], "bottom": ["LB", "RB"], "wall_r": ["RB", "R"],
                   "top_r": ["R", "B"]}}


@pytest.mark.parametrize("part, fixture, lateral, family, pair", [
    (_SQUARE, _V_GROOVE, 0.5, "v-e,v-e", ("P1_on_right", "P4_on_left")),  # a square in a V-groove
    (_DIAMOND, _SLOT, 0.3, "e-v,e-v", ("D1D2_on_R", "D4D1_on_L")),      # a diamond on a slot's corners
])
def test_the_other_two_point_families(part, fixture, lateral, family, pair):
    """Both contacts held for every theta: one state each side of theta = 0, rotation toward 0."""
    doc = {"schema_version": 1, "name": "t", "part": part, "fixture": fixture, "v0": [0.0, -1.0, 0.0],
           "theta_max_deg": 10.0, "enumeration": {"lateral": [-lateral, lateral], "cut_off": 0.3},
           "contact_states": "auto"}
    spec = expand(parse_spec(doc, "<t>"))
    two = [s for s in spec.states if s.type == family]
    assert [s.name for s in two] == ["+".join(pair), "+".join(pair) + "_2"]
    assert np.degrees(two[0].theta).tolist() == [-10.0, 0.0] and np.degrees(two[1].theta).tolist() == [0.0, 10.0]
    assert [s.rotation for s in two] == [1, -1]  # ccw for theta < 0, cw for theta > 0


@pytest.mark.slow
@pytest.mark.parametrize("name", ["peg-auto", "peg-asymmetric", "hexagon"])
def test_committed_enumerations_are_current(name, tmp_path, monkeypatch):
    """results/NAME.states.yaml is what `admsel enumerate problems/NAME.yaml` writes today."""
    from admsel.cli import main

    monkeypatch.chdir(ROOT)  # the header names the spec as given
    out = tmp_path / "s.yaml"
    assert main(["enumerate", f"problems/{name}.yaml", "-o", str(out), "--quiet"]) == 0
    assert out.read_bytes() == (ROOT / "results" / f"{name}.states.yaml").read_bytes()


def test_a_chain_walked_the_wrong_way_is_refused(tmp_path, capsys):
    """Every fixture edge written from its second vertex to its first (the likeliest beginner's mistake):
    the free space is on the right, the part lies inside the solid, and no state would be found; enumerate
    and solve refuse it with one line that says so, and write nothing."""
    import yaml

    from admsel.cli import main

    doc = yaml.safe_load((ROOT / "problems" / "peg-auto.yaml").read_text())
    doc["fixture"]["edges"] = {k: [b, a] for k, (a, b) in doc["fixture"]["edges"].items()}
    spec = tmp_path / "reversed.yaml"
    spec.write_text(yaml.safe_dump(doc))
    for cmd in (["enumerate", str(spec), "-o", str(tmp_path / "s.yaml")],
                ["solve", str(spec), "-o", str(tmp_path / "r.json")]):
        assert main(cmd) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "fixture.edges: may run the wrong way" in err and "swap the vertices" in err
    assert not (tmp_path / "s.yaml").exists() and not (tmp_path / "r.json").exists()
