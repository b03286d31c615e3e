"""Coriolis-centripetal matrices C_RB(nu) in every parametrization of Chapter 3.

All matrices act on ``nu = [u, v, w, p, q, r]`` (m/s, rad/s) in {b} about the CO and give
forces and moments ``[X, Y, Z, K, M, N]`` (N, N m). ``nu1 = [u, v, w]``, ``nu2 = [p, q, r]``.
The parametrizations differ as matrices but give the same vector ``C_RB(nu) nu``.
"""

from __future__ import annotations

from rbk_sym.backend import Expr, backend_for
from rbk_sym.rigid.inertia import I_b
from rbk_sym.rigid.linalg import symmetrize
from rbk_sym.rigid.mass import M_RB
from rbk_sym.rigid.skew import H, S

__all__ = [
    "C_RB_CG",
    "C_RB_block_form",
    "C_RB_co",
    "C_RB_lagrangian",
    "C_RB_rbody",
    "C_lagrangian",
    "C_lagrangian_3dof",
    "coriolis",
    "split_nu",
]


def split_nu(nu: Expr) -> tuple[Expr, Expr]:
    """``(nu1, nu2)``: linear ``[u, v, w]`` and angular ``[p, q, r]`` velocity, as columns."""
    b = backend_for(nu)
    nu = b.as_vector(nu, 6)
    return b.segment(nu, 0, 3), b.segment(nu, 3, 6)


def C_RB_CG(m: Expr, I_g: Expr, nu2: Expr) -> Expr:
    """``C_RB^CG = blkdiag(m S(nu2), -S(I_g nu2))``, Newton-Euler about the CG (Section 3.1)."""
    b = backend_for(m, I_g, nu2)
    w = b.as_vector(nu2, 3)
    return b.block([[m * S(w), b.zeros(3, 3)], [b.zeros(3, 3), -S(I_g @ w)]])


def C_RB_rbody(m: Expr, r_bg: Expr, I_g: Expr, nu: Expr) -> Expr:
    """``C_RB = H^T(r_bg) C_RB^CG H(r_bg)`` (Section 3.2): what MSS ``rbody`` returns.

    Independent of ``nu1``; skew-symmetric.
    """
    _, nu2 = split_nu(nu)
    Hr = H(r_bg)
    return Hr.T @ C_RB_CG(m, I_g, nu2) @ Hr


def C_RB_block_form(m: Expr, r_bg: Expr, I_g: Expr, nu: Expr) -> Expr:
    """The expanded CO form (3.32) of ``H^T C_RB^CG H`` as the book prints it."""
    b = backend_for(m, r_bg, I_g, nu)
    _, w = split_nu(nu)
    Sr, Sw = S(r_bg), S(w)
    return b.block(
        [
            [m * Sw, -m * Sw @ Sr],
            [m * Sr @ Sw, -m * Sr @ Sw @ Sr - S(I_g @ w)],
        ]
    )


def C_RB_co(m: Expr, r_bg: Expr, I_g: Expr, nu: Expr) -> Expr:
    """Linear-velocity-independent parametrization (3.63) with ``I_b`` (Fossen and Fjellstad 1995).

    ``[[m S(nu2), -m S(nu2) S(r_bg)], [m S(r_bg) S(nu2), -S(I_b nu2)]]``; skew-symmetric, free of
    ``nu1``, so ``M_RB nu_dot + C_RB(nu) nu = M_RB nu_r_dot + C_RB(nu_r) nu_r`` for an
    irrotational current. It differs from :func:`C_RB_rbody` by ``m |r_bg|^2 S(nu2)`` in C22.
    """
    b = backend_for(m, r_bg, I_g, nu)
    _, w = split_nu(nu)
    Sr, Sw = S(r_bg), S(w)
    return b.block([[m * Sw, -m * Sw @ Sr], [m * Sr @ Sw, -S(I_b(m, r_bg, I_g) @ w)]])


def C_lagrangian(M: Expr, nu: Expr) -> Expr:
    """Theorem 3.2: ``C(nu)`` from any 6x6 system inertia matrix (Sagatun and Fossen 1991).

    ``M`` is symmetrized first (only its symmetric part enters the kinetic energy), as MSS
    ``m2c`` does. With ``[M11 M12; M21 M22]`` and ``a = M11 nu1 + M12 nu2``,
    ``c = M21 nu1 + M22 nu2``: ``C = [[0, -S(a)], [-S(a), -S(c)]]``, skew-symmetric.
    """
    b = backend_for(M, nu)
    M = symmetrize(b.as_matrix(M, 6, 6))
    nu = b.as_vector(nu, 6)
    dT_dnu1 = M[0:3, :] @ nu
    dT_dnu2 = M[3:6, :] @ nu
    Sa = S(dT_dnu1)
    return b.block([[b.zeros(3, 3), -Sa], [-Sa, -S(dT_dnu2)]])


_DOF_3 = (0, 1, 5)  # surge, sway, yaw in the 6-DOF ordering


def C_lagrangian_3dof(M3: Expr, nu3: Expr) -> Expr:
    """Theorem 3.2 restricted to surge, sway and yaw: ``nu3 = [u, v, r]``, ``M3`` 3x3.

    Derived, not retyped: the 6-DOF :func:`C_lagrangian` evaluated with ``w = p = q = 0`` and
    ``M3`` embedded in rows and columns (u, v, r), then the same rows and columns are kept.
    Equal to MSS ``m2c`` (3-DOF branch) when ``M3[0,1] = M3[0,2] = 0`` (port-starboard symmetry).
    """
    b = backend_for(M3, nu3)
    M3 = b.as_matrix(M3, 3, 3)
    nu3 = b.as_vector(nu3, 3)
    at = {g: i for i, g in enumerate(_DOF_3)}
    M6 = b.matrix(
        [[M3[at[i], at[j]] if i in at and j in at else 0 for j in range(6)] for i in range(6)]
    )
    nu6 = b.vector([nu3[at[i]] if i in at else 0 for i in range(6)])
    C6 = C_lagrangian(M6, nu6)
    return b.matrix([[C6[gi, gj] for gj in _DOF_3] for gi in _DOF_3])


def C_RB_lagrangian(m: Expr, r_bg: Expr, I_g: Expr, nu: Expr) -> Expr:
    """Lagrangian parametrization: Theorem 3.2 with ``M = M_RB`` (MSS ``m2c(MRB, nu)``)."""
    return C_lagrangian(M_RB(m, r_bg, I_g), nu)


def coriolis(m: Expr, r_bg: Expr, I_g: Expr, nu: Expr) -> Expr:
    """The vector ``C_RB(nu) nu = H^T C_RB^CG H nu`` (Section 3.2), no 6x6 matrix formed.

    ``v_g = nu1 + nu2 x r_bg`` (``H nu``, the CG's velocity) gives the CG's terms
    ``f_g = m nu2 x v_g`` and ``nu2 x (I_g nu2)`` (``C_RB^CG``, Section 3.1); ``H^T`` moves them to
    the CO: ``C_RB(nu) nu = [f_g; nu2 x (I_g nu2) + r_bg x f_g]``, the value every
    parametrization shares, in 60 operations for a general body.
    """
    b = backend_for(m, r_bg, I_g, nu)
    nu1, nu2 = split_nu(nu)
    r = b.as_vector(r_bg, 3)
    f_g = m * (S(nu2) @ (nu1 + S(nu2) @ r))
    return b.vcat([f_g, S(nu2) @ (I_g @ nu2) + S(r) @ f_g])
