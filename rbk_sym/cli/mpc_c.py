"""``rbk-sym mpc-c``: write the NMPC (RTI) controller of a scenario as standalone C, with CMake and closed_loop.

Write the RTI controller of a scenario (the defaults of `rbk-sym nmpc`: the 6-DOF benchmark) as
C99: RK4 with forward sensitivities of the emitted model, the Gauss-Newton QP stage by stage and
HPIPM's OCP-QP solver (or, --qp riccati, an interior point generated at the OCP's sizes), static
or caller-provided memory, a C API, a CMakeLists.txt and an example closed_loop that runs the
scenario with the plant in C; --real float and --target cortex-m4|cortex-m7 build it for a
microcontroller, run in QEMU (cmake --build B --target run).
"""

from __future__ import annotations

import argparse
import sys

from rbk_sym.cli.common import flag_names, out_dir_options, scenario_files, vessel_option
from rbk_sym.codegen.mpc.choices import QP_SOLVERS, REALS, TARGETS
from rbk_sym.io.jsonout import dumps as json_dumps
from rbk_sym.io.preamble import regenerate_command
from rbk_sym.io.vessel import load_vessel, vessel_files

DEFAULT_PREFIX = "rbk_mpc"


def add_arguments(g: argparse.ArgumentParser) -> None:
    """The options of ``rbk-sym mpc-c``."""
    vessel_option(g, "nmpc_benchmark")
    g.add_argument(
        "--scenario",
        metavar="FILE.toml",
        help="scenario file or shipped name (default: the vessel's own)",
    )
    g.add_argument("--prefix", metavar="NAME", help=f"C prefix (default: {DEFAULT_PREFIX})")
    g.add_argument("--estimator", choices=("none", "ekf"),
                   help="ekf: add <prefix>_est.h/.c, the model's EKF on the scenario's (or the "
                   "vessel's) sensors (default: the scenario's estimator)")  # fmt: skip
    g.add_argument("--qp", choices=QP_SOLVERS, default="hpipm",
                   help="the QP solver: HPIPM (the casadi wheel's, default) or riccati: an "
                   "interior-point solver generated at the OCP's sizes, C99 and libm only")  # fmt: skip
    g.add_argument(
        "--real",
        choices=tuple(REALS),
        default="double",
        help="the arithmetic of every kernel (float: with --qp riccati)",
    )
    g.add_argument("--target", choices=("host", *TARGETS), default="host",
                   help="cortex-m4|cortex-m7: closed_loop for QEMU's mps2-an386|mps2-an500 "
                   "(toolchain file, linker script, startup; cmake --build B --target run)")  # fmt: skip
    g.add_argument("--allocation", action="store_true",
                   help="closed_loop drives the vessel's thrusters through <prefix>_alloc.h/.c, "
                   "the thrust allocation of the controller's tau (inputs = tau, 3dof; the "
                   "scenario's [allocation] adds it without this flag)")  # fmt: skip
    g.add_argument("--max-qp-iterations", type=int, metavar="K",
                   help="the interior-point iterations a step may take; past them the step "
                   "applies the last plan's next input, clipped (status QP_MAX_ITER)")  # fmt: skip
    g.add_argument("--memory-budget", type=int, metavar="BYTES",
                   help="refuse (exit 2) a controller whose RAM (its state, work memory and a "
                   "step's stack, on the --target) would exceed BYTES")  # fmt: skip
    out_dir_options(g, "mpc_c")
    g.add_argument("--json", action="store_true", help="print one JSON object")
    flag_names(g, out_dir="--out")


def _command(args: argparse.Namespace, prefix: str) -> str:
    """The command that writes these files again (into its ``--out DIR``)."""
    opts: dict[str, str | bool | None] = {"--vessel": args.vessel, "--scenario": args.scenario, "--estimator": args.estimator,
            "--qp": args.qp if args.qp != "hpipm" else None,
            "--real": args.real if args.real != "double" else None,
            "--target": args.target if args.target != "host" else None,
            "--max-qp-iterations": None if args.max_qp_iterations is None else str(args.max_qp_iterations),
            "--allocation": bool(args.allocation)}  # fmt: skip
    opts["--prefix"] = prefix if prefix != DEFAULT_PREFIX else None
    return regenerate_command("mpc-c", opts, "DIR")


def run(args: argparse.Namespace) -> int:
    """Build the controller, write the tree, print what was written."""
    from rbk_sym.codegen.mpc.controller import (
        CBuild,
        check_controller_prefix,
        controller_ram,
    )
    from rbk_sym.codegen.mpc.scenario_c import scenario_controller
    from rbk_sym.codegen.project import validate_prefix
    from rbk_sym.codegen.tree import check_tree, write_tree
    from rbk_sym.mpc.scenario import default_scenario, load_scenario

    prefix = check_controller_prefix(validate_prefix(args.prefix or DEFAULT_PREFIX))
    check_tree(
        args.out, force=args.force, inputs={"vessel": args.vessel, "scenario": args.scenario}
    )
    vessel = load_vessel(args.vessel or "nmpc_benchmark")
    scenario = load_scenario(args.scenario) if args.scenario else default_scenario(vessel)
    files_in = {**vessel_files(vessel), **scenario_files(args.scenario, scenario)}
    check_tree(args.out, force=args.force, inputs=files_in)  # and their hydro data
    estimator = args.estimator or (scenario.estimator or "none")
    build = CBuild(args.qp, args.real, args.target, args.max_qp_iterations, args.memory_budget)
    build.check(estimator == "ekf")
    print(f"rbk-sym mpc-c: building the controller of {scenario.name} on {vessel.name} ...",
          file=sys.stderr)  # fmt: skip
    o, files = scenario_controller(vessel, scenario, prefix, _command(args, prefix), estimator,
                                   build, args.allocation)  # fmt: skip
    written = write_tree(args.out, files, force=args.force)
    sizes = {name: len(text.encode()) for name, text in sorted(files.items())}
    ram = controller_ram(o, prefix, build)
    fig = {
        "out": str(args.out), "prefix": prefix, "vessel": vessel.name, "scenario": scenario.name,
        "nx": o.dims.nx, "nu": o.dims.n_u, "N": o.dims.N, "qp": build.qp, "real": build.real,
        "target": build.target, "files": sizes, "c_bytes": sum(sizes.values()),
        "ram_bytes": {"solver": ram.solver, "work": ram.work, "stack_bound": ram.stack, "total": ram.total},
    }  # fmt: skip
    if args.json:
        print(json_dumps(fig))
        return 0
    print(f"wrote {len(written)} files to {args.out}: the controller {prefix} of "
          f"{scenario.name} on {vessel.name} (nx = {o.dims.nx}, nu = {o.dims.n_u}, N = {o.dims.N}), "
          f"{fig['c_bytes']} bytes")  # fmt: skip
    for name, n in sizes.items():
        print(f"  {name:28} {n:7d} bytes")
    print(f"RAM of the controller on {build.target}: {ram.total} bytes (solver {ram.solver}, "
          f"work {ram.work}, a step's stack at most {ram.stack})")  # fmt: skip
    if build.target == "host":
        print(f"build: cmake -S {args.out} -B {args.out}/build && cmake --build {args.out}/build "
              f"&& {args.out}/build/closed_loop")  # fmt: skip
    else:
        print(f"build and run in QEMU: cmake -S {args.out} -B {args.out}/build && "
              f"cmake --build {args.out}/build --target run")  # fmt: skip
    return 0
