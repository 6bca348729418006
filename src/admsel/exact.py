"""Exact error-reduction check by dense sampling, under the sliding or the rigid model.

For a given A and mu_M, each state's parameter box and the friction interval (two-point states:
mu1 and mu2 independently) are sampled on a grid. At every sample every candidate contact mode
is solved (all vectorised, no Python loop per sample):

* ``free``: no contact force, ``v = v0`` (consistent where ``wn . v0 >= 0``);
* ``slide+`` / ``slide-``: the contact slides with friction at the cone edge, eq. (7); consistent
  iff ``phi > 0`` and friction opposes sliding (Section II-A's rule). ``slide+`` is the spec's
  sliding direction;
* ``stick``: the contact point does not slide (``wn.v = wt.v = 0``), force inside the cone;
* two-point states combine these per contact; both sticking is a **jam** (``v = 0``), consistent
  iff ``u = -A^-1 v0`` lies in the composite friction cone of the two contacts. (One contact
  sticking while the other slides also forces ``v = 0``: three independent constraints on a
  3-vector; it is a jam with one force on its cone edge, and counted as a jam.)

Models:

* ``sliding`` (the paper's): only free and sliding motions are solutions; each consistent one must
  reduce error (``d_i . v < 0`` for every feature point, one-point states; ``sigma * omega > 0``,
  two-point states). Samples with no sliding solution are counted, not judged.
* ``rigid``: every consistent solution counts; a stick or a jam is a failure, and every other
  consistent solution must reduce error. In a two-point state, solutions where a contact
  separates leave the state (the part is then in a one-point state, which the spec covers if it
  lists it); they are counted as ``separates`` and not judged here.

The margin of a sample is normalised: ``max_i d_i.v / (|d_i'| |v0|)`` or ``-sigma omega / |v0|``;
negative is error-reducing.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from itertools import product

import numpy as np

from admsel.geometry import error_line_vectors, wrenches
from admsel.spec import Spec, StateSpec

MODELS = ("sliding", "rigid")
_TOL = 1e-12


@dataclass
class StateCheck:
    """Outcome of sampling one state."""

    state: str
    samples: int
    violations: int
    worst_margin: float  # max margin over judged solutions (< 0 is good); nan if none judged
    worst_at: dict = field(default_factory=dict)
    no_sliding_solution: int = 0  # samples with no judged solution (sliding model: stick/jam/none)
    ambiguous: int = 0  # samples with more than one consistent judged solution
    other_sign: int = 0  # samples where the spec's sliding direction is not consistent but another is
    failures: dict = field(default_factory=dict)  # mode -> number of failing samples
    first_violation: dict | None = None
    tilt_grows: int | None = None  # see tilt_grows_at_theta_max; None where the box stops short of theta_M

    def as_dict(self) -> dict:
        return {"state": self.state, "samples": self.samples, "violations": self.violations,
                "worst_margin": self.worst_margin if np.isfinite(self.worst_margin) else None,
                "worst_at": self.worst_at,
                "no_sliding_solution": self.no_sliding_solution, "ambiguous": self.ambiguous,
                "other_sign": self.other_sign, "failures": self.failures,
                "first_violation": self.first_violation, "tilt_grows_at_theta_max": self.tilt_grows}


def _bdot(x, y):
    return np.sum(x * y, axis=-1)


def _gram(r, a, c):
    """``r A c^T`` for batched row stacks (matmul is much faster than a 3-operand einsum)."""
    ra = (r.reshape(-1, 3) @ a).reshape(r.shape)
    return np.sum(ra[..., :, None, :] * c[..., None, :, :], axis=-1)


def _det(m: np.ndarray) -> np.ndarray:
    """Determinant of batched 2x2 or 3x3 matrices in closed form (faster than LAPACK per matrix)."""
    if m.shape[-1] == 2:
        return m[..., 0, 0] * m[..., 1, 1] - m[..., 0, 1] * m[..., 1, 0]
    if m.shape[-1] == 3:
        return _bdot(m[..., 0, :], np.cross(m[..., 1, :], m[..., 2, :]))
    return np.linalg.det(m)


def _solve(m: np.ndarray, rhs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Batched ``m x = rhs`` by Cramer's rule (k <= 3); singular systems give ``ok = False``."""
    k = m.shape[-1]
    det = _det(m)
    scale = np.max(np.abs(m), axis=(-2, -1)) ** k
    ok = np.abs(det) > 1e-12 * np.maximum(scale, 1e-300)
    safe_det = np.where(ok, det, 1.0)
    if k > 3:
        safe = np.where(ok[..., None, None], m, np.eye(k))
        x = np.linalg.solve(safe, rhs[..., None])[..., 0]
    else:
        cols = []
        for i in range(k):
            mi = m.copy()
            mi[..., :, i] = rhs
            cols.append(_det(mi) / safe_det)
        x = np.stack(cols, axis=-1)
    return np.where(ok[..., None], x, 0.0), ok


def _motion(a, v0, cols, coef):
    """``v = v0 + A sum_k coef_k cols_k``."""
    w = (coef[..., None, :] @ cols)[..., 0, :]
    return v0 + w @ a.T


def one_point_modes(a, v0, wn, wt, mu, stick: bool = True):
    """All candidate solutions of one contact: list of ``(mode, consistent, v)``.

    ``wt`` is the unit friction wrench of the spec's sliding direction (``slide+``); ``stick=False``
    leaves out the sticking mode (not a solution of the sliding model).
    """
    out = []
    nv = wn @ v0
    out.append(("free", nv >= -_TOL, np.broadcast_to(v0, wn.shape)))
    for sgn, name in ((1.0, "slide+"), (-1.0, "slide-")):
        w = wn + (sgn * mu)[..., None] * wt
        den = _bdot(wn, w @ a.T)
        with np.errstate(divide="ignore", invalid="ignore"):
            phi = -nv / den
        v = v0 + (w @ a.T) * np.where(np.isfinite(phi), phi, 0.0)[..., None]
        ok = np.isfinite(phi) & (phi > _TOL) & (_bdot(v, sgn * wt) < -_TOL)
        out.append((name, ok, v))
    if not stick:
        return out
    cols = np.stack([wn, wt], axis=-2)  # (..., 2, 3)
    g = _gram(cols, a, cols)
    x, ok = _solve(g, -(cols @ v0))
    v = _motion(a, v0, cols, x)
    ok &= (x[..., 0] > _TOL) & (np.abs(x[..., 1]) <= mu * x[..., 0])
    out.append(("stick", ok, v))
    return out


def _jam(a, v0, wn1, wt1, wn2, wt2, mu1, mu2):
    """Is ``u = -A^-1 v0`` in the composite friction cone? (both contacts sticking, ``v = 0``)."""
    u = -np.linalg.solve(a, v0)
    u = u / np.linalg.norm(u)  # the cone condition is homogeneous: normalise (A may be ill-conditioned)
    m = np.stack([wn1, wt1, wn2, wt2], axis=-1)  # (..., 3, 4): unknowns phi1, psi1, phi2, psi2
    minors = np.stack([((-1) ** k) * _det(np.delete(m, k, axis=-1)) for k in range(4)], axis=-1)
    kstar = np.argmax(np.abs(minors), axis=-1)
    scale = np.max(np.abs(minors), axis=-1)
    ok = scale > 1e-12
    p = np.zeros(m.shape[:-2] + (4,))
    for k in range(4):
        sel = kstar == k
        if not sel.any():
            continue
        sub = np.delete(m[sel], k, axis=-1)
        xs, okk = _solve(sub, np.broadcast_to(u, sub.shape[:-1]).copy())
        full = np.insert(xs, k, 0.0, axis=-1)
        p[sel] = full
        ok[sel] &= okk
    n = minors / np.where(scale > 0, scale, 1.0)[..., None]
    # constraints alpha + beta t <= 0 on x(t) = p + t n
    rows = []
    for i, mu_i in ((0, mu1), (2, mu2)):
        phi_a, phi_b, psi_a, psi_b = p[..., i], n[..., i], p[..., i + 1], n[..., i + 1]
        rows += [(-phi_a, -phi_b), (psi_a - mu_i * phi_a, psi_b - mu_i * phi_b),
                 (-psi_a - mu_i * phi_a, -psi_b - mu_i * phi_b)]
    lo = np.full(p.shape[:-1], -np.inf)
    hi = np.full(p.shape[:-1], np.inf)
    feas = ok.copy()
    for al, be in rows:
        with np.errstate(divide="ignore", invalid="ignore"):
            bound = -al / be
        lo = np.where(be < -1e-14, np.maximum(lo, bound), lo)
        hi = np.where(be > 1e-14, np.minimum(hi, bound), hi)
        feas &= ~((np.abs(be) <= 1e-14) & (al > 1e-12))
    return feas & (lo <= hi)


def two_point_modes(a, v0, wn1, wt1, wn2, wt2, mu1, mu2, sliding_only: bool = False):
    """All candidate solutions of two contacts: list of ``(mode, consistent, v)``.

    Modes are named ``m1/m2`` with ``m`` in free, slide+, slide-, stick; ``stick/stick`` is the jam.
    ``sliding_only`` computes just the four ``slide/slide`` modes (the sliding model's solutions).
    """
    out = []
    if sliding_only:
        return _contact_modes(a, v0, ((wn1, wt1, mu1), (wn2, wt2, mu2)), ("slide+", "slide-"))
    nv1, nv2 = wn1 @ v0, wn2 @ v0
    v0b = np.broadcast_to(v0, wn1.shape)
    out.append(("free/free", (nv1 >= -_TOL) & (nv2 >= -_TOL), v0b))
    for name, ok, v in one_point_modes(a, v0, wn2, wt2, mu2):
        if name != "free":
            out.append((f"free/{name}", ok & (_bdot(wn1, v) >= -_TOL), v))
    for name, ok, v in one_point_modes(a, v0, wn1, wt1, mu1):
        if name != "free":
            out.append((f"{name}/free", ok & (_bdot(wn2, v) >= -_TOL), v))
    # one contact sticking while both stay in contact imposes three independent constraints on v,
    # so v = 0: that is a jam (with the sliding contact's force on its cone edge), which the jam
    # test covers; it is not listed as a separate mode
    out += _contact_modes(a, v0, ((wn1, wt1, mu1), (wn2, wt2, mu2)), ("slide+", "slide-"))
    out.append(("stick/stick", _jam(a, v0, wn1, wt1, wn2, wt2, mu1, mu2), np.zeros_like(v0b)))
    return out


def _contact_modes(a, v0, contacts, kinds):
    """Both contacts maintained, each sliding or sticking (not both sticking)."""
    out = []
    wn1, wn2 = contacts[0][0], contacts[1][0]
    for m1, m2 in product(kinds, repeat=2):
        if (m1, m2) == ("stick", "stick"):
            continue
        cols, rows, checks = [], [wn1, wn2], []
        for (wn, wt, mu), m in zip(contacts, (m1, m2)):
            if m == "stick":
                cols += [wn, wt]
                rows.append(wt)
                checks.append(("stick", len(cols) - 2, wt, mu))
            else:
                sgn = 1.0 if m == "slide+" else -1.0
                cols.append(wn + (sgn * mu)[..., None] * wt)
                checks.append(("slide", len(cols) - 1, sgn * wt, mu))
        c = np.stack(cols, axis=-2)
        r = np.stack(rows, axis=-2)
        g = _gram(r, a, c)
        x, ok = _solve(g, -(r @ v0))
        v = _motion(a, v0, c, x)
        for kind, idx, t, mu in checks:
            ok &= x[..., idx] > _TOL
            if kind == "stick":
                ok &= np.abs(x[..., idx + 1]) <= mu * x[..., idx]
            else:
                ok &= _bdot(v, t) < -_TOL
        out.append((f"{m1}/{m2}", ok, v))
    return out


def sample_axis(lo: float, hi: float, n: int) -> np.ndarray:
    """``n`` evenly spaced samples of [lo, hi] (its midpoint for n = 1)."""
    return np.linspace(lo, hi, n) if n > 1 else np.array([0.5 * (lo + hi)])


def _judge(modes, margin_of, model: str, judged_names, fail_names):
    """Combine modes into (margin, judged, failures dict, counts)."""
    shape = modes[0][1].shape
    margin = np.full(shape, -np.inf)
    judged = np.zeros(shape, bool)
    n_ok = np.zeros(shape, int)
    failures = {}
    bad = np.zeros(shape, bool)
    for name, ok, v in modes:
        if name in fail_names(model):
            if ok.any():
                failures[fail_names(model)[name]] = failures.get(fail_names(model)[name], 0) + int(ok.sum())
            bad |= ok
            continue
        if name not in judged_names(model):
            continue
        m = margin_of(v)
        margin = np.maximum(margin, np.where(ok, m, -np.inf))
        judged |= ok
        n_ok += ok
    not_red = judged & ~(margin < 0)  # a NaN margin (an overflow) is no evidence of reduction: a failure
    if not_red.any():
        failures["not_reducing"] = int(not_red.sum())
    return margin, judged, n_ok, failures, bad | not_red


def tilt_grows_at_theta_max(theta: np.ndarray, theta_max: float, modes, judged_names) -> int | None:
    """Samples on the box edge ``|theta| = theta_M`` where a consistent motion makes ``|theta|`` grow.

    Not a condition of the paper: eqs. (2)-(7) ask every feature point to approach its mated
    location, which allows the tilt to grow. Where the tilt grows at theta_M the motion leaves the
    certified set, so the instantaneous guarantee does not cover the rest of the insertion (the
    certified set is not invariant). ``None`` where no sample lies on that edge.
    """
    edge = np.abs(theta) >= theta_max * (1 - 1e-12)
    if not edge.any():
        return None
    grows = np.zeros(theta.shape, bool)
    for name, ok, v in modes:
        if name in judged_names:
            grows |= ok & edge & (np.sign(theta) * v[..., 2] > _TOL)
    return int(grows.sum())


def check_one_point(spec: Spec, state: StateSpec, a: np.ndarray, mu_m: float,
                    n_theta: int = 41, n_delta: int = 41, n_mu: int = 11, model: str = "sliding") -> StateCheck:
    """Sample a one-point state under the given model."""
    con = spec.contact(state, state.contacts[0])
    th, de, mu = np.meshgrid(sample_axis(*state.theta, n_theta), sample_axis(*state.contacts[0].delta, n_delta),
                             sample_axis(0.0, mu_m, n_mu), indexing="ij")
    v0 = np.array(spec.v0)
    wn, wt, _ = wrenches(con, th, de)
    d = error_line_vectors(con, th, de, spec.features())
    dn = d / np.linalg.norm(d[..., :2], axis=-1, keepdims=True)
    modes = one_point_modes(a, v0, wn, wt, mu, stick=model == "rigid")

    def margin_of(v):
        return np.max((dn @ v[..., :, None])[..., 0], axis=-1) / np.linalg.norm(v0)

    margin, judged, n_ok, failures, bad = _judge(
        modes, margin_of, model,
        lambda m: {"free", "slide+", "slide-"},
        lambda m: {"stick": "stick"} if m == "rigid" else {})
    cons = {name: ok for name, ok, _ in modes}
    res = StateCheck(state.name, int(th.size), int(bad.sum()),
                     float(np.max(margin[judged])) if judged.any() else float("nan"))
    res.no_sliding_solution = int(np.sum(~judged))
    res.ambiguous = int(np.sum(n_ok > 1))
    res.other_sign = int(np.sum(cons["slide-"] & ~cons["slide+"] & ~cons["free"]))
    res.tilt_grows = tilt_grows_at_theta_max(th, spec.theta_max, modes, {"free", "slide+", "slide-"})
    res.failures = failures
    if judged.any():
        k = np.unravel_index(np.argmax(np.where(judged, margin, -np.inf)), th.shape)
        res.worst_at = {"theta_deg": float(np.degrees(th[k])), "delta": float(de[k]), "mu": float(mu[k])}
    if bad.any():
        k = np.unravel_index(np.argmax(bad), th.shape)
        modes_here = [name for name, ok, _ in modes if ok[k]]
        feats = []
        for name, ok, v in modes:
            if ok[k] and name in ("free", "slide+", "slide-"):
                vals = dn[k] @ v[k]
                feats += [spec.feature_points[i] for i in np.flatnonzero(vals >= 0)]
        res.first_violation = {"theta_deg": float(np.degrees(th[k])), "delta": float(de[k]),
                               "mu": float(mu[k]), "modes": modes_here, "features": sorted(set(feats))}
    return res


def check_two_point(spec: Spec, state: StateSpec, a: np.ndarray, mu_m: float,
                    n_theta: int = 41, n_delta: int = 41, n_mu: int = 11, model: str = "sliding") -> StateCheck:
    """Sample a two-point state over (theta, delta_1, delta_2, mu1, mu2) under the given model."""
    c1, c2 = (spec.contact(state, c) for c in state.contacts)
    kinds = [c.kind for c in state.contacts]
    nd = [n_delta if k == "e-v" else 1 for k in kinds]  # a v-e wrench does not depend on delta
    nt = n_theta if "v-e" in kinds else 1
    axes = [sample_axis(*state.theta, nt), sample_axis(*state.contacts[0].delta, nd[0]),
            sample_axis(*state.contacts[1].delta, nd[1]), sample_axis(0.0, mu_m, n_mu), sample_axis(0.0, mu_m, n_mu)]
    th, g1, g2, m1, m2 = np.meshgrid(*axes, indexing="ij")
    v0 = np.array(spec.v0)
    wn1, wt1, _ = wrenches(c1, th, g1)
    wn2, wt2, _ = wrenches(c2, th, g2)
    modes = two_point_modes(a, v0, wn1, wt1, wn2, wt2, m1, m2, sliding_only=model != "rigid")
    sigma = state.rotation
    slides = {f"{x}/{y}" for x in ("slide+", "slide-") for y in ("slide+", "slide-")}

    def fails(model):
        if model != "rigid":
            return {}
        out = {"stick/stick": "jam"}
        out.update({f"{x}/{y}": "stick" for x, y in (("stick", "slide+"), ("stick", "slide-"),
                                                     ("slide+", "stick"), ("slide-", "stick"))})
        return out

    margin, judged, n_ok, failures, bad = _judge(modes, lambda v: -sigma * v[..., 2] / np.linalg.norm(v0),
                                                 model, lambda m: slides, fails)
    cons = {name: ok for name, ok, _ in modes}
    separates = np.zeros(th.shape, bool)
    for name, ok, _ in modes:
        if "free" in name:
            separates |= ok
    if separates.any():
        failures = {**failures, "separates (not judged)": int(separates.sum())}
    res = StateCheck(state.name, int(th.size), int(bad.sum()),
                     float(np.max(margin[judged])) if judged.any() else float("nan"))
    res.no_sliding_solution = int(np.sum(~judged))
    res.ambiguous = int(np.sum(n_ok > 1))
    res.other_sign = int(np.sum(judged & ~cons["slide+/slide+"]))
    res.failures = failures
    if judged.any():
        k = np.unravel_index(np.argmax(np.where(judged, margin, -np.inf)), th.shape)
        res.worst_at = {"theta_deg": float(np.degrees(th[k])), "delta": [float(g1[k]), float(g2[k])],
                        "mu": [float(m1[k]), float(m2[k])]}
    if bad.any():
        k = np.unravel_index(np.argmax(bad), th.shape)
        res.first_violation = {"theta_deg": float(np.degrees(th[k])), "delta": [float(g1[k]), float(g2[k])],
                               "mu": [float(m1[k]), float(m2[k])],
                               "modes": [name for name, ok, _ in modes if ok[k]]}
    return res


def check_all(spec: Spec, a: np.ndarray, mu_m: float, n_theta: int = 41, n_delta: int = 41,
              n_mu: int = 11, model: str = "sliding") -> list[StateCheck]:
    """Sample every state of a spec."""
    if model not in MODELS:
        raise ValueError(f"model {model!r}: expected one of {', '.join(MODELS)}")
    out = []
    for st in spec.states:
        fn = check_one_point if len(st.contacts) == 1 else check_two_point
        out.append(fn(spec, st, a, mu_m, n_theta, n_delta, n_mu, model))
    return out
