"""Regression on the committed optimum, and determinism of the report."""

import json
import subprocess
import sys

import pytest

from admsel.guarantee import Instant, Settings
from admsel.pipeline import run_solve
from admsel.files import strip_timing, to_json
from problems import ROOT, peg

REL_MU = 1e-6
ABS_A = 1e-5
COMMITTED = ROOT / "results" / "peg.json"


@pytest.fixture(scope="module")
def fresh(tmp_path_factory):
    out = tmp_path_factory.mktemp("reg") / "peg.json"
    res = subprocess.run([sys.executable, "-m", "admsel.cli", "solve", str(ROOT / "problems" / "peg.yaml"),
                          "-o", str(out), "--quiet"], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    return json.loads(out.read_text())


@pytest.mark.slow
def test_optimum_matches_committed(fresh):
    ref = json.loads(COMMITTED.read_text())
    assert fresh["status"] == ref["status"] == "optimal"
    assert fresh["mu_M"] == pytest.approx(ref["mu_M"], rel=REL_MU)
    for r1, r2 in zip(fresh["A_normalized"], ref["A_normalized"]):
        assert r1 == pytest.approx(r2, abs=ABS_A)
    assert fresh["constraints"]["census"] == ref["constraints"]["census"]
    assert fresh["constraints"]["by_family"] == ref["constraints"]["by_family"]


def test_paper_comparison_is_stable(fresh):
    p = fresh["paper"]
    assert p["at_paper_mu"]["rows_failing"] == 0
    assert abs(p["largest_mu_satisfied"] - 0.8314) / 0.8314 < 0.02


@pytest.mark.slow
def test_report_is_deterministic():
    spec = peg()
    a = to_json(strip_timing(run_solve(spec, Instant(), Settings(starts=2))))
    b = to_json(strip_timing(run_solve(spec, Instant(), Settings(starts=2))))
    assert a == b
