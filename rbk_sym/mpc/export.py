"""The model in the shape acados expects.

``acados_model`` returns the CasADi symbols and expressions an ``AcadosModel`` takes
(``x``, ``u``, ``xdot``, ``f_expl_expr``, ``f_impl_expr``, ``name``), without importing acados.
The controller as standalone C is ``rbk-sym mpc-c`` (:mod:`rbk_sym.codegen.mpc.controller`).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from rbk_sym.functions import Model, select
from rbk_sym.marine.craft import MarineCraft
from rbk_sym.names import Attitude, Dofs

__all__ = ["AcadosModelExport", "acados_model"]


@dataclass(frozen=True)
class AcadosModelExport:
    """Fields for ``acados_template.AcadosModel``: assign each one to the model of that name."""

    name: str
    x: ca.SX
    u: ca.SX
    xdot: ca.SX
    f_expl_expr: ca.SX
    f_impl_expr: ca.SX


def acados_model(
    craft: MarineCraft, name: str = "rbk_vessel", attitude: Attitude = "euler", dofs: Dofs = "6dof"
) -> AcadosModelExport:
    """The vessel's ``x_dot = f(x, tau)`` as explicit and implicit acados dynamics.

    ``f`` is the catalogue's entry of target ``acados`` (:func:`rbk_sym.functions.select`).
    """
    if not name.isidentifier():
        raise ValueError(f"name: must be a valid identifier (got {name!r})")
    ss = craft.state_space("SX", attitude=attitude, dofs=dofs)
    x, u, theta = ca.SX.sym("x", ss.nx), ca.SX.sym("u", ss.n_u), ca.SX.sym("theta", ss.n_p)
    xdot = ca.SX.sym("xdot", ss.nx)
    model = Model(ss=ss)
    (q,) = select("acados", model)  # the catalogue's f(x, u, theta)
    (f,) = q.build(model, {"xs": x, "u": u, "theta": theta})
    return AcadosModelExport(name, x, u, xdot, f, xdot - f)
