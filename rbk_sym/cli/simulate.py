"""``rbk-sym simulate``: integrate the marine-craft model under forces or actuator inputs, held or from a file.

Integrate M nu_dot + C nu + D nu + g = tau with CasADi's CVODES (rtol 1e-10, atol 1e-12) or
classic RK4, under a constant --tau or --u, a --u-file of inputs over time, a multi-sine
excitation (--excite) or a standard manoeuvre (--manoeuvre), in the vessel's sea, wind and
current; print a summary, optionally write a CSV, a sensor log and a plot.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

import numpy as np

from rbk_sym.cli import manoeuvre
from rbk_sym.cli.common import (
    actuator_inputs,
    check_outputs,
    finite,
    flag_names,
    inputs_option,
    natural,
    positive,
    progress_stream,
    six,
    vessel_option,
    warn_free_dofs,
)
from rbk_sym.errors import NumericalError
from rbk_sym.io.jsonout import dumps as json_dumps
from rbk_sym.io.paths import check_output_file
from rbk_sym.io.vessel import Vessel, load_vessel, vessel_files
from rbk_sym.marine.craft import MarineCraft
from rbk_sym.marine.simulate import Integrator
from rbk_sym.names import CHAPTER_NU, DOF_SETS, ETA_NAMES, NU_NAMES, TAU_NAMES, Dofs


def add_arguments(m: argparse.ArgumentParser) -> None:
    """The options of ``rbk-sym simulate``."""
    vessel_option(m)
    six(m, "--eta0", ETA_NAMES, [0.0] * 6, "m and rad (default 0)")
    six(m, "--nu0", NU_NAMES, CHAPTER_NU, "m/s, rad/s (default: the chapter's nu)")
    six(m, "--tau", TAU_NAMES, [0.0] * 6, "N, N m (default 0)")
    inputs_option(m)
    m.add_argument("--u-file", metavar="FILE.csv", help="time-varying inputs: header t, then "
                   "X,Y,Z,K,M,N or the actuators' input names; each row held until the next "
                   "(rows at the --dt grid's times; --u-kind applies)")  # fmt: skip
    m.add_argument("--current", nargs="+", type=finite, metavar="SPEED DIRECTION_DEG [W_C]",
                   help="a current of SPEED m/s going DIRECTION_DEG (from north towards east) "
                   "in {n}, and W_C m/s vertical (default 0: down in {n}, or under the file's "
                   'form = "planar_yaw" MSS\'s w_c along body z), in place of the vessel '
                   "file's (its [current] form is kept)")  # fmt: skip
    m.add_argument("--T", type=positive, metavar="SECONDS", help="duration (20; 120 with --excite)")
    m.add_argument("--dt", type=positive, metavar="SECONDS",
                   help="output step (0.05; 0.01 with --manoeuvre)")  # fmt: skip
    m.add_argument(
        "--attitude",
        choices=("quaternion", "euler"),
        default="quaternion",
        help="6-DOF attitude states (default quaternion: no singularity)",
    )
    m.add_argument("--dofs", choices=tuple(reversed(DOF_SETS)), default="6dof",
                   help="the model: 6dof (default), or the 4-DOF (surge, sway, roll, yaw) or "
                   "3-DOF (surge, sway, yaw) model derived from it")  # fmt: skip
    m.add_argument(
        "--integrator", choices=("cvodes", "rk"), default="cvodes",
        help="cvodes (adaptive, default) or rk: classic RK4, one step of --dt per sample",
    )  # fmt: skip
    m.add_argument("--csv", metavar="FILE", help="write t, eta, nu as CSV")
    m.add_argument("--plot", metavar="FILE.png", help="plot the states (needs matplotlib)")
    m.add_argument("--path", metavar="SCENARIO", help="with --plot: draw this scenario's [path] "
                   "(a scenario file or a shipped scenario's name) with the track")  # fmt: skip
    m.add_argument("--json", action="store_true", help="print one JSON object")
    m.add_argument("--excite", action="store_true", help="drive the model from rest by a "
                   "multi-sine tau(t) in every DOF; write a log for identify")  # fmt: skip
    m.add_argument("--log", metavar="FILE.csv", help="with --excite: t, eta, nu, tau as CSV")
    m.add_argument("--noise", type=finite, default=0.0, metavar="REL",
                   help="with --excite: Gaussian noise, REL x each channel's RMS")  # fmt: skip
    m.add_argument(
        "--accel", action="store_true", help="with --excite: add the exact u_dot ... r_dot"
    )
    m.add_argument(
        "--seed",
        type=natural,
        default=0,
        help="with --excite: phases and noise; with [[sensors]]: their noise and biases (default 0)",
    )
    m.add_argument("--amplitude", type=positive, default=1.0, metavar="SCALE",
                   help="with --excite: scale of the multi-sine (default 1: forces of M_ii x "
                   "0.3 m/s^2 per translation and M_ii x 0.1 rad/s^2 per rotation)")  # fmt: skip
    manoeuvre.add_arguments(m)
    flag_names(m, x0="--eta0/--nu0")


def _initial_state(args: argparse.Namespace) -> tuple[np.ndarray, np.ndarray]:
    """``x0`` in the chosen model's states and ``tau`` in its inputs."""
    from rbk_sym.backend import NUMPY
    from rbk_sym.marine.kinematics import euler_to_quat

    eta0, nu0 = np.asarray(args.eta0), np.asarray(args.nu0)
    tau = np.asarray(args.tau)
    if args.dofs != "6dof":
        ie, iv = DOF_SETS[args.dofs]
        given = (("--eta0", args.eta0, ie, ETA_NAMES), ("--nu0", args.nu0, iv, NU_NAMES),
                 ("--tau", args.tau, iv, TAU_NAMES))  # fmt: skip
        for flag, v, keep, names in given:
            if flag == "--nu0" and list(v) == list(CHAPTER_NU):  # the default: not the user's
                continue
            dropped = [i for i in range(6) if i not in keep and v[i] != 0]
            if dropped:
                i = dropped[0]
                raise ValueError(f"{flag}: the {args.dofs} model has no {names[i]} (got "
                                 f"{float(v[i])!r}); leave it 0 or use --dofs 6dof")  # fmt: skip
        return np.r_[eta0[list(ie)], nu0[list(iv)]], tau[list(iv)]
    if args.attitude == "quaternion":
        return np.r_[eta0[:3], euler_to_quat(NUMPY, *eta0[3:]), nu0], tau
    return np.r_[eta0, nu0], tau


def _waypoints(scenario: str | None, plot: str | None) -> np.ndarray | None:
    """The waypoints of ``--path``'s scenario (``ValueError`` without ``--plot`` or a path)."""
    if scenario is None:
        return None
    if plot is None:
        raise ValueError("--path: draws a scenario's path on --plot's figure; give --plot")
    from rbk_sym.mpc.scenario import load_scenario

    sc = load_scenario(scenario)
    if sc.path is None:
        raise ValueError(f"--path: scenario {sc.name!r} has no [path]")
    return sc.path.path.points


def run(args: argparse.Namespace) -> int:
    """Simulate (or, with ``--excite``, write a log); print the summary."""
    from rbk_sym.io.trajectory import summary, write_csv
    from rbk_sym.marine.simulate import simulate
    from rbk_sym.plots.trajectory import write_plot

    if args.manoeuvre is not None:
        if args.excite or args.csv or args.plot or args.u is not None or args.u_file is not None:
            raise ValueError("--manoeuvre: sails with the vessel's actuators and writes --out "
                             "DIR/log.csv; leave out --excite, --csv, --plot, --u and --u-file")  # fmt: skip
        return manoeuvre.run(args, load_vessel(args.vessel))
    _manoeuvre_only(args)
    outputs = {"csv": args.csv, "plot": args.plot, "log": args.log}
    waypoints = _waypoints(args.path, args.plot)
    files_in = {"vessel": args.vessel, "u_file": args.u_file, "path": args.path}
    check_outputs(files_in, outputs)
    for param, path in outputs.items():
        if path is not None:
            check_output_file(path, param, ".png" if param == "plot" else None)
    vessel = load_vessel(args.vessel)
    check_outputs({**files_in, **vessel_files(vessel)}, outputs)  # and its hydro data
    if args.current is not None:
        vessel = _with_current(vessel, args.current)
    craft = vessel.model
    if args.excite:
        if args.u is not None or args.u_file is not None:
            raise ValueError("--excite: drives every DOF itself; leave out --u and --u-file")
        return _excite(args, vessel)
    if args.log or args.noise:
        raise ValueError("--log and --noise: need --excite")
    T = 20.0 if args.T is None else args.T
    warn_free_dofs(vessel, args.dofs)
    if args.csv:
        _check_sensor_rates(vessel, args.dt)
    x0, tau = _initial_state(args)
    tau, by_actuators = _inputs(args, vessel, tau, T)
    try:
        traj = simulate(
            craft, x0, tau, T, args.dt, attitude=args.attitude, dofs=args.dofs,
            integrator=args.integrator, progress=progress_stream(args),
            actuators=vessel.actuators if by_actuators else None, sea=vessel.sea, wind=vessel.wind,
        )  # fmt: skip
    except NumericalError as e:
        raise NumericalError(f"{e}{_hint(craft, args.integrator)}") from None
    _above_surface(vessel, traj)
    info = summary(craft, traj, tau)
    if args.csv:
        inputs = (
            _input_columns(vessel, args.dofs, tau, by_actuators, len(traj.t))
            if vessel.sensors
            else None
        )
        write_csv(args.csv, traj, vessel.sensors, args.seed, inputs)
    if args.plot:
        write_plot(args.plot, craft, traj, f"rbk-sym simulate: {vessel.name}, {args.dofs}, {T:g} s",
                   vessel.sea, vessel.wind, waypoints)  # fmt: skip
    if args.json:
        print(json_dumps(info))
        return 0
    fmt = lambda v: " ".join(f"{x:.6g}" for x in v)  # noqa: E731
    print(f"vessel {vessel.name}: {args.dofs} {info['attitude']} model, {info['integrator']}, "
          f"{len(traj.t) - 1} steps of {args.dt:g} s")  # fmt: skip
    print(f"t = {info['t_final']:g} s")
    print(f"eta = [{fmt(info['eta'])}]   (m, rad)")
    print(f"nu  = [{fmt(info['nu'])}]   (m/s, rad/s)")
    T0, T1 = info["kinetic_energy"]
    drift = info["max_relative_energy_drift"]
    if drift is None:  # forced, damped or in a current: energy is not conserved
        print(f"kinetic energy {T0:.6g} J -> {T1:.6g} J")
    else:
        which = "kinetic + potential" if craft.restoring is not None else "kinetic"
        print(f"kinetic energy {T0:.6g} J -> {T1:.6g} J; largest relative drift of the "
              f"conserved {which} energy {drift:.3g}")  # fmt: skip
    for what, path in (("csv", args.csv), ("plot", args.plot)):
        if path:
            print(f"wrote {what}: {path}")
    return 0


def _manoeuvre_only(args: argparse.Namespace) -> None:
    """Refuse the options of ``--manoeuvre`` without it; ``--dt``'s default (0.05 s) else."""
    extra = [f for f, v in (("--sensors", args.sensors), ("--out", args.out)) if v is not None]
    if extra:
        raise ValueError(f"{extra[0]}: needs --manoeuvre")
    if args.dt is None:
        args.dt = 0.05


def _check_sensor_rates(vessel: Vessel, dt: float) -> None:
    """The log's sensors sample at its rows: none may be faster than the rows come."""
    for s in vessel.sensors:
        if s.rate * dt > 1 + 1e-9:
            raise ValueError(
                f"--dt: {dt:g} s rows give sensors.{s.name} ({s.rate:g} Hz) a sample every row "
                f"only, {1 / dt:g} Hz; give --dt {1 / s.rate:g} or less, or lower its rate"
            )


def _hint(craft: MarineCraft, integrator: Integrator) -> str:
    """What to try when ``integrator`` fails on ``craft``: a term that jumps stalls CVODES."""
    cf = craft.crossflow
    if integrator != "cvodes" or cf is None or cf.diameter is None:
        return ""
    from rbk_sym.marine.curves import NU_WATER, RE_CRITICAL

    return (f"; the cylinder's cross-flow drag coefficient jumps at Re = {RE_CRITICAL:g} (a "
            f"cross-flow speed of {RE_CRITICAL * NU_WATER / cf.length:.3g} m/s), which stalls "
            "CVODES: --integrator rk (one RK4 step per --dt) runs through it, as MSS does")  # fmt: skip


def _above_surface(vessel: Vessel, traj: Any) -> None:
    """Warn when a submerged craft's CO rises above the surface (z < 0).

    No free surface is modelled, so the motion there (buoyancy, added mass, lift) is not
    physical.
    """
    from rbk_sym.marine.restoring import Submerged

    names = traj.model.state_names
    if not isinstance(vessel.model.restoring, Submerged) or "z" not in names:
        return
    z = traj.X[:, names.index("z")]
    k = int(np.argmin(z))
    if z[k] < 0:
        print(f"rbk-sym simulate: warning: {vessel.name} is {-z[k]:.3g} m above the surface at "
              f"t = {traj.t[k]:.4g} s (z < 0): a submerged model has no free surface, so its "
              "motion there is not physical (start deeper: --eta0 0 0 DEPTH 0 0 0)",
              file=sys.stderr)  # fmt: skip


def _with_current(vessel: Vessel, values: list[float]) -> Vessel:
    """``vessel`` in ``--current SPEED DIRECTION_DEG [W_C]`` (its form kept)."""
    from dataclasses import replace

    from rbk_sym.backend import NUMPY
    from rbk_sym.marine.state_space import current_ned

    if len(values) not in (2, 3):
        raise ValueError(f"--current: takes SPEED DIRECTION_DEG [W_C] (got {len(values)} numbers)")
    speed, direction_deg, w_c = (*values, 0.0)[:3]
    from rbk_sym.io.ranges import check_value
    from rbk_sym.io.schema import SCENARIO, SCHEMA

    # one rule for a value wherever it is read: the scenario's [current] and the vessel's
    check_value(SCENARIO["current"], "speed", speed, "--current: SPEED")
    check_value(SCENARIO["current"], "direction_deg", direction_deg, "--current: DIRECTION_DEG")
    check_value(SCHEMA["current"], "velocity_ned", w_c, "--current: W_C")
    if w_c != 0 and vessel.model.current_form == "planar":
        raise ValueError(
            f'--current: W_C must be 0 under the vessel\'s [current] form = "planar" (got {w_c!r})'
        )
    v_c = np.asarray(current_ned(NUMPY, speed, np.radians(direction_deg), w_c), dtype=float).ravel()
    return replace(vessel, craft=replace(vessel.model, v_c_ned=v_c))


def _inputs(
    args: argparse.Namespace, vessel: Vessel, tau: np.ndarray, T: float
) -> tuple[np.ndarray, bool]:
    """The input (constant, or a row per step of --dt) and whether it is the actuators'."""
    from rbk_sym.io.input_file import held_inputs, read_input_file

    given = [f for f, v in (("--u", args.u), ("--u-file", args.u_file)) if v is not None]
    if len(given) == 2:
        raise ValueError("--u, --u-file: give constant inputs or a file of them, not both")
    if given and any(args.tau):
        raise ValueError(f"{given[0]}, --tau: give the inputs or a constant force, not both")
    if args.u is not None:
        return actuator_inputs(vessel, args.u, args.u_kind, "simulate"), True
    if args.u_file is None:
        if args.u_kind != "input":
            raise ValueError("--u-kind: applies to --u or --u-file")
        return tau, False
    choices = [TAU_NAMES] + ([vessel.actuators.input_names] if vessel.actuators else [])
    f = read_input_file(args.u_file, choices, "--u-file")
    rows = held_inputs(f, args.dt, round(T / args.dt))
    if f.names == TAU_NAMES:
        if args.u_kind != "input":
            raise ValueError("--u-kind shaft: a file of forces X..N has no shaft speeds")
        if args.dofs != "6dof":
            rows = rows[:, list(DOF_SETS[args.dofs][1])]
        return rows, False
    return actuator_inputs(vessel, rows, args.u_kind, "simulate"), True


def _input_columns(
    vessel: Vessel, dofs: Dofs, u: np.ndarray, by_actuators: bool, n: int
) -> dict[str, np.ndarray]:
    """The inputs at each output time, by name: what ``rbk-sym estimate`` reads.

    Held over each step; the last output time repeats the last step's.
    """
    names = (vessel.actuators.input_names if by_actuators and vessel.actuators else
             tuple(TAU_NAMES[i] for i in DOF_SETS[dofs][1]))  # fmt: skip
    rows = np.broadcast_to(u, (n - 1, len(names))) if u.ndim == 1 else u
    rows = np.vstack([rows, rows[-1:]])
    return {name: rows[:, j] for j, name in enumerate(names)}


def _excite(args: argparse.Namespace, vessel: Vessel) -> int:
    """``simulate --excite``: a multi-sine log for ``rbk-sym identify``."""
    from dataclasses import replace

    from rbk_sym.identify.excitation import excitation_log
    from rbk_sym.io.logs import write_log

    if not args.log:
        raise ValueError("--excite: give --log FILE.csv")
    if not (0 <= args.noise < 1):
        raise ValueError(f"--noise: must be in [0, 1) (got {args.noise!r})")
    T = 120.0 if args.T is None else args.T
    try:
        log = excitation_log(vessel.model, T, args.dt, seed=args.seed, with_accel=args.accel,
                             amplitude=args.amplitude, progress=progress_stream(args))  # fmt: skip
    except NumericalError as e:  # a model valid for gentle motion only
        raise NumericalError(f"{e}; try a smaller --amplitude (now {args.amplitude:g})") from None
    if args.noise:
        rng = np.random.default_rng(args.seed + 1)
        noisy = lambda a: a + args.noise * np.sqrt(np.mean(a**2, axis=0)) * rng.normal(size=a.shape)  # noqa: E731
        log = replace(log, nu=noisy(log.nu), tau=noisy(log.tau), eta=noisy(log.eta))
    write_log(args.log, log)
    info = {"vessel": vessel.name, "log": args.log, "samples": len(log.t), "T": float(log.t[-1]),
            "noise": args.noise, "accel_columns": args.accel}  # fmt: skip
    if args.json:
        print(json_dumps(info))
    else:
        noise = f", noise {args.noise:g} x RMS" if args.noise else ""
        print(f"vessel {vessel.name}: multi-sine excitation, {len(log.t)} samples "
              f"over {log.t[-1]:g} s{noise}")  # fmt: skip
        print(f"wrote log: {args.log}")
    return 0
