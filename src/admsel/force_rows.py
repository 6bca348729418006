"""The force limit (``--max-force F``, ``device.max_force``): every contact force of the certified motion <= F.

The figure bounded is the report's ``force_scale`` (:func:`admsel.device.force_scale`): the magnitude of
the contact force on the part, ``|f|`` with ``w = A^-1 (v - v0)`` the total contact wrench, for
``A_normalized`` at unit nominal speed (``v0`` scaled to ``|(vx, vy)| = 1``). The motion bounded is the one
the guarantee certifies: the state's sliding with friction ``lam`` in ``[0, mu_M]`` (two-point
states: ``lam1, lam2`` independently).

**One contact.** ``phi = -(wn . v0) / D`` with ``D = wn^T A w``, ``w = wn + lam wt`` (eq. (6)), so
``f = g / D`` with ``g = -(wn . v0) (n + lam t)`` (``n, t`` the force parts of ``wn, wt``): a
geometric vector, homogenised to degree 1 in A by ``trace(A_s) = 1`` (:func:`trace_form`).

**Two contacts.** Eq. (6) in adjugate form (:func:`admsel.insertion.two_point_phi_forms`) gives
``phi_i det(M) = P_i``, linear in A, so ``f = g / det(M)`` with ``g = P1 (n1 + lam1 t1) + P2 (n2 +
lam2 t2)``, homogenised to degree 2 by ``trace(A)``; ``det(M)`` is the form of (8).

**The certificate.** In both cases ``|f| <= F`` where ``D`` (``det M``) ``> 0`` is ``|g| <= F D``: the
3x3 matrix ``[[F D, g^T], [g, F D I]]`` is positive semidefinite (its Schur complement). That matrix is
affine in each friction coefficient and polynomial in the configuration, so it is a convex
combination (Bernstein basis times the bilinear weights of the friction box, all nonnegative,
summing to 1) of its Bernstein coefficient matrices at the friction corners; a convex combination
of positive semidefinite matrices is positive semidefinite. So it suffices that at every Bernstein
coefficient ``k`` of every sub-box and every friction corner, ``c_k = F D_k > 0`` and ``|g_k| <=
c_k``: a second-order cone in the monomials ``z(A, mu_M)`` (:class:`admsel.rows.ConeBlock`; the NLP
imposes ``|g_k|^2 - c_k^2 + margin c_k <= 0``) and a linear row ``-c_k <= -margin`` (family
``force`` among the certificate rows). Sound over every sub-box, exactly as the other rows; the
positive ``D`` of the states themselves is condition (8), which every guarantee imposes.

Not bounded: forces of motions the guarantee does not certify (a reverse sliding or a stick that
the instant guarantee leaves consistent); the insertion guarantee excludes those, so there
``force_scale.max_force <= F`` over the certified set.
"""

from __future__ import annotations

from itertools import product

import numpy as np

from admsel import bernstein as bz
from admsel.conditions import f2p_forms
from admsel.geometry import wrenches
from admsel.insertion.rows import two_point_phi_forms
from admsel.rows import (SL_A, SL_AA, SL_MU2AA, SL_MUA, SL_MUAA, K, ConeBlock, RowBlock, block, cone_block, flatten,
                         lin, mesh, quad)
from admsel.spec import Spec, StateSpec
from admsel.units import scaled_coeffs

FAMILY = "force"


def trace_form(length_scale: float) -> np.ndarray:
    """``trace(A_s)`` over ``a = (A11, A22, A33, A12, A13, A23)`` of ``A = S A_s S`` (:mod:`admsel.units`).

    The NLP fixes ``trace(A_s) = 1``, so this linear form is the 1 that homogenises the force's
    numerator; for L = 1 it is ``trace(A)``.
    """
    return np.array([1.0 / length_scale ** 2, 1.0 / length_scale ** 2, 1.0, 0.0, 0.0, 0.0])

ONE_POINT_CORNERS = (0.0, 1.0)  # lam = s mu_M
TWO_POINT_CORNERS = ((0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0))  # (lam1, lam2) = (s1, s2) mu_M


def unit_speed_v0(spec: Spec) -> np.ndarray:
    """``v0`` scaled to unit translational speed, as :func:`admsel.device.force_scale` measures forces."""
    v0 = np.array(spec.v0, float)
    return v0 / np.linalg.norm(v0[:2])


def sub_boxes(state: StateSpec):
    """``(tag, theta box, delta boxes)`` over a state's sub-boxes (``t0d0``, ... as the other rows)."""
    tb = bz.split(*state.theta, state.theta_sub_boxes)
    ds = [bz.split(*c.delta, state.delta_sub_boxes) for c in state.contacts]
    for ti, t in enumerate(tb):
        for di in product(*[range(len(x)) for x in ds]):
            yield f"t{ti}" + "".join(f"d{k}" for k in di), t, [ds[c][k] for c, k in enumerate(di)]


def affine_corner(f0: np.ndarray, f1: np.ndarray, s: float, sl_0: slice, sl_1: slice) -> np.ndarray:
    """z-vectors of ``f(lam) = f0 + lam (f1 - f0)`` at ``lam = s mu_M`` (``f0, f1`` over the slice ``sl_0``)."""
    z = np.zeros(f0.shape[:-1] + (K,))
    z[..., sl_0] = f0
    z[..., sl_1] = s * (f1 - f0)
    return z


def bilinear_corner(h: dict, s1: float, s2: float) -> np.ndarray:
    """z-vectors over (aa, mu aa, mu^2 aa) of ``F(lam1, lam2)`` at ``lam_i = s_i mu_M``, F bilinear.

    ``h[(m1, m2)]``: F's coefficients over aa at the unit corners ``m_i`` in {0, 1}.
    """
    z = np.zeros(h[0, 0].shape[:-1] + (K,))
    z[..., SL_AA] = h[0, 0]
    z[..., SL_MUAA] = s1 * (h[1, 0] - h[0, 0]) + s2 * (h[0, 1] - h[0, 0])
    z[..., SL_MU2AA] = s1 * s2 * (h[1, 1] - h[1, 0] - h[0, 1] + h[0, 0])
    return z


def certified_pair(c: np.ndarray, g: np.ndarray, axes, prefix: str) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """Bernstein coefficients of a radius ``c`` (mesh, K) and a vector ``g`` (mesh, 2, K) on ``axes``, as rows."""
    rc, labs = flatten(bz.certificate(c, axes), axes, prefix)
    rg = bz.certificate(g, axes).reshape(len(labs), 2, K)
    return rc, rg, labs


def one_point_cones(spec: Spec, state: StateSpec, f_max: float):
    """Radii and vectors of the one-point certificate (module docstring) on every sub-box and friction corner.

    Axes: ``{v-e}``: theta of degree 2 (``D`` and ``(wn . v0) n`` are quadratic in (cos, sin));
    ``{e-v}``: delta of degree 2. A contact without force (``wn . v0 = 0`` on the box) moves freely
    and carries none: no rows.
    """
    con = spec.contact(state, state.contacts[0])
    v0 = unit_speed_v0(spec)
    out = []
    for tag, tb, dbs in sub_boxes(state):
        deg_d, deg_t = (0, 2) if con.kind == "v-e" else (2, 0)
        axes = [bz.PolyAxis(*dbs[0], deg_d), bz.TrigAxis(*tb, deg_t)]
        dg, tg = mesh(axes)
        wn, wt, _ = wrenches(con, tg, dg)
        nv = wn @ v0
        if float(np.max(np.abs(nv))) <= 1e-12:
            continue
        d0, d1 = lin(wn, wn), lin(wn, wn + wt)
        tr = trace_form(spec.length_scale)
        g0 = (-nv[..., None] * wn[..., :2])[..., None] * tr  # (mesh, 2, 6): homogenised by trace(A_s) = 1
        g1 = (-nv[..., None] * (wn + wt)[..., :2])[..., None] * tr
        for s in ONE_POINT_CORNERS:
            c = affine_corner(f_max * d0, f_max * d1, s, SL_A, SL_MUA)
            g = affine_corner(g0, g1, s, SL_A, SL_MUA)
            out.append(certified_pair(c, g, axes, f"{FAMILY}|{state.name}|-|{tag}") + (f"mu={'M' if s else '0'}",))
    return out


def two_point_cones(spec: Spec, state: StateSpec, f_max: float):
    """Radii and vectors of the two-point certificate (module docstring) on every sub-box and friction corner.

    Axes: the delta of each ``{e-v}`` contact (degree 2) and, with ``{v-e}`` contacts, theta of degree
    2 per ``{v-e}`` contact (``det M`` and ``P_i (n_i + lam_i t_i)``, homogenised, are of those degrees).
    """
    c1, c2 = (spec.contact(state, c) for c in state.contacts)
    kinds = [c.kind for c in state.contacts]
    n_ve = kinds.count("v-e")
    v0 = unit_speed_v0(spec)
    out = []
    for tag, tb, dbs in sub_boxes(state):
        axes = [bz.PolyAxis(*dbs[i], 2) for i, k in enumerate(kinds) if k == "e-v"]
        if n_ve:
            axes.append(bz.TrigAxis(*tb, 2 * n_ve))
        grids = iter(mesh(axes))
        dv = [next(grids) if k == "e-v" else None for k in kinds]
        theta = next(grids) if n_ve else np.full(next(x for x in dv if x is not None).shape, 0.5 * sum(tb))
        dv = [np.broadcast_to(np.asarray(0.0 if x is None else x, float), theta.shape) for x in dv]
        f1 = [wrenches(c1, theta, dv[0])[k][..., :2] for k in (0, 1)]  # n1, t1
        f2 = [wrenches(c2, theta, dv[1])[k][..., :2] for k in (0, 1)]
        g, det = {}, {}
        for m1, m2 in TWO_POINT_CORNERS:
            p1, p2 = two_point_phi_forms(c1, c2, theta, dv[0], dv[1], m1, m2, v0)
            vec = (p1[..., None, :] * (f1[0] + m1 * f1[1])[..., None]
                   + p2[..., None, :] * (f2[0] + m2 * f2[1])[..., None])  # (mesh, 2, 6): f det(M)
            g[int(m1), int(m2)] = quad(vec, np.broadcast_to(trace_form(spec.length_scale), vec.shape))
            det[int(m1), int(m2)] = f_max * f2p_forms(c1, c2, theta, dv[0], dv[1], m1, m2, v0)[1]
        for s1, s2 in TWO_POINT_CORNERS:
            tag_mu = f"mu=({'M' if s1 else '0'},{'M' if s2 else '0'})"
            out.append(certified_pair(bilinear_corner(det, s1, s2), bilinear_corner(g, s1, s2), axes,
                                      f"{FAMILY}|{state.name}|-|{tag}") + (tag_mu,))
    return out


def force_rows(spec: Spec, f_max: float | None) -> tuple[list[RowBlock], list[ConeBlock]]:
    """The force limit's certificate rows and cones over every state of ``spec`` (none for ``f_max`` None).

    Args:
        spec: the spec whose states carry the certified motion (for the insertion: the certified set's).
        f_max: the limit F on the contact force per unit speed of ``A_normalized`` (the report's
            ``force_scale``).

    Returns:
        ``(rows, cones)``: per state, the rows ``-F D_k <= -margin`` (family ``force``, over
        ``z(A, mu_M)`` of ``A = S A_s S``) and the cones ``|g_k| < F D_k`` of the module docstring,
        over the NLP's ``z(A_s, mu_M)`` (:func:`admsel.units.scaled_coeffs`). ``A_normalized = A / L``
        (:func:`admsel.units.normalized`) and a force is of degree -1 in A, so the bound on A itself
        is ``F / L``.
    """
    if f_max is None:
        return [], []
    rows, cones = [], []
    ell = spec.length_scale
    for st in spec.states:
        parts = (one_point_cones if len(st.contacts) == 1 else two_point_cones)(spec, st, f_max / ell)
        if not parts:
            continue
        rc = np.concatenate([p[0] for p in parts])
        rg = np.concatenate([p[1] for p in parts])
        labs = [f"{lab}|{p[3]}" for p in parts for lab in p[2]]
        rows.append(block(FAMILY, st.name, [-rc], labs))
        cones.append(cone_block(FAMILY, st.name, scaled_coeffs(rc, ell), scaled_coeffs(rg, ell), labs))
    return rows, cones


def with_force_limit(spec: Spec, blocks: list[RowBlock]) -> tuple[list[RowBlock], list[ConeBlock]]:
    """A guarantee's rows with the spec's force limit (``device.max_force``) added, and its cones.

    Args:
        spec: the spec the rows are for (its ``device.max_force``; none: nothing is added).
        blocks: the guarantee's own rows.

    Returns:
        ``(blocks + force rows, cones)`` for :func:`admsel.nlp.build_nlp`.
    """
    rows, cones = force_rows(spec, spec.device.limits().get("max_force"))
    return blocks + rows, cones
