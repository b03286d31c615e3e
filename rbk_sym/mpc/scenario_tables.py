"""A scenario's tables by name: weights, bounds and states by the model's names, the reference.

A value is a number (every entry) or a table by the model's state or input names; an angle or
an angular rate may be given in degrees as ``<name>_deg``. The reference is a setpoint, a
trajectory (values at times, interpolated) or waypoints (a path at a constant speed).
"""

from __future__ import annotations

import re
from typing import Any

import numpy as np

__all__ = ["by_name", "named", "reference_rows"]


def by_name(v: Any, names: tuple[str, ...], where: str, default: float) -> np.ndarray:
    """A vector over ``names`` from a number (every entry) or a table by name (``_deg``: deg)."""
    if isinstance(v, int | float) and not isinstance(v, bool):
        if np.isnan(v):
            raise ValueError(f"{where}: must be a number (got nan)")
        return np.full(len(names), float(v))
    if not isinstance(v, dict):
        raise ValueError(f"{where}: must be a number or a table by name ({', '.join(names)})")
    out = np.full(len(names), default)
    for k, val in v.items():
        j, deg = named(k, names, where, v)
        if isinstance(val, bool) or not isinstance(val, int | float) or np.isnan(val):
            raise ValueError(f"{where}.{k}: must be a number (got {val!r})")
        out[j] = np.radians(val) if deg else float(val)
    return out


#: The names that are angles or angular rates, which ``<name>_deg`` may give in degrees.
_ANGULAR = re.compile(r"(?:^|\.)(?:phi|theta|psi|p|q|r|delta|alpha)$")


def named(k: str, names: tuple[str, ...], where: str, table: dict[str, Any]) -> tuple[int, bool]:
    """The index of key ``k`` of a table by name, and whether it is in degrees (``_deg``)."""
    deg = k.endswith("_deg")
    name = k[:-4] if deg else k
    if name not in names:
        raise ValueError(f"{where}.{k}: unknown name (the model has {', '.join(names)})")
    if deg and not _ANGULAR.search(name):
        raise ValueError(f"{where}.{k}: {name} is not an angle; give it as {name} (no _deg)")
    if deg and name in table:
        raise ValueError(f"{where}.{k}: {name} is given too; give one of {name}, {k}")
    return names.index(name), deg


def reference_rows(ref: dict[str, Any], names: tuple[str, ...], t: np.ndarray) -> np.ndarray:
    """The reference over ``names`` at the times ``t`` (rows), from a checked ``[reference]``."""
    kind = ref["kind"]
    body = {k: v for k, v in ref.items() if k not in ("kind", "t", "points", "speed")}
    if kind == "setpoint":
        return np.tile(by_name(body, names, "reference", 0.0), (t.size, 1))
    if kind == "trajectory":
        ts = np.asarray(ref["t"], dtype=float)
        cols = np.zeros((ts.size, len(names)))
        for k, vals in body.items():
            j, deg = named(k, names, "reference", body)
            arr = np.asarray(vals, dtype=float)  # numbers: checked by _check_reference
            if arr.shape != ts.shape:
                raise ValueError(f"reference.{k}: must have one value per time in reference.t")
            cols[:, j] = np.radians(arr) if deg else arr
        return np.array([np.interp(t, ts, cols[:, j]) for j in range(len(names))]).T
    # waypoints: the path at a constant speed, heading along each leg
    pts = np.asarray(ref["points"], dtype=float)
    U = float(ref["speed"])
    legs = np.diff(pts, axis=0)
    dist = np.linalg.norm(legs, axis=1)
    tk = np.r_[0.0, np.cumsum(dist / U)]
    psi = np.unwrap(np.arctan2(legs[:, 1], legs[:, 0]))
    out = np.zeros((t.size, len(names)))
    out[:, names.index("x")] = np.interp(t, tk, pts[:, 0])
    out[:, names.index("y")] = np.interp(t, tk, pts[:, 1])
    leg = np.clip(np.searchsorted(tk, t, side="right") - 1, 0, len(dist) - 1)
    out[:, names.index("psi")] = psi[leg]
    out[:, names.index("u")] = np.where(t < tk[-1], U, 0.0)
    return out
