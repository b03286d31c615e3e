"""The closed-loop NMPC benchmark for every solver in one run, with ratios against ipopt.

    python benchmarks/nmpc_bench.py [--steps 50] [--no-c]

Problem: see ``rbk_sym/closed_loop.py`` (6-DOF, 12 states, 6 inputs, N = 20, dt = 0.1 s).
Solvers: ipopt, fatrop, ``rti`` (HPIPM's OCP-QP API called directly, the linearization compiled
and written into HPIPM's buffers) and ``rti-conic`` (the same HPIPM through CasADi's conic
interface and CasADi's JIT), so the gain of the direct path is a ratio from the same run.
Also runs the C controller of ``rbk-sym mpc-c`` (HPIPM, gcc -O2) on the same closed loop.
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from rbk_sym import load_vessel  # noqa: E402
from rbk_sym.mpc.closed_loop import benchmark_settings, run_closed_loop  # noqa: E402


def c_rti(steps: int) -> dict | None:
    """The closed loop of ``rbk-sym mpc-c``'s controller (casadi wheel's HPIPM, gcc -O2)."""
    if shutil.which("gcc") is None:
        return None
    import casadi as ca

    sys.path.insert(0, str(ROOT / "benchmarks"))
    from mpc_c_bench import build, run_c

    lib = str(Path(ca.__file__).parent)
    with tempfile.TemporaryDirectory() as tmp:
        exe = build("nmpc_benchmark", Path(tmp), [f"{lib}/include"], lib)
        return run_c(exe, steps, lib)


def main() -> int:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--steps", type=int, default=50)
    ap.add_argument("--no-c", action="store_true", help="skip the exported C controller")
    args = ap.parse_args()
    craft = load_vessel("nmpc_benchmark").model
    figs = {}
    for solver in ("ipopt", "fatrop", "rti", "rti-conic"):
        print(f"running {solver} ...", file=sys.stderr)
        base = solver.split("-")[0]
        s = benchmark_settings(base, rti_qp="conic") if solver == "rti-conic" else None
        figs[solver] = run_closed_loop(craft, base, args.steps, settings=s).figures()
    long = run_closed_loop(craft, "rti", 2 * args.steps).figures()
    ref = figs["ipopt"]
    print(
        f"{'solver':9} {'median ms':>10} {'max ms':>9} {'max>1st':>9} {'iters':>6} {'cost':>10} {'cost/ipopt':>10} {'pos err m':>10} {'head deg':>9} {'viol':>8} {'ipopt/this':>10}"
    )
    for s, f in figs.items():
        t = f["solve_ms"]
        print(f"{s:9} {t['median']:10.3f} {t['max']:9.2f} {t['max_after_first']:9.2f} {f['iterations']['median']:6g} "
              f"{f['closed_loop_cost']:10.6g} {f['closed_loop_cost'] / ref['closed_loop_cost']:10.6f} "
              f"{f['final_position_error']:10.4f} {f['final_heading_error_deg']:9.4f} {f['max_bound_violation']:8.1e} "
              f"{ref['solve_ms']['median'] / t['median']:10.1f}")  # fmt: skip
    conic, direct = figs["rti-conic"]["solve_ms"]["median"], figs["rti"]["solve_ms"]["median"]
    print(f"rti direct HPIPM vs CasADi conic: {conic / direct:.2f}x faster (median)")
    print(f"rti, {2 * args.steps} steps: final position error {long['final_position_error']:.4f} m, heading "
          f"{long['final_heading_error_deg']:.4f} deg")  # fmt: skip
    if not args.no_c:
        c = c_rti(args.steps)
        if c is not None:
            t = c["step_us"]
            print(f"C controller (rbk-sym mpc-c, gcc -O2): median {t['median'] / 1e3:.3f} ms, max after "
                  f"the first {t['max_after_first'] / 1e3:.3f} ms, cost {c['closed_loop_cost']:.6g}, "
                  f"{figs['rti']['solve_ms']['median'] / (t['median'] / 1e3):.2f}x faster than Python rti")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
