"""A sailed manoeuvre's sea-trial figures (:mod:`rbk_sym.marine.manoeuvres`).

:func:`figures` reads what a sea-trial report gives off a sailed track (ITTC 7.5-04-02-01):

- zig-zag: the first and second overshoot angles (deg), the initial turning time (s, from
  the first rudder to the first switch) and the period (s, the first to the third switch);
- turning circle: advance and transfer (m, at 90 deg of turn, along and across the approach
  heading), the tactical diameter (the transfer at 180 deg), the steady turning diameter (from
  the yaw rate and speed over the last 20 % of the run) and the speed lost (steady over approach);
- spiral: the steady yaw rate (deg/s) at each rudder step; pull-out: the yaw rate before and
  after the rudder returns amidships; speed steps: the steady speed at each throttle.

Angles relative to their value when the manoeuvre starts; steady values are the means over
the last quarter of a hold.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from rbk_sym.marine.manoeuvres import SPEED_STEPS, SPIRAL, Manoeuvre, Sailed

__all__ = ["figures"]


def _col(s: Sailed, name: str) -> np.ndarray:
    return s.X[:, s.state_names.index(name)] if name in s.state_names else np.zeros(len(s.t))


def _steady(s: Sailed, v: np.ndarray, k: int, m: Manoeuvre) -> float:
    """The mean of ``v`` over the last quarter of hold ``k``."""
    a, b = m.approach + (k + 0.75) * m.hold, m.approach + (k + 1) * m.hold
    sel = (s.t >= a) & (s.t < b)
    return float(np.mean(v[sel])) if sel.any() else math.nan


def _zigzag(s: Sailed, m: Manoeuvre) -> dict[str, Any]:
    a = np.degrees(_col(s, "psi" if m.plane == "horizontal" else "theta"))
    i0 = int(np.searchsorted(s.t, s.start))
    a = a - a[i0]
    sw = [t for t, e in s.events if e == "switch"]
    out: dict[str, Any] = {"switches": len(sw)}
    if sw:
        out["initial_turning_time_s"] = sw[0] - s.start
    for n in (1, 2):  # the heading past +angle after the first switch, past -angle after the 2nd
        if len(sw) > n:
            seg = a[(s.t >= sw[n - 1]) & (s.t < sw[n])]
            out[f"overshoot_{n}_deg"] = float((seg.max() if n == 1 else -seg.min()) - m.angle)
    if len(sw) > 2:
        out["period_s"] = sw[2] - sw[0]
    return out


def _turning(s: Sailed, m: Manoeuvre) -> dict[str, Any]:
    i0 = int(np.searchsorted(s.t, s.start))
    x, y, psi = _col(s, "x"), _col(s, "y"), _col(s, "psi")
    c, sn = math.cos(psi[i0]), math.sin(psi[i0])
    along = c * (x - x[i0]) + sn * (y - y[i0])
    across = -sn * (x - x[i0]) + c * (y - y[i0])
    turn = np.degrees(np.abs(psi - psi[i0]))
    out: dict[str, Any] = {}
    for deg, keys in ((90, ("advance_m", "transfer_m")), (180, (None, "tactical_diameter_m"))):
        k = int(np.argmax(turn >= deg)) if np.any(turn >= deg) else None
        if k is not None:
            if keys[0]:
                out[keys[0]] = float(along[k])
            out[keys[1]] = float(abs(across[k]))
    U = np.hypot(_col(s, "u"), _col(s, "v"))
    r = _col(s, "r")
    tail = s.t >= s.t[-1] - 0.2 * (s.t[-1] - s.start)
    rs = float(np.mean(np.abs(r[tail])))
    if rs > 0:
        out["steady_turning_diameter_m"] = float(2 * np.mean(U[tail]) / rs)
    out["speed_loss"] = float(1 - np.mean(U[tail]) / U[max(i0 - 1, 0)]) if U[i0] > 0 else 0.0
    out["heading_change_deg"] = float(turn[-1])
    return out


def figures(s: Sailed, m: Manoeuvre) -> dict[str, Any]:
    """The manoeuvre's figures (see the module's docstring) by name, SI but angles in deg."""
    r = np.degrees(_col(s, "r"))
    U = np.hypot(_col(s, "u"), _col(s, "v"))
    i0 = max(int(np.searchsorted(s.t, s.start)) - 1, 0)
    out: dict[str, Any] = {"approach_speed_m_s": float(U[i0])}
    if s.start >= s.t[-1]:  # the run ended in the approach: no manoeuvre to read
        return out
    if m.kind == "zigzag":
        out.update(_zigzag(s, m))
    elif m.kind == "turning":
        out.update(_turning(s, m))
    elif m.kind == "spiral":
        out["steady_yaw_rate_deg_s"] = [
            [m.angle * a, _steady(s, r, k, m)] for k, a in enumerate(SPIRAL)
        ]
    elif m.kind == "pullout":
        out["yaw_rate_before_deg_s"] = _steady(s, r, 0, m)
        out["yaw_rate_after_deg_s"] = _steady(s, r, 1, m)
    elif m.kind == "speed_steps":
        out["steady_speed_m_s"] = [[th, _steady(s, U, k, m)] for k, th in enumerate(SPEED_STEPS)]
    # a step the run's length did not reach has no steady value: left out
    for key, v in list(out.items()):
        if isinstance(v, list):
            out[key] = [e for e in v if math.isfinite(e[1])]
        elif isinstance(v, float) and not math.isfinite(v):
            del out[key]
    return out
