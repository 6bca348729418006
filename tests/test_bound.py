"""`admsel bound`: the exact conditions at sampled configurations bound what any A can guarantee."""

import json

import numpy as np

from admsel.cli import main
from admsel.conditions import build_rows, rows_numpy, sampled_rows
from problems import PEG, ROOT, peg, random_spd


def test_sampled_rows_are_implied_by_the_certificates():
    """Wherever every certificate row holds, every sampled exact row holds (for random A, mu)."""
    spec = peg()
    cert, _ = build_rows(spec)
    samp = sampled_rows(spec, 7)
    rng = np.random.default_rng(0)
    hits = 0
    for _ in range(200):
        a = random_spd(rng)
        mu = rng.uniform(0, 1.0)
        if rows_numpy(cert, a, mu).max() < 0:
            hits += 1
            assert rows_numpy(samp, a, mu).max() < 0
    rep = json.loads((ROOT / "results" / "peg.json").read_text())
    assert rows_numpy(samp, np.array(rep["A"]), rep["mu_M"]).max() < 0
    assert hits >= 1


def test_bound_is_above_the_certified_optimum(tmp_path):
    out = tmp_path / "b.json"
    assert main(["bound", str(PEG), "--policy", "sliding", "--grid", "5", "--starts", "2", "-o", str(out),
                 "--quiet"]) == 0
    rep = json.loads(out.read_text())
    solved = json.loads((ROOT / "results" / "peg.json").read_text())
    assert rep["policy"] == "sliding" and rep["grid"] == 5 and rep["A"] is not None
    assert rep["mu_bound"] >= solved["mu_M"] * (1 - 1e-6)
