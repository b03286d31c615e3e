"""Sea-trial logs: what ``simulate --manoeuvre`` writes and ``identify --log`` reads.

The columns of :mod:`rbk_sym.io.sensor_log` (``t``, the actuators' inputs by name, each
sensor's ``<name>_<component>``, empty where it has no sample) and the true state by name
(for tests). An output-error fit needs more of a log than an estimator does: a uniform time
step (a jump is a dropout), every sample finite, and no sensor silent for longer than
:data:`MAX_SILENT_PERIODS` of its periods; each is refused naming the row and the column.

The default sensors (``--sensors default``), SI: a GNSS antenna at 5 Hz with 2 cm noise on
a lever arm of ``[0.5, 0, -1]`` m; a compass at 10 Hz with 0.1 deg; an IMU at 100 Hz at the CO
(a gyro of 1e-3 rad/s noise with a constant bias of 2e-3 rad/s std, an accelerometer of
0.02 m/s^2 with 0.05 m/s^2). A submerged craft, which GNSS does not reach, has a DVL at 5 Hz
with 1 cm/s and a depth sensor at 5 Hz with 2 cm in its place.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from rbk_sym.io.atomic import write_files_atomically
from rbk_sym.io.sensor_log import SensorLog, read_sensor_log
from rbk_sym.marine.restoring import Submerged
from rbk_sym.marine.sensors import Sensor
from rbk_sym.marine.vessel import Vessel

__all__ = ["MAX_SILENT_PERIODS", "default_sensors", "read_trial_log", "trial_log_text"]

#: The longest a sensor may go without a sample, in its periods, before it is a dropout
MAX_SILENT_PERIODS = 3.0


def default_sensors(vessel: Vessel) -> tuple[Sensor, ...]:
    """The default sensors of ``vessel`` (see the module's docstring)."""
    imu = (Sensor("gyro", "gyro", 100.0, 1e-3, bias_std=2e-3),
           Sensor("accelerometer", "acc", 100.0, 0.02, bias_std=0.05))  # fmt: skip
    heading = Sensor("compass", "compass", 10.0, math.radians(0.1))
    if isinstance(vessel.model.restoring, Submerged):
        return (Sensor("dvl", "dvl", 5.0, 0.01), Sensor("depth", "depth", 5.0, 0.02),
                heading, *imu)  # fmt: skip
    return (Sensor("gnss", "gnss", 5.0, 0.02, (0.5, 0.0, -1.0)), heading, *imu)


def trial_log_text(t: np.ndarray, inputs: dict[str, np.ndarray], samples: dict[str, np.ndarray],
                   truth: dict[str, np.ndarray]) -> str:  # fmt: skip
    """The CSV text: ``t``, the inputs, the samples (empty where none), the true state."""
    cols = {"t": t, **inputs, **samples, **truth}
    table = np.column_stack(list(cols.values()))
    lines = [",".join(cols)]
    lines += [",".join("" if np.isnan(v) else f"{v:.17g}" for v in row) for row in table]
    return "\n".join(lines) + "\n"


def write_trial_log(path: Path, text: str) -> None:
    """Write the log whole (atomically: never half a file)."""
    write_files_atomically(path.parent, {path.name: text})


def read_trial_log(path: str | Path, sensors: tuple[Sensor, ...], input_names: tuple[str, ...],
                   state_names: tuple[str, ...]) -> SensorLog:  # fmt: skip
    """Read a log and check it for a fit (``ValueError`` naming the file, row and column)."""
    log = read_sensor_log(path, sensors, input_names, state_names)
    src, t = str(path), log.t
    dt = np.diff(t)
    step = float(np.median(dt))
    bad = np.flatnonzero(np.abs(dt - step) > 1e-6 * step + 1e-9)
    if bad.size:
        k = int(bad[0]) + 1
        raise ValueError(
            f"{src}: row {k + 2}, column t: the step is {dt[k - 1]:.6g} s where the log's is "
            f"{step:.6g} s (a dropout or a jitter); identify needs a uniform time grid"
        )
    for s in sensors:
        for c in s.columns:
            here = log.present[c]
            v = log.samples[c]
            nonfinite = np.flatnonzero(here & ~np.isfinite(v))
            if nonfinite.size:
                raise ValueError(f"{src}: row {int(nonfinite[0]) + 2}, column {c}: not a finite "
                                 f"sample ({v[nonfinite[0]]!r})")  # fmt: skip
            idx = np.flatnonzero(here)
            if idx.size == 0:
                raise ValueError(f"{src}: column {c}: no samples")
            edges = np.r_[t[0], t[idx], t[-1]]
            gaps = np.diff(edges)
            g = int(np.argmax(gaps))
            if gaps[g] > MAX_SILENT_PERIODS / s.rate + step:
                row = int(np.searchsorted(t, edges[g])) + 2
                raise ValueError(
                    f"{src}: row {row}, column {c}: no sample for {gaps[g]:.6g} s (a dropout; "
                    f"the sensor samples at {s.rate:g} Hz); cut the log there or give its parts "
                    "as logs of their own"
                )
    return log
