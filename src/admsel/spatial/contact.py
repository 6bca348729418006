"""Contacts between a convex polyhedral part and convex fixture pieces (issue 21 item 2): finding them at a pose,
and contact configurations sampled by translating the part until it touches.

Why our own narrow phase: the sampled check needs the *exact* contact features of a pose where the part
touches without penetrating (which part vertex lies on which fixture face, which edges cross, with
their points and normals), and the translation at which the next feature pair comes into contact.
A collision library answers a different question (a penetration depth and one or a few contact
points of a pair of overlapping solids, e.g. MuJoCo's MPR/GJK-EPA): its normal is approximate at zero
depth and it does not name the features. For convex polytopes both answers are a few lines of
linear algebra over vertices, faces and edges, vectorised below.

Contact kinds (the planar ``{v-e}``/``{e-v}`` in 3-D), each with a point and a unit normal that
points **into the part** (the direction the fixture pushes):

* ``v-f``: a part vertex on a fixture piece's face (normal: the face's outward normal);
* ``f-v``: a fixture vertex on a part face (normal: minus the part face's outward normal);
* ``e-e``: a part edge crossing a fixture edge, not parallel (normal: their cross product, toward
  the part).

A face-to-face or edge-to-face contact is found as the point contacts of the vertices and edge
crossings that bound it (within the tolerance), as a physics engine represents it.

Configurations (:func:`drop`): the part at a sampled orientation starts above the fixture and is
translated along the world's -z projected onto the plane of the contacts it has (so every contact it
has is kept, up to the moment its point leaves its face or edge), to the next translation at which a
new feature pair touches; each new contact set is a configuration. One walk gives a one-contact
configuration, then a two-contact one as the part slides on the first contact, then a three-contact
one, until the contacts leave no descending translation or the part is seated. It samples the
configurations the insertion reaches by translation; rotations are the sampled orientations'.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from admsel.spatial.spec import Polyhedron, SpatialSpec, rotation

KINDS = ("v-f", "f-v", "e-e")
TOL = 1e-9  # contact tolerance, relative to the spec's length scale
MAX_LEGS = 6  # translations per walk


@dataclass(frozen=True)
class Contact3D:
    """One point contact (world frame).

    Attributes:
        kind: ``v-f``, ``f-v`` or ``e-e``.
        point: the contact point.
        normal: the unit normal into the part.
        key: which features: ``(kind, part feature, piece, piece feature)`` (vertex, face or edge indices).
    """

    kind: str
    point: tuple[float, float, float]
    normal: tuple[float, float, float]
    key: tuple


@dataclass(frozen=True)
class Configuration:
    """A pose of the part at which it touches the fixture.

    Attributes:
        angles: ``(tilt_x, tilt_y, yaw)``, radians (:func:`admsel.spatial.spec.rotation`).
        position: the body origin (world).
        contacts: the contacts at that pose.
    """

    angles: tuple[float, float, float]
    position: tuple[float, float, float]
    contacts: tuple[Contact3D, ...]

    @property
    def state(self) -> str:
        """The contact state's name: the kinds, sorted, as the planar ``{e-v,v-e}``."""
        return "{" + ",".join(sorted(c.kind for c in self.contacts)) + "}"

    def rotation(self) -> np.ndarray:
        """The orientation ``R``."""
        return rotation(*self.angles)


def edges(p: Polyhedron) -> np.ndarray:
    """The polyhedron's edges, each once: pairs of vertex indices (from the face loops).

    Args:
        p (Polyhedron): the polyhedron.

    Returns:
        An (m, 2) integer array, each row sorted.
    """
    out = set()
    for f in p.faces:
        for i in range(len(f)):
            a, b = f[i], f[(i + 1) % len(f)]
            out.add((min(a, b), max(a, b)))
    return np.array(sorted(out), int)


@dataclass(frozen=True)
class Solid:
    """A convex polyhedron placed in the world: vertices, face planes ``n . x <= o``, edges.

    Attributes:
        vertices: (nv, 3).
        normals: (nf, 3) outward unit normals.
        offsets: (nf,).
        edges: (ne, 2) vertex indices.
        faces: each face's vertex indices.
    """

    vertices: np.ndarray
    normals: np.ndarray
    offsets: np.ndarray
    edges: np.ndarray
    faces: tuple[tuple[int, ...], ...]

    @staticmethod
    def of(p: Polyhedron, r: np.ndarray | None = None, t: np.ndarray | None = None) -> "Solid":
        """The polyhedron moved by ``x -> R x + t``.

        Args:
            p (Polyhedron): the polyhedron (its own frame).
            r (np.ndarray | None): the rotation (identity).
            t (np.ndarray | None): the translation (zero).

        Returns:
            The placed solid.
        """
        r = np.eye(3) if r is None else np.asarray(r, float)
        t = np.zeros(3) if t is None else np.asarray(t, float)
        n = np.array(p.normals, float) @ r.T
        return Solid(p.array() @ r.T + t, n, np.array(p.offsets, float) + n @ t, edges(p), p.faces)

    def moved(self, d: np.ndarray) -> "Solid":
        """Translated by ``d``.

        Args:
            d (np.ndarray): the translation.

        Returns:
            The translated solid.
        """
        return Solid(self.vertices + d, self.normals, self.offsets + self.normals @ d, self.edges, self.faces)

    def centroid(self) -> np.ndarray:
        """The vertices' mean (inside the solid)."""
        return self.vertices.mean(axis=0)


def vertex_face(xs: np.ndarray, s: Solid, tol: float) -> list[tuple[int, int]]:
    """Points of ``xs`` lying on a face of the convex solid ``s`` (within ``tol``), not inside it.

    Args:
        xs (np.ndarray): points, (n, 3).
        s (Solid): the solid.
        tol (float): the distance tolerance.

    Returns:
        ``(point index, face index)`` pairs: the point is within ``tol`` of the face's plane and
        within ``tol`` of every other face's half-space. A point on an edge or a vertex of the solid
        is on several faces: one pair each.
    """
    d = xs @ s.normals.T - s.offsets  # (n, nf): signed distance to each face plane
    ok = (np.abs(d) <= tol) & (d.max(axis=1, keepdims=True) <= tol)
    return [(int(i), int(f)) for i, f in zip(*np.nonzero(ok))]


def _segment_params(a, e1, c, e2):
    """Closest points of the lines ``a + s e1`` and ``c + r e2``, vectorised: ``(s, r, distance)`` (nan if parallel)."""
    w = a - c
    aa, bb, cc = np.sum(e1 * e1, -1), np.sum(e1 * e2, -1), np.sum(e2 * e2, -1)
    dd, ee = np.sum(e1 * w, -1), np.sum(e2 * w, -1)
    den = aa * cc - bb * bb
    with np.errstate(divide="ignore", invalid="ignore"):
        par = den <= 1e-12 * aa * cc
        s = np.where(par, np.nan, (bb * ee - cc * dd) / den)
        r = np.where(par, np.nan, (aa * ee - bb * dd) / den)
    dist = np.linalg.norm(w + s[..., None] * e1 - r[..., None] * e2, axis=-1)
    return s, r, dist


def edge_edge(part: Solid, piece: Solid, tol: float) -> list[tuple[int, int, np.ndarray, np.ndarray]]:
    """Crossing edges of the part and a piece (within ``tol``, both interior, not parallel).

    Args:
        part (Solid): the part, placed.
        piece (Solid): the fixture piece.
        tol (float): the distance tolerance.

    Returns:
        ``(part edge, piece edge, point, normal into the part)`` for every crossing pair whose
        common normal separates the two solids (each on its own side): the edges of touching convex
        solids, not of overlapping ones.
    """
    pa, pb = part.vertices[part.edges[:, 0]], part.vertices[part.edges[:, 1]]
    qa, qb = piece.vertices[piece.edges[:, 0]], piece.vertices[piece.edges[:, 1]]
    a, e1 = pa[:, None, :], (pb - pa)[:, None, :]
    c, e2 = qa[None, :, :], (qb - qa)[None, :, :]
    s, r, dist = _segment_params(a, e1, c, e2)
    lens = np.minimum(np.linalg.norm(e1, axis=-1), np.linalg.norm(e2, axis=-1))
    eps = tol / np.maximum(lens, tol)
    with np.errstate(invalid="ignore"):
        ok = (dist <= tol) & (s > eps) & (s < 1 - eps) & (r > eps) & (r < 1 - eps)
    out = []
    cp, cq = part.centroid(), piece.centroid()
    for i, k in zip(*np.nonzero(ok)):
        n = np.cross(e1[i, 0], e2[0, k])
        n /= np.linalg.norm(n)
        x = a[i, 0] + s[i, k] * e1[i, 0]
        if n @ (cp - x) < 0:
            n = -n
        # the part on the normal's side, the piece on the other: a separating plane through the crossing
        if ((piece.vertices - x) @ n <= tol * 10).all() and ((part.vertices - x) @ n >= -tol * 10).all() \
                and n @ (cq - x) < 0:
            out.append((int(i), int(k), x, n))
    return out


def contacts_at(part: Solid, pieces: dict[str, Solid], tol: float) -> tuple[Contact3D, ...]:
    """Every point contact between the placed part and the fixture pieces.

    Args:
        part (Solid): the part, placed.
        pieces (dict[str, Solid]): the fixture pieces by name.
        tol (float): the distance tolerance.

    Returns:
        The contacts, in a fixed order (pieces in the spec's order; ``v-f``, ``f-v``, ``e-e``).
    """
    out = []
    for name, q in pieces.items():
        for i, f in vertex_face(part.vertices, q, tol):
            out.append(Contact3D("v-f", tuple(part.vertices[i]), tuple(q.normals[f]), ("v-f", i, name, f)))
        for k, f in vertex_face(q.vertices, part, tol):
            out.append(Contact3D("f-v", tuple(q.vertices[k]), tuple(-part.normals[f]), ("f-v", f, name, k)))
        for i, k, x, n in edge_edge(part, q, tol):
            out.append(Contact3D("e-e", tuple(x), tuple(n), ("e-e", i, name, k)))
    return tuple(out)


def penetration(part: Solid, pieces: dict[str, Solid]) -> float:
    """How deep the part overlaps a piece (0 if it does not): the largest separating-axis overlap's minimum.

    For each pair the overlap along every face normal of both and every edge-pair cross product
    (the separating axis theorem for convex polytopes); the pair's penetration is the smallest
    overlap, and the result the largest over the pieces.

    Args:
        part (Solid): the part, placed.
        pieces (dict[str, Solid]): the fixture.

    Returns:
        The depth (>= 0).
    """
    worst = 0.0
    pe = part.vertices[part.edges[:, 1]] - part.vertices[part.edges[:, 0]]
    for q in pieces.values():
        qe = q.vertices[q.edges[:, 1]] - q.vertices[q.edges[:, 0]]
        cr = np.cross(pe[:, None, :], qe[None, :, :]).reshape(-1, 3)
        nrm = np.linalg.norm(cr, axis=1)
        axes = np.vstack([part.normals, q.normals, cr[nrm > 1e-9] / nrm[nrm > 1e-9, None]])
        a, b = part.vertices @ axes.T, q.vertices @ axes.T
        overlap = np.minimum(a.max(0) - b.min(0), b.max(0) - a.min(0))
        worst = max(worst, float(overlap.min()))
    return worst


def next_contact(part: Solid, pieces: dict[str, Solid], u: np.ndarray, exclude: set, tol: float) -> float:
    """How far the part translates along the unit ``u`` until a new feature pair touches (inf if none).

    Events: a part vertex entering a piece through a face, a piece vertex entering the part, a part
    edge crossing a piece edge. For convex solids the first touch under translation is one of them.

    Args:
        part (Solid): the part, placed, not penetrating.
        pieces (dict[str, Solid]): the fixture.
        u (np.ndarray): the unit direction.
        exclude (set): keys of contacts the part has (they stay in touch along u).
        tol (float): the distance tolerance.

    Returns:
        The distance (> tol), or inf.
    """
    best = np.inf
    for name, q in pieces.items():
        for xs, s, sign, kind in ((part.vertices, q, 1.0, "v-f"), (q.vertices, part, -1.0, "f-v")):
            nu = s.normals @ (sign * u)  # (nf,)
            gap = s.offsets[None, :] - xs @ s.normals.T  # (n, nf) >= 0 outside that face's half-space
            with np.errstate(divide="ignore", invalid="ignore"):
                lam = np.where(nu[None, :] < -1e-12, gap / nu[None, :], np.inf)
            lam = np.where(lam > tol, lam, np.inf)
            for i, f in zip(*np.nonzero(np.isfinite(lam))):
                key = ("v-f", int(i), name, int(f)) if kind == "v-f" else ("f-v", int(f), name, int(i))
                if lam[i, f] >= best or key in exclude:
                    continue
                x = xs[i] + sign * lam[i, f] * u
                if (x @ s.normals.T - s.offsets).max() <= tol * 10:
                    best = float(lam[i, f])
        pa, pb = part.vertices[part.edges[:, 0]], part.vertices[part.edges[:, 1]]
        qa, qb = q.vertices[q.edges[:, 0]], q.vertices[q.edges[:, 1]]
        e1, e2 = (pb - pa)[:, None, :], (qb - qa)[None, :, :]
        rhs = qa[None, :, :] - pa[:, None, :]
        m = np.stack([np.broadcast_to(e1, rhs.shape), -np.broadcast_to(e2, rhs.shape),
                      np.broadcast_to(u, rhs.shape)], axis=-1)
        det = np.linalg.det(m)
        good = np.abs(det) > 1e-12
        sol = np.full(rhs.shape, np.nan)
        sol[good] = np.linalg.solve(m[good], rhs[good][..., None])[..., 0]
        with np.errstate(invalid="ignore"):
            ok = good & (sol[..., 0] > 0) & (sol[..., 0] < 1) & (sol[..., 1] > 0) & (sol[..., 1] < 1) & \
                (sol[..., 2] > tol)
        for i, k in zip(*np.nonzero(ok)):
            if sol[i, k, 2] < best and ("e-e", int(i), name, int(k)) not in exclude:
                best = float(sol[i, k, 2])
    return best


def placed_fixture(spec: SpatialSpec) -> dict[str, Solid]:
    """The fixture's pieces as solids (world frame).

    Args:
        spec (SpatialSpec): the problem.

    Returns:
        The pieces by name.
    """
    return {k: Solid.of(p) for k, p in spec.fixture.items()}


def descent(normals: list[np.ndarray]) -> np.ndarray | None:
    """World -z projected onto the plane orthogonal to the contact normals (unit), or None if nothing is left.

    Args:
        normals (list[np.ndarray]): the contacts' normals.

    Returns:
        The unit direction, or None where the normals leave no descending translation.
    """
    g = np.array([0.0, 0.0, -1.0])
    if normals:
        nn = np.array(normals)
        q, _ = np.linalg.qr(nn.T)
        rank = np.linalg.matrix_rank(nn, tol=1e-9)
        q = q[:, :rank]
        g = g - q @ (q.T @ g)
    n = np.linalg.norm(g)
    return g / n if n > 1e-9 else None


def degenerate(contacts: tuple[Contact3D, ...], tol: float) -> bool:
    """True if two contacts share a point: a vertex on an edge or vertex of the other solid, or on a seam of pieces.

    There the normal is not unique (nor is the piece face a surface, on a seam between pieces);
    such poses are a null set of the configurations, and :func:`drop` ends its walk at one.

    Args:
        contacts (tuple[Contact3D, ...]): the contacts of a pose.
        tol (float): the distance tolerance.

    Returns:
        Whether any two contact points lie within ``10 tol``.
    """
    pts = np.array([c.point for c in contacts])
    d = np.linalg.norm(pts[:, None, :] - pts[None, :, :], axis=-1)
    return bool((d[np.triu_indices(len(pts), 1)] <= 10 * tol).any())


def drop(spec: SpatialSpec, angles: tuple[float, float, float], xy: tuple[float, float],
         fixture: dict[str, Solid] | None = None) -> list[Configuration]:
    """The contact configurations of one walk: the part at ``angles`` lowered from above ``xy`` (module docstring).

    A configuration is kept while the body origin lies within the misalignment's lateral bounds and
    the part is above the seated height (the fixture's bottom plus the cut-off).

    Args:
        spec (SpatialSpec): the problem.
        angles (tuple[float, float, float]): ``(tilt_x, tilt_y, yaw)``, radians.
        xy (tuple[float, float]): the body origin's start (lateral).
        fixture (dict[str, Solid] | None): the placed fixture (:func:`placed_fixture`; computed if None).

    Returns:
        The configurations met, in order (one per new contact set), up to the first degenerate one
        (:func:`degenerate`), which is not kept.
    """
    fx = placed_fixture(spec) if fixture is None else fixture
    tol = TOL * spec.length_scale
    r = rotation(*angles)
    body = Solid.of(spec.part, r)
    low = float(body.vertices[:, 2].min())
    pos = np.array([xy[0], xy[1], spec.fixture_top() - low + spec.length_scale])
    seated = spec.fixture_bottom() + spec.cut_off
    m = spec.misalignment
    out: list[Configuration] = []
    have: tuple[Contact3D, ...] = ()
    for _ in range(MAX_LEGS):
        u = descent([np.array(c.normal) for c in have])
        if u is None:
            break
        part = body.moved(pos)
        lam = next_contact(part, fx, u, {c.key for c in have}, tol)
        room = (float(part.vertices[:, 2].min()) - seated) / -u[2]
        if not lam < room:
            break
        pos = pos + lam * u
        have = contacts_at(body.moved(pos), fx, tol)
        if not have or degenerate(have, tol):
            break
        if abs(pos[0]) > m.lateral_x or abs(pos[1]) > m.lateral_y:
            break
        out.append(Configuration(tuple(float(a) for a in angles), tuple(float(x) for x in pos), have))
    return out
