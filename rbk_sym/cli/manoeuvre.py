"""``rbk-sym simulate --manoeuvre``: sail a standard manoeuvre and write its sea-trial log.

The vessel's own actuators sail it (:mod:`rbk_sym.marine.manoeuvres`); ``--out DIR`` gets
``DIR/log.csv``: ``t``, the inputs, the sensors' samples (``--sensors FILE`` with
``[[sensors]]`` tables, or ``default``: :func:`rbk_sym.io.trial_log.default_sensors`) and the
true state. The manoeuvre's figures (:mod:`rbk_sym.marine.manoeuvre_figures`) go to stdout.
"""

from __future__ import annotations

import argparse
import math
import tomllib
from pathlib import Path

from rbk_sym.cli.common import finite, positive
from rbk_sym.io.jsonout import dumps as json_dumps
from rbk_sym.io.vessel import Vessel
from rbk_sym.marine.sensors import Sensor

__all__ = ["add_arguments", "load_sensors", "run"]


def add_arguments(m: argparse.ArgumentParser) -> None:
    """The options of a manoeuvre (on ``rbk-sym simulate``)."""
    from rbk_sym.marine.manoeuvres import MANOEUVRES

    m.add_argument("--manoeuvre", choices=MANOEUVRES, help="sail this standard manoeuvre "
                   "(ITTC) with the vessel's actuators; with --out DIR")  # fmt: skip
    m.add_argument("--angle", type=finite, default=10.0, metavar="DEG",
                   help="with --manoeuvre: the rudder angle and zig-zag switch angle (10)")  # fmt: skip
    m.add_argument("--throttle", type=positive, default=0.7, metavar="FRACTION",
                   help="with --manoeuvre: of the largest forward thrust (0.7)")  # fmt: skip
    m.add_argument("--hold", type=positive, default=30.0, metavar="SECONDS",
                   help="with --manoeuvre: each step's length (30 s)")  # fmt: skip
    m.add_argument("--approach", type=finite, default=20.0, metavar="SECONDS",
                   help="with --manoeuvre: straight ahead first (20 s)")  # fmt: skip
    m.add_argument("--u0", type=finite, default=0.0, metavar="M/S",
                   help="with --manoeuvre: the surge speed at the start (0; a model whose "
                   "thrust needs way on, as npsauv's, needs one)")  # fmt: skip
    m.add_argument("--plane", choices=("horizontal", "vertical"), default="horizontal",
                   help="with --manoeuvre zigzag: on heading, or on pitch by the stern plane")  # fmt: skip
    m.add_argument("--sensors", metavar="FILE|default",
                   help="with --manoeuvre: [[sensors]] of a TOML file, or the default set")  # fmt: skip
    m.add_argument("--out", metavar="DIR", help="with --manoeuvre: write DIR/log.csv")


def load_sensors(spec: str | None, vessel: Vessel, flag: str = "--sensors") -> tuple[Sensor, ...]:
    """The sensors of ``spec``: ``default``, a TOML file's ``[[sensors]]``, or the vessel's."""
    from rbk_sym.io.paths import read_input_text
    from rbk_sym.io.sensor_section import parse_sensors
    from rbk_sym.io.trial_log import default_sensors

    if spec is None:
        if not vessel.sensors:
            raise ValueError(f"{flag}: vessel {vessel.name!r} has no [[sensors]]; give "
                             f"{flag} default or a file")  # fmt: skip
        return vessel.sensors
    if spec == "default":
        return default_sensors(vessel)
    text = read_input_text(Path(spec), flag.lstrip("-"), 1 << 20)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise ValueError(f"{flag}: {spec}: not valid TOML ({e})") from None
    if "sensors" not in data:
        raise ValueError(f"{flag}: {spec}: has no [[sensors]] tables")
    try:
        return parse_sensors(data["sensors"])
    except ValueError as e:
        raise ValueError(f"{flag}: {spec}: {e}") from None


def run(args: argparse.Namespace, vessel: Vessel) -> int:
    """Sail, sample the sensors, write the log; print the figures."""
    from rbk_sym.cli.common import check_outputs, progress_stream, warn_free_dofs
    from rbk_sym.io.paths import check_output_dir
    from rbk_sym.io.trial_log import record_path, trial_log_text, write_trial_log
    from rbk_sym.io.vessel import vessel_files
    from rbk_sym.marine.manoeuvre_figures import figures
    from rbk_sym.marine.manoeuvres import Manoeuvre, sail
    from rbk_sym.marine.sensors import sample
    from rbk_sym.progress import Progress

    if args.out is None:
        raise ValueError("--manoeuvre: give --out DIR (the log is written there)")
    if args.plane == "vertical" and args.manoeuvre != "zigzag":
        raise ValueError("--plane vertical: the zig-zag's only")
    if args.plane == "vertical" and args.dofs != "6dof":
        raise ValueError(f"--plane vertical: the {args.dofs} model has no pitch; give --dofs 6dof")
    if not args.throttle <= 1:
        raise ValueError(f"--throttle: must be in (0, 1] (got {args.throttle!r})")
    if not 0 <= args.approach:
        raise ValueError(f"--approach: must be >= 0 s (got {args.approach!r})")
    if args.T is not None and not args.T > args.approach:
        raise ValueError(f"--T: must be longer than --approach ({args.approach:g} s): the "
                         f"manoeuvre starts after it (got {args.T:g})")  # fmt: skip
    if not 0 < abs(args.angle) <= 90:
        raise ValueError(f"--angle: must be in (0, 90] deg in size (got {args.angle!r})")
    if vessel.actuators is None:
        raise ValueError(f"--manoeuvre: vessel {vessel.name!r} has no [[actuators]] to sail it")
    out = check_output_dir(args.out, "out")
    log = out / "log.csv"
    files_in = {
        **vessel_files(vessel),
        "sensors": None if args.sensors == "default" else args.sensors,
    }
    check_outputs(files_in, {"out": log, "out's record": record_path(log)})
    sensors = load_sensors(args.sensors, vessel)
    m = Manoeuvre(kind=args.manoeuvre, angle=args.angle, throttle=args.throttle, approach=args.approach, hold=args.hold, T=args.T,
                  plane=args.plane, u0=args.u0)  # fmt: skip
    dt = 0.01 if args.dt is None else args.dt
    warn_free_dofs(vessel, args.dofs)
    with Progress(progress_stream(args)) as bar:
        s = sail(vessel, m, args.dofs, dt, bar.update)
    smp = sample(sensors, s.state_names, s.t, s.X, s.Xdot, seed=args.seed + 1)
    inputs = {n: s.U[:, j] for j, n in enumerate(vessel.actuators.input_names)}
    truth = {n: s.X[:, j] for j, n in enumerate(s.state_names)}
    text = trial_log_text(s.t, inputs, smp, truth)
    info = {"vessel": vessel.name, "manoeuvre": m.kind, "angle_deg": m.angle,
            "plane": m.plane, "dofs": args.dofs, "samples": len(s.t), "dt": dt,
            "sensors": [x.name for x in sensors], "seed": args.seed, "log": str(out / "log.csv"),
            "figures": figures(s, m)}  # fmt: skip
    out.mkdir(parents=True, exist_ok=True)
    write_trial_log(log, text, info)  # and log.json, its record
    if args.json:
        print(json_dumps(info))
        return 0
    print(f"vessel {vessel.name}: {m.kind} {m.angle:g} deg ({m.plane}), {args.dofs}, "
          f"{len(s.t)} samples of {dt:g} s")  # fmt: skip
    for k, v in info["figures"].items():
        shown = (f"{v:.4g}" if isinstance(v, float) and math.isfinite(v) else
                 "; ".join(f"{a:g}: {b:.4g}" for a, b in v) if isinstance(v, list) else str(v))  # fmt: skip
        print(f"  {k:28} {shown}")
    print(f"wrote log: {out / 'log.csv'}")
    return 0
