"""Inverse and forward rigid-body dynamics about the CO: ``M_RB nu_dot + C_RB(nu) nu = tau_RB``.

``nu = [u, v, w, p, q, r]`` (m/s, rad/s), ``tau = [X, Y, Z, K, M, N]`` (N, N m), both in {b}.
"""

from __future__ import annotations

from rbk_sym.backend import Expr, backend_for
from rbk_sym.rigid.coriolis import coriolis
from rbk_sym.rigid.mass import M_RB, M_RB_inv_apply

__all__ = ["nudot", "tau_RB"]


def tau_RB(m: Expr, r_bg: Expr, I_g: Expr, nu: Expr, nu_dot: Expr) -> Expr:
    """Inverse dynamics ``tau_RB = M_RB nu_dot + C_RB(nu) nu`` (Section 3.3)."""
    b = backend_for(m, r_bg, I_g, nu, nu_dot)
    return M_RB(m, r_bg, I_g) @ b.as_vector(nu_dot, 6) + coriolis(m, r_bg, I_g, nu)


def nudot(m: Expr, r_bg: Expr, I_g: Expr, nu: Expr, tau: Expr) -> Expr:
    """Forward dynamics ``nu_dot = M_RB^-1 (tau - C_RB(nu) nu)``, with the structured inverse.

    See :func:`rbk_sym.rigid.mass.M_RB_inv_apply`: no symbolic 6x6 inverse is formed.
    """
    b = backend_for(m, r_bg, I_g, nu, tau)
    rhs = b.as_vector(tau, 6) - coriolis(m, r_bg, I_g, nu)
    return M_RB_inv_apply(m, r_bg, I_g, rhs)
