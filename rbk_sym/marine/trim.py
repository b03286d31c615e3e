"""MSS ``otter.m``'s kinematics ``eta_dot = J(eta - eta_0) nu`` (``[model] kinematics``).

``eta_0 = [0, 0, G_35^-1 g_0(3:5), 0]`` is the trim where the springs hold a payload's weight
(:meth:`~rbk_sym.marine.restoring.Surface.trim`, at the attitude itself); roll and pitch enter
``J`` less it. ``otter.m`` moves its Otter so, and a vessel file that reproduces it says
``kinematics = "trim_shifted"``; the chapter's ``J(eta)`` is ``"exact"``, the default.
"""

from __future__ import annotations

from typing import Literal, get_args

import numpy as np

from rbk_sym.backend import Backend, Expr
from rbk_sym.marine.kinematics import J_euler, Rzyx, Tquat, Tzyx, Tzyx_inv, euler_from_R
from rbk_sym.marine.restoring import Submerged, Surface

__all__ = ["KINEMATICS", "J_trim_shifted", "check_kinematics"]

#: ``"exact"``: ``eta_dot = J(eta) nu``; ``"trim_shifted"``: ``J(eta - eta_0) nu``, MSS ``otter.m``
#: How eta_dot is formed: J(eta) nu, or MSS otter.m's J(eta - eta_0) nu
Kinematics = Literal["exact", "trim_shifted"]
KINEMATICS: tuple[Kinematics, ...] = get_args(Kinematics)


def check_kinematics(kinematics: Kinematics, rs: Submerged | Surface | None) -> None:
    """``ValueError`` naming ``model.kinematics`` unless it can be used with ``rs``.

    It must be one of :data:`KINEMATICS`; ``trim_shifted`` needs a surface payload and heave,
    roll and pitch springs that can be inverted (rows and columns 3 to 5 of ``G``; a
    non-finite ``G`` is left to the checks of the derived quantities).
    """
    if kinematics not in KINEMATICS:
        raise ValueError(
            f"model.kinematics: must be {' or '.join(KINEMATICS)} (got {kinematics!r})"
        )
    if kinematics == "exact":
        return
    if not isinstance(rs, Surface) or rs.payload is None:
        raise ValueError(
            'model.kinematics: "trim_shifted" needs [restoring] with payload_mass, as the trim '
            "eta_0 needs a surface payload"
        )
    G_35 = rs.G[2:5, 2:5]
    if np.all(np.isfinite(G_35)) and not np.linalg.cond(G_35) < 1e12:
        raise ValueError(
            'model.kinematics: "trim_shifted" needs heave, roll and pitch springs '
            "(rows and columns 3 to 5 of G invertible)"
        )


def J_trim_shifted(b: Backend, eta: Expr, R: Expr, rs: Surface, quaternion: bool) -> Expr:
    """``J(eta - eta_0)`` at the pose ``eta`` (6 Euler or 7 quaternion entries), ``R`` its rotation.

    With a quaternion the same motion: ``p_dot = R(Theta_s) nu1``, ``q_dot = T(q) T^-1(Theta)
    T(Theta_s) nu2``, ``Theta_s`` the shifted angles (singular, as ``otter.m`` is, where
    ``theta_s = +-90 deg``).
    """
    e0 = rs.trim(b, R)
    if not quaternion:
        return J_euler(b.vector([eta[0], eta[1], eta[2], eta[3] - e0[3], eta[4] - e0[4], eta[5]]))
    phi, theta, psi = euler_from_R(R)
    phi_s, theta_s = phi - e0[3], theta - e0[4]
    rates = Tquat(b.segment(eta, 3, 7)) @ Tzyx_inv(phi, theta) @ Tzyx(phi_s, theta_s)
    return b.block([[Rzyx(phi_s, theta_s, psi), b.zeros(3, 3)], [b.zeros(4, 3), rates]])
