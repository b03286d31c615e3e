"""MSS's line-of-sight guidance laws under MSS's names (Fossen 2021, Ch. 12; MSS ``GNC/``).

Each takes MSS's arguments in MSS's order and returns MSS's outputs in MSS's order, then the
``state`` MSS keeps in persistent variables; ``state=None`` is MSS's ``clear <name>``.
``wpt`` is MSS's structure as a mapping, ``{"pos": {"x": [...], "y": [...]}}`` (and ``"z"``
for 3-D), positions in {n} (m); angles in rad; indices 1-based, as MSS returns them. The
arithmetic follows MSS line by line (the waypoint switched after the output's cross-track
error is computed, the last leg continued 1e10 m along its bearing), so the outputs equal
MSS's to rounding.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from rbk_sym.marine.kinematics import ssa

__all__ = [
    "ALOS3D",
    "ALOS3DState",
    "ALOSpsi",
    "ALOSpsiState",
    "ILOSpsi",
    "ILOSpsiState",
    "LOSchi",
    "LOSchiState",
    "LOSobserver",
    "addIntermediateWaypoints",
]

#: How far MSS continues the last leg along its bearing (m)
_FAR = 1e10


@dataclass(frozen=True)
class LOSchiState:
    """``LOSchi``'s persistent variables: the active waypoint ``k`` (1-based) at ``(xk, yk)``."""

    k: int
    xk: float
    yk: float


@dataclass(frozen=True)
class ILOSpsiState(LOSchiState):
    """``ILOSpsi``'s: the active waypoint and the integral state ``y_int`` (m)."""

    y_int: float = 0.0


@dataclass(frozen=True)
class ALOSpsiState(LOSchiState):
    """``ALOSpsi``'s: the active waypoint and the crab-angle estimate ``beta_hat`` (rad)."""

    beta_hat: float = 0.0


@dataclass(frozen=True)
class ALOS3DState(LOSchiState):
    """``ALOS3D``'s: the active waypoint ``(xk, yk, zk)`` and the estimates (rad)."""

    zk: float = 0.0
    alpha_hat: float = 0.0
    beta_hat: float = 0.0


def _waypoints(wpt: Mapping[str, Any], axes: str) -> tuple[np.ndarray, ...]:
    """MSS's ``wpt.pos.x`` (and ``y``, ``z``) as arrays of one length, at least 2, finite."""
    try:
        pos = wpt["pos"]
        cols = tuple(np.asarray(pos[a], dtype=float).ravel() for a in axes)
    except (KeyError, TypeError, ValueError):
        names = ", ".join(f'"{a}"' for a in axes)
        raise ValueError(f'wpt: must be {{"pos": {{{names}: [numbers]}}}} (MSS\'s wpt)') from None
    n = cols[0].size
    if n < 2 or any(c.size != n for c in cols):
        raise ValueError(f"wpt.pos: {', '.join(axes)} need the same number of waypoints, >= 2")
    if not all(np.all(np.isfinite(c)) for c in cols):
        raise ValueError("wpt.pos: the waypoints must be finite")
    return cols


def _first(R_switch: float, Delta: Sequence[float], legs: np.ndarray) -> None:
    """MSS's checks when its persistent variables are empty (the same messages)."""
    if R_switch > float(np.min(legs)):
        raise ValueError("The distances between the waypoints must be larger than R_switch")
    if R_switch < 0:
        raise ValueError("R_switch must be larger than zero")
    if any(d < 0 for d in Delta):
        raise ValueError(
            "Delta_h and Delta_v must be larger than zero"
            if len(Delta) == 2
            else "Delta must be larger than zero"
        )


def _leg(k: int, xk: float, yk: float, X: np.ndarray, Y: np.ndarray) -> tuple[float, float]:
    """The next waypoint of the active one ``k`` (1-based), or the last leg continued."""
    n = X.size
    if k < n:
        return float(X[k]), float(Y[k])
    bearing = math.atan2(Y[n - 1] - Y[n - 2], X[n - 1] - X[n - 2])
    return float(X[n - 1] + _FAR * math.cos(bearing)), float(Y[n - 1] + _FAR * math.sin(bearing))


def _horizontal(
    x: float, y: float, R_switch: float, X: np.ndarray, Y: np.ndarray, s: LOSchiState
) -> tuple[float, float, LOSchiState]:
    """``(pi_h, y_e, state)``: the leg's angle, the cross-track error, the waypoint switched."""
    xn, yn = _leg(s.k, s.xk, s.yk, X, Y)
    pi_h = math.atan2(yn - s.yk, xn - s.xk)
    x_e = (x - s.xk) * math.cos(pi_h) + (y - s.yk) * math.sin(pi_h)
    y_e = -(x - s.xk) * math.sin(pi_h) + (y - s.yk) * math.cos(pi_h)
    d = math.sqrt((xn - s.xk) ** 2 + (yn - s.yk) ** 2)
    if d - x_e < R_switch and s.k < X.size:
        s = replace(s, k=s.k + 1, xk=xn, yk=yn)
    return pi_h, y_e, s


def _start(
    R_switch: float, Delta: Sequence[float], X: np.ndarray, Y: np.ndarray,
    Z: np.ndarray | None = None,
) -> tuple[int, float, float]:  # fmt: skip
    legs = np.diff(X) ** 2 + np.diff(Y) ** 2 + (0.0 if Z is None else np.diff(Z) ** 2)
    _first(R_switch, Delta, np.sqrt(legs))
    return 1, float(X[0]), float(Y[0])


def LOSchi(
    x: float, y: float, Delta_h: float, R_switch: float, wpt: Mapping[str, Any],
    state: LOSchiState | None = None,
) -> tuple[float, float, LOSchiState]:  # fmt: skip
    """``[chi_ref, y_e] = LOSchi(x, y, Delta_h, R_switch, wpt)``: LOS course guidance.

    ``chi_ref = pi_h - atan(y_e / Delta_h)`` (rad) for straight legs between waypoints,
    switching when the along-track distance left is under ``R_switch`` (m); ``Delta_h`` the
    look-ahead distance (m). Fossen (2021), Eq. (12.55).
    """
    X, Y = _waypoints(wpt, "xy")
    s = state or LOSchiState(*_start(R_switch, (Delta_h,), X, Y))
    pi_h, y_e, s = _horizontal(x, y, R_switch, X, Y, s)
    return pi_h - math.atan(y_e / Delta_h), y_e, s


def ILOSpsi(
    x: float, y: float, Delta_h: float, kappa: float, h: float, R_switch: float,
    wpt: Mapping[str, Any], state: ILOSpsiState | None = None,
) -> tuple[float, float, ILOSpsiState]:  # fmt: skip
    """``[psi_ref, y_e] = ILOSpsi(x, y, Delta_h, kappa, h, R_switch, wpt)``: integral LOS.

    ``psi_ref = pi_h - atan(Kp (y_e + kappa y_int))``, ``Kp = 1 / Delta_h``; the integral
    ``y_int`` by Euler with step ``h`` (s), Fossen (2021), Eqs. (12.108)-(12.109).
    """
    X, Y = _waypoints(wpt, "xy")
    s0 = state or ILOSpsiState(*_start(R_switch, (Delta_h,), X, Y), y_int=0.0)
    pi_h, y_e, s = _horizontal(x, y, R_switch, X, Y, s0)
    assert isinstance(s, ILOSpsiState)
    Kp, y_int = 1.0 / Delta_h, s.y_int
    psi_ref = pi_h - math.atan(Kp * (y_e + kappa * y_int))
    y_int = y_int + h * Delta_h * y_e / (Delta_h**2 + (y_e + kappa * y_int) ** 2)
    return psi_ref, y_e, replace(s, y_int=y_int)


def ALOSpsi(
    x: float, y: float, Delta_h: float, gamma_h: float, h: float, R_switch: float,
    wpt: Mapping[str, Any], state: ALOSpsiState | None = None,
) -> tuple[float, float, float, int, ALOSpsiState]:  # fmt: skip
    """Adaptive LOS heading guidance, the crab angle estimated (MSS ``ALOSpsi``).

    ``[psi_ref, y_e, beta_c_hat, k_active] = ALOSpsi(x, y, Delta_h, gamma_h, h, R_switch,
    wpt)``: ``psi_ref = pi_h - beta_hat - atan(y_e / Delta_h)``; ``beta_hat`` by Euler with gain
    ``gamma_h``, Fossen (2021), Eqs. (12.112)-(12.113); ``k_active`` 1-based.
    """
    X, Y = _waypoints(wpt, "xy")
    s0 = state or ALOSpsiState(*_start(R_switch, (Delta_h,), X, Y), beta_hat=0.0)
    pi_h, y_e, s = _horizontal(x, y, R_switch, X, Y, s0)
    assert isinstance(s, ALOSpsiState)
    b = s.beta_hat
    psi_ref = pi_h - b - math.atan(y_e / Delta_h)
    b_next = b + h * gamma_h * Delta_h * y_e / math.sqrt(Delta_h**2 + y_e**2)
    return psi_ref, y_e, b, s.k, replace(s, beta_hat=b_next)


def _proj(theta_hat: float, tau: float, M_theta: float) -> float:
    """MSS ALOS3D's parameter projection (its ``c`` is 1 as written: the update stops)."""
    M_hat = M_theta + 0.001
    if abs(theta_hat) > M_theta and theta_hat * tau > 0:
        c = min(1.0, (M_hat**2 - M_theta**2) / (M_hat**2 - M_theta**2))
        return (1 - c) * tau
    return tau


def ALOS3D(
    x: float, y: float, z: float, Delta_h: float, Delta_v: float, gamma_h: float,
    gamma_v: float, M_theta: float, h: float, R_switch: float, wpt: Mapping[str, Any],
    state: ALOS3DState | None = None,
) -> tuple[float, float, float, float, float, float, ALOS3DState]:  # fmt: skip
    """3-D adaptive LOS guidance of heading and pitch (MSS ``ALOS3D``).

    ``[psi_ref, theta_ref, y_e, z_e, alpha_c_hat, beta_c_hat] = ALOS3D(x, y, z, Delta_h, Delta_v,
    gamma_h, gamma_v, M_theta, h, R_switch, wpt)``. The cross-track errors ``y_e``, ``z_e`` (m) in
    the leg's frame ``Ry(pi_v)' Rz(pi_h)'``; the switch when the next waypoint is within
    ``R_switch`` (a sphere); the estimates ``alpha_hat``, ``beta_hat`` projected to ``|.| <=
    M_theta``. Fossen (2021), Ch. 12.5.
    """
    X, Y, Z = _waypoints(wpt, "xyz")
    if state is None:
        k, xk, yk = _start(R_switch, (Delta_h, Delta_v), X, Y, Z)
        state = ALOS3DState(k, xk, yk, zk=float(Z[0]))
    s, n = state, X.size
    xn, yn = _leg(s.k, s.xk, s.yk, X, Y)
    zn = float(Z[s.k]) if s.k < n else float(Z[n - 1])
    pi_h = math.atan2(yn - s.yk, xn - s.xk)
    pi_v = math.atan2(-(zn - s.zk), math.sqrt((xn - s.xk) ** 2 + (yn - s.yk) ** 2))
    ch, sh, cv, sv = math.cos(pi_h), math.sin(pi_h), math.cos(pi_v), math.sin(pi_v)
    Rz = np.array([[ch, -sh, 0.0], [sh, ch, 0.0], [0.0, 0.0, 1.0]])
    Ry = np.array([[cv, 0.0, sv], [0.0, 1.0, 0.0], [-sv, 0.0, cv]])
    e = Ry.T @ Rz.T @ np.array([x - s.xk, y - s.yk, z - s.zk])
    y_e, z_e = float(e[1]), float(e[2])
    d = math.sqrt((xn - x) ** 2 + (yn - y) ** 2 + (zn - z) ** 2)
    if d < R_switch and s.k < n:
        s = replace(s, k=s.k + 1, xk=xn, yk=yn, zk=zn)
    a, b = s.alpha_hat, s.beta_hat
    psi_ref = pi_h - b - math.atan(y_e / Delta_h)
    theta_ref = pi_v + a + math.atan(z_e / Delta_v)
    a_next = a + h * gamma_v * Delta_v / math.sqrt(Delta_v**2 + z_e**2) * _proj(a, z_e, M_theta)
    b_next = b + h * gamma_h * Delta_h / math.sqrt(Delta_h**2 + y_e**2) * _proj(b, y_e, M_theta)
    return psi_ref, theta_ref, y_e, z_e, a, b, replace(s, alpha_hat=a_next, beta_hat=b_next)


def LOSobserver(
    LOSangle: float, LOSrate: float, LOScommand: float, h: float, K_f: float
) -> tuple[float, float]:
    """``[LOSangle, LOSrate] = LOSobserver(LOSangle, LOSrate, LOScommand, h, K_f)``.

    The LOS angle filtered toward the command (the error wrapped) and its rate by a
    first-order filter of time constant ``1 / (K_f + 2 sqrt(K_f) + 1)`` (MSS; no state).
    """
    T_f = 1.0 / (K_f + 2.0 * math.sqrt(K_f) + 1.0)
    angle_k = LOSangle
    xi = angle_k - LOSrate
    LOSangle = angle_k + h * (LOSrate + K_f * float(ssa(LOScommand - angle_k)))
    PHI = math.exp(-h / T_f)
    xi = PHI * xi + (1.0 - PHI) * angle_k
    return LOSangle, LOSangle - xi


def addIntermediateWaypoints(wpt: Mapping[str, Any], multiplier: int) -> dict[str, Any]:
    """MSS's ``dense_wpt = addIntermediateWaypoints(wpt, multiplier)``.

    ``multiplier - 1`` points evenly on each leg (2-D).
    """
    X, Y = _waypoints(wpt, "xy")
    xs, ys = [], []
    for i in range(X.size - 1):
        xs.append(float(X[i]))
        ys.append(float(Y[i]))
        for j in range(1, multiplier):
            t = j / multiplier
            xs.append(float(X[i] * (1 - t) + X[i + 1] * t))
            ys.append(float(Y[i] * (1 - t) + Y[i + 1] * t))
    xs.append(float(X[-1]))
    ys.append(float(Y[-1]))
    return {"pos": {"x": xs, "y": ys}}
