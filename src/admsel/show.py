"""``admsel show``: what a picture of a problem draws, and where (pure geometry, no matplotlib).

:func:`scene` turns a spec into panels of world-frame polylines and markers: an overview (the
fixture with its edges and vertices named, the part at its mated pose, its feature points, the
nominal motion ``v0``) and, for every contact state, one small panel per boundary configuration:

* one-point states: the four corners of the ``(theta, delta)`` box, the body placed by
  ``p = c - R r`` (:func:`admsel.geometry.body_pose`), so the contact holds by construction;
* two-point states: the two ends of the theta box, the body and both deltas solved from the two
  contacts (:func:`admsel.geometry.two_point_pose`). Where the pose at an end has a delta outside
  its box but the curve enters the boxes further in (a theta box rounded outward past where the
  state begins, as the enumerator writes it), the end is drawn where the configurations end
  (:func:`curve_end`) and a note says so; a delta outside its box at every theta is flagged (!).

:func:`admsel.plot.render_scene` draws a scene; tests check the scene itself (every drawn pose
touches the features its state names) and the drawn limits, not pixels.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from itertools import product

import numpy as np

from admsel.device import centre_reading, compliance_center
from admsel.geometry import body_pose, rot, two_point_pose
from admsel.initial import start_poses
from admsel.spec import Spec, StateSpec

BOX_TOL = 1e-9  # a solved delta this far (times length_scale) outside its box still counts as inside


@dataclass(frozen=True)
class Polyline:
    """A polyline in the world frame. ``role``: fixture, contact_feature, part, mated or v0."""

    role: str
    points: np.ndarray  # (k, 2)
    closed: bool = False
    label: str = ""


@dataclass(frozen=True)
class Marker:
    """A point in the world frame. ``role``: fixture_vertex, feature_point, contact_vertex or contact."""

    role: str
    xy: tuple[float, float]
    label: str = ""
    label_dir: tuple[float, float] = (0.0, 1.0)  # where the label goes, from the point (any length)


@dataclass(frozen=True)
class Configuration:
    """A boundary configuration of a state: orientation, deltas, body position and where it touches."""

    theta_deg: float
    deltas: tuple[float, ...]
    p: tuple[float, float]
    in_box: bool  # every delta within its box (one-point corners: always)
    enforced: tuple[bool, ...]  # per contact: does the pose hold it (False: a two-point state whose
    # contacts do not fix the pose, drawn from its first contact)
    box_end: float | None = None  # a two-point end moved inside: the theta box's own end (degrees), where the
    # curve is outside the delta boxes (the state's configurations end before it: drawn where they end)


@dataclass(frozen=True)
class Panel:
    """One axes of the picture."""

    title: str
    polylines: tuple[Polyline, ...]
    markers: tuple[Marker, ...]
    state: str | None = None  # None: the overview
    state_type: str | None = None
    configuration: Configuration | None = None

    def bbox(self) -> tuple[float, float, float, float]:
        """``(xmin, xmax, ymin, ymax)`` of everything in the panel."""
        pts = np.vstack([pl.points for pl in self.polylines] + [np.array([m.xy for m in self.markers])
                                                                  if self.markers else np.zeros((0, 2))])
        return float(pts[:, 0].min()), float(pts[:, 0].max()), float(pts[:, 1].min()), float(pts[:, 1].max())


@dataclass(frozen=True)
class Scene:
    """The picture of a problem: the overview panel, then the state panels in state order."""

    name: str
    overview: Panel
    rows: tuple[tuple[Panel, ...], ...]  # one row of boundary configurations per state
    notes: tuple[str, ...] = field(default=())
    heading: str = ("right: the boundary configurations of every contact state\n(red: the fixture feature in "
                    "contact; (!): a delta outside its box)")

    def panels(self) -> list[Panel]:
        return [self.overview] + [p for row in self.rows for p in row]


def part_outline(spec: Spec, theta: float, p) -> np.ndarray:
    """World outline of the part at orientation ``theta`` (rad) and body position ``p``, in vertex order."""
    body = np.array([spec.part_vertices[k] for k in spec.part_order])
    return np.asarray(p, float) + rot(theta, body)


def fixture_polylines(spec: Spec, highlight: set[str] = frozenset()) -> list[Polyline]:
    """One polyline per fixture edge, labelled; edges in ``highlight`` get the role contact_feature."""
    out = []
    for name, (a, b) in spec.fixture_edges.items():
        pts = np.array([spec.fixture_vertices[a], spec.fixture_vertices[b]], float)
        out.append(Polyline("contact_feature" if name in highlight else "fixture", pts, label=name))
    return out


def boundary_configurations(spec: Spec, state: StateSpec) -> list[Configuration]:
    """The configurations at the corners of a state's box (one-point) or the ends of its theta box (two-point)."""
    contacts = [spec.contact(state, c) for c in state.contacts]
    out = []
    if len(contacts) == 2:
        tol = BOX_TOL * spec.length_scale

        def inside(th: float) -> bool:
            sol = two_point_pose(contacts[0], contacts[1], th)
            return sol is not None and all(c.delta[0] - tol <= d <= c.delta[1] + tol
                                           for c, d in zip(state.contacts, sol[1:]))

        for th in state.theta:
            sol = two_point_pose(contacts[0], contacts[1], th)
            if sol is not None:
                end = None
                if not inside(th):  # the state's configurations may end before its (rounded) theta box does
                    inner = curve_end(inside, th, state.theta[1] if th == state.theta[0] else state.theta[0])
                    if inner is not None:
                        end, th = math.degrees(th), inner
                        sol = two_point_pose(contacts[0], contacts[1], th)
                p, d1, d2 = sol
                out.append(Configuration(math.degrees(th), (d1, d2), (float(p[0]), float(p[1])), inside(th),
                                         (True, True), end))
                continue
            for d1 in state.contacts[0].delta:  # the pose is not fixed: the first contact's corners
                p = body_pose(contacts[0], th, d1)
                out.append(Configuration(math.degrees(th), (d1, math.nan), (float(p[0]), float(p[1])), True,
                                         (True, False)))
        return out
    for th, d in product(state.theta, state.contacts[0].delta):
        p = body_pose(contacts[0], th, d)
        out.append(Configuration(math.degrees(th), (d,), (float(p[0]), float(p[1])), True, (True,)))
    return out


def curve_end(inside, end: float, other: float, n: int = 200) -> float | None:
    """The theta nearest ``end`` (towards ``other``) at which ``inside(theta)`` holds, to 1e-12 rad; None if none.

    The first of ``n`` even steps from ``end`` that is inside, then bisection between it and the
    step before (the deltas of a two-point pose move continuously with theta).
    """
    ths = np.linspace(end, other, n + 1)
    k = next((i for i, t in enumerate(ths) if inside(float(t))), None)
    if k is None:
        return None
    lo, hi = float(ths[k - 1]), float(ths[k])  # outside, inside
    while abs(hi - lo) > 1e-12:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if inside(mid) else (mid, hi)
    return hi


def contact_points(spec: Spec, state: StateSpec, conf: Configuration) -> list[tuple[float, float]]:
    """World contact points of a configuration (the part vertex, or the fixture vertex)."""
    out = []
    th = math.radians(conf.theta_deg)
    for c, held in zip(state.contacts, conf.enforced):
        if not held:
            continue
        if c.kind == "v-e":
            xy = np.asarray(conf.p) + rot(th, np.array(spec.part_vertices[c.part]))
        else:
            xy = np.array(spec.fixture_vertices[c.fixture])
        out.append((float(xy[0]), float(xy[1])))
    return out


def _label(conf: Configuration) -> str:
    ds = ", ".join("-" if math.isnan(d) else f"{d:.3g}" for d in conf.deltas)
    return f"\u03b8 {conf.theta_deg:.3g}\u00b0\n\u03b4 {ds}" + ("" if conf.in_box else " (!)")


def state_panels(spec: Spec, state: StateSpec) -> tuple[list[Panel], list[str]]:
    """The small multiples of one state and notes on configurations outside the state's box."""
    edges = {c.fixture for c in state.contacts if c.kind == "v-e"}
    verts = [c.fixture for c in state.contacts if c.kind == "e-v"]
    mated = Polyline("mated", part_outline(spec, 0.0, (0.0, 0.0)), closed=True)
    panels, notes = [], []
    for conf in boundary_configurations(spec, state):
        lines = fixture_polylines(spec, edges) + [mated, Polyline(
            "part", part_outline(spec, math.radians(conf.theta_deg), conf.p), closed=True)]
        marks = [Marker("contact_vertex", tuple(spec.fixture_vertices[v]), v) for v in verts]
        marks += [Marker("contact", xy) for xy in contact_points(spec, state, conf)]
        panels.append(Panel(_label(conf), tuple(lines), tuple(marks), state.name, state.type, conf))
        if conf.box_end is not None:
            notes.append(f"state '{state.name}': its configurations end at theta = {conf.theta_deg:.6g} deg, inside "
                         f"its theta box's end {conf.box_end:.6g} deg (beyond it the two contacts leave their delta "
                         "boxes); drawn where they end")
        for k, (c, d) in enumerate(zip(state.contacts, conf.deltas)):
            if not c.delta[0] - BOX_TOL * spec.length_scale <= d <= c.delta[1] + BOX_TOL * spec.length_scale:
                notes.append(f"state '{state.name}': at theta = {conf.theta_deg:.6g} deg contact {k} ({c.kind}, "
                             f"{c.part} on {c.fixture}) is at delta = {d:.6g}, outside its box "
                             f"[{c.delta[0]:g}, {c.delta[1]:g}]")
        if not all(conf.enforced):
            notes.append(f"state '{state.name}': at theta = {conf.theta_deg:.6g} deg the two contacts do not fix "
                         "the pose; drawn at the first contact's box corners")
    return panels, notes


def overview_panel(spec: Spec) -> Panel:
    """The fixture (edges and vertices named), the part at its mated pose, its feature points and v0."""
    mated = part_outline(spec, 0.0, (0.0, 0.0))
    lines = fixture_polylines(spec) + [Polyline("part", mated, closed=True, label="mated pose")]
    centre = mated.mean(axis=0)
    v = np.array(spec.v0[:2], float)
    if np.linalg.norm(v) > 0:
        size = 0.25 * float(np.ptp(mated, axis=0).max())
        lines.append(Polyline("v0", np.array([centre, centre + size * v / np.linalg.norm(v)]), label="v0"))
    solid = {name: np.zeros(2) for name in spec.fixture_vertices}  # label on the fixture's side
    for a, b in spec.fixture_edges.values():
        e = np.subtract(spec.fixture_vertices[b], spec.fixture_vertices[a])
        n = np.array([e[1], -e[0]]) / np.linalg.norm(e)  # right of the edge: the fixture side
        solid[a] += n
        solid[b] += n
    marks = [Marker("fixture_vertex", tuple(xy), name, tuple(solid[name]))
             for name, xy in spec.fixture_vertices.items()]
    marks += [Marker("feature_point", tuple(spec.part_vertices[k]), k,
                     tuple(centre - np.array(spec.part_vertices[k]))) for k in spec.feature_points]
    return Panel(f"{spec.name}: fixture, mated part, feature points", tuple(lines), tuple(marks))


def scene(spec: Spec) -> Scene:
    """The whole picture of a spec (pure: no drawing)."""
    rows, notes = [], []
    for st in spec.states:
        panels, n = state_panels(spec, st)
        rows.append(tuple(panels))
        notes += n
    return Scene(spec.name, overview_panel(spec), tuple(rows), tuple(notes))


def with_centre(sc: Scene, spec: Spec, a) -> Scene:
    """The scene with the compliance centre of ``a`` marked on the overview (at the mated pose).

    A centre farther from the part than the part's own size is not drawn (it would shrink the
    picture to nothing); a note says where it is instead.
    """
    c = compliance_center(a)
    rd = centre_reading(spec, c)
    body = np.array([spec.part_vertices[k] for k in spec.part_order], float)
    size = float(np.ptp(body, axis=0).max())
    far = float(np.min(np.linalg.norm(body - np.array(c.point), axis=1))) > size
    note = (f"compliance centre at ({c.point[0]:.3g}, {c.point[1]:.3g}), {rd['below_tip']:.3g} below the tip"
            + (" (off the picture)" if far else ""))
    ov = sc.overview
    marks = ov.markers if far else ov.markers + (Marker("centre", c.point, "compliance centre", (1.0, 0.0)),)
    return Scene(sc.name, Panel(ov.title, ov.polylines, marks), sc.rows, sc.notes + (note,), sc.heading)


def certified_scene(cert) -> Scene:
    """The picture of an insertion guarantee's certified set (:class:`admsel.insertion.Certified`).

    The overview adds the part at the four corners of the initial set (tilt and lateral extremes, at
    the start height; role ``initial``); the rows are the certified states cut to the funnel, each
    at the corners of its box, as :func:`scene` draws a spec's states.
    """
    base = scene(cert.spec)
    ov = base.overview
    init = cert.initial
    corners = start_poses(cert.spec, init, np.repeat(init.theta, 2), np.tile(init.lateral, 2))
    lines = ov.polylines + tuple(Polyline("initial", part_outline(cert.spec, float(c[2]), c[:2]), closed=True,
                                          label="initial set corner") for c in corners)
    tilt = math.degrees(cert.measure.tilt_max)
    if cert.tube is None:
        title = f"certified set: |\u03b8| \u2264 {tilt:.3g}\u00b0, V = |\u03b8| + {cert.measure.k:.3g} h decreasing"
        cut = "the funnel |\u03b8| \u2264 V_max \u2212 k h"
    else:
        knots = ", ".join(f"{math.degrees(t):.3g}\u00b0" for t in cert.tube.tilts)
        title = f"certified set: |\u03b8| \u2264 \u0398(h), the tube through {knots}"
        cut = "the tube's widest tilt over the state"
    heading = (f"right: every certified state at the corners of its box\n(cut to {cut}); dotted: the part\n"
               "at the corners of the initial set")
    return Scene(base.name, Panel(title, lines, ov.markers), base.rows, base.notes, heading)
