"""Sufficient conditions of Propositions 1-5 and condition (8), as labelled certificate rows.

Every row is a polynomial in the admittance and ``mu_M`` that must be negative. It is stored as a
coefficient vector over the monomial vector ``z(A, mu_M)`` of :func:`monomials`::

    z = [a, mu*a, aa, mu*aa, mu^2*aa]      (6 + 6 + 21 + 21 + 21 = 75 entries)

with ``a = (A11, A22, A33, A12, A13, A23)`` and ``aa`` the 21 products ``a_i a_j`` (``i <= j``).
A row is ``C_r . z``; :func:`admsel.nlp.rows_sx` builds the CasADi SX rows and
:func:`rows_numpy` evaluates the same rows for a numeric A with plain numpy, which is how a solution
is re-checked independently of the CasADi graph. The coefficient forms are tested against the
mechanics they stand for (eqs. (9), (10), (11)) in ``tests/test_conditions.py``, and the
certificates against the sampled exact condition in ``tests/test_soundness.py``.

How each proposition is made sound (details in each docstring and in docs/conditions.md):

* The paper bounds each error-reduction function over a box of configurations and friction
  values and then applies a root bound ((29), (53), (60)) or a sign-by-sign replacement of
  ``cos`` by 1 or ``cos theta_M`` ((36)-(41), (49)-(50), (61)-(62)). Here the same reduction is
  kept (the same variables, the same boxes, ``cos`` and ``sin`` treated as independent as in
  (24)-(26), the friction extremes), and the last step is a Bernstein certificate
  (:mod:`admsel.bernstein`): all tensor Bernstein coefficients negative. It is linear in the
  function's coefficients, hence smooth in A, exact at the box corners, valid for any box width
  (the printed (29) cannot hold for ``delta_M >= 1``) and for either sign of every coefficient
  (the printed (53) and the ``p_i2`` bounds hold for one sign only).
* F1p is affine in ``mu`` and, derived from eq. (11), F2p is *bilinear* in ``(mu1, mu2)``, so both
  are maximised over the friction box at its corners: the friction extremes of Propositions 1-5
  suffice, and the Hessian case split (55)-(57), needed only for the erroneous printed (13), is
  not used (the printed (56) is not even sufficient; see :mod:`admsel.printed`).
"""

from __future__ import annotations

import dataclasses
from itertools import product

import numpy as np

from admsel import bernstein as bz
from admsel.errors import ConditionError
from admsel.geometry import Contact, error_line_vectors, wrenches
from admsel.grip import frame_spec, grip_blocks, grip_entries
from admsel.rows import (SL_A, SL_AA, SL_MU2AA, SL_MUA, SL_MUAA, K, GeometricCheck, RowBlock, block, census, flatten,
                         lin, mesh, monomials, quad, rows_numpy, sym_vec)
from admsel.spec import Spec, StateSpec
from admsel.tolerances import at, corners, nominal
from admsel.units import monomial_scales

E3 = np.array([0.0, 0.0, 1.0])

__all__ = ["ConditionError", "GeometricCheck", "RowBlock", "build_rows", "census", "f1p_forms", "f2p_forms",
           "frictionless_rows", "monomials", "nojam_samples", "tolerance_rows", "prop1_edge_vertex",
           "prop2_vertex_edge",
           "prop3_ev_ve", "prop4_ev_ev", "prop5_ve_ve", "rows_numpy", "sampled_rows", "solved_rows", "sym_vec",
           "tilt_form"]


# --------------------------------------------------------------------------------------------
# The error-reduction functions as coefficient arrays over A


def f1p_forms(contact: Contact, theta, delta, mu_unit: float, v0, feats):
    """Coefficients over ``a`` of F1p (10) per feature, D (9)/(8) and the sliding test G."""
    wn, wt, _ = wrenches(contact, theta, delta)
    w = wn + mu_unit * wt
    d = error_line_vectors(contact, theta, delta, feats)  # (..., nf, 3)
    nv = wn @ v0
    u = (d @ v0)[..., None] * wn[..., None, :] - nv[..., None, None] * d  # (..., nf, 3)
    f1 = lin(u, w[..., None, :])
    den = lin(wn, w)
    # v . wt * D = (v0 . wt) (wn^T A w) - (wn . v0) (wt^T A w)   (Section II-A, friction opposes)
    slide = (wt @ v0)[..., None] * den - nv[..., None] * lin(wt, w)
    return f1, den, slide, nv, d @ v0


def tilt_form(contact: Contact, theta, delta, mu_unit: float, v0) -> np.ndarray:
    """Coefficients over ``a`` of ``omega * D`` for the sliding motion of a one-point state.

    With ``v = v0 + phi A w`` and ``phi = -(wn . v0) / D``, ``D = wn^T A w`` (eqs. (6)-(9)),
    ``omega D = v0_omega D - (wn . v0) (e3^T A w)``. Not a condition of the paper: at a box edge
    ``theta = +-theta_M``, ``sign(theta) omega D < 0`` (with ``D > 0``, condition (8)) says the
    contact turns the part back toward ``theta = 0``, so the motion does not leave the certified
    range of tilt there (the certified set is then invariant in theta).
    """
    wn, wt, _ = wrenches(contact, theta, delta)
    w = wn + mu_unit * wt
    e3 = np.broadcast_to(E3, w.shape)
    return v0[2] * lin(wn, w) - (wn @ v0)[..., None] * lin(e3, w)


def f2p_forms(c1: Contact, c2: Contact, theta, d1, d2, mu1: float, mu2: float, v0):
    """Coefficients over ``aa`` of F2p (derived from (11)) and of det(Wn^T A W) (8)."""
    wn1, wt1, _ = wrenches(c1, theta, d1)
    wn2, wt2, _ = wrenches(c2, theta, d2)
    w1, w2 = wn1 + mu1 * wt1, wn2 + mu2 * wt2
    m11, m12, m21, m22 = lin(wn1, w1), lin(wn1, w2), lin(wn2, w1), lin(wn2, w2)
    det = quad(m11, m22) - quad(m12, m21)
    e3 = np.broadcast_to(E3, w1.shape)
    aw1, aw2 = lin(e3, w1), lin(e3, w2)
    nv1, nv2 = (wn1 @ v0)[..., None], (wn2 @ v0)[..., None]
    f2 = (det * v0[2] - nv1 * quad(aw1, m22) + nv2 * quad(aw1, m12)
          + nv1 * quad(aw2, m21) - nv2 * quad(aw2, m11))
    return f2, det


# --------------------------------------------------------------------------------------------
# Assembling certificates


def _sub_axes(state: StateSpec, make):
    """Yield ``(tag, axes)`` over the state's sub-boxes; ``make(theta_box, delta_boxes)``."""
    tsubs = bz.split(*state.theta, state.theta_sub_boxes)
    dsubs = [bz.split(*c.delta, state.delta_sub_boxes) for c in state.contacts]
    for ti, tb in enumerate(tsubs):
        for di in product(*[range(len(x)) for x in dsubs]):
            tag = f"t{ti}" + "".join(f"d{k}" for k in di)
            yield tag, make(tb, [dsubs[c][k] for c, k in enumerate(di)])


def _one_point(spec: Spec, state: StateSpec, family: str, deg_f1, deg_den, deg_slide):
    """Rows of a one-point state ({e-v}: Prop. 1, {v-e}: Prop. 2), condition (8), sliding test."""
    contact = spec.contact(state, state.contacts[0])
    v0 = np.array(spec.v0)
    feats = spec.features()
    names = spec.feature_points
    out: dict[str, list[list]] = {family: [[], []], "cond8": [[], []], "slide": [[], []]}
    checks: list[GeometricCheck] = []

    for tag, (tb, dbs) in _sub_axes(state, lambda tb, dbs: (tb, dbs)):
        def axes_for(deg, tb=tb, dbs=dbs):
            return [bz.PolyAxis(*dbs[0], deg[0]), bz.TrigAxis(*tb, deg[1])]

        ax_f = axes_for(deg_f1)
        d_grid, t_grid = mesh(ax_f)
        f0, _, _, nv, dv0 = f1p_forms(contact, t_grid, d_grid, 0.0, v0, feats)
        f1, _, _, _, _ = f1p_forms(contact, t_grid, d_grid, 1.0, v0, feats)
        degenerate = bool(np.max(np.abs(nv)) <= 1e-12)
        checks.append(GeometricCheck(state.name, "0", float(np.max(bz.certificate(nv, ax_f))),
                                     "presses"))
        if degenerate:
            # wn . v0 = 0: phi = 0, v = v0 for every A and mu; F1p = (d . v0) D, and D > 0 is
            # imposed by (8) below. What is left does not involve A.
            ax_g = axes_for((1, 1))
            dg, tg = mesh(ax_g)
            *_, dv = f1p_forms(contact, tg, dg, 0.0, v0, feats)
            bern = bz.certificate(dv, ax_g)
            for k, nm in enumerate(names):
                checks.append(GeometricCheck(state.name, nm, float(np.max(bern[..., k]))))
        else:
            for mu_tag, parts in (("mu=0", (f0, None)), ("mu=M", (f0, f1 - f0))):
                for k, nm in enumerate(names):
                    z = np.zeros(f0.shape[:-2] + (K,))
                    z[..., SL_A] = parts[0][..., k, :]
                    if parts[1] is not None:
                        z[..., SL_MUA] = parts[1][..., k, :]
                    rows, labs = flatten(bz.certificate(z, ax_f), ax_f,
                                          f"{family}|{state.name}|{nm}|{tag}")
                    out[family][0].append(rows)
                    out[family][1] += [f"{x}|{mu_tag}" for x in labs]
        # condition (8): D = wn^T A (wn + mu wt) > 0 for mu in [0, mu_M]; at mu = 0 it is
        # wn^T A wn > 0 for any positive definite A, so only mu = mu_M is imposed.
        ax_d = axes_for(deg_den)
        dd, td = mesh(ax_d)
        _, g0, s0, _, _ = f1p_forms(contact, td, dd, 0.0, v0, feats)
        _, g1, s1, _, _ = f1p_forms(contact, td, dd, 1.0, v0, feats)
        z = np.zeros(g0.shape[:-1] + (K,))
        z[..., SL_A] = -g0
        z[..., SL_MUA] = -(g1 - g0)
        rows, labs = flatten(bz.certificate(z, ax_d), ax_d, f"cond8|{state.name}|-|{tag}")
        out["cond8"][0].append(rows)
        out["cond8"][1] += [f"{x}|mu=M" for x in labs]
        if spec.options.sliding_consistency and not degenerate:
            ax_s = axes_for(deg_slide)
            ds, ts = mesh(ax_s)
            _, _, s0, _, _ = f1p_forms(contact, ts, ds, 0.0, v0, feats)
            _, _, s1, _, _ = f1p_forms(contact, ts, ds, 1.0, v0, feats)
            for mu_tag, parts in (("mu=0", (s0, None)), ("mu=M", (s0, s1 - s0))):
                z = np.zeros(s0.shape[:-1] + (K,))
                z[..., SL_A] = parts[0]
                if parts[1] is not None:
                    z[..., SL_MUA] = parts[1]
                rows, labs = flatten(bz.certificate(z, ax_s), ax_s, f"slide|{state.name}|-|{tag}")
                out["slide"][0].append(rows)
                out["slide"][1] += [f"{x}|{mu_tag}" for x in labs]
        if spec.options.tilt_invariance and not degenerate:
            _tilt_rows(spec, state, contact, tb, dbs[0], deg_den[0], tag, out)
    d = monomial_scales(spec.length_scale)
    blocks = [block(fam, state.name, r, lab, d) for fam, (r, lab) in out.items() if r]
    return blocks, checks


def _tilt_rows(spec: Spec, state: StateSpec, contact: Contact, tb, db, deg: int, tag: str, out: dict) -> None:
    """Rows ``sign(theta) omega D < 0`` (:func:`tilt_form`) on a sub-box's edges at ``|theta| = theta_M``.

    At a fixed theta the form is a polynomial in delta of the degree of D (2 for ``{e-v}``, 0
    for ``{v-e}``) and affine in mu, so its delta-Bernstein coefficients at the friction
    extremes 0 and mu_M certify it over the sub-box's delta range and every mu in [0, mu_M].
    """
    v0 = np.array(spec.v0)
    ax = [bz.PolyAxis(*db, deg)]
    nodes = ax[0].nodes()
    for edge in (-spec.theta_max, spec.theta_max):
        if not tb[0] - 1e-12 <= edge <= tb[1] + 1e-12:
            continue
        th = np.full_like(nodes, edge)
        t0 = np.sign(edge) * tilt_form(contact, th, nodes, 0.0, v0)
        t1 = np.sign(edge) * tilt_form(contact, th, nodes, 1.0, v0)
        for mu_tag, lin_part in (("mu=0", None), ("mu=M", t1 - t0)):
            z = np.zeros(t0.shape[:-1] + (K,))
            z[..., SL_A] = t0
            if lin_part is not None:
                z[..., SL_MUA] = lin_part
            side = "+" if edge > 0 else "-"
            rows, labs = flatten(bz.certificate(z, ax), ax, f"tilt|{state.name}|theta={side}M|{tag}")
            out.setdefault("tilt", [[], []])
            out["tilt"][0].append(rows)
            out["tilt"][1] += [f"{x}|{mu_tag}" for x in labs]


def prop1_edge_vertex(spec: Spec, state: StateSpec):
    """Proposition 1 ({e-v}), sound version, with condition (8) and the sliding test.

    F1p (22)-(23) is cubic in ``delta`` and of the form ``a cos + b sin + c`` in theta, affine in
    mu. As in the paper, ``cos`` and ``sin`` are bounded independently (F0/FM of (24)-(26): the
    c-Bernstein coefficients of a degree-1 polynomial are exactly its values at ``cos theta_M``
    and 1) and the coefficient bounds are taken at the friction extremes 0 and mu_M. Then,
    instead of (29), each cubic in delta is certified negative by its Bernstein coefficients.

    What changed and why: (29) needs ``s0/(sM + s0) > delta_M`` whose left side is < 1, so it
    can never hold when ``delta_M >= 1`` (the side-edge states here have delta_M = 1.26);
    (29) also needs only ``|f0| > 0`` where ``f0 < 0`` is what error reduction needs. The
    Bernstein condition is implied by (29) with ``f0 < 0`` (see ``tests/test_printed.py``)
    and holds on boxes of any width. When v0 is parallel to the edge (``wn . v0 = 0``), the
    contact carries no force, ``v = v0`` and only ``d . v0 < 0`` (a geometric check) and (8)
    remain.

    Returns:
        (tuple[list[RowBlock], list[GeometricCheck]]): ``(blocks, geometric_checks)``.
    """
    return _one_point(spec, state, "prop1", deg_f1=(3, 1), deg_den=(2, 0), deg_slide=(3, 0))


def prop2_vertex_edge(spec: Spec, state: StateSpec):
    """Proposition 2 ({v-e}), sound version, with condition (8) and the sliding test.

    F1p (33)-(35) is ``p1(c) + s p2(c)`` with ``deg p1 = 3``, ``deg p2 = 2`` for fixed delta,
    affine in delta (Section IV-B3: convex combination of the two delta extremes) and in mu
    ((42): the extremes 0 and mu_M). The paper bounds each ``cos^k`` term by 1 or
    ``cos theta_M`` by the sign of its coefficient ((36)-(41)), which is sound but non-smooth
    (a max per term). Here the same polynomial is certified by its Bernstein coefficients in
    ``(c, s)`` on ``[cos theta_M, 1] x [sin theta_lo, sin theta_hi]``, which are linear in A, at
    the two delta extremes (the delta-Bernstein coefficients of an affine function) and the
    two friction extremes. Nothing is dropped: the delta extremes of Proposition 2 are the
    corner coefficients here.
    """
    return _one_point(spec, state, "prop2", deg_f1=(1, 3), deg_den=(0, 2), deg_slide=(0, 3))


def _two_point(spec: Spec, state: StateSpec, family: str):
    c1, c2 = (spec.contact(state, c) for c in state.contacts)
    kinds = tuple(c.kind for c in state.contacts)
    v0 = np.array(spec.v0)
    sigma = state.rotation  # required sign of omega
    checks: list[GeometricCheck] = []
    fam_rows: list = []
    fam_labs: list = []
    det_rows: list = []
    det_labs: list = []
    for tag, (tb, dbs) in _sub_axes(state, lambda tb, dbs: (tb, dbs)):
        # the axes that F2p depends on (Section V): e-v contacts through delta, v-e through theta
        axes = [bz.PolyAxis(*dbs[i], 2) for i, k in enumerate(kinds) if k == "e-v"]
        n_ve = sum(k == "v-e" for k in kinds)
        if n_ve:
            axes.append(bz.TrigAxis(*tb, 2 * n_ve))
        grids = mesh(axes)
        gi = iter(grids)
        dvals = [next(gi) if k == "e-v" else 0.0 for k in kinds]
        theta = grids[-1] if n_ve else np.zeros_like(grids[0])
        dvals = [np.broadcast_to(np.asarray(x, float), theta.shape) for x in dvals]
        for ci, con in enumerate((c1, c2)):
            nv = wrenches(con, theta, dvals[ci])[0] @ v0
            checks.append(GeometricCheck(state.name, str(ci), float(np.max(bz.certificate(nv, axes))),
                                         "presses"))
        f = {}
        for m1, m2 in product((0.0, 1.0), repeat=2):
            f[m1, m2] = f2p_forms(c1, c2, theta, dvals[0], dvals[1], m1, m2, v0)
        corners = {
            "mu=(0,0)": (0, None, None),
            "mu=(M,0)": (0, "10", None),
            "mu=(0,M)": (0, "01", None),
            "mu=(M,M)": (0, "11", "11"),
        }
        for which, store_r, store_l, fam, sign in ((0, fam_rows, fam_labs, family, -sigma),
                                                  (1, det_rows, det_labs, "cond8", -1.0)):
            g = {k: v[which] for k, v in f.items()}
            lin1 = {"10": g[1, 0] - g[0, 0], "01": g[0, 1] - g[0, 0],
                    "11": g[1, 0] + g[0, 1] - 2 * g[0, 0]}
            bil = g[1, 1] - g[1, 0] - g[0, 1] + g[0, 0]
            for mu_tag, (_, l1, l2) in corners.items():
                if fam == "cond8" and mu_tag == "mu=(0,0)":
                    # det(Wn^T A Wn) > 0 for positive definite A unless the two normal wrenches
                    # are parallel; then F2p(0,0) = 0 too, which the prop rows at mu=(0,0) exclude.
                    continue
                z = np.zeros(g[0, 0].shape[:-1] + (K,))
                z[..., SL_AA] = sign * g[0, 0]
                if l1 is not None:
                    z[..., SL_MUAA] = sign * lin1[l1]
                if l2 is not None:
                    z[..., SL_MU2AA] = sign * bil
                rows, labs = flatten(bz.certificate(z, axes), axes, f"{fam}|{state.name}|-|{tag}")
                store_r.append(rows)
                store_l += [f"{x}|{mu_tag}" for x in labs]
    d = monomial_scales(spec.length_scale)
    return [block(family, state.name, fam_rows, fam_labs, d),
            block("cond8", state.name, det_rows, det_labs, d)], checks


def prop3_ev_ve(spec: Spec, state: StateSpec):
    """Proposition 3 ({e-v, v-e}), sound version, with condition (8).

    F2p is derived from eq. (11) (``F2p = det(M) omega``), not copied from (13), which swaps
    ``M12`` and ``M21``. It is quadratic in the e-v contact's delta (47) and a homogeneous
    quadratic in ``(cos, sin)`` of the v-e contact's theta (48), and *bilinear* in
    ``(mu1, mu2)``. Rows: the Bernstein coefficients in ``(delta, c, s)`` of ``-sigma F2p`` at
    the four friction corners, ``sigma`` the error-reducing sense of omega.

    What changed and why: (53) with the ``p_i2`` bounds holds for one sign of the coefficients
    and ``theta >= 0`` only and needs ``delta_M < 1``; the corrected F2p has no ``mu_i^2`` terms,
    so its maximum over the friction box is at a corner and the case split (55)-(57) (whose
    (56) is not sufficient) is not needed. The configuration box must not contain
    ``theta = 0``, where omega = 0 (the spec loader enforces it).
    """
    return _two_point(spec, state, "prop3")


def prop4_ev_ev(spec: Spec, state: StateSpec):
    """Proposition 4 ({e-v, e-v}), sound version, with condition (8).

    F2p (58) is biquadratic in ``(delta1, delta2)`` and independent of theta (both wrenches are
    fixed in the body frame up to their points of application). Rows: tensor Bernstein
    coefficients of degree (2, 2) at the four friction corners; replaces the root bound (60),
    which needs ``delta_M < 1`` and a sign of ``q_m0``, and the case split (55)-(57).
    """
    return _two_point(spec, state, "prop4")


def prop5_ve_ve(spec: Spec, state: StateSpec):
    """Proposition 5 ({v-e, v-e}), sound version, with condition (8).

    Both wrenches depend on theta only; F2p is a homogeneous quartic in ``(cos, sin)`` (Section
    V-C), written as ``p1(c) + s p2(c)`` with degrees 4 and 3 and certified by its Bernstein
    coefficients on the ``(c, s)`` box at the four friction corners. Replaces (61)-(62), whose
    bounds on ``p_1, p_2`` by the one-point rule depend on coefficient signs, and (55)-(57).
    """
    return _two_point(spec, state, "prop5")


PROPOSITIONS = {"e-v": prop1_edge_vertex, "v-e": prop2_vertex_edge, "e-v,v-e": prop3_ev_ve,
                "v-e,e-v": prop3_ev_ve, "e-v,e-v": prop4_ev_ev, "v-e,v-e": prop5_ve_ve}


def build_rows(spec: Spec) -> tuple[list[RowBlock], list[GeometricCheck]]:
    """All certificate rows of a spec, in state order, and its geometric checks."""
    blocks: list[RowBlock] = []
    checks: list[GeometricCheck] = []
    for st in spec.states:
        b, c = PROPOSITIONS[st.type](spec, st)
        blocks += b
        checks += c
    return blocks, checks


FRICTIONLESS_TAGS = ("mu=0", "mu=(0,0)")


def frictionless_rows(blocks: list[RowBlock]) -> list[RowBlock]:
    """The rows that matter when ``mu_M = 0`` (the frictionless case, Huang & Schimmels 2003).

    Without friction the friction extremes collapse (a row tagged ``mu=M`` or ``mu=(M,0)`` is there
    its ``mu=0`` row times a positive factor: the same condition, scaled by a largest coefficient
    that includes friction terms which vanish at ``mu = 0``); condition (8) holds for every
    positive definite A (``D = wn^T A wn > 0``; ``det(Wn^T A Wn) > 0`` unless the two normal
    wrenches are parallel, where ``F2p(0,0) = det(M) omega = 0``, which the Proposition rows
    exclude); and the sliding test only fixes the sign of a friction force that is zero. Kept: the
    Proposition rows at ``mu = 0``, unchanged (same coefficients, scale and labels). Their margin
    is what the margin objective maximises; (8) would otherwise bind through the conservativeness
    of its certificate (the middle Bernstein coefficient of a positive quadratic can be negative),
    not through any physical limit.
    """
    out = []
    for b in blocks:
        if not b.family.startswith("prop"):
            continue
        keep = [i for i, lab in enumerate(b.labels) if lab.rsplit("|", 1)[-1] in FRICTIONLESS_TAGS]
        if keep:
            out.append(RowBlock(b.family, b.state, b.coeffs[keep], tuple(b.labels[i] for i in keep),
                                b.scale[keep]))
    return out


def solved_rows(spec: Spec) -> tuple[list[RowBlock], list[RowBlock], list[GeometricCheck]]:
    """``(all rows, the rows the NLP imposes, geometric checks)`` for the spec's objective.

    ``options.objective == "margin"`` imposes :func:`frictionless_rows`; ``mu`` imposes every row.
    A spec with ``tolerances`` gets the rows of every geometry of its box (:func:`tolerance_rows`).
    """
    if spec.tolerances:
        return tolerance_rows(spec)
    blocks, checks = build_rows(spec)
    solved = frictionless_rows(blocks) if spec.options.objective == "margin" else blocks
    return blocks, solved, checks


MAX_NOJAM_GRID = 21
"""The largest ``n`` of :func:`nojam_samples` (up to ``n**3`` samples of each two-point state, each a block of rows)."""


AFFINE_FAMILIES = ("prop1", "prop2")
"""The row families whose coefficients move with a tolerance offset (affinely, :mod:`admsel.tolerances`)."""


def tolerance_rows(spec: Spec) -> tuple[list[RowBlock], list[RowBlock], list[GeometricCheck]]:
    """:func:`solved_rows` over a tolerance box: ``(all rows, the rows imposed, geometric checks)``.

    The spec's states are the union over the box (:func:`admsel.enumerate.union_entries`). For a
    fixture group that translates whole edges (:func:`admsel.tolerances.certificate_scope`), the
    wrenches do not depend on the offset ``o`` and the error vectors, F1p (10) and so every
    Proposition 1 and 2 row are affine in it, while condition (8), the sliding test, the tilt rows
    and F2p (11) do not depend on it (module docstring of :mod:`admsel.tolerances`). So the rows
    of :data:`AFFINE_FAMILIES` are built at every corner of the box (an affine function is
    negative on a box where it is negative at its corners), tagged ``g<k>`` in their sub-box field
    (``t0d0g1``: corner k of :func:`admsel.tolerances.corners`), and every other row once, at the
    nominal drawing; the geometric checks of the features (``no_force``) at every corner too. A grip
    group (every part vertex, :mod:`admsel.grip`): all of those rows are built in the part's frame (the
    grip at 0) and each is replaced by its Bernstein coefficients over the grip box
    (:func:`admsel.grip.grip_blocks`, ``o:b<k>`` in the sub-box field); with fixture groups too, at each of
    their corners (the row is affine in the fixture offsets for every grip offset).

    Args:
        spec (Spec): a spec with ``tolerances`` and its states expanded.

    Returns:
        As :func:`solved_rows`.
    """
    def tagged(b: RowBlock, k: int) -> RowBlock:
        labs = []
        for lab in b.labels:
            f = lab.split("|")
            f[3] += f"g{k}"
            labs.append("|".join(f))
        return RowBlock(b.family, b.state, b.coeffs, tuple(labs), b.scale)

    grips = grip_entries(spec)
    if grips:  # the rows in the part's frame (the grip at 0), then over the grip box (admsel.grip)
        g = grips[0]  # a part vertex is in one entry: at most one grip group
        all_b, solved_b, checks = tolerance_rows(frame_spec(spec))
        d = monomial_scales(spec.length_scale)
        return grip_blocks(spec, all_b, g, d), grip_blocks(spec, solved_b, g, d), checks
    base = at(spec, nominal(spec))
    all_b, solved_b, checks = solved_rows(base)
    keep = [b for b in all_b if b.family not in AFFINE_FAMILIES]
    keep_solved = [b for b in solved_b if b.family not in AFFINE_FAMILIES]
    checks = [c for c in checks if c.kind != "no_force"]
    for k, offsets in enumerate(corners(spec)):
        a_k, s_k, c_k = solved_rows(at(spec, offsets))
        keep += [tagged(b, k) for b in a_k if b.family in AFFINE_FAMILIES]
        keep_solved += [tagged(b, k) for b in s_k if b.family in AFFINE_FAMILIES]
        checks += [dataclasses.replace(c, state=f"{c.state} (g{k})") for c in c_k if c.kind == "no_force"]
    return keep, keep_solved, checks


def nojam_samples(spec: Spec, n: int = 11) -> list[tuple[str, np.ndarray]]:
    """Configurations of every two-point state at which the no-jam certificate is imposed.

    A grid of ``n`` values of each variable the wrenches depend on (theta for v-e contacts, delta
    for e-v contacts). Returns ``(label, g)`` with ``g`` (4, 3, 2): the cone generators
    ``wn_i +- mu wt_i`` as (base, slope) pairs. This is a *sampled* condition: between samples a
    jam is not excluded by proof; ``admsel verify --model rigid`` checks a finer grid. With a grip
    group (:mod:`admsel.grip`) the generators, in the gripper's frame, move with the grip offset: the
    samples are taken at its two ends and its centre (each range; ``,o=(dx,dy)`` in the label); fixture
    groups do not move them.
    """
    grips = grip_entries(spec)
    if grips:
        t = spec.tolerances[grips[0]]
        out = []
        for o in product(*[sorted({r[0], 0.5 * (r[0] + r[1]), r[1]}) for r in (t.dx, t.dy)]):
            offsets = tuple(o if i == grips[0] else (0.0, 0.0) for i in range(len(spec.tolerances)))
            out += [(f"{lab},o=({o[0]:.6g},{o[1]:.6g})", g) for lab, g in nojam_samples(at(spec, offsets), n)]
        return out
    out = []
    for st in spec.states:
        if len(st.contacts) != 2:
            continue
        c1, c2 = (spec.contact(st, c) for c in st.contacts)
        kinds = [c.kind for c in st.contacts]
        thetas = np.linspace(*st.theta, n) if "v-e" in kinds else np.array([np.mean(st.theta)])
        d1 = np.linspace(*st.contacts[0].delta, n) if kinds[0] == "e-v" else np.array([np.mean(st.contacts[0].delta)])
        d2 = np.linspace(*st.contacts[1].delta, n) if kinds[1] == "e-v" else np.array([np.mean(st.contacts[1].delta)])
        for th, a, b in product(thetas, d1, d2):
            wn1, wt1, _ = wrenches(c1, th, a)
            wn2, wt2, _ = wrenches(c2, th, b)
            gen = np.stack([np.stack([wn, s * wt], axis=-1)
                            for wn, wt in ((wn1, wt1), (wn2, wt2)) for s in (1.0, -1.0)])
            out.append((f"{st.name}|theta={np.degrees(th):.4f},delta=({a:.4f},{b:.4f})", gen))
    return out


def sampled_rows(spec: Spec, n: int = 21) -> list[RowBlock]:
    """The exact conditions at grid configurations, as rows in the same form as the certificates.

    At a fixed configuration F1p, D and the sliding test are affine in mu and F2p, det(M) are
    bilinear in (mu1, mu2), so their values at the friction extremes are exact for the whole
    friction interval. On a grid of ``n`` values per variable of each state's box these rows are
    *necessary* for error reduction at those configurations: any A that satisfies the sufficient
    conditions satisfies them, and the largest mu they allow is an upper bound (for that grid) on
    what any admittance can guarantee (``admsel bound``).
    """
    v0 = np.array(spec.v0)
    feats = spec.features()
    blocks: list[RowBlock] = []
    for st in spec.states:
        if len(st.contacts) == 1:
            con = spec.contact(st, st.contacts[0])
            d, t = np.meshgrid(np.linspace(*st.contacts[0].delta, n), np.linspace(*st.theta, n), indexing="ij")
            f0, g0, s0, nv, _ = f1p_forms(con, t, d, 0.0, v0, feats)
            f1, g1, s1, _, _ = f1p_forms(con, t, d, 1.0, v0, feats)
            fam = "prop1" if con.kind == "e-v" else "prop2"
            parts = [(fam, f0, f1, True), ("cond8", -g0, -g1, False)]
            if spec.options.sliding_consistency and np.max(np.abs(nv)) > 1e-12:
                parts.append(("slide", s0, s1, False))
            for family, c0, c1, per_feature in parts:
                rows, labs = [], []
                cols = range(len(spec.feature_points)) if per_feature else [None]
                for k in cols:
                    a0 = c0[..., k, :] if k is not None else c0
                    a1 = c1[..., k, :] if k is not None else c1
                    nm = spec.feature_points[k] if k is not None else "-"
                    if family == fam and np.max(np.abs(nv)) <= 1e-12:
                        continue  # degenerate contact: v = v0, only (8) and the geometric check
                    for mu_tag, lin_part in (("mu=0", None), ("mu=M", a1 - a0)):
                        if family == "cond8" and mu_tag == "mu=0":
                            continue
                        z = np.zeros(a0.shape[:-1] + (K,))
                        z[..., SL_A] = a0
                        if lin_part is not None:
                            z[..., SL_MUA] = lin_part
                        rows.append(z.reshape(-1, K))
                        labs += [f"{family}|{st.name}|{nm}|sample{i}|{mu_tag}" for i in range(d.size)]
                if rows:
                    blocks.append(block(family, st.name, rows, labs, monomial_scales(spec.length_scale)))
        else:
            c1, c2 = (spec.contact(st, c) for c in st.contacts)
            kinds = [c.kind for c in st.contacts]
            axes = [np.linspace(*st.theta, n) if "v-e" in kinds else np.array([np.mean(st.theta)])]
            axes += [np.linspace(*c.delta, n) if c.kind == "e-v" else np.array([np.mean(c.delta)])
                     for c in st.contacts]
            th, d1, d2 = np.meshgrid(*axes, indexing="ij")
            f = {(m1, m2): f2p_forms(c1, c2, th, d1, d2, m1, m2, v0)
                 for m1, m2 in product((0.0, 1.0), repeat=2)}
            fam = "prop3" if sorted(kinds) == ["e-v", "v-e"] else ("prop4" if kinds[0] == "e-v" else "prop5")
            for which, family, sign in ((0, fam, -st.rotation), (1, "cond8", -1.0)):
                g = {k: v[which] for k, v in f.items()}
                corners = {"mu=(0,0)": (g[0, 0], None, None), "mu=(M,0)": (g[0, 0], g[1, 0] - g[0, 0], None),
                           "mu=(0,M)": (g[0, 0], g[0, 1] - g[0, 0], None),
                           "mu=(M,M)": (g[0, 0], g[1, 0] + g[0, 1] - 2 * g[0, 0],
                                        g[1, 1] - g[1, 0] - g[0, 1] + g[0, 0])}
                rows, labs = [], []
                for tag, (q0, q1, q2) in corners.items():
                    if family == "cond8" and tag == "mu=(0,0)":
                        continue
                    z = np.zeros(q0.shape[:-1] + (K,))
                    z[..., SL_AA] = sign * q0
                    if q1 is not None:
                        z[..., SL_MUAA] = sign * q1
                    if q2 is not None:
                        z[..., SL_MU2AA] = sign * q2
                    rows.append(z.reshape(-1, K))
                    labs += [f"{family}|{st.name}|-|sample{i}|{tag}" for i in range(th.size)]
                blocks.append(block(family, st.name, rows, labs, monomial_scales(spec.length_scale)))
    return blocks
