"""From a matrix to a device: the compliance centre of an admittance and the contact forces it causes.

**Every planar admittance is a remote-centre compliance** (Whitney 1982). ``A`` maps a wrench
about the body origin to the twist of the body origin. Moving the reference point to ``p`` (body
frame) maps twists by ``v_p = T v`` with ``T = [[1, 0, -p_y], [0, 1, p_x], [0, 0, 1]]`` (the
velocity of the point p) and wrenches by ``w = T^T w_p`` (the power ``w . v`` is the same), so
``v_p = A_p w_p`` with ``A_p = T A T^T`` (:func:`transfer`). Its coupling entries are
``A_p[0, 2] = A13 - p_y A33`` and ``A_p[1, 2] = A23 + p_x A33``; both vanish exactly at the
compliance centre ``p = (-A23 / A33, A13 / A33)``. There a force through p only translates the
part and a moment only turns it about p. The remaining 2 x 2 translational block diagonalises by
a rotation: so every A is a centre, the angle of its principal axes, two translational compliances
and one rotational compliance (:class:`ComplianceCenter`, :func:`rcc`, which builds A back).

**Forces.** The conditions fix only the shape of A; its scale sets the forces: with ``A = c A_n``
the motion is the same and every contact wrench is ``w = A^-1 (v - v0) = (|v0| / c) w_n`` with
``w_n`` that of ``A_n`` at unit nominal speed. So a force limit ``F_max`` at speed ``|v0|`` asks for
``c >= |v0| max|f_n| / F_max`` (:func:`force_scale`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


from admsel.exact import one_point_modes, sample_axis, two_point_modes
from admsel.geometry import two_point_samples, wrenches
from admsel.initial import motion_axes
from admsel.units import normalized, scaled_normalized

def transfer_matrix(p) -> np.ndarray:
    """``T`` with ``v_p = T v``: the twist of the body origin to the twist of the body point ``p``."""
    px, py = float(p[0]), float(p[1])
    return np.array([[1.0, 0.0, -py], [0.0, 1.0, px], [0.0, 0.0, 1.0]])


def transfer(a: np.ndarray, p) -> np.ndarray:
    """``A_p = T A T^T``: the admittance with wrench and twist about the body point ``p``."""
    t = transfer_matrix(p)
    return t @ np.asarray(a, float) @ t.T


@dataclass(frozen=True)
class ComplianceCenter:
    """An admittance read as a remote-centre compliance (:func:`compliance_center`; :func:`rcc` builds A back).

    About the centre and in its principal axes, ``A_p = T A T^T`` (:func:`transfer`) is ``diag`` of
    the three compliances. ``admsel.ComplianceCentre`` is the same class (the first API's spelling).

    Attributes:
        point: the compliance centre ``p = (-A23 / A33, A13 / A33)``, in the body frame (the part's
            length unit).
        axes_deg: the angle of the first principal translational axis from the body x axis, in
            degrees, in (-90, 90].
        compliances: the translational compliances along the first and second axis (first >= second)
            and the rotational one, all about the centre (in the units of A).
    """

    point: tuple[float, float]
    axes_deg: float
    compliances: tuple[float, float, float]

    def as_dict(self) -> dict:
        """The report's ``compliance_center`` keys of the centre itself.

        Returns:
            ``point``, ``axes_deg`` and ``compliances``, as plain lists and floats.
        """
        return {"point": list(self.point), "axes_deg": self.axes_deg, "compliances": list(self.compliances)}


def compliance_center(a: np.ndarray) -> ComplianceCenter:
    """The compliance centre, principal axes and compliances of a planar SPD admittance.

    ``admsel.compliance_centre`` is the same function (the first API's spelling).

    Args:
        a: the admittance A of eq. (1) (3x3 SPD; wrench and twist about the body origin, body frame).

    Returns:
        The remote-centre compliance; its scale is that of ``a``.
    """
    a = np.asarray(a, float)
    p = (-a[1, 2] / a[2, 2], a[0, 2] / a[2, 2])
    ap = transfer(a, p)
    lam, vec = np.linalg.eigh(ap[:2, :2])
    first = vec[:, 1]  # the larger compliance's axis
    ang = math.degrees(math.atan2(first[1], first[0]))
    ang = ang - 180.0 if ang > 90.0 else (ang + 180.0 if ang <= -90.0 else ang)
    return ComplianceCenter((float(p[0]), float(p[1])), float(ang), (float(lam[1]), float(lam[0]), float(ap[2, 2])))


def rcc(centre: ComplianceCenter) -> np.ndarray:
    """The admittance about the body origin of a remote-centre compliance (the inverse of :func:`compliance_center`).

    ``A = T^-1 A_p T^-T`` with ``A_p`` the compliances in the principal axes about the centre.

    Args:
        centre: the centre, principal axes and compliances.

    Returns:
        The 3x3 SPD admittance A of eq. (1), about the body origin.
    """
    c, s = math.cos(math.radians(centre.axes_deg)), math.sin(math.radians(centre.axes_deg))
    r = np.array([[c, -s], [s, c]])
    ap = np.zeros((3, 3))
    ap[:2, :2] = r @ np.diag(centre.compliances[:2]) @ r.T
    ap[2, 2] = centre.compliances[2]
    t_inv = np.linalg.inv(transfer_matrix(centre.point))
    return t_inv @ ap @ t_inv.T


def centre_reading(spec, centre: ComplianceCenter) -> dict:
    """Where the centre lies relative to the part: ``below_tip`` (height of the part's lowest point
    at the mated pose minus the centre's, against the direction of insertion) and ``lateral`` (offset
    from the body origin along the lateral axis), both in the part's length unit."""
    m, lat = motion_axes(spec)
    body = np.array([spec.part_vertices[k] for k in spec.part_order], float)
    tip = float(np.min(-(body @ m)))
    p = np.array(centre.point)
    return {"below_tip": tip - float(-(p @ m)), "lateral": float(p @ lat)}


def summary_line(spec, centre: ComplianceCenter) -> str:
    """``remote-centre compliance 0.40 below the tip, on the axis; axes 0.0 deg; compliances ...``."""
    rd = centre_reading(spec, centre)
    return summary_line_from(rd["below_tip"], rd["lateral"], centre)


def summary_line_from(below_tip: float, lateral: float, centre: ComplianceCenter) -> str:
    """:func:`summary_line` from a report's ``below_tip`` and ``lateral``."""
    where = f"{below_tip:.3g} below the tip" if below_tip >= 0 else f"{-below_tip:.3g} above the tip"
    side = "on the axis" if abs(lateral) < 5e-4 else f"{lateral:+.3g} off the axis"
    c = centre.compliances

    def r(x: float) -> float:  # no "8.53e-14 deg"
        return 0.0 if abs(x) < 1e-9 else x

    return (f"remote-centre compliance {where}, {side} (point ({r(centre.point[0]):.4g}, {r(centre.point[1]):.4g}));"
            f" axes {r(centre.axes_deg):.3g} deg; compliances {c[0]:.3g}, {c[1]:.3g} (translation), {c[2]:.3g} "
            "(rotation)")


def centre_dict(spec, a: np.ndarray) -> dict:
    """The report's ``compliance_center``: point, axes_deg, compliances, below_tip, lateral."""
    c = compliance_center(a)
    return {**c.as_dict(), **centre_reading(spec, c)}


def _wrench(a: np.ndarray, v0: np.ndarray, v: np.ndarray) -> np.ndarray:
    """The contact wrench ``w = A^-1 (v - v0)`` of motions ``v`` (``v = 0``: a jam, ``w = -A^-1 v0``)."""
    return np.linalg.solve(a, (v - v0).reshape(-1, 3).T).T.reshape(v.shape)


def state_forces(spec, a: np.ndarray, mu: float, model: str = "rigid", n_theta: int = 21, n_delta: int = 21,
                 n_mu: int = 6) -> list[dict]:
    """Per state, the largest contact force and moment (about the body origin) over its box and mu in [0, mu].

    The admittance is taken as given (pass the trace-1 ``A_normalized`` and ``|v0| = 1`` for the
    report's per-unit figures). Every consistent motion of the model counts (:mod:`admsel.exact`:
    ``rigid``: sliding, sticking, jams; ``sliding``: the sliding motions); a jam's wrench is
    ``-A^-1 v0``. Two-point states are sampled along their curve where both contacts fix the pose,
    else over their box.
    """
    v0 = np.array(spec.v0, float)
    mus = sample_axis(0.0, mu, n_mu)
    out = []
    for st in spec.states:
        if len(st.contacts) == 1:
            con = spec.contact(st, st.contacts[0])
            th, de, m = np.meshgrid(sample_axis(*st.theta, n_theta), sample_axis(*st.contacts[0].delta, n_delta), mus,
                                    indexing="ij")
            wn, wt, _ = wrenches(con, th, de)
            modes = one_point_modes(a, v0, wn, wt, m, stick=model == "rigid")
            where = (th, [de], [m])
        else:
            c1, c2 = (spec.contact(st, c) for c in st.contacts)
            th, (g1, g2), (m1, m2), (wn1, wt1), (wn2, wt2) = two_point_samples(
                c1, c2, sample_axis(*st.theta, n_theta * n_delta), mus)
            modes = two_point_modes(a, v0, wn1, wt1, wn2, wt2, m1, m2, sliding_only=model != "rigid")
            where = (th, [g1, g2], [m1, m2])
        f_max = np.zeros(th.shape)
        m_max = np.zeros(th.shape)
        for _, ok, v in modes:
            if not ok.any():
                continue
            w = _wrench(a, v0, np.broadcast_to(v, th.shape + (3,)))
            f_max = np.where(ok, np.maximum(f_max, np.hypot(w[..., 0], w[..., 1])), f_max)
            m_max = np.where(ok, np.maximum(m_max, np.abs(w[..., 2])), m_max)
        k = np.unravel_index(int(np.argmax(f_max)), th.shape)
        out.append({"state": st.name, "max_force": float(f_max.max()), "max_moment": float(m_max.max()),
                    "at": {"theta_deg": float(np.degrees(where[0][k])), "delta": [float(x[k]) for x in where[1]],
                           "mu": [float(x[k]) for x in where[2]]}})
    return out


def force_scale(spec, a: np.ndarray, mu: float, model: str = "rigid") -> dict:
    """The report's ``force_scale``: per-state and overall largest forces of ``A_normalized`` at unit speed.

    With ``A = c A_normalized`` and nominal speed ``|v0|`` every wrench is ``|v0| / c`` times these
    (the motion does not depend on c), so ``c >= |v0| max_force / F_max`` keeps every contact force
    at or below ``F_max``.
    """
    an = normalized(a, spec.length_scale)
    v0n = np.array(spec.v0, float) / np.linalg.norm(spec.v0[:2])
    unit = dataclasses_replace_v0(spec, tuple(v0n))
    per = state_forces(unit, an, mu, model)
    return {"per": "A_normalized (trace 1) at unit nominal speed |v0| = 1; forces about the body origin",
            "model": model, "states": per, "max_force": max((s["max_force"] for s in per), default=0.0),
            "max_moment": max((s["max_moment"] for s in per), default=0.0),
            "formula": "A = c A_normalized keeps every contact force at or below F_max at speed |v0| "
                       "if c >= |v0| * max_force / F_max"}


CONDITION_WARNING = 1000.0
"""Above this condition number of A_normalized a solve warns: stiffness ratios a device can hardly realise."""


def condition_number(a: np.ndarray) -> float:
    """``lambda_max / lambda_min`` of a symmetric positive definite A (scale-free; ``inf`` if not positive definite).

    Args:
        a: the admittance (3x3 symmetric).

    Returns:
        The condition number (>= 1).
    """
    lam = np.linalg.eigvalsh(np.asarray(a, float))
    return float(lam[-1] / lam[0]) if lam[0] > 0 else float("inf")


def limit_warnings(cond: float, force: float, device) -> list[str]:
    """Warnings on the device figures of a solution: a condition number above :data:`CONDITION_WARNING`
    (naming the flag that bounds it), and a ``force_scale`` above the force limit (motions not certified).

    Args:
        cond: the condition number of A_normalized.
        force: ``force_scale.max_force``.
        device (admsel.spec.Device): the limits solved with.
    """
    out = []
    if cond > CONDITION_WARNING:
        out.append(f"A_normalized has condition number {cond:.3g} (above {CONDITION_WARNING:g}): stiffness ratios a "
                   "device can hardly realise; --max-condition C (or device.max_condition) bounds it")
    f_max = device.limits().get("max_force")
    if f_max is not None and force > f_max:
        out.append(f"force_scale.max_force {force:.4g} exceeds the force limit {f_max:g} in motions the guarantee "
                   "does not certify (a reverse sliding or a stick that it leaves consistent); the certified "
                   "sliding stays within it")
    return out


def dataclasses_replace_v0(spec, v0: tuple):
    import dataclasses

    return dataclasses.replace(spec, v0=v0)


def rigid_axes(a: np.ndarray, epsilon_diag: float, min_eigenvalue: float = 0.0,
               length_scale: float = 1.0) -> list[str]:
    """Warnings for eigenvalues of the trace-1 scaled admittance A_s at their lower bound: the axis is rigid.

    ``A_s = L L^T`` with ``diag(L) >= epsilon_diag`` lets an eigenvalue fall to about
    ``epsilon_diag^2``; one within 10 times that (and no ``min_eigenvalue`` floor set) is taken to
    sit at the bound: the optimum wants that axis as stiff as the parametrisation allows. The axis
    is a scaled twist ``[vx/L, vy/L, omega]`` (:mod:`admsel.units`; for L = 1 ``[vx, vy, omega]``).
    """
    if min_eigenvalue > 0:
        return []
    an = scaled_normalized(a, length_scale)
    unit = length_scale == 1.0
    name, axis_name = ("A_normalized", "[vx, vy, omega]") if unit else ("A_scaled", "[vx/L, vy/L, omega]")
    lam, vec = np.linalg.eigh(an)
    out = []
    for i in np.flatnonzero(lam <= 10 * epsilon_diag**2):
        ax = [round(float(x), 3) + 0.0 for x in vec[:, i] * np.sign(vec[np.argmax(np.abs(vec[:, i])), i])]
        out.append(f"{name} has an eigenvalue at its lower bound ({lam[i]:.2e}, axis {axis_name} = "
                   f"[{ax[0]:+.3f}, {ax[1]:+.3f}, {ax[2]:+.3f}]): that axis is rigid, and the contact forces "
                   "along it are limited only by the part")
    return out


# The British spellings of the first API; the report key was always ``compliance_center``.
ComplianceCentre = ComplianceCenter
compliance_centre = compliance_center
