"""When the solver cannot do it: infeasible specs, limits, exceptions, killed runs."""

import json
import os
import signal
import subprocess
import sys
import time

import pytest
import yaml

from admsel import api, cli
from admsel.examples import peg_in_hole
from problems import PEG


@pytest.mark.slow
def test_infeasible_spec_is_diagnosed(tmp_path, capsys):
    """Cut-off 0.1 above the bottom: the wall states near seating cannot be certified by any A."""
    spec = tmp_path / "cut.yaml"
    spec.write_text(yaml.safe_dump(peg_in_hole(cut=0.1, name="cut")))
    out = tmp_path / "cut.json"
    assert cli.main(["solve", str(spec), "-o", str(out), "--starts", "2"]) == 1
    rep = json.loads(out.read_text())
    assert rep["status"] == "infeasible" and rep["mu_M"] is None
    needed = rep["diagnosis"]["slack_needed"]
    assert set(needed) == {"prop2|left_wall", "prop2|right_wall"}
    assert rep["diagnosis"]["families"] == ["prop2"]
    assert "diagnosis" in capsys.readouterr().out


def test_solver_exception_writes_an_error_report(tmp_path, monkeypatch, capsys):
    def boom(*a, **k):
        raise RuntimeError("Error in Function::call for 'admsel' [IpoptInterface] at .../casadi\nmore")

    monkeypatch.setattr(api, "run_solve", boom)
    out = tmp_path / "r.json"
    assert cli.main(["solve", str(PEG), "-o", str(out)]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "solver failure" in err and "Traceback" not in err
    rep = json.loads(out.read_text())
    assert rep["status"] == "error" and "IpoptInterface" in rep["error"]


@pytest.mark.slow
def test_killed_runs_leave_the_old_or_the_new_report(tmp_path):
    """SIGKILL at several moments: the report is always the old one or a complete new one."""
    out = tmp_path / "peg.json"
    old = {"status": "old"}
    out.write_text(json.dumps(old))
    seen = set()
    for delay in (0.3, 1.0, 1.8, 2.4, 3.0, None):  # None: let the last run finish
        proc = subprocess.Popen([sys.executable, "-m", "admsel.cli", "solve", str(PEG), "-o", str(out),
                                 "--quiet", "--starts", "4"], stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL)
        if delay is not None:
            time.sleep(delay)
            if proc.poll() is None:
                os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        rep = json.loads(out.read_text())  # never a partial file
        seen.add(rep["status"])
        assert rep == old or rep["status"] == "optimal"
    assert seen == {"old", "optimal"}  # both moments were exercised


@pytest.mark.parametrize("starts", [1])
def test_iteration_limit_is_not_optimal(tmp_path, starts):
    out = tmp_path / "r.json"
    assert cli.main(["solve", str(PEG), "-o", str(out), "--starts", str(starts),
                     "--ipopt-option", "max_iter=3", "--quiet"]) == 1
    rep = json.loads(out.read_text())
    assert rep["status"] == "limit"
    assert all(s["status"] != "optimal" for s in rep["starts"])


def test_state_that_can_never_hold_is_bad_input(tmp_path, capsys):
    """Two parallel walls: omega = 0 for every A (instantaneous centre at infinity)."""
    doc = yaml.safe_load(PEG.read_text())
    doc["contact_states"] = [{
        "name": "parallel", "type": "e-v,e-v", "theta_deg": [1.0, 2.0], "slide": [0.0, -1.0], "rotation": "cw",
        "contacts": [{"part_edge": ["B3", "B4"], "fixture_vertex": "LC", "delta": [0.5, 1.0]},
                     {"part_edge": ["B1", "B2"], "fixture_vertex": "RC", "delta": [2.0, 2.5]}]}]
    spec = tmp_path / "par.yaml"
    spec.write_text(yaml.safe_dump(doc))
    out = tmp_path / "r.json"
    assert cli.main(["solve", str(spec), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "identically zero" in err and not out.exists()


@pytest.mark.slow
def test_a_failed_sampled_check_names_itself_in_the_error_key(monkeypatch):
    """Status ``error`` from a violated sound certificate carries ``error``: the failing states and the first sample."""
    from admsel import exact
    from admsel.exact import StateCheck
    from admsel.guarantee import Instant, Settings
    from admsel.pipeline import run_solve
    from admsel.spec import load_spec
    from admsel.summaries import solve_summary

    def failing(spec, a, mu, *args, **kwargs):
        return [StateCheck("right_wall", 10, 3, 0.1, failures={"not_reducing": 3},
                           first_violation={"theta_deg": 1.0, "delta": 0.5, "mu": 0.2, "modes": ["slide+"]})]

    monkeypatch.setattr(exact, "check_all", failing)
    rep = run_solve(load_spec(PEG), Instant(), Settings(starts=1))
    assert rep["status"] == "error"
    assert rep["error"].startswith("exact check failed (sliding model): 3 of 10 samples violate")
    assert "'right_wall' 3 (not_reducing 3)" in rep["error"] and "theta = 1 deg" in rep["error"]
    assert "\n" not in rep["error"]
    assert "error      exact check failed" in solve_summary(rep, "")


def test_no_verified_start_names_itself_in_the_error_key():
    from admsel.pipeline import error_of

    starts = [{"status": "optimal", "max_row": 3e-4}, {"status": "optimal", "max_row": 2e-5},
              {"status": "inaccurate", "max_row": None}]
    msg = error_of({"A": None, "starts": starts})
    assert msg == ("no start ended with an answer that passes the numpy re-check of its rows (1 inaccurate, "
                   "2 optimal); the smallest largest row was 2e-05 (expected <= -margin)")
    assert error_of({"A": None, "starts": []}).startswith("no start was run")
