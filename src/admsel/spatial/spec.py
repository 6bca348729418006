"""3-D problem specs (``dimension: 3``): YAML in, frozen dataclasses out, validated once at the boundary.

The format is documented in ``docs/spatial.md``. A spatial spec holds a convex polyhedral part (its
vertices; its faces are those of their convex hull, :func:`polyhedron`), a fixture of convex
polyhedral pieces (each a list of vertices), the nominal twist ``v0 = [vx, vy, vz, wx, wy, wz]``
(translation only, along -z: the insertion direction), the misalignment bounds (tilts about x and y,
yaw about z, lateral offsets along x and y), the initial set within them and the cut-off. Every
error is a :class:`admsel.errors.SpecError` with the one-line message of the planar specs
(``FILE: PATH.TO.FIELD: what is wrong (expected ...)``).

Frames, as in 2-D: the world frame is the body frame at the mated pose, so a feature point's mated
location has its own body coordinates, and the fixture is given in it. Twists are ``[v, omega]``
and wrenches ``[f, m]``, both about the body origin, translation first.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from admsel.errors import SpecError
from admsel.spec import MAX_ABS, SCHEMA_VERSIONS, Validator, describe, load_document

DIMENSIONS = (2, 3)
DEFAULT_HEIGHT = 0.02  # initial.height, relative to length_scale (as in 2-D)
DEFAULT_CUT_OFF = 0.3  # the planar peg's (R4)
COPLANAR = 1e-9  # hull facets whose planes differ by less than this (relative) are one face


@dataclass(frozen=True)
class Polyhedron:
    """A convex polyhedron: its vertices and the faces of their convex hull.

    Attributes:
        vertices: the vertices as given, (n, 3) as tuples.
        faces: each face's vertex indices, counter-clockwise seen from outside.
        normals: each face's outward unit normal.
        offsets: each face's plane ``n . x = offset`` (the solid is ``n . x <= offset`` for every face).
        volume: the enclosed volume.
    """

    vertices: tuple[tuple[float, float, float], ...]
    faces: tuple[tuple[int, ...], ...]
    normals: tuple[tuple[float, float, float], ...]
    offsets: tuple[float, ...]
    volume: float

    def array(self) -> np.ndarray:
        """The vertices, (n, 3).

        Returns:
            A float array.
        """
        return np.array(self.vertices, float)


@dataclass(frozen=True)
class Misalignment:
    """The largest misalignment of each coordinate of the part's pose (``|error| <= bound``), world frame.

    Attributes:
        tilt_x_deg: rotation about x, degrees, in (0, 90).
        tilt_y_deg: rotation about y, degrees, in (0, 90).
        yaw_deg: rotation about z (the insertion axis), degrees, in [0, 180].
        lateral_x: offset of the body origin along x from its mated position, >= 0.
        lateral_y: offset along y, >= 0.
    """

    tilt_x_deg: float
    tilt_y_deg: float
    yaw_deg: float
    lateral_x: float
    lateral_y: float


@dataclass(frozen=True)
class Initial3D:
    """Where insertions start: a box of poses, the part's lowest point ``height`` above the fixture's top.

    The pose is ``R = Rz(yaw) Ry(tilt_y) Rx(tilt_x)`` about the body origin, the origin at ``(x, y)``
    laterally. Every range lies within the :class:`Misalignment` bounds (default: all of them).

    Attributes:
        tilt_x_deg: range of the tilt about x, degrees.
        tilt_y_deg: range of the tilt about y, degrees.
        yaw_deg: range of the yaw, degrees.
        x: range of the lateral offset along x.
        y: range of the lateral offset along y.
        height: gap between the part's lowest point and the fixture's highest point at the start.
    """

    tilt_x_deg: tuple[float, float]
    tilt_y_deg: tuple[float, float]
    yaw_deg: tuple[float, float]
    x: tuple[float, float]
    y: tuple[float, float]
    height: float


@dataclass(frozen=True)
class SpatialSpec:
    """A validated 3-D problem (``dimension: 3``).

    Attributes:
        name: the problem's name.
        file: the file as the user named it.
        sha256: the file's hash.
        part_names: the part's vertex names, in order.
        part: the part (body frame).
        feature_points: names of the part vertices whose approach the error-reduction condition asks for.
        fixture: the fixture's convex pieces by name (world frame).
        v0: the nominal twist ``[vx, vy, vz, wx, wy, wz]`` (body frame; translation along -z only).
        misalignment: the misalignment bounds.
        initial: the initial set.
        cut_off: a trial is seated when the part's lowest point is this far above the fixture's bottom.
        length_scale: L, the characteristic length (default: half the part's extent across the insertion).
        dimension: 3.
    """

    name: str
    file: str
    sha256: str
    part_names: tuple[str, ...]
    part: Polyhedron
    feature_points: tuple[str, ...]
    fixture: dict[str, Polyhedron]
    v0: tuple[float, float, float, float, float, float]
    misalignment: Misalignment
    initial: Initial3D
    cut_off: float
    length_scale: float
    dimension: int = 3

    def features(self) -> np.ndarray:
        """The feature points (body frame = their mated world locations), (n, 3).

        Returns:
            A float array.
        """
        idx = [self.part_names.index(k) for k in self.feature_points]
        return self.part.array()[idx]

    def fixture_top(self) -> float:
        """The fixture's highest z."""
        return max(float(p.array()[:, 2].max()) for p in self.fixture.values())

    def fixture_bottom(self) -> float:
        """The fixture's lowest z where the part can reach: the lowest point under the part's footprint.

        The highest top face of a piece that lies under the part's mated position (its x-y hull
        contains the body origin's projection), else the fixture's lowest z.
        """
        under = [float(p.array()[:, 2].max()) for p in self.fixture.values() if _contains_xy(p, 0.0, 0.0)]
        return min(under) if under else min(float(p.array()[:, 2].min()) for p in self.fixture.values())


def _contains_xy(p: Polyhedron, x: float, y: float) -> bool:
    """True if the piece's vertical projection contains ``(x, y)``."""
    import shapely

    return bool(shapely.MultiPoint([tuple(v[:2]) for v in p.vertices]).convex_hull.buffer(1e-12).contains(
        shapely.Point(x, y)))


def polyhedron(points: np.ndarray) -> Polyhedron:
    """The convex polyhedron of a point set: faces from their convex hull (qhull, via scipy).

    Coplanar hull triangles are merged into one face (planes within :data:`COPLANAR` of the
    polyhedron's size), each face's vertices ordered counter-clockwise seen from outside.

    Args:
        points (np.ndarray): the vertices, (n, 3), n >= 4.

    Returns:
        The polyhedron.

    Raises:
        ValueError: the points do not span a solid, or one of them is not a vertex of the hull
            (inside it, or on a face or an edge); the message says which.
    """
    from scipy.spatial import ConvexHull, QhullError

    pts = np.asarray(points, float)
    if pts.ndim != 2 or pts.shape[1] != 3 or len(pts) < 4:
        raise ValueError(f"has {len(pts)} vertices (expected at least 4 vertices spanning a solid)")
    size = float(np.ptp(pts, axis=0).max())
    try:
        hull = ConvexHull(pts)
    except QhullError:
        raise ValueError("is flat or degenerate (expected vertices that span a solid)") from None
    if hull.volume <= 1e-12 * size**3:
        raise ValueError("is flat or degenerate (expected vertices that span a solid)")
    planes: list[tuple[np.ndarray, float]] = []
    members: list[set[int]] = []
    for eq, simplex in zip(hull.equations, hull.simplices):
        n, off = eq[:3], -eq[3]
        for k, (m, o) in enumerate(planes):
            if np.linalg.norm(m - n) < COPLANAR * 10 and abs(o - off) < COPLANAR * max(size, 1.0) * 10:
                members[k] |= set(int(i) for i in simplex)
                break
        else:
            planes.append((n, off))
            members.append(set(int(i) for i in simplex))
    on_hull = set(int(i) for i in hull.vertices)
    inside = [i for i in range(len(pts)) if i not in on_hull]
    if inside:
        raise ValueError(f"vertex {inside[0]} is not a corner of the convex hull (expected the corners of a "
                         "convex polyhedron, each once)")
    faces, normals, offsets = [], [], []
    for (n, off), idx in zip(planes, members):
        corners = [i for i in sorted(idx) if i in on_hull]
        c = pts[corners].mean(axis=0)
        u = pts[corners[0]] - c
        u /= np.linalg.norm(u)
        w = np.cross(n, u)
        ang = [math.atan2(float((pts[i] - c) @ w), float((pts[i] - c) @ u)) for i in corners]
        faces.append(tuple(int(corners[j]) for j in np.argsort(ang)))
        normals.append(tuple(float(x) for x in n))
        offsets.append(float(off))
    return Polyhedron(tuple(tuple(float(x) for x in p) for p in pts), tuple(faces), tuple(normals), tuple(offsets),
                      float(hull.volume))


def spec_dimension(doc: Any) -> int:
    """The ``dimension:`` a spec document declares (2 where it declares none, or is not a mapping).

    Args:
        doc (Any): the parsed YAML document.

    Returns:
        2 or the value given (validated by the parser that reads it).
    """
    if isinstance(doc, dict) and "dimension" in doc:
        d = doc["dimension"]
        return d if isinstance(d, int) and not isinstance(d, bool) else -1
    return 2


def load_spatial(path: str | Path) -> SpatialSpec:
    """Read, parse and validate a 3-D spec file.

    Args:
        path (str | Path): the YAML file.

    Returns:
        The spec.

    Raises:
        SpecError: a one-line message naming the file and the field.
    """
    doc, file, sha = load_document(path)
    return parse_spatial(doc, file, sha)


TOP_REQUIRED = {"schema_version", "dimension", "name", "part", "fixture", "v0", "misalignment"}
TOP_OPTIONAL = {"description", "initial", "cut_off", "length_scale"}


def parse_spatial(doc: Any, file: str, sha256: str = "") -> SpatialSpec:
    """Validate a parsed YAML document with ``dimension: 3`` into a :class:`SpatialSpec`.

    Args:
        doc (Any): the parsed YAML document.
        file (str): what error messages call it.
        sha256 (str): its hash.

    Returns:
        The spec.

    Raises:
        SpecError: a one-line message naming the file and the field.
    """
    v = Validator(file)
    top = v.mapping(doc, "", TOP_REQUIRED, TOP_OPTIONAL)
    if top["schema_version"] not in SCHEMA_VERSIONS or isinstance(top["schema_version"], bool):
        v.fail("schema_version", f"is {top['schema_version']!r}", "one of " + ", ".join(map(str, SCHEMA_VERSIONS)))
    if spec_dimension(top) != 3:
        v.fail("dimension", f"is {describe(top['dimension'])}", "3 for a spatial spec")
    name = top["name"]
    if not isinstance(name, str) or not name or not all(ch.isalnum() or ch in "-_" for ch in name):
        v.fail("name", f"is {describe(name)}", "a non-empty name of letters, digits, '-' or '_'")

    part = v.mapping(top["part"], "part", {"vertices", "feature_points"}, set())
    raw = part["vertices"]
    if not isinstance(raw, dict) or not raw:
        v.fail("part.vertices", f"is {describe(raw)}", "a mapping of vertex name to [x, y, z]")
    names = tuple(str(k) for k in raw)
    pts = np.array([v.vector(p, f"part.vertices.{k}", 3) for k, p in raw.items()], float)
    part_poly = _solid(v, pts, "part.vertices", names)
    fps = part["feature_points"]
    if not isinstance(fps, list) or not fps:
        v.fail("part.feature_points", f"is {describe(fps)}", "a non-empty list of part vertex names")
    fps = tuple(v.name(x, f"part.feature_points[{i}]", list(names), "part vertex") for i, x in enumerate(fps))
    if len(set(fps)) != len(fps):
        v.fail("part.feature_points", "names a vertex twice", "distinct vertex names")

    fix = v.mapping(top["fixture"], "fixture", {"pieces"}, set())
    pieces_raw = fix["pieces"]
    if not isinstance(pieces_raw, dict) or not pieces_raw:
        v.fail("fixture.pieces", f"is {describe(pieces_raw)}", "a mapping of piece name to a list of [x, y, z]")
    pieces: dict[str, Polyhedron] = {}
    for pn, pv in pieces_raw.items():
        p = f"fixture.pieces.{pn}"
        if not isinstance(pv, list):
            v.fail(p, f"is {describe(pv)}", "a list of [x, y, z] vertices of a convex piece")
        arr = np.array([v.vector(q, f"{p}[{i}]", 3) for i, q in enumerate(pv)], float).reshape(-1, 3)
        pieces[str(pn)] = _solid(v, arr, p, None)

    v0 = v.vector(top["v0"], "v0", 6)
    if any(v0[i] != 0 for i in (0, 1, 3, 4, 5)) or not v0[2] < 0:
        v.fail("v0", f"is {list(v0)}", "[0, 0, vz, 0, 0, 0] with vz < 0: 3-D specs insert along -z, the axis "
               "the misalignment's tilts and offsets are named about")

    mis = _misalignment(v, top["misalignment"])
    length_scale = (v.number(top["length_scale"], "length_scale", positive=True) if "length_scale" in top
                    else 0.5 * float(np.ptp(pts[:, :2], axis=0).max()))
    initial = _initial(v, top.get("initial") or {}, mis, length_scale)
    cut = v.number(top.get("cut_off", DEFAULT_CUT_OFF), "cut_off")
    spec = SpatialSpec(name=name, file=file, sha256=sha256, part_names=names, part=part_poly, feature_points=fps,
                       fixture=pieces, v0=v0, misalignment=mis, initial=initial, cut_off=cut,
                       length_scale=length_scale)
    depth = spec.fixture_top() - spec.fixture_bottom()
    if not 0 <= cut < depth:
        v.fail("cut_off", f"is {cut:g}", f"a distance >= 0 short of seating, less than the hole's depth {depth:g}")
    return spec


def _solid(v: Validator, pts: np.ndarray, path: str, names: tuple[str, ...] | None) -> Polyhedron:
    if len(pts) > 1:
        d = np.linalg.norm(pts[:, None] - pts[None], axis=2) + np.eye(len(pts))
        i, j = np.unravel_index(int(np.argmin(d)), d.shape)
        if d[i, j] <= 1e-12 * max(float(np.ptp(pts, axis=0).max()), 1.0):
            a, b = (names[i], names[j]) if names else (str(i), str(j))
            v.fail(path, f"repeats a vertex ({a} and {b})", "distinct vertices")
    try:
        return polyhedron(pts)
    except ValueError as err:
        what = str(err)
        if names and what.startswith("vertex "):
            k = int(what.split()[1])
            what = what.replace(f"vertex {k} ", f"vertex {names[k]} ", 1)
        w, _, expected = what.partition(" (expected ")
        v.fail(path, w, expected.rstrip(")") or None)


MISALIGNMENT = {"tilt_x_deg": 90.0, "tilt_y_deg": 90.0, "yaw_deg": 180.0, "lateral_x": MAX_ABS,
                "lateral_y": MAX_ABS}


def _misalignment(v: Validator, x: Any) -> Misalignment:
    e = v.mapping(x, "misalignment", set(MISALIGNMENT), set())
    out = {}
    for k, hi in MISALIGNMENT.items():
        val = v.number(e[k], f"misalignment.{k}")
        tilt = k.startswith("tilt")
        if val < 0 or (tilt and not 0 < val < hi) or val > hi:
            v.fail(f"misalignment.{k}", f"is {val:g}",
                   f"a number in (0, {hi:g})" if tilt else f"a number in [0, {hi:g}] (the largest |error|)")
        out[k] = val
    return Misalignment(**out)


INITIAL = {"tilt_x_deg": "tilt_x_deg", "tilt_y_deg": "tilt_y_deg", "yaw_deg": "yaw_deg", "x": "lateral_x",
           "y": "lateral_y"}


def _initial(v: Validator, x: Any, mis: Misalignment, length_scale: float) -> Initial3D:
    e = v.mapping(x, "initial", set(), set(INITIAL) | {"height"})
    out: dict[str, Any] = {}
    for k, bound_name in INITIAL.items():
        bound = getattr(mis, bound_name)
        if k not in e:
            out[k] = (-bound, bound)
            continue
        lo, hi = v.vector(e[k], f"initial.{k}", 2)
        if lo > hi:
            v.fail(f"initial.{k}", f"[{lo}, {hi}] is reversed", "[lo, hi] with lo <= hi")
        if lo < -bound - 1e-12 or hi > bound + 1e-12:
            v.fail(f"initial.{k}", f"[{lo:g}, {hi:g}] leaves the misalignment's [{-bound:g}, {bound:g}]",
                   f"an interval within misalignment.{bound_name}")
        out[k] = (lo, hi)
    out["height"] = (v.number(e["height"], "initial.height", positive=True) if "height" in e
                     else DEFAULT_HEIGHT * length_scale)
    return Initial3D(**out)


def rotation(tilt_x: float, tilt_y: float, yaw: float) -> np.ndarray:
    """``Rz(yaw) Ry(tilt_y) Rx(tilt_x)``: the part's orientation for the misalignment's angles.

    Args:
        tilt_x (float): rotation about x, radians.
        tilt_y (float): rotation about y, radians.
        yaw (float): rotation about z, radians.

    Returns:
        The 3x3 rotation matrix.
    """
    cx, sx, cy, sy, cz, sz = (math.cos(tilt_x), math.sin(tilt_x), math.cos(tilt_y), math.sin(tilt_y),
                              math.cos(yaw), math.sin(yaw))
    rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return rz @ ry @ rx


def start_poses(spec: SpatialSpec, n: int, seed: int) -> np.ndarray:
    """``n`` starts drawn uniformly from the initial set (seeded): rows ``(x, y, z, tilt_x, tilt_y, yaw)``.

    Angles in radians; z puts the part's lowest point ``initial.height`` above the fixture's top.

    Args:
        spec (SpatialSpec): the problem.
        n (int): how many.
        seed (int): the seed of ``numpy.random.default_rng``.

    Returns:
        An (n, 6) array.
    """
    rng = np.random.default_rng(seed)
    ini = spec.initial
    cols = [rng.uniform(*np.radians(ini.tilt_x_deg), n), rng.uniform(*np.radians(ini.tilt_y_deg), n),
            rng.uniform(*np.radians(ini.yaw_deg), n), rng.uniform(*ini.x, n), rng.uniform(*ini.y, n)]
    body = spec.part.array()
    top = spec.fixture_top()
    out = np.zeros((n, 6))
    for i in range(n):
        tx, ty, yaw, x, y = (c[i] for c in cols)
        low = float((body @ rotation(tx, ty, yaw).T)[:, 2].min())
        out[i] = (x, y, top + ini.height - low, tx, ty, yaw)
    return out
