"""``P_model.h``, ``P_model.c``: the C controller's model, its Jacobians and its stage QP data.

Printed from CasADi's SX graphs by :mod:`rbk_sym.codegen.sx_kernel` in the controller's
arithmetic (``P_real``: float or double, ``rbk-sym mpc-c --real``).
"""

from __future__ import annotations

from collections.abc import Sequence

import casadi as ca
import numpy as np

from rbk_sym.codegen.routines import sx_routines
from rbk_sym.functions import Model
from rbk_sym.io.preamble import preamble
from rbk_sym.mpc.ocp import Ocp
from rbk_sym.mpc.rti_qp import stage_cost
from rbk_sym.names import Real

__all__ = ["NOTE", "c_ints", "model_files", "real_typedef"]

NOTE = "Dense matrices are column-major (CasADi's and HPIPM's convention): M[i + rows*j]."


def c_ints(a: Sequence[int] | np.ndarray) -> str:
    """The integers of ``a`` as a C initializer list (``0`` for none)."""
    return ", ".join(str(int(v)) for v in a) or "0"


def real_typedef(P: str, real: Real) -> str:
    """``typedef <real> P_real;``, guarded: each header of the controller may declare it."""
    PU = P.upper()
    return "\n".join([f"#ifndef {PU}_REAL_DEFINED", f"#define {PU}_REAL_DEFINED",
                      f"typedef {real} {P}_real; /* rbk-sym mpc-c --real */", "#endif"])  # fmt: skip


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
    h = "\n".join([
        preamble(doc, command, notes=(NOTE,)).rstrip("\n"),
        f"#ifndef {PU}_MODEL_H", f"#define {PU}_MODEL_H", "", real_typedef(P, real), "",
        f"#define {PU}_NNZ_JX {Jx.nnz()} /* nonzeros of d f/d x */",
        f"#define {PU}_NNZ_JU {Ju.nnz()} /* nonzeros of d f/d u */",
        f"/* Row and column of each nonzero of d f/d x and d f/d u, in the order {P}_f_jac writes them. */",
        f"extern const int {P}_jx_row[{max(1, Jx.nnz())}], {P}_jx_col[{max(1, Jx.nnz())}];",
        f"extern const int {P}_ju_row[{max(1, Ju.nnz())}], {P}_ju_col[{max(1, Ju.nnz())}];",
        f"/* x_dot = f(x, u, theta) ({k_f.flops} flops). */",
        f"void {P}_f({sig_x}, {R} *f);",
        f"/* f and the nonzeros of its Jacobians ({k_j.flops} flops). */",
        f"void {P}_f_jac({sig_x}, {R} *f, {R} *jx, {R} *ju);",
        f"/* A stage's Gauss-Newton Hessian blocks, gradients and constraint rows about (z, v) ({k_c.flops} flops). */",
        f"void {P}_qp_cost({sig_c});",
        "", "#endif", "",
    ])  # fmt: skip

    def body(k: tuple[str, ...]) -> str:
        return "\n".join("    " + ln for ln in k)

    def pattern(sp: ca.Sparsity) -> tuple[str, str]:
        return c_ints(sp.row()), c_ints(sp.get_col())

    (jr, jc), (ur, uc) = pattern(Jx.sparsity()), pattern(Ju.sparsity())
    c = "\n".join([
        preamble(doc, command, notes=(NOTE,)).rstrip("\n"),
        f'#include "{P}_model.h"', "", "#include <math.h>", "",
        f"const int {P}_jx_row[{max(1, Jx.nnz())}] = {{{jr}}};",
        f"const int {P}_jx_col[{max(1, Jx.nnz())}] = {{{jc}}};",
        f"const int {P}_ju_row[{max(1, Ju.nnz())}] = {{{ur}}};",
        f"const int {P}_ju_col[{max(1, Ju.nnz())}] = {{{uc}}};", "",
        f"void {P}_f({sig_x}, {R} *f) {{", body(k_f.lines), "}", "",
        f"void {P}_f_jac({sig_x}, {R} *f, {R} *jx, {R} *ju) {{", body(k_j.lines), "}", "",
        f"void {P}_qp_cost({sig_c}) {{", body(k_c.lines), "}", "",
    ])  # fmt: skip
    return {f"{P}_model.h": h, f"{P}_model.c": c}
