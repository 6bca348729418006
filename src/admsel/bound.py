"""``admsel bound``: how conservative are the sufficient conditions?

Maximises mu over admittances subject to the *exact* conditions at sampled configurations
(:func:`admsel.conditions.sampled_rows`; exact in mu at each configuration), optionally with the
sampled no-jam certificate. Every A that the sufficient conditions admit satisfies these rows, so
the result is an estimate from above, for that grid, of what any admittance can guarantee; the gap
to ``admsel solve`` is the price of the sufficient conditions.

Policies: ``rigid`` (default) counts a jam as a failure (a no-jam certificate at the two-point
samples), ``sliding`` is the paper's model (eq. (7) only; where the rigid model would jam, the
sliding model still counts the sliding motion).
"""

from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from admsel.conditions import nojam_samples, sampled_rows
from admsel.files import header
from admsel.nlp import a_to_x, build_nlp
from admsel.rows import census
from admsel.solve import solve
from admsel.spec import Spec
from admsel.units import normalized, scaled
from admsel.version import versions

POLICIES = ("rigid", "sliding")


def run_bound(spec: Spec, *, grid: int = 11, policy: str = "rigid", no_jam_grid: int = 5,
              n_starts: int = 4, seed: int = 0, ipopt_options: dict | None = None) -> dict:
    """The bound report (plain types). Always maximises mu (``options.objective`` is ignored)."""
    t0 = time.perf_counter()
    spec = replace(spec, options=replace(spec.options, objective="mu"))
    blocks = sampled_rows(spec, grid)
    sliding = solve(build_nlp(spec, blocks), blocks, n_starts=n_starts, seed=seed,
                    ipopt_options=ipopt_options, eps=spec.options.epsilon_diag)
    sol = sliding
    nj = []
    if policy == "rigid":
        nj = nojam_samples(spec, no_jam_grid)
        nlp = build_nlp(spec, blocks, nj)
        extra = [a_to_x(scaled(sliding.a, spec.length_scale), 0.0, nlp.kappa)] if sliding.x is not None else []
        sol = solve(nlp, blocks, n_starts=n_starts, seed=seed, ipopt_options=ipopt_options,
                    eps=spec.options.epsilon_diag, extra_starts=extra)
    rep = {
        **header("admsel.bound/1", spec),
        "policy": policy,
        "grid": grid,
        "no_jam_grid": no_jam_grid if policy == "rigid" else None,
        "rows": census(blocks, [])["total"],
        "no_jam_samples": len(nj),
        "status": sol.status,
        "mu_bound": sol.mu,
        "mu_bound_sliding": sliding.mu,
        "A": sol.a.tolist() if sol.x is not None else None,
        "starts": [{"index": s.index, "kind": s.kind, "status": s.status, "mu_M": s.mu_M,
                    "verified": s.verified} for s in sol.starts],
        "note": ("an estimate from above of the largest mu that any admittance can guarantee on this "
                 "grid (exact conditions at sampled configurations), if the multistart finds the global "
                 "optimum; IPOPT is a local solver, so a start can miss it and report a lower value"),
        "versions": versions(),
        "timing": {"total_s": time.perf_counter() - t0},
    }
    if rep["A"] is not None:
        a = np.array(rep["A"])
        rep["A_normalized"] = normalized(a, spec.length_scale).tolist()
    return rep
