"""Sensors of a marine craft: their measurement functions ``y = h(x)`` and their samples.

Each kind measures, in SI units (Fossen 2021, Ch. 14, and MSS's ``INS/``):

========================  =========================================================  ======
kind                      y (before its bias and noise)                              size
========================  =========================================================  ======
``gnss``                  the antenna's North and East position ``p + R(Theta) r``   2
``compass``               the heading ``psi``, wrapped to [-pi, pi)                   1
``gyro``                  the angular velocity ``[p, q, r]`` in {b}                   3
``accelerometer``         the specific force at ``r`` in {b}: ``v_dot + w x v + w_dot
                          x r + w x (w x r) - R^T [0, 0, g]``                         3
``dvl``                   the velocity over ground at ``r`` in {b}: ``v + w x r``     3
``depth``                 the depth of ``r``: ``z + (R r)_z``                         1
========================  =========================================================  ======

``r`` is the sensor's lever arm in {b} from the CO. A gyro and an accelerometer add a bias
(a random walk from a random start); every sample adds white noise; a sensor samples at its
rate and not in its dropout windows. :func:`measurement` is ``h`` as a CasADi expression of a
state named by a state space (Euler, quaternion or reduced); :func:`sample` draws the samples
along a trajectory, seeded, so a run is reproducible.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

from rbk_sym.marine.kinematics import Rquat, Rzyx

__all__ = ["SENSOR_KINDS", "Sensor", "measurement", "sample"]

#: Each kind's components (the CSV columns are ``<name>_<component>``) and unit
SENSOR_KINDS: dict[str, tuple[tuple[str, ...], str]] = {
    "gnss": (("x", "y"), "m"),
    "compass": (("psi",), "rad"),
    "gyro": (("p", "q", "r"), "rad/s"),
    "accelerometer": (("fx", "fy", "fz"), "m/s^2"),
    "dvl": (("u", "v", "w"), "m/s"),
    "depth": (("z",), "m"),
}
#: The kinds with a bias
BIASED = ("gyro", "accelerometer")
#: The kinds that read the accelerations
NEEDS_XDOT = ("accelerometer",)


@dataclass(frozen=True)
class Sensor:
    """One sensor of ``kind`` (:data:`SENSOR_KINDS`).

    Its ``rate`` (Hz), white noise of standard deviation ``noise_std`` (its unit) a sample,
    lever arm ``r`` (m in {b}); a gyro's or an accelerometer's bias starts N(0,
    ``bias_std``^2) and walks ``bias_walk`` (unit / sqrt(s));
    no samples in the ``dropouts`` windows ``[start, end)`` (s).
    """

    kind: str
    name: str
    rate: float
    noise_std: float
    r: tuple[float, float, float] = (0.0, 0.0, 0.0)
    bias_std: float = 0.0
    bias_walk: float = 0.0
    dropouts: tuple[tuple[float, float], ...] = ()

    @property
    def components(self) -> tuple[str, ...]:
        """What it measures, in order."""
        return SENSOR_KINDS[self.kind][0]

    @property
    def columns(self) -> tuple[str, ...]:
        """Its columns in a log: ``<name>_<component>``."""
        return tuple(f"{self.name}_{c}" for c in self.components)

    @property
    def size(self) -> int:
        """Entries of a sample."""
        return len(self.components)

    def out(self, t: float) -> bool:
        """Whether time ``t`` (s) is in a dropout window."""
        return any(a <= t < b for a, b in self.dropouts)


def _attitude(at: dict[str, Any]) -> tuple[Any, Any]:
    """``(R, psi)`` of a state by name: Euler angles, a unit quaternion, or a reduced model's."""
    if "eta_q" in at:
        R = Rquat(ca.vertcat(*(at[n] for n in ("eta_q", "eps1", "eps2", "eps3"))))
        return R, ca.atan2(R[1, 0], R[0, 0])
    phi, theta, psi = (at.get(n, 0) for n in ("phi", "theta", "psi"))
    return Rzyx(ca.SX(phi) if isinstance(phi, int) else phi,
                ca.SX(theta) if isinstance(theta, int) else theta,
                ca.SX(psi) if isinstance(psi, int) else psi), psi  # fmt: skip


def measurement(
    sensor: Sensor, state_names: tuple[str, ...], x: Any, xdot: Any = None, g: float = 9.81
) -> Any:
    """``h(x)`` (CasADi) of ``sensor`` at the state ``x`` named ``state_names``, no bias, no noise.

    ``xdot`` (the state's derivative) is needed by an accelerometer only; ``g`` (m/s^2).
    """
    at = {n: x[i] for i, n in enumerate(state_names)}
    R, psi = _attitude(at)
    r = ca.DM(sensor.r)
    v = ca.vertcat(*(at.get(n, 0) for n in ("u", "v", "w")))
    w = ca.vertcat(*(at.get(n, 0) for n in ("p", "q", "r")))
    k = sensor.kind
    if k == "gnss":
        p = ca.vertcat(at["x"], at["y"], at.get("z", 0))
        return (p + R @ r)[:2]
    if k == "compass":
        return psi
    if k == "gyro":
        return w
    if k == "dvl":
        return v + ca.cross(w, r)
    if k == "depth":
        return at.get("z", 0) + (R @ r)[2]
    if k == "accelerometer":
        if xdot is None:
            raise ValueError(f"sensors.{sensor.name}: an accelerometer needs x_dot")
        d = {n: xdot[i] for i, n in enumerate(state_names)}
        v_dot = ca.vertcat(*(d.get(n, 0) for n in ("u", "v", "w")))
        w_dot = ca.vertcat(*(d.get(n, 0) for n in ("p", "q", "r")))
        gravity = R.T @ ca.DM([0.0, 0.0, g])
        return v_dot + ca.cross(w, v) + ca.cross(w_dot, r) + ca.cross(w, ca.cross(w, r)) - gravity
    raise ValueError(f"sensors.{sensor.name}.kind: must be one of {', '.join(SENSOR_KINDS)}")


def sample(
    sensors: tuple[Sensor, ...], state_names: tuple[str, ...], t: np.ndarray, X: np.ndarray,
    Xdot: np.ndarray | None = None, seed: int = 1, g: float = 9.81,
) -> dict[str, np.ndarray]:  # fmt: skip
    """Each sensor's samples along a trajectory: ``{column: values}``, NaN where none.

    ``t`` (n) the times, ``X`` (n x nx) the states, ``Xdot`` their derivatives (an
    accelerometer's). A sensor samples at the first time of each of its periods
    (``floor(t rate)`` steps up, ``t[0]`` included) outside its dropouts; each has its own
    random stream of ``numpy.random.SeedSequence(seed)``, so adding one changes no other's.
    """
    t = np.asarray(t, dtype=float)
    out: dict[str, np.ndarray] = {}
    streams = np.random.SeedSequence(seed).spawn(len(sensors))
    xs, xds = ca.SX.sym("x", len(state_names)), ca.SX.sym("xd", len(state_names))
    for sensor, stream in zip(sensors, streams, strict=True):
        rng = np.random.default_rng(stream)
        h = ca.Function("h", [xs, xds], [measurement(sensor, state_names, xs, xds, g)])
        D = np.zeros_like(X) if Xdot is None else Xdot
        clean = np.asarray(h.map(t.size)(X.T, D.T)).T.reshape(t.size, sensor.size)
        period = np.floor(t * sensor.rate + 1e-9)
        takes = np.r_[True, np.diff(period) > 0] & ~np.array([sensor.out(x) for x in t])
        y = np.full((t.size, sensor.size), np.nan)
        bias = rng.normal(0.0, sensor.bias_std, sensor.size) if sensor.kind in BIASED else None
        last = t[0]
        for i in np.flatnonzero(takes):
            if bias is not None:
                bias = bias + sensor.bias_walk * math.sqrt(t[i] - last) * rng.normal(
                    size=sensor.size
                )
                last = t[i]
            y[i] = clean[i] + (0.0 if bias is None else bias) + rng.normal(0.0, sensor.noise_std,
                                                                        sensor.size)  # fmt: skip
        if sensor.kind == "compass":
            y = np.mod(y + math.pi, 2 * math.pi) - math.pi
        for j, col in enumerate(sensor.columns):
            out[col] = y[:, j]
    return out
