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

from rbk_sym.marine.kinematics import Rquat, Rzyx, ssa
from rbk_sym.marine.sensor_kinds import KINDS, Kind, Measured, SensorKind

__all__ = [
    "KINDS",
    "SENSOR_LIMITS",
    "SENSOR_RANGES",
    "Sensor",
    "SensorKind",
    "SensorStream",
    "measurement",
    "sample",
]  # fmt: skip

#: Each kind's physical range (:attr:`Kind.range`), in Python and in C
SENSOR_RANGES: dict[SensorKind, float] = {n: k.range for n, k in KINDS.items()}
#: Each kind's largest ``noise_std``, ``bias_std``, ``bias_walk`` and lever arm
#: (:attr:`Kind.limits`): a sensor worse than these is no sensor of a vessel
SENSOR_LIMITS: dict[SensorKind, dict[str, float]] = {n: k.limits for n, k in KINDS.items()}


@dataclass(kw_only=True, frozen=True)
class Sensor:
    """One sensor of ``kind`` (:data:`~rbk_sym.marine.sensor_kinds.KINDS`).

    Its ``rate`` (Hz), white noise of standard deviation ``noise_std`` (its unit) a sample,
    lever arm ``r`` (m in {b}); a gyro's or an accelerometer's bias starts N(0,
    ``bias_std``^2) and walks ``bias_walk`` (unit / sqrt(s));
    no samples in the ``dropouts`` windows ``[start, end)`` (s).
    """

    kind: SensorKind
    name: str
    rate: float
    noise_std: float
    r: tuple[float, float, float] = (0.0, 0.0, 0.0)
    bias_std: float = 0.0
    bias_walk: float = 0.0
    dropouts: tuple[tuple[float, float], ...] = ()

    @property
    def spec(self) -> type[Kind]:
        """Its kind (:data:`~rbk_sym.marine.sensor_kinds.KINDS`): h(x), unit, ranges, limits."""
        return KINDS[self.kind]

    @property
    def components(self) -> tuple[str, ...]:
        """What it measures, in order."""
        return self.spec.components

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

    @property
    def range(self) -> float:
        """The largest size of a sample's entry this kind gives (:data:`SENSOR_RANGES`)."""
        return self.spec.range

    def usable(self, y: np.ndarray) -> bool:
        """Whether sample ``y`` is finite, of its size and within :attr:`range` (else a fault)."""
        return bool(y.size == self.size and np.all(np.isfinite(y))
                    and np.all(np.abs(y) <= self.range))  # fmt: skip


def _attitude(at: dict[str, Any]) -> tuple[Any, Any]:
    """``(R, psi)`` of a state by name: Euler angles, a unit quaternion, or a reduced model's."""
    if "eta_q" in at:
        R = Rquat(ca.vertcat(*(at[n] for n in ("eta_q", "eps1", "eps2", "eps3"))))
        return R, ca.atan2(R[1, 0], R[0, 0])
    phi, theta, psi = (at.get(n, ca.SX(0)) for n in ("phi", "theta", "psi"))
    return Rzyx(phi, theta, psi), psi


def measurement(
    sensor: Sensor, state_names: tuple[str, ...], x: Any, xdot: Any = None, g: float = 9.81
) -> Any:
    """``h(x)`` (CasADi) of ``sensor`` at the state ``x`` named ``state_names``, no bias, no noise.

    ``xdot`` (the state's derivative) is needed by an accelerometer only; ``g`` (m/s^2).
    """
    kind = KINDS.get(sensor.kind)
    if kind is None:
        raise ValueError(f"sensors.{sensor.name}.kind: must be one of {', '.join(KINDS)}")
    if kind.needs_xdot and xdot is None:
        raise ValueError(f"sensors.{sensor.name}: an {sensor.kind} needs x_dot")
    at = {n: x[i] for i, n in enumerate(state_names)}
    R, psi = _attitude(at)
    d = None if xdot is None else {n: xdot[i] for i, n in enumerate(state_names)}
    return kind.h(Measured(at, R, psi, ca.DM(sensor.r), d, g))


class SensorStream:
    """The sensors' samples as a run goes: :meth:`take` at each time, in order.

    Each sensor has its own random stream of ``numpy.random.SeedSequence(seed)`` (adding one
    changes no other's), its bias (a gyro's, an accelerometer's) drawn at the first time and
    walking between samples. A sensor samples at the first time of each of its periods
    (``floor(t rate)`` steps up; the first time included) outside its dropouts.
    """

    def __init__(
        self, sensors: tuple[Sensor, ...], state_names: tuple[str, ...],
        seed: int | np.random.SeedSequence = 1, g: float = 9.81,
    ) -> None:  # fmt: skip
        self.sensors = tuple(sensors)
        seq = seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(seed)
        self.rngs = [np.random.default_rng(s) for s in seq.spawn(len(sensors))]
        xs, xds = ca.SX.sym("x", len(state_names)), ca.SX.sym("xd", len(state_names))
        self.h = [ca.Function("h", [xs, xds], [measurement(s, state_names, xs, xds, g)])
                  for s in self.sensors]  # fmt: skip
        self.needs_xdot = any(s.spec.needs_xdot for s in self.sensors)
        self.bias = [rng.normal(0.0, s.bias_std, s.size) if s.spec.biased else None
                     for s, rng in zip(self.sensors, self.rngs, strict=True)]  # fmt: skip
        self._period: list[float | None] = [None] * len(self.sensors)
        self._last: list[float | None] = [None] * len(self.sensors)

    def take(
        self, t: float, x: np.ndarray, xdot: np.ndarray | None = None
    ) -> dict[str, np.ndarray]:
        """The samples at time ``t`` (s) of the state ``x``, by sensor name (only those due)."""
        out = {}
        for i, (s, rng, h) in enumerate(zip(self.sensors, self.rngs, self.h, strict=True)):
            period = math.floor(t * s.rate + 1e-9)
            due = self._period[i] is None or period > self._period[i]  # type: ignore[operator]
            self._period[i] = period
            if not due or s.out(t):
                continue
            b = self.bias[i]
            if b is not None:
                last = t if self._last[i] is None else self._last[i]
                b = self.bias[i] = b + s.bias_walk * math.sqrt(t - last) * rng.normal(size=s.size)  # type: ignore[operator]
            self._last[i] = t
            d = np.zeros_like(x) if xdot is None else xdot
            y = np.asarray(h(x, d)).ravel() + (0.0 if b is None else b)
            y = y + rng.normal(0.0, s.noise_std, s.size)
            if s.spec.angular:
                y = ssa(y)
            out[s.name] = y
        return out


def sample(
    sensors: tuple[Sensor, ...], state_names: tuple[str, ...], t: np.ndarray, X: np.ndarray,
    Xdot: np.ndarray | None = None, seed: int = 1, g: float = 9.81,
) -> dict[str, np.ndarray]:  # fmt: skip
    """Each sensor's samples along a trajectory: ``{column: values}``, NaN where none.

    ``t`` (n) the times, ``X`` (n x nx) the states, ``Xdot`` their derivatives (an
    accelerometer's); the samples of a :class:`SensorStream` taken at each time.
    """
    stream = SensorStream(sensors, state_names, seed, g)
    cols = {c: np.full(len(t), np.nan) for s in sensors for c in s.columns}
    for k, tk in enumerate(np.asarray(t, dtype=float)):
        for name, y in stream.take(float(tk), X[k], None if Xdot is None else Xdot[k]).items():
            s = next(x for x in sensors if x.name == name)
            for c, v in zip(s.columns, y, strict=True):
                cols[c][k] = v
    return cols
