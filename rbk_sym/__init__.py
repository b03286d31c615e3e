"""rbk-sym: Fossen's rigid-body kinetics (Chapter 3) as one symbolic model.

SymPy for exact algebra and proofs, CasADi SX/MX for derivatives, code generation and NMPC,
numpy for quick numbers: every formula is written once, in :mod:`rbk_sym.rigid` (the chapter)
and :mod:`rbk_sym.marine` (the marine craft around it), against the thin layer
:mod:`rbk_sym.backend`. ``docs/architecture.md`` shows the layers.

Conventions: ``nu = [u, v, w, p, q, r]``, ``tau = [X, Y, Z, K, M, N]`` in {b}, SI units;
``p = [m, xg, yg, zg, Ix, Iy, Iz, Ixy, Ixz, Iyz]`` with the inertia about the CG.
"""

from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

#: The public API, by the module that defines it. Every name is imported on first use (PEP
#: 562), so ``import rbk_sym.rigid`` loads only the rigid body and its backend, and the
#: controllers, identification and proofs load CasADi's solvers and SymPy's report machinery
#: only when asked for.
_EXPORTS: dict[str, tuple[str, ...]] = {
    "rbk_sym.names": ("P_NAMES",),
    "rbk_sym.rigid.body": ("RigidBody",),
    "rbk_sym.rigid.coriolis": (
        "C_RB_CG", "C_lagrangian", "C_lagrangian_3dof", "C_RB_block_form", "C_RB_co",
        "C_RB_lagrangian", "C_RB_rbody", "coriolis",
    ),
    "rbk_sym.rigid.dynamics": ("nudot", "tau_RB"),
    "rbk_sym.rigid.inertia": (
        "I_b", "I_b_expanded", "I_b_outer", "I_g_from_components", "I_g_from_radii",
    ),
    "rbk_sym.rigid.linear": ("C_RB_lin", "L_matrix", "linss"),
    "rbk_sym.rigid.mass": ("M_RB", "M_RB_CG", "M_RB_inv", "M_RB_inv_apply", "M_RB_property31"),
    "rbk_sym.rigid.skew": ("H", "H_inv", "S"),
    "rbk_sym.rigid.regressor": ("regressor", "pi_from_body", "body_from_pi"),
    "rbk_sym.rigid.sname": ("derive_sname",),
    "rbk_sym.rigid.mss": ("Smtrx", "Hmtrx", "m2c", "rbody"),
    "rbk_sym.marine.waves": ("waveSpectrum", "torsetSpectrum", "waveDirectionalSpectrum"),
    "rbk_sym.marine.wind": ("isherwood72", "blendermann94"),
    "rbk_sym.marine.wave_loads": ("waveForceRAO", "mean_drift"),
    "rbk_sym.estimation.mss": ("EKF_5states", "ins_mekf"),
    "rbk_sym.estimation.ekf": ("ModelEKF", "EKFSettings"),
    "rbk_sym.guidance.mss": ("LOSchi", "ILOSpsi", "ALOSpsi", "ALOS3D", "LOSobserver",
                             "addIntermediateWaypoints"),
    "rbk_sym.guidance.hermite": ("ALOSpsiHermite", "hermiteSpline"),
    "rbk_sym.marine.craft": ("MarineCraft", "StateSpace"),
    "rbk_sym.marine.regressor": ("Structure", "regressor_full"),
    "rbk_sym.marine.simulate": ("simulate",),
    "rbk_sym.marine.linearize": ("linearize", "CraftLinearModel"),
    "rbk_sym.marine.allocation": ("Allocator", "Allocation", "AllocationWeights"),
    "rbk_sym.marine.envelope": ("envelope", "Envelope"),
    "rbk_sym.functions": ("QUANTITIES",),
    "rbk_sym.casadi_model": ("casadi_functions",),
    "rbk_sym.marine.vessel": ("Vessel",),
    "rbk_sym.io.vessel": ("load_vessel", "parse_vessel", "SHIPPED_VESSELS"),
    "rbk_sym.mpc.nmpc": ("NMPC",),
    "rbk_sym.mpc.ocp": ("NMPCSettings", "Ocp"),
    "rbk_sym.mpc.lmpc": ("LinearMPC",),
    "rbk_sym.mpc.export": ("acados_model",),
    "rbk_sym.identify.estimate": ("identify",),
    "rbk_sym.verify": ("run_verification",),
    "rbk_sym.errors": ("NumericalError",),
}  # fmt: skip
_LAZY = {name: module for module, names in _EXPORTS.items() for name in names}
#: Exported names that differ from the name in their module.
_RENAMED = {"casadi_functions": "functions"}


def __getattr__(name: str) -> Any:
    """The lazily exported names of :data:`_EXPORTS` (PEP 562)."""
    if name not in _LAZY:
        raise AttributeError(f"module 'rbk_sym' has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(_LAZY[name]), _RENAMED.get(name, name))
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    """The module's attributes with the lazily exported names."""
    return sorted({*globals(), *__all__})


if TYPE_CHECKING:
    from rbk_sym.casadi_model import functions as casadi_functions
    from rbk_sym.errors import NumericalError
    from rbk_sym.estimation.ekf import EKFSettings, ModelEKF
    from rbk_sym.estimation.mss import EKF_5states, ins_mekf
    from rbk_sym.functions import QUANTITIES
    from rbk_sym.guidance.hermite import ALOSpsiHermite, hermiteSpline
    from rbk_sym.guidance.mss import (
        ALOS3D,
        ALOSpsi,
        ILOSpsi,
        LOSchi,
        LOSobserver,
        addIntermediateWaypoints,
    )
    from rbk_sym.identify.estimate import identify
    from rbk_sym.io.vessel import SHIPPED_VESSELS, load_vessel, parse_vessel
    from rbk_sym.marine.allocation import Allocation, AllocationWeights, Allocator
    from rbk_sym.marine.craft import MarineCraft, StateSpace
    from rbk_sym.marine.envelope import Envelope, envelope
    from rbk_sym.marine.linearize import CraftLinearModel, linearize
    from rbk_sym.marine.regressor import Structure, regressor_full
    from rbk_sym.marine.simulate import simulate
    from rbk_sym.marine.vessel import Vessel
    from rbk_sym.marine.wave_loads import mean_drift, waveForceRAO
    from rbk_sym.marine.waves import torsetSpectrum, waveDirectionalSpectrum, waveSpectrum
    from rbk_sym.marine.wind import blendermann94, isherwood72
    from rbk_sym.mpc.export import acados_model
    from rbk_sym.mpc.lmpc import LinearMPC
    from rbk_sym.mpc.nmpc import NMPC
    from rbk_sym.mpc.ocp import NMPCSettings, Ocp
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
    from rbk_sym.rigid.inertia import (
        I_b,
        I_b_expanded,
        I_b_outer,
        I_g_from_components,
        I_g_from_radii,
    )
    from rbk_sym.rigid.linear import C_RB_lin, L_matrix, linss
    from rbk_sym.rigid.mass import M_RB, M_RB_CG, M_RB_inv, M_RB_inv_apply, M_RB_property31
    from rbk_sym.rigid.mss import Hmtrx, Smtrx, m2c, rbody
    from rbk_sym.rigid.regressor import body_from_pi, pi_from_body, regressor
    from rbk_sym.rigid.skew import H, H_inv, S
    from rbk_sym.rigid.sname import derive_sname
    from rbk_sym.verify import run_verification

#: The same names as :data:`_EXPORTS` (a test keeps them equal).
__all__ = [
    "ALOS3D",
    "C_RB_CG",
    "M_RB",
    "M_RB_CG",
    "NMPC",
    "P_NAMES",
    "QUANTITIES",
    "SHIPPED_VESSELS",
    "ALOSpsi",
    "ALOSpsiHermite",
    "Allocation",
    "AllocationWeights",
    "Allocator",
    "C_RB_block_form",
    "C_RB_co",
    "C_RB_lagrangian",
    "C_RB_lin",
    "C_RB_rbody",
    "C_lagrangian",
    "C_lagrangian_3dof",
    "CraftLinearModel",
    "EKFSettings",
    "EKF_5states",
    "Envelope",
    "H",
    "H_inv",
    "Hmtrx",
    "ILOSpsi",
    "I_b",
    "I_b_expanded",
    "I_b_outer",
    "I_g_from_components",
    "I_g_from_radii",
    "LOSchi",
    "LOSobserver",
    "L_matrix",
    "LinearMPC",
    "M_RB_inv",
    "M_RB_inv_apply",
    "M_RB_property31",
    "MarineCraft",
    "ModelEKF",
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
    "addIntermediateWaypoints",
    "blendermann94",
    "body_from_pi",
    "casadi_functions",
    "coriolis",
    "derive_sname",
    "envelope",
    "hermiteSpline",
    "identify",
    "ins_mekf",
    "isherwood72",
    "linearize",
    "linss",
    "load_vessel",
    "m2c",
    "mean_drift",
    "nudot",
    "parse_vessel",
    "pi_from_body",
    "rbody",
    "regressor",
    "regressor_full",
    "run_verification",
    "simulate",
    "tau_RB",
    "torsetSpectrum",
    "waveDirectionalSpectrum",
    "waveForceRAO",
    "waveSpectrum",
]
