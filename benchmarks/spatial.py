"""Benchmark of the 3-D solve's parts: the contact search, the scenario program, the sampled re-check.

    .venv/bin/python benchmarks/spatial.py [SPEC] [--walks 20,60,150] [--check-walks 100] [--repeat N]

For SPEC (default problems/peg3d.yaml), from the lifted planar whole-insertion optimum
(results/peg-insertion.json, the first start of ``admsel solve SPEC --lift``), each N times (default
3), prints the median wall time of: the design sample's contact search (``configurations``: the
drops and walks), one scenario program on it per design size (rows, mu_M, IPOPT status; the
sliding rows and the rigid one with the no-stick rows), and the sampled re-check of that program's
answer on an independent sample (per configuration and per sample). The whole ``admsel solve``
(two starts, the cutting-plane rounds) is timed by ``farm-bench`` or ``time``: its report's
``timing`` splits design and check. Asserts nothing.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

import admsel
from admsel.spatial import check as K
from admsel.spatial import design as D

ROOT = Path(__file__).resolve().parents[1]


def timed(fn, repeat: int):
    """The median wall time of ``fn()`` over ``repeat`` calls, and its last value."""
    walls, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        walls.append(time.perf_counter() - t0)
    return statistics.median(walls), out


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("spec", nargs="?", default=str(ROOT / "problems" / "peg3d.yaml"))
    ap.add_argument("--walks", default="20,60,150", help="design sample sizes (walks), comma-separated")
    ap.add_argument("--check-walks", type=int, default=100)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    spec = admsel.load_spatial(args.spec)
    lift, _ = admsel.spatial_matrix(ROOT / "results" / "peg-insertion.json")
    kappa = 1.0 / (1000.0 - 1.0)
    dm = D.scale_matrix(spec.length_scale)
    x0 = D.a_to_x(dm @ lift @ dm / spec.length_scale**2, 0.0, kappa)
    print(f"{'design walks':>12} {'confs':>6} {'search':>8} {'model':>8} {'rows':>6} {'program':>8} {'mu_M':>9} "
          f"{'re-check':>9} {'samples':>8} {'per sample':>10} {'passed':>6}")
    for walks in (int(w) for w in args.walks.split(",")):
        t_search, confs = timed(lambda: K.configurations(spec, walks, 0), args.repeat)
        for model in ("sliding", "rigid"):
            t_prog, (x, status, rows) = timed(lambda: D.design(spec, confs, x0, kappa, model == "rigid"),
                                              args.repeat)
            a = np.linalg.inv(dm) @ D.x_to_a(x, kappa) @ np.linalg.inv(dm) * spec.length_scale**2
            a = 0.5 * (a + a.T)
            t_check, chk = timed(lambda: K.check_spatial(spec, a, float(x[D.N_L]), walks=args.check_walks, seed=1,
                                                       model=model), args.repeat)
            print(f"{walks:>12} {len(confs):>6} {t_search:>7.2f}s {model:>8} {rows:>6} {t_prog:>7.2f}s "
                  f"{x[D.N_L]:>9.6f} {t_check:>8.2f}s {chk['samples']:>8} {1e3 * t_check / chk['samples']:>8.2f}ms "
                  f"{str(chk['passed']):>6}  ({status})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
