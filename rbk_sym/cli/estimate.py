"""``rbk-sym estimate``: the vessel model's own EKF over a log of inputs and sensor samples.

The filter (continuous-discrete EKF on the vessel's x_dot, gyro biases, multi-rate updates,
the compass innovation wrapped) reads the vessel's [[sensors]] from the log (as ``rbk-sym
simulate --csv`` writes it for such a vessel) and writes the estimates and their standard
deviations; with the true state in the log, the errors too.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

import numpy as np

from rbk_sym.cli.common import check_outputs, vessel_option, warn_free_dofs
from rbk_sym.io.jsonout import dumps as json_dumps
from rbk_sym.io.paths import check_output_file
from rbk_sym.io.vessel import load_vessel, vessel_files
from rbk_sym.marine.sensors import Sensor
from rbk_sym.names import DOF_SETS, TAU_NAMES


def add_arguments(e: argparse.ArgumentParser) -> None:
    """The options of ``rbk-sym estimate``."""
    vessel_option(e)
    e.add_argument("--log", metavar="FILE.csv", required=True,
                   help="t, the inputs, the sensors' columns (empty: no sample); optionally "
                   "the true state")  # fmt: skip
    e.add_argument("--dofs", choices=tuple(reversed(DOF_SETS)),
                   help="the model estimated with (default: the one the log's record names, "
                   "LOG.json beside LOG.csv as simulate --manoeuvre writes it; else 6dof)")  # fmt: skip
    e.add_argument("--sensors", metavar="FILE|default", help="the sensors that made the log "
                   "([[sensors]] of a TOML file, or default: simulate --manoeuvre's default "
                   "set; default: the vessel's)")  # fmt: skip
    e.add_argument("--x0", nargs="+", type=float, metavar="X",
                   help="the initial estimate, the model's states in order (default: the "
                   "first GNSS/compass/depth samples, at rest)")  # fmt: skip
    e.add_argument(
        "--estimator",
        choices=("ekf", "mhe"),
        default="ekf",
        help="the model's EKF (default), or its moving-horizon estimator (RTI on HPIPM)",
    )
    e.add_argument(
        "--horizon", type=int, default=20,
        help="the MHE's window, in rows of the log (2 to 200; default 20)",
    )  # fmt: skip
    e.add_argument("--out", metavar="FILE.csv", help="write t, the estimates, std_<state>")
    e.add_argument("--json", action="store_true", help="print one JSON object")


def _start(
    names: tuple[str, ...], log_samples: dict[str, np.ndarray], sensors: tuple[Sensor, ...]
) -> np.ndarray:
    """The default initial estimate: at rest where the first samples put it.

    GNSS x, y; compass psi; depth z (lever arms left out: the filter's first updates take them),
    each from its first usable sample (finite, within the sensor's physical range).
    """
    x0 = np.zeros(len(names))
    limit = {c: s.range for s in sensors for c in s.columns}
    ok = {c: np.isfinite(v) & (np.abs(v) <= limit.get(c, np.inf)) for c, v in log_samples.items()}
    first = {c: v[np.flatnonzero(ok[c])[0]] for c, v in log_samples.items() if np.any(ok[c])}
    for s in sensors:
        for target, col in zip(s.spec.positions, s.columns, strict=False):
            if target in names and col in first:
                x0[names.index(target)] = first[col]
    return x0


def run(args: argparse.Namespace) -> int:
    """Estimate; print the final estimate and the errors (or one JSON object)."""
    from rbk_sym.cli.manoeuvre import load_sensors
    from rbk_sym.estimation.run import estimate_log, state_errors
    from rbk_sym.io.sensor_log import log_header, read_sensor_log
    from rbk_sym.io.trial_log import logs_model, record_path
    from rbk_sym.marine.fluid_memory import MEMORY_STATE_PREFIX

    if not 2 <= args.horizon <= 200:  # before any work
        raise ValueError(f"--horizon: must be from 2 to 200 rows (got {args.horizon})")
    files_in = {"log": args.log, "log's record": str(record_path(args.log)),
                "vessel": args.vessel, "sensors": None if args.sensors == "default" else args.sensors}  # fmt: skip
    if args.out is not None:
        check_output_file(args.out, "out")
        check_outputs(files_in, {"out": args.out})
    vessel = load_vessel(args.vessel)
    check_outputs({**files_in, **vessel_files(vessel)}, {"out": args.out})
    sensors = load_sensors(args.sensors, vessel)
    dofs, small = logs_model([args.log], args.dofs, "6dof")
    warn_free_dofs(vessel, dofs)
    for w in small:
        print(f"rbk-sym estimate: warning: {w}", file=sys.stderr)
    acts = vessel.actuators
    header = log_header(args.log)
    tau_names = tuple(TAU_NAMES[i] for i in DOF_SETS[dofs][1])
    inputs: tuple[str, ...] = tau_names
    if acts is not None and all(n in header for n in acts.input_names):
        inputs = acts.input_names  # the actuators' commands, when the log has them
    elif not all(n in header for n in tau_names) and acts is not None:
        inputs = acts.input_names  # neither: say the actuators' are missing
    ss = vessel.model.state_space("SX", dofs=dofs, actuators=acts if inputs != tau_names else None)
    # the log's true state is [eta; nu]: a fluid memory's states (after nu) are the filter's
    logged = tuple(n for n in ss.state_names if not n.startswith(MEMORY_STATE_PREFIX))
    log = read_sensor_log(args.log, sensors, inputs, logged)
    if args.x0 is not None and len(args.x0) != ss.nx:
        raise ValueError(f"--x0: must be {ss.nx} numbers ({', '.join(ss.state_names)})")
    x0 = np.array(args.x0) if args.x0 is not None else _start(ss.state_names, log.samples, sensors)
    if not np.all(np.isfinite(x0)):
        raise ValueError("--x0: must be finite")
    print(f"rbk-sym estimate: {len(log.t)} rows, {len(sensors)} sensors ...", file=sys.stderr)
    est = estimate_log(ss, sensors, log.t, log.u, log.samples, x0, present=log.present,
                       estimator=args.estimator, horizon=args.horizon)  # fmt: skip
    if args.out:
        from rbk_sym.io.atomic import write_files_atomically

        names = ["t", *est.names, *(f"std_{n}" for n in est.names)]
        table = np.column_stack([est.t, est.X, est.std])
        text = ",".join(names) + "\n" + "\n".join(",".join(f"{v:.12g}" for v in r) for r in table)
        p = Path(args.out)
        write_files_atomically(p.parent, {p.name: text + "\n"})
    info: dict[str, Any] = {"vessel": vessel.name, "rows": len(log.t), "states": list(est.names),
            "final": dict(zip(est.names, map(float, est.X[-1]), strict=True)),
            "final_std": dict(zip(est.names, map(float, est.std[-1]), strict=True)),
            "samples_used": est.used, "samples_rejected": est.rejected}  # fmt: skip
    if log.truth is not None:
        info["errors"] = state_errors(est.X, log.truth, logged)
    if args.json:
        print(json_dumps(info))
        return 0
    for n in est.names:
        print(f"{n:>12} = {info['final'][n]: .6g}  (std {info['final_std'][n]:.3g})")
    print("samples used: " + ", ".join(f"{k} {v}" for k, v in est.used.items()) +
          "; rejected: " + ", ".join(f"{k} {v}" for k, v in est.rejected.items()))  # fmt: skip
    for k, v in info.get("errors", {}).items():
        print(f"{k}: {v:.4g}")
    if args.out:
        print(f"wrote {args.out}")
    return 0
