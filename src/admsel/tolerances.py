"""Drawing tolerances: one admittance certified for every geometry in a box of vertex translations.

A spec's ``tolerances:`` block (:class:`admsel.spec.Tolerance`) lists groups of vertices, each
translated rigidly by an offset ``o = (dx, dy)`` within its own box, independently of the others;
part groups move in the body frame, fixture groups in the world frame. The nominal drawing is the
offset 0; the mated locations of the feature points are the feature points' body coordinates (the
world frame is the body frame at the mated pose), so a fixture group leaves them where the nominal
drawing puts them and a grip group moves the frames (below).

**Why the corners suffice (the instant guarantee, fixture groups that translate whole edges).**
Take a fixture group whose offset moves every fixture edge it touches without turning it: both
ends of the edge are in the group, or the edge's other end moves only along the edge (the
condition :func:`certificate_scope` checks). Then at a fixed configuration ``(theta, delta)`` of a
state, with ``delta`` measured from the edge's (moved) first vertex:

* the contact's normal and friction directions and the part point in contact do not depend on
  ``o``, so neither do the wrenches ``wn, wt`` (eqs. (14), (15)), nor condition (8), the sliding
  test, the tilt rows or any two-point row (F2p depends on the wrenches and v0 only);
* the contact point in the world is ``c = p0 + o + e delta`` ({v-e}) or ``c = v + o`` ({e-v}), so
  the error vectors ``d' = R^T (c - B_h) + r_B - r`` (eqs. (21), (31)) and with them F1p
  (eq. (10), ``u = (d . v0) wn - (wn . v0) d``) are *affine* in ``o``.

A certificate row is a Bernstein coefficient of F1p over a state's box, a linear map of F1p, so it
is affine in ``o`` too, and an affine function is negative on the box of offsets if it is negative
at its corners. So the rows of Propositions 1 and 2 are imposed at every corner of the tolerance
box (:func:`corners`), every other row once, and the states' boxes are the union over the box
(:func:`admsel.enumerate.union.union_entries`): what the part can reach at *some* geometry of the box.

**A grip group (every part vertex: the part offset in the gripper) is a change of frame.** The part,
the fixture and the mated locations do not move; only the gripper point the law acts about does.
:func:`at` writes such a geometry in the gripper's frame at the pose where the part is mated (the
fixture translated by the grip offset too, so the feature points' mated locations stay where the
fixture puts them). In the part's frame the twists are ``v' = T(o) v`` and the wrenches ``w' = T^-T w``,
so the law is ``v' = v0 + T A T^T w'`` (``v0`` without rotation), and every row at the offset is the
row of the part's frame at ``A' = T A T^T``: polynomial in ``o`` (degree 2 or 4), imposed through its
Bernstein coefficients over the grip box (:mod:`admsel.grip`), at each fixture corner if there are
fixture groups too. The states, the error vectors and the lateral bounds are those of the part's
frame; the condition number bound acts on ``A`` itself (a force limit with a grip box is refused).
A part group of *some* vertices changes the part's shape, and a group that turns a fixture edge (a
chamfer's angle) makes the wrenches rational in the offset: those are checked by sampling
(``admsel verify``, ``admsel simulate --tolerances``) but not certified (:func:`certificate_scope` says which).
"""

from __future__ import annotations

import dataclasses
import math
from itertools import product

import numpy as np

from admsel.errors import SpecError
from admsel.spec import Spec, moved_vertices, tolerance_corners

def ranges(spec: Spec) -> list[tuple[int, int, float, float]]:
    """The non-zero ranges of the tolerance box: ``(entry index, axis (0 = dx, 1 = dy), lo, hi)``."""
    return [(i, k, *r) for i, t in enumerate(spec.tolerances) for k, r in enumerate(t.ranges) if r[0] != r[1]]


def offsets_at(spec: Spec, u: np.ndarray) -> tuple[tuple[float, float], ...]:
    """The offsets of every entry at the point ``u`` of the unit cube of :func:`ranges` (0: lo, 1: hi).

    A zero-width range sits at its single value.
    """
    out = [[t.ranges[0][0], t.ranges[1][0]] for t in spec.tolerances]
    for (i, k, lo, hi), x in zip(ranges(spec), u):
        out[i][k] = lo + float(x) * (hi - lo)
    return tuple((float(a), float(b)) for a, b in out)


def corners(spec: Spec) -> list[tuple[tuple[float, float], ...]]:
    """The offsets at every corner of the tolerance box (``2^n`` for ``n`` non-zero ranges), lo first."""
    return tolerance_corners(spec.tolerances)


def corner_specs(spec: Spec) -> list[Spec]:
    """The spec at every corner of its tolerance box (:func:`at`, in :func:`corners` order); ``[spec]`` without one.

    What a sampled or bounded quantity that is affine in the offsets (an origin height, a contact's
    position along an edge, at a fixed configuration) needs: its extremes over the box are among
    these geometries' values.

    Args:
        spec (Spec): the spec (its states are kept at every corner).

    Returns:
        One spec per corner, without ``tolerances``.
    """
    return [at(spec, c) for c in corners(spec)] if spec.tolerances else [spec]


def box_geometries(spec: Spec) -> list[tuple[tuple[float, float], ...]]:
    """The nominal drawing's offsets, then every corner's that differs from them (what the union is enumerated at).

    Args:
        spec (Spec): a spec with ``tolerances``.

    Returns:
        The offsets, nominal first.
    """
    nom = nominal(spec)
    return [nom] + [c for c in corners(spec) if c != nom]


def edge_lengths(spec: Spec) -> dict[str, float]:
    """The longest each fixture edge gets at any corner of the box (or the nominal drawing): how far its boxes reach.

    An edge whose ends move apart along it (the bottom of a hole whose walls move, a wall below a
    shorter chamfer) is longer at some geometries; the union's boxes cover those (an edge's length is
    a convex function of the offsets, so its largest value is at a corner).

    Args:
        spec (Spec): the spec.

    Returns:
        ``{edge name: length}``.
    """
    out = {}
    for g in [spec, *corner_specs(spec)]:
        for name, (a, b) in g.fixture_edges.items():
            out[name] = max(out.get(name, 0.0), float(np.linalg.norm(np.subtract(g.fixture_vertices[b],
                                                                                 g.fixture_vertices[a]))))
    return out


def nominal(spec: Spec) -> tuple[tuple[float, float], ...]:
    """The offsets of the nominal drawing: zero for every entry (even where 0 is outside an entry's range)."""
    return tuple((0.0, 0.0) for _ in spec.tolerances)


def interior(spec: Spec, n: int, seed: int) -> list[tuple[tuple[float, float], ...]]:
    """``n`` geometries drawn uniformly from the box (seeded)."""
    rng = np.random.default_rng(seed)
    m = len(ranges(spec))
    return [offsets_at(spec, rng.random(m)) for _ in range(n)]


def grid(spec: Spec, n: int) -> list[tuple[tuple[float, float], ...]]:
    """The geometries of an ``n``-point grid along every non-zero range (its corners included)."""
    m = len(ranges(spec))
    vals = np.linspace(0.0, 1.0, n)
    return [offsets_at(spec, np.array(c)) for c in product(vals, repeat=m)]


def at(spec: Spec, offsets) -> Spec:
    """The spec at one geometry of its box: every group's vertices moved by its offset, no tolerances left.

    Args:
        spec (Spec): a spec with a ``tolerances`` block.
        offsets (Sequence[tuple[float, float]]): one ``(dx, dy)`` per entry.

    Returns:
        The spec of that geometry (the states and everything else as they are).
    """
    p, f = moved_vertices(spec.part_vertices, spec.fixture_vertices, spec.tolerances, offsets)
    return dataclasses.replace(spec, part_vertices=p, fixture_vertices=f, tolerances=())


def describe(spec: Spec, offsets) -> str:
    """A geometry in words: ``right_wall dx +0.02, left_wall dx -0.02`` (``nominal`` for no offset)."""
    words = [f"{t.name} {ax} {v:+.6g}" for t, o in zip(spec.tolerances, offsets) for ax, v in zip(t.axes, o)
             if v != 0.0]
    return ", ".join(words) or "nominal"


def certificate_scope(spec: Spec) -> list[str]:
    """Why the spec's tolerance box is outside what the certificate covers (empty: it is covered).

    Covered: fixture groups whose offsets translate every fixture edge they touch without turning it, and
    a grip group (every part vertex, :mod:`admsel.grip`) with a ``v0`` that does not turn (module
    docstring). Not covered: a part group of some of its vertices (the part changes shape), a grip group
    with ``v0[2] != 0`` or under a force limit (the contact force's denominator moves with the frame,
    its homogenising ``trace(A)`` does not), and a group that moves one end of a fixture edge across its
    direction.

    Args:
        spec (Spec): the spec.

    Returns:
        (list[str]): One reason per entry outside the certificate.
    """
    why = []
    for i, t in enumerate(spec.tolerances):
        if t.body != "part" or (t.dx == (0.0, 0.0) and t.dy == (0.0, 0.0)):
            continue
        if set(t.vertices) != set(spec.part_vertices):
            why.append(f"tolerances[{i}] ({t.name}) moves some part vertices but not all (the part changes shape: "
                       "its edges turn, and the contacts' wrenches with them)")
        elif spec.v0[2] != 0.0:
            why.append(f"tolerances[{i}] ({t.name}) offsets the part in the gripper while v0 turns (v0[2] = "
                       f"{spec.v0[2]:g}): the nominal twist about the part's origin then moves with the offset")
        elif "max_force" in spec.device.limits():
            why.append(f"tolerances[{i}] ({t.name}) offsets the part in the gripper under a force limit "
                       "(device.max_force, --max-force): its cones are not carried over the grip box yet")
    for name, (a, b) in spec.fixture_edges.items():
        e = np.subtract(spec.fixture_vertices[b], spec.fixture_vertices[a])
        n = np.array([-e[1], e[0]]) / np.linalg.norm(e)
        for g, t in enumerate(spec.tolerances):
            if t.body != "fixture" or not ({a, b} & set(t.vertices)):
                continue
            # the edge turns unless its two ends move alike across it, for every parameter of the entry
            across = 0.0
            for k, (lo, hi) in enumerate(t.ranges):
                unit = tuple(1.0 if j == k else 0.0 for j in range(2))
                da, db = np.subtract(t.displacement(a, unit), t.displacement(b, unit))
                across = max(across, abs(n[0] * da + n[1] * db) * max(abs(lo), abs(hi)))
            if across > 1e-12 * spec.length_scale:
                why.append(f"tolerances[{g}] ({t.name}) moves one end of the fixture edge {name} across it (the edge "
                           "turns, and the contact's wrenches with it)")
    return why


def require_covered(spec: Spec) -> None:
    """Refuse a tolerance box the certificate does not cover (:func:`certificate_scope`), naming why.

    Args:
        spec (Spec): the spec (nothing to refuse without ``tolerances``).

    Raises:
        SpecError: on ``tolerances``, with the first reason; on ``contact_states`` if they are
            written by hand (the union over the box is enumerated).
    """
    if not spec.tolerances:
        return
    if not spec.auto_states:
        raise SpecError(spec.file, "contact_states", "are written by hand", "contact_states: auto with tolerances "
                        "(the states of every geometry of the box are enumerated)")
    why = certificate_scope(spec)
    if why:
        raise SpecError(spec.file, "tolerances", why[0] + (f" (and {len(why) - 1} more)" if len(why) > 1 else ""),
                        "fixture groups that translate whole edges and a grip group of every part vertex, for a "
                        "certificate (admsel verify and admsel simulate --tolerances sample any tolerance box)")


def over_box(spec: Spec, check) -> list:
    """A sampled check (a list of per-state results) at every corner of the box, each state named with its corner.

    Args:
        spec (Spec): the spec; without ``tolerances`` the check runs once, on it.
        check (Callable[[Spec], list]): the check of one geometry, returning
            :class:`admsel.exact.StateCheck`-like results (a ``state`` field).

    Returns:
        The results of every corner in :func:`corners` order, states renamed ``name (g<k>)``.
    """
    if not spec.tolerances:
        return check(spec)
    out = []
    for k, offsets in enumerate(corners(spec)):
        out += [dataclasses.replace(r, state=f"{r.state} (g{k})") for r in check(at(spec, offsets))]
    return out


def _entries(spec: Spec) -> list[dict]:
    """The ``tolerances`` entries as a report lists them."""
    return [{"name": t.name, "body": t.body, "vertices": list(t.vertices), "dx": list(t.dx), "dy": list(t.dy),
             **({"edge": t.edge, "offset": list(t.offset), "directions": [list(d) for d in t.directions]}
                if t.edge is not None else {})}
            for t in spec.tolerances]


def report_keys(spec: Spec, covers: str | None = None) -> dict:
    """The report's ``tolerances``: the box, its corners and what the certificate covers (empty without a box).

    Args:
        spec (Spec): the spec (its states expanded over the box).
        covers (str | None): what the certificate covers, in words (default: the instant guarantee's).

    Returns:
        ``{"tolerances": ...}``, or ``{}`` for a spec without ``tolerances``.
    """
    if not spec.tolerances:
        return {}
    cs = corners(spec)
    union = spec.box_union or {}
    grips = [t.name for t in spec.tolerances if t.body == "part" and set(t.vertices) == set(spec.part_vertices)
             and (t.dx != (0.0, 0.0) or t.dy != (0.0, 0.0))]
    n_fix = len(tolerance_corners([t for t in spec.tolerances if t.name not in grips]))
    grip = (f"; every row, in the part's frame, by its Bernstein coefficients over the grip offset of {grips[0]} (a "
            "change of frame, A -> T A T^T)") if grips else ""
    return {"tolerances": {
        "entries": _entries(spec),
        "corners": [{"index": k, "geometry": describe(spec, c), "offsets": {t.name: list(o) for t, o in
                                                                          zip(spec.tolerances, c)}}
                    for k, c in enumerate(cs)],
        "union": union,
        "covers": covers or (
            f"every geometry of the box: the Proposition 1 and 2 rows (affine in the offsets) at its {n_fix} "
            f"corners{' of the fixture groups' if grips else ''}, every other row (independent of them) once, "
            f"on the union of the states over {union.get('geometries', '?')} geometries "
            f"({union.get('checked', 0)} interior ones checked){grip}; the sampled check at every corner")}}


VERIFY_GRID_RANGES = 3
"""Up to this many non-zero ranges, verify samples a 3-point grid along each (3^n geometries, corners and centre
included); beyond it the corners and the nominal drawing."""


def verify_geometries(spec: Spec) -> list[tuple[tuple[float, float], ...]]:
    """The geometries ``admsel verify`` checks: a 3-point grid of the box (or its corners), the nominal drawing too."""
    geos = grid(spec, 3) if len(ranges(spec)) <= VERIFY_GRID_RANGES else corners(spec)
    if nominal(spec) not in geos:
        geos.append(nominal(spec))
    return geos


DRAWS = ("uniform", "corners")
"""How ``simulate --tolerances`` draws each trial's geometry: uniform over the box, or the box's corners in turn."""


def drawn(spec: Spec, trials: int, seed: int, how: str = "uniform") -> list[tuple[tuple[float, float], ...]]:
    """Every trial's geometry of a ``simulate --tolerances`` run.

    Args:
        spec (Spec): a spec with a ``tolerances`` block.
        trials (int): number of trials.
        seed (int): the run's seed; the geometries come from their own stream of it (``[seed, 2]``), so
            the start poses (and spread frictions) are those of the same run without tolerances.
        how (str): ``uniform`` (each offset uniform in its range, independently) or ``corners`` (trial
            ``k`` at corner ``k mod 2^n`` of :func:`corners`).

    Returns:
        One tuple of ``(dx, dy)`` per entry, per trial.
    """
    if how == "corners":
        cs = corners(spec)
        return [cs[k % len(cs)] for k in range(trials)]
    u = np.random.default_rng([seed, 2]).random((trials, len(ranges(spec))))
    return [offsets_at(spec, row) for row in u]


def simulate_keys(spec: Spec, how: str, seed: int, geometry) -> tuple[dict, dict]:
    """The simulate report's ``tolerances`` key, and its per-trial ``geometries`` (a ``--trials-detail`` key).

    Args:
        spec (Spec): the spec.
        how (str): one of :data:`DRAWS`.
        seed (int): the run's seed.
        geometry (Sequence[tuple[tuple[float, float], ...]]): every trial's offsets (:func:`drawn`).

    Returns:
        ``({"tolerances": {"drawn", "seed", "entries"}}, {"geometries": [{entry name: [dx, dy]}, ...]})``.
    """
    per = [{t.name: list(o) for t, o in zip(spec.tolerances, g)} for g in geometry]
    return {"tolerances": {"drawn": how, "seed": seed, "entries": _entries(spec)}}, {"geometries": per}
