"""``admsel front`` (issue 18 item 5): mu_M along a warm-started chain of condition limits."""

from __future__ import annotations

import json

import numpy as np
import pytest

import admsel
from admsel.cli import main, parse_log_range
from admsel.front import CSV_FIELDS, chain_order, condition_grid
from admsel.paper import is_paper_example
from problems import PEG, peg, synthetic

KEYS = {"max_condition", "mu_M", "condition_number", "force_scale", "status", "exact_check_passed"}


def test_condition_grid_is_log_spaced_and_the_chain_order_follows_the_flag():
    assert condition_grid(100, 100000, 4) == pytest.approx([100, 1000, 10000, 100000])
    assert condition_grid(7, 9, 1) == [7.0]
    assert parse_log_range("10:1000:3", "--max-condition") == pytest.approx([10, 100, 1000])
    assert chain_order([30.0, 3.0, 300.0], "tight-first") == [1, 0, 2]
    assert chain_order([30.0, 3.0, 300.0], "loose-first") == [2, 0, 1]
    for bad in ("0.5:10:3", "10:5:3", "1:10", "1:10:0", "a:b:c"):
        with pytest.raises(admsel.UsageError, match="--max-condition"):
            parse_log_range(bad, "--max-condition")


def test_a_three_point_chain_warm_starts_and_never_loses_friction(tmp_path):
    """Tight first: each later point starts from its neighbour (feasible for the looser limit)."""
    f = admsel.Problem(synthetic("e-v")).front([1.5, 15.0, 150.0], starts=2, exact_grid=(5, 5, 3))
    pts = f.points
    assert [p["max_condition"] for p in pts] == [1.5, 15.0, 150.0] and all(KEYS <= set(p) for p in pts)
    assert all(p["status"] == "optimal" and p["exact_check_passed"] for p in pts)
    assert all(p["condition_number"] <= p["max_condition"] for p in pts)
    assert [p["warm_start"] for p in pts] == [False, True, True] and pts[0]["warm"] is None
    assert all(p["warm"]["used"] and p["warm"]["status"] == "optimal" for p in pts[1:])
    mus = [p["mu_M"] for p in pts]
    assert all(b >= a - 1e-9 for a, b in zip(mus, mus[1:])) and mus[0] < mus[-1]
    assert f["schema"] == "admsel.front/1" and f["spec_sha256"] == "" and f["paper"] is None
    rows = f.csv().splitlines()
    assert rows[0] == ",".join(CSV_FIELDS) and len(rows) == 4 and rows[1].startswith("1.5,optimal,")
    out = f.write(tmp_path / "s.front.json")
    assert json.loads(out.read_text())["points"] == pts


def test_loose_first_blends_its_warm_starts_into_the_tighter_limit():
    """Loose first: the neighbour's A is too ill-conditioned for the next limit and is blended toward I/3."""
    a = admsel.Problem(synthetic("e-v")).front([1.5, 150.0], starts=2, exact_grid=(5, 5, 3), order="loose-first")
    pts = a.points
    assert a["order"] == "loose-first" and [p["status"] for p in pts] == ["optimal", "optimal"]
    assert pts[0]["condition_number"] <= 1.5 and pts[0]["mu_M"] <= pts[1]["mu_M"]


def test_front_refusals_are_one_line_errors(tmp_path, capsys):
    p = admsel.load(PEG)
    for limits in ([], [0.5], [True]):
        with pytest.raises(admsel.UsageError):
            p.front(limits)
    with pytest.raises(admsel.UsageError, match="order"):
        p.front([10.0], order="sideways")
    with pytest.raises(admsel.UsageError, match="printed"):
        p.front([10.0], guarantee="printed")
    assert main(["front", str(PEG), "--max-condition", "10:1:3", "-o", str(tmp_path / "f.json")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--max-condition '10:1:3'" in err and not (tmp_path / "f.json").exists()


def test_the_paper_example_is_recognised_by_its_geometry():
    assert is_paper_example(peg())
    assert not is_paper_example(synthetic("e-v"))


@pytest.mark.slow
def test_front_cli_writes_the_report_the_csv_and_the_picture(tmp_path):
    pytest.importorskip("matplotlib")
    out = tmp_path / "peg.front.json"
    code = main(["front", str(PEG), "--max-condition", "100:1000:2", "--starts", "2", "--exact-grid", "9,9,3",
                 "-o", str(out), "--quiet"])
    rep = json.loads(out.read_text())
    assert code == 0 and [p["status"] for p in rep["points"]] == ["optimal", "optimal"]
    assert rep["name"] == "peg" and rep["guarantee"] == "instant" and rep["max_condition"]["spacing"] == "log"
    assert rep["paper"]["condition_number"] == pytest.approx(144.3, abs=0.1)
    assert out.with_suffix(".csv").read_text().count("\n") == 3 and out.with_suffix(".png").stat().st_size > 1000
    assert np.all(np.diff([p["mu_M"] for p in rep["points"]]) >= -1e-9)
