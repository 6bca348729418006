"""The 3-D rigid quasi-static model for one and two point contacts (issue 21 item 2, its first piece).

The part moves by ``t = v0 + A sum_i J_i^T f_i`` (eq. (1) in 3-D: ``t = [v, omega]`` and wrenches
``[f, m]`` about the body origin, A 6x6 SPD), where contact i at the point ``p_i`` with the unit
normal ``n_i`` (pointing into the part: the direction the fixture pushes) transmits the force
``f_i`` (the wrench ``J_i^T f_i = [f_i, p_i x f_i]``) and its point moves by ``J_i t = v + omega x
p_i``. Coulomb friction on the exact (circular) cone ``|f_t| <= mu f_n``: a sliding contact's
friction is ``-mu f_n d`` along the sliding direction d.

Every mode of one contact and of two, as :mod:`admsel.exact` has them in the plane:

* ``free``: no force, the contact opens or stays (``n . J t >= 0``);
* ``slide``: ``n . J t = 0``, the tangential velocity along d, friction against it. The sliding
  direction is an angle: for each angle the normal constraint gives the force, and the
  consistent angles are the roots of the misalignment of velocity and direction, found by a scan
  of :data:`ANGLES` angles and bisection (two contacts sliding: a scan of 72 x 72 pairs and
  Newton's method from every local minimum of the residual). A root between two scan points of
  the same sign (or two roots in one scan cell) is missed: the search is dense, not exhaustive;
* ``stick``: ``J t = 0``, the force inside the cone;
* two contacts sticking: the part may still turn about the line through the points (the internal
  force along that line is free), so ``stick/stick`` is a pivot, a jam where it gives ``t = 0``.

Nothing here finds contacts (that is the geometry's, next): the contacts are given. This model is
tested against the planar one (:mod:`admsel.exact`) on the extruded peg at zero out-of-plane
misalignment, where a planar contact is a line contact, two point contacts.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from admsel.spatial.lift import skew

ANGLES = 720  # the scan of sliding directions (0.5 degree)
TOL = 1e-10


@dataclass(frozen=True)
class Mode:
    """One consistent solution of the contact problem.

    Attributes:
        name: per contact ``free``, ``slide`` or ``stick``, joined by ``/``.
        twist: the part's twist ``[v, omega]`` (body frame).
        forces: each contact's force (3-vectors; zero where free).
    """

    name: str
    twist: np.ndarray
    forces: tuple[np.ndarray, ...]


def jacobian(p: np.ndarray) -> np.ndarray:
    """``J``: the velocity of the point ``p`` under the twist ``[v, omega]`` is ``J t = v + omega x p``.

    Args:
        p (np.ndarray): the point (body frame), a 3-vector.

    Returns:
        The 3x6 matrix ``[I, -skew(p)]`` (its transpose maps a force at p to its wrench).
    """
    return np.hstack([np.eye(3), -skew(p)])


def _basis(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    e1 = np.cross(n, [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0])
    e1 /= np.linalg.norm(e1)
    return e1, np.cross(n, e1)


def _in_cone(f: np.ndarray, n: np.ndarray, mu: float) -> bool:
    fn = float(f @ n)
    return fn > TOL and float(np.linalg.norm(f - fn * n)) <= mu * fn * (1 + 1e-9) + TOL


def _roots(h, lo: float = 0.0, hi: float = 2 * np.pi, n: int = ANGLES) -> list[float]:
    """The roots of a scalar function of an angle: sign changes of a scan, refined by bisection.

    ``h`` is vectorised: it maps an array of angles to an array of values (nan where undefined).
    Every bracket is bisected at once (60 halvings).
    """
    xs = np.linspace(lo, hi, n + 1)
    ys = np.asarray(h(xs), float)
    ya, yb = ys[:-1], ys[1:]
    first = np.arange(n) == 0
    keep = np.isfinite(ya) & np.isfinite(yb) & (ya * yb <= 0) & ~((ya == 0) & ~first)
    a, b, fa = xs[:-1][keep], xs[1:][keep], ya[keep]
    alive = np.ones(len(a), bool)
    for _ in range(60):
        m = 0.5 * (a + b)
        fm = np.asarray(h(m), float)
        alive &= np.isfinite(fm)
        left = fa * fm <= 0
        b = np.where(alive & left, m, b)
        a = np.where(alive & ~left, m, a)
        fa = np.where(alive & ~left, fm, fa)
    return [float(x) for x in 0.5 * (a + b)]


def one_contact_modes(a: np.ndarray, v0: np.ndarray, p: np.ndarray, n: np.ndarray, mu: float) -> list[Mode]:
    """Every consistent mode of one point contact: free, sliding (each consistent direction), sticking.

    Args:
        a (np.ndarray): the 6x6 SPD admittance.
        v0 (np.ndarray): the nominal twist (6).
        p (np.ndarray): the contact point (body frame).
        n (np.ndarray): the unit contact normal, into the part.
        mu (float): the friction coefficient, >= 0.

    Returns:
        The consistent modes (``free``, ``slide``, ``stick``).
    """
    a, v0, p, n = (np.asarray(x, float) for x in (a, v0, p, n))
    j = jacobian(p)
    g = j @ a @ j.T
    u0 = j @ v0
    out = []
    if n @ u0 >= -TOL:
        out.append(Mode("free", v0.copy(), (np.zeros(3),)))
    e1, e2 = _basis(n)

    def slide(alpha):
        """Vectorised over the angles: direction, force and contact-point velocity (rows)."""
        al = np.asarray(alpha, float)[..., None]
        d = np.cos(al) * e1 + np.sin(al) * e2
        w = n - mu * d
        den = w @ (g @ n)  # n . G w (G symmetric)
        with np.errstate(divide="ignore", invalid="ignore"):
            phi = np.where(np.abs(den) > 1e-14, -(n @ u0) / den, np.nan)[..., None]
        return d, phi * w, u0 + phi * (w @ g)

    def h(alpha):
        d, _, u = slide(alpha)
        return np.cross(u, d) @ n

    if mu > 0:
        for alpha in _roots(h):
            d, f, u = (x[0] for x in slide([alpha]))
            if f @ n > TOL and u @ d > TOL * max(1.0, np.linalg.norm(u0)):
                out.append(Mode("slide", v0 + a @ j.T @ f, (f,)))
    else:  # frictionless: the force is along n, and any tangential velocity is consistent
        phi = -(n @ u0) / (n @ g @ n)
        if phi > TOL:
            out.append(Mode("slide", v0 + a @ j.T @ (phi * n), (phi * n,)))
    f = np.linalg.solve(g, -u0)
    if _in_cone(f, n, mu):
        out.append(Mode("stick", v0 + a @ j.T @ f, (f,)))
    return out


def _slide_slide(a, v0, js, ns, mu, starts: int = 72) -> list[Mode]:
    """Both contacts sliding: the two sliding angles solving the alignment equations (scan, then Newton)."""
    bases = [_basis(n) for n in ns]
    g = [[js[i] @ a @ js[k].T for k in range(2)] for i in range(2)]
    u0 = [j @ v0 for j in js]

    def solve(al1, al2):
        """Vectorised over the angle pairs: sliding directions, normal forces and the alignment residuals."""
        al = (np.asarray(al1, float), np.asarray(al2, float))
        ds = [np.cos(x)[..., None] * b[0] + np.sin(x)[..., None] * b[1] for x, b in zip(al, bases)]
        ws = [n - mu * d for n, d in zip(ns, ds)]
        gw = [[ws[k] @ g[i][k].T for k in range(2)] for i in range(2)]  # G_ik w_k, (..., 3)
        m = [[gw[i][k] @ ns[i] for k in range(2)] for i in range(2)]
        det = m[0][0] * m[1][1] - m[0][1] * m[1][0]
        rhs = [-(ns[i] @ u0[i]) for i in range(2)]
        with np.errstate(divide="ignore", invalid="ignore"):
            phi = [(rhs[0] * m[1][1] - m[0][1] * rhs[1]) / det, (m[0][0] * rhs[1] - rhs[0] * m[1][0]) / det]
        us = [u0[i] + phi[0][..., None] * gw[i][0] + phi[1][..., None] * gw[i][1] for i in range(2)]
        res = np.stack([np.cross(us[i], ds[i]) @ ns[i] for i in range(2)], axis=-1)
        res[np.abs(det) < 1e-14] = np.nan
        return ds, phi, ws, us, res

    grid = np.linspace(0, 2 * np.pi, starts, endpoint=False)
    g1, g2 = np.meshgrid(grid, grid, indexing="ij")
    norm = np.linalg.norm(solve(g1, g2)[4], axis=-1)
    norm = np.where(np.isfinite(norm), norm, np.inf)
    # Newton from every local minimum of the residual over the scan (periodic in both angles), all at once
    near = np.stack([np.roll(np.roll(norm, d1, 0), d2, 1) for d1 in (-1, 0, 1) for d2 in (-1, 0, 1)
                     if (d1, d2) != (0, 0)])
    seeds = np.isfinite(norm) & (norm <= near.min(axis=0))
    x = np.stack([g1[seeds], g2[seeds]], axis=-1)
    h = 1e-7
    for _ in range(50):
        r = solve(x[:, 0], x[:, 1])[4]
        jac = np.stack([(solve(x[:, 0] + h, x[:, 1])[4] - r) / h, (solve(x[:, 0], x[:, 1] + h)[4] - r) / h], axis=-1)
        det = jac[:, 0, 0] * jac[:, 1, 1] - jac[:, 0, 1] * jac[:, 1, 0]
        ok = np.isfinite(det) & (np.abs(det) > 1e-300) & np.all(np.isfinite(r), axis=-1)
        safe = np.where(ok, det, 1.0)
        step = np.stack([(jac[:, 1, 1] * r[:, 0] - jac[:, 0, 1] * r[:, 1]) / safe,
                         (jac[:, 0, 0] * r[:, 1] - jac[:, 1, 0] * r[:, 0]) / safe], axis=-1)
        x = np.where(ok[:, None], x - step, x)
    ds, phi, ws, us, res = solve(x[:, 0], x[:, 1])
    found: list[np.ndarray] = []
    out = []
    for q in range(len(x)):
        if not np.all(np.abs(res[q]) <= 1e-9) or not (phi[0][q] > TOL and phi[1][q] > TOL):
            continue
        if not all(us[i][q] @ ds[i][q] > TOL for i in range(2)):
            continue
        xq = np.mod(x[q], 2 * np.pi)
        if any(np.linalg.norm(np.angle(np.exp(1j * (xq - y)))) < 1e-6 for y in found):
            continue
        found.append(xq)
        fs = (phi[0][q] * ws[0][q], phi[1][q] * ws[1][q])
        out.append(Mode("slide/slide", v0 + a @ sum(js[k].T @ fs[k] for k in range(2)), fs))
    return out


def _stick_slide(a, v0, js, ns, mu, sticking: int) -> list[Mode]:
    """One contact sticking (its point fixed), the other sliding: a 1-D scan of the sliding angle."""
    s, q = sticking, 1 - sticking
    e1, e2 = _basis(ns[q])

    def solve(alpha):
        d = np.cos(alpha) * e1 + np.sin(alpha) * e2
        w = ns[q] - mu * d
        cols = np.hstack([js[s].T, (js[q].T @ w)[:, None]])  # unknowns: f_s (3), phi_q
        rows = np.vstack([js[s], ns[q] @ js[q]])
        m = rows @ a @ cols
        if abs(np.linalg.det(m)) < 1e-14:
            return None
        x = np.linalg.solve(m, -(rows @ v0))
        t = v0 + a @ cols @ x
        return d, x[:3], x[3] * w, t

    rows_v = np.vstack([js[s], ns[q] @ js[q]])  # (4, 6)
    base = rows_v @ a @ js[s].T  # (4, 3): the sticking force's columns
    rhs = -(rows_v @ v0)

    def h(alpha):
        """Vectorised: the sliding contact's velocity misaligned with the direction, per angle."""
        al = np.asarray(alpha, float)[..., None]
        d = np.cos(al) * e1 + np.sin(al) * e2
        w = ns[q] - mu * d
        last = (rows_v @ a @ js[q].T @ w.T).T  # (k, 4)
        m = np.concatenate([np.broadcast_to(base, (len(al), 4, 3)), last[:, :, None]], axis=2)
        det = np.linalg.det(m)
        ok = np.abs(det) >= 1e-14
        x = np.zeros((len(al), 4))
        if ok.any():
            x[ok] = np.linalg.solve(m[ok], np.broadcast_to(rhs, (int(ok.sum()), 4))[..., None])[..., 0]
        cols_w = js[q].T @ w.T  # (6, k)
        t = v0 + (a @ js[s].T @ x[:, :3].T).T + (a @ (cols_w * x[:, 3])).T
        out = np.cross(t @ js[q].T, d) @ ns[q]
        return np.where(ok, out, np.nan)

    out = []
    for alpha in _roots(h) if mu > 0 else []:
        r = solve(alpha)
        if r is None:
            continue
        d, fs, fq, t = r
        if _in_cone(fs, ns[s], mu) and fq @ ns[q] > TOL and (js[q] @ t) @ d > TOL:
            forces = (fs, fq) if s == 0 else (fq, fs)
            out.append(Mode("stick/slide" if s == 0 else "slide/stick", t, forces))
    return out


def _stick_stick(a, v0, js, ns, mu, ps) -> list[Mode]:
    """Both sticking: ``J t = 0`` leaves the turn about the line through the points; the internal force is free."""
    jj = np.vstack(js)
    g = jj @ a @ jj.T  # rank 5: the internal force k (-k) along the line does nothing
    f0, *_ = np.linalg.lstsq(g, -(jj @ v0), rcond=None)
    if np.linalg.norm(g @ f0 + jj @ v0) > 1e-9 * max(1.0, np.linalg.norm(jj @ v0)):
        return []
    k = (ps[1] - ps[0]) / np.linalg.norm(ps[1] - ps[0])
    dirs = np.r_[k, -k]
    # the cone conditions on f(s) = f0 + s dirs, each |f_t(s)| <= mu f_n(s): an interval of s per contact
    lo, hi = -np.inf, np.inf
    for i in range(2):
        f, dv, n = f0[3 * i:3 * i + 3], dirs[3 * i:3 * i + 3], ns[i]
        fn, dn = f @ n, dv @ n
        ft, dt = f - fn * n, dv - dn * n
        # (ft + s dt)^2 <= mu^2 (fn + s dn)^2 and fn + s dn > 0
        qa, qb, qc = dt @ dt - mu**2 * dn**2, 2 * (ft @ dt - mu**2 * fn * dn), ft @ ft - mu**2 * fn**2
        if abs(dn) > 1e-14:
            lo, hi = (max(lo, -fn / dn), hi) if dn > 0 else (lo, min(hi, -fn / dn))
        elif fn <= TOL:
            return []
        if abs(qa) < 1e-14:
            if abs(qb) < 1e-14:
                if qc > 1e-12:
                    return []
                continue
            lo, hi = (lo, min(hi, -qc / qb)) if qb > 0 else (max(lo, -qc / qb), hi)
            continue
        disc = qb**2 - 4 * qa * qc
        if qa > 0:
            if disc < 0:
                return []
            r1, r2 = sorted([(-qb - np.sqrt(disc)) / (2 * qa), (-qb + np.sqrt(disc)) / (2 * qa)])
            lo, hi = max(lo, r1), min(hi, r2)
        elif disc > 0:  # qa < 0: feasible outside the roots; the positive-normal side picks one
            r1, r2 = sorted([(-qb - np.sqrt(disc)) / (2 * qa), (-qb + np.sqrt(disc)) / (2 * qa)])
            if dn > 0:
                lo = max(lo, r2)
            else:
                hi = min(hi, r1)
    if not lo < hi:
        return []
    s = lo + 1.0 if np.isinf(hi) else (hi - 1.0 if np.isinf(lo) else 0.5 * (lo + hi))
    f = f0 + s * dirs
    t = v0 + a @ jj.T @ f
    return [Mode("stick/stick", t, (f[:3], f[3:]))]


def two_contact_modes(a: np.ndarray, v0: np.ndarray, ps: tuple, ns: tuple, mu: float) -> list[Mode]:
    """Every consistent mode of two point contacts (each free, sliding or sticking).

    A mode where a contact is ``free`` must leave it opening or staying (``n . J t >= 0``).

    Args:
        a (np.ndarray): the 6x6 SPD admittance.
        v0 (np.ndarray): the nominal twist (6).
        ps (tuple): the two contact points (body frame).
        ns (tuple): their unit normals, into the part.
        mu (float): the friction coefficient at both, >= 0.

    Returns:
        The consistent modes, named per contact (``free``, ``slide``, ``stick``; ``stick/stick`` a
        pivot about the line through the points, a jam where its twist is zero).
    """
    a, v0 = np.asarray(a, float), np.asarray(v0, float)
    ps = [np.asarray(p, float) for p in ps]
    ns = [np.asarray(n, float) for n in ns]
    js = [jacobian(p) for p in ps]
    out = []
    if all(n @ (j @ v0) >= -TOL for n, j in zip(ns, js)):
        out.append(Mode("free/free", v0.copy(), (np.zeros(3), np.zeros(3))))
    for i in range(2):
        o = 1 - i
        for m in one_contact_modes(a, v0, ps[i], ns[i], mu):
            if m.name != "free" and ns[o] @ (js[o] @ m.twist) >= -TOL:
                forces = (m.forces[0], np.zeros(3)) if i == 0 else (np.zeros(3), m.forces[0])
                out.append(Mode(f"{m.name}/free" if i == 0 else f"free/{m.name}", m.twist, forces))
    if mu > 0:
        out += _slide_slide(a, v0, js, ns, mu)
    else:  # frictionless: both forces along their normals, from the two normal constraints
        m = np.array([[ns[i] @ js[i] @ a @ js[k].T @ ns[k] for k in range(2)] for i in range(2)])
        if abs(np.linalg.det(m)) > 1e-14:
            phi = np.linalg.solve(m, -np.array([ns[i] @ js[i] @ v0 for i in range(2)]))
            if np.all(phi > TOL):
                fs = (phi[0] * ns[0], phi[1] * ns[1])
                out.append(Mode("slide/slide", v0 + a @ (js[0].T @ fs[0] + js[1].T @ fs[1]), fs))
    out += _stick_slide(a, v0, js, ns, mu, 0) + _stick_slide(a, v0, js, ns, mu, 1)
    out += _stick_stick(a, v0, js, ns, mu, ps)
    return out
