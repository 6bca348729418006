"""``admsel simulate``: quasi-static insertions under the rigid contact model, many trials at once.

Each trial starts at a random misalignment (theta in [-theta_M, theta_M], lateral offset within the
fixture's top opening) just above the fixture and moves by ``v = v0 + A w`` (body frame). At every
step the active contacts are found (gap below a tolerance) of three kinds: a part vertex on a fixture
edge's interior, a fixture corner on a part edge's interior, and a part vertex at a convex fixture
corner, the limiting case of both, whose normal is the separating axis of largest gap (a vertex in
a concave corner touches both edges). Every contact mode of the two closest contacts is solved with
:mod:`admsel.exact` (free, sliding, sticking, jam), and a consistent one is taken: free before
sliding before sticking, and a consistent jam always wins (the rigid model is ambiguous there; a
guarantee must count the jam). The pose is integrated with a fixed step and pushed out of any
penetration along the contact normals. Steps with more than two active contacts are counted.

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
    """The fixture's edges and its convex corners, with what the contact search needs of each.

    Edges: ``(p0, e, n, length, lo_end, hi_end)``, ``n`` the free-space normal; ``lo_end``/``hi_end``
    are how far beyond each end a vertex still counts as on the edge's interior: ``-_GAP`` at a
    convex corner (there the vertex-vertex contact takes over) and ``+_GAP`` at a concave one (a
    vertex in a concave corner touches both edges). Corners: ``(c, edge indices, neighbour points)``.
    """
    names = list(spec.fixture_vertices)
    xy = {k: np.array(spec.fixture_vertices[k], float) for k in names}
    edge_ends = list(spec.fixture_edges.values())
    convex = {}
    for nm in names:
        ins = [a for a, b in edge_ends if b == nm]
        outs = [b for a, b in edge_ends if a == nm]
        if ins and outs:
            e1, e2 = xy[nm] - xy[ins[0]], xy[outs[0]] - xy[nm]
            convex[nm] = e1[0] * e2[1] - e1[1] * e2[0] < -1e-12  # turning right: the corner sticks out
        else:
            convex[nm] = bool(ins or outs)  # an end of the boundary: a corner the part can touch
    edges = []
    for a, b in edge_ends:
        length = float(np.linalg.norm(xy[b] - xy[a]))
        e = (xy[b] - xy[a]) / length
        edges.append((xy[a], e, np.array([-e[1], e[0]]), length,
                      -_GAP if convex[a] else _GAP, -_GAP if convex[b] else _GAP))
    corners = []
    for nm in names:
        if convex[nm]:
            adj = [k for k, (a, b) in enumerate(edge_ends) if nm in (a, b)]
            nbrs = [xy[b if a == nm else a] for a, b in (edge_ends[k] for k in adj)]
            corners.append((xy[nm], adj, nbrs))
    return edges, corners


def _vertex_vertex_axis(gaps, valid):
    """The separating axis of a vertex-vertex contact: the valid axis of largest gap.

    Two convex wedges touching tip to tip are apart iff one of their four edge lines separates
    them (separating axis theorem); an edge's axis is *valid* where the other wedge lies wholly on
    its free side near the tip. The gap of the contact is the largest valid gap and its normal that
    axis's normal; returns ``(gap, axis index)`` per trial, gap ``-inf`` where no axis is valid.
    Arrays ``gaps, valid``: ``(T, k)``.
    """
    g = np.where(valid, gaps, -np.inf)
    k = np.argmax(g, axis=1)
    return g[np.arange(g.shape[0]), k], k


def _contacts(spec: Spec, edges, corners, pose):
    """Active contacts per trial: arrays of (gap, wn, wt, push) for up to all candidates.

    Three kinds: a part vertex on a fixture edge's interior ({v-e}), a fixture corner on a part
    edge's interior ({e-v}), and a part vertex at a fixture corner (the limiting case of both),
    whose normal is the separating axis of :func:`_vertex_vertex_axis`.
    """
    p, th = pose[:, :2], pose[:, 2]
    T = len(th)
    body = np.array([spec.part_vertices[k] for k in spec.part_order])
    nvert = body.shape[0]
    world = p[:, None, :] + rot(th[:, None], body[None, :, :])  # (T, nv, 2)
    cands = []
    for p0, e, n, length, lo_end, hi_end in edges:  # part vertex on fixture edge
        rel = world - p0
        s = rel @ e
        g = rel @ n
        ok = (s > -lo_end) & (s < length + hi_end) & (g <= _GAP) & (g >= -_PEN)
        nb = rot_t(th, np.broadcast_to(n, (T, 2)))
        tb = rot_t(th, np.broadcast_to(e, (T, 2)))
        for i in range(nvert):
            r = np.broadcast_to(body[i], (T, 2))
            cands.append((np.where(ok[:, i], g[:, i], np.inf), unit_wrench(r, nb), unit_wrench(r, tb),
                          np.broadcast_to(n, (T, 2))))
    orient = spec._orientation()
    part_edges = []
    for j in range(nvert):
        q0, q1 = body[j], body[(j + 1) % nvert]
        length = float(np.linalg.norm(q1 - q0))
        re = (q1 - q0) / length
        part_edges.append((q0, re, np.array([-re[1], re[0]]) * orient, length))  # inward normal m
    for q0, re, m, length in part_edges:  # fixture corner on part edge
        for c, _, _ in corners:
            vb = rot_t(th, c - p)
            s = (vb - q0) @ re
            g = -((vb - q0) @ m)  # distance of the corner outside the edge
            ok = (s > _GAP) & (s < length - _GAP) & (g <= _GAP) & (g >= -_PEN)
            r = q0 + s[:, None] * re
            push = rot(th, np.broadcast_to(m, (T, 2)))
            cands.append((np.where(ok, g, np.inf), unit_wrench(r, np.broadcast_to(m, r.shape)),
                          unit_wrench(r, np.broadcast_to(re, r.shape)), push))
    for i in range(nvert):  # part vertex at fixture corner
        P = world[:, i]
        r = np.broadcast_to(body[i], (T, 2))
        prev, nxt = world[:, (i - 1) % nvert], world[:, (i + 1) % nvert]
        for c, adj, nbrs in corners:
            near = np.linalg.norm(P - c, axis=1) <= _GAP + _PEN
            normals, tangents, gaps, valid = [], [], [], []
            for k in adj:  # fixture edges at the corner: the part wedge must lie on the free side
                _, e, n, _, _, _ = edges[k]
                normals.append(np.broadcast_to(n, (T, 2)))
                tangents.append(np.broadcast_to(e, (T, 2)))
                gaps.append((P - c) @ n)
                valid.append((((prev - P) @ n) >= -1e-12) & (((nxt - P) @ n) >= -1e-12))
                # beyond the edge's interior window (which ends _GAP short of the corner)
                along = (P - c) @ e
                near &= (along <= _GAP) if np.array_equal(edges[k][0], c) else (along >= -_GAP)
            for j in ((i - 1) % nvert, i):  # part edges at the vertex: the fixture wedge outside
                q0, re, m, length = part_edges[j]
                o = -rot(th, np.broadcast_to(m, (T, 2)))  # outward normal, world
                normals.append(o)
                tangents.append(rot(th, np.broadcast_to(re, (T, 2))))
                gaps.append(np.einsum("tj,tj->t", c - P, o))
                valid.append(np.all([o @ (d - c) >= -1e-12 for d in nbrs], axis=0))
                sc = np.einsum("tj,tj->t", rot_t(th, c - p) - q0, np.broadcast_to(re, (T, 2)))
                near &= (sc <= _GAP) if j == i else (sc >= length - _GAP)
            normals, tangents = np.stack(normals, 1), np.stack(tangents, 1)
            gap, k = _vertex_vertex_axis(np.stack(gaps, 1), np.stack(valid, 1))
            rows = np.arange(T)
            # the force on the part: the fixture edge's normal, or minus the part edge's outward normal
            sign = np.where(k < len(adj), 1.0, -1.0)[:, None]
            fw = sign * normals[rows, k]
            ok = near & (gap <= _GAP) & (gap >= -_PEN)
            cands.append((np.where(ok, gap, np.inf), unit_wrench(r, rot_t(th, fw)),
                          unit_wrench(r, rot_t(th, tangents[rows, k])), fw))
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
    crowded = np.zeros(trials, int)  # steps with more than two active contacts (two are used)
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
        crowded[live] += n_act > 2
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
            "trials_with_more_than_two_contacts": int(np.sum(crowded > 0)),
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
