"""The sampled rigid-model check of the insertion guarantee (:func:`check_insertion`).

Independent of the rows: every certified state's box and friction box sampled with the exact
contact modes of :mod:`admsel.exact`; every consistent motion must be one the guarantee allows, and
must decrease the measure and descend at the certified rate (:class:`InsertionCheck` per state).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from admsel.exact import one_point_modes, two_point_modes
from admsel.geometry import two_point_samples, wrenches
from admsel.initial import motion_axes
from admsel.insertion.certified import Measure
from admsel.geometry import two_point_pose
from admsel.insertion.tube import (Tube, fixture_inside_part, one_point_boundary, origin_height_at, two_point_cut,
                                    two_point_slack)
from admsel.insertion.face import face_contacts, face_samples, off_face
from admsel.spec import Spec


@dataclass
class InsertionCheck:
    """Outcome of sampling one state of the certified set under the rigid model."""

    state: str
    samples: int
    violations: int
    failures: dict
    worst_measure: float  # largest dV/dt / |v0| over the consistent motions (< 0 is good)
    worst_descent: float  # largest dh/dt / |v0| over the consistent motions (<= -descent is good)
    first_violation: dict | None = None

    def as_dict(self) -> dict:
        return {"state": self.state, "samples": self.samples, "violations": self.violations,
                "failures": self.failures, "worst_measure_rate": _finite(self.worst_measure),
                "worst_descent_rate": _finite(self.worst_descent), "first_violation": self.first_violation}


def _finite(x: float):
    return float(x) if np.isfinite(x) else None


def _rates(spec: Spec, meas: Measure | Tube, theta, v, slope):
    """``(dV/dt, dh/dt)`` per unit ``|v0|`` of twists v at tilts theta (``dV/dt`` upper: ``|omega|`` at 0).

    ``dV/dt = sign(theta) omega + slope h'``: the measure's (slope k) or the tube's boundary rate.
    """
    m, _ = motion_axes(spec)
    c, s = np.cos(theta), np.sin(theta)
    wx, wy = c * v[..., 0] - s * v[..., 1], s * v[..., 0] + c * v[..., 1]
    hd = -(m[0] * wx + m[1] * wy)
    tilt = np.where(theta > 0, v[..., 2], np.where(theta < 0, -v[..., 2], np.abs(v[..., 2])))
    return (tilt + slope * hd) / meas.v0_norm, hd / meas.v0_norm


def _judge(spec, meas, theta, modes, good: set[str], tol: float = 1e-12, slope=None, rate_mask=None):
    """Per sample: failing consistent modes (by name), and the worst rates of the good ones.

    A good mode fails where ``dV/dt > tol`` (the measure grows, or at the tube's boundary the tilt
    outgrows the tube: the proof needs it not to; only where ``rate_mask``) or ``dh/dt > -descent +
    tol`` (slower than certified); ``tol`` is floating-point slack only. ``slope``: per sample
    (default the measure's k).
    """
    slope = meas.k if slope is None else slope
    rate_mask = np.ones(theta.shape, bool) if rate_mask is None else rate_mask
    shape = theta.shape
    bad = np.zeros(shape, bool)
    fails: dict[str, int] = {}
    worst_v = np.full(shape, -np.inf)
    worst_h = np.full(shape, -np.inf)
    any_ok = np.zeros(shape, bool)
    for name, ok, v in modes:
        if not ok.any():
            continue
        if name not in good:
            fails[name] = fails.get(name, 0) + int(ok.sum())
            bad |= ok
            continue
        any_ok |= ok
        dv, dh = _rates(spec, meas, theta, v, slope)
        worst_v = np.maximum(worst_v, np.where(ok & rate_mask, dv, -np.inf))
        worst_h = np.maximum(worst_h, np.where(ok, dh, -np.inf))
    grow = any_ok & rate_mask & ~(worst_v <= tol)  # NaN rates (an overflow) fail
    slow = any_ok & ~(worst_h <= -meas.descent + tol)
    none = ~any_ok & ~bad
    grow_key = "tube_grows" if isinstance(meas, Tube) else "measure_grows"
    for key, arr in ((grow_key, grow), ("too_slow", slow), ("no_solution", none)):
        if arr.any():
            fails[key] = int(arr.sum())
    return bad | grow | slow | none, fails, worst_v, worst_h


def _tube_samples(spec_c: Spec, st, tube: Tube, th, de, n_delta: int):
    """A one-point state's samples for the tube: the grid's poses inside the tube, and its boundary.

    Grid poses outside the tube or overlapping the fixture (a fixture vertex inside the part) are
    dropped; the boundary (:func:`admsel.insertion.tube.one_point_boundary` at ``n_delta`` deltas)
    is added with the rate check on. Returns ``(theta, delta, slope, edge)`` flat.
    """
    con = spec_c.contact(st, st.contacts[0])
    keep = (np.abs(th) <= tube.bound(origin_height_at(spec_c, con, th, de))) & ~fixture_inside_part(spec_c, con, th, de)
    bt, bd = one_point_boundary(spec_c, st, tube, np.linspace(*st.contacts[0].delta, n_delta))
    if bt.size:
        ok = ~fixture_inside_part(spec_c, con, bt, bd)
        bt, bd = bt[ok], bd[ok]
    t = np.concatenate([th[keep], bt])
    d = np.concatenate([de[keep], bd])
    edge = np.concatenate([np.zeros(int(keep.sum()), bool), np.ones(bt.size, bool)])
    slope = tube.slope_below(origin_height_at(spec_c, con, t, d)) if t.size else np.zeros(0)
    return t, d, slope, edge


def _tube_curve_samples(spec_c: Spec, st, tube: Tube, ths):
    """A two-point state's thetas inside the tube, with its crossings of the boundary (rate check on)."""
    c1, c2 = (spec_c.contact(st, c) for c in st.contacts)
    inside = np.array([two_point_slack(spec_c, c1, c2, tube, float(t)) >= 0 for t in ths])
    cross = np.array(sorted(two_point_cut(spec_c, st, tube)[2]))
    t = np.concatenate([ths[inside], cross])
    order = np.argsort(t, kind="stable")
    edge = np.concatenate([np.zeros(int(inside.sum()), bool), np.ones(cross.size, bool)])[order]
    t = t[order]
    m, _ = motion_axes(spec_c)
    hs = np.array([float(-(two_point_pose(c1, c2, float(x))[0] @ m)) if two_point_pose(c1, c2, float(x)) is not None
                   else 0.0 for x in t])
    return t, tube.slope_below(hs), edge


def check_insertion(spec_c: Spec, meas: Measure, a: np.ndarray, mu_m: float, n_theta: int = 41, n_delta: int = 41,
                    n_mu: int = 11) -> list[InsertionCheck]:
    """Sample every certified state's box and friction box under the rigid model (all contact modes).

    One-point states: the only consistent mode may be the state's sliding direction (``slide+``;
    ``free`` where the contact carries no force). Two-point states, at ``n_theta * n_delta``
    configurations along the state (both contacts held; the rows certify the wider box in (theta,
    delta1, delta2), the no-jam pieces the curve itself) and (mu1, mu2) independent: both
    contacts sliding the spec's way, or one contact separating (the part leaves for a one-point
    state); a jam, a sticking contact or any other sliding combination fails. A face contact
    (:mod:`admsel.insertion.face`) is sampled as a two-point state along its segment, and its
    poses are left out of its two one-point states. Every consistent motion must have ``dV/dt <=
    0`` and ``dh/dt <= -descent |v0|`` (the rows certify both strictly).
    """
    v0 = np.array(spec_c.v0)
    out = []
    mus = np.linspace(0.0, mu_m, n_mu) if n_mu > 1 else np.array([mu_m])
    tube = meas if isinstance(meas, Tube) else None
    faces = {fc.state.name: fc for fc in face_contacts(spec_c)}  # each a state too (admsel.insertion.face)
    for st in spec_c.states + tuple(fc.state for fc in faces.values()):
        if len(st.contacts) == 1:
            con = spec_c.contact(st, st.contacts[0])
            th1, de1 = (x.ravel() for x in np.meshgrid(np.linspace(*st.theta, n_theta),
                                                       np.linspace(*st.contacts[0].delta, n_delta), indexing="ij"))
            slope1, edge1 = np.full(th1.shape, getattr(meas, "k", 0.0)), np.ones(th1.shape, bool)
            if tube is not None:
                th1, de1, slope1, edge1 = _tube_samples(spec_c, st, tube, th1, de1, n_delta)
            th1, de1, slope1, edge1 = off_face(tuple(faces.values()), st, th1, de1, slope1, edge1)
            th, mu = np.meshgrid(th1, mus, indexing="ij")
            de, slope, edge = (np.broadcast_to(x[:, None], th.shape) for x in (de1, slope1, edge1))
            wn, wt, _ = wrenches(con, th, de)
            modes = one_point_modes(a, v0, wn, wt, mu)
            forceless = np.abs(wn @ v0) <= 1e-12
            good_modes = [(nm, ok & (forceless if nm == "free" else ~forceless), v) for nm, ok, v in modes]
            bad, fails, wv, wh = _judge(spec_c, meas, th, good_modes, {"free", "slide+"}, slope=slope,
                                        rate_mask=edge)
            grid = (th, de, mu)
        else:
            c1, c2 = (spec_c.contact(st, c) for c in st.contacts)
            if st.name in faces:  # a face contact: its segment at the flush tilt (admsel.insertion.face)
                th, (g1, g2), (m1, m2), (wn1, wt1), (wn2, wt2), kw = face_samples(
                    spec_c, faces[st.name], n_theta * n_delta, mus, tube)
            else:  # the state's configurations: both contacts held, so theta fixes both deltas
                ths = np.linspace(*st.theta, n_theta * n_delta)
                slope_t, edge_t = None, None
                if tube is not None:
                    ths, slope_t, edge_t = _tube_curve_samples(spec_c, st, tube, ths)
                th, (g1, g2), (m1, m2), (wn1, wt1), (wn2, wt2) = two_point_samples(c1, c2, ths, mus)
                kw = {}
                if tube is not None:
                    idx = np.searchsorted(ths, th[:, 0, 0])  # two_point_samples keeps thetas in order
                    kw = {"slope": np.broadcast_to(slope_t[idx][:, None, None], th.shape),
                          "rate_mask": np.broadcast_to(edge_t[idx][:, None, None], th.shape)}
            modes = two_point_modes(a, v0, wn1, wt1, wn2, wt2, m1, m2)
            good = {"slide+/slide+"} | {nm for nm, _, _ in modes if "free" in nm and nm != "free/free"}
            bad, fails, wv, wh = _judge(spec_c, meas, th, modes, good, **kw)
            grid = (th, g1, g2, m1, m2)
        res = InsertionCheck(st.name, int(th.size), int(bad.sum()), fails,
                             float(np.max(wv)) if np.isfinite(wv).any() else float("nan"),
                             float(np.max(wh)) if np.isfinite(wh).any() else float("nan"))
        if bad.any():
            k = np.unravel_index(np.argmax(bad), th.shape)
            n_d = 2 if len(grid) == 5 else 1
            res.first_violation = {"theta_deg": float(np.degrees(grid[0][k])),
                                   "delta": [float(g[k]) for g in grid[1:1 + n_d]],
                                   "mu": [float(g[k]) for g in grid[1 + n_d:]],
                                   "modes": sorted(nm for nm, ok, _ in modes if ok[k])}
        out.append(res)
    return out
