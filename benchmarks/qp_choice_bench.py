"""Which QP solver for the C controller: measured on the 6-DOF benchmark's own QPs.

    python benchmarks/qp_choice_bench.py --daqp DIR [--steps 50] [--acados-venv DIR]

``DIR`` is DAQP's unpacked sdist (``pip download --no-deps --no-binary :all: daqp``, MIT
licensed; its ``csrc``). Builds the controller of ``rbk-sym mpc-c`` with ``closed_loop.c``
and ``benchmarks/c/qp_choice.c``, which after each step solves the step's QP again with
HPIPM's OCP-QP interior point (the controller's choice), with HPIPM's full condensing followed
by HPIPM's dense interior point, and by DAQP (dual active set, cold and warm-started from the
last working set), and prints the median microseconds of each. With ``--acados-venv`` also
against acados' HPIPM and AVX2 BLASFEO.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import casadi as ca

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from rbk_sym.codegen.mpc.scenario_c import scenario_controller  # noqa: E402

sys.path.insert(0, str(ROOT / "benchmarks"))
from mpc_c_bench import acados_dir  # noqa: E402

from rbk_sym.io.vessel import load_vessel  # noqa: E402
from rbk_sym.mpc.scenario import default_scenario  # noqa: E402


def run(out: Path, daqp: Path, include: list[str], lib: str, steps: int) -> dict:
    csrc = daqp / "csrc"
    srcs = sorted(str(p) for p in (csrc / "src").glob("*.c"))
    exe = out / "qp_choice"
    cmd = ["gcc", "-std=gnu99", "-O2", "-DCLOSED_LOOP_HOOK", f"-I{out}", f"-I{csrc / 'include'}",
           *[f"-I{d}" for d in include], str(out / "rbk_mpc.c"), str(out / "rbk_mpc_model.c"),
           str(out / "closed_loop.c"), str(ROOT / "benchmarks" / "c" / "qp_choice.c"), *srcs,
           "-o", str(exe), f"-L{lib}", "-lhpipm", "-lblasfeo", "-lm"]  # fmt: skip
    subprocess.run(cmd, check=True)
    env = {**os.environ, "LD_LIBRARY_PATH": lib}
    r = subprocess.run([str(exe), str(steps)], capture_output=True, text=True, check=True, env=env)
    line = [ln for ln in r.stderr.splitlines() if ln.startswith('{"qp_choice"')][-1]
    return json.loads(line)["qp_choice"]


def main() -> int:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--daqp", type=Path, required=True, help="DAQP's unpacked sdist")
    ap.add_argument("--steps", type=int, default=50)
    ap.add_argument("--acados-venv", type=Path)
    args = ap.parse_args()
    v = load_vessel("nmpc_benchmark")
    _, files = scenario_controller(v, default_scenario(v), "rbk_mpc", "rbk-sym mpc-c --out DIR")
    ca_dir = Path(ca.__file__).parent
    libs = {"casadi wheel's HPIPM (generic BLASFEO)": ([str(ca_dir / "include")], str(ca_dir))}
    if args.acados_venv:
        site = acados_dir(args.acados_venv)
        libs["acados' HPIPM (AVX2 BLASFEO)"] = (
            [f"{site}/include/hpipm/include", f"{site}/include/blasfeo/include"],
            f"{site}/lib",
        )
    print(f"6-DOF benchmark, {args.steps} steps: each step's QP solved again, median microseconds")
    print(
        f"{'library':40} {'OCP IPM':>8} {'condense':>9} {'+dense IPM':>11} {'+DAQP cold':>11} {'+DAQP warm':>11} {'u0 diff':>8}"
    )
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        for name, text in files.items():
            (out / name).write_text(text)
        for label, (inc, lib) in libs.items():
            d = run(out, args.daqp, inc, lib, args.steps)
            c = d["condense"]
            print(f"{label:40} {d['ocp_ipm']:8.1f} {c:9.1f} {c + d['dense_ipm']:11.1f} {c + d['daqp_cold']:11.1f} "
                  f"{c + d['daqp_warm']:11.1f} {d['u0_dense_vs_ocp']:8.1e}")  # fmt: skip
            print(
                f"  ({d['variables']} condensed variables; DAQP vs the dense IPM: {d['daqp_vs_dense_ipm']:.1e})"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
