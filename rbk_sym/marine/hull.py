"""Hull lift and drag of a slender body, and the fade of low-speed damping with speed.

**Lift and drag** (MSS ``forceLiftDrag.m`` and ``coeffLiftDrag.m``; Beard and McLain 2012,
Section 4.2; Fossen 2021, Section 8.4): the hull as a wing of span ``b`` (its diameter) and
planform area ``S``, aspect ratio ``AR = b^2 / S``, at the angle of attack
``alpha = atan2(w_r, u_r)`` in the relative flow ``U_r = |[u_r, v_r, w_r]|``::

    C_L = C_L,alpha alpha,   C_L,alpha = pi AR / (1 + sqrt(1 + (AR / 2)^2))
    C_D = C_D0 + C_L^2 / (pi e AR)                    (e: Oswald's efficiency)
    X = -cos(alpha) F_D + sin(alpha) F_L,   Z = -sin(alpha) F_D - cos(alpha) F_L

with ``F = 1/2 rho U_r^2 S C``. Linear lift: valid at small angles of attack (say below
15 deg), not in a stall.

**Damping fade** (MSS ``remus100.m``): the linear surge damping ``D_11`` of low speed times
``exp(-rate U)``, so that at cruise the quadratic drag (here the lift and drag) takes over.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from rbk_sym.backend import Backend, Expr

__all__ = ["FADE_SPEEDS", "DampingFade", "LiftDrag", "SurgeBlend"]

#: The speed ``U`` of the fade: ``horizontal`` ``sqrt(u^2 + v^2)``; ``mss_remus100``
#: ``sqrt(u + v^2)``, MSS ``remus100.m``'s expression as written (``nu(1)^1``, real for
#: ``u + v^2 >= 0`` only, taken as 0 below), for reproducing it.
FADE_SPEEDS = ("horizontal", "mss_remus100")


@dataclass(frozen=True)
class LiftDrag:
    """A slender hull's lift and drag (span m, area m^2, density kg/m^3)."""

    span: float
    area: float
    cd0: float
    oswald: float = 0.3
    rho: float = 1026.0

    def force(self, b: Backend, nu_r: Expr) -> Expr:
        """``[X, 0, Z, 0, 0, 0]`` (N) at the relative velocity ``nu_r`` ({b})."""
        u, v, w = nu_r[0], nu_r[1], nu_r[2]
        AR = self.span**2 / self.area
        cl_alpha = np.pi * AR / (1 + np.sqrt(1 + (AR / 2) ** 2))
        # atan2(0, 0) = 0, with a zero slope there instead of a NaN
        alpha = b.if_positive(u * u + w * w, b.atan2(w, u), 0)
        CL = cl_alpha * alpha
        CD = self.cd0 + CL * CL / (np.pi * self.oswald * AR)
        q = 0.5 * self.rho * (u * u + v * v + w * w) * self.area
        F_D, F_L = q * CD, q * CL
        ca, sa = b.cos(alpha), b.sin(alpha)
        return b.vector([-ca * F_D + sa * F_L, 0, -sa * F_D - ca * F_L, 0, 0, 0])


@dataclass(frozen=True)
class SurgeBlend:
    """Surge damping blended from linear to quadratic with speed (MSS forceSurgeDamping.m).

    ``X = sigma Xu u_r + (1 - sigma) Xuu |u_r| u_r`` (N) with ``sigma = 1 - tanh(u_r / u_cross)``:
    linear at low speed, quadratic at high speed, not counted twice (the craft's ``D_11`` is
    zero). ``Xu`` (kg/s) and ``Xuu`` (kg/m) are MSS's (negative: damping), ``u_cross`` (m/s)
    its crossover speed. As MSS, ``sigma`` exceeds 1 going astern.
    """

    Xu: float
    Xuu: float
    u_cross: float = 2.0

    def force(self, b: Backend, nu_r: Expr) -> Expr:
        """``[X, 0, 0, 0, 0, 0]`` (N) at the relative velocity ``nu_r`` ({b})."""
        u = nu_r[0]
        sigma = 1 - b.tanh(u / self.u_cross)
        return b.vector(
            [sigma * self.Xu * u + (1 - sigma) * self.Xuu * b.fabs(u) * u, 0, 0, 0, 0, 0]
        )


@dataclass(frozen=True)
class DampingFade:
    """``D_11`` times ``exp(-rate U)`` (rate in s/m)."""

    rate: float
    speed: Literal["horizontal", "mss_remus100"] = "horizontal"

    def factor(self, b: Backend, nu: Expr) -> Expr:
        """``exp(-rate U)`` at the velocity ``nu`` ({b}, over ground as MSS)."""
        u, v = nu[0], nu[1]
        s = u * u + v * v if self.speed == "horizontal" else u + v * v
        return b.exp(-self.rate * b.norm(s))
