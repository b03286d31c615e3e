"""Added mass and damping around the rigid body (Fossen 2021, Chapter 6).

``nu_r = [u_r, v_r, w_r, p, q, r]`` is the velocity relative to the water, in {b}.
"""

from __future__ import annotations

from rbk_sym.backend import Expr, backend_for
from rbk_sym.rigid.coriolis import C_lagrangian

__all__ = ["C_A", "damping"]


def C_A(M_A: Expr, nu_r: Expr) -> Expr:
    """Added-mass Coriolis-centripetal matrix: Theorem 3.2 applied to ``M_A``."""
    return C_lagrangian(M_A, nu_r)


def damping(D: Expr, d_quad: Expr, nu_r: Expr) -> Expr:
    """The damping force ``D(nu_r) nu_r = D nu_r + diag(d_i |nu_r,i|) nu_r`` (N, N m).

    ``D`` is the 6x6 linear damping matrix, ``d_quad`` the six quadratic coefficients (>= 0).
    """
    b = backend_for(D, d_quad, nu_r)
    nu_r = b.as_vector(nu_r, 6)
    quad = b.vector([d_quad[i] * b.fabs(nu_r[i]) * nu_r[i] for i in range(6)])
    return D @ nu_r + quad
