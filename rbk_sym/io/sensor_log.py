"""A log of inputs and sensor samples for ``rbk-sym estimate``.

What ``rbk-sym simulate --csv`` writes for a vessel with ``[[sensors]]``.

CSV with a header row, any column order, unknown columns ignored:

- required: ``t`` (s, strictly increasing, finite, and by the rules of every log reader,
  :func:`~rbk_sym.io.log_times.check_times`); the model's inputs by name (the actuators'
  ``<name>.thrust`` ..., or ``X Y Z K M N`` of its DOFs), finite;
- each sensor's columns ``<name>_<component>``: an empty cell where it has no sample; ``nan``,
  ``inf`` or a value beyond the sensor's physical range is a bad sample, rejected and counted
  by the estimator;
- optional: the true state by the model's names (``x``, ``psi``, ``u`` ...), for the errors.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rbk_sym.io.log_times import check_times
from rbk_sym.io.paths import check_input_file
from rbk_sym.marine.sensors import Sensor
from rbk_sym.validation import shown

__all__ = ["SensorLog", "log_header", "read_sensor_log"]


@dataclass(frozen=True)
class SensorLog:
    """The log's times, inputs (rows), samples by column, truth (or None).

    ``present[c]`` is False where column ``c``'s cell is empty (no sample); a present cell
    may hold NaN or inf (a bad sample).
    """

    t: np.ndarray
    u: np.ndarray
    samples: dict[str, np.ndarray]
    present: dict[str, np.ndarray]
    truth: np.ndarray | None


def _cell(s: str, src: str, row: int, col: str, empty_ok: bool) -> float:
    s = s.strip()
    if not s:
        if empty_ok:
            return math.nan
        raise ValueError(f"{src}: row {row}, column {shown(col)}: empty")
    try:
        return float(s)
    except ValueError:
        raise ValueError(
            f"{src}: row {row}, column {shown(col)}: not a number ({shown(s)})"
        ) from None


def log_header(path: str | Path) -> list[str]:
    """The column names of a log's header row (the file checked as an input)."""
    p = check_input_file(path, "log")
    try:
        with open(p, encoding="utf-8-sig", newline="") as fh:
            return [h.strip() for h in next(csv.reader(fh), [])]
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise ValueError(f"{path}: cannot read the log ({e.__class__.__name__}: {e})") from None


def read_sensor_log(
    path: str | Path, sensors: tuple[Sensor, ...], input_names: tuple[str, ...],
    state_names: tuple[str, ...],
) -> SensorLog:  # fmt: skip
    """Read and check a log (see the module's docstring).

    A ``ValueError`` names the file, the row and the column.
    """
    src = str(path)
    p = check_input_file(path, "log")
    try:
        with open(p, encoding="utf-8-sig", newline="") as fh:
            rows = list(csv.reader(fh))
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise ValueError(f"{src}: cannot read the log ({e.__class__.__name__}: {e})") from None
    if not rows or not any(h.strip() for h in rows[0]):
        raise ValueError(f"{src}: empty file (expected a header row)")
    header = [h.strip() for h in rows[0]]
    col = {h: i for i, h in enumerate(header)}
    if len(col) != len(header):
        dup = next(h for h in header if header.count(h) > 1)
        raise ValueError(f"{src}: column {shown(dup)}: appears more than once in the header")
    sensor_cols = [c for s in sensors for c in s.columns]
    for c in ("t", *input_names, *sensor_cols):
        if c not in col:
            raise ValueError(f"{src}: column {shown(c)}: missing (needed: t, the inputs "
                             f"{' '.join(input_names)}, the sensors' columns)")  # fmt: skip
    body = [r for r in rows[1:] if any(x.strip() for x in r)]
    if len(body) < 2:
        raise ValueError(f"{src}: {len(body)} data rows; an estimate needs at least 2")
    truth_cols = [c for c in state_names if c in col]
    has_truth = len(truth_cols) == len(state_names)
    t: list[float] = []
    u: list[list[float]] = []
    samples: dict[str, list[float]] = {c: [] for c in sensor_cols}
    present: dict[str, list[bool]] = {c: [] for c in sensor_cols}
    truth: list[list[float]] = []
    for k, r in enumerate(body):
        row = k + 2
        if len(r) != len(header):
            raise ValueError(f"{src}: row {row}: {len(r)} cells for {len(header)} columns")
        tk = _cell(r[col["t"]], src, row, "t", False)
        uk = [_cell(r[col[c]], src, row, c, False) for c in input_names]
        if not all(math.isfinite(x) for x in (tk, *uk)):
            bad = next(c for c, x in zip(("t", *input_names), (tk, *uk), strict=True)
                       if not math.isfinite(x))  # fmt: skip
            raise ValueError(f"{src}: row {row}, column {shown(bad)}: must be finite")
        if t and not tk > t[-1]:
            raise ValueError(
                f"{src}: row {row}, column t: must increase (got {tk!r} after {t[-1]!r})"
            )
        t.append(tk)
        u.append(uk)
        for c in sensor_cols:
            samples[c].append(_cell(r[col[c]], src, row, c, True))
            present[c].append(bool(r[col[c]].strip()))
        if has_truth:
            truth.append([_cell(r[col[c]], src, row, c, False) for c in state_names])
    check_times(src, np.array(t))
    return SensorLog(np.array(t), np.array(u).reshape(len(t), len(input_names)),
                     {c: np.array(v) for c, v in samples.items()},
                     {c: np.array(v, dtype=bool) for c, v in present.items()},
                     np.array(truth) if has_truth else None)  # fmt: skip
