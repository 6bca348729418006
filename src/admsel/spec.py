"""Problem specs: YAML in, frozen dataclasses out, validated once at the boundary.

The format is documented in ``docs/spec.md``. Every error is a :class:`SpecError` whose message
is one line ``FILE: PATH.TO.FIELD: what is wrong (what was expected)``.
"""

from __future__ import annotations

import difflib
import hashlib
import math
from dataclasses import dataclass, field
from itertools import product
from pathlib import Path
from typing import Any

import numpy as np
import shapely
import yaml

from admsel.errors import SpecError
from admsel.examples import GeometryError, peg_in_hole
from admsel.geometry import Contact, EdgeVertex, VertexEdge, rot
from admsel.units import default_length_scale

SCHEMA_VERSIONS = (1,)
STATE_TYPES = ("e-v", "v-e", "e-v,v-e", "e-v,e-v", "v-e,v-e")
OBJECTIVES = ("mu", "margin")
_MAX_BYTES = 1_000_000
MAX_ABS = 1e9
DEFAULT_HEIGHT = 0.02  # default initial.height, relative to length_scale


@dataclass(frozen=True)
class Options:
    """Solver and reading options (``options:`` in the spec; ``--set KEY=VALUE`` on the CLI)."""

    margin: float = 1e-6
    """Every certificate row, scaled to unit max coefficient in A_s with trace(A_s) = 1, must be <= -margin."""
    epsilon_diag: float = 1e-3
    """Lower bound on the diagonal of the Cholesky factor L (A_s = L L^T, trace(A_s) = 1; :mod:`admsel.units`)."""
    mu_max: float = 5.0
    """Upper bound on mu_M in the NLP (reported as an active bound if reached)."""
    min_eigenvalue: float = 0.0
    """Lower bound kappa on the eigenvalues of the trace-1 A_s (A_s = L L^T + kappa I); 0 = none."""
    theta_sub_boxes: int = 1
    """Default number of sub-intervals of each state's theta range (a state may override)."""
    delta_sub_boxes: int = 1
    """Default number of sub-intervals of each state's delta range(s) (a state may override)."""
    sliding_consistency: bool = True
    """Also certify that each one-point contact slides in the spec's direction (Section II-A rule)."""
    tilt_invariance: bool = False
    """Also certify that a one-point contact at |theta| = theta_M turns the part back (not in the paper)."""
    two_point_delta_box: str = "geometric"
    """Which delta box a two-point state uses when it gives several (``geometric`` or ``paper``)."""
    objective: str = "mu"
    """What ``solve`` maximises: ``mu`` (mu_M) or ``margin`` (mu_M = 0, the smallest certificate-row margin)."""

    @staticmethod
    def field_names() -> list[str]:
        return list(Options.__dataclass_fields__)


@dataclass(frozen=True)
class Enumeration:
    """What the contact-state enumerator needs beyond the geometry (``enumeration:`` in the spec)."""

    lateral: tuple[float, float]
    """Range of the lateral displacement of every contact point from its mated location."""
    cut_off: float
    """How far short of seating (against the motion) the state's depth points must stay."""
    round: float = 0.01
    """Boxes are rounded outward to multiples of this (degrees for theta, lengths for delta)."""


@dataclass(frozen=True)
class InitialSpec:
    """The ``initial:`` block as written: ``None`` where the default applies (:mod:`admsel.initial`)."""

    theta_deg: tuple[float, float] | None = None
    """Range of the initial tilt; default ``[-theta_max_deg, theta_max_deg]``."""
    lateral: tuple[float, float] | None = None
    """Range of the lateral offset of the body origin from its mated position.

    Default: the largest that lands inside."""
    height: float | None = None
    """Gap between the part's lowest point and the fixture's highest point at the start.

    Resolved at load: :data:`DEFAULT_HEIGHT` times ``length_scale`` when not written."""


@dataclass(frozen=True)
class InsertionSpec:
    """The ``insertion:`` block: parameters of ``--guarantee insertion`` (:mod:`admsel.insertion`)."""

    tilt_max_deg: float | None = None
    """Theta: the largest tilt of the certified set, degrees.

    Default: :data:`admsel.insertion.DEFAULT_TILT_MARGIN_DEG` above the initial tilts."""
    descent: float = 0.05
    """Certified lower bound on the descent speed of the body origin, as a fraction of ``|v0|``."""
    nojam_pieces: int = 8
    """Pieces of each two-point state's theta range, each with its own no-jam certificate."""
    funnel: str = "tube"
    """What bounds the tilt: ``tube`` (a tilt bound that may widen with depth, checked on its
    boundary only; :mod:`admsel.insertion.tube`) or ``measure`` (``V = |theta| + k h`` never grows)."""
    tube: tuple[tuple[float, float], ...] | None = None
    """The tube's knots ``(depth, theta_deg)``: depth of the body origin below its highest pose in a
    certified state (length), and the tilt bound there; depths increasing, tilts nondecreasing.
    Default: :data:`admsel.insertion.certified.DEFAULT_TUBE` scaled to the states' depth."""


@dataclass(frozen=True)
class Tolerance:
    """One entry of the ``tolerances:`` block: a group of vertices translated rigidly within a box, or an edge offset.

    Part vertices move in the body frame (the part in the gripper), fixture vertices in the world
    frame; entries are independent of each other (:mod:`admsel.tolerances`). An edge offset
    (``edge``) moves one fixture edge along its normal by ``offset``, its two ends sliding along
    their neighbouring edges (at an end of the chain, along the fixture's top surface): a chamfer
    made wider or narrower at its angle. Its one parameter sits in the first slot of the entry's
    offsets (:attr:`ranges`); its ends move by ``offset * directions[k]``. Displacements of a
    vertex by several entries add up.
    """

    name: str
    body: str
    """``part`` or ``fixture``: whose vertices the group holds."""
    vertices: tuple[str, ...]
    dx: tuple[float, float] = (0.0, 0.0)
    """Range of the group's translation along x, in the spec's length unit (``lo <= hi``)."""
    dy: tuple[float, float] = (0.0, 0.0)
    """Range of the group's translation along y."""
    edge: str | None = None
    """An edge offset: the fixture edge moved (``vertices`` are its two ends); None for a translation."""
    offset: tuple[float, float] = (0.0, 0.0)
    """An edge offset's range along the edge's normal, positive into the free space (the solid grows)."""
    directions: tuple[tuple[float, float], ...] = ()
    """An edge offset: each end's displacement per unit offset (along its other edge; normal component 1)."""

    @property
    def ranges(self) -> tuple[tuple[float, float], tuple[float, float]]:
        """The entry's two parameter ranges: ``(dx, dy)``, or ``(offset, (0, 0))`` for an edge offset."""
        return (self.offset, (0.0, 0.0)) if self.edge is not None else (self.dx, self.dy)

    @property
    def axes(self) -> tuple[str, str]:
        """The names of the two parameters: ``("dx", "dy")``, or ``("offset", "-")``."""
        return ("offset", "-") if self.edge is not None else ("dx", "dy")

    def displacement(self, vertex: str, values: tuple[float, float]) -> tuple[float, float]:
        """How far this entry moves ``vertex`` at the parameter values ``values`` (0 for a vertex not in it)."""
        if vertex not in self.vertices:
            return 0.0, 0.0
        if self.edge is None:
            return float(values[0]), float(values[1])
        d = self.directions[self.vertices.index(vertex)]
        return float(values[0]) * d[0], float(values[0]) * d[1]


MAX_TOLERANCE_RANGES = 8
"""At most this many non-zero ``dx``/``dy`` ranges: the box has 2^n corners, each a geometry the certificate holds at."""


@dataclass(frozen=True)
class Device:
    """The ``device:`` block: limits on the admittance a device can realise (``--max-condition``, ``--max-force``).

    ``None``: not given (``--guarantee insertion`` then bounds the condition number by its default,
    :data:`admsel.guarantee.insertion.DEFAULT_MAX_CONDITION`); ``math.inf``: no limit, said explicitly
    (``none`` in the spec or on the command line).
    """

    max_condition: float | None = None
    """Largest condition number of the trace-1 A (largest over smallest eigenvalue), >= 1."""
    max_force: float | None = None
    """Largest contact force per unit nominal speed of the trace-1 A (the report's ``force_scale``), > 0."""

    def limits(self) -> dict[str, float]:
        """The finite limits, by field name (what the NLP imposes)."""
        return {k: v for k, v in (("max_condition", self.max_condition), ("max_force", self.max_force))
                if v is not None and math.isfinite(v)}


DEVICE_BOUNDS = {"max_condition": (1.0, "a number >= 1 (largest over smallest eigenvalue of the trace-1 A)"),
                 "max_force": (0.0, "a number > 0 (force per unit speed of the trace-1 A)")}
"""Per ``device:`` field: the value it must exceed (``max_condition``: or equal) and what is expected."""


def device_limit(field_name: str, value: Any) -> float | None:
    """A ``device:`` value checked: a number in range, ``none`` (no limit: ``math.inf``) or None (not given).

    Args:
        field_name: ``max_condition`` or ``max_force``.
        value: the value as written (a number, ``none``/``null``, or None).

    Returns:
        The limit (``math.inf``: none), or None.

    Raises:
        ValueError: the value is out of range or not a number; the message says what is expected.
    """
    lo, expected = DEVICE_BOUNDS[field_name]
    if value is None:
        return None
    if isinstance(value, str) and value.strip().lower() in ("none", "inf"):
        return math.inf
    if isinstance(value, bool) or not isinstance(value, (int, float)) or math.isnan(value):
        raise ValueError(f"{expected}, or none for no limit")
    val = float(value)
    if val == math.inf:
        return val
    if not (val >= lo if field_name == "max_condition" else val > lo) or val > MAX_ABS:
        raise ValueError(f"{expected}, at most {MAX_ABS:g}, or none for no limit")
    return val


@dataclass(frozen=True)
class ContactSpec:
    """One contact of a state: a part vertex on a fixture edge or a part edge on a fixture vertex."""

    kind: str
    part: str  # vertex name, or "A-B" edge name
    fixture: str  # edge name or vertex name
    delta: tuple[float, float]
    slide: tuple[float, float]


@dataclass(frozen=True)
class StateSpec:
    """A contact state: its type, contacts, parameter box and error-reducing sense (two-point)."""

    name: str
    type: str
    contacts: tuple[ContactSpec, ...]
    theta: tuple[float, float]  # radians
    rotation: int  # +1 ccw, -1 cw, 0 for one-point states
    theta_sub_boxes: int
    delta_sub_boxes: int


@dataclass(frozen=True)
class Spec:
    """A validated problem."""

    name: str
    file: str
    sha256: str
    part_vertices: dict[str, tuple[float, float]]
    part_order: tuple[str, ...]
    feature_points: tuple[str, ...]
    fixture_vertices: dict[str, tuple[float, float]]
    fixture_edges: dict[str, tuple[str, str]]
    v0: tuple[float, float, float]
    theta_max: float
    states: tuple[StateSpec, ...]
    options: Options = field(default_factory=Options)
    enumeration: Enumeration | None = None
    initial: InitialSpec = field(default_factory=InitialSpec)
    insertion: InsertionSpec = field(default_factory=InsertionSpec)
    device: Device = field(default_factory=Device)
    auto_states: bool = False
    """True if ``contact_states: auto``: the states were enumerated at load time."""
    length_scale: float = 1.0
    """L: the characteristic length of the scaled coordinates (:mod:`admsel.units`), in the spec's unit."""
    tolerances: tuple[Tolerance, ...] = ()
    """The ``tolerances:`` block: vertex groups translated within boxes (empty: the nominal geometry only)."""
    box_union: dict | None = None
    """With ``tolerances`` and ``contact_states: auto``, once expanded: what the union of the states over the box
    rests on (``geometries`` enumerated into it, ``checked`` interior ones; :func:`admsel.enumerate.union_entries`)."""

    def features(self) -> np.ndarray:
        """Feature points (body frame = their mated world locations), (n, 2)."""
        return np.array([self.part_vertices[k] for k in self.feature_points], float)

    def contact(self, state: StateSpec, c: ContactSpec) -> Contact:
        """The geometric contact object of one contact of a state."""
        mid = 0.5 * (state.theta[0] + state.theta[1])
        slide = np.array(c.slide)
        if c.kind == "v-e":
            a, b = (np.array(self.fixture_vertices[v]) for v in self.fixture_edges[c.fixture])
            e = (b - a) / np.linalg.norm(b - a)
            n = np.array([-e[1], e[0]])
            sgn = np.sign(slide @ e)
            return VertexEdge(r=tuple(self.part_vertices[c.part]), p0=tuple(a), e=tuple(e),
                              n=tuple(n), t=tuple(-sgn * e))
        qa, qb = c.part.split("-")
        a, b = np.array(self.part_vertices[qa]), np.array(self.part_vertices[qb])
        re = (b - a) / np.linalg.norm(b - a)
        n = np.array([-re[1], re[0]]) * self.orientation()
        sgn = np.sign(slide @ rot(mid, re))
        return EdgeVertex(q0=tuple(a), re=tuple(re), n=tuple(n), t=tuple(-sgn * re),
                          v=tuple(self.fixture_vertices[c.fixture]))

    def orientation(self) -> float:
        """+1 if the part polygon is counter-clockwise (inward normal = left normal), else -1."""
        p = np.array([self.part_vertices[k] for k in self.part_order])
        area = 0.5 * np.sum(p[:, 0] * np.roll(p[:, 1], -1) - np.roll(p[:, 0], -1) * p[:, 1])
        return 1.0 if area > 0 else -1.0


# --------------------------------------------------------------------------------------------
# Loading and validation


class _V:
    """Validation helpers bound to one file."""

    def __init__(self, file: str):
        self.file = file

    def fail(self, path: str, what: str, expected: str | None = None):
        raise SpecError(self.file, path, what, expected)

    def mapping(self, x: Any, path: str, required: set[str], optional: set[str]) -> dict:
        if not isinstance(x, dict):
            self.fail(path, f"is {_kind(x)}", "a mapping")
        for k in x:
            if not isinstance(k, str):
                self.fail(path, f"key {k!r} is not a string", "string keys")
            if k not in required | optional:
                near = difflib.get_close_matches(k, sorted(required | optional), n=1)
                hint = f"; did you mean '{near[0]}'?" if near else ""
                self.fail(_join(path, k), f"unknown key{hint}",
                          "one of " + ", ".join(sorted(required | optional)))
        for k in sorted(required):
            if k not in x:
                self.fail(_join(path, k), "is missing", "a value")
        return x

    def number(self, x: Any, path: str, *, positive: bool = False) -> float:
        if isinstance(x, bool) or not isinstance(x, (int, float)):
            self.fail(path, f"is {_kind(x)}", "a number")
        if not math.isfinite(x) or abs(x) > MAX_ABS:
            self.fail(path, f"is {x}", f"a finite number of magnitude at most {MAX_ABS:g}")
        if positive and x <= 0:
            self.fail(path, f"is {x}", "a positive number")
        return float(x)

    def integer(self, x: Any, path: str, lo: int, hi: int) -> int:
        if isinstance(x, bool) or not isinstance(x, int) or not lo <= x <= hi:
            self.fail(path, f"is {x!r}", f"an integer in [{lo}, {hi}]")
        return int(x)

    def vector(self, x: Any, path: str, n: int) -> tuple[float, ...]:
        if not isinstance(x, list) or len(x) != n:
            self.fail(path, f"is {_kind(x)}", f"a list of {n} numbers")
        return tuple(self.number(v, f"{path}[{i}]") for i, v in enumerate(x))

    def name(self, x: Any, path: str, names: dict | list, what: str) -> str:
        if not isinstance(x, str):
            self.fail(path, f"is {_kind(x)}", f"the name of a {what}")
        if x not in names:
            near = difflib.get_close_matches(x, list(names), n=1)
            hint = f"; did you mean '{near[0]}'?" if near else ""
            self.fail(path, f"'{x}' is not a {what}{hint}", "one of " + ", ".join(names))
        return x

    def interval(self, x: Any, path: str) -> tuple[float, float]:
        lo, hi = self.vector(x, path, 2)
        if not lo < hi:
            self.fail(path, f"[{lo}, {hi}] is empty or reversed", "[lo, hi] with lo < hi")
        return lo, hi


def _kind(x: Any) -> str:
    if x is None:
        return "empty"
    return {dict: "a mapping", list: "a list", str: f"the string {x!r}", bool: f"{x}"}.get(
        type(x), f"{x!r}")


def _join(path: str, key: str) -> str:
    return f"{path}.{key}" if path else key


class _SafeLoader(yaml.SafeLoader):
    """Safe loading only; aliases are refused (no alias bombs, no shared nodes)."""

    def compose_node(self, parent, index):  # noqa: D401
        if self.check_event(yaml.AliasEvent):
            event = self.peek_event()
            raise yaml.YAMLError(f"aliases are not allowed (line {event.start_mark.line + 1})")
        return super().compose_node(parent, index)


def load_document(path: str | Path) -> tuple[Any, str, str]:
    """Read and safely parse a YAML file: ``(document, file, sha256)``.

    Raises:
        SpecError: unreadable, too large, not UTF-8, not YAML, or using aliases or Python tags.
    """
    file = str(path)
    try:
        raw = Path(path).read_bytes()
    except OSError as err:
        raise SpecError(file, "", f"cannot be read ({err.strerror})") from None
    if len(raw) > _MAX_BYTES:
        raise SpecError(file, "", f"is {len(raw)} bytes", f"at most {_MAX_BYTES}")
    try:
        doc = yaml.load(raw.decode("utf-8"), Loader=_SafeLoader)
    except UnicodeDecodeError:
        raise SpecError(file, "", "is not UTF-8 text", "a YAML document") from None
    except yaml.YAMLError as err:
        raise SpecError(file, "", f"is not valid YAML: {_yaml_problem(err)}", "a YAML document") from None
    return doc, file, hashlib.sha256(raw).hexdigest()


def load_spec(path: str | Path, overrides: dict[str, str] | None = None) -> Spec:
    """Read, parse and validate a spec file.

    Args:
        path: the YAML file.
        overrides: ``options`` entries given as strings (``--set KEY=VALUE``), applied last.

    Raises:
        SpecError: with a one-line message naming the file and the field.
    """
    doc, file, sha = load_document(path)
    return parse_spec(doc, file, sha, overrides)


def _yaml_problem(err: yaml.YAMLError) -> str:
    """One line from a YAML error: the problem and where."""
    problem = getattr(err, "problem", None) or str(err).splitlines()[0]
    mark = getattr(err, "problem_mark", None)
    where = f" (line {mark.line + 1}, column {mark.column + 1})" if mark is not None else ""
    return " ".join(str(problem).split()) + where


def parse_spec(doc: Any, file: str, sha256: str = "", overrides: dict[str, str] | None = None,
               with_states: bool = True) -> Spec:
    """Validate a parsed YAML document into a :class:`Spec`.

    A document with a ``generator`` key describes a family of problems by its geometry (today
    ``peg_in_hole``, :func:`admsel.examples.peg_in_hole`); it is expanded first. With
    ``with_states=False`` the contact states are not validated (the Spec has none): what ``admsel
    enumerate`` needs. ``contact_states: auto`` gives a Spec with ``auto_states=True`` and no states
    yet: parsing never runs the enumerator; :func:`admsel.enumerate.expand` does, explicitly.
    """
    v = _V(file)
    if isinstance(doc, dict) and "dimension" in doc:  # 3-D specs: admsel.spatial.spec (docs/spatial.md)
        dim = doc["dimension"]
        if dim == 3 and not isinstance(dim, bool):
            v.fail("dimension", "is 3", "2 for this command; 3-D specs run with admsel solve, admsel verify, "
                   "admsel simulate --engine mujoco and admsel export --mjcf (docs/spatial.md)")
        if dim != 2 or isinstance(dim, bool):
            v.fail("dimension", f"is {_kind(dim)}", "2 (planar) or 3 (spatial)")
        doc = {k: x for k, x in doc.items() if k != "dimension"}
    if isinstance(doc, dict) and "generator" in doc:
        doc = _expand_generator(v, doc)
    top = v.mapping(doc, "", {"schema_version", "name", "part", "fixture", "v0", "theta_max_deg",
                              "contact_states"}, {"description", "options", "enumeration", "initial",
                                                               "insertion", "device", "length_scale",
                                                               "tolerances"})
    if top["schema_version"] not in SCHEMA_VERSIONS or isinstance(top["schema_version"], bool):
        v.fail("schema_version", f"is {top['schema_version']!r}",
               "one of " + ", ".join(map(str, SCHEMA_VERSIONS)))
    name = top["name"]
    if not isinstance(name, str) or not name or not all(ch.isalnum() or ch in "-_" for ch in name):
        v.fail("name", f"is {_kind(name)}", "a non-empty name of letters, digits, '-' or '_'")

    part = v.mapping(top["part"], "part", {"vertices", "feature_points"}, set())
    pverts = _vertices(v, part["vertices"], "part.vertices")
    order = tuple(pverts)
    _check_polygon(v, pverts, "part.vertices")
    fps = part["feature_points"]
    if not isinstance(fps, list) or not fps:
        v.fail("part.feature_points", f"is {_kind(fps)}", "a non-empty list of part vertex names")
    fps = tuple(v.name(x, f"part.feature_points[{i}]", pverts, "part vertex") for i, x in enumerate(fps))
    if len(set(fps)) != len(fps):
        v.fail("part.feature_points", "names a vertex twice", "distinct vertex names")

    fix = v.mapping(top["fixture"], "fixture", {"vertices", "edges"}, set())
    fverts = _vertices(v, fix["vertices"], "fixture.vertices")
    edges_raw = fix["edges"]
    if not isinstance(edges_raw, dict) or not edges_raw:
        v.fail("fixture.edges", f"is {_kind(edges_raw)}", "a mapping of edge name to [vertex, vertex]")
    fedges: dict[str, tuple[str, str]] = {}
    for en, ev in edges_raw.items():
        p = f"fixture.edges.{en}"
        if not isinstance(ev, list) or len(ev) != 2:
            v.fail(p, f"is {_kind(ev)}", "[first vertex, second vertex]")
        a = v.name(ev[0], f"{p}[0]", fverts, "fixture vertex")
        b = v.name(ev[1], f"{p}[1]", fverts, "fixture vertex")
        if np.allclose(fverts[a], fverts[b]):
            v.fail(p, "has zero length", "two distinct points")
        fedges[str(en)] = (a, b)

    v0 = v.vector(top["v0"], "v0", 3)
    if np.linalg.norm(v0) == 0:
        v.fail("v0", "is zero", "a non-zero nominal twist")
    theta_max = v.number(top["theta_max_deg"], "theta_max_deg")
    if not 0 < theta_max < 90:
        v.fail("theta_max_deg", f"is {theta_max}", "a number in (0, 90)")

    length_scale = (v.number(top["length_scale"], "length_scale", positive=True) if "length_scale" in top
                    else default_length_scale(np.array(list(pverts.values())), v0))
    opts = _options(v, top.get("options", {}) or {}, overrides or {})
    enum = _enumeration(v, top["enumeration"], v0) if "enumeration" in top else None
    if enum is not None:  # the cut-off is short of seating inside the fixture: less than its depth
        m = np.array(v0[:2]) / np.hypot(v0[0], v0[1])
        depth = float(np.ptp(np.array(list(fverts.values())) @ m))
        if enum.cut_off >= depth:
            v.fail("enumeration.cut_off", f"is {enum.cut_off}, not less than the fixture's depth {depth:g}",
                   "a distance >= 0 short of seating, less than the fixture's extent along the direction of insertion")
    initial = _initial(v, top["initial"] if "initial" in top else {}, theta_max, length_scale)
    insertion = _insertion(v, top["insertion"]) if "insertion" in top else InsertionSpec()
    device = _device(v, top["device"]) if "device" in top else Device()
    tolerances = _tolerances(v, top["tolerances"], pverts, fverts, fedges, v0) if "tolerances" in top else ()

    states_raw = top["contact_states"] if with_states else []
    where = "contact_states"
    auto = top["contact_states"] == "auto"
    if auto:  # expanded by the explicit stage admsel.enumerate.expand, not here
        if enum is None and with_states:
            v.fail("enumeration", "is missing", "lateral and cut_off, which contact_states: auto needs")
        states_raw = []
    if with_states and not auto and (not isinstance(states_raw, list) or not states_raw):
        v.fail("contact_states", f"is {_kind(states_raw)}", "a non-empty list of states or 'auto'")
    states = []
    seen: set[str] = set()
    for i, s in enumerate(states_raw):
        st = _state(v, s, f"{where}[{i}]", pverts, order, fverts, fedges, theta_max, opts)
        if st.name in seen:
            v.fail(f"{where}[{i}].name", f"'{st.name}' is used twice", "unique state names")
        seen.add(st.name)
        states.append(st)

    spec = Spec(name=name, file=file, sha256=sha256, part_vertices=pverts, part_order=order,
                feature_points=fps, fixture_vertices=fverts, fixture_edges=fedges,
                v0=v0, theta_max=math.radians(theta_max), states=tuple(states), options=opts,
                enumeration=enum, initial=initial, insertion=insertion, device=device, auto_states=auto,
                length_scale=length_scale, tolerances=tolerances)
    for i, st in enumerate(spec.states):
        for j, c in enumerate(st.contacts):
            _check_slide(v, spec, st, c, f"{where}[{i}].contacts[{j}]")
    return spec


def with_states(spec: Spec, entries: list[dict], where: str, theta_max_deg: float | None = None,
                edge_lengths: dict | None = None) -> Spec:
    """The spec with these ``contact_states`` entries, validated as hand-written ones are.

    ``where`` names them in error messages (e.g. ``contact_states (auto)``); ``theta_max_deg``
    sets theta_M (default: the spec's); ``edge_lengths`` the length of each fixture edge a box may
    reach along (default: the drawing's; over a tolerance box, the longest at any corner).

    Raises:
        SpecError: an entry is invalid, or a name is used twice.
    """
    import dataclasses

    v = _V(spec.file)
    tmd = math.degrees(spec.theta_max) if theta_max_deg is None else theta_max_deg
    states, seen = [], set()
    for i, e in enumerate(entries):
        st = _state(v, e, f"{where}[{i}]", spec.part_vertices, spec.part_order, spec.fixture_vertices,
                    spec.fixture_edges, tmd, spec.options, edge_lengths)
        if st.name in seen:
            v.fail(f"{where}[{i}].name", f"'{st.name}' is used twice", "unique state names")
        seen.add(st.name)
        states.append(st)
    out = dataclasses.replace(spec, states=tuple(states), theta_max=math.radians(tmd))
    for i, st in enumerate(out.states):
        for j, c in enumerate(st.contacts):
            _check_slide(v, out, st, c, f"{where}[{i}].contacts[{j}]")
    return out


def _enumeration(v: _V, x: Any, v0: tuple[float, float, float]) -> Enumeration:
    e = v.mapping(x, "enumeration", {"lateral", "cut_off"}, {"round"})
    lateral = v.interval(e["lateral"], "enumeration.lateral")
    cut = v.number(e["cut_off"], "enumeration.cut_off")
    if cut < 0:
        v.fail("enumeration.cut_off", f"is {cut}", "a distance >= 0 short of seating")
    rnd = v.number(e.get("round", 0.01), "enumeration.round", positive=True)
    if np.hypot(v0[0], v0[1]) == 0:
        v.fail("v0", "has no translation, so there is no direction of insertion",
               "a nominal twist with vx or vy non-zero (the enumerator's insertion axis)")
    return Enumeration(lateral=lateral, cut_off=cut, round=rnd)


def _initial(v: _V, x: Any, theta_max_deg: float, length_scale: float) -> InitialSpec:
    e = v.mapping(x or {}, "initial", set(), {"theta_deg", "lateral", "height"})
    th = lat = None
    h = DEFAULT_HEIGHT * length_scale
    if "theta_deg" in e:
        th = v.interval(e["theta_deg"], "initial.theta_deg")
        if th[0] < -theta_max_deg - 1e-9 or th[1] > theta_max_deg + 1e-9:
            v.fail("initial.theta_deg", f"{list(th)} leaves [-theta_max_deg, theta_max_deg]",
                   f"an interval within [{-theta_max_deg}, {theta_max_deg}]")
    if "lateral" in e:
        lat = v.interval(e["lateral"], "initial.lateral")
    if "height" in e:
        h = v.number(e["height"], "initial.height", positive=True)
    return InitialSpec(th, lat, h)


def _insertion(v: _V, x: Any) -> InsertionSpec:
    e = v.mapping(x or {}, "insertion", set(), {"tilt_max_deg", "descent", "nojam_pieces", "funnel", "tube"})
    out: dict[str, Any] = {}
    if "tilt_max_deg" in e:
        out["tilt_max_deg"] = v.number(e["tilt_max_deg"], "insertion.tilt_max_deg", positive=True)
        if out["tilt_max_deg"] >= 90:
            v.fail("insertion.tilt_max_deg", f"is {out['tilt_max_deg']}", "a number in (0, 90)")
    if "descent" in e:
        out["descent"] = v.number(e["descent"], "insertion.descent", positive=True)
        if out["descent"] >= 1:
            v.fail("insertion.descent", f"is {out['descent']}", "a fraction of |v0| in (0, 1)")
    if "nojam_pieces" in e:
        out["nojam_pieces"] = v.integer(e["nojam_pieces"], "insertion.nojam_pieces", 1, 256)
    if "funnel" in e:
        if e["funnel"] not in FUNNELS:
            v.fail("insertion.funnel", f"is {e['funnel']!r}", f"one of {', '.join(FUNNELS)}")
        out["funnel"] = e["funnel"]
    if "tube" in e:
        out["tube"] = _tube_knots(v, e["tube"])
    return InsertionSpec(**out)


FUNNELS = ("tube", "measure")


def _tube_knots(v: _V, x: Any) -> tuple[tuple[float, float], ...]:
    """``insertion.tube``: a list of ``[depth, theta_deg]``, depths increasing from 0, tilts nondecreasing."""
    expected = "a list of [depth, theta_deg] pairs: depths increasing from 0, tilts nondecreasing in (0, 90)"
    if not isinstance(x, list) or not x or not all(isinstance(k, list) and len(k) == 2 for k in x):
        v.fail("insertion.tube", "is not a list of pairs", expected)
    knots = tuple((v.number(d, f"insertion.tube[{i}][0]"), v.number(t, f"insertion.tube[{i}][1]", positive=True))
                  for i, (d, t) in enumerate(x))
    if knots[0][0] != 0 or any(b[0] <= a[0] for a, b in zip(knots, knots[1:])):
        v.fail("insertion.tube", "has depths that do not increase from 0", expected)
    if any(b[1] < a[1] for a, b in zip(knots, knots[1:])) or knots[-1][1] >= 90:
        v.fail("insertion.tube", "has tilts that decrease or reach 90", expected)
    return knots


def _device(v: _V, x: Any) -> Device:
    e = v.mapping(x or {}, "device", set(), set(DEVICE_BOUNDS))
    out: dict[str, float | None] = {}
    for k, val in e.items():
        try:
            out[k] = device_limit(k, val)
        except ValueError as err:
            v.fail(f"device.{k}", f"is {_kind(val)}", str(err))
    return Device(**out)


def _edge_offset(v: _V, e: dict, p: str, name: str, fverts: dict, fedges: dict, v0) -> Tolerance:
    """An edge-offset entry ``{name, edge, offset}``: the edge's ends and how each moves per unit offset.

    The edge's normal points into the free space (on the left of the edge as walked); each end
    slides along its other edge of the chain, or at an end of the chain along the lateral axis
    (the fixture's top surface there, as :func:`admsel.enumerate.fixture_solid` closes it).
    """
    edge = e["edge"]
    if not isinstance(edge, str) or edge not in fedges:
        v.fail(f"{p}.edge", f"is {_kind(edge)}" if not isinstance(edge, str) else f"'{edge}' is not a fixture edge",
               "the name of a fixture edge")
    lo, hi = v.vector(e["offset"], f"{p}.offset", 2)
    if lo > hi:
        v.fail(f"{p}.offset", f"[{lo}, {hi}] is reversed", "[lo, hi] with lo <= hi")
    a, b = fedges[edge]
    d = np.subtract(fverts[b], fverts[a], dtype=float)
    n = np.array([-d[1], d[0]]) / np.linalg.norm(d)  # left of the walk: the free space
    m = np.array(v0[:2], float) / math.hypot(v0[0], v0[1])
    dirs = []
    for end in (a, b):
        other = [x for k, x in fedges.items() if k != edge and end in x]
        if other:
            o = other[0]
            u = np.subtract(fverts[o[1]], fverts[o[0]], dtype=float)
        else:
            u = np.array([-m[1], m[0]])
        if abs(n @ u) < 1e-9 * np.linalg.norm(u):
            v.fail(f"{p}.edge", f"'{edge}' is parallel to the edge its end {end} slides along",
                   "an edge whose ends slide along edges that are not parallel to it")
        dirs.append(tuple(float(c) for c in u / (n @ u)))
    return Tolerance(name, "fixture", (a, b), edge=edge, offset=(lo, hi), directions=tuple(dirs))


def _tolerances(v: _V, x: Any, pverts: dict, fverts: dict, fedges: dict, v0) -> tuple[Tolerance, ...]:
    """The ``tolerances:`` block: entries validated, then the part and fixture checked at every corner of the box."""
    if not isinstance(x, list) or not x:
        v.fail("tolerances", "is an empty list" if x == [] else f"is {_kind(x)}",
               "a non-empty list of {name, vertices, dx, dy} or {name, edge, offset} entries")
    out: list[Tolerance] = []
    owner: dict[str, str] = {}
    for i, raw in enumerate(x):
        p = f"tolerances[{i}]"
        edge_entry = isinstance(raw, dict) and "edge" in raw
        e = (v.mapping(raw, p, {"name", "edge", "offset"}, set()) if edge_entry else
             v.mapping(raw, p, {"name", "vertices"}, {"dx", "dy"}))
        name = e["name"]
        if not isinstance(name, str) or not name or not all(ch.isalnum() or ch in "-_" for ch in name):
            v.fail(f"{p}.name", f"is {_kind(name)}", "a non-empty name of letters, digits, '-' or '_'")
        if any(t.name == name for t in out):
            v.fail(f"{p}.name", f"'{name}' is used twice", "unique tolerance names")
        if edge_entry:  # its ends may also be translated by a group: the displacements add up
            out.append(_edge_offset(v, e, p, name, fverts, fedges, v0))
            continue
        vs = e["vertices"]
        if not isinstance(vs, list) or not vs:
            v.fail(f"{p}.vertices", f"is {_kind(vs)}", "a non-empty list of vertex names")
        both = {**pverts, **fverts}
        names = tuple(v.name(n, f"{p}.vertices[{j}]", both, "part or fixture vertex") for j, n in enumerate(vs))
        bodies = {"part" if n in pverts else "fixture" for n in names}
        if len(bodies) > 1:
            v.fail(f"{p}.vertices", "mixes part and fixture vertices",
                   "vertices of the part only or of the fixture only")
        for j, n in enumerate(names):
            if n in owner:
                v.fail(f"{p}.vertices[{j}]", f"'{n}' is also in tolerance '{owner[n]}'", "each vertex in one entry")
            owner[n] = name
        ranges = []
        for axis in ("dx", "dy"):
            if axis not in e:
                ranges.append((0.0, 0.0))
                continue
            lo, hi = v.vector(e[axis], f"{p}.{axis}", 2)
            if lo > hi:
                v.fail(f"{p}.{axis}", f"[{lo}, {hi}] is reversed", "[lo, hi] with lo <= hi")
            ranges.append((lo, hi))
        out.append(Tolerance(name, bodies.pop(), names, ranges[0], ranges[1]))
    n = sum(lo != hi for t in out for lo, hi in t.ranges)
    if n > MAX_TOLERANCE_RANGES:
        v.fail("tolerances", f"has {n} non-zero ranges", f"at most {MAX_TOLERANCE_RANGES} (the box's corners are "
               "each a geometry)")
    for corner in tolerance_corners(out):
        moved_p, moved_f = moved_vertices(pverts, fverts, out, corner)
        where = ", ".join(f"{t.name} {o[0]:g}" if t.edge else f"{t.name} ({o[0]:g}, {o[1]:g})"
                          for t, o in zip(out, corner))
        try:
            _check_polygon(_V(v.file), moved_p, "part.vertices")
        except SpecError as err:
            v.fail("tolerances", f"at the corner {where} the part {err.what}", "tolerances that keep the part a "
                   "simple convex polygon at every corner of the box")
        crossing = _crossing_edges(moved_f, fedges)
        if crossing:
            v.fail("tolerances", f"at the corner {where} the fixture edges {crossing[0]} and {crossing[1]} cross or "
                   "vanish", "tolerances that keep the fixture's edges apart at every corner of the box")
    return tuple(out)


def tolerance_corners(entries) -> list[tuple[tuple[float, float], ...]]:
    """Every corner of the tolerance box, each as the offsets ``(dx, dy)`` of every entry, lo before hi.

    ``2^n`` corners for ``n`` non-zero ranges (a zero-width range keeps its one value); ``[()]``
    without entries. :func:`admsel.tolerances.corners` of a spec.
    """
    axes = [t.ranges for t in entries]
    choices = [[(x, y) for x in sorted(set(dx)) for y in sorted(set(dy))] for dx, dy in axes]
    return [tuple(c) for c in product(*choices)] if choices else [()]


def moved_vertices(pverts: dict, fverts: dict, entries, offsets) -> tuple[dict, dict]:
    """The part's and the fixture's vertices with every entry's displacement at its offsets.

    Each vertex moves by the sum of :meth:`Tolerance.displacement` over the entries that hold it.

    A group of *every* part vertex (a grip offset, :mod:`admsel.grip`) translates the fixture by the same offset
    too: the frames are then the gripper's, at the pose where the part is mated in the (unmoved) fixture, so the
    part's mated locations (its feature points' coordinates) stay where the fixture puts them.
    """
    p, f = dict(pverts), dict(fverts)
    sx = sy = 0.0
    for t, o in zip(entries, offsets):
        d = p if t.body == "part" else f
        for n in t.vertices:
            dx, dy = t.displacement(n, o)
            d[n] = (d[n][0] + dx, d[n][1] + dy)
        if t.body == "part" and set(t.vertices) == set(pverts):
            sx, sy = sx + o[0], sy + o[1]
    if sx or sy:
        f = {n: (x + sx, y + sy) for n, (x, y) in f.items()}
    return p, f


def _crossing_edges(fverts: dict, fedges: dict) -> tuple[str, str] | None:
    """Two fixture edges that meet without sharing a vertex (or one of zero length); None if none."""
    lines = {n: shapely.LineString([fverts[a], fverts[b]]) for n, (a, b) in fedges.items()}
    names = list(fedges)
    for i, a in enumerate(names):
        if lines[a].length == 0:
            return a, a
        for b in names[i + 1:]:
            if not set(fedges[a]) & set(fedges[b]) and lines[a].intersects(lines[b]):
                return a, b
    return None


GENERATOR_PARAMETERS = {"depth", "chamfer", "cut", "two_point_delta_box", "lateral_max"}


def _expand_generator(v: _V, doc: dict) -> dict:
    top = v.mapping(doc, "", {"schema_version", "name", "generator", "theta_max_deg"},
                    {"description", "parameters", "options", "device"})
    if top["generator"] != "peg_in_hole":
        v.fail("generator", f"is {_kind(top['generator'])}", "'peg_in_hole'")
    params = v.mapping(top.get("parameters") or {}, "parameters", set(), GENERATOR_PARAMETERS)
    kw = {}
    for k, val in params.items():
        if k == "two_point_delta_box":
            if val not in ("geometric", "paper"):
                v.fail(f"parameters.{k}", f"is {_kind(val)}", "'geometric' or 'paper'")
            kw[k] = val
        elif k == "lateral_max":
            kw[k] = v.number(val, f"parameters.{k}")
            if kw[k] < 0:
                v.fail(f"parameters.{k}", f"is {kw[k]}", "a number >= 0")
        else:
            kw[k] = v.number(val, f"parameters.{k}", positive=True)
    theta = v.number(top["theta_max_deg"], "theta_max_deg")
    if not 0 < theta < 90:
        v.fail("theta_max_deg", f"is {theta}", "a number in (0, 90)")
    name = top["name"] if isinstance(top["name"], str) else "peg"
    try:
        out = peg_in_hole(theta_max_deg=theta, name=name, **kw)
    except GeometryError as err:
        v.fail(err.path, err.what, err.expected)
    out["schema_version"] = top["schema_version"]
    if top.get("options"):
        out["options"] = {**out.get("options", {}), **top["options"]}
    if "device" in top:
        out["device"] = top["device"]
    return out


def _vertices(v: _V, x: Any, path: str) -> dict[str, tuple[float, float]]:
    if not isinstance(x, dict) or not x:
        v.fail(path, f"is {_kind(x)}", "a mapping of vertex name to [x, y]")
    out = {}
    for k, p in x.items():
        if not isinstance(k, str) or "-" in k:
            v.fail(path, f"vertex name {k!r} is not allowed", "names without '-'")
        out[k] = v.vector(p, f"{path}.{k}", 2)
    return out


def _check_polygon(v: _V, verts: dict[str, tuple[float, float]], path: str) -> None:
    p = np.array(list(verts.values()))
    if len(p) < 3:
        v.fail(path, f"has {len(p)} vertices", "a polygon of at least 3 vertices")
    for i in range(len(p)):
        for j in range(i + 1, len(p)):
            if np.allclose(p[i], p[j]):
                v.fail(path, f"repeats a vertex ({list(verts)[i]} and {list(verts)[j]})",
                       "distinct vertices")
    e = np.roll(p, -1, axis=0) - p
    turn = e[:, 0] * np.roll(e[:, 1], -1) - e[:, 1] * np.roll(e[:, 0], -1)
    if not (np.all(turn > 1e-12) or np.all(turn < -1e-12)):
        v.fail(path, "is not a convex polygon in vertex order", "a convex polygon (either orientation)")
    winding = np.sum(np.arctan2(turn, np.sum(e * np.roll(e, -1, axis=0), axis=1)))
    if abs(abs(winding) - 2 * np.pi) > 1e-6:
        v.fail(path, "is not a simple polygon", "a simple convex polygon")


def _options(v: _V, x: Any, overrides: dict[str, str]) -> Options:
    names = set(Options.field_names())
    given = dict(v.mapping(x, "options", set(), names))
    for k, s in overrides.items():
        if k not in names:
            near = difflib.get_close_matches(k, sorted(names), n=1)
            hint = f"; did you mean '{near[0]}'?" if near else ""
            v.fail(f"--set {k}", f"unknown option{hint}", "one of " + ", ".join(sorted(names)))
        given[k] = _scalar(s)
    out: dict[str, Any] = {}
    for k, val in given.items():
        p = f"options.{k}"
        if k in ("margin", "epsilon_diag", "mu_max"):
            out[k] = v.number(val, p, positive=True)
        elif k == "min_eigenvalue":
            out[k] = v.number(val, p)
            if not 0.0 <= out[k] < 1.0 / 3.0:
                v.fail(p, f"is {out[k]}", "a number in [0, 1/3) (eigenvalue bound of the trace-1 A)")
        elif k in ("theta_sub_boxes", "delta_sub_boxes"):
            out[k] = v.integer(val, p, 1, 64)
        elif k in ("sliding_consistency", "tilt_invariance"):
            if not isinstance(val, bool):
                v.fail(p, f"is {_kind(val)}", "true or false")
            out[k] = val
        elif k == "two_point_delta_box":
            if val not in ("geometric", "paper"):
                v.fail(p, f"is {_kind(val)}", "'geometric' or 'paper'")
            out[k] = val
        elif k == "objective":
            if val not in OBJECTIVES:
                v.fail(p, f"is {_kind(val)}", "'mu' (maximise mu_M) or 'margin' (frictionless: maximise the margin)")
            out[k] = val
    return Options(**out)


def _scalar(s: str) -> Any:
    """A command-line value: int, float, true/false, or the string itself."""
    for conv in (int, float):
        try:
            return conv(s)
        except ValueError:
            pass
    return {"true": True, "false": False}.get(s.lower(), s)


def _theta_value(v: _V, x: Any, path: str, theta_max: float) -> float:
    if isinstance(x, str):
        table = {"theta_max": theta_max, "-theta_max": -theta_max}
        if x not in table:
            v.fail(path, f"is the string {x!r}", "a number of degrees, 'theta_max' or '-theta_max'")
        return table[x]
    val = v.number(x, path)
    if abs(val) > theta_max + 1e-12:
        v.fail(path, f"is {val}", f"an angle within [-theta_max_deg, theta_max_deg] = [{-theta_max}, {theta_max}]")
    return val


def _state(v: _V, s: Any, path: str, pverts, order, fverts, fedges, theta_max: float,
           opts: Options, edge_lengths: dict | None = None) -> StateSpec:
    s = v.mapping(s, path, {"name", "type", "contacts", "theta_deg", "slide"},
                  {"rotation", "sub_boxes", "note"})
    name = s["name"]
    if not isinstance(name, str) or not name:
        v.fail(f"{path}.name", f"is {_kind(name)}", "a non-empty string")
    typ = s["type"]
    if typ not in STATE_TYPES:
        v.fail(f"{path}.type", f"is {_kind(typ)}", "one of " + ", ".join(STATE_TYPES))
    kinds = typ.split(",")
    raw_c = s["contacts"]
    if not isinstance(raw_c, list) or len(raw_c) != len(kinds):
        got = f"has {len(raw_c)} contact(s)" if isinstance(raw_c, list) else f"is {_kind(raw_c)}"
        v.fail(f"{path}.contacts", got, f"a list of {len(kinds)} contact(s) for type {typ}")
    th = s["theta_deg"]
    if not isinstance(th, list) or len(th) != 2:
        v.fail(f"{path}.theta_deg", f"is {_kind(th)}", "[lo, hi] in degrees")
    lo = _theta_value(v, th[0], f"{path}.theta_deg[0]", theta_max)
    hi = _theta_value(v, th[1], f"{path}.theta_deg[1]", theta_max)
    if not lo < hi:
        v.fail(f"{path}.theta_deg", f"[{lo}, {hi}] is empty or reversed", "[lo, hi] with lo < hi")
    slide = v.vector(s["slide"], f"{path}.slide", 2)
    if np.linalg.norm(slide) == 0:
        v.fail(f"{path}.slide", "is zero", "the sliding direction of the part, world frame")
    if len(kinds) == 2:
        rot_ = s.get("rotation")
        if rot_ not in ("cw", "ccw"):
            v.fail(f"{path}.rotation", f"is {_kind(rot_)}", "'cw' or 'ccw' (the error-reducing sense)")
        if lo < 0 < hi:
            v.fail(f"{path}.theta_deg", "contains 0, where a two-point state has omega = 0",
                   "a theta range on one side of 0")
        rotation = 1 if rot_ == "ccw" else -1
    else:
        if "rotation" in s:
            v.fail(f"{path}.rotation", "is given for a one-point state", "no rotation")
        rotation = 0
    sub = v.mapping(s.get("sub_boxes", {}) or {}, f"{path}.sub_boxes", set(), {"theta", "delta"})
    tsub = v.integer(sub.get("theta", opts.theta_sub_boxes), f"{path}.sub_boxes.theta", 1, 64)
    dsub = v.integer(sub.get("delta", opts.delta_sub_boxes), f"{path}.sub_boxes.delta", 1, 64)
    contacts = []
    pedges = {f"{order[i]}-{order[(i + 1) % len(order)]}" for i in range(len(order))}
    pedges |= {"-".join(reversed(e.split("-"))) for e in pedges}
    for j, (kind, c) in enumerate(zip(kinds, raw_c)):
        cp = f"{path}.contacts[{j}]"
        if kind == "v-e":
            c = v.mapping(c, cp, {"part_vertex", "fixture_edge", "delta"}, {"slide"})
            part = v.name(c["part_vertex"], f"{cp}.part_vertex", pverts, "part vertex")
            fx = v.name(c["fixture_edge"], f"{cp}.fixture_edge", fedges, "fixture edge")
            a, b = (np.array(fverts[q]) for q in fedges[fx])
            length = float(np.linalg.norm(b - a)) if edge_lengths is None else edge_lengths[fx]
        else:
            c = v.mapping(c, cp, {"part_edge", "fixture_vertex", "delta"}, {"slide"})
            pe = c["part_edge"]
            if not isinstance(pe, list) or len(pe) != 2:
                v.fail(f"{cp}.part_edge", f"is {_kind(pe)}", "[vertex, vertex] of a part edge")
            for q, x in enumerate(pe):
                v.name(x, f"{cp}.part_edge[{q}]", pverts, "part vertex")
            part = f"{pe[0]}-{pe[1]}"
            if part not in pedges:
                v.fail(f"{cp}.part_edge", f"{pe} are not adjacent vertices", "an edge of the part polygon")
            fx = v.name(c["fixture_vertex"], f"{cp}.fixture_vertex", fverts, "fixture vertex")
            length = float(np.linalg.norm(np.subtract(pverts[pe[1]], pverts[pe[0]])))
        delta = _delta(v, c["delta"], f"{cp}.delta", opts)
        if delta[0] < -1e-9 or delta[1] > length + 1e-9:
            v.fail(f"{cp}.delta", f"[{delta[0]}, {delta[1]}] leaves the edge",
                   f"an interval within [0, {length:.6g}] (distance from the edge's first vertex)")
        cs = c.get("slide")
        cslide = v.vector(cs, f"{cp}.slide", 2) if cs is not None else slide
        contacts.append(ContactSpec(kind, part, fx, delta, cslide))
    return StateSpec(name=name, type=typ, contacts=tuple(contacts),
                     theta=(math.radians(lo), math.radians(hi)), rotation=rotation,
                     theta_sub_boxes=tsub, delta_sub_boxes=dsub)


def _delta(v: _V, x: Any, path: str, opts: Options) -> tuple[float, float]:
    if isinstance(x, dict):
        v.mapping(x, path, {"geometric"}, {"paper"})
        key = opts.two_point_delta_box if opts.two_point_delta_box in x else "geometric"
        return v.interval(x[key], f"{path}.{key}")
    return v.interval(x, path)


def _check_slide(v: _V, spec: Spec, st: StateSpec, c: ContactSpec, path: str) -> None:
    con = spec.contact(st, c)
    mid = 0.5 * (st.theta[0] + st.theta[1])
    tan = np.array(con.e) if c.kind == "v-e" else rot(mid, np.array(con.re))
    if abs(np.dot(np.array(c.slide), tan)) < 1e-9 * np.linalg.norm(c.slide):
        v.fail(f"{path}.slide", "is perpendicular to the contact's tangent",
               "a sliding direction with a component along the contact")


Validator = _V
"""The validation helpers bound to one file (what :mod:`admsel.spatial.spec` validates 3-D specs with)."""
describe = _kind
"""How an error message names a value as written (``a mapping``, ``the string 'x'``, ``empty``, ...)."""
