"""What a closed loop's controller sees of the plant: the true state, or an estimate.

:class:`Estimation` runs the model's EKF (:class:`~rbk_sym.estimation.ekf.ModelEKF`) or MHE
(:class:`~rbk_sym.estimation.mhe.ModelMHE`) on a scenario's sensors as
:func:`~rbk_sym.mpc.closed_loop.run_scenario` steps the plant: the sensors sample the plant at
its substeps (a :class:`~rbk_sym.marine.sensors.SensorStream`), the filter predicts with the
commanded inputs. An accelerometer reads the model's ``x_dot``
at the commanded inputs (the plant's disturbances, noise and sea, are not in what it reads).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from rbk_sym.estimation.ekf import EKFSettings, ModelEKF
from rbk_sym.estimation.mhe import MHESettings, ModelMHE
from rbk_sym.io.sensor_section import Estimator
from rbk_sym.marine.state_space import StateSpace
from rbk_sym.mpc.scenario import Scenario

__all__ = ["Estimation", "estimator"]


def estimator(
    scenario: Scenario, ss: StateSpace, x0: np.ndarray, theta: np.ndarray
) -> ModelEKF | ModelMHE:
    """The scenario's estimator (``ekf`` or ``mhe``) of ``ss``, tuned by its ``[estimation]``."""
    tu = scenario.estimation
    ekf = EKFSettings(q=tu.q, gyro_bias=tu.gyro_bias, wave_filter=tu.wave_filter,
                      accelerometer_bias=tu.accelerometer_bias)  # fmt: skip
    th = theta if ss.n_p else None
    try:
        if scenario.estimator == "mhe":
            mhe = MHESettings(N=tu.horizon, dt=scenario.dt, bounds=tu.bounds, ekf=ekf)
            return ModelMHE(ss, scenario.sensors, x0, mhe, th)
        if tu.bounds:
            raise ValueError('bounds: the MHE\'s (estimator = "mhe"); the EKF takes none')
        return ModelEKF(ss, scenario.sensors, x0, ekf, th)
    except ValueError as e:  # a tuning key: say it is the scenario's [estimation]'s
        msg = str(e)
        if msg.startswith("N:"):
            msg = "horizon:" + msg[2:]
        if msg.split(".")[0].split(":")[0] in ("bounds", "wave_filter", "q", "p0", "horizon"):
            msg = f"estimation.{msg}"
        raise ValueError(msg) from None


class Estimation:
    """What the controller sees of the plant: the true state, or an estimator's on the sensors."""

    def __init__(self, scenario: Scenario, ss: StateSpace, x0: np.ndarray, theta: np.ndarray,
                 kind: Estimator | None) -> None:  # fmt: skip
        self.kind = scenario.estimator if kind is None else ("" if kind == "none" else kind)
        if self.kind and not scenario.sensors:
            raise ValueError(f"estimator: {self.kind} needs the scenario's [[sensors]]")
        if self.kind != scenario.estimator:
            scenario = replace(scenario, estimator=self.kind)
        self.filter: ModelEKF | ModelMHE | None = None
        if self.kind:
            from rbk_sym.marine.sensors import SensorStream

            self.filter = estimator(scenario, ss, x0, theta)
            self.stream = SensorStream(scenario.sensors, ss.state_names,
                                       np.random.SeedSequence(scenario.seed).spawn(2)[0])  # fmt: skip
            self.ss, self.theta = ss, theta
            self._take(0.0, x0)
            self.rows = [self.filter.x[: ss.nx].copy()]

    def _take(self, t: float, x: np.ndarray) -> None:
        assert self.filter is not None
        xdot = None
        if self.stream.needs_xdot:
            args = (x, self.filter.u, self.theta) if self.ss.n_p else (x, self.filter.u)
            xdot = np.asarray(self.ss.f(*args)).ravel()
        for name, y in self.stream.take(t, x, xdot).items():
            self.filter.update(name, y)

    def seen(self, x: np.ndarray) -> np.ndarray:
        """The state the controller is given."""
        return x if self.filter is None else self.filter.x[: self.ss.nx].copy()

    def step(self, t: float, x: np.ndarray, u: np.ndarray) -> None:
        """The filter to time ``t`` with the commands ``u``, then the sensors' samples of ``x``."""
        if self.filter is not None:
            self.filter.predict(t, u)
            self._take(t, x)

    def record(self) -> None:
        """Keep the estimate of this step (for :attr:`ClosedLoop.X_hat`)."""
        if self.filter is not None:
            self.rows.append(self.filter.x[: self.ss.nx].copy())

    def X_hat(self) -> np.ndarray | None:
        """The estimates the controller saw, a row a step (None on the true state)."""
        return None if self.filter is None else np.array(self.rows)

    def rejected(self) -> dict[str, int] | None:
        """The samples the filter refused, by sensor (None on the true state)."""
        return None if self.filter is None else dict(self.filter.rejected)
