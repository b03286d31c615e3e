"""Time-varying inputs from a CSV file (``rbk-sym simulate --u-file``).

The header is ``t`` (s), then the inputs by name: the force ``X, Y, Z, K, M, N`` (N, N m) or
the vessel's actuators' inputs (``rbk-sym show --json`` lists them, e.g. ``port.thrust``).
Times start at 0 and increase; each row holds from its time to the next (zero-order hold, as
a controller sampled at those times commands them).
"""

from __future__ import annotations

import csv
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rbk_sym.io.paths import check_input_file

__all__ = ["InputFile", "held_inputs", "read_input_file"]


@dataclass(frozen=True, eq=False)
class InputFile:
    """The file's times (s), its input names and a row of values per time."""

    t: np.ndarray
    names: tuple[str, ...]
    values: np.ndarray


def read_input_file(path: str | Path, choices: Sequence[tuple[str, ...]], what: str) -> InputFile:
    """Read and check the file; its header must be ``t`` and one of ``choices`` of names.

    ``ValueError`` naming ``what`` (the option), the line and the rule.
    """
    p = check_input_file(path, what.lstrip("-").replace("-", "_"))  # a regular file, not /dev/zero
    try:
        with open(p, newline="", encoding="utf-8") as fh:
            rows = list(csv.reader(fh))
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise ValueError(f"{what}: cannot read {path}: {e.__class__.__name__}") from None
    rows = [r for r in rows if r and any(c.strip() for c in r)]
    if not rows:
        raise ValueError(f"{what}: {path} is empty (need a header t, inputs...)")
    header = tuple(c.strip() for c in rows[0])
    names = header[1:]
    if header[:1] != ("t",) or names not in [tuple(c) for c in choices]:
        options = " or ".join("t," + ",".join(c) for c in choices)
        raise ValueError(f"{what}: the header must be {options} (got {','.join(header)})")
    t, vals = [], []
    for line, r in enumerate(rows[1:], start=2):
        if len(r) != len(header):
            raise ValueError(f"{what}: line {line}: {len(r)} columns, the header has {len(header)}")
        try:
            nums = [float(c) for c in r]
        except ValueError:
            raise ValueError(f"{what}: line {line}: every entry must be a number") from None
        if not all(math.isfinite(x) for x in nums):
            raise ValueError(f"{what}: line {line}: every entry must be finite")
        t.append(nums[0])
        vals.append(nums[1:])
    if not t:
        raise ValueError(f"{what}: {path} has a header and no rows")
    ta = np.array(t)
    if ta[0] != 0.0:
        raise ValueError(f"{what}: line 2: the first time must be 0 (got {ta[0]!r})")
    if np.any(np.diff(ta) <= 0):
        line = int(np.argmax(np.diff(ta) <= 0)) + 3
        raise ValueError(f"{what}: line {line}: times must increase")
    return InputFile(ta, names, np.array(vals))


def held_inputs(f: InputFile, dt: float, steps: int) -> np.ndarray:
    """A row per step ``k`` of ``dt``: the file's row in force at ``k dt`` (zero-order hold)."""
    tk = dt * np.arange(steps)
    idx = np.searchsorted(f.t, tk + 1e-9 * dt, side="right") - 1  # a row at k dt holds from k dt
    return f.values[idx]
