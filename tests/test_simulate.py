"""`admsel simulate`: cases with known answers."""

import json

import numpy as np

from admsel.cli import main
from admsel.simulate import simulate
from problems import PEG, ROOT, peg


def test_frictionless_chamfer_slide_succeeds_without_growing_error():
    spec = peg()
    a = np.array(json.loads((ROOT / "results" / "peg.json").read_text())["A"])
    r = simulate(spec, a, 0.0, trials=40, seed=3)
    assert r["success_rate"] == 1.0 and r["error_grew"] == 0
    assert r["failures"] == {}


def test_large_friction_with_a_bad_admittance_wedges():
    spec = peg()
    r = simulate(spec, np.eye(3) / 3, 1.5, trials=40, seed=3)
    assert r["success_rate"] < 0.8
    assert r["failures"].get("jam", 0) > 0
    w = r["worst"]  # the worst failure, replayed from its initial pose
    assert w["outcome"] in r["failures"] and len(w["trajectory"]) > 1
    replay = simulate(spec, np.eye(3) / 3, 1.5, init=[w["initial_pose"]])
    assert replay["outcomes"] == [w["outcome"]]


def test_error_never_grows_for_a_verified_case_and_results_are_seeded():
    spec = peg()
    a = np.array(json.loads((ROOT / "results" / "peg-nojam.json").read_text())["A"])
    r1 = simulate(spec, a, 0.2, trials=30, seed=5)
    r2 = simulate(spec, a, 0.2, trials=30, seed=5)
    assert r1["outcomes"] == r2["outcomes"] and r1["trajectories"] == r2["trajectories"]
    assert r1["error_grew"] == 0


def test_cli_simulate(tmp_path, capsys):
    out = tmp_path / "s.json"
    assert main(["simulate", str(PEG), "--A", str(ROOT / "results" / "peg.json"), "--mu", "0.1",
                 "--trials", "10", "-o", str(out)]) == 0
    rep = json.loads(out.read_text())
    assert {"success_rate", "trials", "failures", "seed"} <= set(rep) and rep["trials"] == 10
    assert "success" in capsys.readouterr().out
    assert main(["simulate", str(PEG), "--A", "/nonexistent", "--mu", "0.1"]) == 2


def test_plot_draws_the_fixture_and_the_trajectories(tmp_path):
    from admsel.plot import plot_simulation

    spec = peg()
    r = simulate(spec, np.eye(3) / 3, 1.5, trials=8, seed=3)
    png = tmp_path / "s.png"
    xmin, xmax, ymin, ymax = plot_simulation(spec, r, png)
    assert png.stat().st_size > 10_000
    fv = np.array(list(spec.fixture_vertices.values()))
    assert xmin <= fv[:, 0].min() and xmax >= fv[:, 0].max() and ymin <= fv[:, 1].min()
    assert ymax >= max(p[1] for t in r["trajectories"] for p in t)
