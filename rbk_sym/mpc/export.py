"""Exports of the controller: the model in the shape acados expects, and the RTI step as C.

``acados_model`` returns the CasADi symbols and expressions an ``AcadosModel`` takes
(``x``, ``u``, ``xdot``, ``f_expl_expr``, ``f_impl_expr``, ``name``), without importing acados.

``export_rti_c`` writes one RTI step of an :class:`~rbk_sym.mpc.ocp.Ocp` as C: the
stage linearizations and a Gauss-Newton QP solved by CasADi's qrqp (plain C, only libm), with
CasADi's function ABI (``rti_step(w, x0, r, u_ref, theta) -> (w_next, u0)``, ``r`` the
``N + 1`` stage references one after the other, heading unwrapped by the caller) and a small
driver that applies it in a loop.
"""

from __future__ import annotations

import tempfile
from dataclasses import dataclass
from pathlib import Path

import casadi as ca

from rbk_sym.io.atomic import write_files_atomically
from rbk_sym.io.preamble import preamble
from rbk_sym.io.templates import render
from rbk_sym.marine.craft import MarineCraft
from rbk_sym.mpc.ocp import Ocp
from rbk_sym.mpc.rti_qp import linearization, sparse_qp

__all__ = ["AcadosModelExport", "acados_model", "export_rti_c", "rti_step_function"]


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
    craft: MarineCraft, name: str = "rbk_vessel", attitude: str = "euler", dofs: str = "6dof"
) -> AcadosModelExport:
    """The vessel's ``x_dot = f(x, tau)`` as explicit and implicit acados dynamics."""
    if not name.isidentifier():
        raise ValueError(f"name: must be a valid identifier (got {name!r})")
    ss = craft.state_space("SX", attitude=attitude, dofs=dofs)  # type: ignore[arg-type]
    x, u = ca.SX.sym("x", ss.nx), ca.SX.sym("u", ss.n_u)
    xdot = ca.SX.sym("xdot", ss.nx)
    f = ss.f(x, u)
    return AcadosModelExport(name, x, u, xdot, f, xdot - f)


def rti_step_function(ocp: Ocp) -> ca.Function:
    """The RTI step of ``ocp`` with a qrqp QP (plain C).

    ``(w, x0, r, u_ref, theta) -> (w_next, u0)``; ``r`` holds the ``N + 1`` stage references.
    """
    if ocp.settings.solver != "rti":
        raise ValueError("solver: the exported controller must use 'rti'")
    N, nz, nu, nx = ocp.N, ocp.nz, ocp.n_u, ocp.nx
    sqp = sparse_qp(ocp, linearization(ocp))
    qp = ca.conic("rti_qp", "qrqp", {"h": sqp.H_sp, "a": sqp.A_sp},
                  {"print_iter": False, "print_header": False, "error_on_fail": False, "max_iter": 1000})  # fmt: skip
    w = ca.MX.sym("w", ocp.nw)
    x0, r = ca.MX.sym("x0", nx), ca.MX.sym("r", nx * (N + 1))
    ur, th = ca.MX.sym("u_ref", nu), ca.MX.sym("theta", ocp.n_p)
    z0 = ca.vertcat(x0, w[nx:nz]) if ocp.rate else x0  # the previous input is in the plan
    h, g, a, lba, uba, lbx, ubx = sqp.data(w, z0, ca.reshape(r, nx, N + 1), ur, th)
    w_new = w + qp(h=h, g=g, a=a, lba=lba, uba=uba, lbx=lbx, ubx=ubx)["x"]
    return ca.Function(
        "rti_step",
        [w, x0, r, ur, th],
        [w_new, w_new[nz : nz + nu]],
        ["w", "x0", "r", "u_ref", "theta"],
        ["w_next", "u0"],
    )


def export_rti_c(ocp: Ocp, out_dir: str | Path) -> list[Path]:
    """Write ``rti_step.c``, ``rti_step.h`` and ``rti_driver.c`` for ``ocp`` into ``out_dir``."""
    f = rti_step_function(ocp)
    cg = ca.CodeGenerator("rti_step.c", {"with_header": True})
    cg.add(f)
    with tempfile.TemporaryDirectory() as tmp:
        cg.generate(tmp + "/")
        text_h = Path(tmp, "rti_step.h").read_text()
        text_c = Path(tmp, "rti_step.c").read_text()
    sz = f.sz_iw(), f.sz_w()
    what = "Applies the exported RTI controller in a loop: reads x0 and the reference\nfrom stdin, prints u0 of each step."
    driver = render(
        "rbk_sym.mpc", "rti_driver.c.in", preamble=preamble(what, "rbk_sym.mpc.export.export_rti_c(ocp, out_dir)"),
        nw=ocp.nw, nx=ocp.nx, nu=ocp.n_u, step=ocp.nz + ocp.nv, N=ocp.N,
        n_p=max(1, ocp.n_p), theta=", ".join(f"{v:.17g}" for v in ocp.theta0) or "0",
        iw=max(1, sz[0]), ww=max(1, sz[1]), sz_arg=f.sz_arg(), sz_res=f.sz_res(),
    )  # fmt: skip
    return write_files_atomically(
        out_dir, {"rti_step.c": text_c, "rti_step.h": text_h, "rti_driver.c": driver}
    )
