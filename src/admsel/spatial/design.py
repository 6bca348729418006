"""The 3-D solve (issue 21 item 4): a scenario program for a 6x6 admittance, re-checked by sampling.

Maximise mu_M over ``A_s = L L^T + kappa I`` (``L`` lower triangular, ``||L||_F = 1``: the scale of A
is free, every condition is homogeneous in it; ``kappa = 1 / (C - 1)`` bounds the condition number by
C), in the spec's length-scaled units (lengths over ``length_scale``, ``v0`` unit), subject to the
paper's sufficient conditions at a design sample of contact configurations
(:func:`admsel.spatial.check.configurations`), each row ``<= 0``:

* **one contact** ``(p, n)`` with ``u0 = n . J v0 < 0`` (the contact is pushed): for every friction
  force ``f = n + mu s`` on the cone (``s`` any tangent, ``|s| <= 1``) the sliding motion
  ``t = v0 + phi A J^T f``, ``phi = -u0 / (n . G f)``, ``G = J A J^T`` (eq. (7) in 3-D), must exist
  and reduce error. Both are linear in f, so the worst s is closed form:
  ``n . G n - mu |P G n| > 0`` (eq. (8) in 3-D) and, for every feature point's line vector d,
  ``c . n + mu |P c| < 0`` with ``c = (d . v0) G n - u0 J A d`` (``P = I - n n^T``). The norms are
  smoothed as ``sqrt(|x|^2 + eps^2)``, which only strengthens the rows (:func:`one_contact_rows`);
* **two contacts**: for the friction directions ``s_k`` on a K-gon of each cone, the motion with both
  contacts sliding: ``det M > 0`` (eq. (8)) and the bordered determinant of every feature point
  ``< 0`` (Cramer's rule: ``d . t det M``), for the direction pairs whose normal forces are positive at
  the current A (the others are not sliding modes) (:func:`two_contact_rows`);
* **no sticking** (``model="rigid"``, the default): every pushed single contact's sticking force
  lies outside its cone, so it slides (:func:`no_stick_row`); a stick of one contact is the rigid
  model's failure the sliding rows cannot see; and no two contacts (one of them pushed) both stick:
  a Farkas certificate that they cannot, six more variables of the program per configuration
  (:func:`no_stick_pair_rows`).

The design is a claim, re-checked (:func:`solve_spatial`): the exact modes on an independent denser
sample (:func:`admsel.spatial.check.check_spatial`). Where the re-check finds violating
configurations they join the design sample and the program is solved again (a cutting-plane loop,
at most :data:`ROUNDS` rounds). If the last round's re-check still fails, the A is kept and mu_M lowered
to the largest friction bound the re-check passes (:func:`back_off`; ``design.mu_program`` is the
program's, ``design.backed_off`` says so). The status is ``optimal`` only if the re-check passes at
the reported mu_M.
Configurations of three contacts are not in the design (the mode solver takes two).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import casadi as ca
import numpy as np

from admsel.spatial.check import body_contacts, check_spatial, configurations, judge, line_vectors
from admsel.spatial.contact import Configuration
from admsel.spatial.quasistatic import jacobian
from admsel.spatial.spec import SpatialSpec

N_L = 21  # entries of the lower-triangular 6x6 factor
L_INDEX = [(i, j) for i in range(6) for j in range(i + 1)]
EPS = 1e-6  # the norms' smoothing
MARGIN = 1e-4  # every row <= -MARGIN (rows are O(1): unit normals, unit line vectors, trace-1 A_s)
K_GON = 6  # friction directions per cone, two-contact rows
BACKOFF_STEPS = 6  # bisection steps of the back-off: mu_M within mu_program / 64 of the largest passing
ROUNDS = 4
FEASIBLE = 1e-9  # a stopped program's point meets its rows to this (far inside MARGIN): :func:`usable`
IPOPT = {"print_level": 0, "max_iter": 3000, "tol": 1e-9, "acceptable_tol": 1e-7, "sb": "yes"}


def lower(v) -> ca.SX:
    """The lower-triangular 6x6 matrix of 21 entries (:data:`L_INDEX` order), CasADi."""
    m = ca.SX.zeros(6, 6)
    for k, (i, j) in enumerate(L_INDEX):
        m[i, j] = v[k]
    return m


def a_to_x(a: np.ndarray, mu: float, kappa: float) -> np.ndarray:
    """The decision vector ``(L, mu)`` of a scaled SPD A, brought to ``trace(A - kappa I) = 1``.

    Args:
        a (np.ndarray): the scaled 6x6 admittance (positive definite).
        mu (float): the start's mu_M.
        kappa (float): the eigenvalue floor.

    Returns:
        The 22 numbers.
    """
    an = a / np.trace(a)
    lam = np.linalg.eigvalsh(an)
    beta = 0.0 if lam[0] > 2 * kappa else min(1.0, (2 * kappa - lam[0]) / (1.0 / 6.0 - lam[0]))
    an = (1 - beta) * an + beta * np.eye(6) / 6.0
    m = an - kappa * np.eye(6)
    m /= np.trace(m)
    lm = np.linalg.cholesky(m)
    return np.array([lm[i, j] for i, j in L_INDEX] + [mu])


def x_to_a(x: np.ndarray, kappa: float) -> np.ndarray:
    """``A_s = L L^T + kappa I`` (numpy).

    Args:
        x (np.ndarray): the decision vector.
        kappa (float): the eigenvalue floor.

    Returns:
        The scaled 6x6 admittance.
    """
    lm = np.zeros((6, 6))
    for k, (i, j) in enumerate(L_INDEX):
        lm[i, j] = x[k]
    return lm @ lm.T + kappa * np.eye(6)


def scale_matrix(length_scale: float) -> np.ndarray:
    """``D = diag(1, 1, 1, L, L, L)``: the scaled admittance is ``A_s = D A D / L^2`` with lengths over L.

    Args:
        length_scale (float): L.

    Returns:
        D.
    """
    return np.diag([1.0, 1.0, 1.0, length_scale, length_scale, length_scale])


def _snorm(x):
    return ca.sqrt(ca.sumsqr(x) + EPS**2)


def _tangents(n: np.ndarray, k: int) -> list[np.ndarray]:
    e1 = np.cross(n, [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(n, e1)
    return [np.cos(t) * e1 + np.sin(t) * e2 for t in 2 * np.pi * np.arange(k) / k]


@dataclass
class Scaled:
    """A configuration in scaled units: contact points and normals (body frame), unit line vectors."""

    points: list[np.ndarray]
    normals: list[np.ndarray]
    d: np.ndarray


def scaled(spec: SpatialSpec, c: Configuration) -> Scaled:
    """The configuration in the design's units (lengths over L; line vectors in the scaled twist, unit).

    Args:
        spec (SpatialSpec): the problem.
        c (Configuration): the configuration.

    Returns:
        Its contact points and normals (body frame, over L) and unit line vectors.
    """
    ell = spec.length_scale
    ps, ns = body_contacts(c)
    d, _ = line_vectors(spec.features(), c.rotation(), np.array(c.position))
    ds = d @ np.linalg.inv(scale_matrix(ell))  # d . t = (d D^-1) . (D t): D t the scaled twist
    ds /= np.linalg.norm(ds, axis=1, keepdims=True)
    return Scaled([p / ell for p in ps], ns, ds)


def one_contact_rows(nf: int) -> ca.Function:
    """The rows (each ``<= 0``) of one pushed contact: eq. (8) and error reduction over its whole cone.

    ``(x, kappa, p) -> 1 + nf rows``, ``p = (n, d_1..d_nf, v0, q)``: the unit normal into the part, the
    unit line vectors, the unit nominal twist, the contact point (scaled body frame). With
    ``G = J A J^T`` and ``u0 = n . J v0 < 0``: ``-(n . G n - mu |P G n|)`` and, per feature point,
    ``c . n + mu |P c|``, ``c = (d . v0) G n - u0 J A d`` (module docstring), norms smoothed upward.

    Args:
        nf (int): the number of feature points.

    Returns:
        The CasADi function (mapped over configurations by :func:`design`).
    """
    x, kappa = ca.SX.sym("x", N_L + 1), ca.SX.sym("kappa")
    lm = lower(x[:N_L])
    a = lm @ lm.T + kappa * ca.SX.eye(6)
    p = ca.SX.sym("p", 3 + 6 * nf + 6 + 3)
    n, d, v0, q = p[:3], ca.reshape(p[3:3 + 6 * nf], 6, nf).T, p[3 + 6 * nf:9 + 6 * nf], p[9 + 6 * nf:]
    j = ca.horzcat(ca.SX.eye(3), -ca.skew(q))
    u0 = ca.dot(n, j @ v0)
    pm = ca.SX.eye(3) - n @ n.T
    gn = j @ (a @ (j.T @ n))
    rows = [-(ca.dot(n, gn) - x[N_L] * _snorm(pm @ gn)) + MARGIN]
    for i in range(nf):
        di = d[i, :].T
        c = ca.dot(di, v0) * gn - u0 * (j @ (a @ di))
        rows.append(ca.dot(c, n) + x[N_L] * _snorm(pm @ c) + MARGIN)
    return ca.Function("one", [x, kappa, p], [ca.vertcat(*rows)])


def no_stick_row() -> ca.Function:
    """The row (``<= 0``) that keeps one pushed contact from sticking: its sticking force lies outside the cone.

    ``(x, kappa, p) -> 1 row``, ``p`` as :func:`one_contact_rows`. Sticking (``J t = 0``) needs the force
    ``f = -G^-1 J v0``; it is not consistent where ``mu (n . f) < |P f|`` (outside the cone, or pulling).
    The row is ``mu (n . f) - |P f| + margin |f|`` with ``f = -adj(G) J v0`` (``det G`` times the
    sticking force: the row is homogeneous in ``f`` and ``det G > 0``, so no division): for one contact,
    the rigid model's one failure beside error growth (a single contact slides or sticks, never both:
    G is positive definite).

    Returns:
        The CasADi function (mapped over configurations by :func:`design`).
    """
    x, kappa = ca.SX.sym("x", N_L + 1), ca.SX.sym("kappa")
    lm = lower(x[:N_L])
    a = lm @ lm.T + kappa * ca.SX.eye(6)
    p = ca.SX.sym("p", 9)  # (n, J v0, q)
    n, jv0, q = p[0:3], p[3:6], p[6:9]
    j = ca.horzcat(ca.SX.eye(3), -ca.skew(q))
    g = j @ a @ j.T
    adj = ca.vertcat(ca.cross(g[:, 1], g[:, 2]).T, ca.cross(g[:, 2], g[:, 0]).T, ca.cross(g[:, 0], g[:, 1]).T)
    f = -adj @ jv0  # det(G) times the sticking force: the row's sign does not see det(G) > 0
    pm = ca.SX.eye(3) - n @ n.T
    return ca.Function("no_stick", [x, kappa, p], [x[N_L] * ca.dot(n, f) - _snorm(pm @ f) + MARGIN * _snorm(f)])


def no_stick_pair_rows() -> ca.Function:
    """The rows (each ``<= 0``) that keep two contacts from both sticking: a Farkas certificate ``z``.

    ``(x, kappa, z, p) -> 6 rows``, ``z`` six free variables of the program per configuration,
    ``p = (n1, q1, n2, q2, J v0)`` (``J = [J_1; J_2]``, 6x6). Both stick iff some forces
    ``f = (f_1, f_2)``, each in its cone ``K_k = {|P_k f| <= mu n_k . f}``, solve ``J (v0 + A J^T f) = 0``
    (the twist is then the pivot about the line through the points, or zero), i.e. ``G f = -J v0`` with
    ``G = J A J^T``. If ``y = G z`` has each part in the dual cone ``K_k* = {mu |P_k y_k| <= n_k . y_k}``
    and ``z . J v0 > 0``, no such f exists: ``-z . J v0 = z . G f = y . f >= 0`` for every f in the cones
    (G is symmetric). The rows, polynomial (a smoothed norm would be stiff where the best ``y_k`` lies
    on the normal, which is where a certificate wants it): ``margin - n_k . y_k`` and
    ``mu^2 |P_k y_k|^2 - (n_k . y_k)^2 + margin^2`` (k = 1, 2), ``margin - z . J v0`` and
    ``|z|^2 - 1`` (the certificate's scale). A certificate of margin t >= margin meets them all.

    Returns:
        The CasADi function (mapped over two-contact configurations by :func:`design`).
    """
    x, kappa, z = ca.SX.sym("x", N_L + 1), ca.SX.sym("kappa"), ca.SX.sym("z", 6)
    lm = lower(x[:N_L])
    a = lm @ lm.T + kappa * ca.SX.eye(6)
    p = ca.SX.sym("p", 18)
    ns, qs, jv0 = [p[0:3], p[6:9]], [p[3:6], p[9:12]], p[12:18]
    j = ca.vertcat(*[ca.horzcat(ca.SX.eye(3), -ca.skew(q)) for q in qs])
    y = j @ (a @ (j.T @ z))
    rows = []
    for k in range(2):
        yk = y[3 * k:3 * k + 3]
        yn = ca.dot(ns[k], yk)
        rows += [MARGIN - yn, x[N_L] ** 2 * ca.sumsqr(yk - yn * ns[k]) - yn**2 + MARGIN**2]
    rows += [MARGIN - ca.dot(z, jv0), ca.sumsqr(z) - 1.0]
    return ca.Function("no_stick_pair", [x, kappa, z, p], [ca.vertcat(*rows)])


_CERT: list = []  # the certificate program, built once (:func:`stick_certificate`)


def stick_certificate(a: np.ndarray, p: np.ndarray, mu: float) -> tuple[np.ndarray, float]:
    """The best Farkas certificate that two contacts cannot both stick, at a fixed A (:func:`no_stick_pair_rows`).

    Maximises ``t`` over ``|z| <= 1`` subject to ``mu |P_k y_k| - n_k . y_k + t <= 0`` (``y = G z``)
    and ``t <= z . J v0``: ``t > 0`` proves that no forces in the two cones stick both contacts
    (the design's start for z, and the tests' witness).

    Args:
        a (np.ndarray): the 6x6 SPD admittance (scaled, as the rows take it).
        p (np.ndarray): a column of :func:`pair_data`.
        mu (float): the friction coefficient.

    Returns:
        ``(z, t)``: the certificate (``|z| <= 1``) and its margin, recomputed in numpy with exact norms
        (``t <= 0``: none found).
    """
    if not _CERT:
        z, t, par = ca.SX.sym("z", 6), ca.SX.sym("t"), ca.SX.sym("par", 36 + 18 + 1)
        g_m, q, m = ca.reshape(par[:36], 6, 6), par[36:54], par[54]
        y = g_m @ z
        rows = []
        for k in range(2):
            n = q[6 * k:6 * k + 3]
            yk = y[3 * k:3 * k + 3]
            yn = ca.dot(n, yk)
            rows += [t - yn, m**2 * ca.sumsqr(yk - yn * n) - (yn - t) ** 2]  # mu |P y| <= n . y - t, squared
        rows += [t - ca.dot(z, q[12:18]), ca.sumsqr(z) - 1.0]
        _CERT.append(ca.nlpsol("stick_certificate", "ipopt", {"x": ca.vertcat(z, t), "f": -t, "p": par,
                                                              "g": ca.vertcat(*rows)},
                               {"ipopt": {"print_level": 0, "sb": "yes", "max_iter": 300}, "print_time": False,
                                "error_on_fail": False}))
    j = np.vstack([jacobian(p[3:6]), jacobian(p[9:12])])
    g, jv0 = j @ a @ j.T, p[12:18]
    res = _CERT[0](x0=np.r_[jv0 / max(np.linalg.norm(jv0), 1e-12), 0.0], ubg=0.0,
                   p=np.r_[g.ravel(order="F"), p, mu])
    z = np.array(res["x"]).ravel()[:6]
    z = z / max(1.0, float(np.linalg.norm(z)))  # the solver's answer is a claim: its margin, in numpy
    y = g @ z
    slack = [p[6 * k:6 * k + 3] @ y[3 * k:3 * k + 3]
             - mu * np.linalg.norm(y[3 * k:3 * k + 3] - (p[6 * k:6 * k + 3] @ y[3 * k:3 * k + 3]) * p[6 * k:6 * k + 3])
             for k in range(2)]
    return z, float(min(*slack, z @ jv0))


def pair_data(spec: SpatialSpec, confs: list[Configuration]) -> np.ndarray:
    """The columns of :func:`no_stick_pair_rows`: every two-contact configuration with a pushed contact.

    Args:
        spec (SpatialSpec): the problem.
        confs (list[Configuration]): the design sample.

    Returns:
        ``18 x k``: ``(n1, q1, n2, q2, J v0)`` per configuration (scaled units, v0 unit).
    """
    v0 = np.array(spec.v0, float)
    v0 = v0 / np.linalg.norm(v0)
    cols = []
    for c in confs:
        s = scaled(spec, c)
        if len(s.points) != 2:
            continue
        jv0 = np.concatenate([jacobian(q) @ v0 for q in s.points])
        if min(n @ jv0[3 * k:3 * k + 3] for k, n in enumerate(s.normals)) < -1e-12:
            cols.append(np.r_[s.normals[0], s.points[0], s.normals[1], s.points[1], jv0])
    return np.array(cols).T if cols else np.zeros((18, 0))


def two_contact_rows(nf: int) -> ca.Function:
    """The rows (each ``<= 0``) of two contacts sliding with given friction directions: eq. (8) and error reduction.

    ``(x, kappa, p) -> 1 + nf rows``, ``p = (n1, s1, q1, n2, s2, q2, d_1..d_nf, v0)``: per contact its unit
    normal, the unit friction direction (tangent) and the point. With ``f_k = n_k + mu s_k`` and
    ``M_ik = n_i . J_i A J_k^T f_k``: ``-det M`` and, per feature point, the bordered determinant
    ``det [[d . v0, d . A J_1^T f_1, d . A J_2^T f_2], [u, M]]`` = ``(d . t) det M`` (Cramer's rule).

    Args:
        nf (int): the number of feature points.

    Returns:
        The CasADi function (mapped over direction pairs by :func:`design`).
    """
    x, kappa = ca.SX.sym("x", N_L + 1), ca.SX.sym("kappa")
    lm = lower(x[:N_L])
    a = lm @ lm.T + kappa * ca.SX.eye(6)
    mu = x[N_L]
    p = ca.SX.sym("p", 18 + 6 * nf + 6)
    ns, ss, qs = [p[0:3], p[9:12]], [p[3:6], p[12:15]], [p[6:9], p[15:18]]
    d, v0 = ca.reshape(p[18:18 + 6 * nf], 6, nf).T, p[18 + 6 * nf:]
    js = [ca.horzcat(ca.SX.eye(3), -ca.skew(q)) for q in qs]
    u = [ca.dot(ns[k], js[k] @ v0) for k in range(2)]
    cols = [a @ (js[k].T @ (ns[k] + mu * ss[k])) for k in range(2)]
    m = [[ca.dot(ns[i], js[i] @ cols[k]) for k in range(2)] for i in range(2)]
    det = m[0][0] * m[1][1] - m[0][1] * m[1][0]
    rows = [-det + MARGIN]
    for i in range(nf):
        di = d[i, :].T
        c = [ca.dot(di, cols[k]) for k in range(2)]
        bordered = ca.dot(di, v0) * det - c[0] * (u[0] * m[1][1] - m[0][1] * u[1]) \
            + c[1] * (u[0] * m[1][0] - m[0][0] * u[1])
        rows.append(bordered + MARGIN)
    return ca.Function("two", [x, kappa, p], [ca.vertcat(*rows)])


def design_data(spec: SpatialSpec, confs: list[Configuration], a_now: np.ndarray,
                mu_now: float) -> tuple[np.ndarray, np.ndarray]:
    """The packed data of the design rows: a column per pushed one-contact configuration and per kept direction pair.

    Two-contact direction pairs (a :data:`K_GON`-gon on each cone) are kept where both normal forces
    are positive at ``(a_now, mu_now)`` (the others are not sliding modes there). Configurations of
    three contacts or more are left out.

    Args:
        spec (SpatialSpec): the problem.
        confs (list[Configuration]): the design sample.
        a_now (np.ndarray): the current scaled A.
        mu_now (float): the current mu_M.

    Returns:
        ``(P1, P2)``: the columns of :func:`one_contact_rows` and :func:`two_contact_rows`.
    """
    v0 = np.array(spec.v0, float)
    v0 = v0 / np.linalg.norm(v0)
    one, two = [], []
    for c in confs:
        s = scaled(spec, c)
        flat = s.d.ravel()  # d_0, d_1, ... (6 each)
        if len(s.points) == 1:
            if s.normals[0] @ jacobian(s.points[0]) @ v0 < -1e-12:
                one.append(np.r_[s.normals[0], flat, v0, s.points[0]])
        elif len(s.points) == 2:
            js = [jacobian(q) for q in s.points]
            u = np.array([n @ j @ v0 for n, j in zip(s.normals, js)])
            for s1 in _tangents(s.normals[0], K_GON):
                for s2 in _tangents(s.normals[1], K_GON):
                    fs = [s.normals[0] + mu_now * s1, s.normals[1] + mu_now * s2]
                    m = np.array([[s.normals[i] @ js[i] @ a_now @ js[k].T @ fs[k] for k in range(2)]
                                  for i in range(2)])
                    if abs(np.linalg.det(m)) < 1e-12 or not (np.linalg.solve(m, -u) > 0).all():
                        continue
                    two.append(np.r_[s.normals[0], s1, s.points[0], s.normals[1], s2, s.points[1], flat, v0])
    nf = len(spec.feature_points)
    return (np.array(one).T if one else np.zeros((9 + 6 * nf, 0)),
            np.array(two).T if two else np.zeros((24 + 6 * nf, 0)))


def design(spec: SpatialSpec, confs: list[Configuration], x0: np.ndarray, kappa: float,
           rigid: bool = False) -> tuple[np.ndarray, str, int]:
    """One scenario program: maximise mu subject to the design rows of ``confs``, from ``x0``.

    Args:
        spec (SpatialSpec): the problem.
        confs (list[Configuration]): the design sample.
        x0 (np.ndarray): the start ``(L, mu)``.
        kappa (float): the eigenvalue floor.
        rigid (bool): also keep every pushed single contact from sticking (:func:`no_stick_row`) and every
            two-contact configuration with a pushed contact from both sticking (:func:`no_stick_pair_rows`).

    Returns:
        ``(x, status, number of rows)``: IPOPT's return status, with ``", feasible"`` appended where it
        stopped short of converging at a point that meets every row (:func:`usable`).
    """
    nf = len(spec.feature_points)
    p1, p2 = design_data(spec, confs, x_to_a(x0, kappa), float(x0[N_L]))
    pp = pair_data(spec, confs) if rigid else np.zeros((18, 0))
    x = ca.MX.sym("x", N_L + 1)
    z = ca.MX.sym("z", 6, pp.shape[1])  # the two-contact no-stick certificates
    parts = [ca.sumsqr(x[:N_L]) - 1.0]
    for fun, p in ((one_contact_rows(nf), p1), (two_contact_rows(nf), p2)):
        if p.shape[1]:
            parts.append(ca.vec(fun.map(p.shape[1])(x, kappa, ca.DM(p))))
    if rigid and p1.shape[1]:
        n, v0, q = p1[:3], p1[3 + 6 * nf:9 + 6 * nf], p1[9 + 6 * nf:]
        jv0 = np.array([jacobian(q[:, k]) @ v0[:, k] for k in range(p1.shape[1])]).T
        parts.append(ca.vec(no_stick_row().map(p1.shape[1])(x, kappa, ca.DM(np.vstack([n, jv0, q])))))
    if pp.shape[1]:
        parts.append(ca.vec(no_stick_pair_rows().map(pp.shape[1])(x, kappa, z, ca.DM(pp))))
    g = ca.vertcat(*parts)
    n_rows = g.shape[0] - 1
    xz = ca.vertcat(x, ca.vec(z))
    solver = ca.nlpsol("admsel3d", "ipopt", {"x": xz, "f": -x[N_L], "g": g},
                       {"ipopt": IPOPT, "print_time": False, "error_on_fail": False, "expand": True})
    a_start = x_to_a(x0, kappa)
    z0 = np.array([stick_certificate(a_start, pp[:, k], float(x0[N_L]))[0] for k in range(pp.shape[1])]).ravel()
    nz = z0.size
    res = solver(x0=np.r_[x0, z0], lbx=[-np.inf] * N_L + [0.0] + [-np.inf] * nz, ubx=[np.inf] * (N_L + 1 + nz),
                 lbg=[0.0] + [-np.inf] * n_rows, ubg=[0.0] * (n_rows + 1))
    status = solver.stats()["return_status"]
    g_end = np.array(res["g"]).ravel()
    if not usable(status) and np.isfinite(g_end).all() and abs(g_end[0]) <= FEASIBLE and g_end[1:].max() <= FEASIBLE:
        status += ", feasible"  # IPOPT stopped (its restoration lost, say) at a point that meets every row
    return np.array(res["x"]).ravel()[:N_L + 1], status, n_rows


def usable(status: str) -> bool:
    """Whether a design program's point may go on to the re-check: IPOPT converged, or stopped feasible.

    The program's point is only a candidate either way: the re-check on an independent sample decides.

    Args:
        status (str): the status :func:`design` returns.

    Returns:
        True for ``Solve_Succeeded``, ``Solved_To_Acceptable_Level`` and any status ending ``", feasible"``.
    """
    return status in ("Solve_Succeeded", "Solved_To_Acceptable_Level") or status.endswith(", feasible")


def compliance_centre(a: np.ndarray) -> np.ndarray:
    """The point about which the 6x6 law's translation-rotation coupling is symmetric (least squares).

    About r the law is ``T A T^T``, ``T = [[I, -S(r)], [0, I]]``, whose coupling block
    ``A12 - S(r) A22`` is asked to be symmetric: three linear equations in r.

    Args:
        a (np.ndarray): the 6x6 admittance (body frame, about the origin).

    Returns:
        The centre (body frame).
    """
    from admsel.spatial.lift import skew

    a12, a22 = a[:3, 3:], a[3:, 3:]

    def asym(r):
        m = a12 - skew(r) @ a22
        return np.array([m[0, 1] - m[1, 0], m[0, 2] - m[2, 0], m[1, 2] - m[2, 1]])

    b = asym(np.zeros(3))
    jac = np.stack([asym(e) - b for e in np.eye(3)], axis=1)
    return np.linalg.lstsq(jac, -b, rcond=None)[0]


def solve_spatial(spec: SpatialSpec, starts: list[np.ndarray], design_walks: int = 150, check_walks: int = 400,
                  n_mu: int = 5, seed: int = 0, max_condition: float = 1000.0, model: str = "rigid",
                  log=None) -> dict:
    """The 3-D solve: the scenario program from each start, the best re-checked (module docstring).

    Args:
        spec (SpatialSpec): the problem.
        starts (list[np.ndarray]): 6x6 SPD start admittances (spec units).
        design_walks (int): walks of the design sample (seed ``seed``).
        check_walks (int): walks of the re-check's sample (seed ``seed + 1``: independent).
        n_mu (int): friction samples of the re-check.
        seed (int): the design sample's seed.
        max_condition (float): the condition limit C on A_s.
        model (str): ``rigid`` (the default: a stick fails; the design also keeps every pushed single
            contact from sticking) or ``sliding`` (the paper's: sticks are not judged).
        log (Callable[[str], None] | None): a callable taking a line of progress, or None.

    Returns:
        The solve's report fields: ``status``, ``mu_M``, ``A`` (spec units, 6x6), ``A_scaled``,
        ``compliance_center``, ``design`` (rows, rounds, configurations), ``exact_check``, ``timing``.
    """
    say = log or (lambda s: None)
    kappa = 1.0 / (max_condition - 1.0)
    dm = scale_matrix(spec.length_scale)
    rigid = model == "rigid"

    def program(cs, x_start):
        return design(spec, cs, x_start, kappa, rigid)

    def to_spec_units(x):
        a = np.linalg.inv(dm) @ x_to_a(x, kappa) @ np.linalg.inv(dm) * spec.length_scale**2
        return 0.5 * (a + a.T)

    t0 = time.perf_counter()
    confs = configurations(spec, design_walks, seed)
    best = None
    for k, a0 in enumerate(starts):
        a_s = dm @ a0 @ dm / spec.length_scale**2
        x, status, n_rows = program(confs, a_to_x(a_s, 0.0, kappa))
        say(f"start {k + 1}/{len(starts)}: {status}, mu_M = {x[N_L]:.6f} ({n_rows} rows)")
        if usable(status) and (best is None or x[N_L] > best[0][N_L]):
            best = (x, status, n_rows)
    t_design = time.perf_counter() - t0
    if best is None:
        return {"status": "infeasible", "mu_M": None, "A": None, "A_scaled": None, "compliance_center": None,
                "design": {"configurations": len(confs), "rows": None, "rounds": 0, "model": model,
                           "k_gon": K_GON, "max_condition": max_condition,
                           "ipopt_status": None, "walks": design_walks, "seed": seed},
                "exact_check": None, "timing": {"design_s": t_design, "check_s": 0.0}}
    x, status, n_rows = best
    rounds, check, t_check = 0, None, 0.0
    check_confs = configurations(spec, check_walks, seed + 1)
    feats, v0 = spec.features(), np.array(spec.v0, float)
    for rounds in range(1, ROUNDS + 1):
        a = to_spec_units(x)
        t1 = time.perf_counter()
        check = check_spatial(spec, a, float(x[N_L]), walks=check_walks, n_mu=n_mu, seed=seed + 1, model=model)
        t_check += time.perf_counter() - t1
        say(f"round {rounds}: mu_M = {x[N_L]:.6f}, re-check {check['samples']} samples, "
            f"{check['violations']} violating")
        if check["passed"] or rounds == ROUNDS:
            break
        bad = [c for c in check_confs if any((j := judge(a, v0, c, m, feats, model)) is not None and j["failures"]
                                             for m in check["mu_grid"])]
        confs = confs + bad
        t1 = time.perf_counter()
        x_new, status_new, n_new = program(confs, x)
        t_design += time.perf_counter() - t1
        if not usable(status_new):
            say(f"round {rounds}: the program with {len(bad)} more configurations ended {status_new}")
            break
        x, status, n_rows = x_new, status_new, n_new
    a = to_spec_units(x)
    mu_program, mu_m = float(x[N_L]), float(x[N_L])
    if not check["passed"]:  # the program's mu_M is not supported: the largest the re-check passes, this A fixed
        t1 = time.perf_counter()
        mu_m, backed = back_off(lambda m: check_spatial(spec, a, m, walks=check_walks, n_mu=n_mu, seed=seed + 1,
                                                        model=model), mu_program, say)
        t_check += time.perf_counter() - t1
        check = backed or check
    return {"status": "optimal" if check["passed"] else "recheck_failed", "mu_M": mu_m,
            "A": a.tolist(), "A_scaled": x_to_a(x, kappa).tolist(),
            "compliance_center": compliance_centre(a).tolist(),
            "design": {"configurations": len(confs), "rows": n_rows, "rounds": rounds, "model": model,
                       "k_gon": K_GON, "max_condition": max_condition, "mu_program": mu_program,
                       "backed_off": mu_m < mu_program,
                       "ipopt_status": status, "walks": design_walks, "seed": seed},
            "exact_check": check, "timing": {"design_s": t_design, "check_s": t_check}}


def back_off(check, mu_high: float, say, steps: int = BACKOFF_STEPS) -> tuple[float, dict | None]:
    """The largest friction bound the re-check passes below the program's, by bisection (the A fixed).

    Where the cutting-plane rounds end with the re-check still failing, the A is kept and its mu_M
    lowered to what the independent sample supports: the largest ``mu`` of a bisection on
    ``[0, mu_high]`` (``steps`` halvings) at which ``check(mu)`` passes (every friction of its grid).

    Args:
        check (Callable[[float], dict]): ``mu -> check report`` (:func:`admsel.spatial.check.check_spatial`
            at this A).
        mu_high (float): the program's mu_M, which failed.
        say (Callable[[str], None]): a callable taking a line of progress.
        steps (int): bisection steps (the answer is within ``mu_high / 2**steps`` below the largest).

    Returns:
        ``(mu_M, its passing check)``, or ``(mu_high, None)`` if no tried mu passed.
    """
    lo, hi, best = 0.0, mu_high, None
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        rep = check(mid)
        say(f"back-off: mu = {mid:.6f}, {rep['violations']} violating")
        if rep["passed"]:
            lo, best = mid, rep
        else:
            hi = mid
    return (lo, best) if best is not None else (mu_high, None)
