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

__all__ = ["comment_safe", "kernel_files", "render_header", "render_source"]

_PRELUDE = """#ifndef casadi_real
#define casadi_real double
#endif
#ifndef casadi_int
#define casadi_int long long int
#endif
#ifndef CASADI_SYMBOL_EXPORT
#if defined(_WIN32) || defined(__WIN32__) || defined(__CYGWIN__)
#define CASADI_SYMBOL_EXPORT __declspec(dllexport)
#elif defined(__GNUC__)
#define CASADI_SYMBOL_EXPORT __attribute__((visibility("default")))
#else
#define CASADI_SYMBOL_EXPORT
#endif
#endif
"""


def comment_safe(text: str) -> str:
    """Text that cannot leave a C comment or string.

    Printable ASCII without quotes, ``/*`` or ``*/`` (gcc's -Wcomment); at most 120 characters.
    """
    t = re.sub(r"[^A-Za-z0-9 _.,:;=+()\[\]<>/~-]", "_", text)
    return t.replace("*/", "_/").replace("/*", "/_")[:120]


def _banner(what: str, command: str) -> str:
    return preamble(what, command, notes=(COLUMN_MAJOR,))


def _eval_sig(r: Routine) -> str:
    ins = [f"const casadi_real {a.name}[{a.size}]" for a in r.inputs]
    outs = [f"casadi_real {a.name}[{a.size}]" for a in r.outputs]
    return f"int {r.name}_eval({', '.join(ins + outs)})"


def render_header(guard: str, what: str, command: str, routines: Sequence[Routine]) -> str:
    """The C header of ``routines``: declarations with each array's size, units and layout."""
    out = [_banner(what, command), f"#ifndef {guard}", f"#define {guard}", "", _PRELUDE]
    out += ["#ifdef __cplusplus", 'extern "C" {', "#endif", ""]
    for r in routines:
        out.append(f"/* {r.name}: {r.doc}")
        for a in r.inputs:
            out.append(f" *   in  {a.name}[{a.size}]: {a.doc}")
        for a in r.outputs:
            out.append(f" *   out {a.name}[{a.size}]: {a.doc}")
        out.append(" * Returns 0. Reentrant; inputs may alias outputs. */")
        out.append(f"{_eval_sig(r)};")
        out.append(
            f"CASADI_SYMBOL_EXPORT int {r.name}(const casadi_real** arg, casadi_real** res, "
            "casadi_int* iw, casadi_real* w, int mem);"
        )
        for decl in _abi_decls(r.name):
            out.append(decl + ";")
        out.append("")
    out += ["#ifdef __cplusplus", "}", "#endif", "", f"#endif /* {guard} */", ""]
    return "\n".join(out)


def _abi_decls(n: str) -> list[str]:
    e = "CASADI_SYMBOL_EXPORT "
    return [
        f"{e}int {n}_alloc_mem(void)",
        f"{e}int {n}_init_mem(int mem)",
        f"{e}void {n}_free_mem(int mem)",
        f"{e}int {n}_checkout(void)",
        f"{e}void {n}_release(int mem)",
        f"{e}void {n}_incref(void)",
        f"{e}void {n}_decref(void)",
        f"{e}casadi_int {n}_n_in(void)",
        f"{e}casadi_int {n}_n_out(void)",
        f"{e}casadi_real {n}_default_in(casadi_int i)",
        f"{e}const char* {n}_name_in(casadi_int i)",
        f"{e}const char* {n}_name_out(casadi_int i)",
        f"{e}const casadi_int* {n}_sparsity_in(casadi_int i)",
        f"{e}const casadi_int* {n}_sparsity_out(casadi_int i)",
        f"{e}int {n}_work(casadi_int* sz_arg, casadi_int* sz_res, casadi_int* sz_iw, casadi_int* sz_w)",
    ]


def _switch(items: Sequence[str], fmt: str, default: str) -> list[str]:
    lines = ["  switch (i) {"]
    lines += [f"    case {k}: return {fmt.format(x)};" for k, x in enumerate(items)]
    lines += [f"    default: return {default};", "  }"]
    return lines


def _routine_source(r: Routine) -> tuple[list[str], int]:
    k = r.kernel(real="casadi_real")
    n = r.name
    out = [f"/* {n}: {r.doc} ({k.flops} flops) */", f"{_eval_sig(r)} {{"]
    out += [f"  {ln}" for ln in k.lines]
    out += ["  return 0;", "}", ""]
    # Sparsity patterns: CasADi's compact dense form {nrow, ncol, 1}.
    for kind, args in (("in", r.inputs), ("out", r.outputs)):
        for j, a in enumerate(args):
            out.append(f"static const casadi_int {n}_s{kind}{j}[3] = {{{a.rows}, {a.cols}, 1}};")
    if r.inputs:  # what a null input pointer reads, as CasADi does
        zero = max(a.size for a in r.inputs)
        out.append(f"static const casadi_real {n}_zero[{zero}] = {{0}};")
    out.append("")
    call = ", ".join(
        [f"arg[{j}] ? arg[{j}] : {n}_zero" for j in range(len(r.inputs))]
        + [f"res[{j}] ? res[{j}] : o{j}" for j in range(len(r.outputs))]
    )
    out += [
        f"CASADI_SYMBOL_EXPORT int {n}(const casadi_real** arg, casadi_real** res, "
        "casadi_int* iw, casadi_real* w, int mem) {",
    ]
    out += [f"  casadi_real o{j}[{a.size}];" for j, a in enumerate(r.outputs)]
    if not r.inputs:
        out.append("  (void)arg;")
    out += ["  (void)iw;", "  (void)w;", "  (void)mem;", f"  return {n}_eval({call});", "}", ""]
    out += [
        f"CASADI_SYMBOL_EXPORT int {n}_alloc_mem(void) {{ return 0; }}",
        f"CASADI_SYMBOL_EXPORT int {n}_init_mem(int mem) {{ (void)mem; return 0; }}",
        f"CASADI_SYMBOL_EXPORT void {n}_free_mem(int mem) {{ (void)mem; }}",
        f"CASADI_SYMBOL_EXPORT int {n}_checkout(void) {{ return 0; }}",
        f"CASADI_SYMBOL_EXPORT void {n}_release(int mem) {{ (void)mem; }}",
        f"CASADI_SYMBOL_EXPORT void {n}_incref(void) {{}}",
        f"CASADI_SYMBOL_EXPORT void {n}_decref(void) {{}}",
        f"CASADI_SYMBOL_EXPORT casadi_int {n}_n_in(void) {{ return {len(r.inputs)}; }}",
        f"CASADI_SYMBOL_EXPORT casadi_int {n}_n_out(void) {{ return {len(r.outputs)}; }}",
        f"CASADI_SYMBOL_EXPORT casadi_real {n}_default_in(casadi_int i) {{ (void)i; return 0; }}",
        "",
        f"CASADI_SYMBOL_EXPORT const char* {n}_name_in(casadi_int i) {{",
        *_switch([a.name for a in r.inputs], '"{}"', "0"),
        "}",
        f"CASADI_SYMBOL_EXPORT const char* {n}_name_out(casadi_int i) {{",
        *_switch([a.name for a in r.outputs], '"{}"', "0"),
        "}",
        f"CASADI_SYMBOL_EXPORT const casadi_int* {n}_sparsity_in(casadi_int i) {{",
        *_switch([f"{n}_sin{j}" for j in range(len(r.inputs))], "{}", "0"),
        "}",
        f"CASADI_SYMBOL_EXPORT const casadi_int* {n}_sparsity_out(casadi_int i) {{",
        *_switch([f"{n}_sout{j}" for j in range(len(r.outputs))], "{}", "0"),
        "}",
        f"CASADI_SYMBOL_EXPORT int {n}_work(casadi_int* sz_arg, casadi_int* sz_res, "
        "casadi_int* sz_iw, casadi_int* sz_w) {",
        f"  if (sz_arg) *sz_arg = {len(r.inputs)};",
        f"  if (sz_res) *sz_res = {len(r.outputs)};",
        "  if (sz_iw) *sz_iw = 0;",
        "  if (sz_w) *sz_w = 0;",
        "  return 0;",
        "}",
        "",
    ]
    return out, k.flops


def render_source(
    header: str, what: str, command: str, routines: Sequence[Routine]
) -> tuple[str, dict[str, int]]:
    """The C source and the flop count of each routine's kernel."""
    body: list[str] = []
    flops: dict[str, int] = {}
    for r in routines:
        lines, f = _routine_source(r)
        body += lines
        flops[r.name] = f
    text = "\n".join(body)
    libm = any(f"{fn}(" in text for fn in ("sin", "cos", "fabs", "sqrt"))
    head = [_banner(what, command)] + (["#include <math.h>", ""] if libm else [])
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
    guard = f"{base.upper()}_H"
    pre = preamble(doc, command, notes=(COLUMN_MAJOR,)).rstrip("\n")
    h = "\n".join([pre, f"#ifndef {guard}", f"#define {guard}", "", *decl, "", "#endif", ""])
    c = "\n".join([pre, f'#include "{base}.h"', "", "#include <math.h>", "", *defs])
    return {f"{base}.h": h, f"{base}.c": c}
