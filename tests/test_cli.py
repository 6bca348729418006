"""The CLI end to end, on every shipped problem and on bad input."""

import json
import subprocess
import sys

import pytest
import yaml

from admsel import __version__
from admsel.cli import main
from problems import PEG, PLANAR_PROBLEMS, ROOT

PROBLEMS = PLANAR_PROBLEMS  # the spatial ones: tests/test_spatial.py


def _run(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "admsel.cli", *map(str, args)], capture_output=True,
                          text=True, cwd=cwd)


SOLVED_ELSEWHERE = {"peg-tolerances-chamfer.yaml", "peg-tolerances-all.yaml"}
"""Problems whose CLI solve is left to `make results` or docs/results.md (a minute or more each here, for the CI's
15): the 16-corner box of walls and chamfers, and the 32-corner one of walls, chamfers and grip, take the CLI path of
peg-tolerances.yaml and peg-grip.yaml, which are solved here, and their rows are tested in tests/test_tolerances.py and
tests/test_grip.py."""


@pytest.mark.slow
@pytest.mark.parametrize("spec", [p for p in PROBLEMS if p.name not in SOLVED_ELSEWHERE], ids=lambda p: p.name)
def test_every_problem_solves(spec, tmp_path):
    out = tmp_path / "r.json"
    boxed = "tolerances" in yaml.safe_load(spec.read_text())  # a box: one start (the check runs at every corner)
    res = _run("solve", spec, "-o", out, "--starts", "1" if boxed else "3")
    if spec.name == "vslot-key.yaml":
        # an insertion problem (tests/test_vslot.py): the instant conditions are infeasible from 8 starts (and
        # with 4 x 4 sub-boxes): even at mu_M = 0 its prop2 and prop3 rows miss by the margin, while `admsel
        # bound` finds 0.472 on the exact conditions (docs/limitations.md)
        assert res.returncode == 1 and json.loads(out.read_text())["status"] == "infeasible"
        return
    assert res.returncode == 0, res.stderr
    rep = json.loads(out.read_text())
    assert rep["status"] == "optimal" and rep["model"] == "sliding"
    assert rep["exact_check"]["passed"]
    assert "mu_M" in res.stdout and str(out) in res.stdout
    for key in ("mu_M", "A", "A_normalized", "eigenvalues", "constraints", "paper", "starts", "solver",
                "spec_sha256", "versions", "timing"):
        assert key in rep
    assert {"total", "by_family", "min_slack", "binding"} <= set(rep["constraints"])
    assert len(rep["starts"]) == (1 if boxed else 3)


def test_version(capsys):
    with pytest.raises(SystemExit) as e:
        main(["--version"])
    assert e.value.code == 0 and __version__ in capsys.readouterr().out


def test_bad_spec_is_one_line_exit_2_and_writes_nothing(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("schema_version: 1\nname: x\n")
    out = tmp_path / "out.json"
    res = _run("solve", bad, "-o", out)
    assert res.returncode == 2
    assert res.stderr.count("\n") == 1 and "Traceback" not in res.stderr
    assert str(bad) in res.stderr and "is missing" in res.stderr
    assert not out.exists()


def test_missing_file_and_bad_flags(tmp_path):
    res = _run("solve", tmp_path / "nope.yaml")
    assert res.returncode == 2 and "cannot be read" in res.stderr
    res = _run("solve", ROOT / "problems" / "peg.yaml", "--starts", "0")
    assert res.returncode == 2 and res.stderr.count("\n") == 1
    res = _run("solve", ROOT / "problems" / "peg.yaml", "--set", "no_such_option=1", "-o", tmp_path / "x.json")
    assert res.returncode == 2 and "unknown option" in res.stderr
    assert not (tmp_path / "x.json").exists()


def test_not_optimal_exits_1_and_writes_the_report(tmp_path):
    out = tmp_path / "r.json"
    res = _run("solve", ROOT / "problems" / "peg.yaml", "-o", out, "--starts", "1",
               "--ipopt-option", "max_iter=2", "--quiet")
    assert res.returncode == 1 and res.stdout == ""
    assert json.loads(out.read_text())["status"] in ("limit", "inaccurate", "error")


@pytest.mark.slow
def test_solve_with_the_sqp_backend_reaches_the_reference_optimum(tmp_path):
    """--solver sqp (CasADi sqpmethod + qpOASES, BFGS) finds the committed optimum, and its answer
    is re-checked exactly like IPOPT's (numpy rows and the sampled eq. (7))."""
    ref = json.loads((ROOT / "results" / "peg.json").read_text())
    out = tmp_path / "sqp.json"
    assert main(["solve", str(PEG), "--solver", "sqp", "-o", str(out), "--quiet"]) == 0
    rep = json.loads(out.read_text())
    assert rep["solver"]["name"] == "sqp" and rep["status"] == "optimal"
    assert abs(rep["mu_M"] / ref["mu_M"] - 1) < 1e-6
    assert rep["exact_check"]["passed"]
    with pytest.raises(SystemExit) as exc:  # argparse: one line and exit 2
        main(["solve", str(PEG), "--solver", "knitro", "-o", str(out)])
    assert exc.value.code == 2


def test_the_solve_summary_ends_with_which_a_to_use():
    """From the report's own figures: the insertion optimum under the condition limit is the one to use;
    an instant optimum points to --guarantee insertion, an unlimited insertion optimum to the limit."""
    from admsel.summaries import solve_summary

    def last_use(name):
        text = solve_summary(json.loads((ROOT / "results" / f"{name}.json").read_text()), "")
        return [line for line in text.splitlines() if line.startswith("use ")]

    assert "solve with --guarantee insertion" in last_use("peg")[0]
    assert "this A for an insertion" in last_use("peg-insertion")[0]
    assert "with care" in last_use("peg-insertion-unlimited")[0]
    assert last_use("hexagon-insertion") == []  # not optimal: no advice


def test_default_report_names_do_not_overwrite_each_other(tmp_path):
    """Three solves of one spec with no -o leave three reports; a report's verify is named after it."""
    for flags, name in (((), "peg.json"), (("--no-jam",), "peg-nojam.json"),
                        (("--conditions", "printed", "--printed-repair", "sub-boxes"), "peg-printed.json")):
        res = _run("solve", ROOT / "problems" / "peg.yaml", "--starts", "1", "--quiet", *flags, cwd=tmp_path)
        assert res.returncode == 0, res.stderr
        assert (tmp_path / "results" / name).exists(), name
    assert len(list((tmp_path / "results").glob("*.json"))) == 3
    res = _run("verify", tmp_path / "results" / "peg-nojam.json", "--grid", "9,9,3", "--quiet", cwd=tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr
    assert (tmp_path / "results" / "peg-nojam.verify.json").exists()


def test_a_diagnosis_without_a_standout_family_says_what_it_found():
    """The V slot's instant solve: every family's slack is below the threshold, so the summary lists the
    largest slacks instead of an empty 'conflicting:' (measured on problems/vslot-key.yaml)."""
    from admsel.summaries import solve_summary

    rep = json.loads((ROOT / "results" / "peg.json").read_text())
    rep.update(status="infeasible", diagnosis={"families": [], "slack_needed": {}, "total_slack": 5.02e-06,
                                               "slacks": {"prop2|K4_on_left_wall": 1.6e-06, "cond8|K4": -9e-11,
                                                          "prop3|K3K4_on_LC+K1_on_right_wall": 1.0e-06}})
    line = next(x for x in solve_summary(rep, "").splitlines() if x.startswith("diagnosis"))
    assert "conflicting: " not in line and "total slack of 5e-06" in line
    assert "prop2|K4_on_left_wall 1.6e-06" in line and "cond8" not in line


def test_the_papers_figures_are_printed_for_the_papers_peg_only(tmp_path):
    """`solve problems/hexagon.yaml` prints no paper's-A line and no paper's mu_M or row count; the peg does.
    The report keeps its `paper` key either way, with `example` saying whether the spec is Section VI's peg."""
    for spec, example in (("hexagon", False), ("peg", True)):
        out = tmp_path / f"{spec}.json"
        res = _run("solve", ROOT / "problems" / f"{spec}.yaml", "--starts", "1", "-o", out)
        assert res.returncode == 0, res.stderr
        assert ("paper's A" in res.stdout) is example
        assert ("paper: 0.8314" in res.stdout) is example and ("paper: 296" in res.stdout) is example
        assert json.loads(out.read_text())["paper"]["example"] is example
