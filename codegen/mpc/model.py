"""``P_model.h``, ``P_model.c``: the C controller's model, its Jacobians and its stage QP data.

Printed from CasADi's SX graphs by :mod:`rbk_sym.codegen.sx_kernel` in the controller's
arithmetic (``P_real``: float or double, ``rbk-sym mpc-c --real``).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from rbk_sym.codegen.routines import sx_routines
from rbk_sym.functions import Model
from rbk_sym.io.preamble import preamble
from rbk_sym.io.templates import render
from rbk_sym.mpc.ocp import Ocp
from rbk_sym.mpc.rti_qp import stage_cost
from rbk_sym.names import Real

__all__ = ["NOTE", "c_ints", "model_files", "real_typedef", "z_columns"]

NOTE = "Dense matrices are column-major (CasADi's and HPIPM's convention): M[i + rows*j]."


def c_ints(a: Sequence[int] | np.ndarray) -> str:
    """The integers of ``a`` as a C initializer list (``0`` for none)."""
    return ", ".join(str(int(v)) for v in a) or "0"


def real_typedef(P: str, real: Real) -> str:
    """``typedef <real> P_real;``, guarded: each header of the controller may declare it."""
    PU = P.upper()
    return "\n".join([f"#ifndef {PU}_REAL_DEFINED", f"#define {PU}_REAL_DEFINED",
                      f"typedef {real} {P}_real; /* rbk-sym mpc-c --real */", "#endif"])  # fmt: skip


def z_columns(o: Ocp) -> list[int]:
    """The structure of each column of a stage's ``Z = [B A]`` (``B`` first), from ``df/dx``.

    ``r >= 0``: the unit column ``e_r`` (a state ``f`` does not depend on: RK4 carries it
    unchanged, exactly); ``-2``: zero (the rate states ``u_prev``, which no dynamics read);
    ``-1``: dense (every input's column).
    """
    import casadi as ca

    ss, d = o.model.ss, o.dims
    x, u, th = ca.SX.sym("x", ss.nx), ca.SX.sym("u", ss.n_u), ca.SX.sym("th", ss.n_p)
    f = ss.f(x, u, th) if ss.n_p else ss.f(x, u)
    Jx = ca.jacobian(f, x).sparsity()
    empty = [Jx.colind()[c + 1] == Jx.colind()[c] for c in range(ss.nx)]
    a = [c if empty[c] else -1 for c in range(ss.nx)] + [-2] * (d.nz - ss.nx)
    return [-1] * d.nv + a


def model_files(o: Ocp, P: str, command: str, real: Real = "double") -> dict[str, str]:
    """``P_model.h`` and ``P_model.c`` in ``real`` arithmetic.

    ``f``, ``f_jac`` (the nonzeros of its Jacobians) and ``qp_cost`` (a stage's Gauss-Newton
    blocks and rows).
    """
    ss = o.model.ss
    # the catalogue's target mpc_c: f, f_jac (its Jacobians' nonzeros only) and qp_cost
    r_f, r_j, r_c = sx_routines(
        "mpc_c", Model(ss=ss, stage_cost=stage_cost(o)), lambda q: f"{P}_{q.name}"
    )
    Jx, Ju = r_j.exprs[1], r_j.exprs[2]
    k_f, k_j, k_c = (r.kernel(real=real) for r in (r_f, r_j, r_c))
    PU, R = P.upper(), f"{P}_real"
    xs, us = ", ".join(ss.state_names), ", ".join(ss.input_names)
    doc = f"The model of {P}.c: x = [{xs}], u = [{us}]."
    sig_x = f"const {R} *x, const {R} *u, const {R} *theta"
    cost_args = ", ".join(f"{R} *{a.name}" for a in r_c.outputs)
    sig_c = ", ".join([*(f"const {R} *{a.name}" for a in r_c.inputs), cost_args])
    pre = preamble(doc, command, notes=(NOTE,)).rstrip("\n")

    def body(k: tuple[str, ...]) -> str:
        return "\n".join("    " + ln for ln in k)

    jr, jc = c_ints(Jx.sparsity().row()), c_ints(Jx.sparsity().get_col())
    ur, uc = c_ints(Ju.sparsity().row()), c_ints(Ju.sparsity().get_col())
    values = dict(preamble=pre, P=P, PU=PU, R=R, sig_x=sig_x, sig_c=sig_c,
                  n_jx=max(1, Jx.nnz()), n_ju=max(1, Ju.nnz()), nnz_jx=Jx.nnz(), nnz_ju=Ju.nnz(),
                  flops_f=k_f.flops, flops_j=k_j.flops, flops_c=k_c.flops)  # fmt: skip
    h = render("rbk_sym.codegen", "mpc_model.h.in", real_typedef=real_typedef(P, real), **values)
    c = render("rbk_sym.codegen", "mpc_model.c.in", jx_row=jr, jx_col=jc, ju_row=ur, ju_col=uc,
               body_f=body(k_f.lines), body_j=body(k_j.lines), body_c=body(k_c.lines), **values)  # fmt: skip
    return {f"{P}_model.h": h, f"{P}_model.c": c}
