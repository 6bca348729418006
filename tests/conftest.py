import os
import sys
from pathlib import Path

import pytest

# One BLAS thread per process: the suite runs on two xdist workers (make test), and OpenBLAS's own
# threads would spin on the other worker's core (measured: the same test, 53 s of CPU against 30 s).
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

sys.path.insert(0, str(Path(__file__).resolve().parent))

SLOW_FIXTURES = {
    ("test_docs.py", "site"),  # mkdocs build --strict, executing the tutorial: minutes
    ("test_printed_pipeline.py", "repaired"),  # the repaired printed pipeline solved
    ("test_regression.py", "fresh"),  # the peg solved from scratch
    ("test_enumerate.py", "enumerated"),  # the peg's states enumerated
    ("test_enumerate.py", "auto"),
    ("test_insertion.py", "cert"),  # the peg's certified set
    ("test_insertion.py", "solved"),
    ("test_vslot.py", "cert"),  # the V-slot's certified set
}
"""Module-scoped fixtures that take seconds: every test using one is ``slow`` too, so that the quick
tier (``pytest -m "not slow"``) never pays for a fixture through the one test of it that it keeps."""


FIRST = ("test_docs.py",)
"""Files that run first: the site build takes minutes on one worker, so under ``make test`` (whose
``--no-loadscope-reorder`` keeps this order) it starts at once, beside the rest of the suite on the
other worker, instead of where xdist's order by test count would put it (15th of 28 files,
behind most of the slow ones, so that its minutes came at the end of the run)."""


def pytest_collection_modifyitems(config, items):
    for item in items:
        if any((item.path.name, name) in SLOW_FIXTURES for name in getattr(item, "fixturenames", ())):
            item.add_marker(pytest.mark.slow)
    items.sort(key=lambda item: item.path.name not in FIRST)  # stable: the order within each file is kept
