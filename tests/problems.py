"""Shared test problems: the shipped peg spec and small synthetic states of every family."""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np

import admsel
import yaml

from admsel.spec import Spec, load_spec, parse_spec

ROOT = Path(__file__).resolve().parents[1]
PEG = ROOT / "problems" / "peg.yaml"
# every shipped spec, by dimension: the planar commands run the first, admsel.spatial the second (docs/spatial.md)
PLANAR_PROBLEMS = sorted(p for p in (ROOT / "problems").glob("*.yaml") if "\ndimension: 3\n" not in p.read_text())
SPATIAL_PROBLEMS = sorted(p for p in (ROOT / "problems").glob("*.yaml") if "\ndimension: 3\n" in p.read_text())
PAPER_A = np.array(admsel.PAPER_A)  # Section VI's A, from the package's one copy

_SQUARE = {"P1": [1.0, -1.0], "P2": [1.0, 1.0], "P3": [-1.0, 1.0], "P4": [-1.0, -1.0]}
_FIXTURE = {
    "vertices": {"FA": [-2.0, -0.5], "FB": [0.0, -2.5], "FV": [0.3, -1.2], "FL": [-1.2, 0.5],
                 "FR": [1.2, 0.3], "WL1": [-1.3, 2.0], "WL2": [-1.3, -2.0], "WR1": [1.3, -2.0],
                 "WR2": [1.3, 2.0]},
    "edges": {"slant": ["FA", "FB"], "wall_l": ["WL1", "WL2"], "wall_r": ["WR1", "WR2"]},
}
_STATES = {
    "e-v": {"contacts": [{"part_edge": ["P3", "P4"], "fixture_vertex": "FL", "delta": [0.2, 1.8]}],
            "theta_deg": [-8.0, 8.0], "slide": [0.0, -1.0]},
    "v-e": {"contacts": [{"part_vertex": "P4", "fixture_edge": "slant", "delta": [0.2, 2.0]}],
            "theta_deg": [-8.0, 8.0], "slide": [0.0, -1.0]},
    "e-v,v-e": {"contacts": [{"part_edge": ["P3", "P4"], "fixture_vertex": "FL", "delta": [0.3, 1.2]},
                             {"part_vertex": "P1", "fixture_edge": "wall_r", "delta": [0.5, 1.5]}],
                "theta_deg": [3.0, 9.0], "slide": [0.0, -1.0]},
    "e-v,e-v": {"contacts": [{"part_edge": ["P3", "P4"], "fixture_vertex": "FL", "delta": [0.2, 1.0]},
                             {"part_edge": ["P4", "P1"], "fixture_vertex": "FV", "delta": [0.8, 1.6]}],
                "theta_deg": [2.0, 6.0], "slide": [0.0, -1.0]},
    "v-e,v-e": {"contacts": [{"part_vertex": "P4", "fixture_edge": "wall_l", "delta": [1.0, 2.0]},
                             {"part_vertex": "P1", "fixture_edge": "slant", "delta": [1.0, 2.0]}],
                "theta_deg": [2.0, 7.0], "slide": [0.0, -1.0]},
}
FAMILIES = tuple(_STATES)


def peg(overrides: dict | None = None) -> Spec:
    """The shipped peg-in-hole spec."""
    return load_spec(PEG, overrides)


def peg_doc() -> dict:
    """The peg spec as a plain YAML document (to mutate in tests)."""
    return yaml.safe_load(PEG.read_text())


def synthetic(family: str, rotation: str = "cw", v0=None, lift: float = 4.0,
              mirror: bool = False, **options) -> Spec:
    """A one-state spec of the given family on a 2x2 square part.

    The geometry need not be physically reachable: the propositions are statements about any
    box, and these specs exist to exercise every family and every term (``omega0 != 0``).
    """
    if v0 is None:  # presses the contact of each one-point state; omega0 != 0
        v0 = (-0.3, -1.0, 0.05) if family == "e-v" else (0.3, -1.0, 0.2)
    st = copy.deepcopy(_STATES[family])
    st.update({"name": f"s_{family.replace(',', '_')}", "type": family})
    if "," in family:
        st["rotation"] = rotation
    fixture = copy.deepcopy(_FIXTURE)
    if "," not in family:  # one-point: the part well above its mated pose, v0 toward it
        fixture["vertices"] = {k: [x, y + lift] for k, (x, y) in fixture["vertices"].items()}
    doc = {"schema_version": 1, "name": "synthetic", "part": {"vertices": _SQUARE,
           "feature_points": ["P1", "P2", "P3", "P4"]}, "fixture": fixture,
           "v0": list(v0), "theta_max_deg": 10.0, "contact_states": [st], "options": options}
    if mirror:
        doc = _mirror(doc)
    return parse_spec(doc, f"<synthetic {family}>")


def _mirror(doc: dict) -> dict:
    """The mirror image x -> -x of a spec document: the same physics with every sense flipped."""
    doc = copy.deepcopy(doc)
    doc["part"]["vertices"] = {k: [-x, y] for k, (x, y) in doc["part"]["vertices"].items()}
    fv = {k: [-x, y] for k, (x, y) in doc["fixture"]["vertices"].items()}
    doc["fixture"]["vertices"] = fv
    lengths = {}
    for name, (a, b) in doc["fixture"]["edges"].items():
        doc["fixture"]["edges"][name] = [b, a]  # keep the free side on the left
        lengths[name] = float(np.hypot(fv[a][0] - fv[b][0], fv[a][1] - fv[b][1]))
    vx, vy, w = doc["v0"]
    doc["v0"] = [-vx, vy, -w]
    for st in doc["contact_states"]:
        lo, hi = st["theta_deg"]
        st["theta_deg"] = [-hi, -lo]
        st["slide"] = [-st["slide"][0], st["slide"][1]]
        if "rotation" in st:
            st["rotation"] = {"cw": "ccw", "ccw": "cw"}[st["rotation"]]
        for c in st["contacts"]:
            if "fixture_edge" in c:
                lo, hi = c["delta"]
                c["delta"] = [lengths[c["fixture_edge"]] - hi, lengths[c["fixture_edge"]] - lo]
    return doc


def random_spd(rng: np.random.Generator) -> np.ndarray:
    """A random symmetric positive definite 3x3 matrix with trace 1."""
    g = rng.standard_normal((3, 3))
    a = g @ g.T + 0.02 * np.eye(3)
    return a / np.trace(a)


REL = 1e-9
"""Relative tolerance of regression comparisons. Another CPU (or BLAS) moves the last bits of a float
(an AMD EPYC gave mu_M = 1.8432848822075156 against the committed ...065); 1e-9 is far above that
and far below any change of the mathematics."""
ABS = 1e-9
"""Absolute floor of the same comparisons, for entries near zero: every compared quantity is of unit
scale (A is normalised to trace 1, rows to unit largest coefficient)."""


def assert_reports_close(new, old, path: str = "") -> None:
    """Two reports equal key for key, floats to :data:`REL` (with :data:`ABS` near zero), the rest exactly."""
    import math

    if isinstance(old, bool) or not isinstance(old, (int, float)) or isinstance(new, bool):
        if isinstance(old, dict):
            assert isinstance(new, dict) and set(new) == set(old), f"{path}: keys {sorted(set(new) ^ set(old))}"
            for k in old:
                assert_reports_close(new[k], old[k], f"{path}/{k}")
        elif isinstance(old, list):
            assert isinstance(new, list) and len(new) == len(old), f"{path}: lengths differ"
            for i, (a, b) in enumerate(zip(new, old)):
                assert_reports_close(a, b, f"{path}[{i}]")
        else:
            assert new == old, f"{path}: {new!r} != {old!r}"
        return
    assert isinstance(new, (int, float)), f"{path}: {new!r} is not a number"
    assert math.isclose(new, old, rel_tol=REL, abs_tol=ABS), f"{path}: {new!r} != {old!r} (rel {REL})"
