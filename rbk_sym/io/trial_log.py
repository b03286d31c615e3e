"""Sea-trial logs: what ``simulate --manoeuvre`` writes and ``identify --log`` reads.

The columns of :mod:`rbk_sym.io.sensor_log` (``t``, the actuators' inputs by name, each sensor's
``<name>_<component>``, empty where it has no sample) and the true state by name (for tests).
Beside ``LOG.csv``, ``LOG.json`` (:func:`log_record`) records what made it: the vessel, the
manoeuvre and its figures, the sensors, the seed and ``dofs``, the model that sailed it, which
``identify --log`` and ``estimate`` take unless told. An output-error fit needs more of a log
than an estimator does: a uniform time step (a jump is a dropout), every sample finite, and no
sensor silent for longer than :data:`MAX_SILENT_PERIODS` of its periods; each is refused naming
the row and the column.

The default sensors (``--sensors default``), SI: a GNSS antenna at 5 Hz with 2 cm noise on
a lever arm of ``[0.5, 0, -1]`` m; a compass at 10 Hz with 0.1 deg; an IMU at 100 Hz at the CO
(a gyro of 1e-3 rad/s noise with a constant bias of 2e-3 rad/s std, an accelerometer of
0.02 m/s^2 with 0.05 m/s^2). A submerged craft, which GNSS does not reach, has a DVL at 5 Hz
with 1 cm/s and a depth sensor at 5 Hz with 2 cm in its place.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any, cast

import numpy as np

from rbk_sym.io.atomic import write_files_atomically
from rbk_sym.io.jsonout import dumps as json_dumps
from rbk_sym.io.paths import read_input_text
from rbk_sym.io.sensor_log import SensorLog, read_sensor_log
from rbk_sym.marine.restoring import Submerged
from rbk_sym.marine.sensors import Sensor
from rbk_sym.marine.vessel import Vessel
from rbk_sym.names import DOF_SETS, Dofs
from rbk_sym.validation import shown

__all__ = [
    "MAX_SILENT_PERIODS",
    "default_sensors",
    "log_record",
    "logs_model",
    "read_trial_log",
    "record_path",
    "trial_log_text",
]

#: The longest a sensor may go without a sample, in its periods, before it is a dropout
MAX_SILENT_PERIODS = 3.0


def default_sensors(vessel: Vessel) -> tuple[Sensor, ...]:
    """The default sensors of ``vessel`` (see the module's docstring)."""
    imu = (
        Sensor(kind="gyro", name="gyro", rate=100.0, noise_std=1e-3, bias_std=2e-3),
        Sensor(kind="accelerometer", name="acc", rate=100.0, noise_std=0.02, bias_std=0.05),
    )
    heading = Sensor(kind="compass", name="compass", rate=10.0, noise_std=math.radians(0.1))
    if isinstance(vessel.model.restoring, Submerged):
        return (
            Sensor(kind="dvl", name="dvl", rate=5.0, noise_std=0.01),
            Sensor(kind="depth", name="depth", rate=5.0, noise_std=0.02),
            heading,
            *imu,
        )
    return (
        Sensor(kind="gnss", name="gnss", rate=5.0, noise_std=0.02, r=(0.5, 0.0, -1.0)),
        heading,
        *imu,
    )


def trial_log_text(t: np.ndarray, inputs: dict[str, np.ndarray], samples: dict[str, np.ndarray],
                   truth: dict[str, np.ndarray]) -> str:  # fmt: skip
    """The CSV text: ``t``, the inputs, the samples (empty where none), the true state."""
    cols = {"t": t, **inputs, **samples, **truth}
    table = np.column_stack(list(cols.values()))
    lines = [",".join(cols)]
    lines += [",".join("" if np.isnan(v) else f"{v:.17g}" for v in row) for row in table]
    return "\n".join(lines) + "\n"


def write_trial_log(path: Path, text: str, record: dict[str, Any] | None = None) -> None:
    """Write the log whole, and its record (:func:`record_path`) beside it.

    Atomically: never half a file, never a log without its record.
    """
    files = {path.name: text}
    if record is not None:
        files[record_path(path).name] = json_dumps(record) + "\n"
    write_files_atomically(path.parent, files)


def record_path(log: str | Path) -> Path:
    """Where the record of ``log`` is: ``LOG.json`` beside ``LOG.csv``."""
    return Path(log).with_suffix(".json")


def log_record(log: str | Path) -> dict[str, Any] | None:
    """The record beside ``log`` (None without one; ``ValueError`` naming a malformed one)."""
    p = record_path(log)
    if not p.exists():
        return None
    text = read_input_text(p, "log record", 1 << 20)
    try:
        rec = json.loads(text)
    except json.JSONDecodeError as e:
        raise ValueError(f"{p}: not valid JSON ({e.msg} at line {e.lineno})") from None
    if not isinstance(rec, dict):
        raise ValueError(f"{p}: must be a JSON object (the record simulate --manoeuvre writes)")
    return rec


def logs_model(paths: list[str], given: Dofs | None, default: Dofs) -> tuple[Dofs, list[str]]:
    """The DOFs to model ``paths`` with, and the warnings to give.

    ``given`` (a ``--dofs``), else the model the logs' records name (``dofs``, all alike), else
    ``default``.

    A warning names each log recorded by a model with more DOFs than the one chosen: the
    smaller model's values absorb the motion it lacks.
    """
    recorded: dict[str, Dofs] = {}
    for p in paths:
        rec = log_record(p)
        if rec is None or "dofs" not in rec:
            continue
        if rec["dofs"] not in DOF_SETS:
            raise ValueError(f"{record_path(p)}: dofs: must be one of {', '.join(DOF_SETS)} "
                             f"(got {shown(str(rec['dofs']))})")  # fmt: skip
        recorded[p] = cast(Dofs, rec["dofs"])  # checked above
    models = sorted(set(recorded.values()))
    if given is None and len(models) > 1:
        raise ValueError(f"--log: the logs were made by different models ({', '.join(models)}); "
                         "give --dofs")  # fmt: skip
    dofs = given or (models[0] if models else default)
    size = {d: len(DOF_SETS[d][1]) for d in DOF_SETS}
    warnings = [f"{p} was made by the {m} model; the {dofs} model lacks "
                f"{size[m] - size[dofs]} of its DOFs, whose motion the fit's values absorb"
                for p, m in recorded.items() if size[m] > size[dofs]]  # fmt: skip
    return dofs, warnings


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
            beyond = np.flatnonzero(here & (np.abs(v) > s.range))
            if beyond.size:
                raise ValueError(f"{src}: row {int(beyond[0]) + 2}, column {c}: "
                                 f"{v[beyond[0]]:.6g} is beyond a {s.kind}'s physical range "
                                 f"({s.range:g}); a fault, not a sample")  # fmt: skip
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
