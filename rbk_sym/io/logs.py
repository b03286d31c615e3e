"""Logged motion for identification: reading and writing the CSV.

CSV format: a header row naming the columns (any order; unknown columns are ignored):

- required: ``t`` (s, strictly increasing), ``u v w p q r`` (m/s, rad/s, in {b}),
  ``X Y Z K M N`` (N, N m, the applied forces and moments in {b});
- optional, all six or none: ``x y z phi theta psi`` (m, rad; zyx Euler angles, needed for
  restoring forces), ``u_dot v_dot w_dot p_dot q_dot r_dot`` (m/s^2, rad/s^2).

Rows are numbered as in the file (the header is row 1). Every cell must be a finite number
within the range of a vessel's motion (:data:`LOG_RANGES`); the header line is at most
:data:`MAX_HEADER_BYTES` long.
"""

from __future__ import annotations

import csv
import math
import warnings
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rbk_sym.io.paths import check_input_file
from rbk_sym.names import (
    ETA_BOUNDS,
    ETA_NAMES,
    ETA_UNITS,
    NU_BOUNDS,
    NU_DOT_BOUNDS,
    NU_NAMES,
    NU_UNITS,
    TAU_BOUNDS,
    TAU_NAMES,
    TAU_UNITS,
)
from rbk_sym.validation import shown

__all__ = [
    "DOT_COLUMNS",
    "ETA_COLUMNS",
    "LOG_RANGES",
    "MAX_HEADER_BYTES",
    "NU_COLUMNS",
    "TAU_COLUMNS",
    "LogData",
    "read_log",
    "write_log",
]

NU_COLUMNS = NU_NAMES
TAU_COLUMNS = TAU_NAMES
ETA_COLUMNS = ETA_NAMES
DOT_COLUMNS = tuple(f"{c}_dot" for c in NU_COLUMNS)
_MIN_ROWS = 20
#: The longest header line read (characters): a longer first line is not a header.
MAX_HEADER_BYTES = 1 << 24
#: |value| bounds of a log of vessel motion, by column, with the unit: the contract's
#: (:data:`rbk_sym.names.ETA_BOUNDS` and the others), so the regression stays finite.
LOG_RANGES: dict[str, tuple[float, str]] = {
    **{c: (b, u) for c, b, u in zip(ETA_COLUMNS, ETA_BOUNDS, ETA_UNITS, strict=True)},
    **{c: (b, u) for c, b, u in zip(NU_COLUMNS, NU_BOUNDS, NU_UNITS, strict=True)},
    **{c: (b, u) for c, b, u in zip(TAU_COLUMNS, TAU_BOUNDS, TAU_UNITS, strict=True)},
    **{
        c: (b, u.replace("/s", "/s^2"))
        for c, b, u in zip(DOT_COLUMNS, NU_DOT_BOUNDS, NU_UNITS, strict=True)
    },
}


@dataclass(frozen=True)
class LogData:
    """Samples as rows: ``t`` (n,), ``nu`` and ``tau`` (n, 6), optional ``eta`` and ``nu_dot``."""

    t: np.ndarray
    nu: np.ndarray
    tau: np.ndarray
    eta: np.ndarray | None = None
    nu_dot: np.ndarray | None = None
    source: str = "<memory>"


def _group(header: list[str], names: tuple[str, ...], what: str, src: str) -> list[int] | None:
    present = [c for c in names if c in header]
    if not present:
        return None
    if len(present) != len(names):
        missing = next(c for c in names if c not in header)
        raise ValueError(
            f"{src}: column {missing}: missing ({what} needs all of {' '.join(names)})"
        )
    return [header.index(c) for c in names]


def read_log(path: str | Path) -> LogData:
    """Read and validate a log; a ``ValueError`` names the file, the row and the column.

    The numbers are parsed by numpy in one pass; a log that breaks a rule is read again, row
    by row, to say which row and column.
    """
    src = str(path)
    p = check_input_file(path, "data")
    try:
        with open(p, encoding="utf-8-sig", newline="") as fh:  # a byte-order mark is dropped
            first = fh.readline(MAX_HEADER_BYTES + 1)
        if len(first) > MAX_HEADER_BYTES:
            raise ValueError(
                f"{src}: the first line is longer than {MAX_HEADER_BYTES} characters; expected "
                "a header row of column names"
            )
        if "\0" in first:
            raise ValueError(f"{src}: the first line holds NUL bytes; expected a CSV header row")
        try:
            header = [h.strip() for h in next(csv.reader([first]), [])]
        except csv.Error as e:  # a name beyond csv's field limit
            raise ValueError(f"{src}: the header row: {e}") from None
    except (OSError, UnicodeDecodeError) as e:
        raise ValueError(f"{src}: cannot read the log ({e.__class__.__name__}: {e})") from None
    if not header or header == [""]:
        raise ValueError(f"{src}: empty file (expected a header row)")
    counts = Counter(header)
    dup = sorted(h for h, c in counts.items() if c > 1)
    if dup:
        raise ValueError(f"{src}: column {shown(dup[0])}: appears more than once in the header")
    for c in ("t", *NU_COLUMNS, *TAU_COLUMNS):
        if c not in counts:
            raise ValueError(
                f"{src}: column {c}: missing (required: t, "
                f"{' '.join(NU_COLUMNS)}, {' '.join(TAU_COLUMNS)})"
            )
    eta_idx = _group(header, ETA_COLUMNS, "the pose", src)
    dot_idx = _group(header, DOT_COLUMNS, "the acceleration", src)
    col = {h: k for k, h in enumerate(header)}
    used = [col["t"]] + [col[c] for c in (*NU_COLUMNS, *TAU_COLUMNS)]
    used += (eta_idx or []) + (dot_idx or [])
    data = _parse_fast(p, len(header), used)
    if data is None:
        data = _parse_rows(p, header, used)
    n = len(data)
    if n < _MIN_ROWS:
        raise ValueError(f"{src}: {n} data rows; identification needs at least {_MIN_ROWS}")
    for c, (limit, unit) in LOG_RANGES.items():
        if c in col and col[c] in used:
            big = np.flatnonzero(np.abs(data[:, col[c]]) > limit)
            if big.size:
                raise ValueError(
                    f"{src}: row {int(big[0]) + 2}, column {c}: {data[big[0], col[c]]:.6g} is "
                    f"beyond {limit:g} {unit} in magnitude, the range of a log of vessel motion"
                )
    cols = lambda names: data[:, [col[c] for c in names]]  # noqa: E731
    return LogData(
        t=data[:, col["t"]],
        nu=cols(NU_COLUMNS),
        tau=cols(TAU_COLUMNS),
        eta=cols(ETA_COLUMNS) if eta_idx else None,
        nu_dot=cols(DOT_COLUMNS) if dot_idx else None,
        source=src,
    )


def _parse_fast(p: Path, ncols: int, used: list[int]) -> np.ndarray | None:
    """Every row at once (numpy's parser, from the file), or None when a rule is broken."""
    try:
        with warnings.catch_warnings():  # "input contained no data": the row count says so
            warnings.simplefilter("ignore", UserWarning)
            data = np.loadtxt(p, delimiter=",", skiprows=1, ndmin=2, quotechar='"',
                              dtype=float, encoding="utf-8-sig")  # fmt: skip
    except ValueError:  # also a UnicodeDecodeError
        return None
    if data.size == 0:
        return np.empty((0, ncols))
    if data.shape[1] != ncols or not np.all(np.isfinite(data[:, used])):
        return None
    if np.any(np.diff(data[:, used[0]]) <= 0):
        return None
    return data


def _parse_rows(p: Path, header: list[str], used: list[int]) -> np.ndarray:
    """Row by row, stopping at the first row or cell that breaks a rule (``ValueError``)."""
    src = str(p)
    try:
        with open(p, encoding="utf-8-sig", newline="") as fh:
            rows = list(csv.reader(fh))[1:]
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise ValueError(f"{src}: cannot read the log ({e.__class__.__name__}: {e})") from None
    data = np.empty((len(rows), len(header)))
    n = 0
    for k, row in enumerate(rows, start=2):
        if not any(cell.strip() for cell in row):
            continue  # blank line
        if len(row) != len(header):
            raise ValueError(f"{src}: row {k}: {len(row)} cells, the header has {len(header)}")
        for j in used:
            cell = row[j].strip()
            try:
                val = float(cell)
            except ValueError:
                raise ValueError(
                    f"{src}: row {k}, column {header[j]}: not a number ({cell!r})"
                ) from None
            if not math.isfinite(val):
                raise ValueError(
                    f"{src}: row {k}, column {header[j]}: must be finite (got {cell!r})"
                )
            data[n, j] = val
        if n > 0 and data[n, used[0]] <= data[n - 1, used[0]]:
            raise ValueError(
                f"{src}: row {k}, column t: time must increase (got {data[n, used[0]]!r} "
                f"after {data[n - 1, used[0]]!r})"
            )
        n += 1
    return data[:n]


def write_log(path: str | Path, log: LogData) -> None:
    """Write ``log`` as CSV (17 significant digits), atomically."""
    from rbk_sym.io.atomic import write_files_atomically

    names = ["t", *(ETA_COLUMNS if log.eta is not None else ()), *NU_COLUMNS, *TAU_COLUMNS]
    names += list(DOT_COLUMNS) if log.nu_dot is not None else []
    parts = [log.t[:, None]] + ([log.eta] if log.eta is not None else []) + [log.nu, log.tau]
    parts += [log.nu_dot] if log.nu_dot is not None else []
    table = np.hstack(parts)
    lines = [",".join(names)] + [",".join(f"{x:.17g}" for x in row) for row in table]
    p = Path(path)
    write_files_atomically(p.parent, {p.name: "\n".join(lines) + "\n"})
