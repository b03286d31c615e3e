"""What ``rbk-sym simulate`` reports: a summary and a CSV of t, eta, nu.

Its plot is :mod:`rbk_sym.plots.trajectory`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from rbk_sym.io.atomic import write_files_atomically
from rbk_sym.marine.craft import MarineCraft, embed_reduced
from rbk_sym.marine.kinematics import Rquat, euler_from_R
from rbk_sym.marine.sea import LOAD_COLUMNS
from rbk_sym.marine.sensors import Sensor, sample
from rbk_sym.marine.simulate import Trajectory, energies
from rbk_sym.names import ETA_NAMES, NU_NAMES, TAU_NAMES

__all__ = ["conservative", "eta_nu", "sensor_samples", "summary", "write_csv"]


def eta_nu(traj: Trajectory) -> tuple[np.ndarray, np.ndarray]:
    """``eta = [x, y, z, phi, theta, psi]`` and ``nu`` at every sample (rows), any model.

    Quaternion states are turned into zyx Euler angles; a reduced model's missing DOFs are 0.
    """
    X = traj.X
    if traj.model.dofs != "6dof":
        return embed_reduced(X, traj.model.dofs)
    if traj.model.attitude == "euler":
        return X[:, :6], X[:, 6:12]
    eta = np.zeros((len(X), 6))
    eta[:, :3] = X[:, :3]
    for k, q in enumerate(X[:, 3:7]):
        eta[k, 3:] = euler_from_R(np.asarray(Rquat(q / np.linalg.norm(q))))
    return eta, X[:, 7:13]


def conservative(craft: MarineCraft, tau: np.ndarray) -> bool:
    """True when the run conserves its energy: no force, no damping, no current."""
    dissipative = craft.crossflow is not None or craft.lift_drag is not None
    return not (
        np.any(tau) or np.any(craft.D) or np.any(craft.d_quad) or np.any(craft.v_c_ned)
        or dissipative
    )  # fmt: skip


def summary(craft: MarineCraft, traj: Trajectory, tau: np.ndarray) -> dict[str, Any]:
    """The JSON of ``simulate --json``.

    ``max_relative_energy_drift`` (of the kinetic plus potential energy) is a check of the
    integration only when :func:`conservative`; else it is null.
    """
    eta, nu = eta_nu(traj)
    T, V = energies(craft, traj)
    E = T + V if craft.restoring is not None else T
    scale = max(abs(E[0]), float(np.abs(T).max()), 1e-300)
    drift = float(np.abs(E - E[0]).max() / scale) if conservative(craft, tau) else None
    return {
        "t_final": float(traj.t[-1]),
        "eta": (eta[-1] + 0.0).tolist(),
        "nu": (nu[-1] + 0.0).tolist(),
        "kinetic_energy": [float(T[0]), float(T[-1])],
        "max_relative_energy_drift": drift,
        "attitude": traj.model.attitude,
        "dofs": traj.model.dofs,
        "integrator": traj.integrator,
    }


def sensor_samples(
    traj: Trajectory, sensors: tuple[Sensor, ...], seed: int = 0
) -> dict[str, np.ndarray]:
    """The sensors' samples along ``traj`` (:func:`rbk_sym.marine.sensors.sample`), NaN where none.

    On the 6-DOF Euler states of :func:`eta_nu`; an accelerometer's ``x_dot`` is the output
    grid's central differences (``numpy.gradient``, second order).
    """
    eta, nu = eta_nu(traj)
    X = np.hstack([eta, nu])
    Xdot = np.gradient(X, traj.t, axis=0) if len(traj.t) > 2 else np.zeros_like(X)
    return sample(sensors, (*ETA_NAMES, *NU_NAMES), traj.t, X, Xdot, seed)


def write_csv(
    path: str | Path, traj: Trajectory, sensors: tuple[Sensor, ...] = (), seed: int = 0,
    inputs: dict[str, np.ndarray] | None = None,
) -> None:  # fmt: skip
    """Columns ``t, x, y, z, phi, theta, psi, u, v, w, p, q, r`` (s, m, rad, m/s, rad/s).

    With a sea or a wind also ``wave1_X ... wave1_N``, ``drift_X ...``, ``wind_X ...`` (N,
    N m in {b}) and ``zeta`` (m, the wave elevation at the CO); ``inputs`` by name (the
    actuators' or ``X ... N``); with ``sensors`` their samples, ``<name>_<component>``, empty
    where a sensor has no sample (:func:`sensor_samples`).
    """
    eta, nu = eta_nu(traj)
    names = ["t", *ETA_NAMES, *NU_NAMES]
    cols = [traj.t[:, None], eta, nu]
    if inputs:
        names += list(inputs)
        cols.append(np.column_stack(list(inputs.values())))
    if sensors:
        samples = sensor_samples(traj, sensors, seed)
        names += list(samples)
        cols.append(np.column_stack(list(samples.values())))
    if traj.loads is not None:
        for key, prefix in LOAD_COLUMNS:
            names += [f"{prefix}_{n}" for n in TAU_NAMES]
            cols.append(traj.loads[key])
        names.append("zeta")
        cols.append(traj.loads["zeta"].reshape(-1, 1))
    table = np.hstack(cols)
    lines = [",".join(names)]
    for row in table:
        lines.append(",".join("" if np.isnan(v) else f"{v:.12g}" for v in row))
    p = Path(path)
    write_files_atomically(p.parent, {p.name: "\n".join(lines) + "\n"})
