"""The public face of the spatial work: what ``admsel simulate`` and ``admsel export`` run for a 3-D spec.

A 3-D spec (``dimension: 3``) is read by :func:`load_spatial`; an admittance is a 6x6 SPD matrix or a
planar one lifted (:func:`spatial_matrix`: a 3x3 A file or a planar solve report, lifted by
:func:`admsel.spatial.lift.lift_planar`); :func:`simulate_spatial` runs MuJoCo insertions from the
spec's initial set and returns the simulate report (``dimension: 3``); :func:`mjcf_spatial_text` is
the scene of ``admsel export --mjcf``.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from admsel.api import Report, TRIALS_DETAIL, check_extra
from admsel.errors import SpecError, UsageError
from admsel.files import header
from admsel.mujoco_engine import MujocoSettings
from admsel.spatial.lift import lift_planar, rcc_spatial
from admsel.spatial.mujoco3d import mjcf_spatial, simulate_spatial as run_spatial
from admsel.spatial.spec import SpatialSpec, load_spatial, rotation, spec_dimension, start_poses
from admsel.spec import load_document
from admsel.verify import check_matrix
from admsel.version import versions

SIMULATE_SCHEMA = "admsel.simulate/1"


def dimension_of(path: str | Path) -> int:
    """The ``dimension:`` a spec file declares (2 where it declares none).

    Args:
        path (str | Path): the spec file.

    Returns:
        2, 3, or what else it declares (-1 for a value that is not an integer): the parser that
        reads it names the error.

    Raises:
        SpecError: the file cannot be read or is not YAML.
    """
    return spec_dimension(load_document(path)[0])


def spatial_matrix(source: str | Path | np.ndarray | list, what: str = "A") -> tuple[np.ndarray, dict]:
    """A 6x6 admittance, and where it came from.

    Args:
        source (str | Path | np.ndarray | list): a 6x6 or 3x3 matrix, or the path of a JSON or YAML
            file holding one (a list of rows, or a mapping with ``A``: a solve report is one). A 3x3
            (planar) A is lifted: the same law in both section planes, the yaw compliance its
            rotational one (:func:`admsel.spatial.lift.lift_planar`).
        what (str): what error messages call an in-memory matrix.

    Returns:
        ``(A6, source)``: ``source`` is the report's ``A_source`` (``file``, ``shape`` given,
        ``lifted``; for a lift the planar ``A`` and the ``yaw`` compliance).

    Raises:
        SpecError: a file that cannot be read, or a matrix that is not a finite symmetric positive
            definite 3x3 or 6x6 (or whose lift is not positive definite).
    """
    name = str(source) if isinstance(source, (str, Path)) else what
    if isinstance(source, (str, Path)):
        if str(source).endswith(".json"):
            try:
                doc = json.loads(Path(source).read_text(encoding="utf-8"))
            except (OSError, ValueError) as err:
                raise SpecError(name, "", f"cannot be read as JSON ({type(err).__name__})") from None
        else:
            doc = load_document(source)[0]
        if isinstance(doc, dict):
            if "A" not in doc:
                raise SpecError(name, "A", "is missing", "a 6x6 or a 3x3 (planar, lifted) matrix")
            doc = doc["A"]
    else:
        doc = source
    shape = np.shape(doc) if isinstance(doc, (list, np.ndarray)) else ()
    if shape == (3, 3):
        a3 = check_matrix(doc, name)
        try:
            a6 = lift_planar(a3)
        except ValueError as err:
            raise SpecError(name, "A", str(err), "a planar A whose lift is positive definite") from None
        return a6, {"file": name if isinstance(source, (str, Path)) else None, "shape": [3, 3], "lifted": True,
                    "A_planar": a3.tolist(), "yaw": float(a3[2, 2])}
    if shape != (6, 6):
        raise SpecError(name, "A", f"has shape {shape}", "a finite 6x6 matrix, or a 3x3 planar one (lifted)")
    try:
        a = np.array(doc, dtype=float)
    except (TypeError, ValueError):
        raise SpecError(name, "A", "is not numeric", "a 6x6 matrix of numbers") from None
    if not np.all(np.isfinite(a)) or any(isinstance(x, bool) for row in doc for x in row):
        raise SpecError(name, "A", "is not finite numbers", "a finite 6x6 matrix of numbers")
    if not np.allclose(a, a.T, atol=1e-9 * max(1.0, np.abs(a).max())):
        raise SpecError(name, "A", "is not symmetric", "a symmetric matrix")
    a = 0.5 * (a + a.T)
    if np.linalg.eigvalsh(a).min() <= 0:
        raise SpecError(name, "A", "is not positive definite", "a positive definite matrix")
    return a, {"file": name if isinstance(source, (str, Path)) else None, "shape": [6, 6], "lifted": False}


def initial_dict(spec: SpatialSpec) -> dict:
    """The report's ``initial_set`` of a 3-D spec (angles in degrees).

    Args:
        spec (SpatialSpec): the problem.

    Returns:
        The ranges and the height.
    """
    ini = spec.initial
    return {"tilt_x_deg": list(ini.tilt_x_deg), "tilt_y_deg": list(ini.tilt_y_deg), "yaw_deg": list(ini.yaw_deg),
            "x": list(ini.x), "y": list(ini.y), "height": ini.height}


def spatial_summary(rep: dict, out_path: str) -> str:
    """The terminal summary of a 3-D simulate report.

    Args:
        rep (dict): the report.
        out_path (str): the path it was written to (printed last; empty: no path line).

    Returns:
        The text.
    """
    fails = ", ".join(f"{k} {v}" for k, v in rep["failures"].items()) or "none"
    ini = rep["initial_set"]
    src = rep["A_source"]
    how = "a planar A lifted to 6x6 (both section planes)" if src["lifted"] else "a 6x6 A"
    lr = rep["law_residual"]
    lines = [f"admsel simulate  {rep['name']} (3-D)  mu = {rep['mu']:g}  {rep['trials']} trials (seed {rep['seed']})",
             f"A          {how}",
             f"initial    tilt x [{ini['tilt_x_deg'][0]:.4g}, {ini['tilt_x_deg'][1]:.4g}], y "
             f"[{ini['tilt_y_deg'][0]:.4g}, {ini['tilt_y_deg'][1]:.4g}], yaw [{ini['yaw_deg'][0]:.4g}, "
             f"{ini['yaw_deg'][1]:.4g}] deg; x [{ini['x'][0]:.4g}, {ini['x'][1]:.4g}], y [{ini['y'][0]:.4g}, "
             f"{ini['y'][1]:.4g}]; {ini['height']:.4g} above the fixture",
             f"success    {rep['success_rate']:.3f}; failures: {fails}",
             f"law        |v - v0 - c A' w| / |v0| in contact: median {lr['p50']:.3g}, p90 {lr['p90']:.3g} "
             f"({lr['samples']} samples; max tilt {rep['max_tilt_deg']:.1f} deg)"]
    if out_path:
        lines.append(f"report     {out_path}")
    return "\n".join(lines)


class SpatialSimulation(Report):
    """A 3-D simulate report (``dimension: 3``): ``success_rate``, ``failures``, ``worst``...

    Args:
        data (dict): the report (schema ``admsel.simulate/1``).
    """

    _summary = staticmethod(spatial_summary)

    @property
    def success_rate(self) -> float:
        """The fraction of trials seated to the cut-off."""
        return float(self._data["success_rate"])


def simulate_spatial(spec: str | Path, A, mu: float, trials: int = 100, seed: int = 0, *,  # noqa: N803
                     settings: MujocoSettings | None = None, record: int = 3,
                     trials_detail: bool = False, poses: np.ndarray | None = None) -> SpatialSimulation:
    """MuJoCo insertions of a 3-D spec from its initial set (seeded starts), under a 6x6 (or lifted planar) A.

    Args:
        spec (str | Path): the 3-D spec file.
        A (str | Path | np.ndarray | list): the admittance (:func:`spatial_matrix`).
        mu (float): the friction coefficient at every contact (elliptic cone), >= 0.
        trials (int): number of insertions, >= 1.
        seed (int): the seed of the starts (:func:`admsel.spatial.spec.start_poses`).
        settings (MujocoSettings | None): the scene's and the loop's settings (default: the planar engine's).
        record (int): trajectories kept in the report with ``trials_detail``.
        trials_detail (bool): keep the per-trial keys (``outcomes``, ``trajectories``, the worst trial's trajectory).
        poses (np.ndarray | None): explicit starts, rows ``(x, y, z, tilt_x, tilt_y, yaw)`` (radians; a
            report's ``worst.start``), instead of ``trials`` drawn ones.

    Returns:
        The report, with its header (schema, name, spec file and hash, ``A``, ``A_source``).

    Raises:
        SpecError: a bad spec or A.
        UsageError: bad arguments.
        MissingExtra: MuJoCo is not installed.
    """
    s = load_spatial(spec)
    a, source = spatial_matrix(A)
    if isinstance(mu, bool) or not isinstance(mu, (int, float)) or not math.isfinite(mu) or mu < 0:
        raise UsageError(f"mu {mu!r}: expected a finite number >= 0")
    if isinstance(trials, bool) or not isinstance(trials, int) or not 1 <= trials <= 1_000_000:
        raise UsageError(f"trials {trials!r}: expected an integer in [1, 1000000]")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise UsageError(f"seed {seed!r}: expected an integer >= 0")
    if poses is not None:
        poses = np.asarray(poses, float)
        if poses.ndim != 2 or poses.shape[1] != 6 or not np.all(np.isfinite(poses)):
            raise UsageError(f"poses: shape {poses.shape}: expected finite (trials, 6) rows of x, y, z, tilt_x, "
                             "tilt_y, yaw")
    check_extra("mujoco")
    starts = start_poses(s, trials, seed) if poses is None else poses
    data = run_spatial(s, a, float(mu), starts, settings or MujocoSettings(), record=record)
    full = {**header(SIMULATE_SCHEMA, s), "A": a.tolist(), "A_source": source, "versions": versions(),
            "seed": seed, "initial_set": initial_dict(s), "cut_off": s.cut_off, **data,
            "trials_detail": bool(trials_detail)}
    if not trials_detail:
        full = {k: v for k, v in full.items() if k not in TRIALS_DETAIL}
        full["worst"] = {k: v for k, v in full["worst"].items() if k != "trajectory"}
    return SpatialSimulation(full)


def mjcf_spatial_text(spec: str | Path, A, mu: float, start: str = "worst") -> str:  # noqa: N803
    """The MJCF scene of a 3-D spec, one part at a start of its initial set (``admsel export --mjcf``).

    Args:
        spec (str | Path): the 3-D spec file.
        A (str | Path | np.ndarray | list): the admittance (:func:`spatial_matrix`).
        mu (float): the friction coefficient, >= 0.
        start (str): ``worst`` (the corner of the initial set whose feature points lie farthest from
            their mated locations) or ``centre``.

    Returns:
        The MJCF text, with the keyframe ``start``.

    Raises:
        SpecError: a bad spec or A.
        UsageError: another ``start``, or a bad ``mu``.
    """
    s = load_spatial(spec)
    a, _ = spatial_matrix(A)
    if isinstance(mu, bool) or not isinstance(mu, (int, float)) or not math.isfinite(mu) or mu < 0:
        raise UsageError(f"mu {mu!r}: expected a finite number >= 0")
    ini = s.initial
    ranges = [np.radians(ini.tilt_x_deg), np.radians(ini.tilt_y_deg), np.radians(ini.yaw_deg), ini.x, ini.y]
    if start == "centre":
        choice = [0.5 * (lo + hi) for lo, hi in ranges]
    elif start == "worst":
        feats = s.features()
        corners = np.array(np.meshgrid(*ranges, indexing="ij")).reshape(5, -1).T
        err = [np.max(np.linalg.norm(feats @ rotation(*c[:3]).T + [c[3], c[4], 0.0] - feats, axis=1))
               for c in corners]
        choice = list(corners[int(np.argmax(err))])
    else:
        raise UsageError(f"start {start!r}: expected worst or centre for a 3-D spec")
    tx, ty, yaw, x, y = (float(v) for v in choice)
    low = float((s.part.array() @ rotation(tx, ty, yaw).T)[:, 2].min())
    pose = np.array([x, y, s.fixture_top() + ini.height - low, tx, ty, yaw])
    return mjcf_spatial(s, a, float(mu), MujocoSettings(), 1, start=pose)


SOLVE_SCHEMA = "admsel.solve/1"
VERIFY_SCHEMA = "admsel.verify/1"


def spatial_starts(spec: SpatialSpec, n: int, seed: int, lift: np.ndarray | None = None) -> list[np.ndarray]:
    """The starts of a 3-D solve: the deterministic one, then ``n - 1`` seeded random SPD matrices.

    The deterministic start is ``lift`` if given, else a remote-centre compliance about the part's
    lowest point on the axis (unit lateral and axial compliance, rotational and yaw ``1 / L^2``).

    Args:
        spec (SpatialSpec): the problem.
        n (int): how many, >= 1.
        seed (int): the random starts' seed.
        lift (np.ndarray | None): a 6x6 start (a lifted planar design).

    Returns:
        ``n`` 6x6 SPD matrices (spec units).
    """
    ell = spec.length_scale
    first = lift if lift is not None else rcc_spatial(1.0, 1.0 / ell**2, 1.0, 1.0 / ell**2,
                                                      float(spec.part.array()[:, 2].min()))
    rng = np.random.default_rng(seed)
    dm = np.diag([1.0, 1.0, 1.0, 1.0 / ell, 1.0 / ell, 1.0 / ell])
    out = [first]
    for _ in range(n - 1):
        g = rng.standard_normal((6, 6))
        out.append(dm @ (g @ g.T + 0.5 * np.eye(6)) @ dm)
    return out


def solve_summary(rep: dict, out_path: str) -> str:
    """The terminal summary of a 3-D solve report.

    Args:
        rep (dict): the report.
        out_path (str): the path it was written to (empty: no path line).

    Returns:
        The text.
    """
    chk, des = rep["exact_check"], rep["design"]
    if chk is None:
        return "\n".join([f"admsel solve  {rep['name']} (3-D)  status {rep['status']}: no start's scenario program "
                          f"ended optimal ({des['configurations']} configurations)"] +
                         ([f"report     {out_path}"] if out_path else []))
    lines = [f"admsel solve  {rep['name']} (3-D, sampled: not a certificate)  status {rep['status']}",
             f"mu_M       {rep['mu_M']:.6f}  (scenario program: {des['rows']} rows at {des['configurations']} "
             f"configurations, {des['rounds']} round(s)"
             + (f"; its {des['mu_program']:.6f} backed off to what the re-check passes)" if des.get("backed_off")
                else ")"),
             f"re-check   {chk['samples']} samples at {chk['configurations']} configurations (independent walks), "
             f"{chk['violations']} violating ({chk['guarantee']} model, {chk['model']})",
             f"centre     compliance centre {', '.join(f'{c:.4g}' for c in rep['compliance_center'])}"]
    if rep.get("lift"):
        lf = rep["lift"]
        fails = ", ".join(f"{k} {n}" for k, n in lf.get("failures", {}).items())
        lines.append(f"lift       {lf['source']}: {lf['violations']} violating of {lf['samples']} at mu_M"
                     + (f" ({fails})" if fails else "") + f"; winner: {rep['winner']}")
    if out_path:
        lines.append(f"report     {out_path}")
    return "\n".join(lines)


class SpatialSolve(Report):
    """A 3-D solve report (``dimension: 3``): ``status``, ``mu_M``, a 6x6 ``A``, ``exact_check`` (sampled).

    Args:
        data (dict): the report (schema ``admsel.solve/1``).
    """

    _summary = staticmethod(solve_summary)

    @property
    def status(self) -> str:
        """``optimal`` only if the independent sampled re-check passed."""
        return str(self._data["status"])


def solve_spatial(spec: str | Path, starts: int = 2, seed: int = 0, *, lift=None, max_condition: float = 1000.0,
                  model: str = "rigid", design_walks: int = 150, check_walks: int = 400,
                  n_mu: int = 5, log=None) -> SpatialSolve:
    """``admsel solve SPEC3D``: a 6x6 admittance maximising mu_M by a scenario program, re-checked by sampling.

    (:mod:`admsel.spatial.design`.) With ``lift`` (a planar A or report), its 6x6 lift is the first
    start and is checked on the same re-check sample at the optimum's mu_M; the report's ``winner``
    is ``3-D`` (the lift fails there), ``both`` (the lift passes there too) or ``neither``.

    Args:
        spec (str | Path): the 3-D spec file.
        starts (int): starts, >= 1.
        seed (int): the design sample's and the random starts' seed (the re-check's is ``seed + 1``).
        lift (str | Path | np.ndarray | list | None): a planar design to lift (:func:`spatial_matrix`).
        max_condition (float): the condition limit on the scaled A, > 1.
        model (str): ``rigid`` (the default: a sticking contact fails, as the planar ``--no-jam``) or
            ``sliding`` (the paper's model: sticks are not judged).
        design_walks (int): walks of the design sample.
        check_walks (int): walks of the re-check.
        n_mu (int): friction samples of the re-check.
        log (Callable[[str], None] | None): a callable taking a progress line, or None.

    Returns:
        The report.

    Raises:
        SpecError: a bad spec or lift.
        UsageError: bad arguments.
    """
    from admsel.spatial.check import check_spatial
    from admsel.spatial.design import solve_spatial as run

    s = load_spatial(spec)
    for name, val, lo in (("starts", starts, 1), ("seed", seed, 0), ("design_walks", design_walks, 1),
                          ("check_walks", check_walks, 1), ("n_mu", n_mu, 2)):
        if isinstance(val, bool) or not isinstance(val, int) or val < lo:
            raise UsageError(f"{name} {val!r}: expected an integer >= {lo}")
    if isinstance(max_condition, bool) or not isinstance(max_condition, (int, float)) or not max_condition > 1:
        raise UsageError(f"max_condition {max_condition!r}: expected a number > 1")
    if model not in ("rigid", "sliding"):
        raise UsageError(f"model {model!r}: expected rigid or sliding")
    a_lift, src = spatial_matrix(lift) if lift is not None else (None, None)
    data = run(s, spatial_starts(s, starts, seed, a_lift), design_walks, check_walks, n_mu, seed,
               float(max_condition), model=model, log=log)
    rep = {**header(SOLVE_SCHEMA, s), "dimension": 3, "versions": versions(), **data, "starts": starts,
           "seed": seed, "lift": None, "winner": "3-D"}
    if a_lift is not None and data["mu_M"] is not None:
        chk = check_spatial(s, a_lift, data["mu_M"], walks=check_walks, n_mu=n_mu, seed=seed + 1, model=model)
        rep["lift"] = {"source": src.get("file") or "matrix", "A": a_lift.tolist(), "mu": data["mu_M"],
                       "samples": chk["samples"], "violations": chk["violations"], "worst": chk["worst"],
                       "failures": {f"{state} {mode}": n for state, st in sorted(chk["states"].items())
                                    for mode, n in sorted(st["failures"].items())}}
        rep["winner"] = ("both" if not chk["violations"] else
                         "3-D" if data["status"] == "optimal" else "neither")
    return SpatialSolve(rep)


def verify_spatial(target: str | Path, A=None, mu: float | None = None, walks: int = 400, n_mu: int = 5,  # noqa: N803
                   seed: int = 2, model: str | None = None) -> Report:
    """``admsel verify`` of 3-D: the sampled 3-D check on fresh walks, of a 3-D solve report or a spec with A and mu.

    Args:
        target (str | Path): a 3-D solve report (its spec file, A and mu_M) or a 3-D spec.
        A (str | Path | np.ndarray | list | None): the admittance (:func:`spatial_matrix`; default the report's).
        mu (float | None): the friction bound (default: the report's mu_M).
        walks (int): walks (:func:`admsel.spatial.check.configurations`).
        n_mu (int): friction samples.
        seed (int): the walks' seed (default 2: neither the design's, 0, nor the re-check's, 1).
        model (str | None): ``sliding`` or ``rigid``; default the report's (its ``design.model``, what
            its solve designed for; ``sliding`` for a report that has none), ``rigid`` for a spec.

    Returns:
        The verify report (``exact_check.model: "sampled-3d"``, ``passed``).

    Raises:
        SpecError: the report or its spec is bad.
        UsageError: a spec without ``A`` and ``mu``.
    """
    from admsel.spatial.check import check_spatial

    target = str(target)
    if target.endswith(".json"):
        rep = json.loads(Path(target).read_text())
        s = load_spatial(rep["spec_file"])
        a, _ = spatial_matrix(target if A is None else A)
        m = float(rep["mu_M"] if mu is None else mu)
        model = model or (rep.get("design") or {}).get("model", "sliding")
    else:
        if A is None or mu is None:
            raise UsageError(f"{target} is a spec: --A and --mu are needed to verify against it")
        s, (a, _), m = load_spatial(target), spatial_matrix(A), float(mu)
        model = model or "rigid"
    chk = check_spatial(s, a, m, walks=walks, n_mu=n_mu, seed=seed, model=model)
    return Report({**header(VERIFY_SCHEMA, s), "dimension": 3, "target": target, "mu": m, "A": a.tolist(),
                   "passed": chk["passed"], "exact_check": chk, "versions": versions()})
