"""Spec generators for the paper's peg-in-hole family (Section VI, Fig. 7).

:func:`peg_in_hole` derives every contact state's box from the geometry and the readings R1-R8
written in ``problems/peg.yaml`` (which is this function's output at its defaults, with boxes
rounded outward). It exists so that a reading (hole depth, chamfer, cut-off, theta_M, the
two-point delta box) can be changed consistently, e.g. for ``scripts/readings.py``; a test
checks that it reproduces the hand-written spec.

``lateral_max`` (the paper's delta_M) bounds the lateral offset of the peg from the hole axis when
it first touches the fixture; it decides which part of each chamfer face a bottom vertex can
reach (:func:`chamfer_landing_range`). Without it, reading R3 holds: the vertex lands anywhere on
the face.
"""

from __future__ import annotations

import math
from importlib import resources

from admsel.errors import UsageError

HALF_W, HALF_L, HOLE_HALF = 1.0, 1.5, 1.1  # peg half-width, half-length; hole half-width


def _two_point(theta: float, yc: float) -> tuple[float, float]:
    """Bottom-right vertex on the right wall, left edge on the left wall-top corner (theta > 0).

    Returns ``(delta_ev, b1_y)``: the contact's distance from B3 down the left edge, and the
    world height of B1.
    """
    c, s = math.cos(theta), math.sin(theta)
    px = HOLE_HALF - (c * HALF_W + s * HALF_L)
    dx = -HOLE_HALF - px
    dy = (-HALF_W - c * dx) / s
    py = yc - dy
    y_body = -s * dx + c * dy
    return HALF_L - y_body, py + s * HALF_W - c * HALF_L


class GeometryError(ValueError):
    """A generator parameter describes a configuration the generated spec does not model.

    ``path`` is the parameter (``parameters.lateral_max``), ``what`` and ``expected`` complete the
    one-line message of :class:`admsel.spec.SpecError`.
    """

    def __init__(self, path: str, what: str, expected: str):
        self.path, self.what, self.expected = path, what, expected
        super().__init__(f"{path}: {what} (expected {expected})")


def vertex_reach_x(theta_max: float) -> float:
    """Largest horizontal distance of a bottom vertex beyond the peg centre, over |theta| <= theta_M.

    The bottom-left vertex B4 = (-HALF_W, -HALF_L) is at world x = x_c - (cos(t) HALF_W - sin(t) HALF_L)
    for a peg centred at x_c with tilt t (counter-clockwise); B1 mirrors it. The distance
    ``g(t) = HALF_W cos t - HALF_L sin t`` is largest at ``t = -theta_M`` while ``theta_M`` stays below
    ``atan(HALF_L / HALF_W)`` (56.3 deg), where ``g`` peaks at ``hypot(HALF_W, HALF_L)``.
    """
    t_peak = math.atan2(HALF_L, HALF_W)
    if theta_max >= t_peak:
        return math.hypot(HALF_W, HALF_L)
    return HALF_W * math.cos(theta_max) + HALF_L * math.sin(theta_max)


def chamfer_landing_range(theta_max: float, lateral_max: float | None, chamfer: float) -> tuple[float, float] | None:
    """The part of a chamfer face (delta from its outer end, 0..chamfer) its bottom vertex can touch.

    Reading (docs/reproduction.md, "Lateral misalignment"): the peg's centre is at most
    ``lateral_max`` (delta_M) to either side of the hole axis when it first touches the fixture,
    tilted by at most theta_M. Its bottom-left vertex then first touches the left chamfer at world
    x >= -lateral_max - vertex_reach_x(theta_M) (the chamfer face is the lowest obstacle there, and
    the vertex is the peg's point nearest to the 45-degree face for tilts below 45 deg), and the
    certified motion carries it down the face to the wall-top corner (delta = chamfer). So the
    reachable range is ``[delta_lo, chamfer]`` with the landing point of the outermost vertex as
    ``delta_lo``; by symmetry the same holds on the right chamfer.

    Returns None when no vertex can reach the face (the peg always enters the straight hole), the
    whole face ``(0, chamfer)`` for ``lateral_max`` None (reading R3). Raises GeometryError when a
    vertex could land beyond the face's outer end, on the fixture's top surface, which is not
    modelled.
    """
    if lateral_max is None:
        return 0.0, chamfer
    w = chamfer / math.sqrt(2.0)
    x_out = HOLE_HALF + w  # the face's outer end, from the hole axis
    reach = lateral_max + vertex_reach_x(theta_max)  # the outermost landing x (absolute)
    if reach > x_out + 1e-12:
        limit = x_out - vertex_reach_x(theta_max)
        expected = (f"at most {limit:.6g}: the offset at which a vertex still lands on the chamfer face at "
                    f"theta_M = {math.degrees(theta_max):g} deg; the fixture's top surface is not modelled"
                    if limit >= 0 else f"a smaller theta_M: at theta_M = {math.degrees(theta_max):g} deg even "
                    "a centred peg can land on the fixture's top surface, which is not modelled")
        raise GeometryError("parameters.lateral_max",
                            f"is {lateral_max:g}, so a bottom vertex can land on the fixture's top surface", expected)
    if reach <= HOLE_HALF:
        return None
    return min(chamfer, max(0.0, (x_out - reach) * math.sqrt(2.0))), chamfer


def _bisect(pred, lo: float, hi: float) -> float:
    """Smallest x in [lo, hi] with pred(x) true, pred monotone (false then true)."""
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if pred(mid) else (mid, hi)
    return hi


def peg_in_hole(depth: float = 3.0, chamfer: float = 0.25, cut: float = 0.3,
                theta_max_deg: float = 5.0, two_point_delta_box: str = "geometric",
                name: str = "peg", lateral_max: float | None = None) -> dict:
    """A spec document (plain dict) for the Section VI peg under the given readings.

    The peg is 2 wide and 3 long (``HALF_W``, ``HALF_L``), the hole 2.2 wide (``HOLE_HALF``); every
    length is in that unit. At the defaults the document is ``problems/peg.yaml`` (boxes rounded
    outward there). Pass it to :func:`admsel.from_document`.

    Args:
        depth: hole depth (R1); the hole bottom is at y = -1.5 (seated flush), its top at
            ``-1.5 + depth``.
        chamfer: length of the 45-degree chamfer face (R2).
        cut: insertion cut-off, height of the contact vertex above the hole bottom (R4).
        theta_max_deg: theta_M in degrees (the paper's 5).
        two_point_delta_box: option R7: ``geometric`` (the two-point states' delta boxes from the
            geometry) or ``paper`` (Section VI's width-1 box).
        name: the spec's ``name`` (the stem of its reports).
        lateral_max: delta_M, the largest lateral offset of the peg centre from the hole axis at
            first touch (:func:`chamfer_landing_range`); None: reading R3, the whole face.

    Returns:
        The spec document (``schema_version`` 1), contact states included.

    Raises:
        GeometryError: ``lateral_max`` lets a bottom vertex land on the fixture's top surface
            (which the spec does not model); a generator spec reports it as a SpecError.
    """
    tm = math.radians(theta_max_deg)
    w = chamfer / math.sqrt(2.0)
    top = -HALF_L + depth
    yc = top - w
    wall = yc + HALF_L  # wall length
    reach = wall - cut  # how far a vertex runs down a wall
    landing = chamfer_landing_range(tm, lateral_max, chamfer)
    states = [] if landing is None else [
        {"name": "left_chamfer", "type": "v-e", "theta_deg": ["-theta_max", "theta_max"],
         "slide": [0.0, -1.0],
         "contacts": [{"part_vertex": "B4", "fixture_edge": "left_chamfer", "delta": list(landing)}]},
        {"name": "right_chamfer", "type": "v-e", "theta_deg": ["-theta_max", "theta_max"],
         "slide": [0.0, -1.0],
         "contacts": [{"part_vertex": "B1", "fixture_edge": "right_chamfer",
                       "delta": [chamfer - landing[1], chamfer - landing[0]]}]},
    ]
    if reach > 0:
        side = min(2 * HALF_L, reach / math.cos(tm))
        states += [
            {"name": "left_wall", "type": "v-e", "theta_deg": ["-theta_max", 0.0], "slide": [0.0, -1.0],
             "contacts": [{"part_vertex": "B4", "fixture_edge": "left_wall", "delta": [0.0, reach]}]},
            {"name": "right_wall", "type": "v-e", "theta_deg": [0.0, "theta_max"], "slide": [0.0, -1.0],
             "contacts": [{"part_vertex": "B1", "fixture_edge": "right_wall", "delta": [cut, wall]}]},
            {"name": "left_side", "type": "e-v", "theta_deg": [0.0, "theta_max"], "slide": [0.0, -1.0],
             "contacts": [{"part_edge": ["B3", "B4"], "fixture_vertex": "LC",
                           "delta": [2 * HALF_L - side, 2 * HALF_L]}]},
            {"name": "right_side", "type": "e-v", "theta_deg": ["-theta_max", 0.0], "slide": [0.0, -1.0],
             "contacts": [{"part_edge": ["B1", "B2"], "fixture_vertex": "RC", "delta": [0.0, side]}]},
        ]

        def exists(th: float) -> bool:
            d, b1y = _two_point(th, yc)
            return 0.0 <= d <= 2 * HALF_L and -HALF_L + cut <= b1y <= yc

        if exists(tm):
            ta = _bisect(exists, 1e-9, tm)
            (d_a, y_a), (d_m, y_m) = _two_point(ta, yc), _two_point(tm, yc)
            geo = [d_a, d_m]
            mid = 0.5 * (d_a + d_m)
            lo = min(max(0.0, mid - 0.5), 2 * HALF_L - 1.0)
            paper = [lo, lo + 1.0]
            for nm, edge, fv, ve_vertex, ve_edge, sgn in (
                    ("two_point_ccw_tilt", ["B3", "B4"], "LC", "B1", "right_wall", 1),
                    ("two_point_cw_tilt", ["B1", "B2"], "RC", "B4", "left_wall", -1)):
                if sgn > 0:
                    ev = {"geometric": geo, "paper": paper}
                    ve = [y_a + HALF_L, y_m + HALF_L]
                    th = [math.degrees(ta), "theta_max"]
                else:
                    ev = {"geometric": [2 * HALF_L - geo[1], 2 * HALF_L - geo[0]],
                          "paper": [2 * HALF_L - paper[1], 2 * HALF_L - paper[0]]}
                    ve = [yc - y_m, yc - y_a]
                    th = ["-theta_max", -math.degrees(ta)]
                states.append({"name": nm, "type": "e-v,v-e", "theta_deg": th, "slide": [0.0, -1.0],
                               "rotation": "cw" if sgn > 0 else "ccw",
                               "contacts": [{"part_edge": edge, "fixture_vertex": fv, "delta": ev},
                                            {"part_vertex": ve_vertex, "fixture_edge": ve_edge, "delta": ve}]})
    x_out = HOLE_HALF + w
    return {
        "schema_version": 1,
        "name": name,
        "part": {"vertices": {"B1": [HALF_W, -HALF_L], "B2": [HALF_W, HALF_L], "B3": [-HALF_W, HALF_L],
                              "B4": [-HALF_W, -HALF_L]},
                 "feature_points": ["B1", "B2", "B3", "B4"]},
        "fixture": {"vertices": {"TL": [-x_out, top], "LC": [-HOLE_HALF, yc], "LB": [-HOLE_HALF, -HALF_L],
                                 "RB": [HOLE_HALF, -HALF_L], "RC": [HOLE_HALF, yc], "TR": [x_out, top]},
                    "edges": {"left_chamfer": ["TL", "LC"], "left_wall": ["LC", "LB"], "bottom": ["LB", "RB"],
                              "right_wall": ["RB", "RC"], "right_chamfer": ["RC", "TR"]}},
        "v0": [0.0, -1.0, 0.0],
        "theta_max_deg": theta_max_deg,
        "options": {"two_point_delta_box": two_point_delta_box},
        "contact_states": states,
    }


def example_names() -> list[str]:
    """The example problems shipped with the package (``problems/*.yaml`` of the repository), by name.

    Returns:
        The names, sorted (``peg``, ``hexagon``, ...).
    """
    return sorted(p.name[:-5] for p in _examples_dir().iterdir() if p.name.endswith(".yaml"))


def example_text(name: str) -> str:
    """The text of a shipped example problem (what ``admsel examples NAME`` copies).

    Args:
        name (str): an example's name (:func:`example_names`), e.g. ``peg``.

    Returns:
        The spec's YAML text.

    Raises:
        UsageError: no example has that name.
    """
    names = example_names()
    if name not in names:
        raise UsageError(f"example {name!r}: expected one of {', '.join(names)}")
    return (_examples_dir() / f"{name}.yaml").read_text(encoding="utf-8")


def _examples_dir():
    """The examples inside the installed package (``admsel/problems``: in the repository a link to ``problems/``)."""
    return resources.files("admsel") / "problems"
