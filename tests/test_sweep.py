"""`admsel sweep`: grid order, independence from workers, resume after SIGKILL."""

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from admsel.cli import main
from admsel.spec import load_document
from admsel.sweep import parse_range, point_document
from problems import PEG, ROOT

FAMILY = ROOT / "problems" / "peg-family.yaml"
ARGS = ["--theta-max", "4.6:5.4:3", "--starts", "2", "--quiet"]


def _strip(path):
    doc = json.loads(path.read_text())
    for p in doc["points"]:
        p.pop("time_s")
    return doc


def test_parse_range_and_clipping():
    assert parse_range("1:3:3", "--theta-max") == [1.0, 2.0, 3.0]
    with pytest.raises(ValueError):
        parse_range("1:3", "--theta-max")
    base, file, _ = load_document(PEG)
    doc, dropped = point_document(base, file, 4.0)
    assert set(dropped) == {"two_point_ccw_tilt", "two_point_cw_tilt"}  # they exist above 4.39 deg only
    assert doc["contact_states"][0]["theta_deg"] == [-4.0, 4.0]


def test_hand_written_spec_is_not_swept_beyond_its_theta_max(tmp_path, capsys):
    assert main(["sweep", str(PEG), "--theta-max", "4:6:3", "-o", str(tmp_path / "s.json")]) == 2
    assert "theta_max_deg" in capsys.readouterr().err


def test_workers_do_not_change_the_result(tmp_path):
    a, b = tmp_path / "a" / "s.json", tmp_path / "b" / "s.json"
    assert main(["sweep", str(FAMILY), *ARGS, "--workers", "1", "-o", str(a)]) == 0
    assert main(["sweep", str(FAMILY), *ARGS, "--workers", "2", "-o", str(b)]) == 0
    sa = _strip(a)
    assert sa == _strip(b)
    assert [p["theta_M_deg"] for p in sa["points"]] == [4.6, 5.0, 5.4]
    assert {"theta_M_deg", "delta_M", "status", "mu_M", "A_normalized", "time_s"} <= set(
        json.loads(a.read_text())["points"][0])
    assert a.with_suffix(".csv").read_text().count("\n") == 4


def test_killed_sweep_resumes_to_the_same_result(tmp_path):
    ref = tmp_path / "ref" / "s.json"
    assert main(["sweep", str(FAMILY), *ARGS, "--workers", "1", "-o", str(ref)]) == 0
    out = tmp_path / "run" / "s.json"
    cmd = [sys.executable, "-m", "admsel.cli", "sweep", str(FAMILY), *ARGS, "--workers", "1", "-o", str(out)]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    journal = out.with_name(out.name + ".journal.jsonl")
    deadline = time.time() + 120
    while time.time() < deadline and proc.poll() is None:
        if journal.exists() and journal.read_text().count("\n") >= 1:
            break
        time.sleep(0.05)
    if proc.poll() is None:
        os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert journal.read_text().count("\n") >= 1
    res = subprocess.run(cmd, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    assert _strip(out) == _strip(ref)
    lines = [ln for ln in journal.read_text().splitlines() if ln.strip()]
    assert len({json.loads(ln)["point"]["index"] for ln in lines if ln.endswith("}")}) == 3
    assert sum(ln.endswith("}") for ln in lines) == 3  # finished points were skipped, not redone
