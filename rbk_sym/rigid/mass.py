"""Rigid-body system inertia matrix M_RB about the CG and the CO (Sections 3.1-3.3, Property 3.1).

Ordering: ``nu = [u, v, w, p, q, r]`` in {b}; rows are ``[X, Y, Z, K, M, N]``. SI units.
"""

from __future__ import annotations

from rbk_sym.backend import Expr, backend_for
from rbk_sym.rigid.inertia import I_b
from rbk_sym.rigid.linalg import inv3
from rbk_sym.rigid.skew import H, S

__all__ = ["M_RB", "M_RB_CG", "M_RB_inv", "M_RB_inv_apply", "M_RB_moments", "M_RB_property31"]


def M_RB_CG(m: Expr, I_g: Expr) -> Expr:
    """``M_RB^CG = blkdiag(m I3, I_g)``, the Newton-Euler equations about the CG (Section 3.1)."""
    b = backend_for(m, I_g)
    return b.block([[m * b.eye(3), b.zeros(3, 3)], [b.zeros(3, 3), b.as_matrix(I_g, 3, 3)]])


def M_RB(m: Expr, r_bg: Expr, I_g: Expr) -> Expr:
    """``M_RB = H^T(r_bg) M_RB^CG H(r_bg)`` about the CO (Section 3.2); ``M_RB = M_RB^T > 0``."""
    Hr = H(r_bg)
    return Hr.T @ M_RB_CG(m, I_g) @ Hr


def M_RB_moments(m: Expr, h: Expr, I_o: Expr) -> Expr:
    """Property 3.1 in the inertial parameters about the CO: ``[[m I3, -S(h)], [S(h), I_o]]``.

    ``h = m r_bg`` is the first moment of mass (kg m) and ``I_o = I_b`` the inertia about the
    CO (kg m^2): ``M_RB`` is linear in ``(m, h, I_o)``, which the regressor form builds on.
    """
    b = backend_for(m, h, I_o)
    Sh = S(h)
    return b.block([[m * b.eye(3), -Sh], [Sh, b.as_matrix(I_o, 3, 3)]])


def M_RB_property31(m: Expr, r_bg: Expr, I_g: Expr) -> Expr:
    """The expanded block form of Property 3.1, ``[[m I3, -m S(r_bg)], [m S(r_bg), I_b]]``."""
    b = backend_for(m, r_bg, I_g)
    return M_RB_moments(m, m * b.as_vector(r_bg, 3), I_b(m, r_bg, I_g))


def M_RB_inv_apply(m: Expr, r_bg: Expr, I_g: Expr, x: Expr) -> Expr:
    """``M_RB^-1 x`` with no 6x6 inverse: ``M_RB^-1 = H(-r) (M_RB^CG)^-1 H(-r)^T``.

    ``H(-r)^T x = [x1; x2 - r x x1]``, then ``blkdiag(I3/m, I_g^-1)``, then
    ``H(-r) z = [z1 + r x z2; z2]``: two cross products, one 3x3 inverse of ``I_g``.
    """
    b = backend_for(m, r_bg, I_g, x)
    r = b.as_vector(r_bg, 3)
    x = b.as_vector(x, 6)
    x1, x2 = b.segment(x, 0, 3), b.segment(x, 3, 6)
    z1 = x1 / m
    z2 = inv3(I_g) @ (x2 - S(r) @ x1)
    return b.vcat([z1 + S(r) @ z2, z2])


def M_RB_inv(m: Expr, r_bg: Expr, I_g: Expr) -> Expr:
    """``M_RB^-1`` as a matrix: the columns of :func:`M_RB_inv_apply` on the unit vectors."""
    b = backend_for(m, r_bg, I_g)
    E = b.eye(6)
    return b.hcat([M_RB_inv_apply(m, r_bg, I_g, E[:, j]) for j in range(6)])
