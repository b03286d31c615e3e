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
from dataclasses import dataclass, replace

from rbk_sym.codegen.c_file import comment_safe, kernel_files
from rbk_sym.codegen.routines import Routine, sx_routines
from rbk_sym.codegen.sea_c import sea_files
from rbk_sym.functions import Arg, Model, Quantity, select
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


@dataclass(frozen=True, kw_only=True)
class _Gateway:
    """What one MEX gateway checks, calls and returns: a routine's core or a load's C."""

    name: str
    doc: str
    #: the C header the gateway includes
    header: str
    ins: tuple[Arg, ...]
    outs: tuple[Arg, ...]
    #: trailing inputs that may be left out, and what stands in for them (a C array, its
    #: length and its initializer)
    optional: int = 0
    default: tuple[str, int, str] = ("zeros", 0, "{0.0}")
    #: what a left-out input is, in the help
    default_doc: str = "zeros"
    #: inputs whose entries must be finite
    finite: tuple[str, ...] = ()
    #: the call, its C statements (the inputs ``in_<name>``, the outputs ``out_<name>``)
    call: str = ""
    #: statements before the inputs are read (m2c's 3-DOF case)
    special: tuple[str, ...] = ()


def _help_text(g: _Gateway, vessel: str) -> str:
    """The m-file help: the call, the equation, then each argument with its units."""
    outs = ", ".join(a.name.upper() for a in g.outs)
    call = f"{g.name.upper()}({', '.join(a.name.upper() for a in g.ins)})"
    head = f"[{outs}] = {call}" if len(g.outs) > 1 else f"{outs} = {call}"
    lines = [f"{head} (vessel {vessel}):", *textwrap.wrap(g.doc, 76)]
    for a, kind in [(a, "in ") for a in g.ins] + [(a, "out") for a in g.outs]:
        lines.append(f"  {kind} {a.name.upper()} ({a.rows}x{a.cols}): {a.doc}")
    if g.optional:
        lines.append(f"The last {g.optional} input(s) may be left out ({g.default_doc}).")
    return "\n".join(lines)


def mex_functions(vessel: Vessel, P: str) -> list[MexFunction]:
    """Every function ``rbk-sym mex`` writes, in catalogue order (target ``mex``).

    The vessel's and the rigid body's carry the prefix (the rigid body's are parametric in
    ``p``); MSS's keep MSS's names and go to ``mss/``.
    """
    model = Model.of(vessel)

    def name(q: Quantity) -> str:
        return q.name if q.scope == "mss" else f"{P}_{q.name}"

    out = []
    entries = [q for q in select("mex", model) if q.scope != "environment"]  # those: sea_c's C
    for r, q in zip(sx_routines("mex", model, name), entries, strict=True):
        folder = "mss" if q.scope == "mss" else ""
        out.append(
            MexFunction(r, _help_text(_routine_gateway(r, P), comment_safe(vessel.name)), folder)
        )
    return out


def check_mex_prefix(vessel: Vessel, P: str) -> str:
    """``P``, once every MEX function name it makes fits MATLAB's :data:`NAMELENGTHMAX`."""
    model = Model.of(vessel)
    longest = max((q.name for q in select("mex", model) if q.scope != "mss"), key=len)
    name = f"{P}_{longest}"
    if len(name) > NAMELENGTHMAX:
        room = NAMELENGTHMAX - len(longest) - 1
        raise ValueError(
            f"prefix: the MEX function {name[:20]}... would be {len(name)} characters, beyond "
            f"MATLAB's namelengthmax {NAMELENGTHMAX}; give a prefix of at most {room} characters"
        )
    return P


def _core_name(name: str, P: str) -> str:
    """The plain C function behind the MEX function ``name`` (MSS's names get the prefix)."""
    return f"{name}_core" if name.startswith(P) else f"{P}_{name}_core"


def _core(funcs: list[MexFunction], P: str, command: str) -> dict[str, str]:
    doc = f"The functions of the {P} MEX files as plain C99 (column-major arrays)."
    names = {f.routine.name: _core_name(f.name, P) for f in funcs}
    routines = [f.routine for f in funcs]
    return kernel_files(f"{P}_core", doc, command, routines, out_prefix="out_",
                        c_name=lambda r: names[r.name])  # fmt: skip


#: The argument check every gateway holds: a real, full, double array of the size it takes
_CHECK = render("rbk_sym.codegen", "mex_arg.c.in")


def _routine_gateway(r: Routine, P: str) -> _Gateway:
    """The gateway of a catalogue routine: its core, the zeros for what is left out."""
    core = _core_name(r.name, P)
    args = [f"in_{a.name}" for a in r.inputs] + [f"out_{a.name}" for a in r.outputs]
    special: tuple[str, ...] = ()
    if r.name == "m2c":  # MSS's m2c takes nu = [u v r] too: its 3-DOF kernel
        special = tuple(render("rbk_sym.codegen", "mex_m2c3.c.in", P=P).splitlines())
    return _Gateway(name=r.name, doc=r.doc, header=f"{P}_core.h", ins=r.inputs, outs=r.outputs,
                    optional=r.optional, default=("zeros", max((a.size for a in r.inputs), default=0), "{0.0}"),
                    call=f"{core}({', '.join(args)});",
                    special=special)  # fmt: skip


def _load_gateway(q: Quantity, P: str) -> _Gateway:
    """The gateway of an environment entry ``<P>_<name>``: its state defaults to the file's."""
    load = q.load
    assert load is not None
    fn, st = f"{P}_{q.name}", load.part
    ins = tuple(replace(a, doc=f"{a.doc}; left out, the vessel file's") if a.name == st else a
                for a in q.input_args())  # fmt: skip
    outs = q.output_args()
    args = ", ".join(["in_t[0]", "in_eta", "in_nu", f"in_{st}", *(f"out_{o.name}" for o in outs)])
    call = (f"if ({fn}({args}) != 0)\n"
            f'        mexErrMsgIdAndTxt("rbk:{fn}:{st}", "{load.rule}.");')  # fmt: skip
    default = "{" + ", ".join(f"{P.upper()}_{e.macro}" for e in load.state) + "}"
    return _Gateway(name=fn, doc=q.doc,
                    header=f"{P}_sea.h", ins=ins, outs=outs, optional=1, default=(f"file_{st}", 2, default),
                    default_doc="the vessel file's", finite=("t", "eta", "nu"), call=call)  # fmt: skip


def _lines(lines: list[str] | tuple[str, ...]) -> str:
    """Lines, each ended: a placeholder that may be empty (``templates/mex_gateway.c.in``)."""
    return "".join(f"{ln}\n" for ln in lines)


def _gateway(g: _Gateway, command: str) -> str:
    """The MEX gateway ``g``: arguments checked, the call made, the outputs asked for returned.

    Its C is ``templates/mex_gateway.c.in``.
    """
    n_in, n_opt, fn = len(g.ins), g.optional, g.name
    name, size, init = g.default
    inputs = []
    for i, a in enumerate(g.ins):
        take = f'arg(prhs[{i}], {a.size}, {a.rows}, "{fn}", "{a.name}")'
        if i >= n_in - n_opt:
            take = f"nrhs > {i} ? {take} : {name}"
        inputs.append(f"    const double *in_{a.name} = {take};")
    finite = [f'    for (j = 0; j < {a.size}; j++) if (!mxIsFinite(in_{a.name}[j])) '
              f'mexErrMsgIdAndTxt("rbk:{fn}:{a.name}", "{a.name} must be finite.");'
              for a in g.ins if a.name in g.finite]  # fmt: skip
    return render(
        "rbk_sym.codegen", "mex_gateway.c.in", fn=fn, header=g.header, check=_CHECK,
        preamble=preamble(f"MEX gateway of {fn} (MATLAB and GNU Octave).", command).rstrip("\n"),
        defaults=_lines([f"    static const double {name}[{size}] = {init};"] if n_opt else []),
        n_min=n_in - n_opt, n_in=n_in, up_to=f" to {n_in}" if n_opt else "",
        n_out=len(g.outs), plural="s" if len(g.outs) > 1 else "", special=_lines(g.special),
        inputs=_lines(inputs), finite=_lines(finite), call=g.call,
        # computed here, then the outputs asked for (at least one) are made
        out_decls="\n".join(f"    double out_{a.name}[{a.size}];" for a in g.outs),
        rows=", ".join(str(a.rows) for a in g.outs), cols=", ".join(str(a.cols) for a in g.outs),
        sources="\n".join(f"        src[{j}] = out_{a.name};" for j, a in enumerate(g.outs)),
    )  # fmt: skip


def _help(name: str, help_text: str, command: str) -> str:
    head = help_text.split("\n")
    return "\n".join([f"%{head[0]}", *(f"%   {ln}" for ln in head[1:]),
                      "%", "%   Arguments are checked (size, real, full double); errors have the",
                      f"%   identifier rbk:{name}:<argument>. {generated_by(command)}", ""])  # fmt: skip


def _build_m(funcs: list[str], P: str, command: str, sea: bool) -> str:
    """``build.m`` (``templates/build.m.in``): every MEX function's source, with the core.

    ``funcs`` are ``folder/name`` or ``name``; ``sea``: the sea's C is compiled in too.
    """
    entries = ";\n".join(f"  '{f.rpartition('/')[0]}', '{f.rpartition('/')[2]}'" for f in funcs)
    cores = ", ".join(f"fullfile(here, '{P}_{n}.c')" for n in ("core", "sea")[: 1 + sea])
    return render("rbk_sym.codegen", "build.m.in", P=P, entries=entries, cores=cores,
                  generated_by=generated_by(command))  # fmt: skip


def mex_files(vessel: Vessel, P: str, command: str) -> dict[str, str]:
    """The files of ``rbk-sym mex``, by their path under the output folder."""
    funcs = mex_functions(vessel, P)
    files = _core(funcs, P, command)
    built = []
    for f in funcs:
        if f.name == "m2c3":
            continue
        base = f"{f.folder}/{f.name}" if f.folder else f.name
        files[f"{base}.c"] = _gateway(_routine_gateway(f.routine, P), command)
        files[f"{base}.m"] = _help(f.name, f.help, command)
        built.append(base)
    sea = sea_files(vessel, P, command)
    for rel, text in sea.items():
        files[rel.rpartition("/")[2]] = text
    for q in select("mex", Model.of(vessel)):
        if q.scope == "environment":
            g = _load_gateway(q, P)
            files[f"{g.name}.c"] = _gateway(g, command)
            files[f"{g.name}.m"] = _help(g.name, _help_text(g, comment_safe(vessel.name)), command)
            built.append(g.name)
    files["build.m"] = _build_m(built, P, command, bool(sea))
    return files
