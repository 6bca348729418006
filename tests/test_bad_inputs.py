"""Bad input beyond the spec (issue 19, item 9): every other input of the CLI and the API, by category.

The rule for each case: exit 2 with one line on stderr (no traceback, no "internal error") and
nothing written, or exit 0/1 with a valid report; the API raises the package's typed errors.
Categories: output paths, sizes, report fields, nonsense success, flags, journal, interrupts, API.
"""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import admsel
from admsel import exact
from admsel.cli import main
from admsel.simulate import seated

ROOT = Path(__file__).resolve().parent.parent
PEG = str(ROOT / "problems" / "peg.yaml")
PEG_REPORT = ROOT / "results" / "peg.json"
INSERTION_REPORT = ROOT / "results" / "peg-insertion.json"
EYE = "[[1, 0, 0], [0, 1, 0], [0, 0, 1]]\n"


def snapshot(folder: Path) -> dict:
    return {str(p.relative_to(folder)): (p.is_dir(), p.stat().st_size if p.is_file() else 0)
            for p in sorted(folder.rglob("*"))}


@pytest.fixture
def work(tmp_path, monkeypatch):
    """A working folder with an identity A file, a folder and a plain file to trip output paths over."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "eye.json").write_text(EYE)
    (tmp_path / "adir").mkdir()
    (tmp_path / "afile").write_text("x")
    return tmp_path


def refused(argv: list[str], folder: Path, capsys, code: int = 2) -> str:
    """Run the CLI in-process: exit ``code``, one stderr line without a traceback, nothing written; the line."""
    before = snapshot(folder)
    try:
        rc = main(argv)
    except SystemExit as stop:  # the parser's own refusals
        rc = stop.code
    err = capsys.readouterr().err
    assert rc == code, err
    assert err.count("\n") == 1 and err.endswith("\n"), err
    assert "Traceback" not in err and "internal error" not in err, err
    assert snapshot(folder) == before
    return err.strip()


# ------------------------------------------------------------------------------------------------
# Output paths: checked before any work

COMMANDS = {
    "solve": ["solve", PEG, "--starts", "1"],
    "verify": ["verify", PEG, "--A", "eye.json", "--mu", "0.1", "--grid", "3,3,2"],
    "bound": ["bound", PEG, "--grid", "3", "--starts", "1"],
    "sweep": ["sweep", PEG, "--theta-max", "3:4:2", "--workers", "1", "--starts", "1"],
    "front": ["front", PEG, "--max-condition", "10:100:2", "--starts", "1"],
    "enumerate": ["enumerate", PEG],
    "simulate": ["simulate", PEG, "--A", "eye.json", "--mu", "0.1", "--trials", "2"],
    "show": ["show", PEG],
}
OUTPUTS = [(cmd, "-o") for cmd in COMMANDS] + [("sweep", "--plot"), ("front", "--plot"), ("simulate", "--plot"),
                                                ("export", "--mjcf")]
BAD_PATHS = {
    "folder": ("adir", "is a folder"),
    "parent_is_file": ("afile/out.dat", "afile is not a folder"),
    "unwritable": ("/sys/admsel-out.dat", "cannot write in /sys"),
    "not_regular": ("/dev/null", "is not a regular file"),
    "name_too_long": ("n" * 250 + ".dat", "cannot write in ."),
}


def _argv(cmd: str, flag: str, path: str) -> list[str]:
    if cmd == "export":
        return ["export", PEG, "--A", "eye.json", "--mu", "0.1", "--mjcf", path]
    base = COMMANDS[cmd] + (["-o", "given.json"] if flag != "-o" else [])
    return base + [flag, path]


@pytest.mark.parametrize("kind", BAD_PATHS)
@pytest.mark.parametrize("cmd,flag", OUTPUTS, ids=[f"{c}{f}" for c, f in OUTPUTS])
def test_output_path(cmd, flag, kind, work, capsys):
    path, what = BAD_PATHS[kind]
    line = refused(_argv(cmd, flag, path), work, capsys)
    assert line.startswith(f"admsel {cmd}: error: {flag} {path}: ") and what in line, line


@pytest.mark.parametrize("cmd", COMMANDS)
def test_default_results_is_a_file(cmd, work, capsys):
    (work / "results").write_text("not a folder")
    line = refused(COMMANDS[cmd], work, capsys)
    assert "report path results/" in line and "results is not a folder" in line, line


@pytest.mark.parametrize("cmd,companion", [("sweep", "given.json.journal.jsonl"), ("sweep", "given.csv"),
                                           ("front", "given.csv"), ("front", "given.png")])
def test_companion_file_is_a_folder(cmd, companion, work, capsys):
    (work / companion).mkdir()
    line = refused(COMMANDS[cmd] + ["-o", "given.json"], work, capsys)
    assert f"{companion}: is a folder" in line, line


def test_missing_parent_is_created(work):
    """A parent that does not exist yet is no error (as results/): the check leaves nothing behind."""
    before = snapshot(work)
    assert admsel.check_output_path("new/deeper/out.json", "-o") == Path("new/deeper/out.json")
    assert not (work / "new").exists() and snapshot(work) == before


# ------------------------------------------------------------------------------------------------
# Sizes: bounded, one line, before any allocation

SIZES = {
    "verify_grid_2001": ["verify", PEG, "--A", "eye.json", "--mu", "0.1", "--grid", "2001,2001,2001"],
    "verify_grid_product": ["verify", PEG, "--A", "eye.json", "--mu", "0.1", "--grid", "100,100,11"],
    "verify_grid_mu": ["verify", PEG, "--A", "eye.json", "--mu", "0.1", "--grid", "2,2,1000"],
    "sweep_exact_grid": COMMANDS["sweep"] + ["--exact-grid", "1001,1001,2"],
    "front_exact_grid": COMMANDS["front"] + ["--exact-grid", "2001,2001,2001"],
    "bound_grid": ["bound", PEG, "--grid", "100000"],
    "bound_grid_102": ["bound", PEG, "--grid", "102"],
    "bound_no_jam_grid": ["bound", PEG, "--no-jam-grid", "100000"],
    "solve_no_jam_grid": ["solve", PEG, "--no-jam", "--no-jam-grid", "100000"],
    "solve_no_jam_grid_22": ["solve", PEG, "--no-jam", "--no-jam-grid", "22"],
    "simulate_trials": ["simulate", PEG, "--A", "eye.json", "--mu", "0.1", "--trials", "1000000000"],
    "simulate_trials_float": ["simulate", PEG, "--A", "eye.json", "--mu", "0.1", "--trials", "1e9"],
    "sweep_theta_points": ["sweep", PEG, "--theta-max", "1:2:10001"],
    "front_limits": ["front", PEG, "--max-condition", "1:10:1001"],
}


@pytest.mark.parametrize("name", SIZES)
def test_size_bounded(name, work, capsys):
    line = refused(SIZES[name] + ["-o", "out.json"], work, capsys)
    assert "expected" in line or "is not an integer" in line


def test_sweep_points_bounded_in_api(tmp_path):
    p = admsel.load(str(ROOT / "problems" / "peg-family.yaml"))
    with pytest.raises(admsel.UsageError, match="20000 points: expected at most 10000"):
        p.sweep(list(np.linspace(1, 5, 10000)), [0.1, 0.2], output=tmp_path / "s.json")
    assert not list(tmp_path.iterdir())


def test_a_file_alias_bomb(work, capsys):
    (work / "bomb.yaml").write_text("a: &a [1, 1, 1, 1, 1, 1, 1, 1, 1]\nb: &b [*a, *a, *a, *a, *a, *a, *a, *a]\n"
                                    "c: &c [*b, *b, *b, *b, *b, *b, *b, *b]\nA: [*c, *c, *c, *c, *c, *c, *c, *c]\n")
    line = refused(["verify", PEG, "--A", "bomb.yaml", "--mu", "0.1", "-o", "v.json"], work, capsys)
    assert "aliases are not allowed" in line


def test_a_file_too_large(work, capsys):
    (work / "big.yaml").write_text("# " + "x" * 1_100_000 + "\nA: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\n")
    line = refused(["verify", PEG, "--A", "big.yaml", "--mu", "0.1", "-o", "v.json"], work, capsys)
    assert "big.yaml: is 1100" in line and "at most 1000000" in line


# ------------------------------------------------------------------------------------------------
# Report fields: the range checks their flags and the spec get

def _report(work: Path, source: Path, edit) -> str:
    rep = json.loads(source.read_text())
    rep["spec_file"] = PEG
    edit(rep)
    path = work / "edited.json"
    path.write_text(json.dumps(rep))
    return path.name


TILTS = {"text": "seven", "huge": 1e6, "zero": 0, "negative": -5, "boolean": True, "ninety": 90}


@pytest.mark.parametrize("name", TILTS)
def test_report_tilt_max(name, work, capsys):
    rep = _report(work, INSERTION_REPORT, lambda r: r["insertion"].update(tilt_max_deg=TILTS[name]))
    line = refused(["verify", rep, "--grid", "3,3,2", "-o", "v.json"], work, capsys)
    assert line.startswith(f"admsel: {rep}: insertion.tilt_max_deg: is ") and "(0, 90)" in line, line


INITIAL = {
    "height_1e308": ("height", 1e308),
    "height_negative": ("height", -1.0),
    "height_text": ("height", "high"),
    "height_boolean": ("height", True),
    "tilt_89": ("theta_deg", [-89.0, 89.0]),
    "tilt_reversed": ("theta_deg", [5.0, -5.0]),
    "lateral_text": ("lateral", ["a", "b"]),
    "lateral_huge": ("lateral", [-1e300, 1e300]),
    "lateral_short": ("lateral", [0.0]),
}


@pytest.mark.parametrize("name", INITIAL)
def test_report_initial_set(name, work, capsys):
    key, value = INITIAL[name]
    rep = _report(work, INSERTION_REPORT, lambda r: r["initial_set"].update({key: value}))
    line = refused(["simulate", PEG, "--A", rep, "--mu", "0.1", "--trials", "2", "-o", "s.json"], work, capsys)
    assert line.startswith(f"admsel: {rep}: initial_set"), line


A_FILES = {
    "strings": '[["1", "0", "0"], ["0", "1", "0"], ["0", "0", "1"]]',
    "booleans": "[[true, false, false], [false, true, false], [false, false, true]]",
    "mixed": '[[1, 0, 0], [0, "1", 0], [0, 0, 1]]',
    "mapping_strings": '{"A": [["2", "0", "0"], ["0", "2", "0"], ["0", "0", "2"]]}',
    "nan": "[[NaN, 0, 0], [0, 1, 0], [0, 0, 1]]",
    "nested": "[[[1], [0], [0]], [[0], [1], [0]], [[0], [0], [1]]]",
    "negative": "[[-1, 0, 0], [0, -1, 0], [0, 0, -1]]",
    "asymmetric": "[[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]",
    "null": "null",
    "not_json": "[[1, 0, 0], [0, 1",
}


@pytest.mark.parametrize("name", A_FILES)
def test_a_file(name, work, capsys):
    (work / "bad.json").write_text(A_FILES[name])
    line = refused(["verify", PEG, "--A", "bad.json", "--mu", "0.1", "--grid", "3,3,2", "-o", "v.json"], work, capsys)
    assert line.startswith("admsel: bad.json: "), line


@pytest.mark.parametrize("value", [[["1", "0", "0"], ["0", "1", "0"], ["0", "0", "1"]],
                                   [[True, False, False], [False, True, False], [False, False, True]]],
                         ids=["strings", "booleans"])
def test_report_a(value, work, capsys):
    rep = _report(work, PEG_REPORT, lambda r: r.update(A=value))
    line = refused(["verify", rep, "--grid", "3,3,2", "-o", "v.json"], work, capsys)
    assert line.startswith(f"admsel: {rep}: A: is not numeric"), line


def _knots(knots):
    return lambda r: r["certified_set"]["tube"].update(knots=knots)


REPORT_FIELDS = {
    "funnel_unknown": ("insertion.funnel", lambda r: r["insertion"].update(funnel="bogus")),
    "funnel_number": ("insertion.funnel", lambda r: r["insertion"].update(funnel=5)),
    "knots_text": ("certified_set.tube.knots", _knots([{"depth": "a", "theta_deg": 1}])),
    "knots_nan": ("certified_set.tube.knots", _knots([{"depth": float("nan"), "theta_deg": 6}])),
    "knots_tilt_huge": ("certified_set.tube.knots", _knots([{"depth": 0, "theta_deg": 1e6}])),
    "knots_empty": ("certified_set.tube.knots", _knots([])),
    "knots_not_a_list": ("certified_set.tube.knots", _knots(7)),
    "guarantee_number": ("guarantee", lambda r: r.update(guarantee=5)),
    "guarantee_unknown": ("guarantee", lambda r: r.update(guarantee="eventual")),
    "insertion_not_a_mapping": ("insertion", lambda r: r.update(insertion=[1])),
    "model_unknown": ("model", lambda r: r.update(model="elastic")),
}


@pytest.mark.parametrize("name", REPORT_FIELDS)
def test_report_field(name, work, capsys):
    field, edit = REPORT_FIELDS[name]
    rep = _report(work, INSERTION_REPORT, edit)
    line = refused(["verify", rep, "--grid", "3,3,2", "-o", "v.json"], work, capsys)
    assert line.startswith(f"admsel: {rep}: {field}: "), line


@pytest.mark.parametrize("value", ["high", -0.5, True, None], ids=["text", "negative", "boolean", "null"])
def test_report_mu(value, work, capsys):
    rep = _report(work, PEG_REPORT, lambda r: r.update(mu_M=value))
    line = refused(["verify", rep, "--grid", "3,3,2", "-o", "v.json"], work, capsys)
    assert f"{rep}: mu_M: is " in line, line


# ------------------------------------------------------------------------------------------------
# Nonsense success: never passed

def _verify(a, grid=(5, 5, 3)) -> dict:
    return admsel.load(PEG).verify(a, 0.3, grid=grid).to_dict()


@pytest.mark.parametrize("scale", [1e308, 1e-300, 2.0 ** 1000, 2.0 ** -1000])
def test_verify_huge_or_tiny_a_is_the_same_law(scale):
    """The conditions are homogeneous in A: c A is checked as A (no overflow into NaN margins).

    A power of two scales exactly (the same bits); another scale rounds once, in the last bits.
    """
    base, scaled_ = _verify(np.eye(3)), _verify(scale * np.eye(3))
    assert scaled_["passed"] == base["passed"] and scaled_["samples"] == base["samples"]
    got, want = ([s["worst_margin"] for s in r["states"]] for r in (scaled_, base))
    assert all(math.isfinite(m) for m in got)
    assert got == (want if math.frexp(scale)[0] == 0.5 else pytest.approx(want, rel=1e-12, abs=1e-15))
    assert scaled_["A"][0][0] == scale  # the report keeps the A given


def test_nan_margin_is_a_violation():
    ok = np.array([True, True, False])
    modes = [("free", ok, np.array([[0.0, -1.0, 0.0], [np.nan, np.nan, np.nan], [0.0, 0.0, 0.0]]))]
    margin, judged, _, failures, bad = exact._judge(modes, lambda v: v[..., 1], "rigid",
                                                    lambda m: {"free"}, lambda m: {})
    assert judged.tolist() == [True, True, False]
    assert bad.tolist() == [False, True, False] and failures == {"not_reducing": 1}


def test_seated_is_inside_the_fixture():
    spec = admsel.load(PEG).spec
    body = np.array([spec.part_vertices[k] for k in spec.part_order])
    inside = body + np.array([0.0, 0.1])  # seated, 0.1 above the bottom
    beside = body + np.array([6.0, 0.1])  # at the same depth, beside the fixture
    below = body + np.array([0.0, -5.0])  # fallen through the bottom
    assert seated(spec, np.stack([inside, beside, below]), 0.3).tolist() == [True, False, False]
    pressed = body + np.array([0.0, -0.01])  # on the bottom, a little into it, with a cut-off of 0
    assert seated(spec, np.stack([pressed, pressed + np.array([6.0, 0.0])]), 0.0).tolist() == [True, False]


@pytest.fixture
def missing_spec(work):
    text = Path(PEG).read_text()
    assert "\ninitial:" not in text
    (work / "peg-miss.yaml").write_text(text + "\ninitial:\n  lateral: [5.0, 6.0]\n")
    return "peg-miss.yaml"


def test_simulate_fall_past_fixture_is_no_success(missing_spec, work, capsys):
    assert main(["simulate", missing_spec, "--A", "eye.json", "--mu", "0.1", "--trials", "3", "-o", "s.json",
                 "--quiet"]) == 1
    rep = json.loads((work / "s.json").read_text())
    assert rep["success_rate"] == 0.0 and rep["failures"] == {"missed": 3}


@pytest.mark.slow
def test_simulate_mujoco_fall_past_fixture_is_no_success(missing_spec, work):
    pytest.importorskip("mujoco")
    rep = admsel.load(missing_spec).simulate(np.eye(3), 0.1, 2, engine="mujoco", trials_detail=True).to_dict()
    assert rep["success_rate"] == 0.0 and "success" not in rep["outcomes"]


def test_simulate_seated_still_succeeds(work):
    rep = admsel.load(PEG).simulate(np.eye(3), 0.1, 3).to_dict()
    assert rep["success_rate"] == 1.0


@pytest.mark.parametrize("cut", ["1000000.0", "3.0"])
def test_absurd_cut_off_refused(cut, work, capsys):
    (work / "cut.yaml").write_text(Path(PEG).read_text().replace("  cut_off: 0.3\n", f"  cut_off: {cut}\n"))
    line = refused(["simulate", "cut.yaml", "--A", "eye.json", "--mu", "0.1", "-o", "s.json"], work, capsys)
    assert "enumeration.cut_off: is " in line and "fixture's depth 3" in line


# ------------------------------------------------------------------------------------------------
# Flags

FLAGS = {
    "solve_seed_negative": ["solve", PEG, "--seed", "-1"],
    "bound_seed_negative": ["bound", PEG, "--seed", "-1"],
    "sweep_seed_negative": COMMANDS["sweep"] + ["--seed", "-1"],
    "front_seed_negative": COMMANDS["front"] + ["--seed", "-1"],
    "simulate_seed_negative": COMMANDS["simulate"] + ["--seed", "-1"],
    "simulate_seed_text": COMMANDS["simulate"] + ["--seed", "one"],
    "solve_seed_huge": ["solve", PEG, "--seed", str(2 ** 64)],
    "solve_starts_zero": ["solve", PEG, "--starts", "0"],
    "simulate_trials_zero": COMMANDS["simulate"] + ["--trials", "0"],
    "simulate_mu_negative": ["simulate", PEG, "--A", "eye.json", "--mu", "-1"],
    "simulate_mu_nan": ["simulate", PEG, "--A", "eye.json", "--mu", "nan"],
    "verify_grid_text": ["verify", PEG, "--A", "eye.json", "--mu", "0.1", "--grid", "a,b,c"],
    "verify_grid_one": ["verify", PEG, "--A", "eye.json", "--mu", "0.1", "--grid", "1,1,1"],
    "solve_tilt_max_90": ["solve", PEG, "--guarantee", "insertion", "--tilt-max", "90"],
    "sweep_workers_zero": COMMANDS["sweep"] + ["--workers", "0"],
    "sweep_range_text": ["sweep", PEG, "--theta-max", "a:b:c"],
    "solve_ipopt_option": ["solve", PEG, "--ipopt-option", "=3"],
}


@pytest.mark.parametrize("name", FLAGS)
def test_flag(name, work, capsys):
    refused(FLAGS[name] + ["-o", "out.json"], work, capsys)


@pytest.mark.slow
def test_dask_unreachable(work):
    pytest.importorskip("distributed")
    res = subprocess.run([sys.executable, "-m", "admsel.cli", *COMMANDS["sweep"], "--dask", "tcp://127.0.0.1:9",
                          "-o", "sw.json"], capture_output=True, text=True, cwd=work, timeout=120)
    assert res.returncode == 2, res.stderr
    lines = [ln for ln in res.stderr.splitlines() if ln.startswith("admsel")]
    assert len(lines) == 1 and "--dask tcp://127.0.0.1:9: no Dask scheduler answered" in lines[0], res.stderr
    assert "Traceback" not in res.stderr and not (work / "sw.json").exists()


# ------------------------------------------------------------------------------------------------
# The sweep journal: a line that is JSON but not a record is refused, naming the file and the line

def _journal_key(theta: list[float]) -> dict:
    sha = admsel.load(PEG).spec.sha256
    return {"spec_sha256": sha, "thetas": theta, "deltas": [None], "starts": 1, "seed": 0, "chain_length": 8,
            "exact_grid": [21, 21, 6], "warm_start": "chain"}


GOOD_POINT = {"index": 0, "theta_M_deg": 3.0, "delta_M": None, "status": "optimal", "mu_M": 0.5,
              "A_normalized": [[0.4, 0, 0], [0, 0.4, 0], [0, 0, 0.2]], "active_bounds": [], "warm_start": False,
              "ipopt_runs": 1, "time_s": 0.1}
JOURNAL_LINES = {
    "list": [],
    "number": 1,
    "string": "x",
    "null": None,
    "no_key": {"point": GOOD_POINT},
    "point_not_a_mapping": {"point": 1, "x": None},
    "point_empty": {"point": {}, "x": None},
    "index_out_of_range": {"point": {**GOOD_POINT, "index": 99}, "x": None},
    "index_text": {"point": {**GOOD_POINT, "index": "0"}, "x": None},
    "a_not_a_matrix": {"point": {**GOOD_POINT, "A_normalized": "eye"}, "x": None},
    "x_text": {"point": GOOD_POINT, "x": "abc"},
    "status_missing": {"point": {k: v for k, v in GOOD_POINT.items() if k != "status"}, "x": None},
}


@pytest.mark.parametrize("name", JOURNAL_LINES)
def test_journal_line_not_a_record(name, work, capsys):
    rec = JOURNAL_LINES[name]
    if isinstance(rec, dict) and name != "no_key":
        rec = {"key": _journal_key([3.0, 4.0]), **rec}
    journal = work / "sw.json.journal.jsonl"
    journal.write_text('{"cut by a kill\n' + json.dumps(rec) + "\n")
    line = refused(COMMANDS["sweep"] + ["-o", "sw.json"], work, capsys)
    assert f"admsel: {journal.name}: line 2: " in line, line


# ------------------------------------------------------------------------------------------------
# Interrupts: exit 130 and nothing written; no process left behind

def _default_sigint() -> None:
    """In the child before exec: Ctrl-C as a terminal delivers it (a parent that ignores SIGINT passes that on, and
    Python then never raises KeyboardInterrupt: some test run before these in the same worker leaves it ignored)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _start(argv: list[str], cwd: Path) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-u", "-m", "admsel.cli", *argv], cwd=cwd, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True, preexec_fn=_default_sigint)


def _wait_for(pr: subprocess.Popen, pattern: str) -> None:
    for line in pr.stdout:
        if pattern in line:
            return
    raise AssertionError(f"{pattern!r} never printed: {pr.stderr.read()}")


def _interrupted(pr: subprocess.Popen) -> str:
    pr.send_signal(signal.SIGINT)
    _, err = pr.communicate(timeout=120)
    assert pr.returncode == 130, err
    ours = [ln for ln in err.splitlines() if not ln.startswith("CasADi - ")]  # CasADi's own warning of the stop
    assert ours == ["admsel: interrupted"], err
    return err


@pytest.mark.slow
def test_ctrl_c_during_ipopt(work):
    pr = _start(["solve", PEG, "--starts", "2", "--ipopt-option", "print_level=5", "-o", "r.json"], work)
    _wait_for(pr, "iter")
    _interrupted(pr)
    assert not (work / "r.json").exists() and not (work / "results").exists()


@pytest.mark.slow
def test_ctrl_c_during_one_worker_sweep(work):
    pr = _start(COMMANDS["sweep"] + ["--chain-length", "1", "-o", "sw.json"], work)
    _wait_for(pr, "[1/2]")
    _interrupted(pr)
    assert not (work / "sw.json").exists() and not (work / "sw.csv").exists()
    journal = (work / "sw.json.journal.jsonl").read_text().splitlines()
    assert len(journal) == 1  # the finished point, for the next run


@pytest.mark.slow
def test_one_worker_sweep_journals_each_point(work):
    """kill -9 after the first point: it is in the journal (not only once every chain has started)."""
    pr = _start(COMMANDS["sweep"] + ["--chain-length", "1", "-o", "sw.json"], work)
    _wait_for(pr, "[1/2]")
    pr.kill()
    pr.communicate(timeout=60)
    recs = [json.loads(ln) for ln in (work / "sw.json.journal.jsonl").read_text().splitlines()]
    assert [r["point"]["index"] for r in recs] == [0]


def _children(pid: int) -> list[int]:
    out = []
    for proc in Path("/proc").iterdir():
        if proc.name.isdigit():
            try:
                stat = (proc / "stat").read_text()
            except OSError:
                continue
            if int(stat.rsplit(")", 1)[1].split()[1]) == pid:
                out.append(int(proc.name))
    return out


def _alive(pid: int) -> bool:
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat.rsplit(")", 1)[1].split()[0] != "Z"


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads the process table from /proc")
def test_kill_9_of_a_sweep_ends_its_workers(work):
    pr = _start(["sweep", PEG, "--theta-max", "3:4:4", "--workers", "2", "--chain-length", "1", "--starts", "1", "-o",
                 "sw.json"], work)
    deadline = time.monotonic() + 120
    kids: list[int] = []
    while len(kids) < 3 and time.monotonic() < deadline:  # two workers and the resource tracker
        time.sleep(0.2)
        kids = _children(pr.pid)
    try:
        assert len(kids) >= 3, kids
        pr.kill()
        pr.wait(timeout=60)  # (not communicate: a worker left behind would hold the pipes open)
        deadline = time.monotonic() + 30
        while any(map(_alive, kids)) and time.monotonic() < deadline:
            time.sleep(0.2)
        left = [k for k in kids if _alive(k)]
        assert not left
    finally:  # never leave them behind, whatever failed
        for k in kids:
            if _alive(k):
                os.kill(k, signal.SIGKILL)
        pr.kill()
        pr.communicate(timeout=60)


# ------------------------------------------------------------------------------------------------
# The API: typed errors naming the argument

@pytest.fixture(scope="module")
def peg():
    return admsel.load(PEG)


API = {
    "simulate_negative_a": lambda p, t: p.simulate(-np.eye(3), 0.1, 2),
    "simulate_nan_a": lambda p, t: p.simulate(np.full((3, 3), np.nan), 0.1, 2),
    "simulate_string_a": lambda p, t: p.simulate(np.array([["1", "0", "0"], ["0", "1", "0"], ["0", "0", "1"]]),
                                                 0.1, 2),
    "simulate_bool_a": lambda p, t: p.simulate(np.eye(3, dtype=bool), 0.1, 2),
    "simulate_trials_zero": lambda p, t: p.simulate(np.eye(3), 0.1, 0),
    "simulate_trials_float": lambda p, t: p.simulate(np.eye(3), 0.1, 2.5),
    "simulate_poses_shape": lambda p, t: p.simulate(np.eye(3), 0.1, 2, poses=np.zeros((3, 2))),
    "simulate_poses_nan": lambda p, t: p.simulate(np.eye(3), 0.1, 2, poses=np.full((2, 3), np.nan)),
    "simulate_seed_negative": lambda p, t: p.simulate(np.eye(3), 0.1, 2, seed=-1),
    "simulate_record_negative": lambda p, t: p.simulate(np.eye(3), 0.1, 2, record=-1),
    "simulate_record_text": lambda p, t: p.simulate(np.eye(3), 0.1, 2, record="x"),
    "simulate_mu_spread_text": lambda p, t: p.simulate(np.eye(3), 0.1, 2, mu_spread="yes"),
    "simulate_initial_text": lambda p, t: p.simulate(np.eye(3), 0.1, 2, initial="x"),
    "simulate_initial_tilt": lambda p, t: p.simulate(np.eye(3), 0.1, 2, initial=admsel.InitialSet(
        (-math.radians(89), math.radians(89)), (-0.1, 0.1), 0.02)),
    "simulate_initial_height": lambda p, t: p.simulate(np.eye(3), 0.1, 2, initial=admsel.InitialSet(
        (0.0, 0.0), (-0.1, 0.1), 1e308)),
    "simulate_engine": lambda p, t: p.simulate(np.eye(3), 0.1, 2, engine="bullet"),
    "simulate_jam_policy": lambda p, t: p.simulate(np.eye(3), 0.1, 2, jam_policy="never"),
    "simulate_mu_negative": lambda p, t: p.simulate(np.eye(3), -1, 2),
    "verify_mu_negative": lambda p, t: p.verify(np.eye(3), -1),
    "verify_mu_text": lambda p, t: p.verify(np.eye(3), "0.1"),
    "verify_grid_zero": lambda p, t: p.verify(np.eye(3), 0.1, grid=(0, 0, 0)),
    "verify_grid_product": lambda p, t: p.verify(np.eye(3), 0.1, grid=(2001, 2001, 2001)),
    "verify_guarantee": lambda p, t: p.verify(np.eye(3), 0.1, guarantee="bogus"),
    "verify_model": lambda p, t: p.verify(np.eye(3), 0.1, model="elastic"),
    "verify_state": lambda p, t: p.verify(np.eye(3), 0.1, states=("nope",)),
    "verify_largest_mu_text": lambda p, t: p.verify(np.eye(3), 0.1, largest_mu="x"),
    "verify_function_grid": lambda p, t: admsel.verify(PEG, A=np.eye(3), mu=0.1, grid=(1, 1, 1)),
    "solve_starts_zero": lambda p, t: p.solve(starts=0),
    "solve_seed_negative": lambda p, t: p.solve(seed=-1),
    "solve_solver": lambda p, t: p.solve(solver="newton"),
    "solve_ipopt_options": lambda p, t: p.solve(ipopt_options=[1]),
    "solve_exact_grid": lambda p, t: p.solve(exact_grid={"n_theta": 0}),
    "solve_guarantee": lambda p, t: p.solve(guarantee="eventual"),
    "instant_no_jam_grid_zero": lambda p, t: admsel.Instant(no_jam=True, no_jam_grid=0),
    "instant_no_jam_grid_huge": lambda p, t: admsel.Instant(no_jam=True, no_jam_grid=100000),
    "from_flags_no_jam_grid": lambda p, t: admsel.from_flags("instant", no_jam=True, no_jam_grid=0),
    "insertion_tilt": lambda p, t: admsel.Insertion(100),
    "bound_grid_zero": lambda p, t: p.bound(0),
    "bound_grid_huge": lambda p, t: p.bound(10 ** 6),
    "bound_policy": lambda p, t: p.bound(3, policy="x"),
    "bound_no_jam_grid_zero": lambda p, t: p.bound(3, no_jam_grid=0),
    "bound_starts_zero": lambda p, t: p.bound(3, starts=0),
    "bound_seed_negative": lambda p, t: p.bound(3, seed=-1),
    "front_empty": lambda p, t: p.front([]),
    "front_limit_below_one": lambda p, t: p.front([0.5]),
    "front_order": lambda p, t: p.front([2.0], order="x"),
    "front_exact_grid": lambda p, t: p.front([2.0], exact_grid=(2001, 2001, 2001)),
    "sweep_no_axis": lambda p, t: p.sweep(output=t / "s.json"),
    "sweep_workers_zero": lambda p, t: p.sweep([3.0], output=t / "s.json", workers=0),
    "sweep_chain_zero": lambda p, t: p.sweep([3.0], output=t / "s.json", chain_length=0),
    "sweep_exact_grid": lambda p, t: p.sweep([3.0], output=t / "s.json", exact_grid=(0, 0, 0)),
    "sweep_starts_zero": lambda p, t: p.sweep([3.0], output=t / "s.json", starts=0),
    "sweep_theta_nan": lambda p, t: p.sweep([float("nan")], output=t / "s.json"),
    "sweep_theta_empty": lambda p, t: p.sweep([], output=t / "s.json"),
    "with_device": lambda p, t: p.with_device(max_condition=-1),
    "with_sub_boxes_zero": lambda p, t: p.with_sub_boxes(0, 0),
    "with_sub_boxes_text": lambda p, t: p.with_sub_boxes("2", 1),
    "force_scale_negative_a": lambda p, t: p.force_scale(-np.eye(3), 0.1),
    "force_scale_mu": lambda p, t: p.force_scale(np.eye(3), -1),
    "force_scale_model": lambda p, t: p.force_scale(np.eye(3), 0.1, model="elastic"),
    "start_poses_negative": lambda p, t: p.start_poses(-1),
    "start_poses_seed": lambda p, t: p.start_poses(2, seed=-1),
    "start_poses_initial": lambda p, t: p.start_poses(2, initial="x"),
    "condition_number_text": lambda p, t: admsel.condition_number("x"),
    "condition_number_shape": lambda p, t: admsel.condition_number(np.ones((2, 2))),
    "condition_number_length_scale": lambda p, t: admsel.condition_number(np.eye(3), length_scale=0),
    "with_options": lambda p, t: p.with_options(bogus=1),
    "mjcf_mu": lambda p, t: p.mjcf(np.eye(3), -1),
    "mjcf_a": lambda p, t: p.mjcf(-np.eye(3), 0.1),
    "scene_guarantee": lambda p, t: p.scene(guarantee="x"),
    "check_extra": lambda p, t: admsel.check_extra("tensorflow"),
    "check_output_folder": lambda p, t: admsel.check_output_path(t, "-o"),
    "check_output_empty": lambda p, t: admsel.check_output_path("", "-o"),
    "report_write_folder": lambda p, t: admsel.Result({"status": "optimal"}).write(t),
    "sweep_report_plot_folder": lambda p, t: admsel.Sweep({"points": []}).plot(t),
    "show_folder": lambda p, t: p.show(t),
    "sweep_output_folder": lambda p, t: p.sweep([3.0], output=t),
    "sweep_journal_folder": lambda p, t: p.sweep([3.0], output=_folder(t / "s.json.journal.jsonl").parent / "s.json"),
    "read_report_missing": lambda p, t: admsel.read_report(t / "missing.json"),
    "read_report_binary": lambda p, t: admsel.read_report(_write(t / "bin.json", b"\xff\xfe\x00")),
    "read_report_empty_mapping": lambda p, t: admsel.read_report(_write(t / "empty.json", b"{}")),
    "read_report_list": lambda p, t: admsel.read_report(_write(t / "list.json", b"[1, 2]")),
    "load_missing": lambda p, t: admsel.load(t / "missing.yaml"),
}
TYPED = (admsel.SpecError, admsel.UsageError, admsel.MissingExtra)


def _folder(path: Path) -> Path:
    path.mkdir()
    return path


def _write(path: Path, data: bytes) -> Path:
    path.write_bytes(data)
    return path


@pytest.mark.parametrize("name", API)
def test_api_typed_error(name, peg, tmp_path):
    (tmp_path / "keep").mkdir()  # check_output_folder's folder
    before = snapshot(tmp_path)
    with pytest.raises(TYPED) as err:
        API[name](peg, tmp_path / "keep" if name == "check_output_folder" else tmp_path)
    assert "\n" not in str(err.value) and str(err.value)
    # (only the cases' own inputs)
    assert set(snapshot(tmp_path)) - set(before) <= {"bin.json", "empty.json", "list.json", "s.json.journal.jsonl"}


def test_corpus_size():
    """At least ~150 cases, every category present."""
    n = {"output paths": len(OUTPUTS) * len(BAD_PATHS) + len(COMMANDS) + 4 + 1,
         "sizes": len(SIZES) + 3,
         "report fields": len(TILTS) + len(INITIAL) + len(A_FILES) + len(REPORT_FIELDS) + 2 + 4,
         "nonsense success": 4 + 1 + 1 + 1 + 1 + 1 + 2, "flags": len(FLAGS) + 1, "journal": len(JOURNAL_LINES),
         "interrupts": 4, "API": len(API)}
    assert all(n.values()) and sum(n.values()) >= 150, n
