"""The 3-D error-reduction check, sampled (issue 21 item 3): ``exact_check.model: "sampled-3d"``.

The planar condition in 3-D. At a pose ``(R, p)`` (body origin at p) a feature point with body
coordinates ``q`` is at ``R q + p``; its mated location is ``q`` (the world frame is the body frame at
the mated pose). It approaches its mated location under the body twist ``t = [v, omega]`` iff

    e . R (v + omega x q) < 0,   e = R q + p - q,

that is ``d . t < 0`` with the line vector ``d = J(q)^T R^T e`` (:func:`line_vectors`; the planar
eqs. (21), (32) in 3-D). A motion reduces error when every feature point approaches. Its margin is
``max_i d_i . t / (|e_i| |v0|)`` (negative is error-reducing), as the planar check normalises it.

At each sampled configuration (:func:`admsel.spatial.contact.drop`) and friction coefficient, every
consistent mode of its contacts is solved on the exact circular cone
(:mod:`admsel.spatial.quasistatic`) and judged as the planar check judges (:mod:`admsel.exact`):

* ``sliding`` (the paper's model): free and sliding modes are judged, each must reduce error; a mode
  with a sticking contact is counted (``no_sliding_solution`` where nothing is judged), not judged;
* ``rigid``: a mode with a sticking contact is a failure too (the part pivots on it or jams).

In a two-contact configuration a mode in which one contact is free leaves the state (the part is
then in a one-contact configuration, sampled on its own): counted as ``separates``, not judged.
Configurations of three contacts or more are counted as ``unjudged``: the mode solver takes one or
two contacts (a named hole, docs/limitations.md). This is a sampled check, never a certificate:
the configurations are the walks' and the frictions a grid, and the sliding directions are found
by a dense scan (:mod:`admsel.spatial.quasistatic`).
"""

from __future__ import annotations

from collections import defaultdict

import numpy as np

from admsel.spatial.contact import Configuration, drop, placed_fixture
from admsel.spatial.quasistatic import jacobian, one_contact_modes, two_contact_modes
from admsel.spatial.spec import SpatialSpec

MODEL = "sampled-3d"
MODELS = ("sliding", "rigid")


def line_vectors(features: np.ndarray, r: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The feature points' line vectors at the pose ``(R, p)`` and their distances to their mated locations.

    Args:
        features (np.ndarray): the feature points, body frame = mated world locations, (n, 3).
        r (np.ndarray): the orientation.
        p (np.ndarray): the body origin (world).

    Returns:
        ``(d, dist)``: ``d`` (n, 6) with ``d_i . t`` the rate of ``|e_i|^2 / 2`` under the body twist t,
        and ``dist`` (n,) = ``|e_i|``.
    """
    q = np.asarray(features, float)
    e = q @ r.T + p - q
    be = e @ r  # R^T e_i, rows
    d = np.array([jacobian(qi).T @ bi for qi, bi in zip(q, be)])
    return d, np.linalg.norm(e, axis=1)


def body_contacts(c: Configuration) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """The configuration's contact points and normals in the body frame.

    Args:
        c (Configuration): the configuration.

    Returns:
        ``(points, normals)``.
    """
    r, p = c.rotation(), np.array(c.position)
    return ([r.T @ (np.array(k.point) - p) for k in c.contacts], [r.T @ np.array(k.normal) for k in c.contacts])


def configurations(spec: SpatialSpec, walks: int, seed: int) -> list[Configuration]:
    """Contact configurations of ``walks`` walks from orientations and lateral starts drawn uniformly (seeded).

    Orientations within the misalignment's tilts and yaw, lateral starts within its lateral bounds.

    Args:
        spec (SpatialSpec): the problem.
        walks (int): how many walks (:func:`admsel.spatial.contact.drop`).
        seed (int): the seed of ``numpy.random.default_rng``.

    Returns:
        Every walk's configurations, in order.
    """
    rng = np.random.default_rng(seed)
    m = spec.misalignment
    tx, ty, yaw = (np.radians(rng.uniform(-b, b, walks)) for b in (m.tilt_x_deg, m.tilt_y_deg, m.yaw_deg))
    x, y = rng.uniform(-m.lateral_x, m.lateral_x, walks), rng.uniform(-m.lateral_y, m.lateral_y, walks)
    fx = placed_fixture(spec)
    out: list[Configuration] = []
    for k in range(walks):
        out += drop(spec, (tx[k], ty[k], yaw[k]), (x[k], y[k]), fx)
    return out


def modes_at(a: np.ndarray, v0: np.ndarray, c: Configuration, mu: float) -> list | None:
    """Every consistent mode of the configuration's contacts (None for three contacts or more).

    Args:
        a (np.ndarray): the 6x6 SPD admittance.
        v0 (np.ndarray): the nominal twist.
        c (Configuration): the configuration.
        mu (float): the friction coefficient.

    Returns:
        The modes (:class:`admsel.spatial.quasistatic.Mode`), or None.
    """
    ps, ns = body_contacts(c)
    if len(ps) == 1:
        return one_contact_modes(a, v0, ps[0], ns[0], mu)
    if len(ps) == 2:
        return two_contact_modes(a, v0, tuple(ps), tuple(ns), mu)
    return None


def margin(d: np.ndarray, dist: np.ndarray, t: np.ndarray, speed: float) -> float:
    """The error-reduction margin of the twist ``t``: ``max_i d_i . t / (|e_i| |v0|)`` (< 0: every point approaches).

    Args:
        d (np.ndarray): the line vectors (:func:`line_vectors`).
        dist (np.ndarray): the feature points' distances to their mated locations.
        t (np.ndarray): the twist.
        speed (float): ``|v0|``.

    Returns:
        The margin.
    """
    return float(np.max(d @ t / (dist * speed)))


def judge(a: np.ndarray, v0: np.ndarray, c: Configuration, mu: float, features: np.ndarray,
          model: str = "sliding") -> dict | None:
    """Every consistent mode of one configuration at one friction, judged (module docstring).

    Args:
        a (np.ndarray): the 6x6 SPD admittance.
        v0 (np.ndarray): the nominal twist.
        c (Configuration): the configuration.
        mu (float): the friction coefficient.
        features (np.ndarray): the feature points (body frame).
        model (str): ``sliding`` or ``rigid``.

    Returns:
        None for three contacts or more (unjudged); else ``{"judged", "separates", "failures": [(mode,
        margin)], "worst": (margin, mode) or None}`` (a stick under the rigid model fails with margin inf).
    """
    modes = modes_at(a, v0, c, float(mu))
    if modes is None:
        return None
    d, dist = line_vectors(features, c.rotation(), np.array(c.position))
    speed = float(np.linalg.norm(v0[:3]))
    out = {"judged": 0, "separates": 0, "failures": [], "worst": None}
    for mo in modes:
        parts = mo.name.split("/")
        if len(parts) > 1 and "free" in parts:
            out["separates"] += 1
            continue
        if "stick" in parts:
            if model == "rigid":
                out["failures"].append((mo.name, np.inf))
            continue
        out["judged"] += 1
        mg = margin(d, dist, mo.twist, speed)
        if not mg < 0:
            out["failures"].append((mo.name, mg))
        if out["worst"] is None or mg > out["worst"][0]:
            out["worst"] = (mg, mo.name)
    return out


def check_spatial(spec: SpatialSpec, a: np.ndarray, mu_max: float, walks: int = 200, n_mu: int = 5, seed: int = 0,
                  model: str = "sliding") -> dict:
    """The sampled 3-D check of ``A`` up to ``mu_max`` (module docstring): per contact state, what was found.

    Args:
        spec (SpatialSpec): the problem.
        a (np.ndarray): the 6x6 SPD admittance.
        mu_max (float): the largest friction coefficient; the grid is ``linspace(0, mu_max, n_mu)``.
        walks (int): walks (:func:`configurations`).
        n_mu (int): friction samples.
        seed (int): the configurations' seed.
        model (str): ``sliding`` or ``rigid``.

    Returns:
        ``{"model": "sampled-3d", "guarantee": model, "passed", "configurations", "samples",
        "violations", "states": {state: {...}}, "worst": {...}}``.
    """
    if model not in MODELS:
        raise ValueError(f"model {model!r} (expected one of {MODELS})")
    a, v0 = np.asarray(a, float), np.array(spec.v0, float)
    confs = configurations(spec, walks, seed)
    mus = np.linspace(0.0, mu_max, n_mu)
    feats = spec.features()
    states: dict[str, dict] = defaultdict(lambda: {"configurations": 0, "samples": 0, "violations": 0,
                                                   "worst_margin": -np.inf, "failures": {}, "separates": 0,
                                                   "no_sliding_solution": 0, "unjudged": 0})
    worst, rank = None, (False, -np.inf)  # a violating sample outranks every passing one; a stick, every margin
    for c in confs:
        s = states[c.state]
        s["configurations"] += 1
        for mu in mus:
            j = judge(a, v0, c, float(mu), feats, model)
            if j is None:
                s["unjudged"] += 1
                continue
            s["samples"] += 1
            s["separates"] += j["separates"]
            if not j["judged"]:
                s["no_sliding_solution"] += 1
            if j["worst"] is not None:
                s["worst_margin"] = max(s["worst_margin"], j["worst"][0])
            for mg, name in [j["worst"]] * (j["worst"] is not None) + [(m, n) for n, m in j["failures"]]:
                if (r := (not mg < 0, mg)) > rank:
                    rank = r
                    worst = {"margin": None if mg == np.inf else mg, "violating": r[0], "state": c.state,
                             "mode": name, "mu": float(mu), "angles_deg": [float(np.degrees(x)) for x in c.angles],
                             "position": list(c.position)}
            if j["failures"]:
                s["violations"] += 1
                for name, _ in j["failures"]:
                    s["failures"][name] = s["failures"].get(name, 0) + 1
    out_states = {k: {**v, "worst_margin": (None if v["worst_margin"] == -np.inf else v["worst_margin"])}
                  for k, v in sorted(states.items())}
    violations = sum(v["violations"] for v in out_states.values())
    return {"model": MODEL, "guarantee": model, "passed": violations == 0, "walks": walks, "seed": seed,
            "mu_grid": [float(x) for x in mus], "configurations": len(confs),
            "samples": sum(v["samples"] for v in out_states.values()), "violations": violations,
            "unjudged": sum(v["unjudged"] for v in out_states.values()), "states": out_states,
            "worst": worst}
