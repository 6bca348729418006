"""The printed pipeline end to end (``--conditions printed``): the peg's census against 296, its
optimum and what verify says of it, the CLI's refusals, the sweep."""

import json
import subprocess
import sys

import pytest

from admsel.guarantee import printed_repair
from admsel.printed import census, printed_rows
from admsel.spec import load_spec
from problems import PEG, ROOT

RESULTS = ROOT / "results"


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "admsel.cli", *map(str, args)], capture_output=True, text=True)


def test_peg_census_literal_and_repaired():
    """The peg, row for row: the literal pipeline builds 328 printed inequalities, 64 of which
    ((29) on the side edges, delta_M = 1.266 >= 1) can never hold; the one-point rows the paper
    counts ((29) and (36)-(41)) are 2 x 32 + 4 x 48 = 256 exactly; the sub-box repair gives 412."""
    spec = load_spec(PEG)
    rows, _ = printed_rows(spec)
    c = census(rows)
    assert c["total"] == 328
    assert c["by_equation"] == {"(17)": 16, "(19)": 8, "(29)": 64, "(36)": 32, "(37)": 32, "(38)": 32, "(39)": 32,
                                "(40)": 32, "(41)": 32, "(53)": 8, "(57)": 4, "(8)": 36}
    assert len(c["never_hold"]) == 64 and all("(29)" in x for x in c["never_hold"])
    assert {x.split("|")[1] for x in c["never_hold"]} == {"left_side", "right_side"}
    one_point = sum(v for k, v in c["by_equation"].items() if k in ("(29)", "(36)", "(37)", "(38)", "(39)", "(40)",
                                                                      "(41)"))
    assert one_point == 2 * 32 + 4 * 48
    assert c["by_state"]["two_point_ccw_tilt"] == {"total": 22, "by_equation": {"(19)": 4, "(53)": 4, "(57)": 2,
                                                                                "(8)": 12}}
    rep, notes = printed_repair(spec)
    assert len(notes) == 2
    rows_r, _ = printed_rows(rep)
    assert census(rows_r)["total"] == 412 and not census(rows_r)["never_hold"]
    rows_11, _ = printed_rows(spec, f2p="eq11")  # bilinear F2p: every edge of the friction box is linear
    assert census(rows_11)["by_equation"].get("(57)") is None and census(rows_11)["total"] == 324


@pytest.mark.slow
def test_literal_printed_pipeline_is_infeasible_and_says_why(tmp_path):
    out = tmp_path / "p.json"
    r = _cli("solve", PEG, "--conditions", "printed", "-o", out)
    assert r.returncode == 1, r.stderr
    rep = json.loads(out.read_text())
    assert rep["conditions"] == "printed" and rep["status"] == "infeasible" and rep["mu_M"] is None
    assert len(rep["diagnosis"]["never_hold"]) == 64 and "sub-boxes" in rep["diagnosis"]["repair"]
    assert "never hold" in r.stdout and "--printed-repair sub-boxes" in r.stdout
    # the paper's A in these rows (the never-hold rows aside): limited by (57) of the printed (13)
    p = rep["paper"]
    assert p["largest_mu_satisfied"] == pytest.approx(0.2239, abs=1e-4)
    assert "(57) L4" in p["limited_by"]
    assert p["at_paper_mu"]["rows_failing"] == 66 and p["at_paper_mu"]["never_hold_failing"] == 64
    committed = json.loads((RESULTS / "peg-printed.json").read_text())
    assert committed["printed"]["census"] == rep["printed"]["census"]


@pytest.fixture(scope="module")
def repaired(tmp_path_factory):
    out = tmp_path_factory.mktemp("printed") / "sub.json"
    r = _cli("solve", PEG, "--conditions", "printed", "--printed-repair", "sub-boxes", "-o", out, "--quiet")
    rep = json.loads(out.read_text())
    assert r.returncode == (0 if rep["status"] == "optimal" else 1), r.stderr
    return out, rep


@pytest.mark.slow
def test_repaired_printed_optimum_is_pinned_and_checked(repaired):
    """The sub-box reading with the printed (13): mu_M = 0.878035 (from the paper's A as a start;
    other starts settle at 0.516, 0.610), A with a rigid y axis; eq. (7) holds under both models."""
    _, rep = repaired
    ref = json.loads((RESULTS / "peg-printed-sub.json").read_text())
    assert ref["status"] == "optimal"
    # IPOPT's own flag at this optimum (an eigenvalue at its bound, condition 4.5e5) depends on the CPU: on some
    # it stops at its acceptable tolerance (status inaccurate, exit 1) at the same point; the answer may not
    best = max(rep["starts"], key=lambda s: s["mu_M"] or -1.0)
    assert rep["status"] == "optimal" or (rep["status"] == best["status"] == "inaccurate" and best["verified"]
                                          and best["ipopt_status"] == "Solved_To_Acceptable_Level"), best
    assert rep["mu_M"] == pytest.approx(0.878035, abs=2e-6) == ref["mu_M"]
    for r1, r2 in zip(rep["A_normalized"], ref["A_normalized"]):
        assert r1 == pytest.approx(r2, abs=1e-5)
    assert rep["printed"]["census"]["total"] == 412
    assert rep["exact_check"]["passed"] and rep["exact_check_rigid"]["passed"]
    assert {s["kind"] for s in rep["starts"]} == {"default", "paper", "random"}
    assert all(s["branch_rounds"] >= 1 for s in rep["starts"])
    assert rep["paper"]["largest_mu_satisfied"] is None  # the paper's A fails a sub-box (29) row even at mu = 0
    assert rep["paper_in_sound_rows"]["largest_mu_satisfied"] == pytest.approx(0.8457, abs=1e-4)


@pytest.mark.slow
def test_corrected_f2p_optimum_jams_and_verify_shows_it(tmp_path):
    """With eq. (11) the printed rows admit mu_M = 1.9125, error-reducing while the part slides
    but far beyond where the two-point states wedge: verify (rigid) finds the jams."""
    out = tmp_path / "e11.json"
    r = _cli("solve", PEG, "--conditions", "printed", "--printed-repair", "sub-boxes", "--printed-f2p", "eq11",
             "-o", out, "--quiet")
    assert r.returncode == 0, r.stderr
    rep = json.loads(out.read_text())
    assert rep["mu_M"] == pytest.approx(1.912531, abs=2e-6)
    assert rep["exact_check"]["passed"] and not rep["exact_check_rigid"]["passed"]
    v = _cli("verify", out, "--model", "rigid", "-o", tmp_path / "v.json")
    assert v.returncode == 1 and "jam" in v.stdout
    ver = json.loads((tmp_path / "v.json").read_text())
    bad = {s["state"] for s in ver["states"] if s["violations"]}
    assert bad == {"two_point_ccw_tilt", "two_point_cw_tilt"}
    v = _cli("verify", out, "--model", "sliding", "-o", tmp_path / "vs.json")
    assert v.returncode == 0, v.stdout


@pytest.mark.parametrize("args, msg", [
    (("solve", PEG, "--printed-f2p", "eq11"), "--printed-f2p: only with --conditions printed"),
    (("solve", PEG, "--printed-repair", "sub-boxes"), "--printed-repair: only with --conditions printed"),
    (("sweep", PEG, "--printed-29", "global"), "--printed-29: only with --conditions printed"),
    (("solve", PEG, "--conditions", "printed", "--no-jam"), "--no-jam: not with --conditions printed"),
    (("solve", PEG, "--conditions", "printed", "--guarantee", "insertion"), "--guarantee insertion: not with"),
    (("solve", PEG, "--conditions", "printed", "--solver", "sqp"), "--solver sqp: not with"),
    (("bound", PEG, "--conditions", "printed"), "bound maximises mu over the exact conditions"),
])
def test_printed_misuse_is_one_line_and_exit_2(args, msg, tmp_path):
    r = _cli(*args, "-o", tmp_path / "x.json")
    assert r.returncode == 2 and msg in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "x.json").exists()


def test_printed_pipeline_refuses_states_it_does_not_build(tmp_path):
    """Propositions 4 and 5 are not built as printed: a spec error naming the state."""
    from problems import synthetic

    spec = synthetic("e-v,e-v")
    with pytest.raises(Exception) as err:
        printed_rows(spec)
    assert "Proposition 4" in str(err.value)


@pytest.mark.slow
def test_sweep_with_printed_conditions(tmp_path):
    out = tmp_path / "s.json"
    r = _cli("sweep", PEG, "--theta-max", "4.5:5:2", "--conditions", "printed", "--printed-repair", "sub-boxes",
             "--starts", "2", "-o", out, "--quiet")
    assert r.returncode in (0, 1), r.stderr
    rep = json.loads(out.read_text())
    assert rep["conditions"] == "printed" and rep["printed"]["repair"] == "sub-boxes"
    assert len(rep["points"]) == 2 and all("exact_check_passed" in p for p in rep["points"])
    assert all(p["mu_M"] is not None and p["mu_M"] > 0 for p in rep["points"])


@pytest.mark.slow
def test_the_printed_13_admits_an_admittance_that_jams_and_verify_shows_it(tmp_path):
    """The sense-of-rotation slip of the printed (13), shown by verify: an A (found by an IPOPT
    adversary) satisfies every printed (13) row of the peg's two-point states at mu = 1, the same
    rows with the F2p of eq. (11) reject it ((19) at the centre, both frictions at mu_M: the correct
    F2p has the wrong sense there), and the rigid check finds the counter-clockwise state jamming
    from mu = 0.8, below where any A must wedge. The sliding check passes and cannot see it: those
    samples have no consistent sliding motion ("not judged")."""
    import numpy as np

    from admsel.conditions import monomials, sym_vec
    from admsel.printed import printed_values

    a_file = RESULTS / "printed-13-counterexample.A.json"
    a = np.array(json.loads(a_file.read_text()))
    z = np.array(monomials(sym_vec(a), 1.0))
    spec = load_spec(PEG)
    for f2p, holds in (("eq13", True), ("eq11", False)):
        rows = [r for r in printed_rows(spec, f2p=f2p)[0] if r.state.startswith("two_point")]
        worst = printed_values(rows, z).max()
        assert (worst < -1e-6) if holds else (worst > 1e-3), (f2p, worst)
    out = tmp_path / "v.json"
    r = _cli("verify", PEG, "--A", a_file, "--mu", "1.0", "-o", out)
    assert r.returncode == 1
    states = {s["state"]: s for s in json.loads(out.read_text())["states"]}
    ccw = states["two_point_ccw_tilt"]
    assert ccw["violations"] > 80_000 and set(ccw["failures"]) == {"jam"}
    r = _cli("verify", PEG, "--A", a_file, "--mu", "1.0", "--model", "sliding", "-o", tmp_path / "s.json")
    s = {x["state"]: x for x in json.loads((tmp_path / "s.json").read_text())["states"]}
    ccw_s = s["two_point_ccw_tilt"]
    assert ccw_s["violations"] == 0 and ccw_s["no_sliding_solution"] == ccw["violations"]
    committed = json.loads((RESULTS / "printed-13-counterexample.verify.json").read_text())
    assert {x["state"]: x["violations"] for x in committed["states"]} == {k: v["violations"] for k, v in states.items()}
