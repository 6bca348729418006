"""The frictionless special case: ``options.objective: margin`` (mu_M = 0, maximise the row margin)."""

import json
import subprocess
import sys

import numpy as np
import pytest

from admsel.conditions import build_rows, frictionless_rows, rows_numpy
from admsel.guarantee import Instant, Settings
from admsel.pipeline import run_solve
from admsel.spec import load_spec
from problems import ROOT, peg, random_spd

FRICTIONLESS = ROOT / "problems" / "peg-frictionless.yaml"
OPT_TOL = 1e-7  # a perturbation of the optimum may not raise the margin by more (first order: 0)


@pytest.fixture(scope="module")
def solved():
    spec = load_spec(FRICTIONLESS)
    return spec, run_solve(spec, Instant(), Settings(starts=3))


def _cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "admsel.cli", *map(str, args)], capture_output=True, text=True,
                          cwd=cwd)


def test_the_dropped_rows_repeat_kept_rows_at_mu_0():
    """Every friction extreme collapses at mu = 0: a dropped Proposition row is its kept row there.

    Rows are scaled separately (unit largest coefficient), so the unscaled values are compared.
    """
    blocks, _ = build_rows(peg())
    kept = frictionless_rows(blocks)
    assert {b.family for b in kept} == {"prop2", "prop3"}
    assert sum(len(b.labels) for b in kept) < sum(len(b.labels) for b in blocks if b.family.startswith("prop"))
    rng = np.random.default_rng(3)
    for _ in range(5):
        a = random_spd(rng)
        for b in blocks:
            if not b.family.startswith("prop"):
                continue
            k = next(x for x in kept if x.state == b.state and x.family == b.family)
            unscaled = dict(zip((lab.rsplit("|", 1)[0] for lab in k.labels), rows_numpy([k], a, 0.0) * k.scale))
            for lab, v in zip(b.labels, rows_numpy([b], a, 0.0) * b.scale):
                assert v == pytest.approx(unscaled[lab.rsplit("|", 1)[0]], rel=1e-9, abs=1e-12)


def test_optimum_has_the_reported_margin_on_every_row(solved):
    spec, rep = solved
    assert rep["status"] == "optimal" and rep["objective"] == "margin"
    assert rep["mu_M"] == 0.0 and rep["exact_check"]["passed"]
    a = np.array(rep["A"])
    blocks = frictionless_rows(build_rows(spec)[0])
    rows = rows_numpy(blocks, a, 0.0)
    assert rows.size == rep["constraints"]["total"]
    assert rep["margin_M"] >= spec.options.margin
    assert np.all(rows <= -rep["margin_M"])  # numpy re-check, exactly the reported value
    assert -rows.max() == rep["margin_M"]
    assert rep["constraints"]["min_slack"] == rep["margin_M"]
    assert rep["constraints"]["binding"]  # a max-min optimum has binding rows
    assert all(s["mu_M"] == 0.0 for s in rep["starts"])


def test_optimum_is_a_local_maximum_of_the_margin(solved):
    """No small change of A (trace 1, positive definite) raises the smallest row margin."""
    spec, rep = solved
    a = np.array(rep["A"])
    blocks = frictionless_rows(build_rows(spec)[0])
    rng = np.random.default_rng(0)
    for _ in range(200):
        d = rng.standard_normal((3, 3))
        d = d + d.T
        d -= np.trace(d) / 3 * np.eye(3)
        b = a + 1e-4 * d / np.linalg.norm(d)
        if np.linalg.eigvalsh(b).min() <= 0:
            continue
        assert -rows_numpy(blocks, b, 0.0).max() <= rep["margin_M"] + OPT_TOL


def test_better_than_the_max_mu_admittance_at_mu_0(solved):
    spec, rep = solved
    committed = json.loads((ROOT / "results" / "peg.json").read_text())
    blocks = frictionless_rows(build_rows(spec)[0])
    other = -rows_numpy(blocks, np.array(committed["A_normalized"]), 0.0).max()
    assert 0 < other < rep["margin_M"]


def test_verify_at_mu_0_on_its_report(tmp_path):
    out = tmp_path / "pf.json"
    res = _cli("solve", FRICTIONLESS, "-o", out, "--starts", "2")
    assert res.returncode == 0, res.stderr
    assert "margin_M" in res.stdout
    rep = json.loads(out.read_text())
    assert rep["objective"] == "margin" and rep["mu_M"] == 0.0
    res = _cli("verify", out, "-o", tmp_path / "v.json", "--grid", "11,11,2")
    assert res.returncode == 0, res.stderr + res.stdout
    ver = json.loads((tmp_path / "v.json").read_text())
    assert ver["passed"] and ver["mu_M"] == 0.0


@pytest.mark.slow
def test_infeasible_even_without_friction_exits_1(tmp_path):
    """theta_M = 10 deg: the wall states near the cut-off conflict for every A, even at mu = 0."""
    spec = tmp_path / "steep.yaml"
    spec.write_text("schema_version: 1\nname: steep\ngenerator: peg_in_hole\ntheta_max_deg: 10.0\n"
                    "options: {objective: margin}\n")
    out = tmp_path / "steep.json"
    res = _cli("solve", spec, "-o", out, "--starts", "2", "--quiet")
    assert res.returncode == 1, res.stderr
    rep = json.loads(out.read_text())
    assert rep["status"] == "infeasible" and rep["objective"] == "margin"
    assert rep["margin_M"] is None and rep["mu_M"] is None
    assert set(rep["diagnosis"]["slack_needed"]) == {"prop2|left_wall", "prop2|right_wall"}


def test_objective_mu_is_unchanged():
    """The default objective still maximises mu_M over every row (and says so)."""
    spec = peg()
    assert spec.options.objective == "mu"
    rep = run_solve(spec, Instant(), Settings(starts=1, exact_grid={"n_theta": 5, "n_delta": 5, "n_mu": 2}))
    assert rep["objective"] == "mu" and "margin_M" not in rep
    assert rep["mu_M"] == pytest.approx(1.8433, abs=1e-4)
    assert rep["constraints"]["total"] == 834
