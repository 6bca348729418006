"""Contact-state enumeration: from the part polygon and the fixture to every reachable state and its box.

The package: :mod:`~admsel.enumerate.problem` (the :class:`EnumerationProblem`, its candidate
contacts and their pose maths), :mod:`~admsel.enumerate.reach` (the fixture solid and the
reachability tests), :mod:`~admsel.enumerate.boxes` (sampling, bisection, components, slabs,
rounding), :mod:`~admsel.enumerate.states` (the states, their names, the spec document and
:class:`Enumeration`); here, the explicit stage of ``contact_states: auto`` (:func:`expand`,
:func:`auto_entries`) and ``admsel enumerate``'s run (:func:`enumeration_of`).

A *candidate* is a set of one or two contacts between a part feature and a fixture feature
(``{v-e}``: a part vertex on a fixture edge; ``{e-v}``: a part edge on a fixture vertex). Its
configurations are parametrised as in :mod:`admsel.geometry`: one-point states by
``(theta, delta)``, two-point states by ``theta`` alone (both contacts' deltas follow from it).

A configuration is *reachable* (docs/spec.md, ``enumeration``) when

1. ``|theta| <= theta_M``;
2. every contact point lies on its feature (``0 <= delta <= length``);
3. every contact point of the part is within the lateral bound: its displacement from its mated
   location (= its body coordinates, the world frame being the mated body frame) along the
   lateral axis lies in ``enumeration.lateral``. The lateral axis is the direction of motion
   (v0's translation) turned +90 degrees;
4. the state is at least ``cut_off`` short of seating: the displacement of its *depth points*
   against the direction of motion is ``>= cut_off``. The depth points are the part vertices of
   its ``{v-e}`` contacts, or, for a state of ``{e-v}`` contacts only, the part's contact points
   (this is reading R4 of ``problems/peg.yaml``, "the contact vertex");
5. every contact is pressed or neutral under the nominal motion: ``n . v0(c) <= 0`` in the body
   frame (n the contact normal on the part, v0(c) the velocity of the contact point). A contact
   that v0 pulls apart is not maintained (the paper's R6: a wall presses only when the part
   tilts toward it); one with ``n . v0(c) = 0`` everywhere is kept and flagged as carrying no
   force;
6. the part does not penetrate the fixture solid except at its contacts: the part polygon,
   shrunk by ``PENETRATION_TOL`` (relative to the part's size), does not intersect the solid
   (shapely). This excludes a pose where another vertex or edge "hits first".

The fixture solid is the region on the right of its edge chain (docs/spec.md): a closed chain is
the boundary of the solid (or of a cavity), an open chain is closed far away by extending its
ends along the lateral axis and joining them behind the chain.

Sampling (what the boxes rest on): one-point states on ``N_THETA`` rows of theta, each row
sampled at ``N_DELTA`` deltas, every change of reachability along a row located by bisection to
``BISECT_STEPS`` halvings; theta ends of a component not at +-theta_M are located by bisection
too. Two-point states on ``N_THETA_2`` thetas with every change bisected; their delta ranges are
the extremes over ``N_ALONG`` thetas of each interval. Each component's box (or, where one box
would be less than ``FILL_MIN`` full, up to ``MAX_SLABS`` theta slabs) is rounded outward to
``enumeration.round`` (degrees for theta, times the spec's ``length_scale`` for delta) and then
checked against a second, offset sample of ``N_VERIFY`` points per candidate: a reachable sample
outside every box is reported (``outside``). A component is
split where a contact's sliding direction under v0 changes sign (the spec fixes one friction
sign per state); a state without any sliding under v0 is reported (``needs_editing``).
"""

from __future__ import annotations

import dataclasses
import math
import time

from admsel.enumerate.boxes import Box, bisect_changes, round_out
from admsel.enumerate.problem import (EnumerationProblem, Feature, enumeration_problem, features, pressing,
                                      problem_of, two_point_pose)
from admsel.enumerate.reach import (Context, context, edge_chain, fixture_solid, one_point_reachable, chain_reversed,
                                    two_point_state)
from admsel.enumerate.states import (Enumeration, State, dump_document, enumerate_states, needs_editing,
                                     state_entries, states_document)
from admsel.errors import SpecError
from admsel.spec import Spec, with_states
from admsel.tolerances import at, box_geometries, describe, edge_lengths, interior
from admsel.version import __version__

__all__ = ["Box", "Context", "Enumeration", "EnumerationProblem", "Feature", "State", "auto_entries",
           "bisect_changes", "context", "edge_chain", "enumerate_states", "enumeration_of", "enumeration_problem",
           "expand", "features", "fixture_solid", "union_entries", "one_point_reachable", "pressing", "problem_of",
           "round_out",
           "two_point_pose", "two_point_state"]


# --------------------------------------------------------------------------------------------
# The explicit stage of ``contact_states: auto``


def _refuse_reversed(spec, pb) -> None:
    """SpecError if the fixture's edges run the wrong way (:func:`admsel.enumerate.reach.chain_reversed`)."""
    try:
        bad = chain_reversed(pb)
    except ValueError:  # a chain that cannot be closed: enumerate_states says so
        return
    if bad:
        raise SpecError(spec.file, "fixture.edges", "may run the wrong way: walked as written, the free space is "
                        "on their right and the part at its mated pose lies inside the fixture",
                        "each edge from its first vertex to its second with the free space on its left (swap the "
                        "vertices of every edge)")


def auto_entries(spec, theta_max_deg: float | None = None) -> list[dict]:
    """The enumerator's states of a spec as ``contact_states`` entries (what ``contact_states: auto`` means).

    Raises:
        SpecError: no ``enumeration`` block; a fixture that is not one chain of edges; a state
            without a fixed friction sign; no state at all.
    """
    if spec.enumeration is None:
        raise SpecError(spec.file, "enumeration", "is missing", "lateral and cut_off, which contact_states: auto "
                        "needs")
    pb = problem_of(spec, theta_max_deg)
    _refuse_reversed(spec, pb)
    try:
        states, info = enumerate_states(pb)
    except ValueError as err:
        raise SpecError(spec.file, "fixture.edges", str(err),
                        "one chain of edges, walked with the free space on the left") from None
    entries = state_entries(pb, states)
    for k in info["needs_editing"]:
        raise SpecError(spec.file, "contact_states (auto)", f"state {entries[k]['name']}, contact "
                        f"{needs_editing(states[k])[0]}", "a state with a fixed friction sign; write the states with "
                        "admsel enumerate and give this one its slide by hand")
    if not entries:
        raise SpecError(spec.file, "contact_states (auto)", "the enumerator found no reachable state",
                        "a fixture the part can touch within enumeration.lateral and short of enumeration.cut_off")
    return entries


def expand(spec):
    """The explicit stage of ``contact_states: auto``: the spec with its enumerated states.

    A spec with hand-written states (or already expanded) is returned unchanged. Parsing a spec
    (:func:`admsel.spec.parse_spec`) never runs the enumerator; this does. A spec with
    ``tolerances`` gets the states of every geometry of its box (:func:`union_entries`).
    """
    if not spec.auto_states or spec.states:
        return spec
    if spec.tolerances:
        entries, info = union_entries(spec)
        out = with_states(spec, entries, "contact_states (auto, over the tolerance box)",
                          edge_lengths=edge_lengths(spec))
        return dataclasses.replace(out, box_union=info)
    return with_states(spec, auto_entries(spec), "contact_states (auto)")


# --------------------------------------------------------------------------------------------
# The states of a tolerance box (:mod:`admsel.tolerances`): the union over its geometries

INTERIOR_SAMPLES = 4
"""Seeded interior geometries whose enumerated boxes the union must contain (a check of the union)."""
INTERIOR_SEED = 2026
"""Seed of those geometries (fixed: the union and its check are deterministic)."""


def _key(entry: dict) -> tuple:
    """What makes two enumerated entries the same state: type, contacts, friction signs, rotation."""
    cs = tuple((c.get("part_vertex") or tuple(c.get("part_edge")), c.get("fixture_edge") or c.get("fixture_vertex"),
                tuple(c.get("slide", ()))) for c in entry["contacts"])
    return entry["type"], cs, tuple(entry["slide"]), entry.get("rotation")


def _theta(entry: dict, tmd: float) -> tuple[float, float]:
    def val(x):
        return tmd if x == "theta_max" else -tmd if x == "-theta_max" else float(x)

    return val(entry["theta_deg"][0]), val(entry["theta_deg"][1])


def _contains(outer: dict, inner: dict, tmd: float, tol: float, tol_theta: float = 1e-9) -> bool:
    (a, b), (c, d) = _theta(outer, tmd), _theta(inner, tmd)
    if c < a - tol_theta or d > b + tol_theta:
        return False
    return all(ci["delta"][0] >= co["delta"][0] - tol and ci["delta"][1] <= co["delta"][1] + tol
               for co, ci in zip(outer["contacts"], inner["contacts"]))


def _entries_at(spec: Spec, offsets, theta_max_deg: float | None = None) -> list[dict]:
    """:func:`admsel.enumerate.auto_entries` at one geometry; its refusal names the geometry."""
    try:
        return auto_entries(at(spec, offsets), theta_max_deg)
    except SpecError as err:
        raise SpecError(err.file, err.path, f"at the geometry {describe(spec, offsets)} of the tolerance box: "
                        f"{err.what}", err.expected) from None


def _join(m: dict, e: dict, tmd: float) -> None:
    """Join the box of entry ``e`` into the union's entry ``m`` of the same state, in place."""
    lo, hi = _theta(e, tmd)
    m["theta_deg"] = [min(m["theta_deg"][0], lo), max(m["theta_deg"][1], hi)]
    for cm, ce in zip(m["contacts"], e["contacts"]):
        cm["delta"] = [min(cm["delta"][0], ce["delta"][0]), max(cm["delta"][1], ce["delta"][1])]


def union_entries(spec: Spec, theta_max_deg: float | None = None) -> tuple[list[dict], dict]:
    """The contact states of every geometry of the box, one per state with the union of its boxes.

    The spec's enumeration (:func:`admsel.enumerate.auto_entries`) at the nominal drawing and at
    every corner of the box; entries that are the same state (:func:`_key`: theta slabs of one
    contact included) are joined into their bounding box. Then :data:`INTERIOR_SAMPLES` seeded
    interior geometries are enumerated as a check: each of their boxes must lie in the union. A box
    that leaves it by at most one rounding step (``enumeration.round``: each geometry rounds its
    bounds outward on its own, so an interior box may start one step below every corner's) is
    joined into it and counted as ``widened``; one that leaves it by more is refused.

    Args:
        spec (Spec): a spec with ``tolerances`` and an ``enumeration`` block.
        theta_max_deg (float | None): enumerate up to this tilt (default the spec's theta_max; the
            insertion guarantee's Theta).

    Returns:
        ``(entries, info)``: the ``contact_states`` entries, and ``geometries`` (enumerated into the
        union), ``checked`` (interior geometries), ``outside`` (their boxes not in the union) and
        ``widened`` (their boxes joined into it, a rounding step off).

    Raises:
        SpecError: as :func:`admsel.enumerate.auto_entries`, at any of those geometries.
    """
    tmd = math.degrees(spec.theta_max) if theta_max_deg is None else float(theta_max_deg)
    merged: dict[tuple, dict] = {}
    geos = box_geometries(spec)
    for g in geos:
        for e in _entries_at(spec, g, theta_max_deg):
            k = _key(e)
            if k not in merged:
                merged[k] = {**e, "theta_deg": list(_theta(e, tmd)),
                             "contacts": [dict(c, delta=list(c["delta"])) for c in e["contacts"]]}
                continue
            _join(merged[k], e, tmd)
    tol = 1e-9 * spec.length_scale
    rnd = spec.enumeration.round
    outside = widened = 0
    checked = interior(spec, INTERIOR_SAMPLES, INTERIOR_SEED)
    for g in checked:
        for e in _entries_at(spec, g, theta_max_deg):
            m = merged.get(_key(e))
            if m is not None and _contains(m, e, tmd, tol):
                continue
            if m is not None and _contains(m, e, tmd, rnd * spec.length_scale + tol, rnd + 1e-9):
                _join(m, e, tmd)  # a rounding step off (each geometry rounds its bounds outward on its own)
                widened += 1
                continue
            outside += 1
    if outside:
        raise SpecError(spec.file, "tolerances", f"the union of the states over the box's corners misses {outside} "
                        f"box(es) enumerated at {len(checked)} interior geometries (the reachable set is not spanned "
                        "by the corners)", "a tolerance box whose corners span the states of its interior (a "
                        "smaller box)")
    entries = []
    taken: set[str] = set()
    for m in merged.values():
        name, k = m["name"], 2
        while name in taken:  # the same name for two states first met at different geometries
            name, k = f"{m['name']}_{k}", k + 1
        taken.add(name)
        m["name"] = name
        lo, hi = m["theta_deg"]
        th = ["-theta_max" if abs(lo + tmd) < 1e-9 else lo, "theta_max" if abs(hi - tmd) < 1e-9 else hi]
        entries.append({**m, "theta_deg": th,
                        "note": f"the union over {len(geos)} geometries of the tolerance box ({m.get('note', '')})"})
    return entries, {"geometries": len(geos), "checked": len(checked), "outside": outside, "widened": widened}




def enumeration_of(spec, document: dict | None) -> Enumeration:
    """Enumerate a spec's states and build the spec document with them (``admsel enumerate``).

    Raises:
        SpecError: a generator spec, no ``enumeration`` block, a fixture that is not one chain.
    """
    if isinstance(document, dict) and "generator" in document:
        raise SpecError(spec.file, "generator", "is given", "a spec with fixture and part, not a generator")
    if spec.enumeration is None:
        raise SpecError(spec.file, "enumeration", "is missing",
                        "lateral and cut_off (docs/spec.md), which the enumerator needs")
    pb = problem_of(spec)
    t0 = time.perf_counter()
    _refuse_reversed(spec, pb)
    try:
        states, info = enumerate_states(pb)
    except ValueError as err:
        raise SpecError(spec.file, "fixture.edges", str(err), "one chain of edges") from None
    elapsed = time.perf_counter() - t0
    entries = state_entries(pb, states)
    rnd = spec.enumeration.round
    rounding = (f"{rnd}" if spec.length_scale == 1.0 else
                f"{rnd} degrees (theta) and {rnd} x length_scale = {rnd * spec.length_scale:g} (delta)")
    header = (f"Contact states of {spec.file} (sha256 {spec.sha256[:16]}), written by admsel enumerate "
              f"{__version__}.\n{len(states)} states from {info['candidates']} candidate contacts; boxes "
              f"rounded outward to {rounding}.\nVerification: {info['verify_samples']} reachable "
              f"samples on an independent grid, {info['outside']} outside every box.\n"
              "Each note gives the unrounded box and the state's flags; docs/spec.md describes the enumeration.")
    edit = [entries[k]["name"] for k in info["needs_editing"]]
    if edit:
        header += ("\nTO EDIT: no fixed friction sign under v0 (give each a slide by hand): " + ", ".join(edit))
    text = dump_document(states_document(document or {}, entries), header)
    return Enumeration(spec.name, spec.file, tuple(states), tuple(entries), info, text, elapsed)
