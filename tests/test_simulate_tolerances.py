"""`admsel simulate --tolerances`: a geometry per trial drawn from the spec's tolerance box (issue 20)."""

from __future__ import annotations

import importlib.util

import numpy as np
import pytest
import yaml

import admsel
from admsel import tolerances as tl
from admsel.cli import main
from admsel.simulate import simulate
from problems import PEG, ROOT

TOL = ROOT / "problems" / "peg-tolerances.yaml"
A = np.array([[0.8278, 0.0, -0.3248], [0.0, 1.1e-6, 0.0], [-0.3248, 0.0, 0.1722]])  # results/peg-tolerances.json
MUJOCO = importlib.util.find_spec("mujoco") is not None
ENGINES = ["quasi-static"] + (["mujoco"] if MUJOCO else [])


def _starts(rep: dict) -> list[list[float]]:
    return [t[0] for t in rep["trajectories"]]


def test_the_draw_is_seeded_within_the_box_and_leaves_the_starts_alone():
    spec = admsel.load(TOL).spec
    geo = np.array(tl.drawn(spec, 50, 3))
    assert geo.shape == (50, 2, 2)
    assert np.all(np.abs(geo[..., 0]) <= 0.02) and np.all(geo[..., 1] == 0.0)
    assert len({tuple(g.ravel()) for g in geo}) == 50
    assert np.array_equal(geo, np.array(tl.drawn(spec, 50, 3)))
    assert not np.array_equal(geo, np.array(tl.drawn(spec, 50, 4)))
    short = {"trials": 6, "seed": 3, "record": 6, "max_steps": 30}
    plain, drawn = simulate(spec, A, 0.5, **short), simulate(spec, A, 0.5, geometry=tl.drawn(spec, 6, 3), **short)
    assert _starts(drawn) == _starts(plain)


def test_corners_cycle_over_the_box():
    got = [(r[0], l_[0]) for r, l_ in tl.drawn(admsel.load(TOL).spec, 5, 0, "corners")]
    assert got == [(-0.02, -0.02), (-0.02, 0.02), (0.02, -0.02), (0.02, 0.02), (-0.02, -0.02)]


@pytest.mark.slow
def test_each_trial_draws_its_own_geometry_within_the_box_and_the_starts_stay():
    p = admsel.load(TOL)
    plain = p.simulate(A, 0.5, 8, seed=3, record=8, trials_detail=True).to_dict()
    drawn = p.simulate(A, 0.5, 8, seed=3, record=8, trials_detail=True, tolerances="uniform").to_dict()
    assert drawn["tolerances"]["drawn"] == "uniform" and drawn["tolerances"]["seed"] == 3
    assert [e["name"] for e in drawn["tolerances"]["entries"]] == ["right_wall", "left_wall"]
    geos = drawn["geometries"]
    assert len(geos) == 8
    offs = np.array([[g["right_wall"], g["left_wall"]] for g in geos])  # (trials, entries, dx dy)
    assert np.all(np.abs(offs[..., 0]) <= 0.02) and np.all(offs[..., 1] == 0.0)
    assert len({tuple(o.ravel()) for o in offs}) == 8  # every trial its own
    assert np.ptp(offs[..., 0], axis=0).min() > 0.01  # spread over the box, both entries
    assert _starts(drawn) == _starts(plain)  # the start draw does not see the geometry draw
    assert "geometries" not in plain and "tolerances" not in plain
    summary = p.simulate(A, 0.5, 2, seed=3, tolerances="uniform")
    assert "geometries" not in summary.to_dict() and "tolerances" in summary.to_dict()
    assert "drawn uniformly from the tolerance box" in summary.summary("")


@pytest.mark.slow
def test_a_trial_runs_at_its_own_geometry():
    """Trial k of a batch at per-trial geometries moves as the same start alone in the spec at its offsets."""
    spec = admsel.load(TOL).spec
    geo = tl.drawn(spec, 4, 1)
    batch = simulate(spec, A, 0.5, trials=4, seed=1, record=4, geometry=geo)
    for k in range(4):
        alone = simulate(tl.at(spec, geo[k]), A, 0.5, init=np.array([batch["trajectories"][k][0]]), record=1)
        assert alone["outcomes"] == [batch["outcomes"][k]]
        np.testing.assert_allclose(alone["trajectories"][0], batch["trajectories"][k], rtol=1e-12, atol=1e-12)


@pytest.mark.slow
@pytest.mark.parametrize("engine", ENGINES)
def test_a_zero_width_box_gives_the_outcomes_of_the_run_without_tolerances(engine, tmp_path):
    doc = yaml.safe_load(TOL.read_text())
    for t in doc["tolerances"]:
        t["dx"] = [0.0, 0.0]
    (tmp_path / "zero.yaml").write_text(yaml.safe_dump(doc))
    p = admsel.load(tmp_path / "zero.yaml")
    n = 12 if engine == "quasi-static" else 6
    plain = p.simulate(A, 0.5, n, seed=4, engine=engine, trials_detail=True).to_dict()
    drawn = p.simulate(A, 0.5, n, seed=4, engine=engine, trials_detail=True, tolerances="uniform").to_dict()
    assert drawn["geometries"] == [{"right_wall": [0.0, 0.0], "left_wall": [0.0, 0.0]}] * n
    assert drawn["outcomes"] == plain["outcomes"]
    assert drawn["success_rate"] == plain["success_rate"]


def test_a_spec_without_tolerances_refuses_the_flag(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "eye.json").write_text("[[1, 0, 0], [0, 1, 0], [0, 0, 1]]")
    rc = main(["simulate", str(PEG), "--A", "eye.json", "--mu", "0.1", "--trials", "2", "--tolerances",
               "-o", "s.json"])
    err = capsys.readouterr().err
    assert rc == 2
    assert err.count("\n") == 1 and "no tolerances: block" in err and "Traceback" not in err
    assert sorted(x.name for x in tmp_path.iterdir()) == ["eye.json"]
    with pytest.raises(admsel.UsageError, match="tolerances 'box'"):
        admsel.load(TOL).simulate(A, 0.5, 2, tolerances="box")
