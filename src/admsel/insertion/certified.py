"""The certified set of the insertion guarantee: initial set, Theta, the measure, the funnel.

The initial set (:func:`initial_set`, :func:`report_initial_set`), the certified tilt Theta
(:func:`tilt_max`), the states enumerated up to Theta (:func:`certified_spec`), the measure ``V =
|theta| + k h`` (:class:`Measure`, :func:`measure_for`), the funnel that cuts each state to the tilts
a certified motion can reach (:func:`funnel_spec`), and all of it together (:func:`prepare`,
:class:`Certified`, :func:`certified_set_dict`). The argument: :mod:`admsel.insertion` and
docs/insertion.md.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from admsel.enumerate import auto_entries, union_entries
from admsel.errors import SpecError
from admsel.files import report_document
from admsel.geometry import rot, two_point_pose
from admsel.initial import (DEFAULT_HEIGHT, InitialSet, corner_boxes, corner_limited, default_lateral, height,
                            landing_problems, start_poses)
from admsel.insertion.tube import Tube, tube_spec
from admsel.insertion.face import face_contacts
from admsel.spec import MAX_ABS, Spec, StateSpec, with_states
from admsel.tolerances import (at, box_geometries, corner_specs, corners, describe, edge_lengths, require_covered,
                                verify_geometries)

DEFAULT_TILT_MARGIN_DEG = 1.5  # default Theta of the measure: this much above the largest initial tilt
DEFAULT_TUBE_MARGIN_DEG = 2.0  # default Theta of the tube (its cap): this much above the largest initial tilt
_H_PAD = 1e-4  # safety on sampled heights (times length_scale; makes k smaller, never larger)


# --------------------------------------------------------------------------------------------
# The certified set and the measure


def require_box_covered(spec: Spec) -> None:
    """Refuse a tolerance box the insertion certificate does not cover: outside the instant one's.

    The states are enumerated over the box by :func:`certified_spec` whatever the spec lists, so
    hand-written states do not matter here. A grip group is covered as in the instant guarantee, by
    the change of frame (:mod:`admsel.grip`; :class:`admsel.guarantee.insertion.Insertion` builds the
    certified set in the part's frame).

    Raises:
        SpecError: on ``tolerances``, naming the entry and why.
    """
    require_covered(dataclasses.replace(spec, auto_states=True))


def certified_spec(spec: Spec, tilt_max_deg: float) -> Spec:
    """The spec with its states enumerated up to ``|theta| <= tilt_max_deg`` (the certified set's states).

    Uses the spec's ``enumeration`` block (lateral bound, cut-off, rounding) with theta_M =
    Theta; the part, fixture, options and everything else are the spec's. A spec with
    ``tolerances`` gets the union of the states over its box
    (:func:`admsel.enumerate.union_entries`) and keeps its box: the certified set's geometric
    bounds are then taken over the box's corners (docs/insertion.md, "Over a tolerance box").

    Raises:
        SpecError: no ``enumeration`` block, or the enumerator finds nothing; a tolerance box the
            certificate does not cover (:func:`admsel.tolerances.require_covered`).
    """
    if spec.enumeration is None:
        raise SpecError(spec.file, "enumeration", "is missing",
                        "lateral and cut_off, which --guarantee insertion needs to enumerate the states "
                        "up to the certified tilt")
    if spec.tolerances:
        require_box_covered(spec)
        entries, info = union_entries(spec, tilt_max_deg)
        out = with_states(spec, entries, "contact_states (insertion, over the tolerance box)", tilt_max_deg,
                          edge_lengths(spec))
        return dataclasses.replace(out, auto_states=True, box_union=info)
    entries = auto_entries(spec, tilt_max_deg)
    out = with_states(spec, entries, "contact_states (insertion)", tilt_max_deg)
    return dataclasses.replace(out, auto_states=True)


def _initial_tilts(spec: Spec) -> tuple[float, float]:
    """The initial tilt range in radians: ``initial.theta_deg``, default ``+-theta_max``."""
    ini = spec.initial
    return tuple(math.radians(t) for t in ini.theta_deg) if ini.theta_deg else (-spec.theta_max, spec.theta_max)


def initial_set(spec: Spec, spec_e: Spec | None = None) -> InitialSet:
    """The spec's ``initial:`` block with its defaults resolved (:mod:`admsel.initial`).

    The default lateral range (:func:`admsel.initial.default_lateral`) counts a part edge that
    first touches a fixture vertex inside an ``{e-v}`` state's box as covered, also at the end of
    the edge chain. The states are ``spec_e``'s (the certified set's, enumerated up to Theta);
    without ``spec_e`` they are enumerated here (:func:`certified_spec` at :func:`tilt_max`), and
    only if the range without them ends at such a touch (:func:`admsel.initial.corner_limited`).

    Args:
        spec: the spec.
        spec_e: the spec with its states enumerated up to Theta, if the caller has it.

    Returns:
        The initial set.

    Raises:
        SpecError: the enumeration fails (as for :func:`certified_spec`), where it is needed.
    """
    if spec.tolerances and spec.initial.lateral is None:
        # over a tolerance box: the default range at the nominal drawing and at every corner, intersected
        sets = [initial_set(at(spec, g), None if spec_e is None else at(spec_e, g)) for g in box_geometries(spec)]
        lo, hi = max(x.lateral[0] for x in sets), min(x.lateral[1] for x in sets)
        return InitialSet(sets[0].theta, (lo, hi) if lo <= hi else (0.0, 0.0), sets[0].height)
    ini = spec.initial
    th = _initial_tilts(spec)
    h = ini.height if ini.height is not None else DEFAULT_HEIGHT
    if ini.lateral is not None:
        return InitialSet(th, ini.lateral, h)
    lat = default_lateral(spec, th, h, corners=corner_boxes(spec_e) if spec_e is not None else ())
    if spec_e is None and spec.enumeration is not None and corner_limited(spec, th, h, lat):
        spec_e = certified_spec(spec, math.degrees(tilt_max(spec, InitialSet(th, lat, h))))
        lat = default_lateral(spec, th, h, corners=corner_boxes(spec_e))
    return InitialSet(th, lat, h)


def report_initial_set(path: str) -> InitialSet | None:
    """The ``initial_set`` of a solve report (JSON), or ``None`` (a plain matrix file, or no such key).

    Raises:
        SpecError: the key is there but malformed.
    """
    doc = report_document(path)
    ini = doc.get("initial_set") if doc is not None else None
    if ini is None:
        return None
    try:
        th = tuple(math.radians(float(t)) for t in ini["theta_deg"])
        lat = tuple(float(x) for x in ini["lateral"])
        h = float(ini["height"])
        assert len(th) == 2 and len(lat) == 2 and th[0] <= th[1] and lat[0] <= lat[1] and h > 0
        assert all(math.isfinite(v) and abs(v) <= MAX_ABS for v in (*lat, h))
        assert all(not isinstance(v, bool) for v in (*ini["theta_deg"], *ini["lateral"], ini["height"]))
    except (KeyError, TypeError, ValueError, AssertionError):
        raise SpecError(str(path), "initial_set", "is malformed",
                        f"theta_deg [lo, hi] in degrees, lateral [lo, hi] and height > 0, numbers of magnitude at most "
                        f"{MAX_ABS:g}") from None
    return InitialSet(th, lat, h)


def tilt_max(spec: Spec, init: InitialSet, funnel: str = "measure") -> float:
    """Theta in radians: ``insertion.tilt_max_deg``, or a default margin above the initial tilts.

    The margin is DEFAULT_TILT_MARGIN_DEG for the measure and DEFAULT_TUBE_MARGIN_DEG for the tube.
    """
    if spec.insertion.tilt_max_deg is not None:
        return math.radians(spec.insertion.tilt_max_deg)
    margin = DEFAULT_TUBE_MARGIN_DEG if funnel == "tube" else DEFAULT_TILT_MARGIN_DEG
    return max(abs(init.theta[0]), abs(init.theta[1])) + math.radians(margin)


@dataclass(frozen=True)
class Measure:
    """``V(q) = |theta| + k h(q)``: what decreases along every certified motion, and the rate bound.

    ``h`` is the height of the body origin against the direction of insertion. ``k`` (rad per
    length) is the largest with ``V(q0) - k h_min <= Theta`` for every start ``q0``: then
    ``|theta| <= V(q) - k h(q) <= V(q0) - k h_min <= Theta`` wherever the part goes.
    """

    tilt_max: float
    k: float
    h_min: float
    h0_max: float
    descent: float
    v0_norm: float
    v_max: float = 0.0  # the largest V over the initial set (with the safety pads)

    def as_dict(self) -> dict:
        return {"V": "|theta| + k h", "h": "height of the body origin against the direction of insertion",
                "k_rad_per_length": self.k, "tilt_max_deg": math.degrees(self.tilt_max),
                "h_min": self.h_min, "h0_max": self.h0_max, "descent_min": self.descent,
                "descent_min_speed": self.descent * self.v0_norm,
                "time_bound": (self.h0_max - self.h_min) / (self.descent * self.v0_norm)}


def box_heights(spec: Spec, n: int = 41) -> np.ndarray:
    """Heights of the body origin over every state's box (a grid of ``n`` per variable, its corners included).

    Over a tolerance box, at every corner geometry: at a fixed configuration the origin height is
    affine in the offsets (docs/insertion.md, "Over a tolerance box"), so its extremes over the box
    are among the corners' values.
    """
    if spec.tolerances:
        return np.concatenate([box_heights(g, n) for g in corner_specs(spec)])
    out = []
    for st in spec.states:
        th = np.linspace(*st.theta, n)
        if len(st.contacts) == 1:
            con = spec.contact(st, st.contacts[0])
            t, d = np.meshgrid(th, np.linspace(*st.contacts[0].delta, n), indexing="ij")
            r, _, _, c = con.frame(t, d)
            p = c - rot(t, r)
        else:
            c1, c2 = (spec.contact(st, c) for c in st.contacts)
            poses = [two_point_pose(c1, c2, float(t)) for t in np.linspace(*st.theta, n * n)]
            p = np.array([pp[0] for pp in poses if pp is not None]).reshape(-1, 2)
        out.append(np.ravel(height(spec, p)))
    return np.concatenate(out)


def measure_for(spec_c: Spec, init: InitialSet, descent: float) -> Measure:
    """The measure of the certified set ``spec_c`` (states up to Theta) for the initial set ``init``.

    ``h_min`` is the lowest origin height over the states' boxes and ``h0(theta0)`` the start height
    (:func:`admsel.initial.start_poses`), both sampled and padded by ``_H_PAD`` in the safe
    direction; ``k`` solves ``max_theta0 (|theta0| + k (h0 - h_min)) = Theta`` by bisection.

    Raises:
        ValueError: an initial tilt exceeds Theta.
    """
    big = spec_c.theta_max
    if max(abs(init.theta[0]), abs(init.theta[1])) > big + 1e-12:
        raise ValueError(f"the initial tilts reach {math.degrees(max(map(abs, init.theta))):.4g} deg, beyond "
                         f"the certified tilt {math.degrees(big):.4g} deg")
    h_min = float(box_heights(spec_c).min()) - _H_PAD * spec_c.length_scale
    th0 = np.linspace(*init.theta, 401)
    h0 = np.max([height(g, start_poses(g, init, th0, np.zeros_like(th0))[:, :2]) for g in corner_specs(spec_c)],
                axis=0) + _H_PAD * spec_c.length_scale
    lo, hi = 0.0, 1.0
    while np.max(np.abs(th0) + hi * (h0 - h_min)) < big:
        hi *= 2.0
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if np.max(np.abs(th0) + mid * (h0 - h_min)) <= big else (lo, mid)
    return Measure(tilt_max=big, k=lo, h_min=h_min, h0_max=float(h0.max()), descent=descent,
                   v0_norm=float(np.linalg.norm(spec_c.v0[:2])), v_max=float(np.max(np.abs(th0) + lo * h0)))


def state_tilt_bound(spec_c: Spec, st: StateSpec, meas: Measure) -> float:
    """The largest tilt a part can have in state ``st``: ``V_max - k h_min(st)`` (radians, <= Theta).

    Along any certified motion ``V`` does not grow, so a pose at origin height ``h`` has ``|theta| <=
    V_max - k h``; over the state's box ``h >= h_min(st)`` (sampled, padded by ``_H_PAD``).
    """
    one = dataclasses.replace(spec_c, states=(st,))
    return float(meas.v_max - meas.k * (box_heights(one).min() - _H_PAD * spec_c.length_scale))


def funnel_spec(spec_c: Spec, meas: Measure) -> Spec:
    """The certified set cut to the funnel: each state's theta box within ``+-state_tilt_bound``.

    The poses cut away are ones no certified motion reaches (:func:`state_tilt_bound`); a state
    left with no theta range is dropped. The conditions are then imposed on less, and the
    argument of docs/insertion.md still covers every pose a motion can reach.
    """
    out = []
    for st in spec_c.states:
        b = min(state_tilt_bound(spec_c, st, meas), spec_c.theta_max)
        lo, hi = max(st.theta[0], -b), min(st.theta[1], b)
        if len(st.contacts) == 2 and hi - lo > 1e-9:
            lo, hi = _two_point_funnel(spec_c, st, meas, lo, hi)
        if hi - lo > 1e-9:
            out.append(dataclasses.replace(st, theta=(lo, hi)))
    return dataclasses.replace(spec_c, states=tuple(out))


def _two_point_funnel(spec_c: Spec, st: StateSpec, meas: Measure, lo: float, hi: float,
                      n: int = 401) -> tuple[float, float]:
    """The part of a two-point state's theta range inside the funnel ``|theta| <= V_max - k h(theta)``.

    Both contacts fix the pose at each theta (:func:`admsel.geometry.two_point_pose`), so the
    funnel test is one inequality along the state's curve. The range is cut at the outermost
    crossing (sampled at ``n`` thetas, bisected to 1e-12 rad), rounded outward by ``_H_PAD * k``
    for the sampling of the heights. Returns ``(lo, hi)``; ``lo >= hi`` if nothing is inside.
    """
    geos = corner_specs(spec_c)  # over a tolerance box: inside for some geometry (the slack is affine in the offsets)
    pairs = [tuple(g.contact(st, c) for c in st.contacts) for g in geos]
    h_pad = _H_PAD * spec_c.length_scale

    def slack(t: float) -> float:  # > 0 inside the funnel
        out = -np.inf
        for g, (c1, c2) in zip(geos, pairs):
            p = two_point_pose(c1, c2, t)
            out = max(out, np.inf if p is None else float(meas.v_max - meas.k * (height(g, p[0]) - h_pad) - abs(t)))
        return out

    ts = np.linspace(lo, hi, n)
    ok = np.array([slack(float(t)) >= 0 for t in ts])
    if not ok.any():
        return lo, lo
    far = hi if lo >= 0 else lo  # the large-tilt end
    i = (np.flatnonzero(ok)[-1] if lo >= 0 else np.flatnonzero(ok)[0])
    if ts[i] == far:
        return lo, hi
    a, b = float(ts[i]), float(ts[i + 1] if lo >= 0 else ts[i - 1])
    for _ in range(60):
        mid = 0.5 * (a + b)
        a, b = (mid, b) if slack(mid) >= 0 else (a, mid)
    pad = 1e-9 + h_pad * meas.k
    return (lo, min(hi, b + pad)) if lo >= 0 else (max(lo, b - pad), hi)


@dataclass(frozen=True)
class Certified:
    """Everything the insertion guarantee certifies over: initial set, enumerated and funnel-cut states, measure."""

    initial: InitialSet
    enumerated: Spec  # the states enumerated up to Theta
    measure: Measure
    spec: Spec  # the states cut to the funnel: what the rows certify
    tube: Tube | None = None  # the tilt tube when the funnel is the tube

    @property
    def funnel(self):
        """What bounds the tilt: the tube, or else the measure."""
        return self.tube if self.tube is not None else self.measure

    def as_dict(self) -> dict:
        """``initial_set``, ``certified_set`` and ``measure`` (the V-measure) or ``tube`` of a report."""
        cs = certified_set_dict(self.spec, self.enumerated)
        out = {"initial_set": {**self.initial.as_dict(),
                               "landing_checked": "first touch of the free fall on a 41 x 41 grid of the set, "
                               "corners included: every one on a state"},
               "certified_set": cs}
        if self.tube is None:
            out["measure"] = self.measure.as_dict()
        else:
            cs["tube"] = self.tube.as_dict()
            cs["free"] = "every pose with |theta| <= Theta(h) out of contact"
            cs["dropped_by_funnel"] = cs.pop("dropped_by_funnel")
        return out


DEFAULT_TUBE = ((0.0, 0.0), (0.06, 0.05), (0.16, 0.6), (1.0, 1.0))
"""The default tube's knots ``(depth fraction, tilt fraction)``: depth as a fraction of the states'
whole depth range, tilt from the largest initial tilt (0) to Theta (1). Measured on the peg under the
default condition limit (3 starts each, docs/insertion.md *Results*): mu_M 0.7994 at condition 1000
(0.7937 with tilt fractions 0, 0.025, 0.5, 0.95; 0.7927 with 0, 0.075, 0.7, 1; 0.759 to 0.785 for
knots at 0.034-0.25 and 0.1-0.27 of the depth), 0.7121 at condition 250."""


def tube_for(spec_e: Spec, init: InitialSet, meas: Measure, knots=None):
    """The tube of the certified set: knots ``(depth, theta_deg)`` below the highest state pose.

    ``knots`` None: :data:`DEFAULT_TUBE` on the states' depth range. Depth 0 is the highest origin
    height over the states' boxes (sampled, padded up by ``_H_PAD``); a tube must start at least at
    the largest initial tilt and stay within Theta (``spec_e.theta_max``).

    Raises:
        ValueError: a knot tilt below the initial tilts or beyond Theta.
    """
    h_top = float(box_heights(spec_e).max()) + _H_PAD * spec_e.length_scale
    th0 = max(abs(init.theta[0]), abs(init.theta[1]))
    big = spec_e.theta_max
    if knots is None:
        depth = h_top - meas.h_min
        knots = tuple((f * depth, math.degrees(th0 + g * (big - th0))) for f, g in DEFAULT_TUBE)
    if math.radians(knots[0][1]) < th0 - 1e-12:
        raise ValueError(f"the tube starts at {knots[0][1]:.4g} deg, below the largest initial tilt "
                         f"{math.degrees(th0):.4g} deg")
    if math.radians(knots[-1][1]) > big + 1e-12:
        raise ValueError(f"the tube reaches {knots[-1][1]:.4g} deg, beyond the certified tilt "
                         f"{math.degrees(big):.4g} deg")
    return Tube(tuple(h_top - d for d, _ in knots), tuple(math.radians(t) for _, t in knots), big, meas.h_min,
                meas.h0_max, meas.descent, meas.v0_norm)


def box_landing_problems(spec: Spec, spec_e: Spec, init: InitialSet) -> list[str]:
    """:func:`admsel.initial.landing_problems` of the initial set, at every geometry verify samples of a tolerance box.

    Without ``tolerances``, the landing check of the spec itself. Over a box, the first touch is
    checked on the same grid of start poses at every geometry of
    :func:`admsel.tolerances.verify_geometries` (a 3-point grid of the box, the nominal drawing
    too), each with the states' boxes (the union) at that geometry; a problem names its geometry.
    The landing check is sampled, over the box as it is over the initial set.

    Args:
        spec: the spec.
        spec_e: its states enumerated up to Theta (over a box: the union).
        init: the initial set.

    Returns:
        The problems (empty: every start lands on a state at every geometry checked).
    """
    if not spec.tolerances:
        return landing_problems(spec, init, corners=corner_boxes(spec_e))
    out = []
    for g in verify_geometries(spec):
        out += [f"at the geometry {describe(spec, g)} of the tolerance box: {p}"
                for p in landing_problems(at(spec, g), init, corners=corner_boxes(at(spec_e, g)))]
    return out


def prepare(spec: Spec, tilt_max_deg: float | None = None, funnel: str | None = None, tube=None) -> Certified:
    """The certified set of a spec: initial set (landing checked), states up to Theta, measure, funnel.

    ``tilt_max_deg`` overrides ``insertion.tilt_max_deg`` (and its default).

    Raises:
        SpecError: no ``enumeration`` block; an initial set whose free fall lands outside every
            state; an initial tilt beyond Theta; v0 with a rotation.
    """
    if spec.enumeration is None:
        raise SpecError(spec.file, "enumeration", "is missing",
                        "lateral and cut_off, which --guarantee insertion needs to enumerate the states "
                        "up to the certified tilt")
    if spec.v0[2] != 0.0:
        raise SpecError(spec.file, "v0", f"has the rotation {spec.v0[2]:g}: the free fall from the initial set is not "
                        "a translation", "v0 = [vx, vy, 0] with --guarantee insertion")
    tilts = InitialSet(_initial_tilts(spec), (0.0, 0.0), DEFAULT_HEIGHT)  # Theta depends on the tilts only
    funnel = funnel or spec.insertion.funnel
    big = math.radians(tilt_max_deg) if tilt_max_deg is not None else tilt_max(spec, tilts, funnel)
    spec_e = certified_spec(spec, math.degrees(big))
    init = initial_set(spec, spec_e)
    landing = box_landing_problems(spec, spec_e, init)
    if landing:
        own = "(expected" in landing[0]  # the reason says what it expected itself: no second clause
        raise SpecError(spec.file, "initial", f"{landing[0]} ({len(landing)} of the checked start poses)",
                        None if own else "an initial set whose free fall first touches a listed fixture edge inside "
                        "enumeration.lateral, away from the ends of the edge chain, or a part edge on a "
                        "fixture vertex inside a state's box")
    try:
        meas = measure_for(spec_e, init, spec.insertion.descent)
    except ValueError as err:
        raise SpecError(spec.file, "insertion.tilt_max_deg", str(err),
                        "a certified tilt at least the largest initial tilt") from None
    if funnel == "measure":
        return _no_face_over_box(Certified(init, spec_e, meas, funnel_spec(spec_e, meas)))
    try:
        tb = tube_for(spec_e, init, meas, tube if tube is not None else spec.insertion.tube)
    except ValueError as err:
        raise SpecError(spec.file, "insertion.tube", str(err),
                        "knots from the largest initial tilt up to the certified tilt") from None
    return _no_face_over_box(Certified(init, spec_e, meas, tube_spec(spec_e, tb), tb))


def corner_sets(cert: Certified) -> list[Spec]:
    """The certified set at every corner of a tolerance box: that geometry's own states, cut to the common funnel.

    What the sampled check judges at each corner (:func:`admsel.insertion.check_insertion`): the
    configurations that part and fixture can reach (its own enumeration up to Theta, not the
    union's wider boxes, which another geometry reaches), with the tube or measure certified over
    the box. ``[cert.spec]`` without ``tolerances``.

    Args:
        cert: the certified set (over the box).

    Returns:
        One spec per corner of :func:`admsel.tolerances.corners`, without ``tolerances``.
    """
    sp = cert.spec
    if not sp.tolerances:
        return [sp]
    out = []
    for g in corners(sp):
        own = certified_spec(at(dataclasses.replace(cert.enumerated, states=(), box_union=None), g),
                             math.degrees(sp.theta_max))
        out.append(tube_spec(own, cert.tube) if cert.tube is not None else funnel_spec(own, cert.measure))
    return out


def _no_face_over_box(cert: Certified) -> Certified:
    """The certified set, unless a face contact (:mod:`admsel.insertion.face`) occurs at a corner of a tolerance box.

    Raises:
        SpecError: on ``tolerances``: the face contact's segment moves with the offsets, which its
            rows do not cover yet.
    """
    sp = cert.spec
    if sp.tolerances:
        for g in corner_specs(sp):
            faces = face_contacts(g)
            if faces:
                raise SpecError(sp.file, "tolerances", f"the face contact {faces[0].state.name} (a part edge flush on "
                                "a loaded fixture edge) is certified at one geometry only", "a tolerance box without "
                                "face contacts for --guarantee insertion (admsel verify samples any box)")
    return cert



def certified_set_dict(spec_c: Spec, spec_e: Spec) -> dict:
    """The certified set for the report: Theta, every state with its box, what the funnel cut away.

    ``spec_e``: the states as enumerated up to Theta; ``spec_c``: the same cut to the funnel
    (:func:`funnel_spec`), the boxes the rows certify. ``face_contacts``, only where there are
    any: the part edges flush on loaded fixture edges, each certified as a state of its own
    (:mod:`admsel.insertion.face`).
    """
    cut = {st.name: st for st in spec_c.states}
    states, dropped = [], []
    for st in spec_e.states:
        if st.name not in cut:
            dropped.append(st.name)
            continue
        c = cut[st.name]
        states.append({"name": st.name, "type": st.type, "theta_deg": [math.degrees(t) for t in c.theta],
                       "enumerated_theta_deg": [math.degrees(t) for t in st.theta],
                       "contacts": [{"part": x.part, "fixture": x.fixture, "delta": list(x.delta)}
                                    for x in c.contacts]})
    faces = face_contacts(spec_c)
    return {"tilt_max_deg": math.degrees(spec_c.theta_max), "states": states, "dropped_by_funnel": dropped,
            **({"face_contacts": [fc.as_dict() for fc in faces]} if faces else {}),
            "free": f"every pose with |theta| <= {math.degrees(spec_c.theta_max):.6g} deg out of contact"}
