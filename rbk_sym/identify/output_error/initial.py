"""First guesses of the shooting nodes, from the sensors alone (kinematics, no model).

At each node's time, by state name: ``psi`` the compass unwrapped; ``x, y`` the GNSS antenna
less its lever arm (turned by ``psi``), or dead reckoning of the DVL without a GNSS; ``z`` the
depth sensor's; ``u, v`` the DVL's, or the GNSS track's velocity turned into {b}; ``w`` the
DVL's; ``p, q, r`` the gyro's; ``phi``, ``theta`` zero. Each sensor is interpolated linearly
between its samples. What no sensor gives starts at zero; the fit finds it, or the weak prior
on each log's first node holds it.
"""

from __future__ import annotations

import numpy as np

from rbk_sym.marine.sensors import Sensor, SensorKind

__all__ = ["initial_nodes"]


def _series(sensors: tuple[Sensor, ...], kind: SensorKind, t: np.ndarray,
            samples: dict[str, np.ndarray], present: dict[str, np.ndarray],
            ) -> tuple[Sensor, np.ndarray] | None:  # fmt: skip
    """``(sensor, values at every t (n x size))`` of the first sensor of ``kind``, or None."""
    s = next((x for x in sensors if x.kind == kind), None)
    if s is None:
        return None
    cols = []
    for c in s.columns:
        here = present[c] & np.isfinite(samples[c])
        v = samples[c][here]
        if kind == "compass":
            v = np.unwrap(v)
        cols.append(np.interp(t, t[here], v))
    return s, np.column_stack(cols)


def initial_nodes(state_names: tuple[str, ...], sensors: tuple[Sensor, ...], t: np.ndarray,
                  samples: dict[str, np.ndarray], present: dict[str, np.ndarray],
                  nodes: np.ndarray) -> np.ndarray:  # fmt: skip
    """The guessed states (len(nodes) x nx) at the sample indices ``nodes`` of a log."""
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
