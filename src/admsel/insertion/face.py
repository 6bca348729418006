"""Face contact: a part edge that lies flush on a loaded fixture edge, certified as a state of its own.

A trapezoidal key in a V slot of the same angle: at the one tilt ``theta*`` where the key's side
is parallel to the slot wall, pushed against it, the side lies on the wall along a segment. The
rigid model sees two point contacts at the segment's ends, on one line with one normal: here the
key's bottom vertex on the wall (a ``{v-e}`` state) and the wall's top corner on the key's side
(an ``{e-v}`` state). The enumerator finds the two one-point states, each on its side of
``theta*``, and drops the two-point curve between them (its theta range is a single point); the
one-point rows at ``theta*`` certify a single contact's motion, which there may rotate the part
into the other contact. What the rigid model allows at such a pose, and what certifies it
(docs/insertion.md, "Face contact", Lemma 5):

* with forward friction ``(lam1, lam2)`` in ``[0, mu_M]^2``, ``M = Wn^T A W`` is a P-matrix
  (``cond8``: ``det M > 0``, ``M11 = D1 > 0``, ``M22 = D2 > 0``), so the normal forces have
  exactly one complementary solution: both contacts held, or one of them alone;
* both held leaves a translation along the line, ``v = xi t``, ``t = wn1 x wn2`` (no rotation):
  ``(h' + c |v0|) det M < 0`` (``descent``) makes it descend at the certified rate, and the
  geometric checks that its descending sense ``t_d`` slides both contacts against their friction
  (``friction_i``) make it consistent; with no rotation the measure falls at ``k h' < 0`` and
  the tilt stays inside the tube;
* one contact alone, the other separating, is the one-point state's motion at ``theta*``,
  certified by that state's rows (a reachable face pose lies in both states' boxes); at
  ``theta* = 0`` it turns the part into that state's side (``separates_i``);
* reversed friction is inconsistent (``h' det M < 0`` with ``det M > 0`` on ``[-mu_M, 0]^2``:
  the motion still descends), mixed friction is (both contacts slide the same way), and no jam
  (a Farkas piece over the segment).

:func:`face_contacts` finds the face contacts of a certified set geometrically (a pair of
one-point states whose contacts lie on one part edge and one fixture edge, parallel at a tilt
inside both theta boxes, the wall loaded: ``wn . v0 < 0``); :func:`face_rows` gives their rows,
checks and no-jam pieces; :func:`face_samples` and :func:`off_face` serve the sampled check
(:mod:`admsel.insertion.check`). A flush edge without force (``wn . v0 = 0``, the peg's side on
its wall) is left to the one-point states, as before.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from itertools import combinations

import numpy as np

from admsel import bernstein as bz
from admsel.conditions import f2p_forms
from admsel.geometry import Contact, body_pose, rot, wrenches
from admsel.initial import height, motion_axes
from admsel.rows import (SL_A, SL_AA, SL_MU2AA, SL_MUA, SL_MUAA, K, GeometricCheck, RowBlock, block, flatten, lin,
                         mesh, quad)
from admsel.spec import Spec, StateSpec

DEGREE = 4  # degree of every face form along the segment (two {e-v} wrenches: quadratic det, quartic v det)
PRESS_TOL = 1e-9  # |wn . v0| / |v0| at most this: the flush edge carries no force (left to the one-point states);
# an {e-v} contact's normal turned by the flush tilt is vertical only to rounding (8e-15 on the hexagon's side)
SEGMENT_TOL = 1e-6  # a flush segment shorter than this (times length_scale) at an end of its slide has met a point
FORWARD = ((0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0))  # (lam1, lam2) / mu_M of the descending motion
BACKWARD = ((-1.0, 0.0), (0.0, -1.0), (-1.0, -1.0))  # both frictions reversed


@dataclass(frozen=True)
class FaceContact:
    """A part edge flush on a fixture edge at the tilt ``theta``: the segment's two ends as one state.

    The poses are ``theta`` fixed and the part slid along the line by ``s`` in ``s_range``;
    contact ``i`` is then at ``delta_i = delta0[i] + rate[i] * s``.

    Attributes:
        state: the two contacts as a state (type, contacts with their delta ranges, ``theta =
            (theta, theta)``), named ``<part edge>_flush_on_<fixture edge>``.
        states: the names of the two one-point states whose contacts these are.
        part_edge: the part edge ``(A, B)``.
        fixture_edge: the fixture edge's name.
        s_range: the slide along the fixture edge's direction (length units).
        delta0: each contact's delta at ``s = 0``.
        rate: each contact's ``d delta / d s`` (+-1).
    """

    state: StateSpec
    states: tuple[str, str]
    part_edge: tuple[str, str]
    fixture_edge: str
    s_range: tuple[float, float]
    delta0: tuple[float, float]
    rate: tuple[float, float]

    @property
    def theta(self) -> float:
        """The tilt of the flush pose (radians)."""
        return self.state.theta[0]

    def deltas(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Both contacts' deltas at slides ``s``."""
        s = np.asarray(s, float)
        return self.delta0[0] + self.rate[0] * s, self.delta0[1] + self.rate[1] * s

    def as_dict(self) -> dict:
        """The report's entry: name, tilt, edges, states and each contact's delta range."""
        return {"name": self.state.name, "type": self.state.type, "theta_deg": math.degrees(self.theta),
                "part_edge": list(self.part_edge), "fixture_edge": self.fixture_edge, "states": list(self.states),
                "contacts": [{"part": c.part, "fixture": c.fixture, "delta": list(c.delta)}
                             for c in self.state.contacts]}


# --------------------------------------------------------------------------------------------
# Finding them


def _part_edges(spec: Spec, part: str) -> set[tuple[str, str]]:
    """The part edges ``(A, B)`` (polygon order) a contact's part feature lies on: a vertex's two, an edge."""
    order = spec.part_order
    pairs = {(order[i], order[(i + 1) % len(order)]) for i in range(len(order))}
    if "-" in part:
        a, b = part.split("-")
        return {(a, b) if (a, b) in pairs else (b, a)}
    return {p for p in pairs if part in p}


def _fixture_edges(spec: Spec, kind: str, fixture: str) -> set[str]:
    """The fixture edges a contact's fixture feature lies on: an edge, or the edges of a vertex."""
    if kind == "v-e":
        return {fixture}
    return {nm for nm, ends in spec.fixture_edges.items() if fixture in ends}


def flush_tilt(spec: Spec, part_edge: tuple[str, str], fixture_edge: str) -> float:
    """The tilt at which the part edge lies flush on the fixture edge (its inward normal on the edge's).

    Args:
        spec: the spec.
        part_edge: ``(A, B)``, in polygon order.
        fixture_edge: the fixture edge's name.

    Returns:
        ``theta*`` in (-pi, pi] with ``R(theta*) n_part = n_edge`` (radians).
    """
    a, b = (np.array(spec.part_vertices[k], float) for k in part_edge)
    re = (b - a) / np.linalg.norm(b - a)
    n_part = np.array([-re[1], re[0]]) * spec.orientation()
    p, q = (np.array(spec.fixture_vertices[k], float) for k in spec.fixture_edges[fixture_edge])
    e = (q - p) / np.linalg.norm(q - p)
    n_edge = np.array([-e[1], e[0]])
    return math.atan2(n_part[0] * n_edge[1] - n_part[1] * n_edge[0], float(n_part @ n_edge))


def _delta_line(con: Contact, theta: float, p_ref: np.ndarray, e: np.ndarray) -> tuple[float, float]:
    """``(delta at p_ref, d delta / d s)`` of a contact for body positions ``p_ref + s e`` at ``theta``."""
    if con.kind == "v-e":
        pt = p_ref + rot(theta, np.array(con.r))
        return float((pt - np.array(con.p0)) @ np.array(con.e)), float(e @ np.array(con.e))
    d = rot(theta, np.array(con.re))
    return float((np.array(con.v) - p_ref - rot(theta, np.array(con.q0))) @ d), float(-(e @ d))


def _interval(box: tuple[float, float], d0: float, rate: float) -> tuple[float, float]:
    """The slides ``s`` with ``d0 + rate s`` in ``box``."""
    lo, hi = sorted(((box[0] - d0) / rate, (box[1] - d0) / rate))
    return lo, hi


def _feature_length(spec: Spec, kind: str, part: str, fixture: str) -> float:
    """Length of the feature a contact's delta runs along (the fixture edge, or the part edge)."""
    if kind == "v-e":
        p, q = (np.array(spec.fixture_vertices[k], float) for k in spec.fixture_edges[fixture])
    else:
        p, q = (np.array(spec.part_vertices[k], float) for k in part.split("-"))
    return float(np.linalg.norm(q - p))


def _face_of(spec: Spec, a: StateSpec, b: StateSpec, tol: float = 1e-9) -> FaceContact | None:
    """The face contact of two one-point states, or None (not on one line, not in both boxes, or unloaded)."""
    ca, cb = a.contacts[0], b.contacts[0]
    for pe in _part_edges(spec, ca.part) & _part_edges(spec, cb.part):
        for fe in _fixture_edges(spec, ca.kind, ca.fixture) & _fixture_edges(spec, cb.kind, cb.fixture):
            th = flush_tilt(spec, pe, fe)
            if not all(st.theta[0] - tol <= th <= st.theta[1] + tol for st in (a, b)):
                continue
            pair = replace(a, name="", type=f"{ca.kind},{cb.kind}", contacts=(ca, cb), theta=(th, th), rotation=0)
            con_a, con_b = spec.contact(pair, ca), spec.contact(pair, cb)
            if abs(float(wrenches(con_a, th, 0.0)[0] @ np.array(spec.v0))) <= PRESS_TOL * np.hypot(*spec.v0[:2]):
                continue  # no force: the one-point states cover it (free motion)
            p, q = (np.array(spec.fixture_vertices[k], float) for k in spec.fixture_edges[fe])
            e = (q - p) / np.linalg.norm(q - p)
            p_ref = (p - rot(th, np.array(con_a.r)) if con_a.kind == "v-e"
                     else np.array(con_a.v) - rot(th, np.array(con_a.q0)))
            lines = [_delta_line(c, th, p_ref, e) for c in (con_a, con_b)]
            ivs = [_interval(st.contacts[0].delta, d0, r) for st, (d0, r) in zip((a, b), lines)]
            feats = [_interval((0.0, _feature_length(spec, c.kind, c.part, c.fixture)), d0, r)
                     for c, (d0, r) in zip((ca, cb), lines)]
            lo = max(min(iv[0] for iv in ivs), *(f[0] for f in feats))
            hi = min(max(iv[1] for iv in ivs), *(f[1] for f in feats))
            if min(iv[1] for iv in ivs) - max(iv[0] for iv in ivs) <= tol or hi - lo <= tol:
                continue  # the two states do not meet on this line
            ranges = [tuple(sorted((d0 + r * lo, d0 + r * hi))) for d0, r in lines]
            contacts = tuple(replace(c, delta=rg) for c, rg in zip((ca, cb), ranges))
            name = f"{pe[0]}{pe[1]}_flush_on_{fe}"
            state = replace(pair, name=name, contacts=contacts, theta_sub_boxes=1)
            return FaceContact(state, (a.name, b.name), pe, fe, (lo, hi), (lines[0][0], lines[1][0]),
                               (lines[0][1], lines[1][1]))
    return None


def face_contacts(spec_c: Spec) -> tuple[FaceContact, ...]:
    """Every face contact of a certified set: two of its one-point states flush on one line, loaded.

    The two contacts are the ends of the segment on which a part edge lies on a fixture edge (a
    part vertex on the edge, or a fixture vertex on the part edge); the tilt is where the edges
    are parallel with opposite normals, inside both states' theta boxes. The range of the slide
    is the hull of the two states' delta boxes (every face pose of either state), within both
    features. Names are made unique with ``_2``, ``_3``, ... .

    Args:
        spec_c: the certified set's spec (its states enumerated and cut to the funnel).

    Returns:
        The face contacts, in the order of the states.
    """
    ones = [st for st in spec_c.states if len(st.contacts) == 1]
    out: list[FaceContact] = []
    seen: dict[str, int] = {}
    for a, b in combinations(ones, 2):
        fc = _face_of(spec_c, a, b)
        if fc is None:
            continue
        k = seen[fc.state.name] = seen.get(fc.state.name, 0) + 1
        if k > 1:
            fc = replace(fc, state=replace(fc.state, name=f"{fc.state.name}_{k}"))
        out.append(fc)
    return tuple(out)


# --------------------------------------------------------------------------------------------
# The forms and the rows


def _height_rate(m: np.ndarray, theta: float, vx, vy):
    """``dh/dt = -m . R(theta) [vx, vy]`` for coefficient arrays ``vx, vy``."""
    c, s = math.cos(theta), math.sin(theta)
    return -(m[0] * (c * vx - s * vy) + m[1] * (s * vx + c * vy))


def face_forms(c1: Contact, c2: Contact, theta: float, d1, d2, lam1: float, lam2: float, v0: np.ndarray):
    """``(v det M, det M, phi1 det M, phi2 det M)`` of both contacts sliding with ``(lam1, lam2)``.

    ``M = Wn^T A W`` (``W = [wn1 + lam1 wt1, wn2 + lam2 wt2]``), ``phi det M = -adj(M) Wn^T v0``
    (eq. (6)) and ``v det M = v0 det M + A W (phi det M)`` (eq. (5)). ``v det M`` (..., 3, 21) and
    ``det M`` (..., 21) are coefficients over ``aa``, the forces (..., 6) over ``a``.
    """
    wn1, wt1, _ = wrenches(c1, theta, d1)
    wn2, wt2, _ = wrenches(c2, theta, d2)
    w1, w2 = wn1 + lam1 * wt1, wn2 + lam2 * wt2
    m11, m12, m21, m22 = lin(wn1, w1), lin(wn1, w2), lin(wn2, w1), lin(wn2, w2)
    nv1, nv2 = (wn1 @ v0)[..., None], (wn2 @ v0)[..., None]
    p1, p2 = -(m22 * nv1 - m12 * nv2), -(m11 * nv2 - m21 * nv1)
    det = f2p_forms(c1, c2, theta, d1, d2, lam1, lam2, v0)[1]
    eye = np.eye(3)
    v = np.stack([v0[k] * det + quad(lin(np.broadcast_to(eye[k], w1.shape), w1), p1)
                  + quad(lin(np.broadcast_to(eye[k], w2.shape), w2), p2) for k in range(3)], axis=-2)
    return v, det, p1, p2


def _corner_rows(f: dict, corners) -> list[tuple[str, np.ndarray]]:
    """z-vectors of a form bilinear in ``(lam1, lam2)`` at ``lam_i = s_i mu_M``, from its values at {0, 1}^2.

    ``f[(i, j)]`` are coefficient arrays over ``a`` (6) or ``aa`` (21); over ``a`` the form must
    be affine in each friction alone (no ``mu^2 a`` monomial exists).
    """
    c0, c1, c2 = f[(0, 0)], f[(1, 0)] - f[(0, 0)], f[(0, 1)] - f[(0, 0)]
    c12 = f[(1, 1)] - f[(1, 0)] - f[(0, 1)] + f[(0, 0)]
    lin_form = c0.shape[-1] == 6
    if lin_form and np.max(np.abs(c12)) > 1e-12 * max(1.0, float(np.max(np.abs(c0)))):
        raise ValueError("internal: a linear face form is bilinear in the frictions")
    out = []
    for s1, s2 in corners:
        z = np.zeros(c0.shape[:-1] + (K,))
        if lin_form:
            z[..., SL_A], z[..., SL_MUA] = c0, s1 * c1 + s2 * c2
        else:
            z[..., SL_AA], z[..., SL_MUAA], z[..., SL_MU2AA] = c0, s1 * c1 + s2 * c2, s1 * s2 * c12
        tag = ",".join(("-M" if s < 0 else "M") if s else "0" for s in (s1, s2))
        out.append((f"mu=({tag})", z))
    return out


def _direction(spec: Spec, fc: FaceContact, c1: Contact, c2: Contact, axes, s) -> list[GeometricCheck]:
    """The geometric checks of a face contact: pressed, one descending sense, each contact against its friction."""
    name = fc.state.name
    d1, d2 = fc.deltas(s)
    v0 = np.array(spec.v0)
    m, _ = motion_axes(spec)
    wn1, wt1, _ = wrenches(c1, fc.theta, d1)
    wn2, wt2, _ = wrenches(c2, fc.theta, d2)
    checks = [GeometricCheck(name, str(i), float(np.max(bz.certificate(wn @ v0, axes))), "presses")
              for i, wn in enumerate((wn1, wn2))]
    e1, e2 = fc.deltas(np.array(fc.s_range))
    gap = float(np.min(np.linalg.norm(c1.frame(fc.theta, e1)[3] - c2.frame(fc.theta, e2)[3], axis=-1)))
    if gap <= SEGMENT_TOL * spec.length_scale:  # the contacts meet: t = 0 there, and det M -> 0 at unequal frictions
        return checks + [GeometricCheck(name, "segment", SEGMENT_TOL * spec.length_scale - gap)]
    t = np.cross(wn1, wn2)  # a translation along the line (both normals are the line's)
    y = _height_rate(m, fc.theta, t[..., 0], t[..., 1])
    by = bz.certificate(y, axes)
    if not (np.max(by) < 0 or np.min(by) > 0):
        return checks + [GeometricCheck(name, "descends", float(min(np.max(by), np.max(-by))))]
    td = -np.sign(np.max(by)) * t
    for i, wt in enumerate((wt1, wt2)):
        checks.append(GeometricCheck(name, f"friction_{i}", float(np.max(bz.certificate(
            np.sum(wt * td, axis=-1), axes)))))
    return checks


def _separation_checks(spec: Spec, fc: FaceContact, c1: Contact, c2: Contact) -> list[GeometricCheck]:
    """At ``theta* = 0``: each contact's one-point state lies on the side into which it turns the other off.

    Contact i sliding alone keeps ``wn_i . v = 0``; the other contact j separates iff ``v . wn_j >=
    0``, i.e. ``omega ((r_j - r_i) x n) >= 0``. That motion is state i's, and its measure row
    bounds ``sign(theta) omega`` with the sign of the state's theta sub-box at 0: so the box must
    reach into that side (value -1 if it does, +1 if not). Elsewhere ``sign(theta)`` is fixed
    near ``theta*`` and there is nothing to check.
    """
    if abs(fc.theta) > 1e-12:
        return []
    boxes = {st.name: st.theta for st in spec.states}
    mid = 0.5 * (fc.s_range[0] + fc.s_range[1])
    r = [c.frame(fc.theta, d)[0] for c, d in zip((c1, c2), fc.deltas(mid))]
    n = c1.frame(fc.theta, fc.deltas(mid)[0])[1]
    out = []
    for i in range(2):
        dr = r[1 - i] - r[i]
        side = np.sign(dr[0] * n[1] - dr[1] * n[0])
        lo, hi = boxes[fc.states[i]]
        ok = hi > 0.0 if side > 0 else lo < 0.0
        out.append(GeometricCheck(fc.state.name, f"separates_{i}", -1.0 if ok else 1.0))
    return out


def face_rows(spec_c: Spec, meas) -> tuple[list[RowBlock], list[GeometricCheck], list[tuple]]:
    """The rows, geometric checks and no-jam pieces of every face contact of a certified set.

    Rows (every one Bernstein over the segment, degree :data:`DEGREE` in the slide):
    ``cond8`` ``-det M < 0`` at the corners of both quadrants; ``phi`` ``-phi_i det M < 0`` and
    ``descent`` ``(h' + c |v0|) det M < 0`` on ``[0, mu_M]^2``; ``descent`` ``h' det M < 0`` on
    ``[-mu_M, 0]^2`` (reversed friction would need a rising motion).

    Args:
        spec_c: the certified set's spec.
        meas: its measure (:class:`admsel.insertion.certified.Measure`: ``descent``, ``v0_norm``).

    Returns:
        ``(blocks, checks, pieces)``; each piece is ``(label, theta, deltas, gens)`` as
        :class:`admsel.insertion.rows.NoJamPiece` takes them.
    """
    blocks: list[RowBlock] = []
    checks: list[GeometricCheck] = []
    pieces: list[tuple] = []
    v0 = np.array(spec_c.v0)
    m, _ = motion_axes(spec_c)
    cvel = meas.descent * meas.v0_norm
    for fc in face_contacts(spec_c):
        st = fc.state
        c1, c2 = (spec_c.contact(st, c) for c in st.contacts)
        rows: dict[str, tuple[list, list]] = {}
        for k, (lo, hi) in enumerate(bz.split(*fc.s_range, st.delta_sub_boxes)):
            axes = [bz.PolyAxis(lo, hi, DEGREE)]
            (s,) = mesh(axes)
            checks += _direction(spec_c, fc, c1, c2, axes, s)
            d1, d2 = fc.deltas(s)
            f = {(i, j): face_forms(c1, c2, fc.theta, d1, d2, float(i), float(j), v0) for i in (0, 1) for j in (0, 1)}
            det = {key: v[1] for key, v in f.items()}
            rise = {key: _height_rate(m, fc.theta, v[0][..., 0, :], v[0][..., 1, :]) for key, v in f.items()}
            (wn1, wt1), (wn2, wt2) = (wrenches(c, fc.theta, d)[:2] for c, d in ((c1, d1), (c2, d2)))
            diag1 = {(i, j): -lin(wn1, wn1 + i * wt1) for i, j in f}  # -M11 = -D1(lam1), eq. (8)
            diag2 = {(i, j): -lin(wn2, wn2 + j * wt2) for i, j in f}
            families = [("cond8", "-", {key: -x for key, x in det.items()}, FORWARD[1:] + BACKWARD),
                        ("cond8", "D1", diag1, FORWARD[1:2]), ("cond8", "D2", diag2, FORWARD[2:3]),
                        ("descent", "-", {key: rise[key] + cvel * det[key] for key in f}, FORWARD),
                        ("descent", "back", rise, BACKWARD)]
            for fam, feat, form, corners in families:
                for tag, z in _corner_rows(form, corners):
                    r, labs = flatten(bz.certificate(z, axes), axes, f"{fam}|{st.name}|{feat}|s{k}")
                    acc = rows.setdefault(fam, ([], []))
                    acc[0].append(r)
                    acc[1].extend(f"{x}|{tag}" for x in labs)
        checks += _separation_checks(spec_c, fc, c1, c2)
        blocks += [block(fam, st.name, r, lab) for fam, (r, lab) in rows.items()]
        pieces.append(_face_piece(fc, c1, c2))
    return blocks, checks, pieces


def _face_piece(fc: FaceContact, c1: Contact, c2: Contact) -> tuple:
    """The no-jam piece of a face contact: both contacts' cone generators at the segment's ends.

    The wrenches are linear in delta at the fixed tilt, so every configuration's generators lie
    in the convex hull of these; a ``{v-e}`` contact's wrench does not move along the segment.
    """
    gens = []
    for con, (lo, hi) in zip((c1, c2), (c.delta for c in fc.state.contacts)):
        for d in ((lo,) if con.kind == "v-e" else (lo, hi)):
            wn, wt, _ = wrenches(con, fc.theta, d)
            gens += [np.stack([wn, sgn * wt], axis=-1) for sgn in (1.0, -1.0)]
    deg = math.degrees(fc.theta)
    return (f"{fc.state.name}|piece0|theta=[{deg:.4f},{deg:.4f}]", (fc.theta, fc.theta),
            tuple(c.delta for c in fc.state.contacts), np.array(gens))


# --------------------------------------------------------------------------------------------
# The sampled check


def face_samples(spec_c: Spec, fc: FaceContact, n: int, mus: np.ndarray, tube=None):
    """A face contact sampled at ``n`` slides, crossed with (mu1, mu2) grids (as two-point samples).

    Args:
        spec_c: the certified set's spec.
        fc: the face contact.
        n: slides along its segment.
        mus: the friction grid of each contact.
        tube: the tilt tube (:class:`admsel.insertion.tube.Tube`), or None for the V-measure.

    Returns:
        ``(th, (delta1, delta2), (mu1, mu2), (wn1, wt1), (wn2, wt2), kw)``, every array of shape
        ``(n, n_mu, n_mu)`` (the wrenches with a trailing axis of 3), as
        :func:`admsel.geometry.two_point_samples`; ``kw`` the tube's ``slope`` and ``rate_mask``
        for the check's judge (the rate is checked where the flush tilt is on the tube's boundary),
        empty for the measure.
    """
    c1, c2 = (spec_c.contact(fc.state, c) for c in fc.state.contacts)
    s, m1, m2 = np.meshgrid(np.linspace(*fc.s_range, n), mus, mus, indexing="ij")
    g1, g2 = fc.deltas(s)
    th = np.full(s.shape, fc.theta)
    wn1, wt1, _ = wrenches(c1, th, g1)
    wn2, wt2, _ = wrenches(c2, th, g2)
    kw = {}
    if tube is not None:
        h = height(spec_c, body_pose(c1, th, g1))
        kw = {"slope": tube.slope_below(h), "rate_mask": np.abs(th) >= tube.bound(h) - 1e-12}
    return th, (g1, g2), (m1, m2), (wn1, wt1), (wn2, wt2), kw


def off_face(faces: tuple[FaceContact, ...], state: StateSpec, th: np.ndarray, de: np.ndarray, *more: np.ndarray,
             tol: float = 1e-12) -> tuple[np.ndarray, ...]:
    """A one-point state's samples without its face poses (flattened), which the face contact judges.

    At the flush tilt, with the slide inside the face contact's range, the pose is a face pose:
    its motions are the face contact's (both contacts, or one separating), not a single contact's.

    Args:
        faces: the certified set's face contacts (:func:`face_contacts`).
        state: the one-point state.
        th: its samples' tilts.
        de: their deltas (the same shape).
        *more: arrays of the same shape that go with the samples (frictions, slopes, ...).
        tol: how close to the flush tilt a sample counts as flush.

    Returns:
        ``(th, de, *more)`` of the other samples, 1-D (all of them, flattened, if the state has no face).
    """
    arrays = [np.ravel(x) for x in (th, de, *more)]
    th, de = arrays[0], arrays[1]
    keep = np.ones(th.shape, bool)
    for fc in faces:
        if state.name not in fc.states:
            continue
        i = fc.states.index(state.name)
        s = (de - fc.delta0[i]) / fc.rate[i]
        keep &= ~((np.abs(th - fc.theta) <= tol) & (s >= fc.s_range[0] - 1e-9) & (s <= fc.s_range[1] + 1e-9))
    return tuple(x[keep] for x in arrays)
