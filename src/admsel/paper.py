"""Section VI's published example, in one place: the constants, and the paper's A in admsel's rows.

Huang & Schimmels (2004), Section VI: the peg-in-hole with 296 constraints, ``mu_M = 0.8314`` and
the admittance :data:`PAPER_A` (its scale is arbitrary: every condition is invariant under
``A -> cA``, so it is compared normalised to trace 1).
"""

from __future__ import annotations

import numpy as np

from admsel.examples import peg_in_hole
from admsel.rows import RowBlock, labels, max_mu_satisfied, rows_numpy
from admsel.units import unscaled

PAPER_MU = 0.8314
"""The paper's certified friction coefficient mu_M for the Section VI peg-in-hole (dimensionless)."""
PAPER_A = [[24.2029, -1.6472, -2.6031], [-1.6472, 35.7328, 0.0004], [-2.6031, 0.0004, 0.5331]]
"""The paper's admittance A (eq. (1)) for the Section VI peg-in-hole, as printed (four decimals; rows and columns
``[vx, vy, omega]``). Its scale is arbitrary: compare it normalised to trace 1 (:func:`paper_a_normalized`)."""
PAPER_ROWS = 296
"""The paper's count of constraints for the Section VI peg-in-hole (what a report's ``paper.rows`` gives)."""


def paper_a_normalized() -> np.ndarray:
    """:data:`PAPER_A` scaled to trace 1."""
    a = np.array(PAPER_A)
    return a / np.trace(a)


def paper_comparison(blocks: list[RowBlock], length_scale: float = 1.0) -> dict:
    """The paper's A (normalised) in our rows at mu = 0.8314, and the largest mu it satisfies.

    The paper's peg is 2 wide, so its A is read as a scaled admittance (:mod:`admsel.units`): for a
    spec with ``length_scale`` L it is ``S A S``, the same admittance for the peg written in other units.
    """
    an = unscaled(paper_a_normalized(), length_scale)
    rows = rows_numpy(blocks, an, PAPER_MU)
    labs = labels(blocks)
    fail = np.flatnonzero(rows >= 0)
    mu_star = max_mu_satisfied(blocks, an)
    at = rows_numpy(blocks, an, mu_star + 1e-8 if np.isfinite(mu_star) else 0.0)
    return {
        "mu_M": PAPER_MU,
        "A": PAPER_A,
        "A_normalized": an.tolist(),
        "rows": PAPER_ROWS,
        "at_paper_mu": {"rows_failing": int(fail.size),
                        "failing": [labs[i] for i in fail[:20]],
                        "worst_row": float(rows.max()),
                        "worst_label": labs[int(np.argmax(rows))]},
        "largest_mu_satisfied": mu_star if np.isfinite(mu_star) else None,  # None: fails at mu = 0
        "limited_by": labs[int(np.argmax(at))],
    }


def is_paper_example(spec) -> bool:
    """Whether a spec is Section VI's peg-in-hole: its part, fixture and v0 those of :func:`admsel.peg_in_hole`.

    (Vertices compared by name to 1e-8, the precision of ``problems/peg.yaml``; boxes and options may differ.)
    """
    doc = peg_in_hole()

    def same(ours: dict, theirs: dict) -> bool:
        return ours.keys() == theirs.keys() and all(np.allclose(ours[k], theirs[k], atol=1e-8) for k in ours)

    return (same(spec.part_vertices, doc["part"]["vertices"]) and same(spec.fixture_vertices, doc["fixture"]["vertices"])
            and np.allclose(spec.v0, doc["v0"]))
