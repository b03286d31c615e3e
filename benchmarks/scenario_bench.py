"""Every shipped vessel's default scenario with every solver, in one run, against ipopt.

    python benchmarks/scenario_bench.py [--vessel NAME ...]

Prints per vessel and solver: median and max solve time (ms), the closed-loop cost and its
ratio to ipopt's, the largest input-bound violation, whether the scenario's tolerance was
reached, and the solver statuses. The Otter's scenario commands its two propellers (N = 20):
its RTI median is the figure for an actuator-level NMPC.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from rbk_sym.io.vessel import SHIPPED_VESSELS, load_vessel  # noqa: E402
from rbk_sym.mpc.closed_loop import run_scenario  # noqa: E402
from rbk_sym.mpc.scenario import default_scenario  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--vessel", nargs="*", default=list(SHIPPED_VESSELS))
    args = ap.parse_args()
    print(f"{'vessel':15} {'solver':7} {'steps':>5} {'N':>3} {'nu':>3} {'median ms':>9} {'max ms':>8} "
          f"{'cost':>11} {'cost/ipopt':>10} {'viol':>8} {'reached':>7}  statuses")  # fmt: skip
    for name in args.vessel:
        vessel = load_vessel(name)
        sc = default_scenario(vessel)
        ref = None
        for solver in ("ipopt", "fatrop", "rti"):
            print(f"running {name} {solver} ...", file=sys.stderr)
            run = run_scenario(vessel, sc, solver)
            f = run.figures()
            ref = ref or f["closed_loop_cost"]
            t = f["solve_ms"]
            print(f"{name:15} {solver:7} {f['steps']:5d} {sc.N:3d} {run.U.shape[1]:3d} {t['median']:9.3f} "
                  f"{t['max']:8.2f} {f['closed_loop_cost']:11.6g} {f['closed_loop_cost'] / ref:10.5f} "
                  f"{f['max_bound_violation']:8.1e} {f['reached']!s:>7}  {f['status_counts']}", flush=True)  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
