"""6x6 admittances for a part symmetric about its axis: a planar law lifted, and a remote-centre compliance.

Twists are ``[vx, vy, vz, wx, wy, wz]`` and wrenches ``[fx, fy, fz, mx, my, mz]`` about the body
origin (body frame), the insertion along -z. A planar twist ``[vx, vy, omega]`` (insertion along -y,
omega counter-clockwise) lives in a section plane of the part:

* the x-z plane: planar (x, y) is (x, z), and the planar counter-clockwise rotation is a rotation
  about -y (x turned toward z): ``(vx, vz, -wy)``;
* the y-z plane: planar (x, y) is (y, z), and the rotation is about +x: ``(vy, vz, wx)``.

Wrenches map the same way (``(fx, fz, -my)`` and ``(fy, fz, mx)``).
"""

from __future__ import annotations

import numpy as np

XZ = (0, 2, 4)  # the 6-D coordinates of the x-z section's (x, y, omega)
XZ_SIGN = np.array([1.0, 1.0, -1.0])
YZ = (1, 2, 3)  # the y-z section's
YZ_SIGN = np.array([1.0, 1.0, 1.0])


def section(plane: str) -> np.ndarray:
    """The 6x3 embedding of a section plane's coordinates: a planar twist ``t`` is the 6-D twist ``E t``.

    Args:
        plane (str): ``xz`` or ``yz``.

    Returns:
        E (6x3): one signed unit per column; ``E^T`` restricts a 6-D twist or wrench to the plane.

    Raises:
        ValueError: another plane.
    """
    if plane not in ("xz", "yz"):
        raise ValueError(f"plane {plane!r}: expected 'xz' or 'yz'")
    idx, sign = (XZ, XZ_SIGN) if plane == "xz" else (YZ, YZ_SIGN)
    e = np.zeros((6, 3))
    e[list(idx), [0, 1, 2]] = sign
    return e


def lift_planar(a: np.ndarray, yaw: float | None = None) -> np.ndarray:
    """The 6x6 admittance that is the planar law ``a`` in both section planes (x-z and y-z), plus a yaw compliance.

    Entry by entry, ``E_p^T A6 E_p = a`` for both planes p (:func:`section`): a wrench in one section
    plane moves the part, restricted to that plane, exactly as the planar law does. The two planes
    share the axial coordinate vz, so the lateral-axial coupling ``a[0, 1]`` and the rotational-axial
    ``a[1, 2]`` act in both: an axial force also moves the part along x and along y (along the
    diagonal, for the paper's A), which the planar law in one plane does not show. The entries that
    couple the two planes (vx with vy and wx, wy with vy and wx) are zero, and yaw is decoupled with
    compliance ``yaw`` (default ``a[2, 2]``: the planar rotational compliance, so the three rotations
    about the body origin are alike; a round peg's yaw is no error, a square peg's is corrected by
    the moments of its side contacts).

    A6 is symmetric; it is positive definite iff ``a`` is and ``d > 2 c^T M^-1 c`` with ``M`` the
    planar lateral-rotational block, ``c`` its coupling to the axial entry ``d = a[1, 1]`` (the
    shared axial coordinate is pulled on by both planes' couplings; the planar law needs only
    ``d > c^T M^-1 c``).

    Args:
        a (np.ndarray): the planar 3x3 SPD admittance (eq. (1): ``v = v0 + a w``, ``[vx, vy, omega]``).
        yaw (float | None): the yaw compliance (rotation about z per unit moment), > 0.

    Returns:
        The 6x6 SPD admittance.

    Raises:
        ValueError: ``a`` is not a symmetric positive definite 3x3, ``yaw`` is not positive, or the
            lift is not positive definite (the condition above fails).
    """
    a = np.asarray(a, float)
    if a.shape != (3, 3) or not np.allclose(a, a.T, rtol=1e-12, atol=0.0) or np.linalg.eigvalsh(a).min() <= 0:
        raise ValueError("expected a symmetric positive definite 3x3 planar admittance")
    a = 0.5 * (a + a.T)
    yaw = float(a[2, 2]) if yaw is None else float(yaw)
    if not yaw > 0:
        raise ValueError(f"yaw compliance {yaw}: expected a positive number")
    out = np.zeros((6, 6))
    for plane in ("xz", "yz"):
        e = section(plane)
        block = e @ a @ e.T
        mask = e @ np.ones((3, 3)) @ e.T != 0  # the plane's 3x3 entries (the shared vz, vz once)
        out[mask] = block[mask]
    out[5, 5] = yaw
    if np.linalg.eigvalsh(out).min() <= 0:
        m = a[np.ix_([0, 2], [0, 2])]
        c = a[[0, 2], 1]
        raise ValueError(f"the lift is not positive definite: the axial compliance {a[1, 1]:g} is at most twice "
                         f"c^T M^-1 c = {float(c @ np.linalg.solve(m, c)):g} (expected a[1, 1] > 2 c^T M^-1 c)")
    return out


def skew(p: np.ndarray) -> np.ndarray:
    """The cross-product matrix: ``skew(p) @ x == np.cross(p, x)``.

    Args:
        p (np.ndarray): a 3-vector.

    Returns:
        The 3x3 skew-symmetric matrix.
    """
    x, y, z = np.asarray(p, float)
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def rcc_spatial(lateral: float, rotational: float, axial: float, yaw: float, centre_z: float) -> np.ndarray:
    """The 6x6 admittance about the body origin of a remote-centre compliance on the part's axis.

    About the compliance centre ``c = (0, 0, centre_z)`` (body frame) the law is diagonal: a force
    there moves the centre by ``diag(lateral, lateral, axial) f`` and a moment turns the part by
    ``diag(rotational, rotational, yaw) m``. About the body origin, with ``S = skew(c)``: the wrench
    is ``(f, m_o)`` with ``m_c = m_o - S f``, the twist ``(v_o, w)`` with ``v_o = v_c + S w``, so
    ``A = T D T^T``, ``T = [[I, S], [0, I]]``, ``D = diag(lateral, lateral, axial, rotational,
    rotational, yaw)``: SPD by congruence. (A centre below the tip, ``centre_z`` below the part's
    lowest point, is the classical RCC's: a lateral force at the tip moves the tip without tilting.)

    Args:
        lateral (float): translation per unit force across the axis at the centre, > 0.
        rotational (float): rotation per unit moment about a lateral axis through the centre, > 0.
        axial (float): translation per unit force along the axis, > 0.
        yaw (float): rotation per unit moment about the axis, > 0.
        centre_z (float): the centre's height on the axis, body frame.

    Returns:
        The 6x6 SPD admittance.

    Raises:
        ValueError: a compliance that is not positive.
    """
    d = np.array([lateral, lateral, axial, rotational, rotational, yaw], float)
    if not np.all(d > 0):
        raise ValueError("expected positive lateral, rotational, axial and yaw compliances")
    t = np.eye(6)
    t[:3, 3:] = skew([0.0, 0.0, centre_z])
    return t @ np.diag(d) @ t.T
