"""Boxes: reachable sets sampled on lines, their changes bisected, cut into components and theta slabs, rounded.

The sampling and its constants are described in :mod:`admsel.enumerate`'s docstring.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from admsel.enumerate.problem import EnumerationProblem, Feature
from admsel.enumerate.reach import Context, admissible, one_point_reachable, slide_direction, speed_tol, two_point_state

N_THETA, N_DELTA, N_THETA_2, N_ALONG = 81, 81, 1601, 401
BISECT_STEPS = 32
FILL_MIN, MAX_SLABS = 0.9, 4
SNAP = 1e-3  # rounding: a bound within SNAP * round of a multiple of round snaps to it
MIN_EXTENT = 1e-6  # a state whose theta range (rad) or every delta range (relative) is shorter is dropped
MIN_WIDTH = 1e-4  # a delta interval of a row narrower than this (relative to the length) is a tolerance artefact:
# a vertex pinned at an edge's end shows as a sliver ~ reach.PENETRATION_TOL / |theta - theta_aligned| wide, so
# PENETRATION_TOL / MIN_WIDTH (1e-7 rad) must stay below the rounding's snap (SNAP * round degrees)


# --------------------------------------------------------------------------------------------
# Intervals along a line


def bisect_changes(pred, x: np.ndarray, ok: np.ndarray) -> list[tuple[float, float]]:
    """Intervals where ``pred`` holds along the sorted samples x (ok = pred(x)), ends bisected.

    ``pred`` maps an array of x to booleans. Every change of ok between neighbours is located by
    BISECT_STEPS halvings (all at once); the reachable side's end is kept.
    """
    ch = np.nonzero(ok[1:] != ok[:-1])[0]
    lo, hi = x[ch].copy(), x[ch + 1].copy()
    inside_lo = ok[ch].copy()
    for _ in range(BISECT_STEPS if ch.size else 0):
        mid = 0.5 * (lo + hi)
        pm = pred(mid)
        move_lo = pm == inside_lo
        lo = np.where(move_lo, mid, lo)
        hi = np.where(move_lo, hi, mid)
    ends = np.where(inside_lo, lo, hi)  # the last reachable point on each change
    out, start = [], (x[0] if ok[0] else None)
    for k, e in zip(inside_lo, ends):
        if not k:  # entering
            start = e
        else:
            out.append((float(start), float(e)))
            start = None
    if start is not None:
        out.append((float(start), float(x[-1])))
    return out


# --------------------------------------------------------------------------------------------
# Boxes


@dataclass(frozen=True)
class Box:
    """A reachable component's box: theta (rad) and one delta interval per contact."""

    theta: tuple[float, float]
    deltas: tuple[tuple[float, float], ...]
    fill: float = 1.0


def one_point_rows(ctx: Context, f: Feature, thetas: np.ndarray, ds: np.ndarray | None = None
                   ) -> list[list[tuple[float, float]]]:
    """For each theta, the reachable delta intervals (ends bisected), without MIN_WIDTH slivers.

    All rows' changes of reachability are bisected together. Tolerances let a contact pinned
    at a feature's end (a vertex on a vertex) show as a sliver of width ~ PENETRATION_TOL /
    sin(theta); such slivers belong to the neighbouring state and are dropped.
    """
    if ds is None:
        ds = np.linspace(0.0, f.length, N_DELTA)
    nt, nd = thetas.size, ds.size
    grid = one_point_reachable(ctx, f, np.repeat(thetas, nd), np.tile(ds, nt)).reshape(nt, nd)
    r, c = np.nonzero(grid[:, 1:] != grid[:, :-1])
    th = thetas[r]
    lo, hi, inside_lo = ds[c].copy(), ds[c + 1].copy(), grid[r, c]
    for _ in range(BISECT_STEPS if r.size else 0):
        mid = 0.5 * (lo + hi)
        move_lo = one_point_reachable(ctx, f, th, mid) == inside_lo
        lo, hi = np.where(move_lo, mid, lo), np.where(move_lo, hi, mid)
    ends = np.where(inside_lo, lo, hi)
    rows: list[list[tuple[float, float]]] = []
    k = 0
    for i in range(nt):
        start = ds[0] if grid[i, 0] else None
        row = []
        while k < r.size and r[k] == i:
            if not inside_lo[k]:
                start = ends[k]
            else:
                row.append((float(start), float(ends[k])))
                start = None
            k += 1
        if start is not None:
            row.append((float(start), float(ds[-1])))
        rows.append([(a, b) for a, b in row if b - a >= MIN_WIDTH * f.length])
    return rows


def components(rows: list[list[tuple[float, float]]]) -> list[list[tuple[int, float, float]]]:
    """Connected components of the row intervals: intervals of neighbouring rows that overlap join."""
    items = [(i, lo, hi) for i, row in enumerate(rows) for lo, hi in row]
    parent = list(range(len(items)))

    def find(k):
        while parent[k] != k:
            parent[k] = parent[parent[k]]
            k = parent[k]
        return k

    for a, (ia, la, ha) in enumerate(items):
        for b, (ib, lb, hb) in enumerate(items):
            if ib == ia + 1 and la <= hb and lb <= ha:
                parent[find(a)] = find(b)
    groups: dict[int, list] = {}
    for k, it in enumerate(items):
        groups.setdefault(find(k), []).append(it)
    return sorted(groups.values(), key=lambda g: (g[0][0], g[0][1]))


def theta_end(ctx: Context, f: Feature, inside: float, outside: float, dlo: float, dhi: float):
    """Bisect the theta end of a one-point component between a reachable and an unreachable row.

    A bare reachable sample is not enough: a contact pinned at the feature's end is reachable far
    beyond the state.

    Returns:
        (tuple[float, list[tuple[float, float]]]): ``(theta, intervals)``, the last theta whose row
            (deltas in [dlo, dhi]) has an interval that is not a MIN_WIDTH sliver, and those intervals.
    """
    ds = np.linspace(dlo, dhi, N_DELTA)
    best = one_point_rows(ctx, f, np.array([inside]), ds)[0]
    for _ in range(BISECT_STEPS):
        mid = 0.5 * (inside + outside)
        row = one_point_rows(ctx, f, np.array([mid]), ds)[0]
        if row:
            inside, best = mid, row
        else:
            outside = mid
    return inside, best


def slab_boxes(rows: list[tuple[float, list[tuple[float, float]]]]) -> list[Box]:
    """One box, or up to MAX_SLABS theta slabs where one box would be less than FILL_MIN full.

    ``rows`` are (theta, intervals) sorted by theta; slab boundaries are rows (shared by both).
    The fewest equal slabs that are each FILL_MIN full; if no split achieves that, the fewest
    whose total area is within 5% of the smallest.
    """
    def box(rs):
        th = [r[0] for r in rs]
        lo = min(a for _, iv in rs for a, _ in iv)
        hi = max(b for _, iv in rs for _, b in iv)
        widths = np.array([sum(b - a for a, b in iv) for _, iv in rs])
        area = np.trapezoid(widths, th) if len(th) > 1 else 0.0
        full = (th[-1] - th[0]) * (hi - lo)
        return Box((th[0], th[-1]), ((lo, hi),), float(area / full) if full > 0 else 1.0)

    splits = [[box(rows)]]
    for k in range(2, MAX_SLABS + 1):
        if len(rows) < 2 * k:
            break
        cuts = np.linspace(0, len(rows) - 1, k + 1).round().astype(int)
        splits.append([box(rows[cuts[j]:cuts[j + 1] + 1]) for j in range(k)])
    areas = [sum((b.theta[1] - b.theta[0]) * (b.deltas[0][1] - b.deltas[0][0]) for b in bs) for bs in splits]
    for bs in splits:  # the fewest slabs that are each FILL_MIN full
        if min(b.fill for b in bs) >= FILL_MIN:
            return bs
    best = min(areas)  # else the fewest slabs within 5% of the smallest total area
    return next(bs for bs, a in zip(splits, areas) if a <= 1.05 * best)


def sign_changes(fun, x: np.ndarray, tol: float) -> list[float]:
    """Where ``fun`` (array -> array) changes sign between the sorted samples x, bisected.

    Samples with ``|fun| <= tol`` count as no sign; a change is between the two nearest samples
    of opposite signs.
    """
    val = fun(x)
    idx = np.nonzero(np.abs(val) > tol)[0]
    out = []
    for i, j in zip(idx[:-1], idx[1:]):
        if np.sign(val[i]) != np.sign(val[j]):
            lo, hi = float(x[i]), float(x[j])
            for _ in range(BISECT_STEPS):
                mid = 0.5 * (lo + hi)
                lo, hi = (mid, hi) if np.sign(fun(np.array([mid]))[0]) == np.sign(val[i]) else (lo, mid)
            out.append(0.5 * (lo + hi))
    return out


def split_rows_at_slide_changes(ctx: Context, f: Feature, rs: list, dlo: float, dhi: float) -> list[list]:
    """Split a component's rows where the contact's sliding direction under v0 changes sign.

    The spec fixes one friction sign per state, so such a component becomes one state per side.
    The sliding direction is evaluated along the middle of each row's delta range.
    """
    th = np.array([t for t, _ in rs])
    mid = np.array([0.5 * (iv[0][0] + iv[-1][1]) for _, iv in rs])
    if th.size < 2:
        return [rs]

    def fun(t):
        return slide_direction(ctx, f, t, np.interp(t, th, mid))

    cuts = sign_changes(fun, th, speed_tol(ctx.pb))
    parts, rest = [], rs
    ds = np.linspace(dlo, dhi, N_DELTA)
    for c in cuts:
        row = one_point_rows(ctx, f, np.array([c]), ds)[0]
        left = [r for r in rest if r[0] < c] + ([(c, row)] if row else [])
        rest = ([(c, row)] if row else []) + [r for r in rest if r[0] > c]
        parts.append(left)
    parts.append(rest)
    return [p for p in parts if len(p) >= 2]


def one_point_boxes(ctx: Context, f: Feature) -> list[Box]:
    """The boxes of every reachable component of a one-point candidate (split where sliding turns)."""
    tm = ctx.pb.theta_max
    thetas = np.linspace(-tm, tm, N_THETA)
    ds = np.tile(np.linspace(0, f.length, N_DELTA), N_THETA)
    if not admissible(ctx, (f,), np.repeat(thetas, N_DELTA), [ds]).any():
        return []  # the cheap tests already exclude every sample: no penetration tests needed
    rows = one_point_rows(ctx, f, thetas)
    out = []
    for comp in components(rows):
        by_row: dict[int, list] = {}
        for i, lo, hi in comp:
            by_row.setdefault(i, []).append((lo, hi))
        idx = sorted(by_row)
        rs = [(float(thetas[i]), by_row[i]) for i in idx]
        dlo = min(lo for _, lo, _ in comp) - 2 * f.length / N_DELTA
        dhi = max(hi for _, _, hi in comp) + 2 * f.length / N_DELTA
        dlo, dhi = max(dlo, 0.0), min(dhi, f.length)
        if idx[0] > 0:
            th, iv = theta_end(ctx, f, thetas[idx[0]], thetas[idx[0] - 1], dlo, dhi)
            if iv:
                rs.insert(0, (th, iv))
        if idx[-1] < N_THETA - 1:
            th, iv = theta_end(ctx, f, thetas[idx[-1]], thetas[idx[-1] + 1], dlo, dhi)
            if iv:
                rs.append((th, iv))
        for part in split_rows_at_slide_changes(ctx, f, rs, dlo, dhi):
            out += slab_boxes(part)
    return out


def two_point_boxes(ctx: Context, f1: Feature, f2: Feature) -> list[Box]:
    """The boxes of every reachable theta interval of a two-point candidate.

    Intervals are split at theta = 0 (a two-point box may not contain it) and where a contact's
    sliding direction under v0 changes sign.
    """
    tm = ctx.pb.theta_max
    thetas = np.linspace(-tm, tm, N_THETA_2)
    ok, _, _ = two_point_state(ctx, f1, f2, thetas)
    if not ok.any():
        return []
    out = []
    tol = speed_tol(ctx.pb)
    for a, b in bisect_changes(lambda th: two_point_state(ctx, f1, f2, th)[0], thetas, ok):
        cuts = [0.0] if a < 0.0 < b else []
        th = np.linspace(a, b, N_ALONG)
        for k, f in enumerate((f1, f2)):
            def fun(t, k=k, f=f):
                return slide_direction(ctx, f, t, two_point_state(ctx, f1, f2, t)[1 + k])

            cuts += [c for c in sign_changes(fun, th, tol) if a < c < b]
        ends = [a] + sorted(cuts) + [b]
        for lo, hi in zip(ends[:-1], ends[1:]):
            if hi - lo <= MIN_EXTENT:
                continue
            th = np.linspace(lo, hi, N_ALONG)
            okk, d1, d2 = two_point_state(ctx, f1, f2, th)
            if not okk.any():
                continue
            out.append(Box((lo, hi), ((float(d1[okk].min()), float(d1[okk].max())),
                                      (float(d2[okk].min()), float(d2[okk].max())))))
    return out


def round_out(lo: float, hi: float, step: float, lo_min: float, hi_max: float,
              unit: float = 1.0) -> tuple[float, float]:
    """``[lo, hi]`` rounded outward to multiples of step, clipped to ``[lo_min, hi_max]``.

    A value within SNAP * step of a multiple snaps to it first: the tolerances of the tests
    (BOUND_TOL, PENETRATION_TOL) move a bound by far less, and a bound such as theta = 0 or a
    cut-off must not be rounded a whole step out because of them. The result is written to 12
    decimals of ``unit`` (the spec's ``length_scale`` for a delta).
    """
    def snap(x):
        k = round(x / step)
        return k * step if abs(x - k * step) <= SNAP * step else x

    lo2 = math.floor(snap(lo) / step + 1e-12) * step
    hi2 = math.ceil(snap(hi) / step - 1e-12) * step
    lo2, hi2 = max(lo2, lo_min), min(hi2, hi_max)
    digits = 12 - math.floor(math.log10(unit))
    return round(lo2, digits), round(hi2, digits)


def rounded(pb: EnumerationProblem, fs: tuple[Feature, ...], box: Box) -> Box:
    """A box rounded outward: theta to ``round`` degrees, deltas to ``round`` times ``length_scale``, within range.

    So the part written in another length unit gets the same boxes in its unit. A two-point theta
    box stays on its side of 0.
    """
    tmd = math.degrees(pb.theta_max)
    lo, hi = round_out(math.degrees(box.theta[0]), math.degrees(box.theta[1]), pb.round_to, -tmd, tmd)
    if len(fs) == 2:
        lo, hi = (max(lo, 0.0), hi) if box.theta[0] >= 0 else (lo, min(hi, 0.0))
    ell = pb.length_scale
    deltas = tuple(round_out(a, b, pb.round_to * ell, 0.0, f.length, ell) for f, (a, b) in zip(fs, box.deltas))
    return Box((math.radians(lo), math.radians(hi)), deltas, box.fill)


def degenerate(box: Box, fs: tuple[Feature, ...]) -> bool:
    """A state of negligible extent, or with a contact pinned at an end of its feature (vertex on vertex)."""
    if box.theta[1] - box.theta[0] <= MIN_EXTENT and len(fs) == 1:
        return True
    for f, (a, b) in zip(fs, box.deltas):
        if b - a <= MIN_EXTENT * f.length and len(fs) == 1:
            return True
        if b <= MIN_EXTENT * f.length or a >= f.length * (1 - MIN_EXTENT):
            return True
    return False
