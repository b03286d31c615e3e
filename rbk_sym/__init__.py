"""rbk-sym: Fossen's rigid-body kinetics (Chapter 3) as one symbolic model.

SymPy for exact algebra and proofs, CasADi SX/MX for derivatives, code generation and NMPC,
numpy for quick numbers: every formula is written once, in :mod:`rbk_sym.rigid` (the chapter)
and :mod:`rbk_sym.marine` (the marine craft around it), against the thin layer
:mod:`rbk_sym.backend`. ``docs/architecture.md`` shows the layers.

Conventions: ``nu = [u, v, w, p, q, r]``, ``tau = [X, Y, Z, K, M, N]`` in {b}, SI units;
``p = [m, xg, yg, zg, Ix, Iy, Iz, Ixy, Ixz, Iyz]`` with the inertia about the CG.
"""

from rbk_sym.io.vessel import Vessel, load_vessel, parse_vessel
from rbk_sym.names import P_NAMES
from rbk_sym.rigid.body import RigidBody
from rbk_sym.rigid.coriolis import (
    C_RB_CG,
    C_lagrangian,
    C_lagrangian_3dof,
    C_RB_block_form,
    C_RB_co,
    C_RB_lagrangian,
    C_RB_rbody,
    coriolis,
)
from rbk_sym.rigid.dynamics import nudot, tau_RB
from rbk_sym.rigid.inertia import I_b, I_b_expanded, I_b_outer, I_g_from_components, I_g_from_radii
from rbk_sym.rigid.linear import C_RB_lin, L_matrix, linss
from rbk_sym.rigid.mass import M_RB, M_RB_CG, M_RB_inv, M_RB_inv_apply, M_RB_property31
from rbk_sym.rigid.skew import H, H_inv, S

__version__ = "0.1.0"

__all__ = [
    "C_RB_CG",
    "M_RB",
    "M_RB_CG",
    "P_NAMES",
    "C_RB_block_form",
    "C_RB_co",
    "C_RB_lagrangian",
    "C_RB_lin",
    "C_RB_rbody",
    "C_lagrangian",
    "C_lagrangian_3dof",
    "H",
    "H_inv",
    "I_b",
    "I_b_expanded",
    "I_b_outer",
    "I_g_from_components",
    "I_g_from_radii",
    "L_matrix",
    "M_RB_inv",
    "M_RB_inv_apply",
    "M_RB_property31",
    "RigidBody",
    "S",
    "Vessel",
    "coriolis",
    "linss",
    "load_vessel",
    "nudot",
    "parse_vessel",
    "tau_RB",
]
