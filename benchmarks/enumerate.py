"""Time the contact-state enumeration of the shipped problems that use it (prints seconds).

Usage: python benchmarks/enumerate.py [SPEC ...]   (default: every problems/*.yaml with an
enumeration: block). Each spec is enumerated REPEAT times; the best and median wall times are
printed with the number of states found.
"""

from __future__ import annotations

import math
import statistics
import sys
import time
from pathlib import Path

from admsel.enumerate import enumerate_states
from admsel.spec import enumeration_problem, load_spec

ROOT = Path(__file__).resolve().parents[1]
REPEAT = 5


def main(argv: list[str]) -> None:
    paths = [Path(a) for a in argv] or sorted((ROOT / "problems").glob("*.yaml"))
    for path in paths:
        spec = load_spec(path)
        if spec.enumeration is None:
            continue
        pb = enumeration_problem(spec.part_vertices, spec.part_order, spec.fixture_vertices, spec.fixture_edges,
                                 spec.v0, math.degrees(spec.theta_max), spec.enumeration)
        times = []
        for _ in range(REPEAT):
            t0 = time.perf_counter()
            states, info = enumerate_states(pb)
            times.append(time.perf_counter() - t0)
        print(f"{path.name:24s} {len(states):3d} states  best {min(times):.2f} s  median "
              f"{statistics.median(times):.2f} s  ({info['verify_samples']} verification samples, "
              f"{info['outside']} outside)")


if __name__ == "__main__":
    main(sys.argv[1:])
