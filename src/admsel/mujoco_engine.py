"""``admsel simulate --engine mujoco``: the same insertions in MuJoCo (optional extra ``mujoco``).

The scene is built from the spec (:func:`mjcf`): the part as a prism (its polygon extruded along z)
on three joints (slide x, slide y, hinge z at the body origin: MuJoCo applies a body's joints in
order, so its configuration is the world pose ``(x, y, theta)``), the fixture's solid as convex
prisms (:func:`fixture_pieces`: the solid near the fixture, triangulated and merged into convex
pieces), friction ``mu`` at every contact, no gravity.

**The admittance law as a robot realises it.** ``v = v0 + c A w`` (body frame) is the quasi-static
balance of a damper ``B = (c A)^-1`` pulling the part toward the nominal twist: ``B (v0 - v) + w =
0``. B is applied by three velocity actuators on fixed tendons along B's eigenvectors ``u_k``
(force ``b_k (u_k . v0 - u_k . v)``), with tendon coefficients ``diag(R(theta), 1) u_k`` updated
before every step so that they act in the body frame. MuJoCo's implicit integration
(``implicitfast``) takes the actuators' velocity derivatives, which is what makes a damper whose
eigenvalues span six decades stable (an explicit loop that reads the wrench and commands
``v0 + c A w`` was not, in an independent model). The joints carry a small inertia (``armature``,
a fraction of B's diagonal) and the part almost none, so the motion is quasi-static.
Eigenvalues of ``A_normalized`` below ``min_eig`` of the trace are raised to it (a rigid axis
would otherwise need contact forces beyond what soft contacts can give without sinking in).

Many trials share one model (``batch`` parts, which do not collide with each other), so one
``mj_step`` advances them all. The contact wrench on each part is read back
(``mj_contactForce``) and the law's residual ``|v - v0 - c A w| / |v0|`` is reported.

A trial ends as ``success`` (the part's lowest point at the cut-off above the fixture's bottom,
inside the fixture: :func:`admsel.simulate.seated`), ``missed`` (at that depth beside the fixture),
``no_progress`` (the body origin has not descended by ``progress`` within ``window`` seconds: a jam
or a wedge; soft contacts creep instead of locking), ``tilted`` (beyond 30 degrees) or
``timeout``.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from admsel.enumerate import fixture_solid, problem_of
from admsel.errors import MissingExtra, UsageError
from admsel.geometry import rot
from admsel.history import Recorder
from admsel.initial import InitialSet, start_poses
from admsel.simulate import seated_each
from admsel.spec import Enumeration, Spec
from admsel.tolerances import at

OUTCOMES = ("success", "missed", "no_progress", "tilted", "timeout")
AVG = 20  # steps over which the law's residual is taken (5 ms at the default step)
SLIDE_TOL = 1e-6  # an eigen-twist whose rotation is below this (unit twist) is a slide, not a far hinge


class MujocoUnavailable(MissingExtra):
    """MuJoCo is not installed."""


def mujoco_module():
    """The mujoco package.

    Raises:
        MujocoUnavailable: it is not installed.
    """
    try:
        import mujoco
    except ImportError:
        raise MujocoUnavailable("MuJoCo is not installed (pip install 'admsel[mujoco]')") from None
    return mujoco


@dataclass(frozen=True)
class MujocoSettings:
    """What the MuJoCo scene and loop use; each chosen so that the outcomes do not depend on it (README).

    The defaults are those of ``admsel simulate --engine mujoco``; docs/device.md shows how the
    outcomes move when each is changed. Lengths are in the spec's length unit.

    Attributes:
        timestep: integration step (s), the part moving at ``|v0| = 1`` per second.
        solref: contact time constant (s, at least two steps) and damping ratio.
        solimp: contact impedance: its value at zero and full penetration, and the penetration width.
        impratio: frictional to normal constraint impedance (elliptic cones: larger follows Coulomb
            more closely).
        cone: friction cone: ``elliptic`` or ``pyramidal``.
        scale: c in ``A = c A_normalized`` (the A of eq. (1) from the solve's trace-1 one).
        min_eig: eigenvalues of A_normalized below this fraction of its trace are raised to it (0.01
            changed the peg's insertion optimum enough to tilt 30 of 100 trials in both engines: the
            rotational stiffness is its point).
        armature: joint inertia, as a fraction of the joint's damping: the time constant of every
            direction (s).
        margin: contact margin (must stay well below the clearance).
        thickness: extrusion of the polygons along z.
        batch: trials per model (parts that do not collide with each other, stepped together).
        max_time: simulated time of a trial before it ends as ``timeout`` (s).
        window: a trial ends as ``no_progress`` when its body origin has not descended by
            ``progress`` within this time (s).
        progress: the descent that counts as progress within ``window``.
        v0: the nominal twist ``[vx, vy, omega]`` (set from the spec).
    """

    timestep: float = 2.5e-4
    solref: tuple[float, float] = (5e-4, 1.0)
    solimp: tuple[float, float, float] = (0.95, 0.99, 0.001)
    impratio: float = 10.0
    cone: str = "elliptic"
    scale: float = 1.0
    min_eig: float = 1e-4
    armature: float = 1e-4
    margin: float = 0.0
    thickness: float = 1.0
    batch: int = 100
    max_time: float = 20.0
    window: float = 0.5
    progress: float = 1e-3
    v0: tuple[float, float, float] = (0.0, -1.0, 0.0)

    def as_dict(self) -> dict:
        """The report's ``settings`` (tuples as lists).

        Returns:
            Every field by name.
        """
        return {k: (list(v) if isinstance(v, tuple) else v) for k, v in asdict(self).items()}


def _convex(poly) -> bool:
    return abs(poly.convex_hull.area - poly.area) <= 1e-9 * max(poly.area, 1e-12)


def fixture_pieces(spec: Spec) -> list[np.ndarray]:
    """Convex polygons (world, counter-clockwise) whose union is the fixture solid near the fixture.

    The solid (:func:`admsel.enumerate.fixture_solid`, the region on the right of the edge chain)
    clipped to the fixture's bounding box padded by the part's size, triangulated (constrained
    Delaunay) and merged greedily: two pieces that share an edge and whose union is convex become one.
    """
    import shapely

    pb = problem_of(spec, 5.0, spec.enumeration or Enumeration((-1e9, 1e9), 0.0))
    fv = np.array(list(spec.fixture_vertices.values()), float)
    pad = pb.scale
    box = shapely.box(*(fv.min(axis=0) - pad), *(fv.max(axis=0) + pad))
    region = fixture_solid(pb).intersection(box)
    pieces = [t for t in shapely.get_parts(shapely.constrained_delaunay_triangles(region)) if t.area > 1e-12]
    merged = True
    while merged:
        merged = False
        for i in range(len(pieces)):
            for j in range(i + 1, len(pieces)):
                if pieces[i].intersection(pieces[j]).length <= 1e-12:
                    continue
                u = shapely.union(pieces[i], pieces[j]).simplify(1e-12)
                if u.geom_type == "Polygon" and _convex(u):
                    pieces[i] = u
                    del pieces[j]
                    merged = True
                    break
            if merged:
                break
    out = []
    for p in pieces:
        xy = np.array(shapely.geometry.polygon.orient(p, 1.0).exterior.coords)[:-1]
        out.append(xy)
    return out


def _prism(xy: np.ndarray, half: float) -> str:
    pts = [f"{x:.12g} {y:.12g} {z:.12g}" for z in (-half, half) for x, y in xy]
    return " ".join(pts)


def damper(a: np.ndarray, settings: MujocoSettings) -> tuple[np.ndarray, np.ndarray]:
    """``(b, u)``: the eigenvalues and eigenvectors (columns) of ``B = (c A')^-1``, A' = A_normalized with
    its small eigenvalues raised to ``min_eig`` of the trace."""
    an = np.asarray(a, float) / np.trace(a)
    lam, vec = np.linalg.eigh(an)
    lam = np.maximum(lam, settings.min_eig)
    return 1.0 / (settings.scale * lam), vec


def effective_a(a: np.ndarray, settings: MujocoSettings) -> np.ndarray:
    """The admittance MuJoCo realises: ``c A'`` (see :func:`damper`)."""
    b, u = damper(a, settings)
    return u @ np.diag(1.0 / b) @ u.T


def joint_twists(a: np.ndarray, settings: MujocoSettings) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(e, d, g)``: the part's joints along B's eigen-twists, their damping and their constant force.

    Joint k moves the part by the body twist ``e_k = s_k u_k`` per unit joint velocity: a hinge
    about the point ``(-u_y / u_w, u_x / u_w)`` (``s_k = 1 / u_w``) where the eigen-twist ``u_k``
    rotates, a slide along it where it does not (``|u_w| <= SLIDE_TOL``; the rotation, below 1e-6
    of the twist, is then dropped rather than put on a hinge a million part lengths away). Then
    ``B (v0 - v)`` is, per joint, the damping
    ``d_k = s_k^2 b_k`` and the constant force ``g_k = s_k b_k (u_k . v0)``: diagonal, so the joints'
    inertia ``armature * d_k`` gives every direction the same time constant and MuJoCo's constraint
    solver sees the mass the damper acts on.
    """
    b, u = damper(a, settings)
    u = u.copy()
    hinge = np.abs(u[2]) > SLIDE_TOL
    u[2, ~hinge] = 0.0  # a twist that (almost) does not rotate is a slide: its rotation is dropped
    u[:2, ~hinge] /= np.linalg.norm(u[:2, ~hinge], axis=0)
    s = np.where(hinge, 1.0 / np.where(hinge, u[2], 1.0), 1.0)
    return u * s, s**2 * b, s * b * (u.T @ np.array(settings_v0(settings)))


def settings_v0(settings: MujocoSettings) -> tuple[float, float, float]:
    return settings.v0


def cut_off(spec: Spec) -> float:
    """How far above the fixture's bottom the part's lowest point counts as seated (a trial's success).

    The spec's ``enumeration.cut_off``, else 0.3.
    """
    return spec.enumeration.cut_off if spec.enumeration is not None else 0.3


def fixture_bottom(spec: Spec) -> float:
    """The fixture's lowest point (its smallest y)."""
    return float(np.array(list(spec.fixture_vertices.values()), float)[:, 1].min())


START_CHOICES = ("worst", "centre", "corner:K", "X,Y,THETA_DEG")


def initial_corners(spec: Spec, initial: InitialSet) -> np.ndarray:
    """The four corners of the initial set as poses ``(x, y, theta)``: K = 0..3 is (theta lo, lateral lo),
    (lo, hi), (hi, lo), (hi, hi)."""
    th, lat = np.meshgrid(initial.theta, initial.lateral, indexing="ij")
    return start_poses(spec, initial, th.ravel(), lat.ravel())


def export_start(spec: Spec, initial: InitialSet, start: str) -> np.ndarray:
    """The exported scene's start pose ``(x, y, theta)`` (``admsel export --start``).

    ``worst`` (the default of the export): the corner of the initial set (:func:`initial_corners`)
    whose feature points lie farthest from their mated locations (the largest error measure; the
    first such corner on a tie); ``centre``: the initial set's centre; ``corner:K``: corner K;
    ``X,Y,THETA_DEG``: that pose (world, body origin, theta in degrees).

    Raises:
        UsageError: anything else (one line, naming the choices).
    """
    text = str(start).strip()
    corners = initial_corners(spec, initial)
    if text == "worst":
        feats = spec.features()
        err = [np.max(np.linalg.norm(p[:2] + rot(p[2], feats) - feats, axis=1)) for p in corners]
        return corners[int(np.argmax(err))]
    if text == "centre":
        return start_poses(spec, initial, 0.5 * sum(initial.theta), 0.5 * sum(initial.lateral))
    if text.startswith("corner:") and text[7:] in ("0", "1", "2", "3"):
        return corners[int(text[7:])]
    parts = text.split(",")
    try:
        pose = np.array([float(v) for v in parts], float)
    except ValueError:
        pose = np.zeros(0)
    if pose.shape != (3,) or not np.all(np.isfinite(pose)):
        raise UsageError(f"start {start!r}: expected {', '.join(START_CHOICES[:-1])} (K in 0..3) or "
                         f"{START_CHOICES[-1]}")
    return np.array([pose[0], pose[1], math.radians(pose[2])])


def layer_z(i: int, settings: MujocoSettings) -> float:
    """The z of part ``i``'s layer where every part has its own fixture (three thicknesses apart)."""
    return 3.0 * settings.thickness * i


def _part_polygon(spec: Spec) -> np.ndarray:
    part = np.array([spec.part_vertices[k] for k in spec.part_order], float)
    return part[::-1] if spec.orientation() < 0 else part


def mjcf_head(name: str, mu: float, settings) -> list[str]:
    """The MJCF lines of a scene up to its ``<asset>`` tag: the options and the contact defaults (friction ``mu``).

    Args:
        name (str): the spec's name (the model's ``admsel-NAME``).
        mu (float): the friction coefficient of every contact.
        settings (MujocoSettings): the timestep, cone, impratio, solref, solimp and margin.

    Returns:
        The lines, the ``<asset>`` tag last.
    """
    fr = f"{mu:.12g} 0.005 0.0001"
    return [f"<mujoco model=\"admsel-{name}\">",
            f"  <option timestep=\"{settings.timestep:.12g}\" gravity=\"0 0 0\" integrator=\"implicitfast\" "
            f"cone=\"{settings.cone}\" impratio=\"{settings.impratio:.12g}\"/>",
            "  <default>",
            f"    <geom solref=\"{settings.solref[0]:.12g} {settings.solref[1]:.12g}\" "
            f"solimp=\"{' '.join(f'{x:.12g}' for x in settings.solimp)}\" margin=\"{settings.margin:.12g}\" "
            f"friction=\"{fr}\" condim=\"3\"/>",
            "  </default>",
            "  <asset>"]


def mjcf(spec: Spec, a: np.ndarray, mu: float, settings: MujocoSettings = MujocoSettings(), n_parts: int = 1,
         start: np.ndarray | None = None, geometries: list[Spec] | None = None) -> str:
    """The MJCF scene: the fixture pieces and ``n_parts`` copies of the part on joints along B's eigen-twists.

    Part ``i`` (body ``part{i}``) has joints ``j{i}_{k}`` (:func:`joint_twists`) with damping ``d_k``,
    inertia ``armature * d_k`` and a motor ``m{i}_{k}`` whose control is the constant force ``g_k``.
    The joints stay B's eigen-twists in the body frame only near zero: the loop moves the body to its
    new pose and resets the joints after every step (docs/device.md, the control loop). ``start``
    (x, y, theta): place part 0 there and add a keyframe ``start`` with the motors' controls and the
    nominal twist, for a scene that runs on its own, and the custom numerics the loop's stop test
    reads: ``part_xy`` (the part's polygon, body frame, x y pairs), ``bottom``
    (:func:`fixture_bottom`) and ``cut_off`` (:func:`cut_off`). ``geometries`` (one spec per part,
    ``simulate --tolerances``): part ``i`` and its own copy of the fixture (``fixture{i}_{k}``) are
    that spec's, in a layer of their own at ``z =`` :func:`layer_z` (a part touches only its fixture).
    """
    half = 0.5 * settings.thickness
    part = _part_polygon(spec)
    st = dataclasses_replace(settings, v0=tuple(spec.v0))
    e, d, _ = joint_twists(a, st)
    lines = mjcf_head(spec.name, mu, settings) + [f"    <mesh name=\"part\" vertex=\"{_prism(part, half)}\"/>"]
    if geometries is None:
        pieces = fixture_pieces(spec)
        lines += [f"    <mesh name=\"fixture{k}\" vertex=\"{_prism(p, half)}\"/>" for k, p in enumerate(pieces)]
        lines += ["  </asset>", "  <worldbody>"]
        lines += [f"    <geom name=\"fixture{k}\" type=\"mesh\" mesh=\"fixture{k}\" contype=\"0\" conaffinity=\"1\"/>"
                  for k in range(len(pieces))]
    else:
        if len(geometries) != n_parts:
            raise ValueError(f"geometries: {len(geometries)} for {n_parts} parts")
        each = [fixture_pieces(g) for g in geometries]
        lines += [f"    <mesh name=\"part{i}\" vertex=\"{_prism(_part_polygon(g), half)}\"/>"
                  for i, g in enumerate(geometries)]
        lines += [f"    <mesh name=\"fixture{i}_{k}\" vertex=\"{_prism(p, half)}\"/>"
                  for i, pieces in enumerate(each) for k, p in enumerate(pieces)]
        lines += ["  </asset>", "  <worldbody>"]
        lines += [f"    <geom name=\"fixture{i}_{k}\" type=\"mesh\" mesh=\"fixture{i}_{k}\" "
                  f"pos=\"0 0 {layer_z(i, settings):.12g}\" contype=\"0\" conaffinity=\"1\"/>"
                  for i, pieces in enumerate(each) for k in range(len(pieces))]
    for i in range(n_parts):
        if start is not None and i == 0:
            x, y, th = (float(v) for v in start)
            lines.append(f"    <body name=\"part{i}\" pos=\"{x:.12g} {y:.12g} 0\" "
                         f"quat=\"{math.cos(th / 2):.12g} 0 0 {math.sin(th / 2):.12g}\">")
        else:
            lines.append(f"    <body name=\"part{i}\">")
        for k in range(3):
            common = f"name=\"j{i}_{k}\" damping=\"{d[k]:.12g}\" armature=\"{settings.armature * d[k]:.12g}\""
            if e[2, k] != 0.0:  # a hinge about the point where the eigen-twist rotates (joint_twists decides)
                px, py = -e[1, k] / e[2, k], e[0, k] / e[2, k]
                lines.append(f"      <joint {common} type=\"hinge\" axis=\"0 0 1\" pos=\"{px:.12g} {py:.12g} 0\"/>")
            else:
                lines.append(f"      <joint {common} type=\"slide\" axis=\"{e[0, k]:.12g} {e[1, k]:.12g} 0\"/>")
        mesh = "part" if geometries is None else f"part{i}"
        lines += [f"      <geom name=\"part{i}\" type=\"mesh\" mesh=\"{mesh}\" mass=\"1e-9\""
                  " contype=\"1\" conaffinity=\"0\"/>",
                  "    </body>"]
    lines += ["  </worldbody>", "  <actuator>"]
    for i in range(n_parts):
        for k in range(3):
            lines.append(f"    <motor name=\"m{i}_{k}\" joint=\"j{i}_{k}\"/>")
    lines.append("  </actuator>")
    if start is not None:
        lines += ["  <custom>",
                  f"    <numeric name=\"part_xy\" data=\"{' '.join(f'{x:.12g}' for x in part.ravel())}\"/>",
                  f"    <numeric name=\"bottom\" data=\"{fixture_bottom(spec):.12g}\"/>",
                  f"    <numeric name=\"cut_off\" data=\"{cut_off(spec):.12g}\"/>",
                  "  </custom>"]
        _, _, g = joint_twists(a, st)
        qvel = np.linalg.solve(e, np.array(spec.v0, float))
        lines += ["  <keyframe>",
                  f"    <key name=\"start\" qvel=\"{' '.join(f'{x:.12g}' for x in np.tile(qvel, n_parts))}\" "
                  f"ctrl=\"{' '.join(f'{x:.12g}' for x in np.tile(g, n_parts))}\"/>",
                  "  </keyframe>"]
    lines.append("</mujoco>")
    return "\n".join(lines) + "\n"


def dataclasses_replace(settings: MujocoSettings, **kw) -> MujocoSettings:
    import dataclasses

    return dataclasses.replace(settings, **kw)


class _Batch:
    """One MuJoCo model with ``n`` parts, and the bookkeeping of the loop."""

    def __init__(self, spec: Spec, a: np.ndarray, mu: float, settings: MujocoSettings, poses: np.ndarray,
                 geometries: list[Spec] | None = None):
        mj = mujoco_module()
        settings = dataclasses_replace(settings, v0=tuple(spec.v0))
        self.mj, self.spec, self.settings = mj, spec, settings
        self.n = len(poses)
        self.model = mj.MjModel.from_xml_string(mjcf(spec, a, mu, settings, self.n, geometries=geometries))
        self.z = (np.zeros(self.n) if geometries is None else
                  np.array([layer_z(i, settings) for i in range(self.n)]))  # each part's layer
        self.data = mj.MjData(self.model)
        self.e, self.d, self.g = joint_twists(a, settings)
        self.e_inv_t = np.linalg.inv(self.e).T  # generalized joint forces -> body wrench
        self.a_eff = effective_a(a, settings)
        self.v0 = np.array(spec.v0, float)
        m = self.model
        self.body = np.array([m.body(f"part{i}").id for i in range(self.n)])
        self.vadr = np.array([[m.jnt_dofadr[m.joint(f"j{i}_{k}").id] for k in range(3)] for i in range(self.n)])
        self.qadr = np.array([[m.jnt_qposadr[m.joint(f"j{i}_{k}").id] for k in range(3)] for i in range(self.n)])
        self.part_geom = np.array([m.geom(f"part{i}").id for i in range(self.n)])
        self.pose = np.array(poses, float).copy()
        self._place()
        self.data.qvel[self.vadr] = np.linalg.solve(self.e, self.v0)  # start at the nominal twist
        self.data.ctrl[:] = np.tile(self.g, self.n)
        self.active = np.ones(self.n, bool)
        mj.mj_forward(self.model, self.data)

    def _place(self) -> None:
        self.model.body_pos[self.body, 0] = self.pose[:, 0]
        self.model.body_pos[self.body, 1] = self.pose[:, 1]
        self.model.body_pos[self.body, 2] = self.z
        half = 0.5 * self.pose[:, 2]
        self.model.body_quat[self.body] = np.stack([np.cos(half), np.zeros(self.n), np.zeros(self.n), np.sin(half)], 1)
        self.data.qpos[self.qadr] = 0.0

    def step(self) -> None:
        self.mj.mj_step(self.model, self.data)
        self.mj.mj_kinematics(self.model, self.data)
        xm = self.data.xmat[self.body]
        self.pose = np.stack([self.data.xpos[self.body, 0], self.data.xpos[self.body, 1],
                              np.arctan2(xm[:, 3], xm[:, 0])], axis=1)
        self._place()

    def poses(self) -> np.ndarray:
        return self.pose.copy()

    def body_twists(self) -> np.ndarray:
        return self.data.qvel[self.vadr] @ self.e.T

    def wrenches(self) -> np.ndarray:
        """The contact wrench on each part about its body origin, body frame (from qfrc_constraint)."""
        return self.data.qfrc_constraint[self.vadr] @ self.e_inv_t.T

    def contact_counts(self) -> np.ndarray:
        """The contact points on each part."""
        geom = self.data.contact.geom[:self.data.ncon].ravel()
        return np.array([np.sum(geom == g) for g in self.part_geom], int)

    def retire(self, i: int) -> None:
        """Move a finished part far away, at rest, so that it touches nothing."""
        self.active[i] = False
        self.pose[i] = (1e3 + 10.0 * i, 1e3, 0.0)
        self._place()
        self.data.qvel[self.vadr[i]] = 0.0
        self.data.ctrl[3 * i:3 * i + 3] = 0.0


def simulate_mujoco(spec: Spec, a: np.ndarray, mu: float, poses: np.ndarray,
                    settings: MujocoSettings = MujocoSettings(),
                    depth_cut: float | None = None, record: int = 3, history=None, geometry=None) -> dict:
    """Run the insertions that start at ``poses`` (trials x 3) in MuJoCo; outcomes and law residuals.

    Returns the keys of :func:`admsel.simulate.simulate` that apply (``success_rate``, ``failures``,
    ``outcomes``, ``max_tilt_deg``, ``trajectories``) and ``law_residual`` (percentiles of
    ``|v - v0 - c A' w| / |v0|``, the law MuJoCo realises, with v and w averaged over AVG steps during
    which the part stays in contact; every 200 steps), ``settings``. ``history`` (trial indices): also
    record those trials every 20 steps and at their end, returned under ``history``
    (:class:`admsel.history.History`, at the simulated time; not a report key). ``geometry`` (one tuple
    of ``(dx, dy)`` offsets per ``tolerances`` entry, per trial): each trial at its own geometry of the
    spec's tolerance box (:func:`admsel.tolerances.at`), the part with its own fixture in a layer of
    its own (:func:`mjcf`).
    """
    depth_cut = cut_off(spec) if depth_cut is None else depth_cut
    n = len(poses)
    specs = None if geometry is None else [at(spec, o) for o in geometry]
    if specs is not None and len(specs) != n:
        raise ValueError(f"geometry: {len(specs)} geometries for {n} trials")
    body = np.array([[g.part_vertices[k] for k in g.part_order] for g in specs or [spec]], float)  # (1 or n, V, 2)
    bottom = np.array([fixture_bottom(g) for g in specs or [spec]])
    outcome = np.full(n, "", dtype=object)
    max_tilt = np.abs(poses[:, 2]).copy()
    traj: list[list] = [[p.tolist()] for p in poses[:record]]
    residuals: list[np.ndarray] = []
    st = settings
    steps = int(round(st.max_time / st.timestep))
    window = int(round(st.window / st.timestep))
    rec = Recorder(n, history) if history is not None else None
    for lo in range(0, n, st.batch):
        idx = np.arange(lo, min(n, lo + st.batch))
        bt = _Batch(spec, a, mu, st, poses[idx], None if specs is None else specs[lo:lo + idx.size])
        geo_of = np.zeros(idx.size, int) if specs is None else idx  # each trial's row of body and bottom
        best = poses[idx, 1].copy()
        since = np.zeros(idx.size, int)
        kept = [j for j, gi in enumerate(idx) if gi < record]
        if rec is not None:
            rec.add(idx, 0.0, poses[idx], bt.contact_counts(), np.zeros(idx.size))
        for k in range(steps):
            bt.step()
            q = bt.poses()
            live = np.flatnonzero(bt.active)
            if live.size == 0:
                break
            max_tilt[idx[live]] = np.maximum(max_tilt[idx[live]], np.abs(q[live, 2]))
            world = q[live, None, :2] + rot(q[live, 2][:, None], body[geo_of[live]])
            low = world[..., 1].min(axis=1)
            improved = q[live, 1] < best[live] - st.progress
            best[live] = np.where(improved, q[live, 1], best[live])
            since[live] = np.where(improved, 0, since[live] + 1)
            if k % 200 < AVG:  # the law on averages over AVG steps (the inertial term averages out)
                w = bt.wrenches()
                if k % 200 == 0:
                    acc_w, acc_v, inside = np.zeros((bt.n, 3)), np.zeros((bt.n, 3)), bt.active.copy()
                acc_w += w
                acc_v += bt.body_twists()
                inside &= np.linalg.norm(w, axis=1) > 0
                if k % 200 == AVG - 1 and inside.any():
                    vm, wm = acc_v[inside] / AVG, acc_w[inside] / AVG
                    residuals.append(np.linalg.norm(vm - bt.v0 - wm @ bt.a_eff.T, axis=1) / np.linalg.norm(bt.v0))
            if k % 20 == 19:
                for j in kept:
                    if bt.active[j]:
                        traj[idx[j]].append(q[j].tolist())
            deep = low <= bottom[geo_of[live]] + depth_cut
            ok = deep.copy()
            if deep.any():
                ok[deep] = seated_each(spec, specs, idx[live[deep]], world[deep], depth_cut)
            tilted = ~deep & (np.abs(q[live, 2]) > math.radians(30))
            stuck = ~deep & ~tilted & (since[live] > window)
            if rec is not None:  # every 20 steps, and where a trial ends
                rows = live[np.arange(live.size) if k % 20 == 19 else np.flatnonzero(deep | tilted | stuck)]
                if rows.size:
                    rec.add(idx[rows], (k + 1) * st.timestep, q[rows], bt.contact_counts()[rows],
                            np.linalg.norm(bt.wrenches()[rows, :2], axis=1))
            for mask, name in ((ok, "success"), (deep & ~ok, "missed"), (tilted, "tilted"), (stuck, "no_progress")):
                for i in live[mask]:
                    outcome[idx[i]] = name
                    if idx[i] < record:
                        traj[idx[i]].append(q[i].tolist())
                    bt.retire(i)
        outcome[idx[outcome[idx] == ""]] = "timeout"
    counts = {o: int(np.sum(outcome == o)) for o in OUTCOMES}
    res = np.concatenate(residuals) if residuals else np.zeros(1)
    return {"engine": "mujoco", "trials": n, "mu": mu, "success_rate": counts["success"] / n,
            "failures": {k: v for k, v in counts.items() if k != "success" and v},
            "max_tilt_deg": float(np.degrees(max_tilt.max())), "outcomes": outcome.tolist(),
            "trajectories": traj, "settings": settings.as_dict(),
            "law_residual": {"samples": int(res.size), **{f"p{q}": float(np.percentile(res, q)) for q in (50, 90, 99)},
                             "max": float(res.max())},
            **({"history": rec.done(outcome, "mujoco")} if rec is not None else {})}
