"""Exact error-reduction check by dense sampling (the sliding model of eq. (7)).

For a given A and mu_M, each state's parameter box and the friction interval are sampled on a
grid; at each sample the constrained motion (7) is computed for every choice of friction signs,
Section II-A's rule decides which choices are consistent (every ``phi_i > 0`` and friction
opposing sliding, ``v^T wt_i < 0``), and each consistent sliding motion must reduce the error:
``d_i^T v < 0`` for every feature point (one-point states, eq. (2)) or ``omega`` of the
error-reducing sense (two-point states, Section II-C). Samples where no sliding motion is
consistent (the contact sticks or jams, or separates) are counted, not judged: they are outside
the sliding model (the rigid model counts them; see the verification issue).

This is independent of the sufficient conditions: it is the ground truth they must imply.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from itertools import product

import numpy as np

from admsel.geometry import error_line_vectors, wrenches
from admsel.mechanics import constrained_motion
from admsel.spec import Spec, StateSpec

_TOL = 1e-12


@dataclass
class StateCheck:
    """Outcome of sampling one state."""

    state: str
    samples: int
    violations: int
    worst_margin: float  # max over consistent sliding solutions of the normalised margin (< 0 is good)
    worst_at: dict = field(default_factory=dict)
    no_sliding_solution: int = 0  # stick/jam/separation: outside the sliding model
    ambiguous: int = 0  # more than one consistent choice of friction signs
    other_sign: int = 0  # only a choice other than the spec's sliding direction is consistent

    def as_dict(self) -> dict:
        return {"state": self.state, "samples": self.samples, "violations": self.violations,
                "worst_margin": self.worst_margin, "worst_at": self.worst_at,
                "no_sliding_solution": self.no_sliding_solution, "ambiguous": self.ambiguous,
                "other_sign": self.other_sign}


def _grid(lo: float, hi: float, n: int) -> np.ndarray:
    return np.linspace(lo, hi, n)


def check_one_point(spec: Spec, state: StateSpec, a: np.ndarray, mu_m: float,
                    n_theta: int = 41, n_delta: int = 41, n_mu: int = 11) -> StateCheck:
    """Sample a one-point state: every consistent sliding motion must satisfy ``d_i^T v < 0``."""
    con = spec.contact(state, state.contacts[0])
    th, de, mu = np.meshgrid(_grid(*state.theta, n_theta), _grid(*state.contacts[0].delta, n_delta),
                             _grid(0.0, mu_m, n_mu), indexing="ij")
    v0 = np.array(spec.v0)
    wn, wt, _ = wrenches(con, th, de)
    d = error_line_vectors(con, th, de, spec.features())
    dn = d / np.linalg.norm(d[..., :2], axis=-1, keepdims=True)
    nv = wn @ v0
    free = nv >= -_TOL  # no force (wn . v0 = 0) or separating: the motion is v0
    margins = []
    consistent = []
    for sgn in (1.0, -1.0):
        v, phi, det = constrained_motion(a, v0, wn[..., None, :], sgn * wt[..., None, :], mu[..., None])
        ok = (det > 0) & (phi[..., 0] > 0) & (np.einsum("...k,...k->...", v, sgn * wt) < 0) & ~free
        consistent.append(ok)
        margins.append(np.max(dn @ v[..., :, None], axis=(-2, -1)) / np.linalg.norm(v0))
    m_free = np.max(dn @ v0, axis=-1) / np.linalg.norm(v0)
    margin = np.where(free, m_free, -np.inf)
    for ok, m in zip(consistent, margins):
        margin = np.maximum(margin, np.where(ok, m, -np.inf))
    judged = free | consistent[0] | consistent[1]
    res = StateCheck(state.name, int(th.size), int(np.sum(judged & (margin >= 0))),
                     float(np.max(margin[judged])) if judged.any() else float("nan"))
    res.no_sliding_solution = int(np.sum(~judged))
    res.ambiguous = int(np.sum(consistent[0] & consistent[1]))
    res.other_sign = int(np.sum(consistent[1] & ~consistent[0]))
    if judged.any():
        k = np.unravel_index(np.argmax(np.where(judged, margin, -np.inf)), th.shape)
        res.worst_at = {"theta_deg": float(np.degrees(th[k])), "delta": float(de[k]), "mu": float(mu[k])}
    return res


def check_two_point(spec: Spec, state: StateSpec, a: np.ndarray, mu_m: float,
                    n_theta: int = 41, n_delta: int = 41, n_mu: int = 11) -> StateCheck:
    """Sample a two-point state over (theta, delta_1, delta_2, mu1, mu2): every consistent sliding
    motion must rotate in the error-reducing sense (``sigma * omega > 0``)."""
    c1, c2 = (spec.contact(state, c) for c in state.contacts)
    kinds = [c.kind for c in state.contacts]
    n_d = [n_delta if k == "e-v" else 1 for k in kinds]  # v-e wrenches do not depend on delta
    n_t = n_theta if "v-e" in kinds else 1
    d1 = _grid(*state.contacts[0].delta, n_d[0]) if n_d[0] > 1 else np.array([np.mean(state.contacts[0].delta)])
    d2 = _grid(*state.contacts[1].delta, n_d[1]) if n_d[1] > 1 else np.array([np.mean(state.contacts[1].delta)])
    t = _grid(*state.theta, n_t) if n_t > 1 else np.array([np.mean(state.theta)])
    mus = _grid(0.0, mu_m, n_mu)
    th, g1, g2, m1, m2 = np.meshgrid(t, d1, d2, mus, mus, indexing="ij")
    v0 = np.array(spec.v0)
    wn1, wt1, _ = wrenches(c1, th, g1)
    wn2, wt2, _ = wrenches(c2, th, g2)
    wn = np.stack([wn1, wn2], axis=-2)
    mu = np.stack([m1, m2], axis=-1)
    sigma = state.rotation
    margin = np.full(th.shape, -np.inf)
    n_ok = np.zeros(th.shape, int)
    spec_ok = None
    for s1, s2 in product((1.0, -1.0), repeat=2):
        wt = np.stack([s1 * wt1, s2 * wt2], axis=-2)
        v, phi, det = constrained_motion(a, v0, wn, wt, mu)
        ok = (det > 0) & np.all(phi > 0, axis=-1) & np.all(np.einsum("...k,...jk->...j", v, wt) < 0, axis=-1)
        if spec_ok is None:
            spec_ok = ok
        n_ok += ok
        margin = np.maximum(margin, np.where(ok, -sigma * v[..., 2] / np.linalg.norm(v0), -np.inf))
    judged = n_ok > 0
    res = StateCheck(state.name, int(th.size), int(np.sum(judged & (margin >= 0))),
                     float(np.max(margin[judged])) if judged.any() else float("nan"))
    res.no_sliding_solution = int(np.sum(~judged))
    res.ambiguous = int(np.sum(n_ok > 1))
    res.other_sign = int(np.sum(judged & ~spec_ok))
    if judged.any():
        k = np.unravel_index(np.argmax(np.where(judged, margin, -np.inf)), th.shape)
        res.worst_at = {"theta_deg": float(np.degrees(th[k])), "delta": [float(g1[k]), float(g2[k])],
                        "mu": [float(m1[k]), float(m2[k])]}
    return res


def check_all(spec: Spec, a: np.ndarray, mu_m: float, n_theta: int = 41, n_delta: int = 41,
              n_mu: int = 11) -> list[StateCheck]:
    """Sample every state of a spec."""
    out = []
    for st in spec.states:
        fn = check_one_point if len(st.contacts) == 1 else check_two_point
        out.append(fn(spec, st, a, mu_m, n_theta, n_delta, n_mu))
    return out
