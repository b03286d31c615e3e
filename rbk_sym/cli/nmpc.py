"""``rbk-sym nmpc``: run a closed-loop NMPC scenario (ipopt, fatrop or RTI with hpipm).

Closed loop of a scenario (TOML: reference, horizon, weights, bounds, current; see
rbk_sym.mpc.scenario) on a vessel; every shipped vessel has a default scenario sized to it (the
nmpc_benchmark vessel's: the 6-DOF benchmark from rest to eta_ref = [10, 5, 0, 0, 0, pi/4]). The
plant is the model itself, RK4 with the scenario's substeps.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from rbk_sym.cli.common import check_outputs, progress_stream, scenario_files, vessel_option
from rbk_sym.io.jsonout import dumps as json_dumps
from rbk_sym.io.paths import check_output_file
from rbk_sym.io.vessel import load_vessel, vessel_files

#: The figures ``--json`` prints, in order.
JSON_KEYS = (
    "solver",
    "steps",
    "solve_ms",
    "iterations",
    "closed_loop_cost",
    "final_position_error",
    "final_heading_error_deg",
    "max_bound_violation",
    "status_counts",
    "failed_steps",
    "final_errors",
    "reached",
    "final_state",
    "position_footprint_95",
    "mean_abs_input",
    "estimator",
    "path",
    "allocation",
)


def add_arguments(n: argparse.ArgumentParser) -> None:
    """The options of ``rbk-sym nmpc``."""
    from rbk_sym.mpc.nmpc import SOLVERS
    from rbk_sym.mpc.path_task import FOLLOW
    from rbk_sym.mpc.scenario import ESTIMATORS

    vessel_option(n, "nmpc_benchmark")
    hint = "scenario file or shipped scenario name (default: the vessel's own)"
    n.add_argument("--scenario", metavar="FILE.toml", help=hint)
    n.add_argument("--solver", choices=SOLVERS, default="rti",
                   help="rti (default: one SQP step a sample, HPIPM's QP), or the full NLP "
                   "each step by ipopt or fatrop")  # fmt: skip
    n.add_argument("--estimator", choices=ESTIMATORS,
                   help="what the controller sees: none (the true state), ekf or mhe (the "
                   "model's EKF or moving-horizon estimator on the scenario's sensors); "
                   "default: the scenario's")  # fmt: skip
    n.add_argument(
        "--guidance",
        choices=FOLLOW,
        help="how the scenario's [path] is followed: the path-following NMPC, or "
        "MSS's LOS law feeding the NMPC's heading and speed (default: its follow)",
    )
    n.add_argument("--fluid-memory", choices=("cummins", "zero-frequency"), default="cummins",
                   help="a vessel with [added_mass] fluid_memory: its Cummins states "
                   "(default), or zero-frequency: M_A = the memory's A(0) and no states, the "
                   "manoeuvring model (plant and controller alike)")  # fmt: skip
    n.add_argument("--steps", type=int, help="closed-loop steps (default: the scenario's)")
    n.add_argument("--plot", metavar="FILE.png", help="plot trajectories and inputs with bounds")
    n.add_argument("--json", action="store_true", help="print one JSON object")


def run(args: argparse.Namespace) -> int:
    """Run the closed loop; print its figures."""
    from rbk_sym.mpc.closed_loop import MAX_STEPS, run_scenario
    from rbk_sym.mpc.scenario import default_scenario, load_scenario

    if args.steps is not None and not 1 <= args.steps <= MAX_STEPS:  # before any work
        raise ValueError(f"steps: must be from 1 to {MAX_STEPS} (got {args.steps})")
    if args.plot is not None:
        check_outputs({"vessel": args.vessel, "scenario": args.scenario}, {"plot": args.plot})
        check_output_file(args.plot, "plot", ".png")
    vessel = load_vessel(args.vessel or "nmpc_benchmark")
    if args.fluid_memory == "zero-frequency":
        vessel = _zero_frequency(vessel)
    scenario = load_scenario(args.scenario) if args.scenario else default_scenario(vessel)
    check_outputs({**vessel_files(vessel), **scenario_files(args.scenario, scenario)},
                  {"plot": args.plot})  # fmt: skip
    print(f"rbk-sym nmpc: building the {args.solver} controller ...", file=sys.stderr)
    loop = run_scenario(vessel, scenario, args.solver, args.steps, progress_stream(args),
                        estimator=args.estimator, guidance=args.guidance)  # fmt: skip
    fig = loop.figures()
    _warn_iteration_limit(loop)
    if args.plot:
        from rbk_sym.plots.closed_loop import plot_closed_loop

        title = f"rbk-sym nmpc: {vessel.name}, scenario {scenario.name}, {args.solver}"
        plot_closed_loop(args.plot, loop, title)
    if args.json:
        print(json_dumps({k: fig[k] for k in JSON_KEYS}))
        return _failures(loop)
    t, it = fig["solve_ms"], fig["iterations"]
    dt = float(loop.t[1] - loop.t[0]) if len(loop.t) > 1 else 0.0
    print(f"vessel {vessel.name}, scenario {scenario.name}, solver {args.solver}, "
          f"{fig['steps']} steps of {dt:g} s")  # fmt: skip
    print(
        f"solve time per step: median {t['median']:.3f} ms, max {t['max']:.3f} ms "
        f"(max after the first {t['max_after_first']:.3f} ms)"
    )
    print(f"iterations: median {it['median']:g}, max {it['max']}")
    print(f"closed-loop cost {fig['closed_loop_cost']:.6g}")
    print(f"max input-bound violation {fig['max_bound_violation']:.3g}")
    units = {"position": "m", "heading_deg": "deg", "speed": "m/s", "depth": "m"}
    fin = ", ".join(f"{k.removesuffix('_deg')} {v:.4g} {units[k]}"
                    for k, v in fig["final_errors"].items())  # fmt: skip
    what = ("against the law's references" if fig["path"]["follow"] != "nmpc" else "none: the "
            "path is the reference") if fig["path"] is not None else "what the scenario references"  # fmt: skip
    print(f"final errors ({what}): {fin or 'none'}; "
          f"reached: {'yes' if fig['reached'] else 'no'}")  # fmt: skip
    if fig["position_footprint_95"] is not None:
        print(f"position footprint (95th percentile over the second half): "
              f"{fig['position_footprint_95']:.3g} m")  # fmt: skip
    used = ", ".join(f"{k} {v:.4g}" for k, v in fig["mean_abs_input"].items())
    print(f"mean |input|: {used}")
    a = fig["allocation"]
    if a is not None:

        def m(v: float | None) -> str:
            return "-" if v is None else f"{v:.3g} m"

        res = ", ".join(f"{k} {v:.3g}" for k, v in a["max_residual"].items())
        print(f"thrust allocation, {', '.join(a['failed']) or 'none'} failing at {a['fail_at']:g} s: "
              f"position footprint (95th percentile) before {m(a['footprint_before_m'])}, after "
              f"{m(a['footprint_after_m'])} (largest {m(a['max_position_error_after_m'])}); "
              f"largest force not given: {res}")  # fmt: skip
    e = fig["estimator"]
    if e is not None:
        errs = ", ".join(f"{k} {v:.3g}" for k, v in e.items() if isinstance(v, float))
        print(
            f"estimator {e['kind']}: {errs}; samples rejected: "
            + (", ".join(f"{k} {v}" for k, v in e["samples_rejected"].items()) or "none")
        )
    p = fig["path"]
    if p is not None:
        print(f"path ({p['follow']}): cross-track after the first leg {p['cross_track_rms_m']:.3g} m "
              f"rms, {p['cross_track_max_m']:.3g} m at most; along-track speed "
              f"{p['along_track_speed_rms']:.3g} m/s rms off; completed: "
              f"{'yes' if p['completed'] else 'no'}")  # fmt: skip
    if args.plot:
        print(f"wrote plot: {args.plot}")
    return _failures(loop)


def _failures(loop: Any) -> int:
    """0, or 1 with one line on stderr when a solve failed."""
    bad = loop.failed_steps
    if not bad:
        return 0
    k = bad[0]
    print(
        f"rbk-sym nmpc: error: the {loop.solver} solve failed at {len(bad)} of {len(loop.U)} "
        f"steps, first at step {k + 1} (status {loop.statuses[k]!r}); no NaN was commanded "
        "(a non-finite plan falls back to the previous one)",
        file=sys.stderr,
    )
    return 1


def _warn_iteration_limit(loop: Any) -> None:
    """A line on stderr when half the QPs or more stopped at HPIPM's iteration limit.

    Their solution is then not converged: with its absolute tolerance, a heavy vessel's large
    forces may need ``[solver_options] tol`` raised (or ``iter_max``).
    """
    from rbk_sym.mpc.solvers import HPIPM_DEFAULTS

    n = sum(s == "MAX_ITER" for s in loop.statuses)
    if loop.solver == "rti" and n and 2 * n >= len(loop.statuses):
        print(f"rbk-sym nmpc: warning: {n} of {len(loop.statuses)} QPs stopped at HPIPM's "
              f"iteration limit, not converged; raise [solver_options] tol (absolute, default "
              f"{HPIPM_DEFAULTS['tol']:g}) or iter_max ({HPIPM_DEFAULTS['iter_max']}) for this "
              "vessel's scale", file=sys.stderr)  # fmt: skip


def _zero_frequency(vessel: Any) -> Any:
    """``vessel`` with its craft's fluid memory at zero frequency (``ValueError`` without one)."""
    from dataclasses import replace

    from rbk_sym.marine.fluid_memory import zero_frequency

    if vessel.model.fluid_memory is None:
        raise ValueError(f"--fluid-memory: vessel {vessel.name!r} has no [added_mass] fluid_memory")
    return replace(vessel, craft=zero_frequency(vessel.model))
