"""The chapter's model as CasADi Functions of ``p`` (SX or MX), for derivatives and codegen.

Inputs: ``p`` (10), ``nu`` (6), ``nu_dot`` (6), ``tau`` (6), ``U`` (1); orders as in
:mod:`rbk_sym.body`. Matrix outputs are 6x6 (CasADi stores them column-major).
"""

from __future__ import annotations

import casadi as ca

from rbk_sym.body import RigidBody

__all__ = ["FUNCTION_NAMES", "functions"]

FUNCTION_NAMES: tuple[str, ...] = (
    "M_RB", "I_b", "C_RB_rbody", "C_RB_co", "C_RB_lagrangian", "coriolis",
    "tau_RB", "nudot", "nudot_jac", "C_RB_lin", "linss",
)  # fmt: skip


def functions(kind: str = "SX") -> dict[str, ca.Function]:
    """One ``casadi.Function`` per quantity, all built from the same symbolic body."""
    body, p = RigidBody.symbolic(kind)
    sym = getattr(ca, kind).sym
    nu, nu_dot, tau, U = sym("nu", 6), sym("nu_dot", 6), sym("tau", 6), sym("U")
    nd = body.nudot(nu, tau)
    A, B = body.linss(U)
    f = {
        "M_RB": ca.Function("M_RB", [p], [body.M_RB()], ["p"], ["M_RB"]),
        "I_b": ca.Function("I_b", [p], [body.I_b()], ["p"], ["I_b"]),
        "C_RB_rbody": ca.Function(
            "C_RB_rbody", [p, nu], [body.C_RB_rbody(nu)], ["p", "nu"], ["C_RB"]
        ),
        "C_RB_co": ca.Function("C_RB_co", [p, nu], [body.C_RB_co(nu)], ["p", "nu"], ["C_RB"]),
        "C_RB_lagrangian": ca.Function(
            "C_RB_lagrangian", [p, nu], [body.C_RB_lagrangian(nu)], ["p", "nu"], ["C_RB"]
        ),
        "coriolis": ca.Function("coriolis", [p, nu], [body.coriolis(nu)], ["p", "nu"], ["C_RB_nu"]),
        "tau_RB": ca.Function(
            "tau_RB", [p, nu, nu_dot], [body.tau_RB(nu, nu_dot)], ["p", "nu", "nu_dot"], ["tau"]
        ),
        "nudot": ca.Function("nudot", [p, nu, tau], [nd], ["p", "nu", "tau"], ["nu_dot"]),
        "nudot_jac": ca.Function(
            "nudot_jac",
            [p, nu, tau],
            [ca.jacobian(nd, nu), ca.jacobian(nd, tau)],
            ["p", "nu", "tau"],
            ["dnudot_dnu", "dnudot_dtau"],
        ),
        "C_RB_lin": ca.Function("C_RB_lin", [p, U], [body.C_RB_lin(U)], ["p", "U"], ["C_RB_lin"]),
        "linss": ca.Function("linss", [p, U], [A, B], ["p", "U"], ["A", "B"]),
    }
    return f
