"""``rbk-sym simulate --plot``: the track, depth, attitude, velocities and energy of a run."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from rbk_sym.io.trajectory import eta_nu
from rbk_sym.marine.craft import MarineCraft
from rbk_sym.marine.sea import Sea, Wind
from rbk_sym.marine.simulate import Trajectory, energies
from rbk_sym.names import NU_NAMES
from rbk_sym.plots.common import finish, pyplot
from rbk_sym.plots.sea import sea_row

__all__ = ["write_plot"]


def write_plot(
    path: str | Path, craft: MarineCraft, traj: Trajectory, title: str,
    sea: Sea | None = None, wind: Wind | None = None, waypoints: np.ndarray | None = None,
) -> None:  # fmt: skip
    """Track in the horizontal plane, depth, attitude, velocities and energy, as a PNG.

    ``waypoints`` (rows of x, y[, z], m): a path drawn with the track. With a sea or a wind, a
    third row (:func:`~rbk_sym.plots.sea.sea_row`): the spectrum,
    the wave elevation at the CO, the horizontal loads and the yaw moment.
    """
    plt = pyplot()
    eta, nu = eta_nu(traj)
    t = traj.t
    T, V = energies(craft, traj)
    rows = 2 if traj.loads is None else 3
    fig, ax = plt.subplots(rows, 3, figsize=(13, 3.5 * rows), constrained_layout=True)
    if traj.loads is not None:
        sea_row(fig, ax[2], t, traj.loads, sea, wind)
        ax = ax[:2]
    ax[0, 0].plot(eta[:, 1], eta[:, 0])
    ax[0, 0].plot(eta[0, 1], eta[0, 0], "o", label="start")
    if waypoints is not None:
        ax[0, 0].plot(waypoints[:, 1], waypoints[:, 0], "k--o", ms=3, lw=0.8, label="path")
    ax[0, 0].set(xlabel="y, east (m)", ylabel="x, north (m)", title="track in {n}")
    ax[0, 0].axis("equal")
    ax[0, 0].legend()
    ax[0, 1].plot(t, eta[:, 2])
    ax[0, 1].invert_yaxis()
    ax[0, 1].set(xlabel="t (s)", ylabel="z, down (m)", title="depth")
    for i, n in enumerate(("phi", "theta", "psi")):
        ax[0, 2].plot(t, np.degrees(eta[:, 3 + i]), label=n)
    ax[0, 2].set(xlabel="t (s)", ylabel="deg", title="attitude (zyx Euler)")
    ax[0, 2].legend()
    for i, n in enumerate(NU_NAMES[:3]):
        ax[1, 0].plot(t, nu[:, i], label=n)
    ax[1, 0].set(xlabel="t (s)", ylabel="m/s", title="linear velocity in {b}")
    ax[1, 0].legend()
    for i, n in enumerate(NU_NAMES[3:]):
        ax[1, 1].plot(t, np.degrees(nu[:, 3 + i]), label=n)
    ax[1, 1].set(xlabel="t (s)", ylabel="deg/s", title="angular velocity in {b}")
    ax[1, 1].legend()
    ax[1, 2].plot(t, T, label="kinetic")
    if craft.restoring is not None:
        ax[1, 2].plot(t, V - V[0], label="potential - V(0)")
        ax[1, 2].plot(t, T + V - V[0], label="total")
    ax[1, 2].set(xlabel="t (s)", ylabel="J", title="energy")
    ax[1, 2].legend()
    finish(fig, ax, title, path)
