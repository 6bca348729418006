"""`admsel simulate`'s outputs: the summary report (``--trials-detail``), the trials' histories
(``--trajectories``), the animation (``--animate``) and the plot against time."""

from __future__ import annotations

import csv
import importlib.util
import json

import numpy as np
import pytest

import admsel
from admsel.api import TRIALS_DETAIL
from admsel.cli import main
from problems import PEG, ROOT

INSERTION = ROOT / "results" / "peg-insertion.json"


def _eye(tmp_path):
    a = tmp_path / "a.json"
    a.write_text(json.dumps({"A": (np.eye(3) / 3).tolist()}))
    return a


def _rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def test_the_default_report_is_the_summary_and_trials_detail_keeps_every_per_trial_key():
    p = admsel.load(PEG)
    short = p.simulate(np.eye(3) / 3, 1.5, trials=6, seed=3)
    full = p.simulate(np.eye(3) / 3, 1.5, trials=6, seed=3, trials_detail=True)
    s, f = short.to_dict(), full.to_dict()
    assert s["trials_detail"] is False and f["trials_detail"] is True
    assert not set(TRIALS_DETAIL) & set(s) and set(TRIALS_DETAIL) <= set(f)
    assert f["worst"] is not None and "trajectory" in f["worst"] and "trajectory" not in s["worst"]
    assert s["worst"] == {k: v for k, v in f["worst"].items() if k != "trajectory"}  # trial, outcome, pose...
    for key in ("success_rate", "failures", "trials", "mu", "seed", "max_tilt_deg", "peak_force", "initial_set"):
        assert s[key] == f[key]
    assert set(f) - set(s) == set(TRIALS_DETAIL)
    assert short.outcomes == f["outcomes"]  # the object keeps them either way
    assert short.failures and short.success_rate < 1.0


def test_the_history_is_every_step_of_the_kept_trials_at_the_integrated_time():
    """Quasi-static: row k of a trial is its pose after k steps, at t = k * step, the same floats as the
    report's trajectory; the first ``record`` trials are kept by default, all with ``history``."""
    p = admsel.load(PEG)
    sim = p.simulate(np.eye(3) / 3, 1.0, trials=5, seed=2, trials_detail=True)
    h = sim.history
    assert h.engine == "quasi-static" and h.trials().tolist() == [0, 1, 2]
    step = 0.004 * p.spec.length_scale / float(np.linalg.norm([p.spec.v0[0], p.spec.v0[1],
                                                                p.spec.v0[2] * p.spec.length_scale]))
    for k in range(3):
        t, pose, contacts, force = h.of(k)
        traj = np.array(sim["trajectories"][k])
        np.testing.assert_allclose(t, step * np.arange(len(t)), rtol=1e-12, atol=0)
        np.testing.assert_array_equal(pose[:len(traj)], traj)  # the same floats, recorded twice
        assert len(t) - len(traj) in (0, 1)  # a trial that jams has one more row, its last step at rest
        assert contacts[0] == 0 and contacts.max() >= 1 and force[0] == 0.0
    every = p.simulate(np.eye(3) / 3, 1.0, trials=5, seed=2, history=True).history
    assert every.trials().tolist() == list(range(5)) and every.outcomes == tuple(sim["outcomes"])
    np.testing.assert_array_equal(every.of(1)[1], h.of(1)[1])
    with pytest.raises(admsel.UsageError, match="history=True"):
        sim.write_trajectories("never-written.csv")  # three of five trials kept: not every trial's steps


def _check_csv(path, trials):
    rows = _rows(path)
    assert list(rows[0]) == ["trial", "t", "x", "y", "theta", "contacts", "force", "outcome"]
    assert sorted({int(r["trial"]) for r in rows}) == list(range(trials))
    for k in range(trials):
        mine = [r for r in rows if int(r["trial"]) == k]
        t = np.array([float(r["t"]) for r in mine])
        assert t[0] == 0.0 and np.all(np.diff(t) > 0) and len({r["outcome"] for r in mine}) == 1
        assert np.all(np.isfinite([float(r["theta"]) for r in mine]))
    return rows


@pytest.mark.slow
def test_cli_trajectories_and_animation(tmp_path, capsys):
    """``--trajectories t.csv --animate t.gif``: a row per trial and step with its theta, and a GIF of more
    than one frame (at most 60) of two trials."""
    from PIL import Image

    out, csv_path, gif = tmp_path / "s.json", tmp_path / "t.csv", tmp_path / "t.gif"
    assert main(["simulate", str(PEG), "--A", str(_eye(tmp_path)), "--mu", "1.0", "--trials", "6", "--seed", "2",
                 "-o", str(out), "--trajectories", str(csv_path), "--animate", str(gif)]) == 1
    rows = _check_csv(csv_path, 6)
    rep = json.loads(out.read_text())
    assert "outcomes" not in rep and rep["trials_detail"] is False
    ends = {int(r["trial"]): r["outcome"] for r in rows}
    assert sum(o == "success" for o in ends.values()) == round(rep["success_rate"] * 6)
    with Image.open(gif) as im:
        assert 1 < im.n_frames <= 60
    printed = capsys.readouterr().out
    assert str(csv_path) in printed and str(gif) in printed


@pytest.mark.skipif(importlib.util.find_spec("mujoco") is None, reason="MuJoCo is not installed")
def test_cli_trajectories_in_mujoco(tmp_path):
    """MuJoCo: rows every 20 steps (5 ms) and at each trial's end, t the simulated time."""
    csv_path = tmp_path / "t.csv"
    assert main(["simulate", str(PEG), "--A", str(INSERTION), "--mu", "0.5", "--trials", "2", "--engine", "mujoco",
                 "-o", str(tmp_path / "s.json"), "--trajectories", str(csv_path), "--quiet"]) == 0
    rows = _check_csv(csv_path, 2)
    t = np.array([float(r["t"]) for r in rows if r["trial"] == "0"])
    np.testing.assert_allclose(np.diff(t)[:-1], 20 * admsel.MujocoSettings().timestep, rtol=1e-9)
    assert {r["outcome"] for r in rows} == {"success"} and max(int(r["contacts"]) for r in rows) >= 1


def test_bad_input_writes_none_of_the_outputs(tmp_path, capsys, monkeypatch):
    outs = [tmp_path / n for n in ("s.json", "t.csv", "t.gif", "p.png")]
    flags = ["-o", str(outs[0]), "--trajectories", str(outs[1]), "--animate", str(outs[2]), "--plot", str(outs[3])]
    assert main(["simulate", str(PEG), "--A", str(_eye(tmp_path)), "--mu", "-1", *flags]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--mu" in err

    def missing(name):
        raise admsel.MissingExtra("matplotlib is not installed (pip install 'admsel[plot]')")

    monkeypatch.setattr(admsel, "check_extra", missing)
    assert main(["simulate", str(PEG), "--A", str(_eye(tmp_path)), "--mu", "0.2", *flags[:4], "--animate",
                 str(outs[2])]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("admsel simulate: error: --animate:")
    assert not any(o.exists() for o in outs)


def test_the_plot_puts_time_on_its_axes(tmp_path, monkeypatch):
    """The height, tilt and force panels are drawn against the histories' time, to each trial's end."""
    import admsel.plot as plot

    figs = []
    keep = plot.save_figure
    monkeypatch.setattr(plot, "save_figure", lambda fig, path, dpi: (figs.append(fig), keep(fig, path, dpi)))
    p = admsel.load(PEG)
    sim = p.simulate(np.eye(3) / 3, 1.0, trials=4, seed=2)
    png = sim.plot(tmp_path / "p.png")
    assert png.stat().st_size > 10_000
    ends = sorted(sim.history.of(k)[0][-1] for k in range(3))
    timed = [ax for ax in figs[0].axes if ax.get_xlabel().startswith("t (")]
    assert len(timed) == 2
    for ax in timed:
        assert sorted(line.get_xdata()[-1] for line in ax.get_lines()) == ends


@pytest.mark.slow
def test_animate_needs_every_trial_and_draws_the_worst_and_a_typical_one(tmp_path):
    from PIL import Image

    p = admsel.load(PEG)
    sim = p.simulate(np.eye(3) / 3, 1.0, trials=4, seed=2, history=True)
    worst, typical = sim.history.worst_and_typical(sim["worst"]["trial"] if sim["worst"] else None)
    assert worst != typical and sim.history.outcomes[typical] == "success"
    assert sim.history.outcomes[worst] != "success"
    gif = sim.animate(tmp_path / "a.gif", frames=3)
    with Image.open(gif) as im:
        assert im.n_frames == 3
    with pytest.raises(admsel.UsageError, match="history=True"):
        p.simulate(np.eye(3) / 3, 1.0, trials=4, seed=2).animate(tmp_path / "b.gif")
    assert not (tmp_path / "b.gif").exists()
