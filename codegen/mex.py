"""C MEX functions for MATLAB and GNU Octave (one MEX API), with a ``build.m`` and m-file help.

Each function is a CasADi SX function printed by :mod:`rbk_sym.codegen.sx_kernel` into
``<prefix>_core.c`` (plain C99, callable without MATLAB), and a MEX gateway that checks its
arguments (real, non-sparse double arrays of the right size, MATLAB-style error identifiers
``rbk:<function>:<argument>``) and returns column vectors and matrices, column-major as MATLAB
stores them. The vessel's functions carry its prefix; ``mss/`` holds ``m2c`` and ``rbody``
with MSS's signatures, for MSS code to call unchanged (put ``mss/`` on the path).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from rbk_sym.backend import backend_for
from rbk_sym.codegen.sx_kernel import sx_kernel
from rbk_sym.io.preamble import generated_by, preamble
from rbk_sym.io.vessel import Vessel
from rbk_sym.marine.kinematics import Rzyx
from rbk_sym.rigid.body import RigidBody
from rbk_sym.rigid.mss import m2c, rbody

__all__ = ["MexFunction", "mex_files", "mex_functions"]


@dataclass(frozen=True)
class Arg:
    """An argument: its name, its number of entries and its MATLAB shape (rows, cols)."""

    name: str
    n: int
    shape: tuple[int, int]


@dataclass(frozen=True)
class MexFunction:
    """One MEX function: its SX kernel, arguments, help text and defaults of trailing inputs."""

    name: str
    fn: ca.Function
    ins: tuple[Arg, ...]
    outs: tuple[Arg, ...]
    help: str
    #: Trailing inputs that may be left out, and their value (zeros)
    optional: int = 0
    folder: str = ""


def _v(n: int) -> tuple[int, int]:
    return (n, 1)


def _vessel_functions(vessel: Vessel, P: str) -> list[MexFunction]:
    craft = vessel.model
    acts = vessel.actuators
    ss = craft.state_space("SX", actuators=acts)
    ss_tau = craft.state_space("SX")
    nu, tau, eta = ca.SX.sym("nu", 6), ca.SX.sym("tau", 6), ca.SX.sym("eta", 6)
    b = backend_for(nu)
    nud = craft.nudot(b, eta[:3], Rzyx(eta[3], eta[4], eta[5]), nu, tau)
    x, u, U = ca.SX.sym("x", 12), ca.SX.sym("u", ss.n_u), ca.SX.sym("U")
    x0 = ca.vertcat(ca.DM.zeros(6), U, ca.DM.zeros(5))
    f0 = ss_tau.f(x0, ca.DM.zeros(6))
    A = ca.jacobian(ss_tau.f(x, tau), x)
    Bt = ca.jacobian(ss_tau.f(x, tau), tau)
    sub = lambda e: ca.substitute([e], [x, tau], [x0, ca.DM.zeros(6)])[0]  # noqa: E731
    tau0 = -ca.DM(craft.M()) @ f0[6:]  # nu_dot = M^-1 (tau - F) + ...: affine in tau
    names = ", ".join(ss.input_names)
    return [
        MexFunction(f"{P}_nudot", ca.Function("nudot", [nu, tau, eta], [nud]),
                    (Arg("nu", 6, _v(6)), Arg("tau", 6, _v(6)), Arg("eta", 6, _v(6))),
                    (Arg("nudot", 6, _v(6)),),
                    f"NUDOT = {P.upper()}_NUDOT(NU, TAU, ETA) is nu_dot (6x1: m/s^2, rad/s^2, in {{b}}) of\n"
                    f"vessel {vessel.name} at the velocity NU = [u v w p q r] (m/s, rad/s), the\n"
                    "generalized force TAU = [X Y Z K M N] (N, N m) and the pose\n"
                    "ETA = [x y z phi theta psi] (m, rad; default zeros), the full model\n"
                    "M nu_dot + C(nu) nu + D(nu) nu + g(eta) = tau with its current.", optional=1),
        MexFunction(f"{P}_xdot", ca.Function("xdot", [x, u], [ss.f(x, u)]),
                    (Arg("x", 12, _v(12)), Arg("u", ss.n_u, _v(ss.n_u))), (Arg("xdot", 12, _v(12)),),
                    f"XDOT = {P.upper()}_XDOT(X, U) is x_dot (12x1) of vessel {vessel.name}, X = [eta; nu]\n"
                    f"(Euler angles, m, rad, m/s, rad/s), U = [{names}]."),
        MexFunction(f"{P}_linss", ca.Function("linss", [U], [sub(A), sub(Bt), tau0]),
                    (Arg("U", 1, (1, 1)),),
                    (Arg("A", 144, (12, 12)), Arg("B", 72, (12, 6)), Arg("tau0", 6, _v(6))),
                    f"[A, B, TAU0] = {P.upper()}_LINSS(U) linearizes vessel {vessel.name} about eta = 0,\n"
                    "nu = [U 0 0 0 0 0] (m/s): x_dot = A (x - x0) + B (tau - TAU0) + [J nu0; 0],\n"
                    "x = [eta; nu], tau the generalized force; TAU0 holds the trim."),
    ]  # fmt: skip


def _body_functions(P: str) -> list[MexFunction]:
    p, nu = ca.SX.sym("p", 10), ca.SX.sym("nu", 6)
    body = RigidBody.from_p(p)
    return [
        MexFunction(f"{P}_M_RB", ca.Function("M_RB", [p], [body.M_RB()]), (Arg("p", 10, _v(10)),),
                    (Arg("M_RB", 36, (6, 6)),),
                    f"M = {P.upper()}_M_RB(P) is the rigid-body mass matrix (3.44) about the CO, P =\n"
                    "[m xg yg zg Ix Iy Iz Ixy Ixz Iyz] (kg, m, kg m^2 about the CG)."),
        MexFunction(f"{P}_C_RB", ca.Function("C_RB", [p, nu], [body.C_RB_lagrangian(nu)]),
                    (Arg("p", 10, _v(10)), Arg("nu", 6, _v(6))), (Arg("C_RB", 36, (6, 6)),),
                    f"C = {P.upper()}_C_RB(P, NU) is C_RB(nu) of Theorem 3.2 (what MSS m2c(M_RB, nu)\n"
                    "returns), P as for M_RB, NU = [u v w p q r]."),
    ]  # fmt: skip


def _mss_functions() -> list[MexFunction]:
    M6, nu6, M3, nu3 = (ca.SX.sym(n, k) for n, k in (("M", 36), ("nu", 6), ("M", 9), ("nu", 3)))
    m, R44, R55, R66 = (ca.SX.sym(n) for n in ("m", "R44", "R55", "R66"))
    nu2, r_bg = ca.SX.sym("nu2", 3), ca.SX.sym("r_bg", 3)
    MRB, CRB = rbody(m, R44, R55, R66, nu2, r_bg)
    return [
        MexFunction("m2c", ca.Function("m2c6", [M6, nu6], [m2c(ca.reshape(M6, 6, 6), nu6)]),
                    (Arg("M", 36, (6, 6)), Arg("nu", 6, _v(6))), (Arg("C", 36, (6, 6)),),
                    "C = M2C(M, NU) is MSS's m2c: the Coriolis-centripetal matrix of the inertia M\n"
                    "(6x6, NU 6x1; or 3x3 with NU = [u v r], MSS's 3-DOF form).", folder="mss"),
        MexFunction("m2c3", ca.Function("m2c3", [M3, nu3], [m2c(ca.reshape(M3, 3, 3), nu3)]),
                    (Arg("M", 9, (3, 3)), Arg("nu", 3, _v(3))), (Arg("C", 9, (3, 3)),),
                    "(the 3-DOF case of m2c)", folder="mss"),
        MexFunction("rbody", ca.Function("rbody", [m, R44, R55, R66, nu2, r_bg], [MRB, CRB]),
                    (Arg("m", 1, (1, 1)), Arg("R44", 1, (1, 1)), Arg("R55", 1, (1, 1)),
                     Arg("R66", 1, (1, 1)), Arg("nu2", 3, _v(3)), Arg("r_bg", 3, _v(3))),
                    (Arg("MRB", 36, (6, 6)), Arg("CRB", 36, (6, 6))),
                    "[MRB, CRB] = RBODY(M, R44, R55, R66, NU2, R_BG) is MSS's rbody: the rigid-body\n"
                    "matrices of mass M (kg) with radii of gyration R44, R55, R66 (m) about the CG,\n"
                    "angular velocity NU2 = [p q r] (rad/s) and the CG R_BG from the CO (m);\n"
                    "CRB = H' C_CG H.", folder="mss"),
    ]  # fmt: skip


def mex_functions(vessel: Vessel, P: str) -> list[MexFunction]:
    """Every function ``rbk-sym mex`` writes, in order."""
    return [*_vessel_functions(vessel, P), *_body_functions(P), *_mss_functions()]


def _core_name(f: MexFunction, P: str) -> str:
    return f"{f.name}_core" if f.name.startswith(P) else f"{P}_{f.name}_core"


def _core(funcs: list[MexFunction], P: str, command: str) -> tuple[str, str]:
    doc = f"The functions of the {P} MEX files as plain C99 (column-major arrays)."
    decl, defs = [], []
    for f in funcs:
        cname = _core_name(f, P)
        sig = ", ".join(
            [f"const double *{a.name}" for a in f.ins] + [f"double *out_{a.name}" for a in f.outs]
        )
        k = sx_kernel(f.fn, [a.name for a in f.ins], [f"out_{a.name}" for a in f.outs])
        decl.append(f"/* {f.name} ({k.flops} flops). */\nvoid {cname}({sig});")
        defs.append(f"void {cname}({sig}) {{\n" + "\n".join("    " + ln for ln in k.lines) + "\n}")
    guard = f"{P.upper()}_CORE_H"
    h = "\n".join([preamble(doc, command).rstrip("\n"), f"#ifndef {guard}", f"#define {guard}", "",
                   *decl, "", "#endif", ""])  # fmt: skip
    c = "\n".join([preamble(doc, command).rstrip("\n"), f'#include "{P}_core.h"', "",
                   "#include <math.h>", "", *defs, ""])  # fmt: skip
    return h, c


_CHECK = """static const double *arg(const mxArray *a, mwSize n, mwSize rows, const char *fn, const char *name) {
    char id[96];
    if (!mxIsDouble(a) || mxIsComplex(a) || mxIsSparse(a)) {
        snprintf(id, sizeof id, "rbk:%s:%s", fn, name);
        mexErrMsgIdAndTxt(id, "%s must be a real, full double array.", name);
    }
    if (mxGetNumberOfElements(a) != n || (rows > 1 && n > rows && (mxGetM(a) != rows || mxGetN(a) != n / rows))) {
        snprintf(id, sizeof id, "rbk:%s:%s", fn, name);
        if (rows > 1 && n > rows)
            mexErrMsgIdAndTxt(id, "%s must be %dx%d (got %dx%d).", name, (int)rows, (int)(n / rows), (int)mxGetM(a), (int)mxGetN(a));
        mexErrMsgIdAndTxt(id, "%s must have %d elements (got %d).", name, (int)n, (int)mxGetNumberOfElements(a));
    }
    return mxGetPr(a);
}
"""


def _gateway(f: MexFunction, P: str, command: str) -> str:
    """The MEX gateway of ``f`` (m2c dispatches to its 3-DOF kernel by the size of nu)."""
    n_in, n_opt = len(f.ins), f.optional
    lines = [preamble(f"MEX gateway of {f.name} (MATLAB and GNU Octave).", command).rstrip("\n"),
             "#include <stdio.h>", "#include <string.h>", '#include "mex.h"',
             f'#include "{P}_core.h"', "", _CHECK,
             "void mexFunction(int nlhs, mxArray *plhs[], int nrhs, const mxArray *prhs[]) {",
             *([f"    static const double zeros[{max(a.n for a in f.ins)}] = {{0.0}};"] if n_opt else []),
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
        take = f'arg(prhs[{i}], {a.n}, {a.shape[0]}, "{f.name}", "{a.name}")'
        if i >= n_in - n_opt:
            take = f"nrhs > {i} ? {take} : zeros"
        lines.append(f"    const double *in_{a.name} = {take};")
        args.append(f"in_{a.name}")
    for a in f.outs:  # computed here, then the outputs asked for (at least one) are made
        lines.append(f"    double out_{a.name}[{a.n}];")
    lines.append(f"    {_core_name(f, P)}({', '.join(args + [f'out_{a.name}' for a in f.outs])});")
    lines.append(f"    for (j = 0; j < n_out && j < {len(f.outs)}; j++) {{")
    rows = ", ".join(str(a.shape[0]) for a in f.outs)
    cols = ", ".join(str(a.shape[1]) for a in f.outs)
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


def _build_m(funcs: list[MexFunction], P: str, command: str) -> str:
    entries = ";\n".join(f"  '{f.folder}', '{f.name}'" for f in funcs if f.name != "m2c3")
    return f"""function build()
%BUILD  Compile the {P} MEX functions here: mex in MATLAB, mkoctfile --mex in GNU Octave.
%   {generated_by(command)}
here = fileparts(mfilename('fullpath'));
core = fullfile(here, '{P}_core.c');
names = {{
{entries}
}};
octave = exist('OCTAVE_VERSION', 'builtin') ~= 0;
for k = 1:size(names, 1)
  d = fullfile(here, names{{k, 1}});
  src = fullfile(d, [names{{k, 2}} '.c']);
  if octave
    mkoctfile('--mex', ['-I' here], '-o', fullfile(d, names{{k, 2}}), src, core);
  else
    mex(['-I' here], '-outdir', d, src, core);
  end
end
rehash();  % the MEX files now shadow their help-only m-files
end
"""


def mex_files(vessel: Vessel, P: str, command: str) -> dict[str, str]:
    """The files of ``rbk-sym mex``, by their path under the output folder."""
    funcs = mex_functions(vessel, P)
    h, c = _core(funcs, P, command)
    files = {f"{P}_core.h": h, f"{P}_core.c": c, "build.m": _build_m(funcs, P, command)}
    for f in funcs:
        if f.name == "m2c3":
            continue
        base = f"{f.folder}/{f.name}" if f.folder else f.name
        files[f"{base}.c"] = _gateway(f, P, command)
        files[f"{base}.m"] = _help(f, command)
    return files
