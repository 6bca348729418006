"""`admsel solve --no-jam`: the rigid-model guarantee (sampled no-jam certificate)."""

import json

import numpy as np
import pytest

from admsel.cli import main
from admsel.conditions import nojam_samples
from admsel.exact import _jam
from problems import PEG, peg, random_spd


def test_certificate_excludes_a_jam_exactly():
    """A Farkas certificate (A z).g_k >= 0, v0.z >= 1 and a jam cannot coexist (random cases)."""
    rng = np.random.default_rng(0)
    spec = peg()
    samples = nojam_samples(spec, 3)
    v0 = np.array(spec.v0)
    tested = 0
    for _ in range(200):
        a = random_spd(rng)
        _, g = samples[rng.integers(len(samples))]
        mu = rng.uniform(0, 2)
        gen = g[..., 0] + mu * g[..., 1]
        # try the facet normals of the cone as certificates q = A z
        for i in range(4):
            for j in range(i + 1, 4):
                for sgn in (1.0, -1.0):
                    q = sgn * np.cross(gen[i], gen[j])
                    z = np.linalg.solve(a, q)
                    if np.all(gen @ q >= 0) and v0 @ z > 0:
                        jam = _jam(a, v0, g[None, 0, :, 0], g[None, 0, :, 1], g[None, 2, :, 0],
                                   g[None, 2, :, 1], np.array([mu]), np.array([mu]))[0]
                        assert not jam
                        tested += 1
    assert tested > 50


@pytest.mark.slow
def test_solve_no_jam_passes_the_rigid_verification(tmp_path, capsys):
    out = tmp_path / "nj.json"
    assert main(["solve", str(PEG), "--no-jam", "--starts", "4", "-o", str(out)]) == 0
    rep = json.loads(out.read_text())
    assert rep["model"] == "rigid" and rep["no_jam"] == "sampled" and rep["status"] == "optimal"
    assert rep["exact_check"]["model"] == "rigid" and rep["exact_check"]["passed"]
    assert 1.0 < rep["mu_M"] < 1.2  # below the sliding optimum: jams cost friction
    sliding = json.loads((PEG.parents[1] / "results" / "peg.json").read_text())
    assert rep["mu_M"] < sliding["mu_M"]
    vout = tmp_path / "v.json"
    assert main(["verify", str(out), "--model", "rigid", "--grid", "33,33,9", "-o", str(vout), "--quiet"]) == 0


def test_no_jam_without_two_point_states_is_a_plain_solve():
    """A spec without two-point states has nothing that can jam: no rows, no crash (issue 6's hexagon)."""
    from admsel.guarantee import Instant, Settings
    from admsel.pipeline import run_solve
    from problems import synthetic

    rep = run_solve(synthetic("v-e"), Instant(no_jam=True, no_jam_grid=3), Settings(starts=1))
    assert rep["model"] == "rigid" and rep["constraints"]["no_jam_samples"] == 0
    assert rep["constraints"]["no_jam_min_slack"] is None and rep["constraints"]["no_jam_binding"] == []
