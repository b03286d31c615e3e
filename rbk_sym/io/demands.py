"""Demanded forces for ``rbk-sym allocate --tau-file``: a CSV, one demand a row.

The header names the allocation's DOFs: ``X,Y,N`` (3 DOF) or ``X,Y,Z,K,M,N`` (6 DOF), in
N and N m in {b}. Every entry is a finite number within the contract's bounds
(:data:`rbk_sym.names.TAU_BOUNDS`). Lines are numbered as in the file (the header is 1).
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from rbk_sym.io.paths import check_input_file
from rbk_sym.marine.allocation_layout import DOF_INDEX, AllocationDofs
from rbk_sym.names import TAU_BOUNDS, TAU_NAMES

__all__ = ["read_demands"]


def read_demands(path: str | Path, dofs: AllocationDofs, what: str = "--tau-file") -> np.ndarray:
    """The demands (rows, in ``dofs``' order); ``ValueError`` naming ``what``, line and rule."""
    p = check_input_file(path, what.lstrip("-").replace("-", "_"))
    try:
        with open(p, newline="", encoding="utf-8") as fh:
            rows = [r for r in csv.reader(fh) if r and any(c.strip() for c in r)]
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise ValueError(f"{what}: cannot read {path}: {e.__class__.__name__}") from None
    idx = DOF_INDEX[dofs]
    names = tuple(TAU_NAMES[k] for k in idx)
    if not rows or tuple(c.strip() for c in rows[0]) != names:
        got = ",".join(c.strip() for c in rows[0]) if rows else "an empty file"
        raise ValueError(f"{what}: the header must be {','.join(names)} ({dofs}; got {got})")
    out = []
    for line, r in enumerate(rows[1:], start=2):
        if len(r) != len(names):
            raise ValueError(f"{what}: line {line}: {len(r)} columns, the header has {len(names)}")
        try:
            nums = [float(c) for c in r]
        except ValueError:
            raise ValueError(f"{what}: line {line}: every entry must be a number") from None
        for name, k, v in zip(names, idx, nums, strict=True):
            if not math.isfinite(v) or abs(v) > TAU_BOUNDS[k]:
                raise ValueError(f"{what}: line {line}: {name} must be finite and at most "
                                 f"{TAU_BOUNDS[k]:g} in size (got {v!r})")  # fmt: skip
        out.append(nums)
    if not out:
        raise ValueError(f"{what}: {path} has a header and no rows")
    return np.array(out)
