"""``admsel simulate``: quasi-static insertions under the rigid contact model, many trials at once.

Each trial starts at a random misalignment (theta in [-theta_M, theta_M], lateral offset within the
fixture's top opening) just above the fixture and moves by ``v = v0 + A w`` (body frame). At every
step the active contacts are found against the fixture's edges and convex vertices (gap below a
tolerance), every contact mode is solved with :mod:`admsel.exact` (free, sliding, sticking, jam),
and a consistent one is taken: free before sliding before sticking, and a consistent jam always
wins (the rigid model is ambiguous there; a guarantee must count the jam). The pose is integrated
with a fixed step and pushed out of any penetration along the contact normals.

A trial ends as ``success`` (the part's lowest vertex reaches the insertion depth), ``jam`` (a jam
is consistent), ``no_solution`` (no consistent mode), ``no_progress`` (no descent over a window),
``tilted`` (|theta| beyond 30 degrees) or ``timeout``. All trials advance together (vectorised
numpy); a trial's own random numbers come from ``numpy.random.default_rng(seed)``.
"""

from __future__ import annotations

import numpy as np

from admsel.exact import one_point_modes, two_point_modes
from admsel.geometry import rot, rot_t
from admsel.mechanics import unit_wrench
from admsel.spec import Spec

OUTCOMES = ("success", "jam", "no_solution", "no_progress", "tilted", "timeout")
_GAP = 2e-3  # contact tolerance (length units)
_PEN = 0.05  # deepest penetration that still counts as the same contact (a few steps' motion)


def _fixture(spec: Spec):
    names = list(spec.fixture_vertices)
    pts = np.array([spec.fixture_vertices[k] for k in names])
    edges = []
    for a, b in spec.fixture_edges.values():
        p0, p1 = np.array(spec.fixture_vertices[a]), np.array(spec.fixture_vertices[b])
        e = (p1 - p0) / np.linalg.norm(p1 - p0)
        edges.append((p0, e, np.array([-e[1], e[0]]), float(np.linalg.norm(p1 - p0))))
    # convex fixture vertices: where two edges meet turning right (free space on the left)
    convex = []
    for k, nm in enumerate(names):
        ins = [(a, b) for a, b in spec.fixture_edges.values() if b == nm]
        outs = [(a, b) for a, b in spec.fixture_edges.values() if a == nm]
        if not ins or not outs:
            convex.append(pts[k])  # an end of the boundary: a corner the part can touch
            continue
        e1 = pts[k] - np.array(spec.fixture_vertices[ins[0][0]])
        e2 = np.array(spec.fixture_vertices[outs[0][1]]) - pts[k]
        if e1[0] * e2[1] - e1[1] * e2[0] < -1e-12:
            convex.append(pts[k])
    return edges, np.array(convex)


def _contacts(spec: Spec, edges, corners, pose):
    """Active contacts per trial: arrays of (gap, wn, wt, push) for up to all candidates."""
    p, th = pose[:, :2], pose[:, 2]
    body = np.array([spec.part_vertices[k] for k in spec.part_order])
    world = p[:, None, :] + rot(th[:, None], body[None, :, :])  # (T, nv, 2)
    cands = []
    for p0, e, n, length in edges:  # part vertex on fixture edge
        rel = world - p0
        s = rel @ e
        g = rel @ n
        # interior of the edge only: at a fixture vertex the contact is the corner's (e-v) one
        ok = (s > _GAP) & (s < length - _GAP) & (g <= _GAP) & (g >= -_PEN)
        for i in range(body.shape[0]):
            nb = rot_t(th, np.broadcast_to(n, (len(th), 2)))
            tb = rot_t(th, np.broadcast_to(e, (len(th), 2)))
            r = np.broadcast_to(body[i], (len(th), 2))
            cands.append((np.where(ok[:, i], g[:, i], np.inf), unit_wrench(r, nb), unit_wrench(r, tb),
                          np.broadcast_to(n, (len(th), 2))))
    nvert = body.shape[0]
    orient = spec._orientation()
    for j in range(nvert):  # fixture corner on part edge
        q0, q1 = body[j], body[(j + 1) % nvert]
        re = (q1 - q0) / np.linalg.norm(q1 - q0)
        m = np.array([-re[1], re[0]]) * orient  # inward normal of the part edge
        length = float(np.linalg.norm(q1 - q0))
        for c in corners:
            vb = rot_t(th, c - p)
            s = (vb - q0) @ re
            g = -((vb - q0) @ m)  # distance of the corner outside the edge
            ok = (s > _GAP) & (s < length - _GAP) & (g <= _GAP) & (g >= -_PEN)
            r = q0 + s[:, None] * re
            push = rot(th, np.broadcast_to(m, (len(th), 2)))
            cands.append((np.where(ok, g, np.inf), unit_wrench(r, np.broadcast_to(m, r.shape)),
                          unit_wrench(r, np.broadcast_to(re, r.shape)), push))
    gaps = np.stack([c[0] for c in cands], axis=1)  # (T, nc)
    wn = np.stack([c[1] for c in cands], axis=1)
    wt = np.stack([c[2] for c in cands], axis=1)
    push = np.stack([c[3] for c in cands], axis=1)
    return gaps, wn, wt, push


def _pick(modes, prefer):
    """First consistent mode in preference order: (index of mode or -1, v)."""
    shape = modes[0][1].shape
    chosen = np.full(shape, -1)
    v = np.zeros(shape + (3,))
    for name in prefer:
        for k, (nm, ok, vv) in enumerate(modes):
            if nm != name:
                continue
            take = ok & (chosen < 0)
            chosen = np.where(take, k, chosen)
            v = np.where(take[:, None], vv, v)
    return chosen, v


def simulate(spec: Spec, a: np.ndarray, mu: float, trials: int = 100, seed: int = 0, depth_cut: float = 0.3,
             step: float = 0.004, max_steps: int = 4000, record: int = 3, init: np.ndarray | None = None) -> dict:
    """Run ``trials`` insertions at friction ``mu``; returns outcome counts and a few trajectories.

    ``init`` (trials x 3: x, y, theta) replaces the random initial poses (used to replay a trial).
    The worst failure (the failed trial that tilted most) is replayed and its trajectory returned.
    """
    rng = np.random.default_rng(seed)
    edges, corners = _fixture(spec)
    body = np.array([spec.part_vertices[k] for k in spec.part_order])
    fv = np.array(list(spec.fixture_vertices.values()))
    top = float(fv[:, 1].max())
    opening = float(fv[np.isclose(fv[:, 1], top), 0].max())
    bottom = float(fv[:, 1].min())
    theta0 = rng.uniform(-spec.theta_max, spec.theta_max, trials)
    # lateral misalignment: every vertex of the tilted part within the top opening, so that the
    # part meets the fixture in the spec's states (on a chamfer, not on the top surface)
    extent = np.max(np.abs(rot(theta0[:, None], body[None])[..., 0]), axis=1)
    lateral = np.maximum(opening - extent - 0.01, 0.0)
    x0 = rng.uniform(-1.0, 1.0, trials) * lateral
    low0 = np.min(rot(theta0[:, None], body[None])[..., 1], axis=1)
    pose = np.stack([x0, top + 0.02 - low0, theta0], axis=1) if init is None else np.array(init, float)
    trials = pose.shape[0]
    pose0 = pose.copy()
    v0 = np.array(spec.v0)
    outcome = np.full(trials, "", dtype=object)
    best_y = pose[:, 1].copy()
    stall = np.zeros(trials, int)
    feats = spec.features()
    err_max = np.full(trials, np.inf)
    max_tilt = np.abs(pose[:, 2]).copy()
    err_grew = np.zeros(trials, bool)
    traj = [[pose[i].tolist()] for i in range(min(record, trials))]
    pref1 = ("free", "slide+", "slide-", "stick")
    pref2 = ("free/free", "free/slide+", "free/slide-", "free/stick", "slide+/free", "slide-/free", "stick/free",
             "slide+/slide+", "slide+/slide-", "slide-/slide+", "slide-/slide-")
    for _ in range(max_steps):
        live = np.flatnonzero(outcome == "")
        if live.size == 0:
            break
        pz = pose[live]
        world = pz[:, None, :2] + rot(pz[:, 2][:, None], body[None])
        low = world[..., 1].min(axis=1)
        done = low <= bottom + depth_cut
        outcome[live[done]] = "success"
        tilt = np.abs(pz[:, 2]) > np.radians(30)
        outcome[live[tilt & ~done]] = "tilted"
        live = live[~done & ~tilt]
        if live.size == 0:
            continue
        pz = pose[live]
        # error measure: the largest distance of a feature point from its mated location
        wpts = pz[:, None, :2] + rot(pz[:, 2][:, None], feats[None])
        err = np.max(np.linalg.norm(wpts - feats[None], axis=-1), axis=1)
        max_tilt[live] = np.maximum(max_tilt[live], np.abs(pz[:, 2]))
        err_grew[live] |= err > err_max[live] + 1e-9
        err_max[live] = np.minimum(err_max[live], err)
        gaps, wn, wt, push = _contacts(spec, edges, corners, pz)
        order = np.argsort(gaps, axis=1)
        n_act = np.sum(np.isfinite(gaps), axis=1)
        v = np.tile(v0, (live.size, 1))
        jam = np.zeros(live.size, bool)
        nosol = np.zeros(live.size, bool)
        idx1 = np.flatnonzero(n_act == 1)
        if idx1.size:
            k = order[idx1, 0]
            modes = one_point_modes(a, v0, wn[idx1, k], wt[idx1, k], np.full(idx1.size, mu))
            ch, vv = _pick(modes, pref1)
            v[idx1] = vv
            nosol[idx1] = ch < 0
        idx2 = np.flatnonzero(n_act >= 2)
        if idx2.size:
            k1, k2 = order[idx2, 0], order[idx2, 1]
            m_all = np.full(idx2.size, mu)
            modes = two_point_modes(a, v0, wn[idx2, k1], wt[idx2, k1], wn[idx2, k2], wt[idx2, k2], m_all, m_all)
            ch, vv = _pick(modes, pref2)
            jam_ok = modes[-1][1]
            v[idx2] = vv
            jam[idx2] = jam_ok
            nosol[idx2] = (ch < 0) & ~jam_ok
        outcome[live[jam]] = "jam"
        outcome[live[nosol & ~jam]] = "no_solution"
        move = ~jam & ~nosol
        vel = np.concatenate([rot(pz[:, 2], v[:, :2]), v[:, 2:3]], axis=1)
        pose[live[move]] += step * vel[move]
        # push out of penetration along the active contacts' normals
        gaps2, _, _, push2 = _contacts(spec, edges, corners, pose[live])
        pen = np.where(np.isfinite(gaps2) & (gaps2 < 0), -gaps2, 0.0)
        pose[live, :2] += np.einsum("tc,tcj->tj", pen, push2)
        y = pose[live, 1]
        improved = y < best_y[live] - 1e-6
        best_y[live] = np.minimum(best_y[live], y)
        stall[live] = np.where(improved, 0, stall[live] + 1)
        outcome[live[(stall[live] > 200) & (outcome[live] == "")]] = "no_progress"
        for i in range(len(traj)):
            if outcome[i] == "" or len(traj[i]) < 2 or traj[i][-1] != pose[i].tolist():
                traj[i].append(pose[i].tolist())
    outcome[outcome == ""] = "timeout"
    counts = {o: int(np.sum(outcome == o)) for o in OUTCOMES}
    left = max_tilt > spec.theta_max + 1e-9
    fail = np.flatnonzero(outcome != "success")
    return {"trials": trials, "seed": seed, "mu": mu, "success_rate": counts["success"] / trials,
            "failures": {k: v for k, v in counts.items() if k != "success" and v},
            "error_grew": int(np.sum(err_grew)),
            "left_theta_box": int(np.sum(left)),
            "failures_after_leaving_theta_box": int(np.sum(left & (outcome != "success"))),
            "max_tilt_deg": float(np.degrees(max_tilt.max())),
            "outcomes": outcome.tolist(),
            "worst": _worst(spec, a, mu, pose0, fail, max_tilt, outcome, depth_cut, step, max_steps, init),
            "trajectories": traj}


def _worst(spec, a, mu, pose0, fail, max_tilt, outcome, depth_cut, step, max_steps, init):
    """Replay the failed trial with the largest tilt and return its trajectory."""
    if not fail.size or init is not None:
        return None
    k = int(fail[np.argmax(max_tilt[fail])])
    rep = simulate(spec, a, mu, depth_cut=depth_cut, step=step, max_steps=max_steps, record=1,
                   init=pose0[k:k + 1])
    return {"trial": k, "outcome": str(outcome[k]), "max_tilt_deg": float(np.degrees(max_tilt[k])),
            "initial_pose": pose0[k].tolist(), "trajectory": rep["trajectories"][0]}
