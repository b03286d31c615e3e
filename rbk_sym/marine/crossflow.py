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

``integral = "exact"`` takes the integrals over the hull instead of MSS's sum (its limit for
many strips), in closed form::

    int_{-L/2}^{L/2} s|s| dx,  int x s|s| dx   with s = v_r + x r (and w_r - x q)

which, where ``s`` keeps its sign over the hull (``|v_r| >= |r| L/2``), are
``sign(v_r) (L v_r^2 + r^2 L^3/12)`` and ``sign(v_r) v_r r L^3/6``, and else follow from
``F(s) = s^2 |s| / 3`` and ``G(s) = s^3 |s| / 4`` at the hull's ends.

``C_d`` is a constant, or (``diameter`` given) a cylinder's coefficient at the cross-flow speed
``sqrt(v_r^2 + w_r^2)`` (:func:`rbk_sym.marine.curves.cylinder_cd`, MSS's ``'cylinder'`` model
of ``crossFlowDrag.m``, used by ``remus100.m``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from rbk_sym.backend import Backend, Expr
from rbk_sym.marine.curves import cylinder_cd

__all__ = ["CrossFlow"]


@dataclass(kw_only=True, frozen=True)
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
    #: ``"strips"``: MSS's sum over ``strips + 1`` stations; ``"exact"``: the integrals
    integral: Literal["strips", "exact"] = "strips"

    def force(self, b: Backend, nu_r: Expr, cd: Expr | None = None) -> Expr:
        """``[0, Y, Z, 0, M, N]`` at the relative velocity ``nu_r`` (``cd``: in place of ``cd``)."""
        nu_r = b.as_vector(nu_r, 6)
        v, w, q, r = nu_r[1], nu_r[2], nu_r[4], nu_r[5]
        L, n = self.length, self.strips
        dx = L / n
        c: Expr = self.cd if cd is None else cd
        k: Expr = 0.5 * self.rho * self.draft * c * (1.0 if self.integral == "exact" else dx)
        if self.diameter is not None:
            k = k * cylinder_cd(b, b.norm(v * v + w * w), L, self.diameter)
        if self.integral == "exact":
            iY, iN = _integrals(b, v, r, L)
            iZ, iM = _integrals(b, w, -q, L) if self.heave_pitch else (0, 0)
            return b.vector([0, -k * iY, -k * iZ, 0, k * iM, -k * iN])
        Y, Z, M, N = 0, 0, 0, 0  # the sums over the stations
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


def _integrals(b: Backend, v: Expr, r: Expr, L: float) -> tuple[Expr, Expr]:
    """``(int s|s| dx, int x s|s| dx)`` over ``[-L/2, L/2]`` with ``s = v + x r``."""
    same = b.fabs(v) - b.fabs(r) * (L / 2)  # >= 0: s keeps its sign on the hull
    sgn = b.if_positive(v, 1.0, -1.0)
    s1, s2 = v - r * (L / 2), v + r * (L / 2)
    F = lambda s: s * s * b.fabs(s) / 3  # noqa: E731
    G = lambda s: s * s * s * b.fabs(s) / 4  # noqa: E731
    rr = b.if_positive(-same, r, 1.0)  # r is not 0 where s changes sign
    i0 = b.if_positive(same, sgn * (L * v * v + r * r * L**3 / 12), (F(s2) - F(s1)) / rr)
    i1 = b.if_positive(same, sgn * v * r * L**3 / 6,
                       (G(s2) - G(s1) - v * (F(s2) - F(s1))) / (rr * rr))  # fmt: skip
    return i0, i1
