"""Flops, ns per call and callgrind instructions per call of rbk-sym's emitted C against CasADi's
codegen of the naive matrix form (and SymForce's, when a SymForce Python is given), and against
the hand-written floors of ``benchmarks/c/floor.c`` (their outputs compared too), in one run.

    python benchmarks/codegen_bench.py [--calls N] [--symforce-python PATH] [--no-callgrind]
    python benchmarks/codegen_bench.py --times [--repeat N]

``--times``: the wall time of ``rbk-sym generate`` for every shipped vessel and of the CMake
configure of ``rbk-sym mpc-c``'s output, each in a fresh process as a user runs them, against
``python -c "import rbk_sym.cli"`` in the same run as the baseline, and ``generate`` against
``show`` of the same vessel (goal: at most 4 times).

The chapter's example vessel (products of inertia zero). Functions compared:

- ``C_RB(nu) nu`` parametric in p: ``rbk_coriolis`` vs ``(H^T C_RB^CG H)(p, nu) nu``;
- ``nu_dot`` vessel-specialized: ``rbk_example_nudot_RB`` vs ``solve(M_RB, tau - C_RB(nu) nu)``;
- ``d nu_dot / d nu`` vessel-specialized: ``rbk_example_nudot_RB_jac`` vs CasADi's jacobian;
- ``nu_dot`` parametric: ``rbk_nudot_RB`` vs ``solve(M_RB(p), tau - C_RB(p, nu) nu)``;
- the regressor ``Y(nu, nu_dot)``: ``rbk_regressor_RB`` vs CasADi's ``jacobian`` of the same
  ``M_RB(pi) nu_dot + C_RB(nu) nu`` with respect to ``pi`` (the harness passes its
  ``tau`` array as ``nu_dot``).

Flops are adds, subtracts, multiplies, divides and negations in the emitted C, counted the same
way for every generator (:func:`rbk_sym.codegen.printer.count_flops`). Timings go through CasADi's
external-function ABI for both, compiled with gcc -O2.
"""

from __future__ import annotations

import argparse
import json
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import casadi as ca
import numpy as np
import sympy as sp

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from rbk_sym import RigidBody, load_vessel  # noqa: E402
from rbk_sym.codegen.printer import count_flops  # noqa: E402
from rbk_sym.codegen.project import generate_files  # noqa: E402
from rbk_sym.rigid.regressor import regressor, tau_RB_pi  # noqa: E402

#: (label, ours, casadi name, hand-derived floor, SymForce 0.12 flops, CasADi flops), the last
#: two as counted with this script's counter in an earlier run with --symforce-python (SymForce
#: 0.12 in a venv of its own); shown in parentheses when SymForce is not measured in this run.
ROWS = [
    ("C_RB(nu) nu, parametric", "rbk_coriolis", "cas_coriolis", 60, 126, 144),
    ("nu_dot, vessel-specialized", "rbk_example_nudot_RB", "cas_nudot_v", 60, 116, 126),
    (
        "d nu_dot/d nu, vessel-specialized",
        "rbk_example_nudot_RB_jac",
        "cas_nudot_jac_v",
        30,
        46,
        317,
    ),
    ("nu_dot, parametric (goal < 170)", "rbk_nudot_RB", "cas_nudot_p", None, None, None),
    ("regressor Y(nu, nu_dot), 6x10", "rbk_regressor_RB", "cas_regressor", None, 48, None),
]


def naive_casadi() -> list[ca.Function]:
    """The matrix form as a user would write it in CasADi SX."""
    body, p = RigidBody.symbolic("SX")
    nu, tau = ca.SX.sym("nu", 6), ca.SX.sym("tau", 6)
    vb = load_vessel().body
    num = RigidBody(ca.SX(vb.m), ca.SX(ca.DM(vb.r_bg)), ca.SX(ca.DM(vb.I_g)))
    nd_v = ca.solve(num.M_RB(), tau - num.C_RB_rbody(nu) @ nu)
    nd_p = ca.solve(body.M_RB(), tau - body.C_RB_rbody(nu) @ nu)
    pi = ca.SX.sym("pi", 10)
    return [
        ca.Function("cas_coriolis", [p, nu], [body.C_RB_rbody(nu) @ nu]),
        ca.Function("cas_nudot_v", [nu, tau], [nd_v]),
        ca.Function("cas_nudot_jac_v", [nu, tau], [ca.jacobian(nd_v, nu)]),
        ca.Function("cas_nudot_p", [p, nu, tau], [nd_p]),
        ca.Function("cas_regressor", [nu, tau], [ca.jacobian(tau_RB_pi(pi, nu, tau), pi)]),
    ]


def casadi_flops(c_file: Path, funcs: list[ca.Function]) -> dict[str, int]:
    """Flops in each CasADi-generated function body (casadi_f<k>, in the order added)."""
    text = c_file.read_text()
    out = {}
    for k, f in enumerate(funcs):
        body = text.split(f"static int casadi_f{k}(")[1].split("\n}\n")[0]
        lines = [ln for ln in body.splitlines()[1:] if "=" in ln and "arg[" not in ln]
        lines = [ln.split("res[", 1)[0] if ln.strip().startswith("if (res") else ln for ln in lines]
        # A sqrt (CasADi's symbolic QR) counts as one operation too.
        out[f.name()] = count_flops([ln for ln in lines if "=" in ln]) + body.count("sqrt(")
    return out


HARNESS = r"""
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
typedef int (*fn_t)(const double**, double**, long long*, double*, int);
%(decls)s
static fn_t find(const char* name) {
%(table)s
  return 0;
}
int main(int argc, char** argv) {
  const char* name = argv[1];
  long calls = atol(argv[2]);
  int timed = argc > 3 && argv[3][0] == 't', show = argc > 3 && argv[3][0] == 'p';
  double p[10] = {1000, 10, 0, 1, 1e5, 4e5, 2.5e4, 0, 0, 0};
  double nu[6] = {8, 0.5, 0.1, 0.2, -0.3, 0.2}, tau[6] = {1000, 10, 20, 30, 40, 50};
  double out[72] = {0}, out2[36] = {0}, acc = 0;
  const double* arg_p[3] = {p, nu, tau};
  const double* arg_v[2] = {nu, tau};
  double* res[2] = {out, out2};
  fn_t f = find(name);
  int parametric = strstr(name, "_p") != 0 || strcmp(name, "rbk_coriolis") == 0 ||
                   strcmp(name, "cas_coriolis") == 0 || strcmp(name, "rbk_nudot_RB") == 0;
  struct timespec t0, t1;
  long i;
  if (!f) return 2;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  for (i = 0; i < calls; ++i) {
    nu[0] += 1e-9;  /* new input each call: nothing can be hoisted */
    f(parametric ? arg_p : arg_v, res, 0, 0, 0);
    acc += out[1];
  }
  clock_gettime(CLOCK_MONOTONIC, &t1);
  if (show)
    for (i = 0; i < 36; ++i) printf("%%.17g\n", out[i]);
  if (timed) printf("%%.3f\n", ((t1.tv_sec - t0.tv_sec) * 1e9 + (t1.tv_nsec - t0.tv_nsec)) / calls);
  return acc == 12345.678 ? 3 : 0;
}
"""


#: The hand-written floors (``benchmarks/c/floor.c``), by the routine of ours each is a floor of
HAND = {
    "rbk_coriolis": "hand_coriolis_p",
    "rbk_example_nudot_RB": "hand_nudot_v",
    "rbk_example_nudot_RB_jac": "hand_nudot_jac_v",
}
FLOOR_C = Path(__file__).with_name("c") / "floor.c"


def outputs(exe: Path, name: str) -> np.ndarray:
    """The first 36 numbers of ``name``'s first output after one call in the harness."""
    r = subprocess.run([str(exe), name, "1", "p"], capture_output=True, text=True, check=True)
    return np.array([float(x) for x in r.stdout.split()])


def build_harness(work: Path, ours: Path, cas_c: Path, names: list[str]) -> Path:
    decls = "\n".join(
        f"int {n}(const double**, double**, long long*, double*, int);" for n in names
    )
    table = "\n".join(f'  if (!strcmp(name, "{n}")) return {n};' for n in names)
    h = work / "harness.c"
    h.write_text(HARNESS % {"decls": decls, "table": table})
    exe = work / "harness"
    subprocess.run(
        ["gcc", "-std=c99", "-O2", f"-I{ours / 'include'}", str(h), str(ours / "src" / "rbk.c"),
         str(ours / "src" / "rbk_example.c"), str(cas_c), str(FLOOR_C), "-o", str(exe), "-lm"],
        check=True,
    )  # fmt: skip
    return exe


def ns_per_call(exe: Path, name: str, calls: int) -> float:
    best = min(
        float(
            subprocess.run(
                [str(exe), name, str(calls), "t"], capture_output=True, text=True, check=True
            ).stdout
        )
        for _ in range(5)
    )
    return best


def callgrind_per_call(exe: Path, name: str, calls: int = 2000) -> float | None:
    if shutil.which("valgrind") is None:
        return None

    def total(n: int) -> int:
        r = subprocess.run(
            ["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", str(exe), name, str(n)],
            capture_output=True, text=True, check=True,
        )  # fmt: skip
        return int(re.search(r"Collected : (\d+)", r.stderr).group(1))  # type: ignore[union-attr]

    return (total(calls) - total(0)) / calls


def symforce_flops(python: str, work: Path) -> dict[str, int]:
    """SymForce 0.12's C++ codegen of the same naive matrix-form expressions ("Total ops")."""
    body, _ = RigidBody.symbolic("sympy")
    nu = sp.Matrix(sp.symbols("nu_0:6", real=True))
    tau = sp.Matrix(sp.symbols("tau_0:6", real=True))
    vb = load_vessel().body
    num = RigidBody.from_p(sp.Matrix([sp.Rational(repr(float(x))) for x in vb.to_p()]))
    nd_v = num.M_RB().LUsolve(tau - num.C_RB_rbody(nu) @ nu)
    exprs = {
        "sf_coriolis": [str(e) for e in body.C_RB_rbody(nu) @ nu],
        "sf_nudot_v": [str(e) for e in nd_v],
        "sf_nudot_jac_v": [str(e) for e in nd_v.jacobian(nu)],
        "sf_regressor": [str(e) for e in regressor(nu, tau)],
    }
    spec = work / "sf_in.json"
    spec.write_text(json.dumps(exprs))
    script = Path(__file__).with_name("_symforce_ops.py")
    r = subprocess.run(
        [python, str(script), str(spec), str(work / "sf")],
        capture_output=True,
        text=True,
        check=True,
    )
    return {k: int(v) for k, v in json.loads(r.stdout).items()}


def _wall(cmd: list[str], repeat: int, cwd: Path | None = None) -> float:
    """The best of ``repeat`` wall times of ``cmd`` (s); it must succeed."""
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True, cwd=cwd)
        best = min(best, time.perf_counter() - t0)
    return best


def generation_times(repeat: int) -> int:
    """Print the time of ``generate`` per shipped vessel (and its ratio to ``show`` of the
    same vessel, goal at most 4) and of the mpc-c configure."""
    from rbk_sym.io.vessel import SHIPPED_VESSELS

    rbk = [sys.executable, "-m", "rbk_sym"]
    base = _wall([sys.executable, "-c", "import rbk_sym.cli"], repeat)
    print(f"baseline: python -c 'import rbk_sym.cli' {base:.2f} s (best of {repeat})")
    print(
        f"{'command':44} {'wall s':>7} {'x baseline':>10} {'show s':>7} {'x show':>7} (goal <= 4)"
    )
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        for i, name in enumerate(SHIPPED_VESSELS):
            print(f"generate --vessel {name} ...", file=sys.stderr)
            out = work / f"g{i}"
            t = _wall([*rbk, "generate", "--vessel", name, "--force", "--out", str(out)], repeat)
            show = _wall([*rbk, "show", "--vessel", name], repeat)
            print(
                f"{'generate --vessel ' + name:44} {t:7.2f} {t / base:10.1f} {show:7.2f} {t / show:7.2f}"
            )
        if shutil.which("cmake") is None:
            print("cmake configure of mpc-c: no cmake on PATH, not measured")
            return 0
        print("mpc-c and its configure ...", file=sys.stderr)
        mpc = work / "mpc"
        subprocess.run([*rbk, "mpc-c", "--out", str(mpc)], check=True, capture_output=True)
        best = float("inf")
        for k in range(repeat):  # a fresh build directory each time: a first configure
            t = _wall(["cmake", "-S", str(mpc), "-B", str(work / f"build{k}")], 1)
            best = min(best, t)
        print(f"{'cmake configure of mpc-c (fresh build dir)':44} {best:7.2f} {best / base:10.1f}")
    return 0


def main() -> int:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--calls", type=int, default=2_000_000, help="calls per timing run")
    ap.add_argument("--symforce-python", help="a Python with symforce==0.12 installed (optional)")
    ap.add_argument("--no-callgrind", action="store_true")
    ap.add_argument("--times", action="store_true", help="time generate and the mpc-c configure")
    ap.add_argument("--repeat", type=int, default=1, help="with --times: best of N runs")
    args = ap.parse_args()
    if args.times:
        return generation_times(args.repeat)
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        print("generating rbk-sym C ...", file=sys.stderr)
        files, flops = generate_files(load_vessel(), "rbk_example", 1.0, 0.1)
        ours = work / "ours"
        for rel, text in files.items():
            (ours / rel).parent.mkdir(parents=True, exist_ok=True)
            (ours / rel).write_text(text)
        print("generating CasADi C of the naive matrix form ...", file=sys.stderr)
        funcs = naive_casadi()
        cg = ca.CodeGenerator("cas_naive.c")
        for f in funcs:
            cg.add(f)
        cas_c = Path(cg.generate(str(work) + "/"))
        cflops = casadi_flops(cas_c, funcs)
        sflops = symforce_flops(args.symforce_python, work) if args.symforce_python else {}
        names = [r[1] for r in ROWS] + [r[2] for r in ROWS] + list(HAND.values())
        exe = build_harness(work, ours, cas_c, names)
        print("timing ...", file=sys.stderr)
        ns = {n: ns_per_call(exe, n, args.calls) for n in names}
        ir = {n: (None if args.no_callgrind else callgrind_per_call(exe, n)) for n in names}
        outs = {n: outputs(exe, n) for n in [*HAND, *HAND.values()]}

    print(
        f"{'function':36} {'floor':>5} {'rbk-sym':>7} {'CasADi':>6} {'SymForce':>8} {'CasADi/rbk':>10}   (flops)"
    )
    for label, mine, cas, floor, sf_quoted, _ in ROWS:
        sf_key = "sf_" + cas.removeprefix("cas_")
        sf = sflops.get(sf_key)
        sf_s = f"{sf}" if sf is not None else (f"({sf_quoted})" if sf_quoted else "-")
        fl = f"{floor}" if floor else "-"
        print(
            f"{label:36} {fl:>5} {flops[mine]:7d} {cflops[cas]:6d} {sf_s:>8} {cflops[cas] / flops[mine]:10.2f}"
        )
    print(
        "(SymForce in parentheses: counted for SymForce 0.12 in an earlier run, not measured now; "
        "pass --symforce-python PY, a python with symforce==0.12, to measure it in this run)"
    )
    for label, mine, _, floor, *_ in ROWS:
        if floor:
            print(
                f"  {label}: {flops[mine]} flops = {flops[mine] / floor:.3f} x floor (goal <= 1.10)"
            )
    print()
    print(
        f"{'function':36} {'rbk-sym ns':>10} {'CasADi ns':>10} {'ratio':>6} {'rbk-sym Ir':>10} {'CasADi Ir':>10} {'ratio':>6}"
    )
    for label, mine, cas, *_ in ROWS:
        a, b = ns[mine], ns[cas]
        ia, ib = ir[mine], ir[cas]
        irs = (
            f"{ia:10.0f} {ib:10.0f} {ib / ia:6.2f}"
            if ia and ib
            else f"{'-':>10} {'-':>10} {'-':>6}"
        )
        print(f"{label:36} {a:10.1f} {b:10.1f} {b / a:6.2f} {irs}")
    print()
    for label, mine, *_ in ROWS:
        if mine in HAND:
            hand = HAND[mine]
            same = float(np.abs(outs[mine] - outs[hand]).max() / np.abs(outs[hand]).max())
            irs = (f"callgrind {ir[mine]:.0f} against {ir[hand]:.0f} instructions a call = "
                   f"{ir[mine] / ir[hand]:.3f} x (goal <= 1.10)" if ir[mine] and ir[hand] else "")  # fmt: skip
            print(f"  {label} against its hand-written floor ({FLOOR_C.name}, {hand}): "
                  f"{ns[mine]:.1f} against {ns[hand]:.1f} ns; {irs}; outputs equal to {same:.1e}")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
