"""States: every reachable state, its rounded box and flags, checked on an independent grid; names and YAML out.

:class:`Enumeration` is what ``admsel enumerate`` finds, with the spec document to write.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import yaml

from admsel.enumerate.boxes import Box, degenerate, one_point_boxes, rounded, two_point_boxes
from admsel.enumerate.problem import EnumerationProblem, Feature, features, pressing
from admsel.enumerate.reach import (Context, context, one_point_reachable, slide_direction, speed_tol,
                                    two_point_state)
from admsel.files import write_atomic
from admsel.geometry import rot

N_VERIFY = 10_000  # verification samples per candidate (an offset grid, see verify_boxes)

# --------------------------------------------------------------------------------------------
# States


@dataclass(frozen=True)
class State:
    """An enumerated state: its contacts, rounded box, the raw box it rounds, and its flags."""

    features: tuple[Feature, ...]
    box: Box
    raw: Box
    flags: tuple[str, ...]
    slide: tuple[float, float]
    contact_slides: tuple[tuple[float, float] | None, ...]

    def type(self) -> str:
        """The state's type in the spec schema: ``v-e``, ``e-v``, ``e-v,v-e``, ..."""
        return ",".join(f.kind for f in self.features)


def state_samples(ctx: Context, fs: tuple[Feature, ...], box: Box, n: int = 21):
    """Reachable sample poses of a raw box: an n x n grid (one-point) or n * n thetas (two-point).

    Returns:
        (tuple[np.ndarray, list[np.ndarray]]): ``(theta, [deltas per contact])``, the reachable samples only.
    """
    if len(fs) == 1:
        th, d = np.meshgrid(np.linspace(*box.theta, n), np.linspace(*box.deltas[0], n))
        th, d = th.ravel(), d.ravel()
        ok = one_point_reachable(ctx, fs[0], th, d)
        return th[ok], [d[ok]]
    th = np.linspace(*box.theta, n * n)
    ok, d1, d2 = two_point_state(ctx, fs[0], fs[1], th)
    return th[ok], [d1[ok], d2[ok]]


def describe(ctx: Context, fs: tuple[Feature, ...], raw: Box) -> tuple[list[str], tuple, tuple]:
    """Flags, state slide and per-contact slides of a state from its reachable samples.

    Returns:
        ``(flags, slide, contact_slides)``: the flags as text; the state's slide (the direction of
        motion); per contact, its own slide where v0 moves it against (or across) that direction, else None.
    """
    th, ds = state_samples(ctx, fs, raw)
    tol = speed_tol(ctx.pb)
    flags = []
    m = ctx.pb.motion()
    slide = (round(float(m[0]), 12) + 0.0, round(float(m[1]), 12) + 0.0)
    cslides: list = []
    for f, d in zip(fs, ds):
        pr = pressing(ctx.pb, f, th, d)
        if th.size and np.all(np.abs(pr) <= tol):
            flags.append(f"{f.label()}: v0 is parallel to the contact, so it carries no force (wn . v0 = 0)")
        elif th.size and np.any(np.abs(pr) <= tol):
            flags.append(f"{f.label()}: pressed except where wn . v0 = 0 (an edge of the box)")
        st = slide_direction(ctx, f, th, d)
        tan_s = (np.array(f.contact.e) if f.kind == "v-e"
                 else rot(0.5 * (raw.theta[0] + raw.theta[1]), np.array(f.contact.re))) @ m
        if th.size and np.all(np.abs(st) <= tol):
            flags.append(f"{f.label()}: v0 has no sliding component along the contact")
            cslides.append(None)
        elif th.size and (np.any(st > tol) and np.any(st < -tol)):
            flags.append(f"{f.label()}: the sliding direction under v0 changes within the box")
            cslides.append(None)
        elif th.size and (abs(tan_s) <= 1e-6 or np.sign(np.median(st)) != np.sign(tan_s)):
            # v0's direction of motion is (nearly) across the contact, or slides it the other way:
            # the contact gets its own slide, along its tangent in the sense v0 moves it
            tan = np.array(f.contact.e) if f.kind == "v-e" else rot(0.5 * (raw.theta[0] + raw.theta[1]),
                                                                      np.array(f.contact.re))
            cslides.append(tuple(round(float(x), 9) + 0.0 for x in np.sign(np.median(st)) * tan))
        else:
            cslides.append(None)
    return flags, slide, tuple(cslides)


NEEDS_EDITING = ("has no sliding component", "changes within the box")


def needs_editing(s: State) -> list[str]:
    """The flags of a state that the schema cannot express: no fixed friction sign under v0."""
    return [f for f in s.flags if any(k in f for k in NEEDS_EDITING)]


def one_point_candidates(ctx: Context) -> list[tuple[Feature, list[Box]]]:
    """Every feature with a reachable one-point set, and its raw boxes."""
    out = []
    for f in features(ctx.pb):
        boxes = [b for b in one_point_boxes(ctx, f) if not degenerate(b, (f,))]
        if boxes:
            out.append((f, boxes))
    return out


def canonical_pair(f1: Feature, f2: Feature) -> tuple[Feature, Feature]:
    """The two contacts in schema order: e-v before v-e (``e-v,v-e``)."""
    return (f1, f2) if (f1.kind, f2.kind) != ("v-e", "e-v") else (f2, f1)


def enumerate_states(pb: EnumerationProblem) -> tuple[list[State], dict]:
    """Every reachable one- and two-point state, with rounded boxes, flags and a verification summary.

    Returns:
        ``(states, info)``: the states in enumeration order, and ``info`` with ``candidates``,
        ``one_point_features``, ``verify_samples``, ``outside`` and ``needs_editing`` (state indices).

    Raises:
        ValueError: the fixture edges are not one simple chain, or it cannot be closed into a solid.
    """
    ctx = context(pb)
    singles = one_point_candidates(ctx)
    cands: list[tuple[tuple[Feature, ...], list[Box]]] = [((f,), b) for f, b in singles]
    feats = [f for f, _ in singles]
    for i in range(len(feats)):
        for j in range(i + 1, len(feats)):
            fs = canonical_pair(feats[i], feats[j])
            if set(fs[0].part) & set(fs[1].part) and fs[0].kind == fs[1].kind == "v-e":
                continue  # one vertex on two edges: a corner, not a two-point state
            boxes = [b for b in two_point_boxes(ctx, *fs) if not degenerate(b, fs)]
            if boxes:
                cands.append((fs, boxes))
    states = []
    for fs, boxes in cands:
        for raw in boxes:
            flags, slide, cslides = describe(ctx, fs, raw)
            if len(boxes) > 1 and len(fs) == 1:
                flags.append(f"one of {len(boxes)} boxes of this contact (theta slabs or components)")
            states.append(State(fs, rounded(pb, fs, raw), raw, tuple(flags), slide, cslides))
    outside, n = verify_boxes(ctx, states, cands)
    return states, {"candidates": len(features(pb)), "one_point_features": len(singles),
                    "verify_samples": n, "outside": outside,
                    "needs_editing": [k for k, s in enumerate(states) if needs_editing(s)]}


def verify_boxes(ctx: Context, states: list[State], cands) -> tuple[int, int]:
    """Reachable samples (an offset grid, independent of the enumeration's) outside every rounded box.

    Returns:
        ``(outside, samples)`` over all candidates that produced states.
    """
    tm = ctx.pb.theta_max
    dt = 1e-12 * ctx.pb.length_scale  # slack of a delta bound
    outside = total = 0
    k = int(math.sqrt(N_VERIFY))
    for fs, _ in cands:
        mine = [s.box for s in states if s.features == fs]
        if len(fs) == 1:
            f = fs[0]
            th = (np.arange(k) + 0.5) / k * 2 * tm - tm
            ds = (np.arange(k) + 0.37) / k * f.length
            th, ds = (a.ravel() for a in np.meshgrid(th, ds))
            ok = one_point_reachable(ctx, f, th, ds)
            inside = np.zeros_like(ok)
            for b in mine:
                inside |= (th >= b.theta[0] - 1e-12) & (th <= b.theta[1] + 1e-12) & \
                    (ds >= b.deltas[0][0] - dt) & (ds <= b.deltas[0][1] + dt)
        else:
            th = (np.arange(k * k) + 0.5) / (k * k) * 2 * tm - tm
            ok, d1, d2 = two_point_state(ctx, fs[0], fs[1], th)
            inside = np.zeros_like(ok)
            for b in mine:
                inside |= (th >= b.theta[0] - 1e-12) & (th <= b.theta[1] + 1e-12) & \
                    (d1 >= b.deltas[0][0] - dt) & (d1 <= b.deltas[0][1] + dt) & \
                    (d2 >= b.deltas[1][0] - dt) & (d2 <= b.deltas[1][1] + dt)
        total += int(ok.sum())
        outside += int((ok & ~inside).sum())
    return outside, total


# --------------------------------------------------------------------------------------------
# Output in the spec schema


def _theta_entry(deg: float, tmd: float):
    """A theta bound as the spec writes it: 'theta_max' / '-theta_max' at +-theta_M, else degrees."""
    if abs(deg - tmd) < 1e-9:
        return "theta_max"
    if abs(deg + tmd) < 1e-9:
        return "-theta_max"
    return round(deg, 10) + 0.0


def state_name(fs: tuple[Feature, ...], taken: set[str]) -> str:
    """``B4_on_left_chamfer``, ``B3B4_on_LC+B1_on_right_wall``; a suffix ``_2``, ... if taken."""
    base = "+".join(f.label() for f in fs)
    name, k = base, 2
    while name in taken:
        name, k = f"{base}_{k}", k + 1
    taken.add(name)
    return name


def state_entries(pb: EnumerationProblem, states: list[State]) -> list[dict]:
    """The states as ``contact_states`` entries (docs/spec.md), in enumeration order."""
    tmd = math.degrees(pb.theta_max)
    taken: set[str] = set()
    out = []
    for s in states:
        contacts = []
        for f, (a, b), cs in zip(s.features, s.box.deltas, s.contact_slides):
            c = ({"part_vertex": f.part[0], "fixture_edge": f.fixture} if f.kind == "v-e"
                 else {"part_edge": list(f.part), "fixture_vertex": f.fixture})
            c["delta"] = [a + 0.0, b + 0.0]
            if cs is not None:
                c["slide"] = list(cs)
            contacts.append(c)
        lo, hi = (math.degrees(t) for t in s.box.theta)
        e = {"name": state_name(s.features, taken), "type": s.type(), "contacts": contacts,
             "theta_deg": [_theta_entry(lo, tmd), _theta_entry(hi, tmd)], "slide": list(s.slide)}
        if len(s.features) == 2:
            e["rotation"] = "cw" if s.box.theta[0] >= 0 else "ccw"  # error-reducing: |theta| decreases
        e["note"] = "; ".join((raw_box_text(s, pb.length_scale),) + s.flags)
        out.append(e)
    return out


def raw_box_text(s: State, length_scale: float = 1.0) -> str:
    """The unrounded box a state's rounded box comes from, for its note (deltas to 1e-5 of ``length_scale``)."""
    def fmt(x: float, digits: int = 5) -> str:
        return f"{round(x, digits) + 0.0:.{digits}f}"  # no "-0.00000"

    digits = 5 + max(0, round(-math.log10(length_scale)))
    th = ", ".join(fmt(math.degrees(t)) for t in s.raw.theta)
    ds = "; ".join(f"[{fmt(a, digits)}, {fmt(b, digits)}]" for a, b in s.raw.deltas)
    return f"enumerated box: theta [{th}] deg, delta {ds}"


def states_document(doc: dict, entries: list[dict]) -> dict:
    """The spec document ``doc`` with its ``contact_states`` replaced by the enumerated entries."""
    out = {k: v for k, v in doc.items() if k != "contact_states"}
    out["contact_states"] = entries
    return out


def dump_document(doc: dict, header: str) -> str:
    """YAML text of a spec document: a comment header, then the document in the spec's key order."""
    comment = "".join(f"# {line}\n" if line else "#\n" for line in header.splitlines())
    return comment + yaml.safe_dump(doc, sort_keys=False, default_flow_style=None, width=110, allow_unicode=True)


@dataclass(frozen=True)
class Enumeration:
    """What ``admsel enumerate`` finds: the states, the verification summary and the spec document to write."""

    spec_name: str
    spec_file: str
    states: tuple
    entries: tuple
    info: dict
    text: str
    time_s: float

    @property
    def outside(self) -> int:
        """Reachable verification samples outside every box (0: the boxes hold every sample)."""
        return int(self.info["outside"])

    @property
    def to_edit(self) -> list[str]:
        """States without a fixed friction sign under v0 (give each a slide by hand)."""
        return [self.entries[k]["name"] for k in self.info["needs_editing"]]

    def write(self, path) -> None:
        """Write the spec document with the enumerated states (YAML, atomically)."""
        write_atomic(path, self.text)
