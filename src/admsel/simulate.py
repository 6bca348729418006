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

A trial ends as ``success`` (the part's lowest vertex reaches the insertion depth inside the
fixture, :func:`seated`), ``missed`` (it reaches that depth beside the fixture: it fell past), ``jam`` (a jam
is consistent), ``no_solution`` (no consistent mode), ``no_progress`` (no descent over a window),
``tilted`` (|theta| beyond 30 degrees) or ``timeout``. All trials advance together (vectorised
numpy); a trial's own random numbers come from ``numpy.random.default_rng(seed)``.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from admsel.exact import one_point_modes, two_point_modes
from admsel.geometry import rot, rot_t
from admsel.history import Recorder
from admsel.initial import InitialSet, start_poses
from admsel.insertion import initial_set
from admsel.mechanics import unit_wrench
from admsel.spec import Spec
from admsel.tolerances import at

OUTCOMES = ("success", "missed", "jam", "no_solution", "no_progress", "tilted", "timeout")
JAM_POLICIES = ("any", "if_no_slide")
_GAP = 2e-3  # contact tolerance (times the spec's length_scale, as every length here)
_PEN = 0.05  # deepest penetration that still counts as the same contact (a few steps' motion)
_STEP = 0.004  # default step: the time to move this many length_scales at the scaled nominal speed
_ERR_TOL = 1e-9  # growth of the feature-point error that counts
_PROGRESS = 1e-6  # descent per step that counts as progress
_DEPTH_CUT = 0.3  # success depth without an enumeration block


def seated(spec: Spec, world: np.ndarray, depth_cut: float) -> np.ndarray:
    """Which parts at depth are inside the fixture, not beside it (a fall past the fixture is no insertion).

    ``world`` (trials, vertices, 2): the part's vertices in the world frame, the lowest at most
    ``depth_cut`` above the fixture's lowest point. A part is seated where, at the height
    ``depth_cut`` above its lowest point (at least twice the deepest penetration that still counts as
    a contact, so that a cut-off of 0 works too), the fixture's boundary lies on both sides of the part's
    vertex centroid (a horizontal line through that point crosses fixture edges to its left and to
    its right): the part is between the fixture's pieces. Below the fixture, or beside it, no edge
    or only edges on one side cross that line.
    """
    xy = {k: np.array(v, float) for k, v in spec.fixture_vertices.items()}
    p0 = np.array([xy[a] for a, _ in spec.fixture_edges.values()])
    p1 = np.array([xy[b] for _, b in spec.fixture_edges.values()])
    x = world[..., 0].mean(axis=1)[:, None]
    y = world[..., 1].min(axis=1)[:, None] + max(depth_cut, 2 * _PEN * spec.length_scale)
    lo, hi = np.minimum(p0[:, 1], p1[:, 1]), np.maximum(p0[:, 1], p1[:, 1])
    rise = p1[:, 1] - p0[:, 1]
    cross = (lo <= y) & (y <= hi) & (hi > lo)
    xc = p0[:, 0] + (y - p0[:, 1]) * (p1[:, 0] - p0[:, 0]) / np.where(rise != 0, rise, 1.0)
    return np.any(cross & (xc < x), axis=1) & np.any(cross & (xc > x), axis=1)


def seated_each(spec: Spec, specs: list[Spec] | None, rows: np.ndarray, world: np.ndarray,
                depth_cut: float) -> np.ndarray:
    """:func:`seated` of the trials ``rows``, each at its own geometry where ``specs`` (one per trial) are given.

    Args:
        spec (Spec): the spec (the one geometry where ``specs`` is None).
        specs (list[Spec] | None): every trial's geometry (:func:`admsel.tolerances.at`), or None.
        rows (np.ndarray): the trials of ``world``'s rows (indices into ``specs``).
        world (np.ndarray): (len(rows), vertices, 2) their parts' vertices in the world frame.
        depth_cut (float): as :func:`seated`.

    Returns:
        Which of them are seated.
    """
    if specs is None:
        return seated(spec, world, depth_cut)
    return np.array([bool(seated(specs[r], world[i:i + 1], depth_cut)[0]) for i, r in enumerate(rows)], bool)


def _fixture(spec: Spec):
    """The fixture's edges and its convex corners, with what the contact search needs of each.

    Edges: ``(p0, e, n, length, lo_end, hi_end)``, ``n`` the free-space normal; ``lo_end``/``hi_end``
    are how far beyond each end a vertex still counts as on the edge's interior: ``-gap`` at a
    convex corner (there the vertex-vertex contact takes over) and ``+gap`` at a concave one (a
    vertex in a concave corner touches both edges), ``gap = _GAP * length_scale``. Corners: ``(c,
    edge indices, neighbour points)``.
    """
    gap = _GAP * spec.length_scale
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
                      -gap if convex[a] else gap, -gap if convex[b] else gap))
    corners = []
    for nm in names:
        if convex[nm]:
            adj = [k for k, (a, b) in enumerate(edge_ends) if nm in (a, b)]
            nbrs = [xy[b if a == nm else a] for a, b in (edge_ends[k] for k in adj)]
            corners.append((xy[nm], adj, nbrs))
    return edges, corners


@dataclass(frozen=True)
class _Scene:
    """The part and the fixture as arrays, for the vectorised contact search.

    Part (V vertices, edge j from vertex j to j+1): ``body``, ``q0``, ``re`` (unit direction),
    ``m`` (inward unit normal), ``plen``. Fixture edges (E): ``p0``, ``e``, ``n`` (free-space
    normal), ``flen``, ``lo``, ``hi`` (the interior window ``-lo < s < flen + hi``, see
    :func:`_fixture`). Convex corners (C), padded to two edges and two neighbours each: ``c``,
    ``cn``, ``ce`` (adjacent edges' normals and directions), ``cstart`` (the edge starts at the
    corner), ``cmask``, ``cnb`` (neighbour vertices). ``gap``, ``pen``: the contact tolerance and the
    deepest penetration that still counts (``_GAP``, ``_PEN`` times ``length_scale``). Every array has a
    leading geometry axis: 1 (one geometry for every trial, broadcast) or one row per trial
    (:func:`_scenes`, ``simulate --tolerances``).
    """

    body: np.ndarray
    q0: np.ndarray
    re: np.ndarray
    m: np.ndarray
    plen: np.ndarray
    p0: np.ndarray
    e: np.ndarray
    n: np.ndarray
    flen: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    c: np.ndarray
    cn: np.ndarray
    ce: np.ndarray
    cstart: np.ndarray
    cmask: np.ndarray
    cnb: np.ndarray
    conflicts: np.ndarray  # (n, 2) candidate indices that cannot both be contacts (:func:`_conflicts`)
    feature: np.ndarray  # (n_candidates,) the fixture feature of each candidate: edge e, or E + corner c
    gap: float = _GAP
    pen: float = _PEN


def _scene(spec: Spec) -> _Scene:
    """Arrays of :class:`_Scene` from the spec (via :func:`_fixture`)."""
    edges, corners = _fixture(spec)
    body = np.array([spec.part_vertices[k] for k in spec.part_order], float)
    q1 = np.roll(body, -1, axis=0)
    plen = np.linalg.norm(q1 - body, axis=1)
    re = (q1 - body) / plen[:, None]
    m = np.stack([-re[:, 1], re[:, 0]], axis=1) * spec.orientation()
    p0, e, n, flen, lo, hi = (np.array(x, float) for x in zip(*edges))
    nc = len(corners)
    cn, ce, cnb = np.zeros((nc, 2, 2)), np.zeros((nc, 2, 2)), np.zeros((nc, 2, 2))
    cstart, cmask = np.zeros((nc, 2), bool), np.zeros((nc, 2), bool)
    for i, (c, adj, nbrs) in enumerate(corners):
        for k, (j, d) in enumerate(zip(adj, nbrs)):
            cn[i, k], ce[i, k], cnb[i, k] = n[j], e[j], d
            cstart[i, k], cmask[i, k] = np.array_equal(p0[j], c), True
    c = np.array([x[0] for x in corners], float).reshape(nc, 2)
    conflicts = _conflicts(len(body), len(p0), [adj for _, adj, _ in corners])
    nv, ne = len(body), len(p0)
    feature = np.concatenate([np.repeat(np.arange(ne), nv), np.tile(ne + np.arange(nc), nv),
                              np.tile(ne + np.arange(nc), nv)])
    arrays = (x[None] for x in (body, body.copy(), re, m, plen, p0, e, n, flen, lo, hi, c, cn, ce, cstart, cmask, cnb))
    return _Scene(*arrays, conflicts, feature, _GAP * spec.length_scale, _PEN * spec.length_scale)


_GEOMETRY_FIELDS = ("body", "q0", "re", "m", "plen", "p0", "e", "n", "flen", "lo", "hi", "c", "cn", "ce", "cstart",
                    "cmask", "cnb")


def _scenes(specs: list[Spec]) -> _Scene:
    """One scene whose geometry arrays have a row per spec (a trial's own geometry, ``simulate --tolerances``).

    Args:
        specs (list[Spec]): one spec per trial, the same part and fixture up to where their vertices are.

    Raises:
        ValueError: two geometries whose contact candidates differ (a fixture corner convex in one, not in
            another): the trials cannot share one contact search.
    """
    each = [_scene(s) for s in specs]
    first = each[0]
    for sc in each[1:]:
        if (sc.conflicts.shape != first.conflicts.shape or not np.array_equal(sc.conflicts, first.conflicts)
                or not np.array_equal(sc.feature, first.feature)):
            raise ValueError("the geometries of the tolerance box differ in their convex fixture corners: simulate "
                             "them one geometry at a time")
    return dataclasses.replace(first, **{f: np.concatenate([getattr(sc, f) for sc in each]) for f in _GEOMETRY_FIELDS})


def _rows(sc: _Scene, rows: np.ndarray) -> _Scene:
    """The scene of trials ``rows`` (itself where every trial has the one geometry)."""
    if sc.body.shape[0] == 1:
        return sc
    return dataclasses.replace(sc, **{f: getattr(sc, f)[rows] for f in _GEOMETRY_FIELDS})


def _conflicts(n_vertices: int, n_edges: int, corner_edges: list[list[int]]) -> np.ndarray:
    """Pairs of candidates (flat indices of :func:`_contacts`) that are one vertex-vertex approach.

    A fixture corner C on a part edge E ({e-v}) and a part vertex P on a fixture edge F ({v-e})
    with P an end of E and C an end of F: both can hold only where P is at C (or E lies along F,
    a line contact), so away from that instant one of the two is the contact tolerance seeing the
    other's geometry (the edge E passes within the tolerance of C while P slides along F toward
    C). Holding both at their gaps forced the part to turn about the corner (a part corner
    "perching" at a hole corner); only the closer one is kept.
    """
    out = []
    v_ = n_vertices
    for c, adj in enumerate(corner_edges):
        for j in range(v_):  # part edge j runs from vertex j to vertex j + 1
            i_ev = n_edges * v_ + j * len(corner_edges) + c
            for vert in (j, (j + 1) % v_):
                for f in adj:
                    out.append((i_ev, f * v_ + vert))
    return np.array(out, int).reshape(-1, 2)


def _vertex_vertex_axis(gaps, valid):
    """The separating axis of a vertex-vertex contact: the valid axis of largest gap.

    Two convex wedges touching tip to tip are apart iff one of their four edge lines separates
    them (separating axis theorem); an edge's axis is *valid* where the other wedge lies wholly on
    its free side near the tip. The gap of the contact is the largest valid gap and its normal that
    axis's normal; returns ``(gap, axis index)`` over the last axis, gap ``-inf`` where no axis is
    valid.
    """
    g = np.where(valid, gaps, -np.inf)
    k = np.argmax(g, axis=-1)
    return np.take_along_axis(g, k[..., None], axis=-1)[..., 0], k


def _dot(x, y):
    """``sum(x * y, axis=-1)`` of 2-vectors, as two products and a sum (the same bits, without a reduction)."""
    return x[..., 0] * y[..., 0] + x[..., 1] * y[..., 1]


def _contacts(sc: _Scene, pose):
    """Active contacts per trial: arrays ``(gap, wn, wt, push)`` over all candidates, ``(T, n)``.

    Three kinds, in this order: a part vertex on a fixture edge's interior ({v-e}; E x V), a fixture
    corner on a part edge's interior ({e-v}; V x C), and a part vertex at a fixture corner (V x C;
    the limiting case of both), whose normal is the separating axis of :func:`_vertex_vertex_axis`.
    Inactive candidates have gap ``inf`` and zero ``wn, wt, push``. ``push`` is the force direction
    on the part (world). The gaps of every candidate are computed for all trials; the axis test of
    a vertex at a corner only where the vertex is within reach of the corner, and the wrenches only
    for the active candidates (a few per trial among dozens).
    """
    p, th = pose[:, :2], pose[:, 2]
    gp_, pen = sc.gap, sc.pen
    T, V, C, E = len(th), sc.body.shape[1], sc.c.shape[1], sc.p0.shape[1]
    geo = np.zeros(T, int) if sc.body.shape[0] == 1 else np.arange(T)  # each trial's row of the geometry arrays
    t1 = th[:, None]
    cth, sth = np.cos(th), np.sin(th)
    world = p[:, None, :] + rot(t1, sc.body)  # (T, V, 2)
    # part vertex on fixture edge: (T, E, V)
    rel = world[:, None] - sc.p0[:, :, None]
    s_ve = _dot(rel, sc.e[:, :, None])
    g = _dot(rel, sc.n[:, :, None])
    ok = (s_ve > -sc.lo[:, :, None]) & (s_ve < (sc.flen + sc.hi)[:, :, None]) & (g <= gp_) & (g >= -pen)
    g_ve = np.where(ok, g, np.inf)
    # fixture corner on part edge: (T, V, C)
    vb = rot_t(t1, sc.c - p[:, None])  # corners in the body frame, (T, C, 2)
    rel = vb[:, None] - sc.q0[:, :, None]
    sev = _dot(rel, sc.re[:, :, None])
    g = -_dot(rel, sc.m[:, :, None])  # distance of the corner outside the edge
    ok = (sev > gp_) & (sev < sc.plen[:, :, None] - gp_) & (g <= gp_) & (g >= -pen)
    g_ev = np.where(ok, g, np.inf)
    # part vertex at fixture corner: (T, V, C), four candidate axes each, where within reach
    d = world[:, :, None] - sc.c[:, None]  # (T, V, C, 2)
    near = np.sqrt(_dot(d, d)) <= gp_ + pen
    near &= (np.roll(sev, 1, axis=1) >= (np.roll(sc.plen, 1, axis=1) - gp_)[:, :, None]) & (sev <= gp_)
    g_vv = np.full((T, V, C), np.inf)
    vv_t, vv_v, vv_c = np.nonzero(near)
    vv_fw = np.zeros((vv_t.size, 2))
    vv_tw = np.zeros((vv_t.size, 2))
    if vv_t.size:
        dk = d[vv_t, vv_v, vv_c][:, None, :]  # (n, 1, 2) against the corner's two edges
        vg = geo[vv_t]
        cn, ce, cmask = sc.cn[vg, vv_c], sc.ce[vg, vv_c], sc.cmask[vg, vv_c]  # (n, 2, 2), (n, 2, 2), (n, 2)
        gf = _dot(dk, cn)  # (n, 2)
        wv = world[vv_t, vv_v]
        nbr = [world[vv_t, (vv_v - 1) % V], world[vv_t, (vv_v + 1) % V]]  # the vertex's neighbours
        vf = cmask & np.all([_dot((q - wv)[:, None], cn) >= -1e-12 for q in nbr], axis=0)
        along = _dot(dk, ce)
        beyond = np.where(sc.cstart[vg, vv_c], along <= gp_, along >= -gp_) | ~cmask
        inside = np.all(beyond, axis=-1)
        ct, st_ = cth[vv_t][:, None], sth[vv_t][:, None]

        def world_dir(x):  # body directions of the part to world, per near triple
            return np.stack([ct * x[..., 0] - st_ * x[..., 1], st_ * x[..., 0] + ct * x[..., 1]], axis=-1)

        m_edges = np.stack([sc.m[vg, (vv_v - 1) % V], sc.m[vg, vv_v]], axis=1)  # (n, 2 edges, 2)
        o = -world_dir(m_edges)  # outward normals of the vertex's two edges, world
        gp = -_dot(dk, o)  # (n, 2)
        cnb = sc.cnb[vg, vv_c] - sc.c[vg, vv_c][:, None]  # (n, 2 nbrs, 2)
        vp = np.all(np.where(cmask[:, None, :], _dot(cnb[:, None, :, :], o[:, :, None, :]) >= -1e-12, True), axis=-1)
        gap, k = _vertex_vertex_axis(np.concatenate([gf, gp], -1), np.concatenate([vf, vp], -1))
        normals = np.concatenate([cn, -o], axis=1)  # force directions, (n, 4, 2)
        re_v = np.stack([sc.re[vg, (vv_v - 1) % V], sc.re[vg, vv_v]], axis=1)
        tangents = np.concatenate([ce, world_dir(re_v)], axis=1)
        rows = np.arange(vv_t.size)
        vv_fw, vv_tw = normals[rows, k], tangents[rows, k]
        ok = inside & (gap <= gp_) & (gap >= -pen)
        g_vv[vv_t, vv_v, vv_c] = np.where(ok, gap, np.inf)
    gap = np.concatenate([g_ve.reshape(T, -1), g_ev.reshape(T, -1), g_vv.reshape(T, -1)], axis=1)
    if sc.conflicts.size:  # all pairs judged on the gaps found, then the losers dropped together
        gi, gj = gap[:, sc.conflicts[:, 0]], gap[:, sc.conflicts[:, 1]]
        both = np.isfinite(gi) & np.isfinite(gj)
        if both.any():
            drop = np.zeros(gap.shape, bool)
            np.logical_or.at(drop, (slice(None), sc.conflicts[:, 0]), both & (gi > gj))
            np.logical_or.at(drop, (slice(None), sc.conflicts[:, 1]), both & (gi <= gj))
            gap = np.where(drop, np.inf, gap)
    # wrenches of the active candidates only
    n_all = gap.shape[1]
    wn, wt, push = np.zeros((T, n_all, 3)), np.zeros((T, n_all, 3)), np.zeros((T, n_all, 2))
    at, ak = np.nonzero(np.isfinite(gap))

    def to_body(rows, x):  # world directions to the body frame of trials ``rows`` (as geometry.rot_t)
        c, s_ = cth[rows], sth[rows]
        return np.stack([c * x[:, 0] + s_ * x[:, 1], -s_ * x[:, 0] + c * x[:, 1]], axis=-1)

    def to_world(rows, x):  # body directions to the world (as geometry.rot)
        c, s_ = cth[rows], sth[rows]
        return np.stack([c * x[:, 0] - s_ * x[:, 1], s_ * x[:, 0] + c * x[:, 1]], axis=-1)

    r, fn, ft, pw = (np.zeros((at.size, 2)) for _ in range(4))
    sel = ak < E * V  # vertex iv on fixture edge ie
    ie, iv = np.divmod(ak[sel], V)
    ga = geo[at[sel]]
    r[sel], fn[sel], pw[sel] = sc.body[ga, iv], to_body(at[sel], sc.n[ga, ie]), sc.n[ga, ie]
    ft[sel] = to_body(at[sel], sc.e[ga, ie])
    sel = (ak >= E * V) & (ak < E * V + V * C)  # fixture corner c on part edge j
    j, c = np.divmod(ak[sel] - E * V, C)
    ga = geo[at[sel]]
    r[sel] = sc.q0[ga, j] + sev[at[sel], j, c][:, None] * sc.re[ga, j]
    fn[sel], ft[sel], pw[sel] = sc.m[ga, j], sc.re[ga, j], to_world(at[sel], sc.m[ga, j])
    sel = ak >= E * V + V * C  # vertex vi at fixture corner c
    if sel.any():
        vi, c = np.divmod(ak[sel] - E * V - V * C, C)
        lookup = {key: i for i, key in enumerate(zip(vv_t.tolist(), vv_v.tolist(), vv_c.tolist()))}
        k = np.array([lookup[key] for key in zip(at[sel].tolist(), vi.tolist(), c.tolist())], int)
        r[sel], fn[sel], ft[sel], pw[sel] = (sc.body[geo[at[sel]], vi], to_body(at[sel], vv_fw[k]),
                                             to_body(at[sel], vv_tw[k]), vv_fw[k])
    wn[at, ak], wt[at, ak], push[at, ak] = unit_wrench(r, fn), unit_wrench(r, ft), pw
    return gap, wn, wt, push


def initial_poses(spec: Spec, initial: InitialSet, trials: int, seed: int) -> np.ndarray:
    """The start poses of a seeded run: tilt then lateral offset, uniform in the initial set's ranges.

    Both engines (this one and :mod:`admsel.mujoco_engine`) start from these.
    """
    rng = np.random.default_rng(seed)
    theta0 = rng.uniform(*initial.theta, trials)
    x0 = rng.uniform(*initial.lateral, trials)
    return start_poses(spec, initial, theta0, x0)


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


def simulate(spec: Spec, a: np.ndarray, mu: float, trials: int = 100, seed: int = 0, depth_cut: float | None = None,
             step: float | None = None, max_steps: int = 4000, record: int = 3, init: np.ndarray | None = None,
             initial: InitialSet | None = None, mu_spread: bool = False,
             feature_mu: np.ndarray | None = None, jam_policy: str = "any", history=None, geometry=None) -> dict:
    """Run ``trials`` insertions at friction ``mu``; returns outcome counts and a few trajectories.

    The initial poses are drawn from ``initial`` (default: the spec's initial set,
    :func:`admsel.insertion.initial_set`): tilt and lateral offset uniform in their ranges, the
    lowest point ``height`` above the fixture. ``init`` (trials x 3: x, y, theta) replaces them (used
    to replay a trial). ``mu_spread``: every fixture edge and corner has its own friction
    coefficient in each trial, uniform in ``[0, mu]`` (drawn from a second stream of the seed, so
    the poses are the same). A trial succeeds when the part's lowest point is ``depth_cut``
    (default: the spec's ``enumeration.cut_off``, else 0.3 ``length_scale``) above the fixture's
    lowest point. ``step``: the integration step, a time (default: that of moving 0.004
    ``length_scale`` at the scaled nominal speed ``|(vx, vy, omega L)|``; 0.004 for the paper's peg).
    Every tolerance is a multiple of ``length_scale``.
    The worst failure (the failed trial that tilted most) is replayed and its trajectory returned.
    ``feature_mu`` (trials x features): the frictions of each trial's fixture edges then corners
    (used to replay a trial of a ``mu_spread`` run). ``jam_policy``: ``any`` (a consistent jam ends
    the trial, also where a sliding or free motion is consistent too: the rigid model is ambiguous
    there and a guarantee must count the jam) or ``if_no_slide`` (a jam ends it only where no other
    motion is consistent). Every step's contact wrench ``w = A^-1 (v - v0)`` (a jam: ``-A^-1 v0``) is
    recorded: ``peak_force`` gives percentiles over the trials of each trial's largest force.
    ``history`` (trial indices): also record every step of those trials, returned under
    ``history`` (:class:`admsel.history.History`, at ``t = k * step``; not a report key).
    ``geometry`` (one tuple of ``(dx, dy)`` offsets per ``tolerances`` entry, per trial): each trial runs
    at its own geometry of the spec's tolerance box (:func:`admsel.tolerances.at`; the contact search
    holds every trial's fixture and part, :func:`_scenes`); the start poses and ``depth_cut`` stay those
    of the spec as written.
    """
    if jam_policy not in JAM_POLICIES:
        raise ValueError(f"jam_policy {jam_policy!r}: expected one of {', '.join(JAM_POLICIES)}")

    if geometry is None:
        sc, specs = _scene(spec), None
    else:
        specs = [at(spec, o) for o in geometry]
        sc = _scenes(specs)
    ell = spec.length_scale
    if depth_cut is None:
        depth_cut = spec.enumeration.cut_off if spec.enumeration is not None else _DEPTH_CUT * ell
    if step is None:
        step = _STEP * ell / float(np.linalg.norm([spec.v0[0], spec.v0[1], spec.v0[2] * ell]))
    bottom = (float(np.array(list(spec.fixture_vertices.values()))[:, 1].min()) if specs is None else
              np.array([min(v[1] for v in s.fixture_vertices.values()) for s in specs]))
    if init is None:
        initial = initial or initial_set(spec)
        pose = initial_poses(spec, initial, trials, seed)
    else:
        pose = np.array(init, float)
    trials = pose.shape[0]
    if specs is not None and len(specs) != trials:
        raise ValueError(f"geometry: {len(specs)} geometries for {trials} trials")
    pose0 = pose.copy()
    n_feat = sc.p0.shape[1] + sc.c.shape[1]
    if feature_mu is None:
        feature_mu = (np.random.default_rng([seed, 1]).uniform(0.0, mu, (trials, n_feat)) if mu_spread
                      else np.full((trials, n_feat), float(mu)))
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
    force_traj = [[0.0] for _ in range(min(record, trials))]
    peak = np.zeros(trials)
    pref1 = ("free", "slide+", "slide-", "stick")
    pref2 = ("free/free", "free/slide+", "free/slide-", "free/stick", "slide+/free", "slide-/free", "stick/free",
             "slide+/slide+", "slide+/slide-", "slide-/slide+", "slide-/slide-")
    rec = Recorder(trials, history) if history is not None else None
    if rec is not None:
        rec.add(np.arange(trials), 0.0, pose, np.isfinite(_contacts(sc, pose)[0]).sum(axis=1), np.zeros(trials))
    for n_step in range(max_steps):
        live = np.flatnonzero(outcome == "")
        if live.size == 0:
            break
        pz = pose[live]
        max_tilt[live] = np.maximum(max_tilt[live], np.abs(pz[:, 2]))  # also the pose that ends a trial
        world = pz[:, None, :2] + rot(pz[:, 2][:, None], _rows(sc, live).body)
        low = world[..., 1].min(axis=1)
        done = low <= (bottom if specs is None else bottom[live]) + depth_cut
        if done.any():
            outcome[live[done]] = np.where(seated_each(spec, specs, live[done], world[done], depth_cut), "success",
                                           "missed")
        tilt = np.abs(pz[:, 2]) > np.radians(30)
        outcome[live[tilt & ~done]] = "tilted"
        live = live[~done & ~tilt]
        if live.size == 0:
            continue
        pz = pose[live]
        # error measure: the largest distance of a feature point from its mated location
        wpts = pz[:, None, :2] + rot(pz[:, 2][:, None], feats[None])
        err = np.max(np.linalg.norm(wpts - feats[None], axis=-1), axis=1)
        err_grew[live] |= err > err_max[live] + _ERR_TOL * ell
        err_max[live] = np.minimum(err_max[live], err)
        gaps, wn, wt, push = _contacts(_rows(sc, live), pz)
        order = np.argsort(gaps, axis=1)
        n_act = np.sum(np.isfinite(gaps), axis=1)
        crowded[live] += n_act > 2
        v = np.tile(v0, (live.size, 1))
        jam = np.zeros(live.size, bool)
        nosol = np.zeros(live.size, bool)
        idx1 = np.flatnonzero(n_act == 1)
        if idx1.size:
            k = order[idx1, 0]
            modes = one_point_modes(a, v0, wn[idx1, k], wt[idx1, k], feature_mu[live[idx1], sc.feature[k]])
            ch, vv = _pick(modes, pref1)
            v[idx1] = vv
            nosol[idx1] = ch < 0
        idx2 = np.flatnonzero(n_act >= 2)
        if idx2.size:
            k1, k2 = order[idx2, 0], order[idx2, 1]
            m1, m2 = feature_mu[live[idx2], sc.feature[k1]], feature_mu[live[idx2], sc.feature[k2]]
            modes = two_point_modes(a, v0, wn[idx2, k1], wt[idx2, k1], wn[idx2, k2], wt[idx2, k2], m1, m2)
            ch, vv = _pick(modes, pref2)
            jam_ok = modes[-1][1]
            if jam_policy == "if_no_slide":
                jam_ok = jam_ok & (ch < 0)
            v[idx2] = vv
            jam[idx2] = jam_ok
            nosol[idx2] = (ch < 0) & ~jam_ok
        w = np.linalg.solve(a, (np.where(jam[:, None], 0.0, v) - v0).T).T  # the contact wrench
        force = np.where(nosol & ~jam, 0.0, np.hypot(w[:, 0], w[:, 1]))
        peak[live] = np.maximum(peak[live], force)
        for i in range(len(force_traj)):
            hit = np.flatnonzero(live == i)
            if hit.size:
                force_traj[i].append(float(force[hit[0]]))
        outcome[live[jam]] = "jam"
        outcome[live[nosol & ~jam]] = "no_solution"
        move = ~jam & ~nosol
        vel = np.concatenate([rot(pz[:, 2], v[:, :2]), v[:, 2:3]], axis=1)
        pose[live[move]] += step * vel[move]
        # push out of penetration along the active contacts' normals
        gaps2, _, _, push2 = _contacts(_rows(sc, live), pose[live])
        pen = np.where(np.isfinite(gaps2) & (gaps2 < 0), -gaps2, 0.0)
        pose[live, :2] += np.einsum("tc,tcj->tj", pen, push2)
        if rec is not None:
            rec.add(live, (n_step + 1) * step, pose[live], np.isfinite(gaps2).sum(axis=1), force)
        y = pose[live, 1]
        improved = y < best_y[live] - _PROGRESS * ell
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
    out = {"trials": trials, "seed": seed, "mu": mu, "mu_spread": bool(mu_spread),
           "success_rate": counts["success"] / trials,
           "failures": {k: v for k, v in counts.items() if k != "success" and v},
           "error_grew": int(np.sum(err_grew)),
           "left_theta_box": int(np.sum(left)),
           "failures_after_leaving_theta_box": int(np.sum(left & (outcome != "success"))),
           "max_tilt_deg": float(np.degrees(max_tilt.max())),
           "trials_with_more_than_two_contacts": int(np.sum(crowded > 0)),
           "outcomes": outcome.tolist(),
           "worst": _worst(spec, a, mu, pose0, fail, max_tilt, outcome, depth_cut, step, max_steps, init,
                           feature_mu, jam_policy, geometry),
           "trajectories": traj, "jam_policy": jam_policy,
           "peak_force": {"per": "w = A^-1 (v - v0) for the A simulated and the spec's v0 (scale A by c: forces / c)",
                          **{f"p{q}": float(np.percentile(peak, q)) for q in (50, 90, 99)},
                          "max": float(peak.max())},
           "force_trajectories": force_traj}
    if init is None:
        out["initial_set"] = initial.as_dict()
    if rec is not None:
        out["history"] = rec.done(outcome, "quasi-static")
    return out


def _worst(spec, a, mu, pose0, fail, max_tilt, outcome, depth_cut, step, max_steps, init, feature_mu, jam_policy,
           geometry=None):
    """Replay the failed trial with the largest tilt (at its own geometry) and return its trajectory."""
    if not fail.size or init is not None:
        return None
    k = int(fail[np.argmax(max_tilt[fail])])
    rep = simulate(spec, a, mu, depth_cut=depth_cut, step=step, max_steps=max_steps, record=1,
                   init=pose0[k:k + 1], feature_mu=feature_mu[k:k + 1], jam_policy=jam_policy,
                   geometry=None if geometry is None else [geometry[k]])
    return {"trial": k, "outcome": str(outcome[k]), "max_tilt_deg": float(np.degrees(max_tilt[k])),
            "initial_pose": pose0[k].tolist(), "trajectory": rep["trajectories"][0]}
