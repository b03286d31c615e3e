"""Cross-flow drag by strip theory: quadratic drag of the flow across the hull, strip by strip.

Fossen (2021), Handbook of Marine Craft Hydrodynamics and Motion Control, Section 6.7 (the
cross-flow principle); as MSS ``LIBRARY/modeling/crossFlowDrag.m`` sums it: the hull of length
``L`` and draft ``T`` cut into ``strips`` strips of width ``dx = L / strips``, evaluated at the
``strips + 1`` stations ``x = -L/2, -L/2 + dx, ..., L/2`` (each weighted ``dx``), with the 2-D
drag coefficient ``C_d`` (Hoerner's curve at ``B / 2T``)::

    Y = -sum 1/2 rho T C_d |v_r + x r| (v_r + x r) dx,   N = sum x dY        (sway, yaw)
    Z = -sum 1/2 rho T C_d |w_r - x q| (w_r - x q) dx,   M = -sum x dZ       (heave, pitch)

(the velocity of the hull at ``x`` is ``omega x [x, 0, 0] = [0, x r, -x q]``; a force ``dZ``
at ``x`` pitches by ``-x dZ``). MSS writes ``w_r + x q`` and ``+x dZ``: over its stations,
symmetric about the CO, the same sums. Relative velocities ``nu_r`` (m/s, rad/s) in {b}; the
force in N and N m, ``[0, Y, Z, 0, M, N]``.

``C_d`` is a constant, or (``diameter`` given) a cylinder's coefficient at the cross-flow speed
``sqrt(v_r^2 + w_r^2)`` (:func:`rbk_sym.marine.curves.cylinder_cd`, MSS's ``'cylinder'`` model
of ``crossFlowDrag.m``, used by ``remus100.m``).
"""

from __future__ import annotations

from dataclasses import dataclass

from rbk_sym.backend import Backend, Expr
from rbk_sym.marine.curves import cylinder_cd

__all__ = ["CrossFlow"]


@dataclass(frozen=True)
class CrossFlow:
    """Strip-theory cross-flow drag of a hull (lengths m, density kg/m^3)."""

    length: float
    draft: float
    cd: float
    rho: float = 1025.0
    strips: int = 20
    heave_pitch: bool = True
    #: A cylinder hull's diameter (m): ``C_d`` from its curve (``cd`` is then a factor on it)
    diameter: float | None = None

    def force(self, b: Backend, nu_r: Expr) -> Expr:
        """``[0, Y, Z, 0, M, N]`` at the relative velocity ``nu_r``."""
        nu_r = b.as_vector(nu_r, 6)
        v, w, q, r = nu_r[1], nu_r[2], nu_r[4], nu_r[5]
        L, n = self.length, self.strips
        dx = L / n
        k: Expr = 0.5 * self.rho * self.draft * self.cd * dx
        if self.diameter is not None:
            k = k * cylinder_cd(b, b.norm(v * v + w * w), L, self.diameter)
        Y: Expr = 0
        Z: Expr = 0
        M: Expr = 0
        N: Expr = 0
        for i in range(n + 1):
            x = -L / 2 + i * dx
            a = v + x * r
            dY = -k * b.fabs(a) * a
            Y, N = Y + dY, N + x * dY
            if self.heave_pitch:
                c = w - x * q
                dZ = -k * b.fabs(c) * c
                Z, M = Z + dZ, M - x * dZ
        return b.vector([0, Y, Z, 0, M, N])
