"""The paper's conditions exactly as printed, where they differ from what admsel imposes.

Nothing here is used to build the NLP. These functions exist so that tests can show, for each
printed condition that admsel replaces, a case where the printed one fails (cannot hold, or holds
while error reduction does not) and the sound one holds. The printed eq. (13) is
:func:`admsel.mechanics.f2p_printed_eq13`.
"""

from __future__ import annotations

import numpy as np


def cond29_lhs(f_corners: np.ndarray) -> float:
    """Left side ``s0 / (sM + s0)`` of (29) from (27)-(28).

    Args:
        f_corners: shape (n_corners, 4): coefficients ``(f0, f1, f2, f3)`` of the cubic in delta
            (22) at each (friction, theta) extreme, for F0 and FM alike.
    """
    f = np.asarray(f_corners, float)
    s_m = float(np.max(np.abs(f[:, 1:])))
    s_0 = float(np.min(np.abs(f[:, 0])))
    return s_0 / (s_m + s_0)


def cond29(f_corners: np.ndarray, delta_m: float) -> bool:
    """Condition (29) as printed: ``s0 / (sM + s0) > delta_M``. Always false when ``delta_M >= 1``."""
    return cond29_lhs(f_corners) > delta_m


def p_i2_printed(b: float, theta_m: float) -> tuple[float, float]:
    """The printed bounds ``(p_i2^-, p_i2^+)`` of ``b cos(theta) sin(theta)`` (Section V-A1).

    ``min/max{0, b sin theta_M, b cos theta_M sin theta_M}``: valid for ``theta in [0, theta_M]``
    only; over ``[-theta_M, theta_M]`` the term reaches ``-|b| cos theta_M sin theta_M``.
    """
    vals = (0.0, b * np.sin(theta_m), b * np.cos(theta_m) * np.sin(theta_m))
    return min(vals), max(vals)


def cond56(mu_s: tuple[float, float], mu_max: tuple[float, float]) -> bool:
    """Condition (56) as printed for a negative definite Hessian: ``mu_si >= mu_Mi`` for both i."""
    return mu_s[0] >= mu_max[0] and mu_s[1] >= mu_max[1]
