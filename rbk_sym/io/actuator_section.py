"""The ``[[actuators]]`` section of a vessel file (:mod:`rbk_sym.marine.actuators`).

One table per thruster::

    [[actuators]]
    name = "port"                  # unique, letters, digits and _
    kind = "propeller"             # propeller | tunnel | azimuth
    position = [-1.0, -0.395, 0.0] # m, in {b} from the CO
    angle_deg = 0.0                # thrust direction from x towards y (default 0, tunnel 90;
                                   # not for an azimuth)
    # the thrust limits, either directly (N) ...
    thrust_min = -66.7
    thrust_max = 119.7
    # ... or from the shaft speed: thrust = k n|n| (k_pos forward, k_neg astern, default k_pos)
    k_pos = 0.01108
    k_neg = 0.006445
    n_max = 103.9                  # shaft speed, in the unit k is given for
    n_min = -101.7                 # default -n_max
    thrust_rate = 50.0             # N/s, optional
    # azimuth only: angle limits and rate
    alpha_min_deg = -180.0
    alpha_max_deg = 180.0
    alpha_rate_deg = 10.0          # deg/s, optional

A control surface (:class:`~rbk_sym.marine.control_surfaces.Fin`; its input is the angle, rad)::

    [[actuators]]
    name = "rudder"
    kind = "fin"
    position = [-0.81, 0.0, 0.0]   # m
    plane = "vertical"             # vertical (a rudder, lift along y) | horizontal (lift along z)
    area = 0.0133                  # m^2
    cl_delta = 0.5                 # lift coefficient per rad
    delta_max_deg = 20.0
    delta_rate_deg = 30.0          # deg/s, optional
    rho = 1026.0                   # optional, kg/m^3

A screw propeller along x (:class:`~rbk_sym.marine.control_surfaces.Screw`; its input is the
shaft speed, rev/s)::

    [[actuators]]
    name = "propeller"
    kind = "screw"
    position = [-0.81, 0.0, 0.0]
    diameter = 0.14                # m
    kt = [0.4566, 0.1798]          # K_T at J_a = 0 and at j_max
    kq = [0.0700, 0.0312]          # K_Q the same way
    j_max = 0.6632
    wake_fraction = 0.056          # optional (0): V_a = (1 - w) U
    thrust_deduction = 0.1         # optional (0)
    torque_scale = 1.0             # optional (1): the roll moment is torque_scale Q
    n_max = 25.4                   # rev/s; n_min default -n_max; n_rate (rev/s^2) optional
    rho = 1026.0                   # optional, kg/m^3
"""

from __future__ import annotations

from typing import Any

import numpy as np

from rbk_sym.io.schema import SCHEMA
from rbk_sym.marine.actuators import KINDS, Actuator, Actuators
from rbk_sym.marine.control_surfaces import Fin, Screw
from rbk_sym.validation import check_table, check_unique_name, check_vector

__all__ = ["parse_actuators"]

_SCHEMA = SCHEMA["actuators"]


def _number(t: dict[str, Any], key: str, where: str, default: float | None = None) -> float:
    if key not in t:
        if default is None:
            raise ValueError(f"{where}.{key}: missing required key")
        return default
    v = t[key]
    if isinstance(v, bool) or not isinstance(v, int | float) or not np.isfinite(v):
        raise ValueError(f"{where}.{key}: must be a finite number (got {v!r})")
    return float(v)


def _positive(t: dict[str, Any], key: str, where: str, default: float | None = None) -> float:
    v = _number(t, key, where, default)
    if not v > 0:
        raise ValueError(f"{where}.{key}: must be > 0 (got {v!r})")
    return v


def _thrust_limits(t: dict[str, Any], where: str) -> tuple[float, float, float, float]:
    """``(thrust_min, thrust_max, k_pos, k_neg)`` from thrusts or from shaft speeds."""
    direct, shaft = "thrust_max" in t or "thrust_min" in t, "k_pos" in t or "n_max" in t
    if direct == shaft:
        raise ValueError(
            f"{where}: give thrust_min and thrust_max, or k_pos and n_max (got "
            f"{'both' if direct else 'neither'})"
        )
    if direct:
        for k in ("k_neg", "n_min"):
            if k in t:
                raise ValueError(f"{where}.{k}: only with k_pos and n_max")
        lo, hi = _number(t, "thrust_min", where), _number(t, "thrust_max", where)
        k_pos = k_neg = 0.0
    else:
        k_pos = _positive(t, "k_pos", where)
        k_neg = _positive(t, "k_neg", where, k_pos)
        n_max = _number(t, "n_max", where)
        n_min = _number(t, "n_min", where, -n_max)
        if n_min >= n_max:
            raise ValueError(f"{where}.n_min: must be below n_max (got {n_min} >= {n_max})")
        f = [(k_pos if n >= 0 else k_neg) * n * abs(n) for n in (n_min, n_max)]
        lo, hi = f
    if lo >= hi:
        raise ValueError(f"{where}.thrust_min: must be below thrust_max (got {lo} >= {hi})")
    return lo, hi, k_pos, k_neg


def _forbidden(t: dict[str, Any], where: str) -> tuple[tuple[float, float], ...]:
    """``forbidden_deg``: sectors ``[a, b]`` (deg, ``a < b``, less than a turn) in rad."""
    raw = t.get("forbidden_deg", [])
    if not isinstance(raw, list):
        raise ValueError(f"{where}.forbidden_deg: must be an array of [from, to] pairs (deg)")
    out = []
    for k, pair in enumerate(raw):
        a, b = check_vector(pair, 2, f"{where}.forbidden_deg[{k}]")
        if not (-360.0 <= a < b <= 360.0 and b - a < 360.0):
            raise ValueError(f"{where}.forbidden_deg[{k}]: must be [from, to], from < to, within "
                             f"[-360, 360] and less than a turn apart (got {[a, b]})")  # fmt: skip
        out.append((float(np.radians(a)), float(np.radians(b))))
    return tuple(out)


def _actuator(t: Any, i: int, seen: set[str]) -> Actuator:
    where = f"actuators[{i}]"
    t = check_table(t, where, header="[[actuators]]")
    kind = t.get("kind")
    check_table(t, where, _SCHEMA.allowed(kind if kind in ("fin", "screw") else "propeller"))
    name = check_unique_name(t.get("name"), f"{where}.name", seen,
                             "becomes C, FMI and MATLAB identifiers")  # fmt: skip
    where = f"actuators.{name}"
    kind = t.get("kind")
    if kind not in KINDS:
        raise ValueError(f"{where}.kind: must be one of {', '.join(KINDS)} (got {kind!r})")
    if "position" not in t:
        raise ValueError(f"{where}.position: missing required key")
    pos = check_vector(t["position"], 3, f"{where}.position")
    if kind in ("fin", "screw"):
        return _flow_actuator(t, name, kind, pos, where)
    lo, hi, k_pos, k_neg = _thrust_limits(t, where)
    rate = _positive(t, "thrust_rate", where, np.inf) if "thrust_rate" in t else np.inf
    thruster = dict(name=name, kind=kind, position=pos, thrust_min=lo, thrust_max=hi, k_pos=k_pos,
                    k_neg=k_neg, thrust_rate=rate, group=_group(t, where))  # fmt: skip
    if kind == "azimuth":
        if "angle_deg" in t:
            raise ValueError(f"{where}.angle_deg: an azimuth's angle is an input (give alpha_*)")
        a_lo = np.radians(_number(t, "alpha_min_deg", where, -180.0))
        a_hi = np.radians(_number(t, "alpha_max_deg", where, 180.0))
        if a_lo >= a_hi:
            raise ValueError(f"{where}.alpha_min_deg: must be below alpha_max_deg")
        a_rate = (
            np.radians(_positive(t, "alpha_rate_deg", where)) if "alpha_rate_deg" in t else np.inf
        )
        return Actuator(**thruster, angle=0.0, alpha_min=a_lo, alpha_max=a_hi, alpha_rate=a_rate,
                        forbidden=_forbidden(t, where))  # fmt: skip
    for k in ("alpha_min_deg", "alpha_max_deg", "alpha_rate_deg", "forbidden_deg"):
        if k in t:
            raise ValueError(f"{where}.{k}: only for an azimuth thruster")
    angle = np.radians(_number(t, "angle_deg", where, 90.0 if kind == "tunnel" else 0.0))
    return Actuator(**thruster, angle=float(angle))


def _group(t: dict[str, Any], where: str) -> str:
    """``group``: a redundancy group's name ("" when not given: the thruster's own)."""
    g = t.get("group", "")
    if not isinstance(g, str) or (g and not g.replace("_", "a").isalnum()) or not g.isascii():
        raise ValueError(
            f"{where}.group: must be a name of ASCII letters, digits and _ (got {g!r})"
        )
    return g


def _flow_actuator(
    t: dict[str, Any], name: str, kind: Any, pos: np.ndarray, where: str
) -> Actuator:
    """A fin or a screw: the force law and the bounds of its input."""
    rho = _positive(t, "rho", where, 1026.0)
    if kind == "fin":
        plane = t.get("plane")
        if plane not in ("vertical", "horizontal"):
            raise ValueError(f'{where}.plane: must be "vertical" or "horizontal" (got {plane!r})')
        law: Fin | Screw = Fin(
            _positive(t, "area", where), _number(t, "cl_delta", where), plane, rho
        )
        hi = float(np.radians(_positive(t, "delta_max_deg", where)))
        lo = -hi
        rate = (
            float(np.radians(_positive(t, "delta_rate_deg", where)))
            if "delta_rate_deg" in t
            else np.inf
        )
    else:
        for k in ("kt", "kq"):
            if k not in t:
                raise ValueError(f"{where}.{k}: missing required key")
        kt, kq = (check_vector(t[k], 2, f"{where}.{k}") for k in ("kt", "kq"))
        frac = {k: _number(t, k, where, 0.0) for k in ("wake_fraction", "thrust_deduction")}
        for k, f in frac.items():
            if not 0 <= f < 1:
                raise ValueError(f"{where}.{k}: must be in [0, 1) (got {f!r})")
        law = Screw(
            diameter=_positive(t, "diameter", where),
            kt=(float(kt[0]), float(kt[1])),
            kq=(float(kq[0]), float(kq[1])),
            j_max=_positive(t, "j_max", where),
            wake_fraction=frac["wake_fraction"],
            thrust_deduction=frac["thrust_deduction"],
            torque_scale=_number(t, "torque_scale", where, 1.0),
            rho=rho,
        )
        hi = _positive(t, "n_max", where)
        lo = _number(t, "n_min", where, -hi)
        if lo >= hi:
            raise ValueError(f"{where}.n_min: must be below n_max (got {lo} >= {hi})")
        rate = _positive(t, "n_rate", where) if "n_rate" in t else np.inf
    return Actuator(
        name=name,
        kind=kind,
        position=pos,
        angle=0.0,
        thrust_min=lo,
        thrust_max=hi,
        thrust_rate=rate,
        law=law,
    )


def parse_actuators(section: Any) -> Actuators:
    """The ``[[actuators]]`` array of tables, validated (``ValueError`` naming the field)."""
    if not isinstance(section, list) or not section:
        raise ValueError("actuators: must be a non-empty array of tables ([[actuators]])")
    seen: set[str] = set()
    return Actuators(tuple(_actuator(t, i, seen) for i, t in enumerate(section)))
