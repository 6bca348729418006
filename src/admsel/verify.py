"""``admsel verify``: the exact error-reduction conditions for a given A and mu_M, on a dense grid.

Reads a solve report (its spec, ``A`` and ``mu_M``) or a spec with an A from a file, samples every
contact state under the sliding or the rigid model (:mod:`admsel.exact`), and optionally finds by
bisection the largest mu at which the A is still error-reducing everywhere on the grid.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np
import yaml

from admsel import __version__
from admsel.exact import check_all
from admsel.enumerate import expand
from admsel.spec import Spec, SpecError, load_spec

DEFAULT_GRID = (41, 41, 11)


def parse_grid(text: str, flag: str = "--grid") -> tuple[int, int, int]:
    """``"NT,ND,NMU"`` -> three integers >= 2."""
    parts = text.split(",")
    try:
        vals = tuple(int(p) for p in parts)
    except ValueError:
        vals = ()
    if len(vals) != 3 or min(vals) < 2 or max(vals) > 2001:
        raise ValueError(f"{flag} {text!r}: expected N_THETA,N_DELTA,N_MU, integers in [2, 2001]")
    return vals  # type: ignore[return-value]


def load_matrix(path: str) -> np.ndarray:
    """A 3x3 symmetric positive definite matrix from JSON/YAML: a list of rows or a mapping with ``A``."""
    try:
        doc = yaml.safe_load(Path(path).read_text())
    except (OSError, yaml.YAMLError, UnicodeDecodeError) as err:
        raise SpecError(path, "", f"cannot be read as JSON/YAML ({type(err).__name__})") from None
    if isinstance(doc, dict):
        if "A" not in doc:
            raise SpecError(path, "A", "is missing", "a 3x3 matrix")
        doc = doc["A"]
    return check_matrix(doc, path)


def check_matrix(doc, path: str) -> np.ndarray:
    """Validate a 3x3 symmetric positive definite matrix (``SpecError`` naming ``path`` and ``A``)."""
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


def report_guarantee(arg: str) -> tuple[str | None, float | None]:
    """``(guarantee, tilt_max_deg)`` of a solve report (``(None, None)`` for a spec or a report without them)."""
    if not arg.endswith(".json"):
        return None, None
    try:
        rep = json.loads(Path(arg).read_text())
    except (OSError, ValueError):
        return None, None
    if not isinstance(rep, dict):
        return None, None
    g = rep.get("guarantee")
    ins = rep.get("insertion")
    return g, (ins.get("tilt_max_deg") if isinstance(ins, dict) and g == "insertion" else None)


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


def largest_mu(spec: Spec, a: np.ndarray, grid: tuple[int, int, int], model: str,
               hi: float = 4.0, tol: float = 1e-3) -> float | None:
    """Largest mu in [0, hi] at which A is error-reducing on the whole grid (bisection, to ``tol``).

    Assumes the failing set grows with mu (checked only at the bisection points). ``None`` if A
    already fails at mu = 0; ``hi`` if it never fails up to ``hi``.
    """
    from admsel.report import largest_mu_where

    return largest_mu_where(lambda m: all(r.violations == 0 for r in check_all(spec, a, m, *grid, model=model)),
                            hi, tol)


def run_verify(spec: Spec, a: np.ndarray, mu: float, model: str, grid: tuple[int, int, int],
               find_largest: bool = False) -> dict:
    """The verification report (plain types)."""
    t0 = time.perf_counter()
    states = check_all(spec, a, mu, *grid, model=model)
    t1 = time.perf_counter()
    out = {
        "schema": "admsel.verify/1",
        "name": spec.name,
        "spec_file": spec.file,
        "spec_sha256": spec.sha256,
        "model": model,
        "mu_M": mu,
        "A": np.asarray(a).tolist(),
        "grid": {"n_theta": grid[0], "n_delta": grid[1], "n_mu": grid[2]},
        "samples": int(sum(s.samples for s in states)),
        "passed": all(s.violations == 0 for s in states),
        "not_judged": int(sum(s.no_sliding_solution for s in states)),
        "tilt_grows_at_theta_max": int(sum(s.tilt_grows or 0 for s in states)),
        "states": [s.as_dict() for s in states],
        "versions": {"admsel": __version__},
    }
    timing = {"check_s": t1 - t0}
    if find_largest:
        out["largest_mu"] = {m: largest_mu(spec, a, grid, m) for m in ("sliding", "rigid")}
        out["largest_mu_note"] = ("bisection on [0, 4] to 1e-3 on the same grid; 4 means no failure up to 4; "
                                  "the sliding model does not judge sticking or jamming samples")
        timing["largest_mu_s"] = time.perf_counter() - t1
    out["timing"] = timing
    return out


def run_verify_insertion(spec: Spec, a: np.ndarray, mu: float, grid: tuple[int, int, int],
                         tilt_max_deg: float | None = None, find_largest: bool = False) -> dict:
    """The insertion check (:func:`admsel.insertion.check_insertion`) of A at mu over the certified set.

    The certified set is rebuilt from the spec (:func:`admsel.insertion.prepare`) with the given
    Theta (a report's ``insertion.tilt_max_deg``). ``passed``: at every sample of every state,
    under the rigid model, the motion is unique (or a separation), nothing jams or sticks, and the
    measure decreases while the part descends at least as fast as certified.
    """
    from admsel.insertion import check_insertion, prepare

    t0 = time.perf_counter()
    cert = prepare(spec, tilt_max_deg)
    states = check_insertion(cert.spec, cert.measure, a, mu, *grid)
    t1 = time.perf_counter()
    out = {"schema": "admsel.verify/1", "name": spec.name, "spec_file": spec.file, "spec_sha256": spec.sha256,
           "guarantee": "insertion", "model": "rigid", "mu_M": mu, "A": np.asarray(a).tolist(),
           "grid": {"n_theta": grid[0], "n_delta": grid[1], "n_mu": grid[2]},
           "samples": int(sum(st.samples for st in states)), "passed": all(st.violations == 0 for st in states),
           "states": [st.as_dict() for st in states], **cert.as_dict(), "versions": {"admsel": __version__}}
    timing = {"check_s": t1 - t0}
    if find_largest:
        from admsel.report import largest_mu_where

        best = largest_mu_where(
            lambda m: all(st.violations == 0 for st in check_insertion(cert.spec, cert.measure, a, m, *grid)),
            4.0, 1e-3)
        out["largest_mu"] = {"insertion": best}
        out["largest_mu_note"] = "bisection on [0, 4] to 1e-3 on the same grid; 4 means no failure up to 4"
        timing["largest_mu_s"] = time.perf_counter() - t1
    out["timing"] = timing
    return out


def summary_insertion(rep: dict, out_path: str) -> str:
    """The terminal table of an insertion check."""
    g = rep["grid"]
    lines = [f"admsel verify  {rep['name']}  guarantee insertion (rigid model)  mu_M = {rep['mu_M']:.6g}  "
             f"grid {g['n_theta']}x{g['n_delta']}x{g['n_mu']}  Theta = {rep['certified_set']['tilt_max_deg']:.4g} deg"]
    lines.append(f"{'state':<30} {'samples':>8} {'violations':>10} {'dV/dt max':>11} {'dh/dt max':>11}"
                 "  failures / first violation")
    for st in rep["states"]:
        fails = ", ".join(f"{k} {v}" for k, v in st["failures"].items())
        fv = st["first_violation"]
        where = (f"  at theta={fv['theta_deg']:.4g} delta={_g(fv['delta'])} mu={_g(fv['mu'])} "
                 f"({', '.join(fv['modes'])})") if fv else ""
        wv = "n/a" if st["worst_measure_rate"] is None else f"{st['worst_measure_rate']:+.3e}"
        wh = "n/a" if st["worst_descent_rate"] is None else f"{st['worst_descent_rate']:+.3e}"
        lines.append(f"{st['state']:<30} {st['samples']:>8} {st['violations']:>10} {wv:>11} {wh:>11}  {fails}{where}")
    lines.append(f"result     {'PASSED' if rep['passed'] else 'FAILED'}: {rep['samples']} samples, "
                 f"{sum(st['violations'] for st in rep['states'])} violating (rates per unit |v0|; certified: "
                 f"dV/dt < 0, dh/dt <= -{rep['measure']['descent_min']:g})")
    if "largest_mu" in rep:
        v = rep["largest_mu"]["insertion"]
        lines.append(f"largest mu for the insertion guarantee on the grid: {'fails at 0' if v is None else f'{v:.4f}'}")
    if out_path:
        lines.append(f"report     {out_path}")
    return "\n".join(lines)


def _g(x) -> str:
    return "[" + ", ".join(f"{v:.4g}" for v in x) + "]" if isinstance(x, list) else f"{x:.4g}"


def summary(rep: dict, out_path: str) -> str:
    """A short table for the terminal."""
    lines = [f"admsel verify  {rep['name']}  model {rep['model']}  mu_M = {rep['mu_M']:.6g}  "
             f"grid {rep['grid']['n_theta']}x{rep['grid']['n_delta']}x{rep['grid']['n_mu']}"]
    lines.append(f"{'state':<22} {'samples':>8} {'violations':>10} {'not judged':>10} {'worst margin':>13}"
                 "  failures / first violation")
    for s in rep["states"]:
        fails = ", ".join(f"{k} {v}" for k, v in s["failures"].items())
        fv = s["first_violation"]
        where = ""
        if fv:
            where = (f"  at theta={fv['theta_deg']:.4g} delta={_g(fv['delta'])} mu={_g(fv['mu'])}"
                     f" ({', '.join(fv['modes'])})")
            if fv.get("features"):
                where += f" features {','.join(fv['features'])}"
        wm = "n/a" if s["worst_margin"] is None else f"{s['worst_margin']:+.3e}"
        lines.append(f"{s['state']:<22} {s['samples']:>8} {s['violations']:>10} {s['no_sliding_solution']:>10} "
                     f"{wm:>13}  {fails}{where}")
    unjudged = sum(s["no_sliding_solution"] for s in rep["states"])
    note = f", {unjudged} not judged (no {'sliding ' if rep['model'] == 'sliding' else ''}solution there)" \
        if unjudged else ""
    lines.append(f"result     {'PASSED' if rep['passed'] else 'FAILED'}: {rep['samples']} samples, "
                 f"{sum(s['violations'] for s in rep['states'])} violating{note}")
    grows = [f"{s['state']} {s['tilt_grows_at_theta_max']}" for s in rep["states"]
             if s.get("tilt_grows_at_theta_max")]
    if grows:
        lines.append(f"note       the tilt grows at |theta| = theta_M ({', '.join(grows)} samples): motions leave "
                     "the certified box there (not a condition of the paper; see README)")
    if "largest_mu" in rep:
        lm = rep["largest_mu"]
        fmt = {k: ("fails at 0" if v is None else f"{v:.4f}") for k, v in lm.items()}
        lines.append(f"largest mu error-reducing on the grid: sliding {fmt['sliding']}, rigid {fmt['rigid']}")
    if out_path:
        lines.append(f"report     {out_path}")
    return "\n".join(lines)
