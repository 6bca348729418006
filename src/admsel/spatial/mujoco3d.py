"""``admsel simulate SPEC3D --engine mujoco``: spatial insertions in MuJoCo (optional extra ``mujoco``).

The scene (:func:`mjcf_spatial`): the part as a convex mesh (its vertices; MuJoCo collides the
convex hull) on six joints, three slides along its body axes then three hinges about them at the
body origin, so that at zero joint position the joint velocities are the body twist ``[v, omega]``
(body frame, about the origin); the fixture's pieces as convex meshes; friction ``mu`` at every
contact on MuJoCo's **elliptic** cone (``condim 3``: sliding friction, no torsional or rolling
friction), no gravity.

**The law.** ``v = v0 + c A' w`` is the quasi-static balance of the damper ``B = (c A')^-1``:
``B (v0 - v) + w = 0``. B is applied by six velocity actuators on fixed tendons along B's
eigenvectors ``u_k`` (tendon velocity ``u_k . qdot``, force ``b_k (u_k . v0 - u_k . qdot)``, the
control being ``u_k . v0``), which MuJoCo's ``implicitfast`` integrator takes implicitly (B's
eigenvalues span decades). After every step the body is moved to its new pose and the joints are
reset to zero (the planar engine's control loop, :mod:`admsel.mujoco_engine`), so the tendons act
in the body frame. A' is ``A / trace(A)`` with eigenvalues below ``min_eig`` of it raised to it, as
in the planar engine; the joints carry the inertia ``armature * B_jj`` and the part almost none.

Many trials share one model (``batch`` parts on one fixture, which do not collide with each
other). A trial ends as ``success`` (the part's lowest point at most ``cut_off`` above the
fixture's bottom, :meth:`admsel.spatial.spec.SpatialSpec.fixture_bottom`: the shipped fixtures
surround the hole, so nothing else is that deep), ``no_progress`` (the body origin has not
descended by ``progress`` within ``window`` seconds: a jam or a wedge), ``tilted`` (the part's
axis more than 30 degrees from z) or ``timeout``.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from admsel.mujoco_engine import AVG, MujocoSettings, mjcf_head, mujoco_module
from admsel.spatial.spec import SpatialSpec, rotation

OUTCOMES = ("success", "no_progress", "tilted", "timeout")
TILTED_DEG = 30.0


def damper6(a: np.ndarray, settings: MujocoSettings) -> tuple[np.ndarray, np.ndarray]:
    """``(b, u)``: the eigenvalues and eigenvectors (columns) of ``B = (c A')^-1``.

    Args:
        a (np.ndarray): the 6x6 SPD admittance.
        settings (MujocoSettings): ``scale`` (c) and ``min_eig``.

    Returns:
        b (6,), u (6x6).
    """
    an = np.asarray(a, float) / np.trace(a)
    lam, vec = np.linalg.eigh(an)
    return 1.0 / (settings.scale * np.maximum(lam, settings.min_eig)), vec


def effective_a6(a: np.ndarray, settings: MujocoSettings) -> np.ndarray:
    """The admittance MuJoCo realises: ``c A'`` (:func:`damper6`).

    Args:
        a (np.ndarray): the 6x6 SPD admittance.
        settings (MujocoSettings): ``scale`` and ``min_eig``.

    Returns:
        The 6x6 matrix.
    """
    b, u = damper6(a, settings)
    return u @ np.diag(1.0 / b) @ u.T


def _verts(p: np.ndarray) -> str:
    return " ".join(f"{x:.12g}" for x in np.asarray(p, float).ravel())


def _quat(r: np.ndarray) -> np.ndarray:
    """A unit quaternion (w, x, y, z) of a rotation matrix."""
    w = math.sqrt(max(0.0, 1.0 + r[0, 0] + r[1, 1] + r[2, 2])) / 2
    x = math.copysign(math.sqrt(max(0.0, 1.0 + r[0, 0] - r[1, 1] - r[2, 2])) / 2, r[2, 1] - r[1, 2])
    y = math.copysign(math.sqrt(max(0.0, 1.0 - r[0, 0] + r[1, 1] - r[2, 2])) / 2, r[0, 2] - r[2, 0])
    z = math.copysign(math.sqrt(max(0.0, 1.0 - r[0, 0] - r[1, 1] + r[2, 2])) / 2, r[1, 0] - r[0, 1])
    q = np.array([w, x, y, z])
    return q / np.linalg.norm(q)


JOINTS = (("slide", "1 0 0"), ("slide", "0 1 0"), ("slide", "0 0 1"),
          ("hinge", "1 0 0"), ("hinge", "0 1 0"), ("hinge", "0 0 1"))


def mjcf_spatial(spec: SpatialSpec, a: np.ndarray, mu: float, settings: MujocoSettings = MujocoSettings(),
                 n_parts: int = 1, start: np.ndarray | None = None) -> str:
    """The MJCF scene: the fixture's pieces and ``n_parts`` copies of the part, each on six joints with its damper.

    Part ``i`` (body ``part{i}``) has joints ``j{i}_0..5`` (slides x, y, z, hinges x, y, z, body
    frame), tendons ``t{i}_k`` along B's eigenvectors and velocity actuators ``m{i}_k`` on them
    (gain ``b_k``, control ``u_k . v0``). ``start`` ``(x, y, z, tilt_x, tilt_y, yaw)``: place part 0
    there and add a keyframe ``start`` (the controls, the nominal twist) and the custom numerics the
    loop's stop test reads (``bottom``, ``cut_off``), for a scene that runs on its own.

    Args:
        spec (SpatialSpec): the problem.
        a (np.ndarray): the 6x6 SPD admittance.
        mu (float): the friction coefficient at every contact.
        settings (MujocoSettings): the scene's settings (``thickness`` and ``v0`` are not used).
        n_parts (int): parts in the model.
        start (np.ndarray | None): part 0's pose, or None (at the mated pose).

    Returns:
        The MJCF text.
    """
    b, u = damper6(a, settings)
    bmat = u @ np.diag(b) @ u.T
    lines = mjcf_head(spec.name, mu, settings) + [f"    <mesh name=\"part\" vertex=\"{_verts(spec.part.array())}\"/>"]
    names = list(spec.fixture)
    lines += [f"    <mesh name=\"fixture_{n}\" vertex=\"{_verts(spec.fixture[n].array())}\"/>" for n in names]
    lines += ["  </asset>", "  <worldbody>"]
    lines += [f"    <geom name=\"fixture_{n}\" type=\"mesh\" mesh=\"fixture_{n}\" contype=\"0\" conaffinity=\"1\"/>"
              for n in names]
    for i in range(n_parts):
        if start is not None and i == 0:
            q = _quat(rotation(*start[3:]))
            lines.append(f"    <body name=\"part{i}\" pos=\"{_verts(start[:3])}\" quat=\"{_verts(q)}\">")
        else:
            lines.append(f"    <body name=\"part{i}\">")
        for k, (kind, axis) in enumerate(JOINTS):
            lines.append(f"      <joint name=\"j{i}_{k}\" type=\"{kind}\" axis=\"{axis}\" "
                         f"armature=\"{settings.armature * bmat[k, k]:.12g}\"/>")
        lines += [f"      <geom name=\"part{i}\" type=\"mesh\" mesh=\"part\" mass=\"1e-9\" contype=\"1\" "
                  "conaffinity=\"0\"/>", "    </body>"]
    lines += ["  </worldbody>", "  <tendon>"]
    for i in range(n_parts):
        for k in range(6):
            lines.append(f"    <fixed name=\"t{i}_{k}\">" + "".join(
                f"<joint joint=\"j{i}_{j}\" coef=\"{u[j, k]:.17g}\"/>" for j in range(6) if u[j, k] != 0.0)
                + "</fixed>")
    lines += ["  </tendon>", "  <actuator>"]
    for i in range(n_parts):
        for k in range(6):
            lines.append(f"    <velocity name=\"m{i}_{k}\" tendon=\"t{i}_{k}\" kv=\"{b[k]:.17g}\"/>")
    lines.append("  </actuator>")
    if start is not None:
        ctrl = u.T @ np.array(spec.v0, float)
        lines += ["  <custom>",
                  f"    <numeric name=\"bottom\" data=\"{spec.fixture_bottom():.12g}\"/>",
                  f"    <numeric name=\"cut_off\" data=\"{spec.cut_off:.12g}\"/>",
                  "  </custom>",
                  "  <keyframe>",
                  f"    <key name=\"start\" qvel=\"{_verts(np.tile(spec.v0, n_parts))}\" "
                  f"ctrl=\"{_verts(np.tile(ctrl, n_parts))}\"/>",
                  "  </keyframe>"]
    lines.append("</mujoco>")
    return "\n".join(lines) + "\n"


class _Batch:
    """One MuJoCo model with ``n`` parts, and the loop's bookkeeping."""

    def __init__(self, spec: SpatialSpec, a: np.ndarray, mu: float, settings: MujocoSettings, poses: np.ndarray):
        mj = mujoco_module()
        self.mj, self.n = mj, len(poses)
        self.model = mj.MjModel.from_xml_string(mjcf_spatial(spec, a, mu, settings, self.n))
        self.data = mj.MjData(self.model)
        m = self.model
        self.body = np.array([m.body(f"part{i}").id for i in range(self.n)])
        self.vadr = np.array([[m.jnt_dofadr[m.joint(f"j{i}_{k}").id] for k in range(6)] for i in range(self.n)])
        self.qadr = np.array([[m.jnt_qposadr[m.joint(f"j{i}_{k}").id] for k in range(6)] for i in range(self.n)])
        self.geom = np.array([m.geom(f"part{i}").id for i in range(self.n)])
        self.v0 = np.array(spec.v0, float)
        _, u = damper6(a, settings)
        self.ctrl = u.T @ self.v0
        self.pos = np.array(poses[:, :3], float)
        self.rot = np.stack([rotation(*p[3:]) for p in poses])
        self._place()
        self.data.qvel[self.vadr] = self.v0
        self.data.ctrl[:] = np.tile(self.ctrl, self.n)
        self.active = np.ones(self.n, bool)
        mj.mj_forward(self.model, self.data)

    def _place(self) -> None:
        self.model.body_pos[self.body] = self.pos
        self.model.body_quat[self.body] = np.stack([_quat(r) for r in self.rot])
        self.data.qpos[self.qadr] = 0.0

    def step(self) -> None:
        self.mj.mj_step(self.model, self.data)
        self.mj.mj_kinematics(self.model, self.data)
        self.pos = self.data.xpos[self.body].copy()
        self.rot = self.data.xmat[self.body].reshape(-1, 3, 3).copy()
        self._place()

    def twists(self) -> np.ndarray:
        """Body twists ``[v, omega]`` (body frame, about the origin)."""
        return self.data.qvel[self.vadr].copy()

    def wrenches(self) -> np.ndarray:
        """Contact wrenches ``[f, m]`` on each part (body frame, about the origin): the joints' constraint forces."""
        return self.data.qfrc_constraint[self.vadr].copy()

    def retire(self, i: int) -> None:
        """Move a finished part far away, at rest."""
        self.active[i] = False
        self.pos[i] = (1e3 + 10.0 * i, 1e3, 1e3)
        self.rot[i] = np.eye(3)
        self._place()
        self.data.qvel[self.vadr[i]] = 0.0
        self.data.ctrl[6 * i:6 * i + 6] = 0.0


def simulate_spatial(spec: SpatialSpec, a: np.ndarray, mu: float, poses: np.ndarray,
                     settings: MujocoSettings = MujocoSettings(), record: int = 3) -> dict:
    """Run the insertions that start at ``poses`` (trials x 6: x, y, z, tilt_x, tilt_y, yaw) in MuJoCo.

    Args:
        spec (SpatialSpec): the problem.
        a (np.ndarray): the 6x6 SPD admittance.
        mu (float): the friction coefficient at every contact.
        poses (np.ndarray): the starts (:func:`admsel.spatial.spec.start_poses`).
        settings (MujocoSettings): the scene's and the loop's settings.
        record (int): keep the poses of the first ``record`` trials every 20 steps (``trajectories``).

    Returns:
        The simulate report's keys that apply (``engine``, ``trials``, ``mu``, ``success_rate``,
        ``failures``, ``outcomes``, ``max_tilt_deg``, ``trajectories`` as rows ``x, y, z`` and the
        tilt of the axis in degrees, ``law_residual`` as in 2-D, ``settings``), ``dimension: 3``,
        ``worst`` (the trial that ended farthest from seated, with its outcome and its trajectory
        of ``x, y, z, R`` rows (R row-major), for a picture), and ``A_effective``.
    """
    st = settings
    n = len(poses)
    body = spec.part.array()
    bottom, cut = spec.fixture_bottom(), spec.cut_off
    outcome = np.full(n, "", dtype=object)
    max_tilt = np.zeros(n)
    final_low = np.zeros(n)
    traj: list[list] = [[] for _ in range(min(record, n))]
    paths: list[list] = [[] for _ in range(n)]  # every trial's, coarse (every 200 steps): the worst is drawn
    residuals: list[np.ndarray] = []
    a_eff = effective_a6(a, st)
    steps = int(round(st.max_time / st.timestep))
    window = int(round(st.window / st.timestep))
    for lo in range(0, n, st.batch):
        idx = np.arange(lo, min(n, lo + st.batch))
        bt = _Batch(spec, a, mu, st, poses[idx])
        best = bt.pos[:, 2].copy()
        since = np.zeros(idx.size, int)
        for k in range(steps):
            bt.step()
            live = np.flatnonzero(bt.active)
            if live.size == 0:
                break
            tilt = np.degrees(np.arccos(np.clip(bt.rot[live, 2, 2], -1.0, 1.0)))
            max_tilt[idx[live]] = np.maximum(max_tilt[idx[live]], tilt)
            z = bt.pos[live, 2]
            low = z + np.min(np.einsum("nij,vj->nvi", bt.rot[live], body)[..., 2], axis=1)
            improved = z < best[live] - st.progress
            best[live] = np.where(improved, z, best[live])
            since[live] = np.where(improved, 0, since[live] + 1)
            if k % 200 < AVG:  # the law on averages over AVG steps, as in 2-D
                if k % 200 == 0:
                    acc_w, acc_v, inside = np.zeros((bt.n, 6)), np.zeros((bt.n, 6)), bt.active.copy()
                w = bt.wrenches()
                acc_w += w
                acc_v += bt.twists()
                inside &= np.linalg.norm(w, axis=1) > 0
                if k % 200 == AVG - 1 and inside.any():
                    vm, wm = acc_v[inside] / AVG, acc_w[inside] / AVG
                    residuals.append(np.linalg.norm(vm - bt.v0 - wm @ a_eff.T, axis=1) / np.linalg.norm(bt.v0))
            if k % 200 == 0:
                for j in live:
                    paths[idx[j]].append([*bt.pos[j], *bt.rot[j].ravel()])
            if k % 20 == 19:
                for j, t in zip(live, tilt):
                    if idx[j] < record:
                        traj[idx[j]].append([*bt.pos[j], float(t)])
            ok = low <= bottom + cut
            tilted = ~ok & (tilt > TILTED_DEG)
            stuck = ~ok & ~tilted & (since[live] > window)
            for mask, name in ((ok, "success"), (tilted, "tilted"), (stuck, "no_progress")):
                for j, lw in zip(live[mask], low[mask]):
                    outcome[idx[j]] = name
                    final_low[idx[j]] = lw
                    paths[idx[j]].append([*bt.pos[j], *bt.rot[j].ravel()])
                    bt.retire(j)
        rest = idx[outcome[idx] == ""]
        for j in rest:
            outcome[j] = "timeout"
            final_low[j] = bt.pos[j - lo, 2] + float(np.min((body @ bt.rot[j - lo].T)[:, 2]))
    counts = {o: int(np.sum(outcome == o)) for o in OUTCOMES}
    res = np.concatenate(residuals) if residuals else np.zeros(1)
    worst = int(np.argmax(np.where(outcome == "success", -np.inf, final_low))) if counts["success"] < n else \
        int(np.argmax(final_low))
    return {"engine": "mujoco", "dimension": 3, "trials": n, "mu": mu, "success_rate": counts["success"] / n,
            "failures": {k: v for k, v in counts.items() if k != "success" and v},
            "max_tilt_deg": float(max_tilt.max()), "outcomes": outcome.tolist(), "trajectories": traj,
            "worst": {"trial": worst, "outcome": str(outcome[worst]), "start": poses[worst].tolist(),
                      "lowest_point_above_bottom": float(final_low[worst] - bottom), "trajectory": paths[worst]},
            "settings": {**dataclasses.replace(st, v0=tuple(spec.v0)).as_dict(), "thickness": None},
            "A_effective": a_eff.tolist(),
            "law_residual": {"samples": int(res.size), **{f"p{q}": float(np.percentile(res, q)) for q in (50, 90, 99)},
                             "max": float(res.max())}}
