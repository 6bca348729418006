"""Time the contact-state enumeration of the shipped problems that use it (prints seconds).

Usage: python benchmarks/enumerate.py [SPEC ...]   (default: every problems/*.yaml with an
enumeration: block). Each spec is enumerated REPEAT times; the best and median wall times are
printed with the number of states found.
"""

from __future__ import annotations

import statistics
import sys
from pathlib import Path

import admsel

ROOT = Path(__file__).resolve().parents[1]
REPEAT = 5


def main(argv: list[str]) -> None:
    paths = [Path(a) for a in argv] or sorted((ROOT / "problems").glob("*.yaml"))
    for path in paths:
        p = admsel.load(path, states=False)
        if p.spec.enumeration is None or p.document.get("generator"):
            continue
        times = []
        for _ in range(REPEAT):
            en = p.enumerate()
            times.append(en.time_s)
        print(f"{path.name:24s} {len(en.states):3d} states  best {min(times):.2f} s  median "
              f"{statistics.median(times):.2f} s  ({en.info['verify_samples']} verification samples, "
              f"{en.outside} outside)")


if __name__ == "__main__":
    main(sys.argv[1:])
