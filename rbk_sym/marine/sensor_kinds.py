"""The kinds of sensor, each a class: its ``h(x)``, unit, ranges, limits and how it is judged.

Nothing outside this module branches on a kind's name: the estimators, the fits, the plots
and the emitted C read a kind's attributes (``biased``, ``angular``, ``held_out``, ...).

Frames and units: the state by name (:mod:`rbk_sym.names`), a sensor's lever arm ``r`` (m in
{b}); positions m in {n}, angles rad, velocities m/s and rad/s in {b}, specific force m/s^2.
"""

from __future__ import annotations

import math
from typing import Any, ClassVar, Literal

import casadi as ca
import numpy as np

__all__ = ["KINDS", "Kind", "Measured", "SensorKind", "guess_states"]

#: The kinds of sensor
SensorKind = Literal["gnss", "compass", "gyro", "accelerometer", "dvl", "depth"]


class Kind:
    """A kind of sensor (the class itself is the kind: its attributes are class attributes)."""

    name: ClassVar[SensorKind]
    #: what a sample holds, in order (a log's columns are ``<sensor name>_<component>``)
    components: ClassVar[tuple[str, ...]]
    unit: ClassVar[str]
    #: the largest size of a sample's entry a real sensor gives (its unit): a sample beyond it
    #: is a fault (a garbled message, a 1e308), rejected and counted by every estimator
    range: ClassVar[float]
    #: the largest ``noise_std``, ``bias_std`` and ``bias_walk`` (its unit; unit / sqrt(s)) and
    #: lever arm (m) a sensor of a vessel has; a key it lacks it does not take
    limits: ClassVar[dict[str, float]]
    #: a bias that starts N(0, bias_std^2) and walks (a gyro's, an accelerometer's)
    biased: ClassVar[bool] = False
    #: reads the state's derivative (an accelerometer)
    needs_xdot: ClassVar[bool] = False
    #: a heading: its samples and residuals wrap to [-pi, pi)
    angular: ClassVar[bool] = False
    #: the figure of a held-out validation it gives (``identify --log``), or none
    held_out: ClassVar[str | None] = None
    #: the component a validation plot draws over time (None: the track in the plane)
    plotted: ClassVar[int | None] = 0
    #: the position or angle states its components are, lever arm aside (a first estimate
    #: of them, and the wave motion a wave filter sees in them)
    positions: ClassVar[tuple[str, ...]] = ()

    @staticmethod
    def h(m: Measured) -> Any:
        """The sample without bias or noise at the state ``m`` describes (CasADi)."""
        raise NotImplementedError


class Measured:
    """What every ``h`` reads of a state: its entries by name, attitude, lever arm, rates."""

    def __init__(self, at: dict[str, Any], R: Any, psi: Any, r: Any, d: dict[str, Any] | None,
                 g: float) -> None:  # fmt: skip
        self.at, self.R, self.psi, self.r, self.d, self.g = at, R, psi, r, d, g
        self.v = ca.vertcat(*(at.get(n, 0) for n in ("u", "v", "w")))
        self.w = ca.vertcat(*(at.get(n, 0) for n in ("p", "q", "r")))


class Gnss(Kind):
    """A GNSS antenna: its north and east position in {n}, ``p + R r``."""

    name, components, unit, range = "gnss", ("x", "y"), "m", 1e7
    limits: ClassVar[dict[str, float]] = {"noise_std": 100.0, "lever_arm": 300.0}
    held_out, plotted, positions = "position_rms_m", None, ("x", "y")

    @staticmethod
    def h(m: Measured) -> Any:
        """The antenna's position: ``p + R(Theta) r``, its north and east."""
        p = ca.vertcat(m.at["x"], m.at["y"], m.at.get("z", 0))
        return (p + m.R @ m.r)[:2]


class Compass(Kind):
    """A compass: the heading, the zyx yaw of the attitude (no lever arm)."""

    name, components, unit, range = "compass", ("psi",), "rad", 2 * math.pi
    limits: ClassVar[dict[str, float]] = {"noise_std": 1.0}
    angular, held_out, positions = True, "heading_rms_deg", ("psi",)

    @staticmethod
    def h(m: Measured) -> Any:
        """The heading ``psi`` (rad)."""
        return m.psi


class Gyro(Kind):
    """A rate gyro: the angular velocity in {b} (35 rad/s: a MEMS gyro's 2000 deg/s)."""

    name, components, unit, range = "gyro", ("p", "q", "r"), "rad/s", 35.0
    limits: ClassVar[dict[str, float]] = {"noise_std": 1.0, "bias_std": 0.5, "bias_walk": 0.1}
    biased = True

    @staticmethod
    def h(m: Measured) -> Any:
        """``[p, q, r]``."""
        return m.w


class Accelerometer(Kind):
    """An accelerometer: the specific force at its lever arm in {b} (160 m/s^2: 16 g)."""

    name, components, unit, range = "accelerometer", ("fx", "fy", "fz"), "m/s^2", 160.0
    limits: ClassVar[dict[str, float]] = {"noise_std": 10.0, "bias_std": 2.0, "bias_walk": 0.5,
                                          "lever_arm": 300.0}  # fmt: skip
    biased, needs_xdot = True, True

    @staticmethod
    def h(m: Measured) -> Any:
        """``v_dot + w x v + w_dot x r + w x (w x r) - R^T [0, 0, g]``."""
        if m.d is None:
            raise ValueError("an accelerometer needs x_dot")
        v_dot = ca.vertcat(*(m.d.get(n, 0) for n in ("u", "v", "w")))
        w_dot = ca.vertcat(*(m.d.get(n, 0) for n in ("p", "q", "r")))
        gravity = m.R.T @ ca.DM([0.0, 0.0, m.g])
        w, r = m.w, m.r
        return v_dot + ca.cross(w, m.v) + ca.cross(w_dot, r) + ca.cross(w, ca.cross(w, r)) - gravity


class Dvl(Kind):
    """A Doppler velocity log: the velocity at its lever arm in {b}, ``v + w x r`` (20 m/s)."""

    name, components, unit, range = "dvl", ("u", "v", "w"), "m/s", 20.0
    limits: ClassVar[dict[str, float]] = {"noise_std": 1.0, "lever_arm": 300.0}
    held_out, plotted = "velocity_rms_m_s", -1

    @staticmethod
    def h(m: Measured) -> Any:
        """``v + w x r``."""
        return m.v + ca.cross(m.w, m.r)


class Depth(Kind):
    """A pressure depth sensor: the depth of its lever arm, ``z + (R r)_z`` (12 km)."""

    name, components, unit, range = "depth", ("z",), "m", 1.2e4
    limits: ClassVar[dict[str, float]] = {"noise_std": 10.0, "lever_arm": 300.0}
    held_out, positions = "depth_rms_m", ("z",)

    @staticmethod
    def h(m: Measured) -> Any:
        """``z + (R r)_z``."""
        return m.at.get("z", 0) + (m.R @ m.r)[2]


#: Every kind, by name
KINDS: dict[SensorKind, type[Kind]] = {
    k.name: k for k in (Gnss, Compass, Gyro, Accelerometer, Dvl, Depth)
}


def _series(sensors: tuple[Any, ...], kind: SensorKind, t: np.ndarray,
            samples: dict[str, np.ndarray], present: dict[str, np.ndarray],
            ) -> tuple[Any, np.ndarray] | None:  # fmt: skip
    """``(sensor, values at every t (n x size))`` of the first sensor of ``kind``, or None."""
    s = next((x for x in sensors if x.kind == kind), None)
    if s is None:
        return None
    cols = []
    for c in s.columns:
        here = present[c] & np.isfinite(samples[c])
        v = samples[c][here]
        if s.spec.angular:
            v = np.unwrap(v)
        cols.append(np.interp(t, t[here], v))
    return s, np.column_stack(cols)


def guess_states(state_names: tuple[str, ...], sensors: tuple[Any, ...], t: np.ndarray,
                  samples: dict[str, np.ndarray], present: dict[str, np.ndarray],
                  nodes: np.ndarray) -> np.ndarray:  # fmt: skip
    """The guessed states (len(nodes) x nx) at the sample indices ``nodes`` of a log.

    First guesses of the shooting nodes, from the sensors alone (kinematics, no model).

    At each node's time, by state name: ``psi`` the compass unwrapped; ``x, y`` the GNSS antenna
    less its lever arm (turned by ``psi``), or dead reckoning of the DVL without a GNSS; ``z`` the
    depth sensor's; ``u, v`` the DVL's, or the GNSS track's velocity turned into {b}; ``w`` the
    DVL's; ``p, q, r`` the gyro's; ``phi``, ``theta`` zero. Each sensor is interpolated linearly
    between its samples. What no sensor gives starts at zero; the fit finds it, or the weak prior
    on each log's first node holds it.
    """
    get = lambda kind: _series(sensors, kind, t, samples, present)  # noqa: E731
    X = {n: np.zeros(len(t)) for n in state_names}
    compass, gnss, dvl, depth, gyro = (get(k) for k in ("compass", "gnss", "dvl", "depth", "gyro"))
    psi = compass[1][:, 0] if compass else np.zeros(len(t))
    c, s = np.cos(psi), np.sin(psi)
    if dvl is not None:
        X["u"], X["v"], X["w"] = dvl[1].T
    if gnss is not None:
        r = np.asarray(gnss[0].r)
        gx, gy = gnss[1].T
        X["x"], X["y"] = gx - (c * r[0] - s * r[1]), gy - (s * r[0] + c * r[1])
        if dvl is None:
            vx, vy = np.gradient(X["x"], t), np.gradient(X["y"], t)
            X["u"], X["v"] = c * vx + s * vy, -s * vx + c * vy
    elif dvl is not None:
        dt = np.diff(t, prepend=t[0])
        X["x"] = np.cumsum((c * X["u"] - s * X["v"]) * dt)
        X["y"] = np.cumsum((s * X["u"] + c * X["v"]) * dt)
    if depth is not None:
        X["z"] = depth[1][:, 0] - depth[0].r[2]
    if gyro is not None:
        X["p"], X["q"], X["r"] = gyro[1].T
    X["psi"] = psi
    return np.column_stack([X[n] for n in state_names])[nodes]
