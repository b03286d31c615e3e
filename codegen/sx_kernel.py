"""A CasADi SX function's algorithm as C statements, printed by this tool.

CasADi builds the expression graph (the model with the vessel's constants folded, RK4, and
its sparse Jacobians by algorithmic differentiation); this module prints that graph, one
``const double`` per operation, with :func:`~rbk_sym.codegen.printer.float_literal` constants inlined
and each output written densely, column-major. No CasADi code generator, no work vector.
"""

from __future__ import annotations

from collections.abc import Sequence

import casadi as ca

from rbk_sym.codegen.printer import CType, Kernel, count_flops, float_literal

__all__ = ["sx_kernel"]

_UNARY = {
    ca.OP_NEG: "-{0}", ca.OP_SQ: "{0} * {0}", ca.OP_TWICE: "2.0 * {0}", ca.OP_INV: "1.0 / {0}",
    ca.OP_SQRT: "sqrt({0})", ca.OP_SIN: "sin({0})", ca.OP_COS: "cos({0})",
    ca.OP_TAN: "tan({0})", ca.OP_EXP: "exp({0})", ca.OP_LOG: "log({0})",
    ca.OP_FABS: "fabs({0})", ca.OP_TANH: "tanh({0})", ca.OP_ATAN: "atan({0})",
    ca.OP_ASIN: "asin({0})", ca.OP_ACOS: "acos({0})", ca.OP_FLOOR: "floor({0})",
    ca.OP_CEIL: "ceil({0})", ca.OP_ASSIGN: "{0}", ca.OP_NOT: "({0} == 0.0 ? 1.0 : 0.0)",
    # CasADi's sign(0) is 0
    ca.OP_SIGN: "({0} > 0.0 ? 1.0 : ({0} < 0.0 ? -1.0 : 0.0))",
}  # fmt: skip
_BINARY = {
    ca.OP_ADD: "{0} + {1}", ca.OP_SUB: "{0} - {1}", ca.OP_MUL: "{0} * {1}",
    ca.OP_DIV: "{0} / {1}", ca.OP_POW: "pow({0}, {1})", ca.OP_CONSTPOW: "pow({0}, {1})",
    ca.OP_ATAN2: "atan2({0}, {1})", ca.OP_FMIN: "fmin({0}, {1})", ca.OP_FMAX: "fmax({0}, {1})",
    ca.OP_COPYSIGN: "copysign({0}, {1})", ca.OP_HYPOT: "hypot({0}, {1})",
    ca.OP_LT: "({0} < {1} ? 1.0 : 0.0)", ca.OP_LE: "({0} <= {1} ? 1.0 : 0.0)",
    ca.OP_EQ: "({0} == {1} ? 1.0 : 0.0)", ca.OP_NE: "({0} != {1} ? 1.0 : 0.0)",
    ca.OP_IF_ELSE_ZERO: "({0} != 0.0 ? {1} : 0.0)",
}  # fmt: skip


def _literal(x: float) -> str:
    s = float_literal(x)
    return f"({s})" if s.startswith("-") else s


def sx_kernel(
    f: ca.Function,
    in_names: Sequence[str],
    out_names: Sequence[str],
    sparse: Sequence[str] = (),
    real: CType = "double",
) -> Kernel:
    """C statements evaluating the SX function ``f``: inputs ``in_names[i][nz]``, outputs dense.

    Locals are ``const <real>`` (``casadi_real`` in a file with CasADi's ABI).

    Every output is written in full, column-major (its structural zeros as ``0.0``), but those
    named in ``sparse``, which get their nonzeros only, in CasADi's (column-major) order. An
    operation this printer does not know raises ``ValueError`` naming it.
    """
    if not f.is_a("SXFunction"):
        raise ValueError(f"{f.name()}: must be an SX function")
    if len(in_names) != f.n_in() or len(out_names) != f.n_out():
        raise ValueError(f"{f.name()}: one name per input and output")
    dense = [f.sparsity_out(i) for i in range(f.n_out())]
    index = [
        list(range(sp.nnz())) if name in sparse
        else [c * sp.size1() + r for r, c in zip(sp.row(), sp.get_col(), strict=True)]
        for sp, name in zip(dense, out_names, strict=True)
    ]  # fmt: skip
    slot: dict[int, str] = {}
    # (name assigned or None for an output store, the C line, the names it reads)
    stmts: list[tuple[str | None, str, tuple[str, ...]]] = []
    input_of: dict[str, int] = {}
    written: list[set[int]] = [set() for _ in dense]
    for k in range(f.n_instructions()):
        op, ins, outs = f.instruction_id(k), f.instruction_input(k), f.instruction_output(k)
        if op == ca.OP_INPUT:
            slot[outs[0]] = name = f"a{k}"
            input_of[name] = ins[0]
            stmts.append((name, f"const {real} {name} = {in_names[ins[0]]}[{ins[1]}];", ()))
        elif op == ca.OP_OUTPUT:
            i = index[outs[0]][outs[1]]
            written[outs[0]].add(i)
            src = slot[ins[0]]
            stmts.append((None, f"{out_names[outs[0]]}[{i}] = {src};", (src,)))
        elif op == ca.OP_CONST:
            slot[outs[0]] = _literal(float(f.instruction_constant(k)))
        elif op in _UNARY or op in _BINARY:
            fmt = _UNARY.get(op) or _BINARY[op]
            args = tuple(slot[i] for i in ins)
            slot[outs[0]] = name = f"a{k}"
            stmts.append((name, f"const {real} {name} = {fmt.format(*args)};", args))
        else:
            raise ValueError(f"{f.name()}: CasADi operation {op} has no C form here")
    live: set[str] = set()  # CasADi keeps operations no output needs: leave them out
    keep = []
    for target, line, deps in reversed(stmts):
        if target is None or target in live:
            live.update(deps)
            keep.append(line)
    lines = keep[::-1]
    used_inputs = {i for n, i in input_of.items() if n in live}
    for j, sp in enumerate(dense):  # structural zeros, written so outputs are dense
        if out_names[j] in sparse:
            continue
        for i in sorted(set(range(sp.numel())) - written[j]):
            lines.append(f"{out_names[j]}[{i}] = 0.0;")
    pre = [f"(void){n};" for i, n in enumerate(in_names) if i not in used_inputs]
    pre += [f"(void){n};" for n, sp in zip(out_names, dense, strict=True) if sp.numel() == 0]
    body = pre + lines
    return Kernel(
        tuple(body),
        count_flops([ln for ln in body if "=" in ln and "[" not in ln.split("=", 1)[1]]),
    )
