"""The certificate rows of the insertion guarantee: the forms, the rows of every state, the no-jam pieces.

The forms are coefficient arrays over ``a = (A11, A22, A33, A12, A13, A23)`` (:func:`one_point_forms`,
:func:`two_point_phi_forms`, with :func:`two_point_direction` the geometric direction of a two-point
motion); :func:`one_point_rows` and :func:`two_point_rows` turn them into Bernstein rows and
geometric checks per state, :func:`nojam_pieces` cuts the two-point states for the no-jam
certificates, and :func:`insertion_rows` gathers all of it for the certified set. What each row
certifies: :mod:`admsel.insertion`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from itertools import product

import numpy as np

from admsel import bernstein as bz
from admsel.conditions import f2p_forms
from admsel.errors import SpecError
from admsel.geometry import Contact, two_point_pose, wrenches
from admsel.initial import motion_axes
from admsel.insertion.certified import Measure
from admsel.insertion.tube import Tube, classify_boxes, crossing_bands
from admsel.insertion.face import face_rows
from admsel.rows import SL_A, SL_AA, SL_MU2AA, SL_MUA, SL_MUAA, K, GeometricCheck, RowBlock, block, flatten, lin, mesh
from admsel.spec import Spec, StateSpec
from admsel.tolerances import corner_specs

# --------------------------------------------------------------------------------------------
# The forms (coefficients over a = (A11, A22, A33, A12, A13, A23))


def _height_rate(m: np.ndarray, theta, vx, vy):
    """``dh/dt = -m . R(theta) [vx, vy]`` for coefficient arrays ``vx, vy`` (..., n)."""
    c, s = np.cos(theta)[..., None], np.sin(theta)[..., None]
    return -(m[0] * (c * vx - s * vy) + m[1] * (s * vx + c * vy))


def one_point_forms(contact: Contact, theta, delta, lam: float, v0: np.ndarray, m: np.ndarray):
    """``(D, N, h' D, omega D)`` of one contact sliding with friction ``lam`` (coefficients over a).

    ``w = wn + lam wt`` (``wt`` opposes the state's sliding direction; ``lam < 0`` is friction the
    other way), ``D = wn^T A w`` (eqs. (8), (9)), ``phi = -(wn . v0) / D`` (eq. (6)) and
    ``v D = v0 D - (wn . v0) A w`` (eqs. (5), (7)). ``N = (v . wt) D`` is the sliding test of
    Section II-A (negative: the part slides opposite to ``wt``, as friction ``lam > 0`` requires);
    ``h' D`` the height rate of the body origin times D; ``omega D`` the rotation times D.
    """
    wn, wt, _ = wrenches(contact, theta, delta)
    w = wn + lam * wt
    d = lin(wn, w)
    nv = (wn @ v0)[..., None]
    slide = (wt @ v0)[..., None] * d - nv * lin(wt, w)
    e = np.eye(3)
    vd = [v0[i] * d - nv * lin(np.broadcast_to(e[i], w.shape), w) for i in range(3)]
    th = np.broadcast_to(np.asarray(theta, float), d.shape[:-1])
    return d, slide, _height_rate(m, th, vd[0], vd[1]), vd[2]


def two_point_direction(c1: Contact, c2: Contact, theta, d1, d2, m: np.ndarray) -> np.ndarray:
    """The twist reciprocal to both contact normals, ``t = wn1 x wn2`` (a geometric 3-vector field).

    Maintaining both contacts (``wn_i . v = 0``) leaves ``v`` parallel to ``t``; which of ``+-t``
    descends is decided by the sign of its height rate (:func:`two_point_geometry`).
    """
    wn1 = wrenches(c1, theta, d1)[0]
    wn2 = wrenches(c2, theta, d2)[0]
    return np.cross(wn1, wn2)


def two_point_phi_forms(c1: Contact, c2: Contact, theta, d1, d2, mu1: float, mu2: float, v0: np.ndarray):
    """``(phi1 det M, phi2 det M)`` of eq. (6) as coefficients over a (M = Wn^T A W, adjugate form).

    ``phi1 det = -(M22 wn1.v0 - M12 wn2.v0)`` (affine in mu2), ``phi2 det = -(M11 wn2.v0 - M21 wn1.v0)``
    (affine in mu1), with ``M_ij = wn_i^T A w_j``.
    """
    wn1, wt1, _ = wrenches(c1, theta, d1)
    wn2, wt2, _ = wrenches(c2, theta, d2)
    w1, w2 = wn1 + mu1 * wt1, wn2 + mu2 * wt2
    m11, m12, m21, m22 = lin(wn1, w1), lin(wn1, w2), lin(wn2, w1), lin(wn2, w2)
    nv1, nv2 = (wn1 @ v0)[..., None], (wn2 @ v0)[..., None]
    return -(m22 * nv1 - m12 * nv2), -(m11 * nv2 - m21 * nv1)


# --------------------------------------------------------------------------------------------
# Rows


def _sub_boxes_split_at_zero(state: StateSpec, split_zero: bool):
    """``(tag, theta box, delta boxes)`` over the state's sub-boxes, theta pieces split at 0."""
    tb = bz.split(*state.theta, state.theta_sub_boxes)
    if split_zero:
        tb = [piece for lo, hi in tb for piece in (((lo, 0.0), (0.0, hi)) if lo < 0.0 < hi else ((lo, hi),))]
    dsubs = [bz.split(*c.delta, state.delta_sub_boxes) for c in state.contacts]
    for ti, t in enumerate(tb):
        for di in product(*[range(len(x)) for x in dsubs]):
            yield f"t{ti}" + "".join(f"d{k}" for k in di), t, [dsubs[c][k] for c, k in enumerate(di)]


def _affine_rows(f0: np.ndarray, f1: np.ndarray, lams: tuple[float, ...]) -> list[tuple[str, np.ndarray]]:
    """Rows ``f(lam) = f0 + lam (f1 - f0)`` at ``lam = s mu_M`` as z-vectors over (a, mu a)."""
    out = []
    for s in lams:
        z = np.zeros(f0.shape[:-1] + (K,))
        z[..., SL_A] = f0
        z[..., SL_MUA] = s * (f1 - f0)
        out.append((f"mu={'-' if s < 0 else ''}{'M' if s else '0'}", z))
    return out


@dataclass
class _Rows:
    rows: dict = field(default_factory=dict)

    def add(self, family: str, state: str, prefix: str, z: np.ndarray, axes, mu_tag: str) -> None:
        r, labs = flatten(bz.certificate(z, axes), axes, f"{family}|{state}|{prefix}")
        fam = self.rows.setdefault(family, ([], []))
        fam[0].append(r)
        fam[1].extend(f"{x}|{mu_tag}" for x in labs)

    def blocks(self, state: str) -> list[RowBlock]:
        return [block(fam, state, r, lab) for fam, (r, lab) in self.rows.items() if r]


def _one_point_boxes(spec: Spec, state: StateSpec, funnel: Measure | Tube):
    """``(tag, theta box, delta boxes, slope)``: the state's sub-boxes and the slope of their rate row.

    The measure: every sub-box (split at theta = 0), slope k. The tube: the sub-boxes refined and
    classified by :func:`admsel.insertion.tube.classify_boxes` (slope None: no rate row).
    """
    boxes = _sub_boxes_split_at_zero(state, True)
    if isinstance(funnel, Tube):
        yield from classify_boxes(spec, state, funnel, boxes)
    else:
        for tag, tb, dbs in boxes:
            yield tag, tb, dbs, funnel.k


def one_point_rows(spec: Spec, state: StateSpec, meas: Measure | Tube) -> tuple[list[RowBlock], list[GeometricCheck]]:
    """Rows of a one-point state: cond8 and slide at ``lam = +-mu_M``; descent and the rate at ``lam = 0, mu_M``.

    Sub-boxes are split at theta = 0 (``sign(theta)`` of the rate is constant on each). Axes:
    ``{v-e}`` (wrenches depend on theta only): theta of degree 3 (``h' D``); ``{e-v}`` (the point
    moves with delta): delta of degree 2, theta of degree 1. A contact that carries no force
    (``wn . v0 = 0`` everywhere) moves with ``v = v0``: only cond8 (which excludes sticking, see
    docs/insertion.md) and the geometric checks of the free motion remain. The rate row
    ``(sign(theta) omega + s h') D < 0`` is family ``measure`` (``s = k`` on every sub-box) for the
    V-measure and ``tube`` (the tube's slope, on the sub-boxes at its boundary only) for the tube.
    """
    con = spec.contact(state, state.contacts[0])
    v0 = np.array(spec.v0)
    m, _ = motion_axes(spec)
    acc = _Rows()
    checks: list[GeometricCheck] = []
    cvel = meas.descent * meas.v0_norm
    rate_family = "tube" if isinstance(meas, Tube) else "measure"
    for tag, tb, dbs, slope in _one_point_boxes(spec, state, meas):
        sgn = 1.0 if tb[0] >= 0.0 else -1.0
        if con.kind == "v-e":
            axes = [bz.PolyAxis(*dbs[0], 0), bz.TrigAxis(*tb, 3)]
        else:
            axes = [bz.PolyAxis(*dbs[0], 2), bz.TrigAxis(*tb, 1)]
        dg, tg = mesh(axes)
        d0, n0, h0, w0 = one_point_forms(con, tg, dg, 0.0, v0, m)
        d1, n1, h1, w1 = one_point_forms(con, tg, dg, 1.0, v0, m)
        nv = wrenches(con, tg, dg)[0] @ v0
        checks.append(GeometricCheck(state.name, "0", float(np.max(bz.certificate(nv, axes))), "presses"))
        forceless = float(np.max(np.abs(nv))) <= 1e-12
        # (8) for the sliding mode (lam in [0, mu_M]); a contact without force needs it for
        # lam in [-mu_M, mu_M] too, where it is what excludes sticking (docs/insertion.md)
        for mu_tag, z in _affine_rows(-d0, -d1, (1.0, -1.0) if forceless else (1.0,)):
            acc.add("cond8", state.name, f"-|{tag}", z, axes, mu_tag)
        if forceless:  # v = v0
            hv = _height_rate(m, tg, np.full(tg.shape + (1,), v0[0]), np.full(tg.shape + (1,), v0[1]))[..., 0]
            checks.append(GeometricCheck(state.name, "free_descent", float(np.max(bz.certificate(hv + cvel, axes)))))
            if slope is not None and rate_family == "measure":  # the tube: omega0 = 0 keeps |theta|
                checks.append(GeometricCheck(state.name, "free_measure", float(np.max(bz.certificate(
                    sgn * v0[2] + slope * hv, axes)))))
            continue
        for mu_tag, z in _affine_rows(n0, n1, (1.0, -1.0)):
            acc.add("slide", state.name, f"-|{tag}", z, axes, mu_tag)
        for mu_tag, z in _affine_rows(h0 + cvel * d0, h1 + cvel * d1, (0.0, 1.0)):
            acc.add("descent", state.name, f"-|{tag}", z, axes, mu_tag)
        if slope is not None:
            for mu_tag, z in _affine_rows(sgn * w0 + slope * h0, sgn * w1 + slope * h1, (0.0, 1.0)):
                acc.add(rate_family, state.name, f"-|{tag}", z, axes, mu_tag)
    return acc.blocks(state.name), checks


def _two_point_axes(spec: Spec, state: StateSpec, tb, dbs, kinds, deg_ev: int, deg_ve: int):
    """Axes and the mesh values ``(theta, d1, d2)`` of a two-point sub-box.

    e-v contacts enter through their delta (degree ``deg_ev``), v-e contacts through theta (degree
    ``deg_ve`` per v-e contact); theta is an axis whenever ``deg_ve`` asks for it.
    """
    axes = [bz.PolyAxis(*dbs[i], deg_ev) for i, k in enumerate(kinds) if k == "e-v"]
    n_ve = sum(k == "v-e" for k in kinds)
    if deg_ve:
        axes.append(bz.TrigAxis(*tb, deg_ve))
    grids = mesh(axes)
    gi = iter(grids)
    dvals = [next(gi) if k == "e-v" else None for k in kinds]
    theta = grids[-1] if deg_ve else np.full(grids[0].shape, 0.5 * (tb[0] + tb[1]))
    dvals = [np.broadcast_to(np.asarray(x if x is not None else 0.0, float), theta.shape) for x in dvals]
    del n_ve
    return axes, theta, dvals


def two_point_geometry(spec: Spec, state: StateSpec, c1: Contact, c2: Contact, tb, dbs, kinds, meas: Measure | Tube,
                       k: float | None = None, rate_name: str = "measure"):
    """Geometric facts of a two-point sub-box: the descending direction and what the rows need of it.

    Returns ``(sigma, c_omega, checks)``: ``sigma`` the sign of omega along the descending
    direction ``t_d``; ``c_omega = c |v0| / rho_min`` with ``rho_min`` a lower bound of
    ``|h'| / |omega|`` along ``t_d`` (so ``sigma omega >= c_omega`` gives ``h' <= -c |v0|``); and
    the checks (max Bernstein coefficient must be negative): ``descends`` (``h'(t_d) < 0``),
    ``turns`` (``sigma t_d,omega > 0``), ``friction_i`` (``wt_i . t_d < 0``: the contact slides the way
    its friction opposes) and ``measure`` (``sign(theta) omega + k h' < 0`` along ``t_d``; with
    ``k`` None, ``meas.k``; for the tube, ``rate_name`` ``tube`` and the tube's slope, only at its
    boundary, :func:`two_point_rows`).
    """
    if k is None and not isinstance(meas, Tube):
        k = meas.k
    n_ve = sum(k == "v-e" for k in kinds)
    axes, theta, dv = _two_point_axes(spec, state, tb, dbs, kinds, 2, n_ve + 1)
    m, _ = motion_axes(spec)
    t = two_point_direction(c1, c2, theta, dv[0], dv[1], m)
    y = _height_rate(m, theta, t[..., 0:1], t[..., 1:2])[..., 0]
    by = bz.certificate(y, axes)
    sign = -1.0 if np.max(by) < 0 else (1.0 if np.min(by) > 0 else 0.0)
    checks = []
    if sign == 0.0:
        checks.append(GeometricCheck(state.name, "descends", float(min(np.max(by), np.max(-by)))))
        return 1.0, 0.0, checks
    td, yd = -sign * t, -sign * y
    bw = bz.certificate(td[..., 2], axes)
    sigma = 1.0 if np.min(bw) > 0 else (-1.0 if np.max(bw) < 0 else 0.0)
    checks.append(GeometricCheck(state.name, "turns", float(np.max(-sigma * bw)) if sigma else float(np.max(bw))))
    for i, con in enumerate((c1, c2)):
        wt = wrenches(con, theta, dv[i])[1]
        checks.append(GeometricCheck(state.name, f"friction_{i}", float(np.max(bz.certificate(
            np.sum(wt * td, axis=-1), axes)))))
    sgn_t = 1.0 if tb[0] >= 0 else -1.0
    if k is not None:
        checks.append(GeometricCheck(state.name, rate_name, float(np.max(bz.certificate(
            sgn_t * td[..., 2] + k * yd, axes)))))
    rho = float(np.min(-bz.certificate(yd, axes))) / max(float(np.max(np.abs(bw))), 1e-300)
    c_omega = meas.descent * meas.v0_norm / rho if rho > 0 else np.inf
    return (sigma or 1.0), c_omega, checks


def _corner_z(g: dict, corners, sign: float, extra: dict | None = None, c_extra: float = 0.0):
    """z-vectors over (aa, mu aa, mu^2 aa) of ``sign F(lam1, lam2) + c_extra E`` at ``lam_i = s_i mu_M``.

    ``F`` bilinear in (lam1, lam2), given by its values ``g[(m1, m2)]`` at m in {0, 1}.
    """
    def parts(h):
        return h[0, 0], h[1, 0] - h[0, 0], h[0, 1] - h[0, 0], h[1, 1] - h[1, 0] - h[0, 1] + h[0, 0]

    p = parts(g)
    e = parts(extra) if extra is not None else None
    out = []
    for s1, s2 in corners:
        z = np.zeros(p[0].shape[:-1] + (K,))
        z[..., SL_AA] = sign * p[0] + (c_extra * e[0] if e else 0.0)
        z[..., SL_MUAA] = sign * (s1 * p[1] + s2 * p[2]) + (c_extra * (s1 * e[1] + s2 * e[2]) if e else 0.0)
        z[..., SL_MU2AA] = sign * s1 * s2 * p[3] + (c_extra * s1 * s2 * e[3] if e else 0.0)
        tag = ",".join(("-M" if s < 0 else "M") if s else "0" for s in (s1, s2))
        out.append((f"mu=({tag})", z))
    return out


FORWARD = ((0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0))  # friction of the descending motion
BACKWARD = ((-1.0, 0.0), (0.0, -1.0), (-1.0, -1.0))  # both frictions reversed: the rising motion's


TUBE_CROSSING_BOX = 1e-4  # half-width (rad) of the theta box around a tube crossing of a two-point curve


def tube_crossing_checks(spec: Spec, state: StateSpec, tube: Tube) -> list[GeometricCheck]:
    """The tube's rate check where a two-point state's curve crosses the tube's boundary.

    Along the curve the motion is geometric (``t_d``), so the rate ``sign(theta) omega + s h' < 0``
    is a geometric check, certified by Bernstein over a theta box of half-width TUBE_CROSSING_BOX
    around each crossing (:func:`admsel.insertion.tube.two_point_cut`) with the state's delta
    boxes, and ``s`` the tube's smallest slope over the heights of the curve in that box (sampled
    at 21 thetas and padded by 1e-6 of the height scale). Over a tolerance box, around each band
    of thetas where some geometry's curve crosses (:func:`admsel.insertion.tube.crossing_bands`),
    with the heights of every corner's curve (the wrenches at a fixed ``(theta, delta)``, hence the
    check itself, do not depend on the offsets).
    """
    c1, c2 = (spec.contact(state, c) for c in state.contacts)
    kinds = tuple(c.kind for c in state.contacts)
    m, _ = motion_axes(spec)
    pairs = [tuple(g.contact(state, c) for c in state.contacts) for g in corner_specs(spec)]
    out = []
    for t_lo, t_hi in crossing_bands(spec, state, tube):
        tb = (t_lo - TUBE_CROSSING_BOX, t_hi + TUBE_CROSSING_BOX)
        n = 21 + int(math.ceil((t_hi - t_lo) / TUBE_CROSSING_BOX))  # the spacing of a single crossing's box at most
        hs = [float(-(p[0] @ m)) for g1, g2 in pairs for x in np.linspace(*tb, n)
              if (p := two_point_pose(g1, g2, float(x))) is not None]
        pad = 1e-6 * max(1.0, abs(tube.h0_max))
        slope = tube.slope_min(min(hs) - pad, max(hs) + pad)
        dbs = [c.delta for c in state.contacts]
        geo = two_point_geometry(spec, state, c1, c2, tb, dbs, kinds, tube, slope, "tube")[2]
        out += [g for g in geo if g.feature in ("tube", "descends", "turns")]
    return out


def two_point_rows(spec: Spec, state: StateSpec, meas: Measure | Tube) -> tuple[list[RowBlock], list[GeometricCheck]]:
    """Rows of a two-point state (see the module docstring); family ``prop3/4/5`` for the motion."""
    c1, c2 = (spec.contact(state, c) for c in state.contacts)
    kinds = tuple(c.kind for c in state.contacts)
    v0 = np.array(spec.v0)
    fam = {("e-v", "v-e"): "prop3", ("v-e", "e-v"): "prop3", ("e-v", "e-v"): "prop4",
           ("v-e", "v-e"): "prop5"}[kinds]
    acc = _Rows()
    checks: list[GeometricCheck] = []
    n_ve = sum(k == "v-e" for k in kinds)
    for tag, tb, dbs in _sub_boxes_split_at_zero(state, False):
        sigma, c_om, geo = two_point_geometry(spec, state, c1, c2, tb, dbs, kinds, meas)
        checks += geo
        axes, theta, dv = _two_point_axes(spec, state, tb, dbs, kinds, 2, 2 * n_ve)
        for ci, con in enumerate((c1, c2)):
            nv = wrenches(con, theta, dv[ci])[0] @ v0
            checks.append(GeometricCheck(state.name, str(ci), float(np.max(bz.certificate(nv, axes))), "presses"))
        f = {(a, b): f2p_forms(c1, c2, theta, dv[0], dv[1], float(a), float(b), v0)
             for a, b in product((0, 1), repeat=2)}
        f2 = {k: v[0] for k, v in f.items()}
        det = {k: v[1] for k, v in f.items()}
        if not np.isfinite(c_om):
            c_om = 0.0
        for mu_tag, z in _corner_z(f2, FORWARD, -sigma, det, c_om) + _corner_z(f2, BACKWARD, -sigma):
            acc.add(fam, state.name, f"-|{tag}", z, axes, mu_tag)
        for mu_tag, z in _corner_z(det, FORWARD[1:] + BACKWARD, -1.0):
            acc.add("cond8", state.name, f"-|{tag}", z, axes, mu_tag)
        p0 = two_point_phi_forms(c1, c2, theta, dv[0], dv[1], 0.0, 0.0, v0)
        p1 = two_point_phi_forms(c1, c2, theta, dv[0], dv[1], 1.0, 1.0, v0)
        for i in range(2):
            for mu_tag, z in _affine_rows(-p0[i], -p1[i], (0.0, 1.0)):
                acc.add("phi", state.name, f"phi{i + 1}|{tag}", z, axes, mu_tag)
    if isinstance(meas, Tube):
        checks += tube_crossing_checks(spec, state, meas)
    return acc.blocks(state.name), checks


@dataclass(frozen=True)
class NoJamPiece:
    """One piece of a two-point state with its own no-jam certificate.

    ``gens`` (n, 3, 2): the friction-cone generators ``wn_i(corner) + s mu wt_i(corner)`` as
    (base, slope) pairs at the corners of the piece's box (``{v-e}``: the corners of its (cos, sin)
    box, ``{e-v}``: the ends of its delta range along the state's curve), contact 1's first and
    contact 2's last. Every configuration of the piece has its generators in their convex hull
    (the wrenches are linear in (cos, sin) and in delta), so one separating certificate for all of
    them covers the piece.
    """

    label: str
    theta: tuple[float, float]
    deltas: tuple[tuple[float, float], tuple[float, float]]
    gens: np.ndarray


def nojam_pieces(spec: Spec, n_pieces: int, n_along: int = 65) -> list[NoJamPiece]:
    """The no-jam pieces of every two-point state: its theta range cut into ``n_pieces`` intervals.

    On each interval the deltas follow the state's curve (both contacts held,
    :func:`admsel.geometry.two_point_pose`); their ranges are sampled at ``n_along`` thetas and
    widened by the largest step between samples (a delta moves less than that between them). Over a
    tolerance box, the ranges of every corner's curve joined: at a fixed theta both deltas are affine
    in the offsets, so every geometry's lie between the corners'.
    """
    out = []
    for st in spec.states:
        if len(st.contacts) != 2:
            continue
        c1, c2 = (spec.contact(st, c) for c in st.contacts)
        pairs = [tuple(g.contact(st, c) for c in st.contacts) for g in corner_specs(spec)]
        for k, (lo, hi) in enumerate(bz.split(*st.theta, n_pieces)):
            ths = np.linspace(lo, hi, n_along)
            ranges = []
            for g1, g2 in pairs:  # over a tolerance box: every corner's curve (the deltas are affine in the offsets)
                poses = [two_point_pose(g1, g2, float(t)) for t in ths]
                if any(p is None for p in poses):
                    raise SpecError(spec.file, f"contact_states: {st.name}", "the two contacts do not fix the pose",
                                    "two contacts whose lines are not parallel")
                d = np.array([[p[1], p[2]] for p in poses])
                pad = np.max(np.abs(np.diff(d, axis=0)), axis=0) if n_along > 1 else np.zeros(2)
                ranges.append([(float(d[:, i].min() - pad[i]), float(d[:, i].max() + pad[i])) for i in range(2)])
            dr = tuple((min(r[i][0] for r in ranges), max(r[i][1] for r in ranges)) for i in range(2))
            gens = []
            for ci, con in enumerate((c1, c2)):
                if con.kind == "v-e":
                    ax = bz.TrigAxis(lo, hi, 1)
                    clo, chi, slo, shi = ax.cos_sin_box()
                    pts = [(cc, ss) for cc in (clo, chi) for ss in (slo, shi)]
                    for cc, ss in pts:
                        th = math.atan2(ss, cc)
                        scale = math.hypot(cc, ss)  # wrenches are linear in (c, s): scale the unit-circle value
                        wn, wt, _ = wrenches(con, th, 0.0)
                        gens += [np.stack([wn * scale, s * wt * scale], axis=-1) for s in (1.0, -1.0)]
                else:
                    for dd in dr[ci]:
                        wn, wt, _ = wrenches(con, 0.0, dd)
                        gens += [np.stack([wn, s * wt], axis=-1) for s in (1.0, -1.0)]
            out.append(NoJamPiece(f"{st.name}|piece{k}|theta=[{math.degrees(lo):.4f},{math.degrees(hi):.4f}]",
                                  (lo, hi), dr, np.array(gens)))
    return out


def insertion_rows(spec_c: Spec, meas: Measure | Tube) -> tuple[list[RowBlock], list[GeometricCheck], list[NoJamPiece]]:
    """Every row, geometric check and no-jam piece of the insertion guarantee for the certified set."""
    blocks: list[RowBlock] = []
    checks: list[GeometricCheck] = []
    for st in spec_c.states:
        b, c = (one_point_rows if len(st.contacts) == 1 else two_point_rows)(spec_c, st, meas)
        blocks += b
        checks += c
    fb, fc, fp = face_rows(spec_c, meas)  # the face contacts (admsel.insertion.face)
    return blocks + fb, checks + fc, nojam_pieces(spec_c, spec_c.insertion.nojam_pieces) + [NoJamPiece(*p) for p in fp]
