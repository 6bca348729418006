"""`admsel verify`: the exact conditions under the sliding and the rigid model."""

import json
import subprocess
import sys

import numpy as np
import pytest

from admsel import mechanics as mc
from admsel.cli import main
from admsel.exact import _jam, check_all, one_point_modes, two_point_modes
from problems import PAPER_A, PEG, ROOT, peg, random_spd

GRID = "25,25,9"


def _rand_pair(rng):
    r = rng.uniform(-2, 2, (2, 2))
    ang = rng.uniform(0, 2 * np.pi, 2)
    n = np.stack([np.cos(ang), np.sin(ang)], -1)
    t = np.stack([-n[:, 1], n[:, 0]], -1)
    return mc.unit_wrench(r, n), mc.unit_wrench(r, t)


@pytest.mark.slow
def test_jam_matches_brute_force():
    """u = -A^-1 v0 in the composite friction cone, against a dense scan of the solution line."""
    rng = np.random.default_rng(0)
    agree = hits = 0
    for _ in range(300):
        a = random_spd(rng)
        wn, wt = _rand_pair(rng)
        v0 = rng.normal(size=3)
        mu1, mu2 = rng.uniform(0, 2, 2)
        fast = bool(_jam(a, v0, wn[:1], wt[:1], wn[1:], wt[1:], np.array([mu1]), np.array([mu2]))[0])
        m = np.stack([wn[0], wt[0], wn[1], wt[1]], axis=-1)
        u = -np.linalg.solve(a, v0)
        p = np.linalg.lstsq(m, u, rcond=None)[0]
        n = np.linalg.svd(m)[2][-1]
        ts = np.linspace(-1e3, 1e3, 400001)
        x = p[None, :] + ts[:, None] * n[None, :]
        ok = ((x[:, 0] >= 0) & (x[:, 2] >= 0) & (np.abs(x[:, 1]) <= mu1 * x[:, 0])
              & (np.abs(x[:, 3]) <= mu2 * x[:, 2]))
        slow = bool(ok.any())
        agree += fast == slow
        hits += slow
    assert agree >= 297 and hits >= 20  # boundary cases of the scan may differ


def test_modes_satisfy_their_constraints():
    rng = np.random.default_rng(1)
    for _ in range(50):
        a = random_spd(rng)
        wn, wt = _rand_pair(rng)
        v0 = rng.normal(size=3)
        mu = rng.uniform(0, 1.5, 2)
        for name, ok, v in two_point_modes(a, v0, wn[:1], wt[:1], wn[1:], wt[1:], mu[:1], mu[1:]):
            ok, v = bool(ok[0]), v[0]
            if ok and name != "free/free":
                for i, m in enumerate(name.split("/")):
                    if m != "free":
                        assert abs(wn[i] @ v) < 1e-9, name
                    if m == "stick":
                        assert abs(wt[i] @ v) < 1e-9, name
        for name, ok, v in one_point_modes(a, v0, wn[:1], wt[:1], mu[:1]):
            ok, v = bool(ok[0]), v[0]
            if ok and name == "stick":
                assert abs(wn[0] @ v) < 1e-9 and abs(wt[0] @ v) < 1e-9


def test_sliding_model_agrees_with_eq7_on_the_solution():
    """Under the sliding model the committed optimum passes (the solve report says so too)."""
    rep = json.loads((ROOT / "results" / "peg.json").read_text())
    res = check_all(peg(), np.array(rep["A"]), rep["mu_M"], 25, 25, 9, model="sliding")
    assert all(r.violations == 0 for r in res)


def test_rigid_model_finds_the_jam_of_our_optimum_and_not_of_the_paper_a():
    spec = peg()
    rep = json.loads((ROOT / "results" / "peg.json").read_text())
    ours = {r.state: r for r in check_all(spec, np.array(rep["A"]), rep["mu_M"], 25, 25, 9, model="rigid")}
    assert ours["two_point_ccw_tilt"].failures.get("jam", 0) > 0
    assert set(ours["two_point_ccw_tilt"].first_violation) >= {"theta_deg", "delta", "mu", "modes"}
    paper = check_all(spec, PAPER_A, 0.8314, 25, 25, 9, model="rigid")
    assert all(r.violations == 0 for r in paper)


def test_cli_verify_report_sliding_passes(tmp_path, capsys):
    out = tmp_path / "v.json"
    assert main(["verify", str(ROOT / "results" / "peg.json"), "--model", "sliding", "--grid", GRID,
                 "-o", str(out)]) == 0
    rep = json.loads(out.read_text())
    assert rep["passed"] and rep["model"] == "sliding" and rep["samples"] > 0
    assert "PASSED" in capsys.readouterr().out


def test_cli_verify_wrong_a_fails_and_names_the_configuration(tmp_path, capsys):
    a_file = tmp_path / "a.json"
    a_file.write_text(json.dumps({"A": [[1.0, 0, 0], [0, 1.0, 0], [0, 0, 50.0]]}))
    out = tmp_path / "v.json"
    assert main(["verify", str(PEG), "--A", str(a_file), "--mu", "1.5", "--model", "sliding",
                 "--grid", GRID, "-o", str(out)]) == 1
    rep = json.loads(out.read_text())
    bad = [s for s in rep["states"] if s["violations"]]
    assert bad and bad[0]["first_violation"]["features"]
    assert "FAILED" in capsys.readouterr().out


@pytest.mark.parametrize("args", [
    ["verify", str(PEG)],  # a spec needs --A and --mu
    ["verify", str(PEG), "--A", "/nonexistent.json", "--mu", "1"],
    ["verify", str(ROOT / "results" / "peg.json"), "--grid", "3,3"],
    ["verify", str(ROOT / "results" / "peg.json"), "--mu", "-1"],
])
def test_cli_verify_bad_input(args, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(args) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert not (tmp_path / "results").exists()


def test_cli_verify_not_spd(tmp_path, capsys):
    a_file = tmp_path / "a.yaml"
    a_file.write_text("[[1, 0, 0], [0, -1, 0], [0, 0, 1]]\n")
    assert main(["verify", str(PEG), "--A", str(a_file), "--mu", "1"]) == 2
    assert "positive definite" in capsys.readouterr().err


def test_verify_entry_point(tmp_path):
    res = subprocess.run([sys.executable, "-m", "admsel.cli", "verify", str(ROOT / "results" / "peg.json"),
                          "--grid", GRID, "-o", str(tmp_path / "v.json"), "--quiet"],
                         capture_output=True, text=True)
    assert res.returncode == 0 and res.stdout == ""  # the report's model: sliding, what its solve certified
    v = json.loads((tmp_path / "v.json").read_text())
    assert v["model"] == "sliding" and v["model_from"] == "report" and v["passed"]
    res = subprocess.run([sys.executable, "-m", "admsel.cli", "verify", str(ROOT / "results" / "peg.json"),
                          "--model", "rigid", "--grid", GRID, "-o", str(tmp_path / "v.json")],
                         capture_output=True, text=True)
    assert res.returncode == 1  # our optimum jams under the rigid model
    assert "model rigid (as asked)" in res.stdout
    assert json.loads((tmp_path / "v.json").read_text())["model_from"] == "argument"


@pytest.mark.parametrize("field,value,msg", [
    ("A", [[1, 0, 0], [0, -1, 0], [0, 0, 1]], "positive definite"),
    ("A", [[1, 0], [0, 1]], "shape"),
    ("mu_M", -1.0, "mu_M"),
    ("mu_M", "abc", "mu_M"),
    ("spec_file", 5, "spec_file"),
    ("spec_sha256", "0" * 64, "spec changed"),
])
def test_cli_verify_checks_the_report(field, value, msg, tmp_path, capsys):
    rep = json.loads((ROOT / "results" / "peg.json").read_text())
    rep["spec_file"] = str(PEG)
    rep[field] = value
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(rep))
    assert main(["verify", str(bad), "-o", str(tmp_path / "v.json")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and msg in err and str(bad) in err
    assert not (tmp_path / "v.json").exists()


def test_cli_verify_from_another_folder_and_states_without_judged_samples(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)  # the report's spec_file is relative to the repository
    a_file = tmp_path / "a.json"
    a_file.write_text("[[1, 0, 0], [0, 1, 0], [0, 0, 1]]")
    assert main(["verify", str(ROOT / "results" / "peg.json"), "--model", "sliding", "--grid", "5,5,3",
                 "--quiet", "-o", "v.json"]) == 0
    assert main(["verify", str(PEG), "--A", str(a_file), "--mu", "0", "--grid", "5,5,3", "--quiet",
                 "-o", "w.json"]) in (0, 1)
    rep = json.loads((tmp_path / "w.json").read_text())  # no NaN: strict JSON
    assert all(s["worst_margin"] is None or s["worst_margin"] == s["worst_margin"] for s in rep["states"])


def test_tilt_growth_at_theta_max_agrees_with_a_simulated_step():
    """verify's ``tilt_grows_at_theta_max`` on the left wall (theta = -theta_M) says the same as one
    quasi-static step of the simulator from there: our optimum's coupling A13 < 0 turns the wall's
    push into a clockwise rotation (the tilt grows), the identity's into a counter-clockwise one."""
    from admsel.exact import check_one_point
    from admsel.geometry import body_pose
    from admsel.simulate import simulate

    spec = peg()
    st = next(s for s in spec.states if s.name == "left_wall")
    con = spec.contact(st, st.contacts[0])
    ours = np.array(json.loads((ROOT / "results" / "peg.json").read_text())["A"])
    for a, grows in ((ours, True), (np.eye(3) / 3, False)):
        chk = check_one_point(spec, st, a, 0.2, n_theta=5, n_delta=5, n_mu=3)
        assert chk.tilt_grows == (5 * 3 if grows else 0)  # every sample on the edge, or none
        th = -spec.theta_max
        pose = [*body_pose(con, th, np.mean(st.contacts[0].delta)), th]
        r = simulate(spec, a, 0.2, init=[pose], max_steps=2, record=1)
        assert (r["trajectories"][0][-1][2] < th) == grows


def test_cli_verify_funnel_overrides_the_reports(tmp_path, capsys):
    """The tube optimum (the default insertion report) passes its own tube and fails the stricter
    V-measure: on the chamfers at theta = 0 it turns the part faster than k allows."""
    rep = str(ROOT / "results" / "peg-insertion.json")
    own, other = tmp_path / "tube.json", tmp_path / "measure.json"
    assert main(["verify", rep, "--grid", "21,21,5", "-o", str(own), "--quiet"]) == 0
    assert "tube" in json.loads(own.read_text())["certified_set"]
    assert main(["verify", rep, "--funnel", "measure", "--grid", "21,21,5", "-o", str(other), "--quiet"]) == 1
    v = json.loads(other.read_text())
    assert "measure" in v and "tube" not in v["certified_set"]
    assert any(s["failures"].get("measure_grows") for s in v["states"])
    assert main(["verify", rep, "--guarantee", "instant", "--funnel", "tube", "--quiet"]) == 2
    assert "--funnel applies to --guarantee insertion only" in capsys.readouterr().err
