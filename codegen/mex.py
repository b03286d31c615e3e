"""C MEX functions for MATLAB and GNU Octave (one MEX API), with a ``build.m`` and m-file help.

Each function is an entry of the catalogue (target ``mex`` of :mod:`rbk_sym.functions`), a
routine of CasADi SX printed by :mod:`rbk_sym.codegen.sx_kernel` into
``<prefix>_core.c`` (plain C99, callable without MATLAB), and a MEX gateway that checks its
arguments (real, non-sparse double arrays of the right size, MATLAB-style error identifiers
``rbk:<function>:<argument>``) and returns column vectors and matrices, column-major as MATLAB
stores them. The vessel's functions carry its prefix; ``mss/`` holds ``m2c`` and ``rbody``
with MSS's signatures, for MSS code to call unchanged (put ``mss/`` on the path). A vessel with
``[waves]`` or ``[wind]`` also gets ``<prefix>_wave_loads`` and ``<prefix>_wind_loads``,
gateways of :mod:`rbk_sym.codegen.sea_c`'s C (``<prefix>_sea.c``).
"""

from __future__ import annotations

import textwrap
from dataclasses import dataclass

from rbk_sym.codegen.c_file import comment_safe, kernel_files
from rbk_sym.codegen.routines import Routine, sx_routines
from rbk_sym.codegen.sea_c import sea_files
from rbk_sym.functions import Arg, Model, Quantity, select
from rbk_sym.functions.environment import ENVIRONMENT_LOADS, EnvironmentLoad
from rbk_sym.io.preamble import generated_by, preamble
from rbk_sym.io.templates import render
from rbk_sym.marine.vessel import Vessel

__all__ = ["NAMELENGTHMAX", "MexFunction", "check_mex_prefix", "mex_files", "mex_functions"]

#: MATLAB's ``namelengthmax``: a longer function name is truncated, so the MEX file is not found.
NAMELENGTHMAX = 63


@dataclass(frozen=True)
class MexFunction:
    """One MEX function: its routine (the catalogue's entry as CasADi SX), help and folder."""

    routine: Routine
    help: str
    folder: str = ""

    @property
    def name(self) -> str:
        """The MEX function's name (its file's)."""
        return self.routine.name

    @property
    def ins(self) -> tuple[Arg, ...]:
        """Its inputs, in order."""
        return self.routine.inputs

    @property
    def outs(self) -> tuple[Arg, ...]:
        """Its outputs, in order."""
        return self.routine.outputs

    @property
    def optional(self) -> int:
        """Trailing inputs that may be left out (zeros)."""
        return self.routine.optional


def _help_text(r: Routine, vessel: str) -> str:
    """The m-file help: the call, the equation, then each argument with its units."""
    outs = ", ".join(a.name.upper() for a in r.outputs)
    call = f"{r.name.upper()}({', '.join(a.name.upper() for a in r.inputs)})"
    head = f"[{outs}] = {call}" if len(r.outputs) > 1 else f"{outs} = {call}"
    lines = [f"{head} (vessel {vessel}):", *textwrap.wrap(r.doc, 76)]
    for a, kind in [(a, "in ") for a in r.inputs] + [(a, "out") for a in r.outputs]:
        lines.append(f"  {kind} {a.name.upper()} ({a.rows}x{a.cols}): {a.doc}")
    if r.optional:
        lines.append(f"The last {r.optional} input(s) may be left out (zeros).")
    return "\n".join(lines)


def mex_functions(vessel: Vessel, P: str) -> list[MexFunction]:
    """Every function ``rbk-sym mex`` writes, in catalogue order (target ``mex``).

    The vessel's and the rigid body's carry the prefix (the rigid body's are parametric in
    ``p``); MSS's keep MSS's names and go to ``mss/``.
    """
    model = Model(vessel.body, vessel.model, vessel.actuators)

    def name(q: Quantity) -> str:
        return q.name if q.scope == "mss" else f"{P}_{q.name}"

    out = []
    for r, q in zip(sx_routines("mex", model, name), select("mex", model), strict=True):
        folder = "mss" if q.scope == "mss" else ""
        out.append(MexFunction(r, _help_text(r, comment_safe(vessel.name)), folder))
    return out


def check_mex_prefix(vessel: Vessel, P: str) -> str:
    """``P``, once every MEX function name it makes fits MATLAB's :data:`NAMELENGTHMAX`."""
    model = Model(vessel.body, vessel.model, vessel.actuators)
    longest = max((q.name for q in select("mex", model) if q.scope != "mss"), key=len)
    name = f"{P}_{longest}"
    if len(name) > NAMELENGTHMAX:
        room = NAMELENGTHMAX - len(longest) - 1
        raise ValueError(
            f"prefix: the MEX function {name[:20]}... would be {len(name)} characters, beyond "
            f"MATLAB's namelengthmax {NAMELENGTHMAX}; give a prefix of at most {room} characters"
        )
    return P


def _core_name(f: MexFunction, P: str) -> str:
    return f"{f.name}_core" if f.name.startswith(P) else f"{P}_{f.name}_core"


def _core(funcs: list[MexFunction], P: str, command: str) -> dict[str, str]:
    doc = f"The functions of the {P} MEX files as plain C99 (column-major arrays)."
    names = {f.routine.name: _core_name(f, P) for f in funcs}
    routines = [f.routine for f in funcs]
    return kernel_files(f"{P}_core", doc, command, routines, out_prefix="out_",
                        c_name=lambda r: names[r.name])  # fmt: skip


#: The argument check every gateway holds: a real, full, double array of the size it takes
_CHECK = render("rbk_sym.codegen", "mex_arg.c.in")


def _gateway(f: MexFunction, P: str, command: str) -> str:
    """The MEX gateway of ``f`` (m2c dispatches to its 3-DOF kernel by the size of nu)."""
    n_in, n_opt = len(f.ins), f.optional
    lines = [preamble(f"MEX gateway of {f.name} (MATLAB and GNU Octave).", command).rstrip("\n"),
             "#include <stdio.h>", "#include <string.h>", '#include "mex.h"',
             f'#include "{P}_core.h"', "", _CHECK,
             "void mexFunction(int nlhs, mxArray *plhs[], int nrhs, const mxArray *prhs[]) {",
             *([f"    static const double zeros[{max(a.size for a in f.ins)}] = {{0.0}};"] if n_opt else []),
             "    int j, n_out = nlhs > 1 ? nlhs : 1;",
             f"    if (nrhs < {n_in - n_opt} || nrhs > {n_in})",
             f'        mexErrMsgIdAndTxt("rbk:{f.name}:nargin", "expected {n_in - n_opt}'
             + (f" to {n_in}" if n_opt else "") + ' inputs (got %d).", nrhs);',
             f"    if (nlhs > {len(f.outs)})",
             f'        mexErrMsgIdAndTxt("rbk:{f.name}:nargout", "at most {len(f.outs)} output{"s" if len(f.outs) > 1 else ""} (got %d).", nlhs);']  # fmt: skip
    if f.name == "m2c":
        lines += ['    if (nrhs == 2 && mxGetNumberOfElements(prhs[1]) == 3) {',
                  '        const double *M = arg(prhs[0], 9, 3, "m2c", "M"), *nu = arg(prhs[1], 3, 3, "m2c", "nu");',
                  "        plhs[0] = mxCreateDoubleMatrix(3, 3, mxREAL);",
                  f"        {P}_m2c3_core(M, nu, mxGetPr(plhs[0]));", "        return;", "    }"]  # fmt: skip
    args = []
    for i, a in enumerate(f.ins):
        take = f'arg(prhs[{i}], {a.size}, {a.rows}, "{f.name}", "{a.name}")'
        if i >= n_in - n_opt:
            take = f"nrhs > {i} ? {take} : zeros"
        lines.append(f"    const double *in_{a.name} = {take};")
        args.append(f"in_{a.name}")
    for a in f.outs:  # computed here, then the outputs asked for (at least one) are made
        lines.append(f"    double out_{a.name}[{a.size}];")
    lines.append(f"    {_core_name(f, P)}({', '.join(args + [f'out_{a.name}' for a in f.outs])});")
    lines.append(f"    for (j = 0; j < n_out && j < {len(f.outs)}; j++) {{")
    rows = ", ".join(str(a.rows) for a in f.outs)
    cols = ", ".join(str(a.cols) for a in f.outs)
    ptrs = ", ".join(f"out_{a.name}" for a in f.outs)
    lines += [f"        static const mwSize rows[{len(f.outs)}] = {{{rows}}}, cols[{len(f.outs)}] = {{{cols}}};",
              f"        const double *src[{len(f.outs)}];",
              *[f"        src[{j}] = {p};" for j, p in enumerate(ptrs.split(", "))],
              "        plhs[j] = mxCreateDoubleMatrix(rows[j], cols[j], mxREAL);",
              "        memcpy(mxGetPr(plhs[j]), src[j], rows[j] * cols[j] * sizeof(double));",
              "    }", "}", ""]  # fmt: skip
    return "\n".join(lines)


def _help(f: MexFunction, command: str) -> str:
    head = f.help.split("\n")
    return "\n".join([f"%{head[0]}", *(f"%   {ln}" for ln in head[1:]),
                      "%", "%   Arguments are checked (size, real, full double); errors have the",
                      f"%   identifier rbk:{f.name}:<argument>. {generated_by(command)}", ""])  # fmt: skip


def _build_m(funcs: list[str], P: str, command: str, sea: bool) -> str:
    """``build.m`` (``templates/build.m.in``): every MEX function's source, with the core.

    ``funcs`` are ``folder/name`` or ``name``; ``sea``: the sea's C is compiled in too.
    """
    entries = ";\n".join(f"  '{f.rpartition('/')[0]}', '{f.rpartition('/')[2]}'" for f in funcs)
    cores = ", ".join(f"fullfile(here, '{P}_{n}.c')" for n in ("core", "sea")[: 1 + sea])
    return render("rbk_sym.codegen", "build.m.in", P=P, entries=entries, cores=cores,
                  generated_by=generated_by(command))  # fmt: skip


def _sea_gateway(load: EnvironmentLoad, P: str, command: str) -> tuple[str, str]:
    """The MEX gateway and help of ``<P>_<load.name>`` (:data:`ENVIRONMENT_LOADS`)."""
    state, what, rule = load.part, load.state_doc, load.rule
    outs = [(o.name, o.rows, o.doc) for o in load.outputs]
    macros = [e.macro for e in load.state]
    fn = f"{P}_{load.name}"
    n = len(outs)
    call_outs = ", ".join(f"out_{o}" if rows > 1 else f"&out_{o}" for o, rows, _ in outs)
    gateway = render(
        "rbk_sym.codegen", "mex_sea.c.in", check=_CHECK, P=P, PU=P.upper(), fn=fn, n=n,
        preamble=preamble(f"MEX gateway of {fn} (MATLAB and GNU Octave).", command).rstrip("\n"),
        state=state, macro0=macros[0], macro1=macros[1], rule=rule, call_outs=call_outs,
        plural="s" if n > 1 else "", rows=", ".join(str(r) for _, r, _ in outs),
        out_decls="\n".join(f"    double out_{o}[{rows}];" if rows > 1 else f"    double out_{o};"
                             for o, rows, _ in outs),
        sources="\n".join(f"        src[{j}] = {'' if rows > 1 else '&'}out_{o};"
                           for j, (o, rows, _) in enumerate(outs)),
    )  # fmt: skip
    names = ", ".join(o.upper() for o, _, _ in outs)
    head = f"[{names}]" if n > 1 else names
    text = [f"%{head} = {fn.upper()}(T, ETA, NU, {state.upper()}) (the vessel file's {'sea' if state == 'sea' else 'wind'}):",
            "%   at time T (s), position and Euler angles ETA (6x1) and velocity NU (6x1, {b}).",
            f"%   {state.upper()} (2x1): {what}; left out, the vessel file's.",
            *[f"%   out {o.upper()} ({rows}x1): {d}" for o, rows, d in outs],
            "%", "%   Arguments are checked (size, real, full double); errors have the",
            f"%   identifier rbk:{fn}:<argument>. {generated_by(command)}", ""]  # fmt: skip
    return gateway, "\n".join(text)


def mex_files(vessel: Vessel, P: str, command: str) -> dict[str, str]:
    """The files of ``rbk-sym mex``, by their path under the output folder."""
    funcs = mex_functions(vessel, P)
    files = _core(funcs, P, command)
    built = []
    for f in funcs:
        if f.name == "m2c3":
            continue
        base = f"{f.folder}/{f.name}" if f.folder else f.name
        files[f"{base}.c"] = _gateway(f, P, command)
        files[f"{base}.m"] = _help(f, command)
        built.append(base)
    sea = sea_files(vessel, P, command)
    for rel, text in sea.items():
        files[rel.rpartition("/")[2]] = text
    for load in ENVIRONMENT_LOADS:
        if load.of(vessel) is not None:
            kind = load.name
            files[f"{P}_{kind}.c"], files[f"{P}_{kind}.m"] = _sea_gateway(load, P, command)
            built.append(f"{P}_{kind}")
    files["build.m"] = _build_m(built, P, command, bool(sea))
    return files
