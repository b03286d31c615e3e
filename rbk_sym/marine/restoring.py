"""Restoring forces g(eta) (Fossen 2021, Chapter 4).

Restoring forces g(eta) (Fossen 2021, Chapter 4), on the left-hand side of the model:
``M nu_dot + C(nu) nu + D(nu) nu + g(eta) = tau``.

Submerged body: weight ``W`` at ``r_bg`` and buoyancy ``B`` at ``r_bb``, both in {b}; derived
from the forces ``R^T [0, 0, W]`` and ``-R^T [0, 0, B]`` (NED, z down), so it is exact at any
attitude. Surface vessel: the linear spring ``g = G eta`` about the CO from waterplane data.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rbk_sym.backend import Backend, Expr, backend_for
from rbk_sym.rigid.skew import H, S

__all__ = [
    "G_surface",
    "Submerged",
    "Surface",
    "g_submerged",
    "g_submerged_moments",
    "potential_submerged",
]

GRAVITY = 9.81  # m/s^2


def g_submerged(W: Expr, B: Expr, r_bg: Expr, r_bb: Expr, R: Expr) -> Expr:
    """Restoring forces of a submerged body (4.6), in {b}.

    ``g = -[f_g + f_b; r_bg x f_g + r_bb x f_b]`` with ``f_g = R^T [0,0,W]``,
    ``f_b = -R^T [0,0,B]`` (4.6); ``R`` is the rotation {b} -> {n}.

    Both forces lie along ``R^T e_z``, so they collect to the net weight ``W - B`` acting with
    the moment arm ``W r_bg - B r_bb``: :func:`g_submerged_moments`, the form linear in those.
    """
    b = backend_for(W, B, r_bg, r_bb, R)
    return g_submerged_moments(W - B, W * b.as_vector(r_bg, 3) - B * b.as_vector(r_bb, 3), R)


def g_submerged_moments(W_net: Expr, moment: Expr, R: Expr) -> Expr:
    """Restoring forces of a submerged body, linear in its net weight and moment.

    :func:`g_submerged` in the net weight ``W - B`` (N) and ``W r_bg - B r_bb`` (N m):
    ``g = -[R^T e_z (W - B); S(W r_bg - B r_bb) R^T e_z]``, linear in both (regressor form).
    """
    b = backend_for(W_net, moment, R)
    down = R.T @ b.vector([0, 0, 1])
    return -b.vcat([down * W_net, S(b.as_vector(moment, 3)) @ down])


def potential_submerged(W: Expr, B: Expr, r_bg: Expr, r_bb: Expr, pos: Expr, R: Expr) -> Expr:
    """``V = -W z_cg + B z_cb`` (J), the depths of CG and CB in {n} (z down)."""
    b = backend_for(W, B, r_bg, r_bb, pos, R)
    z = b.as_vector(pos, 3)[2]
    z_cg = z + (R @ b.as_vector(r_bg, 3))[2]
    z_cb = z + (R @ b.as_vector(r_bb, 3))[2]
    return -W * z_cg + B * z_cb


def G_surface(
    rho: float, g: float, volume: float, A_wp: float, GM_T: float, GM_L: float, r_bf: np.ndarray
) -> np.ndarray:
    """Linear restoring-spring matrix of a surface vessel about the CO.

    Spring stiffness about the CO: ``H^T(r_bf) diag(0, 0, rho g A_wp, rho g V GM_T,
    rho g V GM_L, 0) H(r_bf)``, the diagonal one at the centre of flotation (Fossen 2021,
    Chapter 4).
    """
    G_cf = np.diag(
        [0.0, 0.0, rho * g * A_wp, rho * g * volume * GM_T, rho * g * volume * GM_L, 0.0]
    )
    Hf = np.asarray(H(np.array([r_bf[0], r_bf[1], 0.0])), dtype=float)
    return Hf.T @ G_cf @ Hf


@dataclass(frozen=True)
class Submerged:
    """A submerged body: weight and buoyancy (N), centre of buoyancy ``r_bb`` (m, in {b})."""

    weight: float
    buoyancy: float
    r_bb: np.ndarray


@dataclass(frozen=True)
class Surface:
    """A floating surface vessel: ``g = G eta`` with the 6x6 ``G`` of :func:`G_surface`.

    ``payload`` (mass kg, position m in {b}): a weight the springs were not set for, applied as
    MSS ``otter.m`` applies its payload (the trim ``G eta_0 = g_0``): ``g`` less its heave
    force and roll and pitch moments, ``R^T [0, 0, m g]`` and ``S(r_p) R^T [0, 0, m g]``.
    """

    G: np.ndarray
    payload: tuple[float, np.ndarray] | None = None
    g: float = GRAVITY

    def force(self, b: Backend, eta: Expr, R: Expr) -> Expr:
        """``g(eta)`` (N, N m) from the pose ``eta`` (Euler angles) and its rotation ``R``."""
        spring = b.const(self.G) @ eta
        if self.payload is None:
            return spring
        m, r_p = self.payload
        return spring - m * payload_weight(b, r_p, R, self.g)

    def trim(self, b: Backend, R: Expr) -> Expr:
        """``eta_0 = [0, 0, G_35^-1 g_0(3:5), 0]`` (m, rad), MSS ``otter.m``'s ``G eta_0 = g_0``.

        The pose where the springs hold the payload's weight ``g_0`` at the attitude ``R``, with
        ``G_35`` the heave, roll and pitch rows and columns of ``G``; zero without a payload.
        """
        if self.payload is None:
            return b.vector([0] * 6)
        m, r_p = self.payload
        g_0 = m * payload_weight(b, r_p, R, self.g)
        e = b.const(np.linalg.inv(self.G[2:5, 2:5])) @ b.vector([g_0[2], g_0[3], g_0[4]])
        return b.vector([0, 0, e[0], e[1], e[2], 0])


def payload_weight(b: Backend, r_p: np.ndarray, R: Expr, g: float = GRAVITY) -> Expr:
    """Per kg of payload at ``r_p``: heave force, roll and pitch moments of ``R^T [0, 0, g]``.

    ``[0, 0, f_z, (S(r_p) f)_x, (S(r_p) f)_y, 0]`` with ``f = R^T [0, 0, g]`` (MSS ``otter.m``'s
    trim ``G eta_0 = g_0``, rows 3 to 5).
    """
    f = R.T @ b.vector([0, 0, g])
    moment = S(b.const(r_p)) @ f
    return b.vector([0, 0, f[2], moment[0], moment[1], 0])
