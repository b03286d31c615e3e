"""Linearized rigid-body model about ``nu_0 = [U, 0, 0, 0, 0, 0]`` (Section 3.3, (3.67)).

``M_RB nu_dot + C*_RB nu = tau_RB`` with ``C*_RB = M_RB L U``; state ``nu`` and input ``tau``
in the orders ``[u, v, w, p, q, r]`` and ``[X, Y, Z, K, M, N]``; ``U`` in m/s.
"""

from __future__ import annotations

from rbk_sym.backend import Backend, Expr, backend_for
from rbk_sym.mass import M_RB, M_RB_inv

__all__ = ["C_RB_lin", "L_matrix", "linss"]


def L_matrix(b: Backend) -> Expr:
    """The selection matrix ``L`` of (3.67): ``L[1, 5] = 1``, ``L[2, 4] = -1``, else 0."""
    rows = [[0] * 6 for _ in range(6)]
    rows[1][5] = 1
    rows[2][4] = -1
    return b.matrix(rows)


def C_RB_lin(m: Expr, r_bg: Expr, I_g: Expr, U: Expr) -> Expr:
    """``C*_RB = M_RB L U`` (3.67). Not skew-symmetric: linearization destroys Property 3.2."""
    b = backend_for(m, r_bg, I_g, U)
    return M_RB(m, r_bg, I_g) @ L_matrix(b) * U


def linss(m: Expr, r_bg: Expr, I_g: Expr, U: Expr) -> tuple[Expr, Expr]:
    """Continuous linear model ``nu_dot = A nu + B tau`` about ``nu_0 = [U, 0, 0, 0, 0, 0]``.

    ``A = -M_RB^-1 C*_RB`` and ``B = M_RB^-1`` (which makes ``A = -L U`` for the bare rigid body).
    """
    Minv = M_RB_inv(m, r_bg, I_g)
    return -Minv @ C_RB_lin(m, r_bg, I_g, U), Minv
