"""Command line: ``rbk-sym show``, ``verify``, ``generate``, ``simulate``, ``nmpc``, ``identify``.

User mistakes give one line on stderr and exit status 2.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from typing import NoReturn

from rbk_sym.show import CHAPTER_NU, CHAPTER_U, show_data, show_text
from rbk_sym.vessel import Vessel, load_vessel

__all__ = ["main"]

EXIT_USAGE = 2


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message}\n")


def _finite(text: str) -> float:
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if x != x or x in (float("inf"), float("-inf")):
        raise argparse.ArgumentTypeError(f"must be finite: {text!r}")
    return x


def _cmd_show(args: argparse.Namespace) -> int:
    vessel = load_vessel(args.vessel)
    data = show_data(vessel, args.nu, args.U, args.eta, args.tau)
    print(json.dumps(data, indent=2) if args.json else show_text(data))
    return 0


def _cmd_verify(args: argparse.Namespace) -> int:
    from rbk_sym.atomic import write_files_atomically
    from rbk_sym.verify import report_json, report_markdown, report_text, run_verification

    if args.samples < 1:
        raise ValueError(f"--samples: must be >= 1 (got {args.samples})")
    vessel = load_vessel(args.vessel) if args.vessel else None
    rep = run_verification(vessel, samples=args.samples, timings=not args.reproducible)
    written = write_files_atomically(
        args.out, {"verification.md": report_markdown(rep), "verification.json": report_json(rep)}
    )
    print(report_text(rep))
    print("wrote " + ", ".join(str(p) for p in written))
    return 0 if rep.passed else 1


def _positive(text: str) -> float:
    x = _finite(text)
    if x <= 0:
        raise argparse.ArgumentTypeError(f"must be > 0: {text!r}")
    return x


def _cmd_generate(args: argparse.Namespace) -> int:
    from codegen.project import default_prefix, generate_files, validate_prefix, write_tree
    from rbk_sym.verify import report_json, report_markdown, run_verification

    vessel = load_vessel(args.vessel)
    prefix = validate_prefix(args.prefix or default_prefix(vessel.name))
    print("rbk-sym generate: verifying the model ...", file=sys.stderr)
    rep = run_verification(timings=False, progress=None)
    if not rep.passed:
        print("rbk-sym generate: the model failed its own verification; nothing written",
              file=sys.stderr)  # fmt: skip
        return 1
    report = {"verification.md": report_markdown(rep), "verification.json": report_json(rep)}
    print(f"rbk-sym generate: emitting C for {prefix} ...", file=sys.stderr)
    files, flops = generate_files(vessel, prefix, args.U, args.dt, report)
    written = write_tree(args.out, files)
    print(f"wrote {len(written)} files to {args.out}")
    for name in sorted(flops):
        print(f"  {name:28} {flops[name]:5d} flops")
    return 0


def _cmd_simulate(args: argparse.Namespace) -> int:
    import numpy as np

    from rbk_sym.backend import NumpyBackend
    from rbk_sym.kinematics import euler_to_quat
    from rbk_sym.sim_report import summary, write_csv, write_plot
    from rbk_sym.simulate import simulate

    vessel = load_vessel(args.vessel)
    craft = vessel.model
    if args.excite:
        return _excite(args, vessel)
    if args.log or args.noise:
        raise ValueError("--log and --noise: need --excite")
    if args.T is None:
        args.T = 20.0
    eta0, nu0 = np.asarray(args.eta0), np.asarray(args.nu0)
    tau = np.asarray(args.tau)
    if args.dofs != "6dof":
        from rbk_sym.craft import DOF_SETS

        ie, iv = DOF_SETS[args.dofs]
        x0 = np.r_[eta0[list(ie)], nu0[list(iv)]]
        tau = tau[list(iv)]
    elif args.attitude == "quaternion":
        x0 = np.r_[eta0[:3], euler_to_quat(NumpyBackend(), *eta0[3:]), nu0]
    else:
        x0 = np.r_[eta0, nu0]
    progress = None if args.json else sys.stderr
    traj = simulate(
        craft, x0, tau, args.T, args.dt, attitude=args.attitude, dofs=args.dofs,
        integrator=args.integrator, progress=progress,
    )  # fmt: skip
    info = summary(craft, traj)
    if args.csv:
        write_csv(args.csv, traj)
    if args.plot:
        write_plot(
            args.plot, craft, traj, f"rbk-sym simulate: {vessel.name}, {args.dofs}, {args.T:g} s"
        )
    if args.json:
        print(json.dumps(info, indent=2))
        return 0
    fmt = lambda v: " ".join(f"{x:.6g}" for x in v)  # noqa: E731
    print(f"vessel {vessel.name}: {args.dofs} {info['attitude']} model, {info['integrator']}, "
          f"{len(traj.t) - 1} steps of {args.dt:g} s")  # fmt: skip
    print(f"t = {info['t_final']:g} s")
    print(f"eta = [{fmt(info['eta'])}]   (m, rad)")
    print(f"nu  = [{fmt(info['nu'])}]   (m/s, rad/s)")
    T0, T1 = info["kinetic_energy"]
    which = "kinetic + potential" if craft.restoring is not None else "kinetic"
    drift = info["max_relative_energy_drift"]
    print(f"kinetic energy {T0:.6g} J -> {T1:.6g} J; largest relative change of {which} "
          f"energy {drift:.3g} (a drift when tau = 0 and undamped)")  # fmt: skip
    for what, path in (("csv", args.csv), ("plot", args.plot)):
        if path:
            print(f"wrote {what}: {path}")
    return 0


def _excite(args: argparse.Namespace, vessel: Vessel) -> int:
    """``simulate --excite``: a multi-sine log for ``rbk-sym identify``."""
    import numpy as np

    from rbk_sym.excitation import excitation_log
    from rbk_sym.logdata import write_log

    if not args.log:
        raise ValueError("--excite: give --log FILE.csv")
    if not (0 <= args.noise < 1):
        raise ValueError(f"--noise: must be in [0, 1) (got {args.noise!r})")
    T = 120.0 if args.T is None else args.T
    log = excitation_log(vessel.model, T, args.dt, seed=args.seed, with_accel=args.accel,
                         progress=None if args.json else sys.stderr)  # fmt: skip
    if args.noise:
        from dataclasses import replace

        rng = np.random.default_rng(args.seed + 1)
        noisy = lambda a: a + args.noise * np.sqrt(np.mean(a**2, axis=0)) * rng.normal(size=a.shape)  # noqa: E731
        log = replace(log, nu=noisy(log.nu), tau=noisy(log.tau), eta=noisy(log.eta))
    write_log(args.log, log)
    info = {"vessel": vessel.name, "log": args.log, "samples": len(log.t), "T": float(log.t[-1]),
            "noise": args.noise, "accel_columns": args.accel}  # fmt: skip
    if args.json:
        print(json.dumps(info, indent=2))
    else:
        noise = f", noise {args.noise:g} x RMS" if args.noise else ""
        print(f"vessel {vessel.name}: multi-sine excitation, {len(log.t)} samples "
              f"over {log.t[-1]:g} s{noise}")  # fmt: skip
        print(f"wrote log: {args.log}")
    return 0


def _cmd_nmpc(args: argparse.Namespace) -> int:
    from rbk_sym.closed_loop import run_closed_loop

    vessel = load_vessel(args.vessel or "nmpc_benchmark")
    print(f"rbk-sym nmpc: building the {args.solver} controller ...", file=sys.stderr)
    run = run_closed_loop(
        vessel.model, args.solver, args.steps, progress=None if args.json else sys.stderr
    )
    fig = run.figures()
    if args.plot:
        from rbk_sym.nmpc_plot import plot_closed_loop

        plot_closed_loop(args.plot, run, f"rbk-sym nmpc: {vessel.name}, {args.solver}")
    if args.json:
        print(
            json.dumps(
                {
                    k: fig[k]
                    for k in (
                        "solver",
                        "steps",
                        "solve_ms",
                        "iterations",
                        "closed_loop_cost",
                        "final_position_error",
                        "final_heading_error_deg",
                        "max_bound_violation",
                    )
                },
                indent=2,
            )
        )
        return 0
    t, it = fig["solve_ms"], fig["iterations"]
    print(f"vessel {vessel.name}, solver {args.solver}, {fig['steps']} steps of 0.1 s")
    print(
        f"solve time per step: median {t['median']:.3f} ms, max {t['max']:.3f} ms "
        f"(max after the first {t['max_after_first']:.3f} ms)"
    )
    print(f"iterations: median {it['median']:g}, max {it['max']}")
    print(f"closed-loop cost {fig['closed_loop_cost']:.6g}")
    print(
        f"final position error {fig['final_position_error']:.4g} m, heading error "
        f"{fig['final_heading_error_deg']:.4g} deg; max input-bound violation "
        f"{fig['max_bound_violation']:.3g}"
    )
    if args.plot:
        print(f"wrote plot: {args.plot}")
    return 0


ETA = ("x", "y", "z", "phi", "theta", "psi")
NU = ("u", "v", "w", "p", "q", "r")
TAU = ("X", "Y", "Z", "K", "M", "N")


def _six(
    p: argparse.ArgumentParser,
    flag: str,
    names: tuple[str, ...],
    default: Sequence[float],
    help: str,
) -> None:
    """A six-number option (eta, nu or tau) of finite floats."""
    p.add_argument(flag, nargs=6, type=_finite, default=list(default), metavar=names, help=help)


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="rbk-sym", description=__doc__)
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    s = sub.add_parser(
        "show",
        help="print M_RB, I_b, C_RB in each parametrization, C_RB(nu) nu and C*_RB",
        description="Print the chapter's matrices for a vessel (default: the chapter's example).",
    )
    s.add_argument("--vessel", metavar="FILE", help="vessel TOML file (default: built-in example)")
    _six(
        s,
        "--nu",
        NU,
        CHAPTER_NU,
        "velocity in {b}, m/s and rad/s (default: the chapter's 8 0.5 0.1 0.2 -0.3 0.2)",
    )
    s.add_argument(
        "--U", type=_finite, default=CHAPTER_U, metavar="SPEED",
        help="forward speed of the linearization, m/s (default 1)",
    )  # fmt: skip
    _six(s, "--eta", ETA, [0.0] * 6, "position (m) and zyx Euler angles (rad) in {n} (default 0)")
    _six(s, "--tau", TAU, [0.0] * 6, "generalized force in {b}, N and N m (default 0)")
    s.add_argument("--json", action="store_true", help="print one JSON object")
    s.set_defaults(func=_cmd_show)

    v = sub.add_parser(
        "verify",
        help="prove every identity of Chapter 3 (SymPy exact, CasADi numeric) and write a report",
        description="Prove the chapter's identities for a fully symbolic body (default) or a "
        "vessel's numbers; write DIR/verification.md and DIR/verification.json. "
        "Exit status 0: all passed, 1: a check failed, 2: bad input.",
    )
    v.add_argument("--vessel", metavar="FILE", help="verify for this vessel's numbers")
    v.add_argument("--out", metavar="DIR", default="verification", help="default: verification/")
    v.add_argument("--samples", type=int, default=1000, help="random samples per numeric check")
    v.add_argument(
        "--reproducible",
        action="store_true",
        help="leave out timings and bound errors by a decade: byte-identical on every machine",
    )
    v.set_defaults(func=_cmd_verify)

    g = sub.add_parser(
        "generate",
        help="emit C sources (CasADi ABI and plain wrappers), CMake, the linear model, the report",
        description="Write C99 sources for the parametric model (rbk_*) and the vessel-specialized "
        "one (<prefix>_*), a CMake library, an RK4 example, the linear model and the "
        "verification report into DIR.",
    )
    g.add_argument("--vessel", metavar="FILE", help="vessel TOML file (default: built-in example)")
    g.add_argument("--prefix", metavar="NAME", help="C prefix (default: rbk_<vessel name>)")
    g.add_argument("--U", type=_finite, default=1.0, metavar="SPEED", help="m/s (default 1)")
    g.add_argument("--dt", type=_positive, default=0.1, metavar="SECONDS", help="ZOH step (0.1)")
    g.add_argument("--out", metavar="DIR", default="generated", help="default: generated/")
    g.set_defaults(func=_cmd_generate)

    m = sub.add_parser(
        "simulate",
        help="integrate the marine-craft model under a constant tau (CasADi CVODES)",
        description="Integrate M nu_dot + C nu + D nu + g = tau with CasADi's CVODES "
        "(rtol 1e-10, atol 1e-12); print a summary, optionally write a CSV and a plot.",
    )
    m.add_argument(
        "--vessel", metavar="FILE", help="vessel file or shipped name (default: example)"
    )
    _six(m, "--eta0", ETA, [0.0] * 6, "m and rad (default 0)")
    _six(m, "--nu0", NU, CHAPTER_NU, "m/s, rad/s (default: the chapter's nu)")
    _six(m, "--tau", TAU, [0.0] * 6, "N, N m (default 0)")
    m.add_argument(
        "--T", type=_positive, metavar="SECONDS", help="duration (20; 120 with --excite)"
    )
    m.add_argument(
        "--dt", type=_positive, default=0.05, metavar="SECONDS", help="output step (0.05)"
    )
    m.add_argument(
        "--attitude",
        choices=("quaternion", "euler"),
        default="quaternion",
        help="6-DOF attitude states (default quaternion: no singularity)",
    )
    m.add_argument("--dofs", choices=("6dof", "4dof", "3dof"), default="6dof")
    m.add_argument("--integrator", choices=("cvodes", "rk"), default="cvodes")
    m.add_argument("--csv", metavar="FILE", help="write t, eta, nu as CSV")
    m.add_argument("--plot", metavar="FILE.png", help="plot the states (needs matplotlib)")
    m.add_argument("--json", action="store_true", help="print one JSON object")
    m.add_argument("--excite", action="store_true", help="drive the model from rest by a "
                   "multi-sine tau(t) in every DOF; write a log for identify")  # fmt: skip
    m.add_argument("--log", metavar="FILE.csv", help="with --excite: t, eta, nu, tau as CSV")
    m.add_argument("--noise", type=_finite, default=0.0, metavar="REL",
                   help="with --excite: Gaussian noise, REL x each channel's RMS")  # fmt: skip
    m.add_argument(
        "--accel", action="store_true", help="with --excite: add the exact u_dot ... r_dot"
    )
    m.add_argument(
        "--seed", type=int, default=0, help="with --excite: phases and noise (default 0)"
    )
    m.set_defaults(func=_cmd_simulate)

    n = sub.add_parser(
        "nmpc",
        help="run the closed-loop NMPC benchmark (ipopt, fatrop or RTI with hpipm)",
        description="Closed loop on the 6-DOF benchmark: from rest to eta_ref = [10, 5, 0, 0, 0, "
        "pi/4], N = 20, dt = 0.1 s, |tau| <= 2000 N / 5000 N m, plant RK4 with 10 substeps.",
    )
    n.add_argument("--vessel", metavar="FILE", help="vessel (default: the nmpc_benchmark body)")
    n.add_argument("--solver", choices=("ipopt", "fatrop", "rti"), default="rti")
    n.add_argument("--steps", type=int, default=50, help="closed-loop steps (default 50)")
    n.add_argument("--plot", metavar="FILE.png", help="plot trajectories and inputs with bounds")
    n.add_argument("--json", action="store_true", help="print one JSON object")
    n.set_defaults(func=_cmd_nmpc)

    from rbk_sym.identify_cli import add_parser as add_identify

    add_identify(sub)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``rbk-sym`` console script and ``python -m rbk_sym``."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args))
    except ValueError as e:
        print(f"rbk-sym {args.command}: error: {e}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print(f"rbk-sym {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
