"""MSS (Marine Systems Simulator) names, as thin aliases of the chapter's formulas.

For users coming from Fossen's MATLAB toolbox: ``Smtrx``, ``Hmtrx``, ``m2c`` and ``rbody``
behave as there, on numpy, SymPy or CasADi arguments.
"""

from __future__ import annotations

from rbk_sym.backend import Expr, backend_for
from rbk_sym.rigid.coriolis import C_lagrangian, C_RB_rbody
from rbk_sym.rigid.inertia import I_g_from_radii
from rbk_sym.rigid.linalg import symmetrize
from rbk_sym.rigid.mass import M_RB
from rbk_sym.rigid.skew import H, S

__all__ = ["Hmtrx", "Smtrx", "m2c", "rbody"]

Smtrx = S
Hmtrx = H


def m2c(M: Expr, nu: Expr) -> Expr:
    """MSS ``m2c``: Theorem 3.2 for a 6x6 ``M`` and 6-vector ``nu``, or MSS's 3-DOF case.

    3-DOF (``M`` 3x3, ``nu = [u, v, r]``), exactly as MSS writes it after symmetrizing ``M``:
    ``C = [[0, 0, -M22 v - M23 r], [0, 0, M11 u], [M22 v + M23 r, -M11 u, 0]]``. It drops the
    ``M12`` and ``M13`` couplings; :func:`rbk_sym.rigid.coriolis.C_lagrangian_3dof` keeps them.
    """
    b = backend_for(M, nu)
    shape = getattr(M, "shape", None)
    n = 3 if (shape[0] if shape is not None else len(M)) == 3 else 6
    if n == 6:
        return C_lagrangian(M, nu)
    M = symmetrize(b.as_matrix(M, 3, 3))
    nu = b.as_vector(nu, 3)
    c13 = -M[1, 1] * nu[1] - M[1, 2] * nu[2]
    c23 = M[0, 0] * nu[0]
    return b.matrix([[0, 0, c13], [0, 0, c23], [-c13, -c23, 0]])


def rbody(m: Expr, R44: Expr, R55: Expr, R66: Expr, nu2: Expr, r_bg: Expr) -> tuple[Expr, Expr]:
    """MSS ``rbody``: ``(M_RB, C_RB)`` with ``I_g = m diag(R^2)`` and ``C_RB = H^T C_RB^CG H``.

    ``nu2 = [p, q, r]`` (rad/s), ``r_bg`` = CG relative to the CO (m), both in {b}.
    """
    b = backend_for(m, R44, R55, R66, nu2, r_bg)
    I_g = I_g_from_radii(m, R44, R55, R66)
    nu = b.vcat([b.vector([0, 0, 0]), b.as_vector(nu2, 3)])
    return M_RB(m, r_bg, I_g), C_RB_rbody(m, r_bg, I_g, nu)
