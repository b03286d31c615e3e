"""Forces of a control surface (fin, rudder, stern plane) and of a screw propeller.

Both depend on the motion, so their generalized force ``[F; r x F]`` at the position ``r``
(m, {b}, from the CO) is a function of the input and of ``nu`` (:mod:`rbk_sym.marine.actuators`).

A **fin** of area ``A`` and lift slope ``C_L`` at the angle ``delta`` (rad), in the flow
``U^2 = u_r^2 + v_r^2`` (a vertical fin, a rudder: lift along y) or ``u_r^2 + w_r^2`` (a
horizontal fin, a stern plane: lift along z), as MSS ``remus100.m`` models its rudder and stern
planes (Fossen 2021, Section 9.5)::

    lift = -1/2 rho U^2 A C_L delta,   drag X = -1/2 rho U^2 A C_L delta^2

(a positive rudder angle pushes the stern to port: ``Y < 0``).

A **screw** of diameter ``D`` at the shaft speed ``n`` (rev/s) with the thrust and torque
coefficients linear in the advance number ``J_a = V_a / (n D)`` between ``J_a = 0`` and
``J_max`` (a fit of the Wageningen B-series, as MSS ``remus100.m``; Fossen 2021, Section 9.1)::

    n > 0:  T = rho D^4 (K_T0 |n| n + (K_Tmax - K_T0) / J_max (V_a / D) |n|)
    n <= 0: T = rho D^4 K_T0 |n| n            (and Q with D^5 and K_Q the same way)

with the advance speed ``V_a = (1 - w) U`` (``w`` the wake fraction, ``U = |[u, v, w]|`` the
speed over ground, as MSS takes it). Along the shaft (the x axis of {b}) it pushes
``(1 - t) T`` (``t`` the thrust deduction) and rolls the body by ``torque_scale Q``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from rbk_sym.backend import Backend, Expr

__all__ = ["Fin", "Screw"]


@dataclass(frozen=True)
class Fin:
    """A control surface (area m^2, density kg/m^3)."""

    area: float
    cl_delta: float
    plane: Literal["vertical", "horizontal"]
    rho: float = 1026.0

    def force(self, b: Backend, delta: Expr, nu_r: Expr) -> Expr:
        """``F = [X, Y, Z]`` (N, in {b}) at the angle ``delta`` and relative velocity ``nu_r``."""
        u, side = nu_r[0], nu_r[1] if self.plane == "vertical" else nu_r[2]
        k = -0.5 * self.rho * (u * u + side * side) * self.area * self.cl_delta
        lift = k * delta
        return b.vector([k * delta * delta, lift, 0] if self.plane == "vertical" else
                        [k * delta * delta, 0, lift])  # fmt: skip


@dataclass(kw_only=True, frozen=True)
class Screw:
    """A propeller's open-water fit (diameter m, density kg/m^3)."""

    diameter: float
    kt: tuple[float, float]
    kq: tuple[float, float]
    j_max: float
    wake_fraction: float = 0.0
    thrust_deduction: float = 0.0
    torque_scale: float = 1.0
    rho: float = 1026.0

    def _coefficient(self, b: Backend, n: Expr, V_a: Expr, c: tuple[float, float], p: int) -> Expr:
        fwd = c[0] * b.fabs(n) * n + (c[1] - c[0]) / self.j_max * (V_a / self.diameter) * b.fabs(n)
        return self.rho * self.diameter**p * b.if_positive(n, fwd, c[0] * b.fabs(n) * n)

    def thrust_torque(self, b: Backend, n: Expr, nu: Expr) -> tuple[Expr, Expr]:
        """``(T, Q)``: thrust (N) and torque (N m) at ``n`` (rev/s) and velocity ``nu``."""
        V_a = (1 - self.wake_fraction) * b.norm(nu[0] * nu[0] + nu[1] * nu[1] + nu[2] * nu[2])
        return self._coefficient(b, n, V_a, self.kt, 4), self._coefficient(b, n, V_a, self.kq, 5)

    def force(self, b: Backend, n: Expr, nu: Expr) -> tuple[Expr, Expr]:
        """``(X, K)``: the push along the shaft and the roll moment (N, N m)."""
        T, Q = self.thrust_torque(b, n, nu)
        return (1 - self.thrust_deduction) * T, self.torque_scale * Q
