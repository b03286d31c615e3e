"""rbk-sym: Fossen's rigid-body kinetics (Chapter 3) as one symbolic model.

SymPy for exact algebra and proofs, CasADi SX/MX for derivatives, code generation and NMPC,
numpy for quick numbers: every formula is written once, in :mod:`rbk_sym.rigid` (the chapter)
and :mod:`rbk_sym.marine` (the marine craft around it), against the thin layer
:mod:`rbk_sym.backend`. ``docs/architecture.md`` shows the layers.

Conventions: ``nu = [u, v, w, p, q, r]``, ``tau = [X, Y, Z, K, M, N]`` in {b}, SI units;
``p = [m, xg, yg, zg, Ix, Iy, Iz, Ixy, Ixz, Iyz]`` with the inertia about the CG.
"""

from typing import TYPE_CHECKING, Any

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

#: The rest of the public API, by the module that defines it; imported on first use, so that
#: ``import rbk_sym`` stays light (the controllers, identification and proofs load CasADi's
#: solvers and SymPy's report machinery).
_LAZY = {
    "MarineCraft": "rbk_sym.marine.craft",
    "StateSpace": "rbk_sym.marine.craft",
    "Structure": "rbk_sym.marine.regressor",
    "regressor_full": "rbk_sym.marine.regressor",
    "simulate": "rbk_sym.marine.simulate",
    "linearize": "rbk_sym.marine.linearize",
    "CraftLinearModel": "rbk_sym.marine.linearize",
    "regressor": "rbk_sym.rigid.regressor",
    "pi_from_body": "rbk_sym.rigid.regressor",
    "body_from_pi": "rbk_sym.rigid.regressor",
    "derive_sname": "rbk_sym.rigid.sname",
    "Smtrx": "rbk_sym.rigid.mss",
    "Hmtrx": "rbk_sym.rigid.mss",
    "m2c": "rbk_sym.rigid.mss",
    "rbody": "rbk_sym.rigid.mss",
    "QUANTITIES": "rbk_sym.functions",
    "casadi_functions": "rbk_sym.casadi_model",
    "NMPC": "rbk_sym.mpc.nmpc",
    "NMPCSettings": "rbk_sym.mpc.ocp",
    "Ocp": "rbk_sym.mpc.ocp",
    "LinearMPC": "rbk_sym.mpc.lmpc",
    "acados_model": "rbk_sym.mpc.export",
    "identify": "rbk_sym.identify.estimate",
    "run_verification": "rbk_sym.verify",
    "NumericalError": "rbk_sym.errors",
    "SHIPPED_VESSELS": "rbk_sym.io.vessel",
}
_RENAMED = {"casadi_functions": "functions"}


def __getattr__(name: str) -> Any:
    """The lazily exported names of :data:`_LAZY` (PEP 562)."""
    if name not in _LAZY:
        raise AttributeError(f"module 'rbk_sym' has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(_LAZY[name]), _RENAMED.get(name, name))
    globals()[name] = value
    return value


if TYPE_CHECKING:
    from rbk_sym.casadi_model import functions as casadi_functions
    from rbk_sym.errors import NumericalError
    from rbk_sym.functions import QUANTITIES
    from rbk_sym.identify.estimate import identify
    from rbk_sym.io.vessel import SHIPPED_VESSELS
    from rbk_sym.marine.craft import MarineCraft, StateSpace
    from rbk_sym.marine.linearize import CraftLinearModel, linearize
    from rbk_sym.marine.regressor import Structure, regressor_full
    from rbk_sym.marine.simulate import simulate
    from rbk_sym.mpc.export import acados_model
    from rbk_sym.mpc.lmpc import LinearMPC
    from rbk_sym.mpc.nmpc import NMPC
    from rbk_sym.mpc.ocp import NMPCSettings, Ocp
    from rbk_sym.rigid.mss import Hmtrx, Smtrx, m2c, rbody
    from rbk_sym.rigid.regressor import body_from_pi, pi_from_body, regressor
    from rbk_sym.rigid.sname import derive_sname
    from rbk_sym.verify import run_verification

__all__ = [
    "C_RB_CG",
    "M_RB",
    "M_RB_CG",
    "NMPC",
    "P_NAMES",
    "QUANTITIES",
    "SHIPPED_VESSELS",
    "C_RB_block_form",
    "C_RB_co",
    "C_RB_lagrangian",
    "C_RB_lin",
    "C_RB_rbody",
    "C_lagrangian",
    "C_lagrangian_3dof",
    "CraftLinearModel",
    "H",
    "H_inv",
    "Hmtrx",
    "I_b",
    "I_b_expanded",
    "I_b_outer",
    "I_g_from_components",
    "I_g_from_radii",
    "L_matrix",
    "LinearMPC",
    "M_RB_inv",
    "M_RB_inv_apply",
    "M_RB_property31",
    "MarineCraft",
    "NMPCSettings",
    "NumericalError",
    "Ocp",
    "RigidBody",
    "S",
    "Smtrx",
    "StateSpace",
    "Structure",
    "Vessel",
    "acados_model",
    "body_from_pi",
    "casadi_functions",
    "coriolis",
    "derive_sname",
    "identify",
    "linearize",
    "linss",
    "load_vessel",
    "m2c",
    "nudot",
    "parse_vessel",
    "pi_from_body",
    "rbody",
    "regressor",
    "regressor_full",
    "run_verification",
    "simulate",
    "tau_RB",
]
