"""What a closed loop's controller sees of the plant: the true state, or an estimate.

:class:`Estimation` runs the model's EKF (:class:`~rbk_sym.estimation.ekf.ModelEKF`) on a
scenario's sensors as :func:`~rbk_sym.mpc.closed_loop.run_scenario` steps the plant: the
sensors sample the plant at its substeps (a :class:`~rbk_sym.marine.sensors.SensorStream`),
the filter predicts with the commanded inputs. An accelerometer reads the model's ``x_dot``
at the commanded inputs (the plant's disturbances, noise and sea, are not in what it reads).
"""

from __future__ import annotations

import numpy as np

from rbk_sym.marine.state_space import StateSpace
from rbk_sym.mpc.scenario import Scenario

__all__ = ["Estimation"]


class Estimation:
    """What the controller sees of the plant: the true state, or the EKF's on the sensors."""

    def __init__(self, scenario: Scenario, ss: StateSpace, x0: np.ndarray, theta: np.ndarray,
                 kind: str | None) -> None:  # fmt: skip
        self.kind = scenario.estimator if kind is None else ("" if kind == "none" else kind)
        if self.kind and not scenario.sensors:
            raise ValueError(f"estimator: {self.kind} needs the scenario's [[sensors]]")
        self.ekf = None
        if self.kind == "ekf":
            from rbk_sym.estimation.ekf import ModelEKF
            from rbk_sym.marine.sensors import SensorStream

            self.ekf = ModelEKF(ss, scenario.sensors, x0, theta=theta if ss.n_p else None)
            self.stream = SensorStream(scenario.sensors, ss.state_names,
                                       np.random.SeedSequence(scenario.seed).spawn(2)[0])  # fmt: skip
            self.ss, self.theta = ss, theta
            self._take(0.0, x0)
            self.rows = [self.ekf.x[: ss.nx].copy()]

    def _take(self, t: float, x: np.ndarray) -> None:
        assert self.ekf is not None
        xdot = None
        if self.stream.needs_xdot:
            args = (x, self.ekf.u, self.theta) if self.ss.n_p else (x, self.ekf.u)
            xdot = np.asarray(self.ss.f(*args)).ravel()
        for name, y in self.stream.take(t, x, xdot).items():
            self.ekf.update(name, y)

    def seen(self, x: np.ndarray) -> np.ndarray:
        """The state the controller is given."""
        return x if self.ekf is None else self.ekf.x[: self.ss.nx].copy()

    def step(self, t: float, x: np.ndarray, u: np.ndarray) -> None:
        """The filter to time ``t`` with the commands ``u``, then the sensors' samples of ``x``."""
        if self.ekf is not None:
            self.ekf.predict(t, u)
            self._take(t, x)

    def record(self) -> None:
        """Keep the estimate of this step (for :attr:`ClosedLoop.X_hat`)."""
        if self.ekf is not None:
            self.rows.append(self.ekf.x[: self.ss.nx].copy())

    def X_hat(self) -> np.ndarray | None:
        """The estimates the controller saw, a row a step (None on the true state)."""
        return None if self.ekf is None else np.array(self.rows)

    def rejected(self) -> dict[str, int] | None:
        """The samples the filter refused, by sensor (None on the true state)."""
        return None if self.ekf is None else dict(self.ekf.rejected)
