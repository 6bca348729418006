"""Grip offsets: the instant certificate over a box of part offsets in the gripper, by a change of frame.

A *grip* tolerance group translates every part vertex by ``o = (dx, dy)`` in the body frame: the part
sits offset in the gripper, whose frame the law ``v = v0 + A w`` is written in. Nothing changes in the
world but where the body frame sits on the part. In the part's nominal frame (origin at the gripper
point ``o``, same axes) twists and wrenches are ``v' = T v`` and ``w' = T^-T w`` with::

    T(o) = [[1, 0, -dy],
            [0, 1,  dx],
            [0, 0,   1]]

so the law is ``v' = T v0 + A'(o) w'``, ``A'(o) = T(o) A T(o)^T``, and ``T v0 = v0`` when ``v0`` has no
rotation (:func:`admsel.tolerances.certificate_scope` refuses a grip group with ``v0[2] != 0``). The
part, the fixture, the contacts, the states' configurations ``(theta, delta)``, the error vectors
and the mated locations are those of the nominal drawing in that frame, so every certificate row
at the offset ``o`` is the nominal row with ``a`` replaced by ``a'(o) = P(o) a`` (:func:`lin_map`).
The entries of ``P`` are polynomials of degree at most 2 in ``o``, so a row linear in ``a`` is of
degree 2 in each offset coordinate and a row quadratic in ``a`` of degree 4. Their tensor Bernstein
coefficients over the grip box (:func:`grip_blocks`), each again a row over the monomials
``z(A, mu)`` of :mod:`admsel.rows`, bound it: if they are all negative, the row is negative at every
offset of the box (the Bernstein enclosure), a sound certificate for the whole box. docs/conditions.md section
8.1 has the argument.
"""

from __future__ import annotations

import dataclasses
from itertools import product

import numpy as np

from admsel import bernstein as bz
from admsel.rows import N_LIN, PAIRS, K, SL_A, SL_AA, SL_MU2AA, SL_MUA, SL_MUAA, SYM, RowBlock, block, mesh
from admsel.spec import Spec, Tolerance

__all__ = ["NOJAM_SPLITS", "frame_spec", "grip_blocks", "grip_corners", "grip_entries", "grip_generators",
           "grip_offset", "grip_sub_boxes", "is_grip", "lin_map", "twist_map", "z_map"]


def is_grip(spec: Spec, t: Tolerance) -> bool:
    """Whether a tolerance entry is a grip offset: a part group holding every part vertex.

    Args:
        spec (Spec): the spec.
        t (Tolerance): one of its ``tolerances`` entries.

    Returns:
        True for a part group of every part vertex (the part translated rigidly in the gripper).
    """
    return t.body == "part" and set(t.vertices) == set(spec.part_vertices)


def grip_entries(spec: Spec) -> list[int]:
    """The indices of the spec's grip entries (:func:`is_grip`) with a non-zero range.

    Args:
        spec (Spec): the spec.

    Returns:
        Their indices in ``spec.tolerances``.
    """
    return [i for i, t in enumerate(spec.tolerances) if is_grip(spec, t) and (t.dx != (0.0, 0.0) or
                                                                               t.dy != (0.0, 0.0))]


def frame_spec(spec: Spec) -> Spec:
    """The spec in the part's frame: its grip entries' ranges zeroed, the fixture groups kept.

    What every row, state and geometric bound of a grip box is built on (module docstring): the
    grip offset then enters only through ``A -> T(o) A T(o)^T``.

    Args:
        spec (Spec): the spec.

    Returns:
        The spec with each grip entry at ``dx = dy = [0, 0]`` (itself without one).
    """
    grips = grip_entries(spec)
    if not grips:
        return spec
    return dataclasses.replace(spec, tolerances=tuple(dataclasses.replace(t, dx=(0.0, 0.0), dy=(0.0, 0.0))
                                                      if i in grips else t for i, t in enumerate(spec.tolerances)))


def grip_offset(spec: Spec, offsets) -> tuple[float, float]:
    """The grip offset of one geometry of the box: its grip entry's ``(dx, dy)``, ``(0, 0)`` without one.

    Args:
        spec (Spec): the spec.
        offsets (Sequence[tuple[float, float]]): one ``(dx, dy)`` per ``tolerances`` entry.

    Returns:
        The offset of the part in the gripper.
    """
    grips = grip_entries(spec)
    return tuple(float(v) for v in offsets[grips[0]]) if grips else (0.0, 0.0)


NOJAM_SPLITS = 4
"""Pieces per non-zero grip range of each no-jam piece (:func:`grip_generators`): the cone of a sub-box's corners
is narrower than the whole box's (problems/peg-grip.yaml under ``--guarantee insertion``: mu_M 0.6501 with the box
whole, 0.6567 cut into 4)."""


def grip_corners(spec: Spec) -> list[tuple[float, float]]:
    """The corners of the grip box (``(dx, dy)``, ``[(0, 0)]`` without a grip entry).

    Args:
        spec (Spec): the spec.

    Returns:
        Up to four offsets, lo first.
    """
    return grip_sub_boxes(spec, 1)[0]


def grip_sub_boxes(spec: Spec, splits: int = NOJAM_SPLITS) -> list[list[tuple[float, float]]]:
    """The grip box cut into ``splits`` equal pieces along each non-zero range: each sub-box's corners.

    Args:
        spec (Spec): the spec.
        splits (int): pieces per non-zero range.

    Returns:
        One list of corners (:func:`grip_corners` order) per sub-box; ``[[(0, 0)]]`` without a grip entry.
    """
    grips = grip_entries(spec)
    if not grips:
        return [[(0.0, 0.0)]]
    t = spec.tolerances[grips[0]]
    cuts = [list(zip(e[:-1], e[1:])) if r[0] != r[1] else [(r[0], r[0])]
            for r in (t.dx, t.dy) for e in [np.linspace(r[0], r[1], splits + 1)]]
    return [[(float(x), float(y)) for x in sorted(set(bx)) for y in sorted(set(by))]
            for bx in cuts[0] for by in cuts[1]]


def grip_generators(spec: Spec, gens: np.ndarray, corners: list[tuple[float, float]] | None = None) -> np.ndarray:
    """Cone generators of the part's frame as the gripper's, at every corner of (a sub-box of) the grip box.

    A jam at the offset ``o`` is a wrench ``w'`` of the part's cone with ``v0 + T A T^T w' = 0``, i.e.
    (``T^-1 v0 = v0``) ``v0 + A (T^T w') = 0``: the gripper's cone is generated by ``T(o)^T g`` for the
    part's generators ``g``. Those are affine in ``o``, so every wrench of the cone at any offset of
    a box is a non-negative combination of the generators at its corners, and one Farkas certificate
    against all of them excludes a jam over that box (a no-jam piece per :func:`grip_sub_boxes`).

    Args:
        spec (Spec): the spec.
        gens (np.ndarray): ``(n, 3, 2)`` generators of the part's frame (base and friction slope).
        corners (list[tuple[float, float]] | None): the box's corners (default the whole grip box's).

    Returns:
        ``(n * corners, 3, 2)``: the generators at every corner.
    """
    return np.concatenate([np.einsum("ji,njk->nik", twist_map(o), gens) for o in (corners or grip_corners(spec))])


def twist_map(o) -> np.ndarray:
    """``T(o)``: a twist about the gripper's origin -> the same twist about the part's origin ``o`` (gripper frame).

    Args:
        o (Sequence[float]): the part's offset ``(dx, dy)`` in the gripper.

    Returns:
        The 3x3 matrix (wrenches map by ``T^-T``; an admittance by ``A -> T A T^T``).
    """
    return np.array([[1.0, 0.0, -float(o[1])], [0.0, 1.0, float(o[0])], [0.0, 0.0, 1.0]])


def lin_map(o) -> np.ndarray:
    """``P(o)``: ``a(T A T^T) = P(o) a(A)`` for ``a = (A11, A22, A33, A12, A13, A23)``.

    Args:
        o (Sequence[float]): the offset ``(dx, dy)``.

    Returns:
        The 6x6 matrix; its entries are polynomials of degree at most 2 in ``o``.
    """
    t = twist_map(o)
    p = np.zeros((N_LIN, N_LIN))
    for col, (k, l) in enumerate(SYM):
        e = np.zeros((3, 3))
        e[k, l] = e[l, k] = 1.0  # the symmetric unit matrix of a_col
        m = t @ e @ t.T
        p[:, col] = [m[i, j] for i, j in SYM]
    return p


def z_map(o) -> np.ndarray:
    """``M(o)``: ``z(T A T^T, mu) = M(o) z(A, mu)`` for the monomial vector ``z`` of :mod:`admsel.rows`.

    Args:
        o (Sequence[float]): the offset ``(dx, dy)``.

    Returns:
        The 75x75 matrix: ``P(o)`` on the ``a`` and ``mu a`` parts, the map of the products ``a_i a_j`` on
        the three quadratic parts.
    """
    p = lin_map(o)
    q = np.zeros((len(PAIRS), len(PAIRS)))
    for r, (i, j) in enumerate(PAIRS):  # a'_i a'_j = sum_{k,l} p_ik p_jl a_k a_l
        for k in range(N_LIN):
            for m in range(N_LIN):
                c = p[i, k] * p[j, m]
                if c:
                    q[r, PAIRS.index((min(k, m), max(k, m)))] += c
    z = np.zeros((K, K))
    for sl in (SL_A, SL_MUA):
        z[sl, sl] = p
    for sl in (SL_AA, SL_MUAA, SL_MU2AA):
        z[sl, sl] = q
    return z


def _axes(spec: Spec, entry: int, degree: int) -> tuple[list, list[int]]:
    """The Bernstein axes of a grip entry's non-zero ranges (``dx``, ``dy``) and which coordinate each is."""
    t = spec.tolerances[entry]
    axes, which = [], []
    for k, r in enumerate((t.dx, t.dy)):
        if r[0] != r[1]:
            axes.append(bz.PolyAxis(r[0], r[1], degree))
            which.append(k)
    return axes, which


def grip_blocks(spec: Spec, blocks: list[RowBlock], entry: int, col_scale: np.ndarray) -> list[RowBlock]:
    """Every row of ``blocks`` (rows of the part's nominal frame) as its Bernstein coefficients over a grip box.

    A row ``c . z(A', mu)`` with ``A' = T(o) A T(o)^T`` is ``c M(o) . z(A, mu)`` (:func:`z_map`), a polynomial in
    ``o`` of degree 2 per coordinate (a row linear in ``a``) or 4 (quadratic). Its tensor Bernstein coefficients
    over the entry's ranges, rows over the same ``z``, bound it: all negative, it is negative for every ``o`` in the
    box. Labels gain the Bernstein index in their sub-box field (``t0d0`` -> ``t0d0o:b2``).

    Args:
        spec (Spec): the spec with the grip entry.
        blocks (list[RowBlock]): the rows at the part's nominal frame (the entry's offset 0).
        entry (int): the index of the grip entry in ``spec.tolerances``.
        col_scale (np.ndarray): the monomial scales of :func:`admsel.units.monomial_scales` (rows are rescaled).

    Returns:
        One block per input block, of the same family and state.
    """
    out = []
    cache: dict[int, tuple] = {}
    for b in blocks:
        c = b.coeffs * b.scale[:, None]
        quadratic = bool(np.any(c[:, SL_AA.start:]))
        deg = 4 if quadratic else 2
        if deg not in cache:
            axes, which = _axes(spec, entry, deg)
            grids = mesh(axes)
            pts = np.zeros(grids[0].shape + (2,))
            for g, k in zip(grids, which):
                pts[..., k] = g
            maps = np.array([z_map(o) for o in pts.reshape(-1, 2)]).reshape(grids[0].shape + (K, K))
            labs = [",".join(x) for x in product(*[ax.labels() for ax in axes])]  # the C order of the mesh
            cache[deg] = (axes, maps, labs)
        axes, maps, labs = cache[deg]
        vals = np.einsum("rk,...kl->...rl", c, maps)  # each row at every node of the grip box
        bern = bz.certificate(vals, axes).reshape(-1, c.shape[0], K)
        rows, labels = [], []
        for j, lab in enumerate(labs):
            rows.append(bern[j])
            for x in b.labels:
                f = x.split("|")
                f[3] += f"o:{lab}"
                labels.append("|".join(f))
        out.append(block(b.family, b.state, rows, labels, col_scale))
    return out
