"""The model-based EKF over a log: estimates, their standard deviations and their errors."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from rbk_sym.estimation.ekf import EKFSettings, ModelEKF
from rbk_sym.estimation.mhe import MHESettings, ModelMHE
from rbk_sym.marine.kinematics import ssa
from rbk_sym.marine.sensors import Sensor
from rbk_sym.marine.state_space import StateSpace

__all__ = ["Estimate", "estimate_log", "state_errors"]


@dataclass(frozen=True)
class Estimate:
    """The filter's state (rows: the log's times), its standard deviations, names, counts."""

    t: np.ndarray
    X: np.ndarray
    std: np.ndarray
    names: tuple[str, ...]
    used: dict[str, int]
    rejected: dict[str, int]


def estimate_log(
    ss: StateSpace, sensors: tuple[Sensor, ...], t: np.ndarray, u: np.ndarray,
    samples: dict[str, np.ndarray], x0: np.ndarray, settings: EKFSettings | None = None,
    theta: np.ndarray | None = None, present: dict[str, np.ndarray] | None = None,
    estimator: Literal["ekf", "mhe"] = "ekf", horizon: int = 20,
) -> Estimate:  # fmt: skip
    """Run the model's EKF or MHE over a log.

    :class:`~rbk_sym.estimation.ekf.ModelEKF`, or with ``estimator = "mhe"``
    :class:`~rbk_sym.estimation.mhe.ModelMHE` over windows of ``horizon`` rows. At each time
    the model's prediction with the inputs held from the previous row, then each sensor's
    sample there. ``present`` (by column) says where a sample is (default: where it is not
    NaN); a present sample with a NaN or an inf is rejected and counted.
    """
    ekf: ModelEKF | ModelMHE
    if estimator == "mhe":
        dt = float(np.median(np.diff(t))) if len(t) > 1 else 0.1
        mhe = MHESettings(N=horizon, dt=dt, ekf=settings or EKFSettings())
        ekf = ModelMHE(ss, sensors, x0, mhe, theta)
    elif estimator == "ekf":
        ekf = ModelEKF(ss, sensors, x0, settings, theta)
    else:
        raise ValueError(f"estimator: must be ekf or mhe (got {estimator!r})")
    ekf.reset(x0, float(t[0]))
    X, S = [], []
    used = dict.fromkeys((s.name for s in sensors), 0)
    for k, tk in enumerate(t):
        ekf.predict(tk, u[max(k - 1, 0)])
        for s in sensors:
            y = np.array([samples[c][k] for c in s.columns])
            here = [present[c][k] for c in s.columns] if present is not None else ~np.isnan(y)
            if not np.any(here):
                continue
            used[s.name] += ekf.update(s.name, y)
        X.append(ekf.x.copy())
        S.append(ekf.std)
    return Estimate(np.asarray(t), np.array(X), np.array(S), ekf.state_names, used,
                    dict(ekf.rejected))  # fmt: skip


def state_errors(
    X_hat: np.ndarray, X: np.ndarray, state_names: tuple[str, ...]
) -> dict[str, float]:
    """The errors of estimates ``X_hat`` against the true states ``X`` (rows, ``state_names``).

    ``position_error_max_m`` and ``_rms_m`` (horizontal), ``heading_error_max_deg`` (wrapped),
    ``velocity_error_rms`` (m/s, the linear velocities'); those the states allow.
    """
    n = list(state_names)
    E = X_hat[:, : len(n)] - X
    out: dict[str, float] = {}
    if "x" in n and "y" in n:
        d = np.hypot(E[:, n.index("x")], E[:, n.index("y")])
        out["position_error_max_m"] = float(d.max())
        out["position_error_rms_m"] = float(math.sqrt(np.mean(d**2)))
    if "psi" in n:
        e = ssa(E[:, n.index("psi")])
        out["heading_error_max_deg"] = float(np.degrees(np.abs(e).max()))
    vel = [n.index(c) for c in ("u", "v", "w") if c in n]
    if vel:
        out["velocity_error_rms"] = float(math.sqrt(np.mean(np.sum(E[:, vel] ** 2, axis=1))))
    return out
