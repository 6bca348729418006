"""What ``admsel verify`` reads: an admittance from a file, and a verify target (a solve report or a spec).

The check itself is each guarantee's :meth:`admsel.guarantee.Guarantee.verify`, reached through
:func:`admsel.pipeline.run_verify`.
"""

from __future__ import annotations

import json
import math
import numbers
from pathlib import Path

import numpy as np

from admsel.enumerate import expand
from admsel.errors import SpecError
from admsel.files import report_document
from admsel.spec import MAX_ABS, Spec, load_document, load_spec

DEFAULT_GRID = (41, 41, 11)


def load_matrix(path: str) -> np.ndarray:
    """A 3x3 symmetric positive definite matrix from JSON/YAML: a list of rows or a mapping with ``A``."""
    if str(path).endswith(".json"):  # JSON's numbers (YAML 1.1 reads 1e308 as a string)
        try:
            doc = json.loads(Path(path).read_text(encoding="utf-8"))
        except (OSError, ValueError) as err:  # UnicodeDecodeError is a ValueError
            raise SpecError(path, "", f"cannot be read as JSON ({type(err).__name__})") from None
    else:  # the spec's loader: a size limit, no aliases (no alias bombs), no Python tags
        doc = load_document(path)[0]
    if isinstance(doc, dict):
        if "A" not in doc:
            raise SpecError(path, "A", "is missing", "a 3x3 matrix")
        doc = doc["A"]
    return check_matrix(doc, path)


def check_matrix(doc, path: str) -> np.ndarray:
    """Validate a 3x3 symmetric positive definite matrix (``SpecError`` naming ``path`` and ``A``)."""
    if not _numbers(doc):  # np.array(..., float) would take "1" and True for numbers
        raise SpecError(path, "A", "is not numeric", "a 3x3 matrix of numbers (not strings or booleans)")
    try:
        a = np.array(doc, dtype=float)
    except (TypeError, ValueError):
        raise SpecError(path, "A", "is not numeric", "a 3x3 matrix of numbers") from None
    if a.shape != (3, 3) or not np.all(np.isfinite(a)):
        raise SpecError(path, "A", f"has shape {a.shape}", "a finite 3x3 matrix")
    if not np.allclose(a, a.T, atol=1e-9 * max(1.0, np.abs(a).max())):
        raise SpecError(path, "A", "is not symmetric", "a symmetric matrix")
    if np.linalg.eigvalsh(a).min() <= 0:
        raise SpecError(path, "A", "is not positive definite", "a positive definite matrix")
    return a


def _numbers(doc) -> bool:
    """Every entry of a nested list (or array) a real number: no strings, booleans or other objects."""
    if isinstance(doc, np.ndarray):
        return doc.dtype != bool and (np.issubdtype(doc.dtype, np.integer) or np.issubdtype(doc.dtype, np.floating))
    if isinstance(doc, (list, tuple)):
        return all(_numbers(x) for x in doc)
    return isinstance(doc, numbers.Real) and not isinstance(doc, (bool, np.bool_))


def report_guarantee(arg: str) -> tuple[str | None, float | None]:
    """``(guarantee, tilt_max_deg)`` of a solve report (``(None, None)`` for a spec or a report without them)."""
    rep = report_document(arg)
    if rep is None:
        return None, None
    g = rep.get("guarantee")
    if g not in (None, "instant", "insertion"):
        raise SpecError(arg, "guarantee", f"is {g!r}", "instant or insertion")
    ins = rep.get("insertion")
    if g == "insertion" and not isinstance(ins, dict):
        raise SpecError(arg, "insertion", f"is {ins!r}",
                        "the mapping of an insertion report (tilt_max_deg, funnel, ...)")
    tilt = ins.get("tilt_max_deg") if g == "insertion" else None
    if tilt is not None and (isinstance(tilt, bool) or not isinstance(tilt, (int, float)) or not 0 < tilt < 90):
        raise SpecError(arg, "insertion.tilt_max_deg", f"is {tilt!r}", "degrees in (0, 90), as --tilt-max")
    return g, tilt


def report_funnel(arg: str) -> tuple[str | None, tuple[tuple[float, float], ...] | None]:
    """``(funnel, tube knots (depth, theta_deg))`` of an insertion report; ``(None, None)`` otherwise.

    A report written before the tube existed has no ``insertion.funnel``: its funnel is ``measure``.
    """
    rep = report_document(arg)
    if rep is None or rep.get("guarantee") != "insertion" or not isinstance(rep.get("insertion"), dict):
        return None, None
    funnel = rep["insertion"].get("funnel", "measure")
    if funnel not in ("tube", "measure"):
        raise SpecError(arg, "insertion.funnel", f"is {funnel!r}", "tube or measure, as --funnel")
    cert = rep.get("certified_set")
    tube = cert.get("tube") if isinstance(cert, dict) else None
    raw = tube.get("knots") if isinstance(tube, dict) else None
    if funnel != "tube" or raw is None:  # (a report without knots: the default tube)
        return funnel, None
    try:
        knots = tuple((k["depth"], k["theta_deg"]) for k in raw)
        assert knots and all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
                             for k in knots for v in k)
        assert all(abs(d) <= MAX_ABS and 0 <= t < 90 for d, t in knots)
    except (KeyError, TypeError, AssertionError):
        raise SpecError(arg, "certified_set.tube.knots", "is malformed",
                        "a list of {depth, theta_deg} with finite depths and tilts in [0, 90) degrees") from None
    return funnel, tuple((float(d), float(t)) for d, t in knots)


def load_target(arg: str, spec_path: str | None, a_path: str | None,
                mu: float | None) -> tuple[Spec, np.ndarray, float]:
    """Resolve ``(spec, A, mu_M)`` from the command line."""
    if arg.endswith(".json"):
        try:
            rep = json.loads(Path(arg).read_text())
        except (OSError, ValueError) as err:
            raise SpecError(arg, "", f"cannot be read as a report ({type(err).__name__})") from None
        if not isinstance(rep, dict) or not isinstance(rep.get("spec_file"), str):
            raise SpecError(arg, "spec_file", "is missing or not a path", "an admsel solve report")
        spec = expand(load_spec(spec_path or _find_spec(rep["spec_file"], arg)))
        if not spec_path and rep.get("spec_sha256") not in (None, spec.sha256):
            raise SpecError(arg, "spec_sha256", f"does not match {spec.file} (the spec changed since the solve)",
                            "the spec the report was solved from, or --spec SPEC")
        if a_path:
            a = load_matrix(a_path)
        elif rep.get("A") is None:
            raise SpecError(arg, "A", "is empty (the solve found no admittance)", "a report with an A, or --A FILE")
        else:
            a = check_matrix(rep["A"], arg)
        mu_v = mu if mu is not None else rep.get("mu_M")
        if isinstance(mu_v, bool) or not isinstance(mu_v, (int, float)) or not 0 <= mu_v < 1e6:
            raise SpecError(arg, "mu_M", f"is {mu_v!r}", "a number in [0, 1e6), or --mu")
        return spec, a, float(mu_v)
    spec = expand(load_spec(spec_path or arg))
    if a_path is None or mu is None:
        raise SpecError(arg, "", "is a spec: --A FILE and --mu MU are needed", "a report, or a spec with --A and --mu")
    return spec, load_matrix(a_path), float(mu)


def _find_spec(path: str, report: str) -> str:
    """The report's spec path as written, else relative to the report's folder or its parent."""
    for base in (Path("."), Path(report).parent, Path(report).parent.parent):
        cand = base / path
        if cand.exists():
            return str(cand)
    return path
