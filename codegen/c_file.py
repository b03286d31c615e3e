"""File assembly: a C header and source per function family.

File assembly: a header and a source per function family, CasADi's external ABI and plain
fixed-size wrappers around one kernel per routine.

The CasADi ABI (``NAME``, ``NAME_work``, ``NAME_n_in``, ``NAME_sparsity_in``, ...) uses
``casadi_int`` (default ``long long int``) and ``casadi_real`` (default ``double``), so
``casadi.external("NAME", "lib.so")`` and acados load the functions. Dense matrices are
column-major, as in CasADi.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Sequence

from rbk_sym.codegen.routines import Routine
from rbk_sym.io.preamble import COLUMN_MAJOR, preamble
from rbk_sym.io.templates import render

__all__ = ["banner", "comment_safe", "kernel_files", "render_header", "render_source"]

#: CasADi's types and export macro, unless the includer has them
_PRELUDE = render("rbk_sym.codegen", "casadi_prelude.h.in")


def comment_safe(text: str) -> str:
    """Text that cannot leave a C comment or string.

    Printable ASCII without quotes, ``/*`` or ``*/`` (gcc's -Wcomment); at most 120 characters.
    """
    t = re.sub(r"[^A-Za-z0-9 _.,:;=+()\[\]<>/~-]", "_", text)
    return t.replace("*/", "_/").replace("/*", "/_")[:120]


def banner(what: str, command: str) -> str:
    """The first comment of a file of the C library: ``what``, the command, the storage note."""
    return preamble(what, command, notes=(COLUMN_MAJOR,))


def _params(r: Routine) -> str:
    ins = [f"const casadi_real {a.name}[{a.size}]" for a in r.inputs]
    outs = [f"casadi_real {a.name}[{a.size}]" for a in r.outputs]
    return ", ".join(ins + outs)


def _eval_sig(r: Routine) -> str:
    return f"int {r.name}_eval({_params(r)})"


def render_header(guard: str, what: str, command: str, routines: Sequence[Routine]) -> str:
    """The C header of ``routines``: declarations with each array's size, units and layout.

    Each routine's are ``templates/casadi_abi.h.in``: its ``_eval`` and CasADi's ABI.
    """
    out = [banner(what, command), f"#ifndef {guard}", f"#define {guard}", "", _PRELUDE]
    out += ["#ifdef __cplusplus", 'extern "C" {', "#endif", ""]
    for r in routines:
        args = [f" *   in  {a.name}[{a.size}]: {a.doc}" for a in r.inputs]
        args += [f" *   out {a.name}[{a.size}]: {a.doc}" for a in r.outputs]
        out.append(render("rbk_sym.codegen", "casadi_abi.h.in", n=r.name, doc=r.doc,
                          args="\n".join(args), eval_sig=_eval_sig(r)).rstrip("\n") + "\n")  # fmt: skip
    out += ["#ifdef __cplusplus", "}", "#endif", "", f"#endif /* {guard} */", ""]
    return "\n".join(out)


def _switch(items: Sequence[str], fmt: str, default: str) -> str:
    lines = ["  switch (i) {"]
    lines += [f"    case {k}: return {fmt.format(x)};" for k, x in enumerate(items)]
    lines += [f"    default: return {default};", "  }"]
    return "\n".join(lines)


def _routine_source(r: Routine) -> tuple[str, int]:
    """A routine's ``_eval`` and its CasADi ABI (``templates/casadi_abi.c.in``), its flops."""
    k = r.kernel(real="casadi_real")
    n = r.name
    # Sparsity patterns: CasADi's compact dense form {nrow, ncol, 1}.
    sparsity = [f"static const casadi_int {n}_s{kind}{j}[3] = {{{a.rows}, {a.cols}, 1}};"
                for kind, args in (("in", r.inputs), ("out", r.outputs))
                for j, a in enumerate(args)]  # fmt: skip
    if r.inputs:  # what a null input pointer reads, as CasADi does
        sparsity.append(
            f"static const casadi_real {n}_zero[{max(a.size for a in r.inputs)}] = {{0}};"
        )
    call = ", ".join(
        [f"arg[{j}] ? arg[{j}] : {n}_zero" for j in range(len(r.inputs))]
        + [f"res[{j}] ? res[{j}] : o{j}" for j in range(len(r.outputs))]
    )
    text = render(
        "rbk_sym.codegen", "casadi_abi.c.in", n=n, doc=r.doc, flops=k.flops,
        eval_sig=_eval_sig(r), body="\n".join(f"  {ln}" for ln in k.lines),
        params=_params(r),
        names=", ".join(a.name for a in [*r.inputs, *r.outputs]),
        sparsity="\n".join(sparsity), call=call, n_in=len(r.inputs), n_out=len(r.outputs),
        out_decls="\n".join(f"  casadi_real o{j}[{a.size}];" for j, a in enumerate(r.outputs)),
        void_arg="" if r.inputs else "  (void)arg;\n",
        names_in=_switch([a.name for a in r.inputs], '"{}"', "0"),
        names_out=_switch([a.name for a in r.outputs], '"{}"', "0"),
        sparsity_in=_switch([f"{n}_sin{j}" for j in range(len(r.inputs))], "{}", "0"),
        sparsity_out=_switch([f"{n}_sout{j}" for j in range(len(r.outputs))], "{}", "0"),
    )  # fmt: skip
    return text, k.flops


def render_source(
    header: str, what: str, command: str, routines: Sequence[Routine]
) -> tuple[str, dict[str, int]]:
    """The C source and the flop count of each routine's kernel."""
    body: list[str] = []
    flops: dict[str, int] = {}
    for r in routines:
        text, f = _routine_source(r)
        body.append(text)
        flops[r.name] = f
    text = "\n".join(body)
    libm = any(f"{fn}(" in text for fn in ("sin", "cos", "fabs", "sqrt"))
    head = [banner(what, command)] + (["#include <math.h>", ""] if libm else [])
    return "\n".join([*head, f'#include "{header}"', "", text]), flops


def kernel_files(
    base: str,
    doc: str,
    command: str,
    routines: Sequence[Routine],
    *,
    out_prefix: str = "",
    dense: bool = False,
    c_name: Callable[[Routine], str] | None = None,
) -> dict[str, str]:
    """``<base>.h`` and ``<base>.c``: each routine as a plain C99 function, no CasADi ABI.

    ``void <name>(const double *<in>..., double *<out_prefix><out>...)``, arrays column-major;
    ``c_name`` names the C function of a routine (default: the routine's name); ``dense``
    writes every output in full. The frame of the MEX core and the FMU's model.
    """
    name = c_name or (lambda r: r.name)
    decl, defs = [], []
    for r in routines:
        sig = ", ".join(
            [f"const double *{a.name}" for a in r.inputs]
            + [f"double *{out_prefix}{a.name}" for a in r.outputs]
        )
        k = r.kernel(out_prefix, dense=dense)
        decl.append(f"/* {r.name}: {comment_safe(r.doc)} ({k.flops} flops). */")
        decl.append(f"void {name(r)}({sig});")
        body = "\n".join("    " + ln for ln in k.lines)
        defs.append(f"void {name(r)}({sig}) {{\n{body}\n}}\n")
    pre = preamble(doc, command, notes=(COLUMN_MAJOR,)).rstrip("\n")
    h = render("rbk_sym.codegen", "kernels.h.in", preamble=pre, guard=f"{base.upper()}_H",
               declarations="\n".join(decl))  # fmt: skip
    c = render("rbk_sym.codegen", "kernels.c.in", preamble=pre, base=base,
               definitions="\n".join(defs))  # fmt: skip
    return {f"{base}.h": h, f"{base}.c": c}
