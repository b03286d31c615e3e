"""A continuous-discrete extended Kalman filter generated from the vessel's own model.

The state is the model's ``x`` (a state space of :mod:`rbk_sym.marine.state_space`: Euler angles
in 6 DOF, or a reduced 3- or 4-DOF model; not the quaternion form, whose unit norm an additive
update would not keep), then a bias ``[b_p, b_q, b_r]`` for each gyro (``gyro_bias=True``) and
``[b_fx, b_fy, b_fz]`` for each accelerometer (``accelerometer_bias=True``), constant but for
their process noise. Between samples ``x`` follows ``x_dot = f(x, u, theta)`` by classic RK4
over steps of at most ``dt_max``, the covariance by the RK4 map's own Jacobian (CasADi, exact
for that map): ``P <- Phi P Phi^T + Q dt``. Each sensor updates when it has a sample (its ``h``
of :func:`rbk_sym.marine.sensors.measurement`, Jacobian by CasADi, ``R = noise_std^2 I``, Joseph
form); a compass's innovation is wrapped to [-pi, pi), so a heading wrong by 180 deg turns the
short way. A sample with a NaN or an infinite entry, or one beyond its sensor's physical range
(:data:`~rbk_sym.marine.sensors.SENSOR_RANGES`), is not used and counted
(:attr:`ModelEKF.rejected`); a step that would leave ``x`` or ``P`` non-finite raises.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from rbk_sym.errors import NumericalError
from rbk_sym.marine.fluid_memory import MEMORY_STATE_PREFIX
from rbk_sym.marine.kinematics import ssa
from rbk_sym.marine.sensors import Sensor, measurement
from rbk_sym.marine.simulate import rk4_step
from rbk_sym.marine.state_space import StateSpace

__all__ = ["MEMORY_P0", "MEMORY_Q", "EKFSettings", "ModelEKF"]

_POSITIONS = ("x", "y", "z")
_ANGLES = ("phi", "theta", "psi")


#: A fluid memory's states' default process noise and initial standard deviation (their units)
MEMORY_Q, MEMORY_P0 = 1e-8, 1e-3


@dataclass(kw_only=True, frozen=True)
class EKFSettings:
    """The filter's tuning, by state name (SI units; defaults for any state not named).

    ``q``: process noise spectral density (unit^2 / s) of each state's derivative (the
    model's error: accelerations for velocities), by the filter's state name (a bias
    ``gyro_br`` or ``accelerometer_bfx``, a wave state ``wave_x_dot`` too); ``q_bias``: of each
    bias (its unit^2 / s; at least the sensor's ``bias_walk^2``); ``p0``: the initial standard
    deviation of each state (by name, as ``q``); ``p0_bias`` of the biases (at least the
    sensor's ``bias_std``); ``dt_max`` (s) the longest RK4 step of the prediction. A fluid
    memory's states (``z_K11_1``, ...) default to :data:`MEMORY_Q` and :data:`MEMORY_P0`: the
    model drives them from ``nu``, from rest (kept above zero, so the MHE's weights exist).
    ``gyro_bias``, ``accelerometer_bias``: whether those sensors' biases are states (a biased
    sensor whose bias is not estimated pulls the estimate by its bias).

    ``wave_filter``: by position or angle (``x``, ``y``, ``psi``, ...), the peak frequency
    ``omega0`` (rad/s) and damping ``zeta`` of a 2nd-order wave model, ``xi_ddot + 2 zeta
    omega0 xi_dot + omega0^2 xi = w`` (``q_wave`` the density of ``w``, ``p0_wave`` the
    initial standard deviation of ``xi`` and ``xi_dot``), whose ``xi`` adds to what GNSS and
    the compass measure of it: the model's state is then the low-frequency motion, the wave
    motion is the filter's and not the controller's (Fossen 2021, Ch. 13, wave filtering).
    """

    q: Mapping[str, float] = field(default_factory=dict)
    q_default_velocity: float = 1e-2
    q_default_position: float = 1e-6
    q_bias: float = 1e-8
    p0: Mapping[str, float] = field(default_factory=dict)
    p0_default: float = 1.0
    p0_bias: float = 0.01
    dt_max: float = 0.05
    gyro_bias: bool = True
    accelerometer_bias: bool = True
    wave_filter: Mapping[str, tuple[float, float]] = field(default_factory=dict)
    q_wave: float = 0.1
    p0_wave: float = 0.5


class ModelEKF:
    """The EKF of state space ``ss`` with ``sensors``, from ``x0`` (``ss``'s state).

    ``theta``: the model's online parameters (``ss.param_names``), held. :meth:`predict`
    runs the model to a time, :meth:`update` takes one sensor's sample.

    The estimator's model, public for what builds on it (the MHE, the emitted C): the state
    ``z = [x; biases; wave states]`` (:attr:`state_names`); :attr:`step`, a CasADi Function
    ``(z, u, theta, h) -> (z_next, Phi)``, RK4 over ``h`` seconds and its Jacobian
    ``d z_next / d z``; :attr:`h`, by sensor name, ``(z, u, theta) -> (y, H)``, the sample
    without noise (with its bias and the wave motion it sees) and ``d y / d z``.
    """

    step: ca.Function
    h: dict[str, ca.Function]

    def __init__(
        self, ss: StateSpace, sensors: tuple[Sensor, ...], x0: np.ndarray,
        settings: EKFSettings | None = None, theta: np.ndarray | None = None,
    ) -> None:  # fmt: skip
        if "eta_q" in ss.state_names:
            raise ValueError(
                "attitude: the EKF takes Euler angles (or a reduced model), not a quaternion"
            )
        self.ss, self.sensors = ss, tuple(sensors)
        self.settings = s = settings or EKFSettings()
        self.theta = np.zeros(ss.n_p) if theta is None else np.asarray(theta, dtype=float)
        # which kinds' biases are states: the settings' <kind>_bias
        biased_sensors = [x for x in self.sensors if x.spec.biased and getattr(s, f"{x.kind}_bias")]
        self._bias_at = {g.name: ss.nx + 3 * i for i, g in enumerate(biased_sensors)}
        names = ss.state_names
        for d, (w0, zeta) in s.wave_filter.items():
            if d not in names or d not in _POSITIONS + _ANGLES:
                pos = ", ".join(n for n in names if n in _POSITIONS + _ANGLES)
                raise ValueError(
                    f"wave_filter.{d}: must be a position or an angle of the model ({pos})"
                )
            if not (w0 > 0 and zeta >= 0 and np.isfinite(w0) and np.isfinite(zeta)):
                raise ValueError(
                    f"wave_filter.{d}: omega0 > 0 and zeta >= 0 (got {w0!r}, {zeta!r})"
                )
        nb = ss.nx + 3 * len(biased_sensors)
        self._wave_at = {d: nb + 2 * i for i, d in enumerate(s.wave_filter)}
        self.n = nb + 2 * len(s.wave_filter)
        biases = tuple(f"{g.name}_b{c}" for g in biased_sensors for c in g.components)
        waves = tuple(f"wave_{d}{k}" for d in s.wave_filter for k in ("", "_dot"))
        self.state_names = (*names, *biases, *waves)
        for key, given in (("q", s.q), ("p0", s.p0)):
            for d in given:
                if d not in self.state_names:
                    raise ValueError(
                        f"{key}.{d}: not a state of the filter ({', '.join(self.state_names)})"
                    )
        # a fluid memory's states follow nu by the model, from rest: little noise of their own
        memory = [n.startswith(MEMORY_STATE_PREFIX) for n in names]
        p0_default = [MEMORY_P0 if z else s.p0_default for z in memory]
        p0_default += [max(s.p0_bias, g.bias_std) for g in biased_sensors for _ in range(3)]
        self.P0 = np.diag(np.square([s.p0.get(n, d) for n, d in
                                     zip(self.state_names, p0_default + [s.p0_wave] * len(waves),
                                         strict=True)]))  # fmt: skip
        q_kind = [s.q_default_position if n in _POSITIONS + _ANGLES else s.q_default_velocity
                  for n in names]  # fmt: skip
        q_default = [MEMORY_Q if z else q for q, z in zip(q_kind, memory, strict=True)]
        q_default += [max(s.q_bias, g.bias_walk**2) for g in biased_sensors for _ in range(3)]
        q_default += [0.0, s.q_wave] * len(s.wave_filter)
        self.Qc = np.diag([s.q.get(n, d) for n, d in zip(self.state_names, q_default, strict=True)])
        self._build()
        self.reset(x0)

    def reset(self, x0: np.ndarray, t: float = 0.0) -> None:
        """Start again from ``x0`` (the model's state; biases 0) at time ``t``, ``P = P0``."""
        x0 = np.asarray(x0, dtype=float).ravel()
        if x0.size != self.ss.nx or not np.all(np.isfinite(x0)):
            raise ValueError(
                f"x0: must be {self.ss.nx} finite numbers ({', '.join(self.ss.state_names)})"
            )
        self.x = np.r_[x0, np.zeros(self.n - self.ss.nx)]
        self.P = self.P0.copy()
        self.t = float(t)
        self.rejected: dict[str, int] = {x.name: 0 for x in self.sensors}

    def _build(self) -> None:
        ss, n = self.ss, self.n
        z, u, h = ca.SX.sym("z", n), ca.SX.sym("u", ss.n_u), ca.SX.sym("h")
        th = ca.SX.sym("theta", ss.n_p)
        x = z[: ss.nx]

        def f(xx: ca.SX) -> ca.SX:
            return ss.f(xx, u, th) if ss.n_p else ss.f(xx, u)

        def F(zz: ca.SX) -> ca.SX:  # the model, constant biases, the wave models
            out = [f(zz[: ss.nx]), ca.SX.zeros(len(self._bias_at) * 3)]
            for d, i in self._wave_at.items():
                w0, zeta = self.settings.wave_filter[d]
                out.append(ca.vertcat(zz[i + 1], -(w0**2) * zz[i] - 2 * zeta * w0 * zz[i + 1]))
            return ca.vertcat(*out)

        z_next = rk4_step(lambda zz, _t: F(zz), z, h)
        self.step = ca.Function("step", [z, u, th, h], [z_next, ca.jacobian(z_next, z)])
        self.h = {}
        for sensor in self.sensors:
            y = measurement(sensor, ss.state_names, x, f(x) if sensor.spec.needs_xdot else None)
            if sensor.name in self._bias_at:
                i = self._bias_at[sensor.name]
                y = y + z[i : i + 3]
            y = y + self._wave_seen(sensor, z)
            self.h[sensor.name] = ca.Function(f"h_{sensor.name}", [z, u, th],
                                               [y, ca.jacobian(y, z)])  # fmt: skip
        self._u = np.zeros(ss.n_u)

    def _wave_seen(self, sensor: Sensor, z: ca.SX) -> ca.SX:
        """The wave motion in what ``sensor`` measures.

        GNSS its x, y; a compass its psi; a depth sensor its z (the others none).
        """
        comps = sensor.spec.positions
        return ca.vertcat(*[z[self._wave_at[c]] if c in self._wave_at else ca.SX(0) for c in comps]
                          or [ca.SX.zeros(sensor.size)])  # fmt: skip

    @property
    def u(self) -> np.ndarray:
        """The inputs held since the last :meth:`predict`."""
        return self._u.copy()

    @property
    def std(self) -> np.ndarray:
        """The estimate's standard deviations (square roots of ``P``'s diagonal)."""
        return np.sqrt(np.maximum(np.diag(self.P), 0.0))

    def predict(self, t: float, u: np.ndarray) -> None:
        """Run the model from :attr:`t` to ``t`` (s) with the inputs ``u`` held."""
        self._u = np.asarray(u, dtype=float).ravel()
        if not np.all(np.isfinite(self._u)):
            raise ValueError("u: the inputs must be finite")
        T = float(t) - self.t
        if not T >= 0 or T / self.settings.dt_max > 1e8:
            raise ValueError(f"t: {t} s must be finite and not before the filter's {self.t} s")
        steps = max(1, math.ceil(T / self.settings.dt_max - 1e-9)) if T > 0 else 0
        for _ in range(steps):
            h = T / steps
            zn, Phi = self.step(self.x, self._u, self.theta, h)
            self.x = np.asarray(zn).ravel()
            Phi = np.asarray(Phi)
            self.P = Phi @ self.P @ Phi.T + self.Qc * h
        self.t = float(t)
        self._check("prediction")

    def update(self, name: str, y: np.ndarray) -> bool:
        """Take sensor ``name``'s sample ``y``; False (and counted) if it is not usable.

        Not usable: not finite, or beyond the sensor's physical range
        (:data:`~rbk_sym.marine.sensors.SENSOR_RANGES`).
        """
        sensor = next((s for s in self.sensors if s.name == name), None)
        if sensor is None:
            raise ValueError(f"sensor: no sensor named {name!r}")
        y = np.asarray(y, dtype=float).ravel()
        if not sensor.usable(y):
            self.rejected[name] += 1
            return False
        hz, H = self.h[name](self.x, self._u, self.theta)
        e = y - np.asarray(hz).ravel()
        if sensor.spec.angular:
            e = ssa(e)
        H = np.asarray(H)
        R = np.eye(sensor.size) * max(sensor.noise_std, 1e-12) ** 2
        S = H @ self.P @ H.T + R
        K = np.linalg.solve(S, H @ self.P).T
        IKH = np.eye(self.n) - K @ H
        self.P = IKH @ self.P @ IKH.T + K @ R @ K.T
        self.x = self.x + K @ e
        self._check(f"update by {name}")
        return True

    def _check(self, what: str) -> None:
        if not (np.all(np.isfinite(self.x)) and np.all(np.isfinite(self.P))):
            raise NumericalError(f"estimator: the {what} at t = {self.t:g} s is not finite")
