"""`admsel sweep --tolerance NAME --scale START:STOP:N`: the tolerance box scaled point by point (issue 20 item 5)."""

import copy
import json

import pytest

import admsel
from admsel.cli import main
from admsel.spec import load_document
from admsel.summaries import sweep_summary
from admsel.sweep import _journal_point, _tolerance_csv, tolerance_document
from problems import PEG, ROOT

TOL = ROOT / "problems" / "peg-tolerances.yaml"
GRIP = ROOT / "problems" / "peg-grip.yaml"
FAST = ["--starts", "1", "--exact-grid", "11,11,3", "--workers", "1", "--quiet"]
GRID = {"n_theta": 11, "n_delta": 11, "n_mu": 3}


def test_tolerance_document_scales_the_one_entry():
    base, _, _ = load_document(TOL)
    doc = tolerance_document(base, "right_wall", 2.5)
    right, left = doc["tolerances"]
    assert right["dx"] == pytest.approx([-0.05, 0.05], rel=1e-12) and "dy" not in right
    assert left == base["tolerances"][1]  # every other entry as written
    zero = tolerance_document(base, "right_wall", 0.0)["tolerances"][0]["dx"]
    assert zero == [0.0, 0.0] and all(str(v) == "0.0" for v in zero)  # no -0.0 in a report
    both = tolerance_document(base, "all", 0.5)["tolerances"]
    assert [t["dx"] for t in both] == [pytest.approx([-0.01, 0.01], rel=1e-12)] * 2
    assert base["tolerances"][0]["dx"] == [-0.02, 0.02]  # the base document is not touched


@pytest.mark.parametrize("spec, args, words", [
    (TOL, ["--tolerance", "nope", "--scale", "0:1:2"], "right_wall, left_wall"),
    (PEG, ["--tolerance", "right_wall", "--scale", "0:1:2"], "no tolerances"),
    (TOL, ["--tolerance", "right_wall", "--scale=-1:1:3"], "expected factors in [0"),
    (TOL, ["--tolerance", "right_wall", "--scale", "0:1:2", "--theta-max", "4:5:2"], "not --theta-max"),
    (TOL, ["--tolerance", "right_wall", "--scale", "0:1:2", "--delta-max", "0:0.1:2"], "not --theta-max"),
    (TOL, ["--tolerance", "right_wall", "--scale", "0:1:2", "--guarantee", "insertion", "--initial-tilt", "2:3:2"],
     "not --theta-max"),
    (GRIP, ["--tolerance", "grip", "--scale", "0:1:2", "--guarantee", "insertion", "--max-force", "50"],
     "offsets the part in the gripper under a force limit"),  # the sweep refuses what its solve refuses, first
    (TOL, ["--tolerance", "right_wall", "--scale", "0:1:2", "--conditions", "printed"], "not with --conditions printed"),
    (TOL, ["--tolerance", "right_wall"], "expected --scale"),
    (TOL, ["--scale", "0:1:2"], "apply to --tolerance"),
    (TOL, ["--theta-max", "4:5:2", "--no-jam"], "apply to --tolerance"),
    (TOL, ["--tolerance", "../x", "--scale", "0:1:2"], "letters, digits"),
    (TOL, ["--tolerance", "right_wall", "--scale", "60:60:1"], "at the scale 60 of the tolerance box right_wall"),
])
def test_refusals_are_one_line_before_any_work(tmp_path, capsys, spec, args, words):
    out = tmp_path / "s.json"
    assert main(["sweep", str(spec), *args, "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and words in err, err
    assert list(tmp_path.iterdir()) == []  # no journal, no report


def test_the_api_refuses_as_the_cli():
    p = admsel.load(TOL)
    with pytest.raises(admsel.UsageError, match="add --tolerance"):
        p.sweep(scale=[0.0, 1.0], output="x.json")
    with pytest.raises(admsel.UsageError, match="expected factors"):
        p.sweep(tolerance="right_wall", scale=[float("nan")], output="x.json")


def _point(**extra):
    return {"index": 0, "status": "optimal", "mu_M": 1.25, "A_normalized": [[0.5, 0, 0], [0, 0.25, 0], [0, 0, 0.25]],
            "condition_number": 2.0, "force_scale": 3.0, "exact_check_passed": True, "rows": 10, "active_bounds": [],
            "warm_start": False, "ipopt_runs": 1, "time_s": 1.5, **extra}


def test_journaled_points_of_every_whole_solve_axis_are_accepted():
    """A journaled insertion or tolerance point is a point of its sweep (resuming it reuses it), a broken box not."""
    tol = _point(scale=1.0, box={"right_wall": {"dx": [-0.02, 0.02], "dy": [0.0, 0.0]}})
    assert _journal_point(tol, [0.1, 0.2], 2, "tolerance_scale")
    assert not _journal_point({**tol, "box": {"right_wall": {"dx": [0.02]}}}, None, 2, "tolerance_scale")
    assert not _journal_point(tol, None, 2, "theta_M_deg")
    assert _journal_point(_point(initial_tilt_deg=3.0, tilt_max_deg=5.0), None, 2, "initial_tilt_deg")


def test_a_point_refused_at_its_scale_is_recorded_and_its_successor_starts_cold():
    from admsel.errors import SpecError
    from admsel.sweep import solve_tolerance_point

    err = SpecError("s.yaml", "tolerances", "at the scale 2 of the tolerance box right_wall: breaks", "less")
    res = solve_tolerance_point({"index": 3, "scale": 2.0, "box": {"right_wall": {"dx": [-0.04, 0.04],
                                                                                 "dy": [0.0, 0.0]}}, "refused": err})
    pt = res["point"]
    assert res["x"] is None and pt["status"] == "refused" and pt["mu_M"] is None and pt["ipopt_runs"] == 0
    assert pt["error"] == str(err) and _journal_point(pt, None, 4, "tolerance_scale")
    text = sweep_summary(_report([pt]), "")
    assert "refused    s.yaml: tolerances: at the scale 2" in text


def test_an_insertion_tolerance_sweep_chains_whole_insertion_solves(tmp_path, monkeypatch):
    """``--tolerance NAME --guarantee insertion``: each point a whole insertion solve of the scaled box (the solve
    itself, ``_whole_point``, stubbed: its certificate is the insertion solve's, tested with it), warm-started along
    the chain, its Theta recorded; a point the guarantee refuses when it builds is recorded refused, the sweep goes
    on."""
    import admsel.sweep as sw
    from admsel.errors import SpecError
    from admsel.spec import parse_spec

    seen = []

    def whole(task):
        seen.append(task)
        if task["scale"] == 2.0:
            raise SpecError("s.yaml", "initial", "lands outside every state", "a smaller initial set")
        mu = 0.8 - 0.1 * task["scale"]
        rep = {"insertion": {"tilt_max_deg": 3.5}}
        keys = {k: v for k, v in _point(mu_M=mu).items() if k != "index"}  # the keys _whole_point returns
        return rep, {**keys, "warm_start": task["warm"] is not None}, [0.1, mu]

    monkeypatch.setattr(sw, "_whole_point", whole)
    monkeypatch.setattr(sw, "point_spec", lambda task: parse_spec(copy.deepcopy(task["doc"]), task["file"],
                                                                  task["sha"]))  # the states are the solve's
    out = tmp_path / "i.json"
    rep = admsel.load(TOL).sweep(tolerance="right_wall", scale=[0.0, 1.0, 2.0], guarantee="insertion", output=out)
    assert (rep["axis"], rep["guarantee"], rep["model"], rep["funnel"]) == ("tolerance_scale", "insertion", "rigid",
                                                                             "tube")
    assert [t["doc"]["tolerances"][0]["dx"] for t in seen] == [[0.0, 0.0], [-0.02, 0.02], [-0.04, 0.04]]
    assert all(isinstance(t["guarantee"], admsel.Insertion) and t["device"] == admsel.load(TOL).spec.device
               for t in seen)
    assert seen[0]["warm"] is None and seen[1]["warm"] == [0.1, 0.8]  # along the chain
    p0, p1, p2 = rep["points"]
    assert (p0["mu_M"], p0["tilt_max_deg"], p1["warm_start"]) == (0.8, 3.5, True)
    assert p2["status"] == "refused" and p2["error"].startswith("s.yaml: initial: at the scale 2 of the tolerance box "
                                                                "right_wall: lands outside")
    assert all(_journal_point(p, None, 3, "tolerance_scale") for p in rep["points"])
    rec = json.loads(out.with_name(out.name + ".journal.jsonl").read_text().splitlines()[0])
    assert rec["key"]["guarantee"] == "insertion" and "no_jam" not in rec["key"]
    text = sweep_summary(rep, "")
    assert "sweep of the insertion guarantee over the scale of the tolerance box right_wall" in text
    assert out.with_suffix(".csv").read_text().splitlines()[0].startswith("scale,status,mu_M")


def _report(points):
    return {"name": "peg-tolerances", "spec_file": str(TOL), "axis": "tolerance_scale", "tolerance": "right_wall",
            "no_jam": False, "axes": {"tolerance_scale": [p["scale"] for p in points]}, "points": points}


def test_summary_csv_and_plot_of_a_tolerance_sweep(tmp_path):
    pts = [_point(index=0, scale=0.0, box={"right_wall": {"dx": [0.0, 0.0], "dy": [0.0, 0.0]}}),
           _point(index=1, scale=1.0, mu_M=None, status="infeasible", condition_number=None, force_scale=None,
                  exact_check_passed=None, A_normalized=None, box={"right_wall": {"dx": [-0.02, 0.02],
                                                                                  "dy": [0.0, 0.0]}})]
    text = sweep_summary(_report(pts), "")
    assert "over the scale of the tolerance box right_wall" in text
    lines = text.splitlines()
    assert lines[2].split()[:3] == ["0", "optimal", "1.250000"] and lines[2].endswith("nominal")
    assert lines[3].split()[:3] == ["1", "infeasible", "-"] and lines[3].endswith("right_wall dx [-0.02, 0.02]")
    csv = _tolerance_csv(pts, ["right_wall"]).splitlines()
    assert csv[0].startswith("scale,status,mu_M,condition_number") and csv[0].endswith(
        "right_wall_dx_lo,right_wall_dx_hi,right_wall_dy_lo,right_wall_dy_hi")
    assert csv[1].split(",")[:3] == ["0.0", "optimal", "1.25"] and csv[2].split(",")[-4:] == ["-0.02", "0.02",
                                                                                              "0.0", "0.0"]
    pytest.importorskip("matplotlib")
    from admsel.plot import plot_sweep

    drawn = plot_sweep(_report(pts), tmp_path / "t.png")
    assert drawn["kind"] == "lines" and drawn["mu_M"][0] == 1.25 and drawn["mu_M"][1] != drawn["mu_M"][1]  # NaN
    assert (tmp_path / "t.png").stat().st_size > 0


@pytest.mark.slow
def test_the_point_at_scale_1_is_the_solve_of_the_spec_and_resumes(tmp_path):
    """Scale 1 is the spec's own box: the sweep's point (no warm start) is ``solve`` with the same starts, to 1e-9;
    run again, nothing is solved and the journal is unchanged."""
    out = tmp_path / "s.json"
    args = ["sweep", str(TOL), "--tolerance", "right_wall", "--scale", "1:1:1", *FAST, "-o", str(out)]
    assert main(args) == 0
    rep = json.loads(out.read_text())
    assert rep["axis"] == "tolerance_scale" and rep["tolerance"] == "right_wall" and rep["model"] == "sliding"
    (pt,) = rep["points"]
    assert pt["scale"] == 1.0 and pt["box"] == {"right_wall": {"dx": [-0.02, 0.02], "dy": [0.0, 0.0]}}
    assert pt["status"] == "optimal" and pt["exact_check_passed"] and not pt["warm_start"]
    solo = admsel.load(TOL).solve(1, exact_grid=GRID)
    assert pt["mu_M"] == pytest.approx(solo.mu_M, rel=1e-9)
    journal = out.with_name(out.name + ".journal.jsonl")
    before = journal.read_text()
    assert main(args) == 0  # resumed: every point is in the journal
    assert journal.read_text() == before
    assert json.loads(out.read_text())["points"][0]["mu_M"] == pt["mu_M"]


@pytest.mark.slow
def test_the_point_at_scale_0_of_a_one_entry_box_is_the_spec_without_it(tmp_path):
    """Scale 0 of the only entry is the nominal drawing: the point equals the spec without a tolerances block."""
    base, _, _ = load_document(TOL)
    one = copy.deepcopy(base)
    one["tolerances"] = one["tolerances"][:1]  # right_wall only
    res = admsel.from_document(one, str(TOL)).sweep(tolerance="right_wall", scale=[0.0], output=tmp_path / "z.json",
                                                    starts=1, exact_grid=(11, 11, 3))
    (pt,) = res["points"]
    assert pt["box"] == {"right_wall": {"dx": [0.0, 0.0], "dy": [0.0, 0.0]}} and pt["status"] == "optimal"
    del one["tolerances"]
    solo = admsel.from_document(one, str(TOL)).solve(1, exact_grid=GRID)
    assert pt["mu_M"] == pytest.approx(solo.mu_M, rel=1e-9)
