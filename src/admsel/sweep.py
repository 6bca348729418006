"""``admsel sweep``: the max-mu_M problem over a grid of theta_M values, resumable.

Each point is an independent, deterministic solve (the default start plus a seeded multistart),
so a sweep gives the same result whatever the number of workers and however often it was
interrupted. Every finished point is appended to a journal (``<out>.journal.jsonl``, flushed and
fsynced); a sweep started again with the same command skips the points already in the journal.

How a point's spec is made from the base spec at a new theta_M:

* a spec file with ``generator: peg_in_hole`` (see ``problems/peg-family.yaml``) is regenerated
  from the geometry, so every box follows theta_M;
* any other spec keeps its boxes: ``theta_max`` tokens follow theta_M, numeric theta bounds are
  clipped to ``[-theta_M, theta_M]``, and a state whose theta range becomes empty is dropped (a
  two-point state that only exists above some tilt). Theta_M above the spec's own is refused for
  such specs, because boxes derived from the geometry at the spec's theta_M (delta ranges of
  two-point states, say) would no longer cover the reachable configurations.
"""

from __future__ import annotations

import copy
import json
import multiprocessing as mp
import os
import time
from pathlib import Path

import numpy as np

from admsel.examples import peg_in_hole
from admsel.report import run_solve, to_json, write_atomic
from admsel.spec import SpecError, load_document, parse_spec

CSV_FIELDS = ("theta_M_deg", "delta_M", "status", "mu_M", "mu_M_at_bound", "A11", "A22", "A33", "A12", "A13",
              "A23", "time_s")


def parse_range(text: str, flag: str) -> list[float]:
    """``START:STOP:N`` -> N evenly spaced values (N = 1 gives START)."""
    parts = text.split(":")
    try:
        start, stop, n = float(parts[0]), float(parts[1]), int(parts[2])
        if len(parts) != 3 or n < 1 or n > 10_000:
            raise ValueError
    except (ValueError, IndexError):
        raise ValueError(f"{flag} {text!r}: expected START:STOP:N with N in [1, 10000]") from None
    return [float(v) for v in np.linspace(start, stop, n)] if n > 1 else [start]


def point_document(base: dict, file: str, theta_deg: float) -> tuple[dict, list[str]]:
    """The spec document of one sweep point and the names of the states it drops."""
    if "generator" in base:
        params = dict(base.get("parameters") or {})
        doc = peg_in_hole(theta_max_deg=theta_deg, name=base.get("name", "peg"), **params)
        return doc, []
    if base.get("contact_states") == "auto":  # enumerated again at load time, for this theta_M
        doc = copy.deepcopy(base)
        doc["theta_max_deg"] = theta_deg
        return doc, []
    spec_max = base.get("theta_max_deg")
    if isinstance(spec_max, (int, float)) and theta_deg > spec_max + 1e-12:
        raise SpecError(file, "theta_max_deg", f"is {spec_max}, below the sweep's {theta_deg}",
                        "a sweep within the spec's theta_max_deg (or a generator spec)")
    doc = copy.deepcopy(base)
    doc["theta_max_deg"] = theta_deg
    kept, dropped = [], []
    for st in doc.get("contact_states", []):
        th = st.get("theta_deg")
        if isinstance(th, list) and len(th) == 2:
            vals = []
            for v in th:
                if v == "theta_max":
                    vals.append(theta_deg)
                elif v == "-theta_max":
                    vals.append(-theta_deg)
                elif isinstance(v, (int, float)) and not isinstance(v, bool):
                    vals.append(min(max(float(v), -theta_deg), theta_deg))
                else:
                    vals.append(v)
            if all(isinstance(v, float) for v in vals) and vals[0] >= vals[1]:
                dropped.append(str(st.get("name")))
                continue
            st["theta_deg"] = vals
        kept.append(st)
    doc["contact_states"] = kept
    return doc, dropped


def _solve_point(args: tuple) -> dict:
    index, doc, file, sha, theta, dropped, n_starts, seed = args
    t0 = time.perf_counter()
    spec = parse_spec(doc, file, sha)
    rep = run_solve(spec, n_starts=n_starts, seed=seed)
    a = rep.get("A_normalized")
    return {"index": index, "theta_M_deg": theta, "delta_M": None, "status": rep["status"],
            "mu_M": rep.get("mu_M"), "A_normalized": a, "dropped_states": dropped,
            "rows": rep["constraints"]["total"], "active_bounds": rep.get("active_bounds", []),
            "time_s": time.perf_counter() - t0}


def _read_journal(path: Path, key: dict) -> dict[int, dict]:
    done: dict[int, dict] = {}
    if not path.exists():
        return done
    for line in path.read_text().splitlines():
        try:
            rec = json.loads(line)
        except ValueError:
            continue  # a line cut by a kill
        if rec.get("key") == key and isinstance(rec.get("point"), dict):
            done[rec["point"]["index"]] = rec["point"]
    return done


def run_sweep(spec_path: str, thetas: list[float], out: Path, *, workers: int = 1, n_starts: int = 8,
              seed: int = 0, progress=None) -> dict:
    """Solve every point (skipping journaled ones) and write the sweep JSON and CSV."""
    base, file, sha = load_document(spec_path)
    jobs = []
    for i, th in enumerate(thetas):
        doc, dropped = point_document(base, file, th)
        parse_spec(doc, file, sha)  # every point's spec is valid before anything runs
        jobs.append((i, doc, file, sha, th, dropped, n_starts, seed))
    key = {"spec_sha256": sha, "thetas": thetas, "starts": n_starts, "seed": seed}
    journal = out.with_name(out.name + ".journal.jsonl")
    done = _read_journal(journal, key)
    todo = [j for j in jobs if j[0] not in done]
    out.parent.mkdir(parents=True, exist_ok=True)
    if journal.exists() and journal.stat().st_size and not journal.read_bytes().endswith(b"\n"):
        with open(journal, "a", encoding="utf-8") as fh:
            fh.write("\n")  # end a line cut by a kill, so the next record starts on its own line
    with open(journal, "a", encoding="utf-8") as fh:
        def record(point: dict) -> None:
            done[point["index"]] = point
            fh.write(json.dumps({"key": key, "point": point}, sort_keys=True) + "\n")
            fh.flush()
            os.fsync(fh.fileno())
            if progress:
                progress(point, len(done), len(jobs))

        if workers > 1 and len(todo) > 1:
            with mp.get_context("spawn").Pool(min(workers, len(todo))) as pool:
                for point in pool.imap_unordered(_solve_point, todo):
                    record(point)
        else:
            for job in todo:
                record(_solve_point(job))
    points = [done[i] for i in range(len(jobs))]
    result = {"schema": "admsel.sweep/1", "spec_file": file, "spec_sha256": sha, "axis": "theta_M_deg",
              "starts": n_starts, "seed": seed, "points": points}
    write_atomic(out, to_json(result))
    write_atomic(out.with_suffix(".csv"), _csv(points))
    return result


def _csv(points: list[dict]) -> str:
    lines = [",".join(CSV_FIELDS)]
    for p in points:
        a = p["A_normalized"]
        ent = ["" if a is None else repr(a[i][j]) for i, j in ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))]
        vals = [repr(p["theta_M_deg"]), "", p["status"], "" if p["mu_M"] is None else repr(p["mu_M"]),
                str("mu_M = mu_max" in p["active_bounds"]).lower(), *ent, f"{p['time_s']:.3f}"]
        lines.append(",".join(vals))
    return "\n".join(lines) + "\n"
