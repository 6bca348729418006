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
from admsel.cli import parse_range
import admsel
from admsel.sweep import chains, point_document, tilt_document
from problems import PEG, ROOT

FAMILY = ROOT / "problems" / "peg-family.yaml"
ARGS = ["--theta-max", "4.6:5.4:3", "--starts", "2", "--quiet"]
GRID2 = ["--theta-max", "5:5.6:3", "--delta-max", "0.05:0.13:2", "--starts", "2", "--quiet"]


def _strip(path):
    doc = json.loads(path.read_text())
    doc.pop("versions", None)  # machine-dependent, like time_s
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


@pytest.mark.slow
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


@pytest.mark.slow
def test_killed_sweep_resumes_to_the_same_result(tmp_path):
    # 8 points in chains of 4: the kill lands inside a chain, whose next point must warm-start
    # from the journal's copy of its predecessor to end byte-identical
    args = ["--theta-max", "4.6:6:8", "--chain-length", "4", "--starts", "2", "--quiet", "--workers", "1"]
    ref = tmp_path / "ref" / "s.json"
    assert main(["sweep", str(FAMILY), *args, "-o", str(ref)]) == 0
    out = tmp_path / "run" / "s.json"
    cmd = [sys.executable, "-m", "admsel.cli", "sweep", str(FAMILY), *args, "-o", str(out)]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    journal = out.with_name(out.name + ".journal.jsonl")
    deadline = time.time() + 120
    while time.time() < deadline and proc.poll() is None:
        if journal.exists() and journal.read_text().count("\n") >= 2:
            break
        time.sleep(0.005)
    assert proc.poll() is None, "the sweep ended before it could be killed"
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    n_before = journal.read_text().count("\n")
    assert 2 <= n_before < 8
    res = subprocess.run(cmd, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    assert out.read_bytes().replace(b" ", b"") != b""
    assert _strip(out) == _strip(ref)
    strip_bytes = [json.dumps(p, sort_keys=True) for p in _strip(out)["points"]]
    assert strip_bytes == [json.dumps(p, sort_keys=True) for p in _strip(ref)["points"]]
    lines = [ln for ln in journal.read_text().splitlines() if ln.strip()]
    assert len({json.loads(ln)["point"]["index"] for ln in lines if ln.endswith("}")}) == 8
    assert sum(ln.endswith("}") for ln in lines) == 8  # finished points were skipped, not redone
    assert sum(p["warm_start"] for p in _strip(out)["points"]) >= 4  # the chains did warm-start


def test_chains_are_fixed_runs_within_a_row():
    assert chains(5, 2, 2) == [[0, 1], [2, 3], [4], [5, 6], [7, 8], [9]]
    assert chains(3, 1, 1) == [[0], [1], [2]]


@pytest.mark.slow
def test_warm_start_gives_the_multistart_answer(tmp_path):
    warm, cold = tmp_path / "w.json", tmp_path / "c.json"
    grid = ["--theta-max", "4.6:7.6:4", "--starts", "3", "--quiet", "--workers", "1"]
    assert main(["sweep", str(FAMILY), *grid, "-o", str(warm)]) == 0
    assert main(["sweep", str(FAMILY), *grid, "--chain-length", "1", "-o", str(cold)]) == 0
    pw, pc = json.loads(warm.read_text())["points"], json.loads(cold.read_text())["points"]
    assert [p["warm_start"] for p in pw] == [False, True, True, True]
    assert not any(p["warm_start"] for p in pc)
    assert sum(p["ipopt_runs"] for p in pw) < sum(p["ipopt_runs"] for p in pc)
    for a, b in zip(pw, pc):
        assert a["mu_M"] >= b["mu_M"] - 1e-9 * b["mu_M"], (a["theta_M_deg"], a["mu_M"], b["mu_M"])


@pytest.mark.slow
def test_two_axis_grid_order_and_delta(tmp_path):
    out = tmp_path / "g.json"
    assert main(["sweep", str(FAMILY), *GRID2, "--workers", "2", "-o", str(out)]) == 0
    res = json.loads(out.read_text())
    got = [(p["delta_M"], p["theta_M_deg"]) for p in res["points"]]
    assert got == [(d, t) for d in (0.05, 0.13) for t in (5.0, 5.3, 5.6)]  # delta_M outer, theta_M inner
    assert res["axes"] == {"theta_M_deg": [5.0, 5.3, 5.6], "delta_M": [0.05, 0.13]}
    mu = {(p["delta_M"], p["theta_M_deg"]): p["mu_M"] for p in res["points"]}
    for t in (5.0, 5.3, 5.6):  # a smaller lateral bound is a smaller chamfer box: never a smaller mu_M
        assert mu[(0.05, t)] >= mu[(0.13, t)] - 1e-9
    csv = out.with_suffix(".csv").read_text().splitlines()
    assert csv[1].split(",")[:2] == ["5.0", "0.05"]


@pytest.mark.slow
def test_delta_axis_alone_and_refusals(tmp_path, capsys):
    out = tmp_path / "d.json"
    assert main(["sweep", str(FAMILY), "--delta-max", "0:0.1:2", "--starts", "2", "--quiet", "-o", str(out)]) == 0
    res = json.loads(out.read_text())
    assert [(p["theta_M_deg"], p["delta_M"]) for p in res["points"]] == [(5.0, 0.0), (5.0, 0.1)]
    # a lateral bound at which the peg could land on the fixture's top surface: one line, nothing written
    bad = tmp_path / "bad.json"
    assert main(["sweep", str(FAMILY), "--theta-max", "5:15:3", "--delta-max", "0:0.1:2", "-o", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "parameters.lateral_max" in err and "top surface" in err
    assert not bad.exists()
    assert main(["sweep", str(PEG), "--delta-max", "0:0.1:2", "-o", str(bad)]) == 2
    assert "generator" in capsys.readouterr().err
    assert main(["sweep", str(FAMILY), "-o", str(bad)]) == 2
    assert not bad.exists()


@pytest.mark.slow
def test_plot_lines_and_heat_map(tmp_path):
    pytest.importorskip("matplotlib")
    from admsel.plot import plot_sweep

    line, heat = tmp_path / "l.png", tmp_path / "h.png"
    assert main(["sweep", str(FAMILY), *ARGS, "-o", str(tmp_path / "l.json"), "--plot", str(line)]) == 0
    assert line.stat().st_size > 10_000 and line.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    res = json.loads((tmp_path / "l.json").read_text())
    drawn = plot_sweep(res, tmp_path / "again.png")
    assert drawn["kind"] == "lines" and drawn["mu_M"] == [p["mu_M"] for p in res["points"]]
    assert main(["sweep", str(FAMILY), *GRID2, "-o", str(tmp_path / "h.json"), "--plot", str(heat)]) == 0
    assert heat.stat().st_size > 10_000
    assert plot_sweep(json.loads((tmp_path / "h.json").read_text()), tmp_path / "h2.png")["kind"] == "heatmap"


@pytest.mark.slow
def test_dask_gives_the_local_result(tmp_path):
    distributed = pytest.importorskip("distributed")
    local, remote = tmp_path / "l.json", tmp_path / "d.json"
    grid = ["--theta-max", "4.6:5.4:3", "--chain-length", "2", "--starts", "2", "--quiet"]
    assert main(["sweep", str(FAMILY), *grid, "--workers", "1", "-o", str(local)]) == 0
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  dashboard_address=None) as cluster:
        assert main(["sweep", str(FAMILY), *grid, "--dask", cluster.scheduler_address, "-o", str(remote)]) == 0
    assert _strip(local) == _strip(remote)


@pytest.mark.slow
@pytest.mark.parametrize("theta, feasible", [(5.0, True), (9.0, False)])
def test_phase_one_agrees_with_the_multistart(theta, feasible):
    from admsel.conditions import build_rows
    from admsel.nlp import parametric_nlp, parametric_values
    from admsel.solve import DEFAULT_IPOPT, make_parametric_solver, phase_one, solve, start_points
    from admsel.spec import parse_spec

    base, file, sha = load_document(FAMILY)
    spec = parse_spec(point_document(base, file, theta)[0], file, sha)
    blocks, _ = build_rows(spec)
    n = sum(len(b.labels) for b in blocks)
    p1, x, g = make_parametric_solver(n, DEFAULT_IPOPT, slack=True)
    nlp = parametric_nlp(spec, blocks, x, g)
    p = parametric_values(blocks, nlp.kappa)
    vals = phase_one(nlp, p1, p, start_points(2, 0, kappa=nlp.kappa))
    main_solver = make_parametric_solver(n, DEFAULT_IPOPT)[0]
    sol = solve(nlp, blocks, n_starts=2, solver=main_solver, p=p, eps=spec.options.epsilon_diag)
    if feasible:
        assert len(vals) == 1 and vals[0] < 0 and sol.status == "optimal"
    else:  # every start: the smallest possible largest row is positive, and IPOPT finds nothing verified
        assert len(vals) == 2 and min(vals) >= spec.options.margin
        assert sol.x is None and sol.status == "infeasible"


@pytest.mark.slow
def test_delta_max_sets_the_lateral_bound_of_an_enumerated_spec():
    from admsel.enumerate import expand
    from admsel.spec import parse_spec

    base, file, sha = load_document(ROOT / "problems" / "peg-auto.yaml")
    doc, dropped = point_document(base, file, 5.0, 0.2)
    assert doc["enumeration"]["lateral"] == [-0.2, 0.2] and not dropped
    assert base["enumeration"]["lateral"] != [-0.2, 0.2]  # the base document is not changed
    narrow = expand(parse_spec(doc, file, sha))
    chamfer = next(s for s in narrow.states if "chamfer" in s.contacts[0].fixture)
    wide = expand(parse_spec(point_document(base, file, 5.0)[0], file, sha))
    same = next(s for s in wide.states if s.name == chamfer.name)
    width = [s.contacts[0].delta[1] - s.contacts[0].delta[0] for s in (chamfer, same)]
    assert width[0] < width[1]  # a smaller lateral bound reaches less of the chamfer face


def test_insertion_sweep_point_document_sets_the_initial_tilts():
    base, _, _ = load_document(PEG)
    doc = tilt_document(base, 3.0)
    assert doc["initial"]["theta_deg"] == [-3.0, 3.0] and doc["theta_max_deg"] == base["theta_max_deg"]
    doc = tilt_document(base, 7.0)  # the initial tilts must lie within theta_max_deg
    assert doc["initial"]["theta_deg"] == [-7.0, 7.0] and doc["theta_max_deg"] == 7.0
    assert "initial" not in base  # the base document is not touched


@pytest.mark.slow
def test_insertion_sweep_is_the_solve_at_each_tilt_and_resumes(tmp_path):
    """Each point of ``sweep --guarantee insertion`` is the insertion solve of the spec with those initial tilts:
    its first point (no warm start) is ``solve`` with the same starts, to 1e-9; run again, nothing is solved."""
    out = tmp_path / "s.json"
    args = ["sweep", str(PEG), "--guarantee", "insertion", "--initial-tilt", "3:5:2", "--max-condition", "250",
            "--starts", "1", "--workers", "1", "--exact-grid", "11,11,3", "-o", str(out), "--quiet"]
    assert main(args) == 0
    rep = json.loads(out.read_text())
    assert rep["axis"] == "initial_tilt_deg" and rep["guarantee"] == "insertion"
    assert rep["device"]["max_condition"] == 250.0
    p3, p5 = rep["points"]
    assert (p3["initial_tilt_deg"], p5["initial_tilt_deg"]) == (3.0, 5.0)
    assert p3["tilt_max_deg"] == pytest.approx(5.0, rel=1e-12)  # Theta follows: the tilts + the tube's 2 deg
    assert p5["tilt_max_deg"] == pytest.approx(7.0, rel=1e-12)
    assert all(p["status"] == "optimal" and p["exact_check_passed"] for p in rep["points"])
    assert all(p["condition_number"] <= 250 * (1 + 1e-6) for p in rep["points"])
    base, _, _ = load_document(PEG)
    solo = admsel.from_document(tilt_document(base, 3.0), str(PEG)).with_device(max_condition=250).solve(
        1, guarantee="insertion", exact_grid={"n_theta": 11, "n_delta": 11, "n_mu": 3})
    assert p3["mu_M"] == pytest.approx(solo.mu_M, rel=1e-9)
    assert out.with_suffix(".csv").read_text().splitlines()[0].startswith("initial_tilt_deg,tilt_max_deg,status")
    before = out.with_name(out.name + ".journal.jsonl").read_text()
    assert main(args) == 0  # resumed: every point is in the journal
    assert out.with_name(out.name + ".journal.jsonl").read_text() == before


def test_a_cliff_in_a_sweep_is_named_with_what_may_recover_it():
    """The V-slot key's sweep fell 0.939 -> 0.074 at one theta_M (4 x 4 sub-boxes recover 0.399): the summary
    says so. A neighbour at the cap mu_max is no reference, and a smooth decline is no cliff."""
    from admsel.summaries import sweep_summary

    def rep(mus, capped=()):
        pts = [{"theta_M_deg": float(i), "delta_M": None, "status": "optimal" if m else "infeasible", "mu_M": m,
                "active_bounds": ["mu_M = mu_max"] if i in capped else []} for i, m in enumerate(mus)]
        return {"axes": {"theta_M_deg": [p["theta_M_deg"] for p in pts], "delta_M": [None]}, "points": pts}

    lines = [ln for ln in sweep_summary(rep([0.95, 0.939, 0.074, 0.9]), "").splitlines() if ln.startswith("cliff")]
    assert len(lines) == 1 and "theta_M = 2 deg" in lines[0] and "sub-boxes" in lines[0]
    assert "cliff" not in sweep_summary(rep([5.0, 1.2, 0.9, 0.7, 0.5], capped=(0,)), "")
    assert "falls to 0 (infeasible)" in sweep_summary(rep([0.5, 0.4, None]), "")
