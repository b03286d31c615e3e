"""Plot of a closed-loop NMPC run: position, attitude, velocities and inputs with bounds."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from rbk_sym.io.plotting import finish, pyplot
from rbk_sym.mpc.closed_loop import ClosedLoop
from rbk_sym.names import NU_NAMES, TAU_NAMES

__all__ = ["plot_closed_loop"]


def plot_closed_loop(path: str | Path, run: ClosedLoop, title: str) -> None:
    """Plot the closed loop's states, references, inputs and bounds to a PNG at ``path``."""
    plt = pyplot()
    t, X, U, r = run.t, run.X, run.U, run.reference
    fig, ax = plt.subplots(2, 3, figsize=(13, 7), constrained_layout=True)
    ax[0, 0].plot(X[:, 1], X[:, 0], label="track")
    ax[0, 0].plot(r[1], r[0], "x", ms=10, label="target")
    ax[0, 0].set(xlabel="y, east (m)", ylabel="x, north (m)", title="position in {n}")
    ax[0, 0].axis("equal")
    ax[0, 0].legend()
    for i, n in enumerate(("x", "y", "z")):
        ax[0, 1].plot(t, X[:, i], label=n)
        ax[0, 1].axhline(r[i], ls=":", color=f"C{i}")
    ax[0, 1].set(xlabel="t (s)", ylabel="m", title="position vs reference (dotted)")
    ax[0, 1].legend()
    for i, n in enumerate(("phi", "theta", "psi")):
        ax[0, 2].plot(t, np.degrees(X[:, 3 + i]), label=n)
        ax[0, 2].axhline(np.degrees(r[3 + i]), ls=":", color=f"C{i}")
    ax[0, 2].set(xlabel="t (s)", ylabel="deg", title="attitude")
    ax[0, 2].legend()
    for i, n in enumerate(NU_NAMES):
        ax[1, 0].plot(t, X[:, 6 + i], label=n)
    ax[1, 0].set(xlabel="t (s)", ylabel="m/s, rad/s", title="velocities")
    ax[1, 0].legend(ncol=2)
    tu = t[:-1]
    for i, n in enumerate(TAU_NAMES[:3]):
        ax[1, 1].step(tu, U[:, i], where="post", label=n)
    ax[1, 1].axhline(run.u_max[0], color="k", ls="--", lw=0.8, label="bounds")
    ax[1, 1].axhline(run.u_min[0], color="k", ls="--", lw=0.8)
    ax[1, 1].set(xlabel="t (s)", ylabel="N", title="forces")
    ax[1, 1].legend()
    for i, n in enumerate(("K", "M", "N")):
        ax[1, 2].step(tu, U[:, 3 + i], where="post", label=n)
    ax[1, 2].axhline(run.u_max[3], color="k", ls="--", lw=0.8, label="bounds")
    ax[1, 2].axhline(run.u_min[3], color="k", ls="--", lw=0.8)
    ax[1, 2].set(xlabel="t (s)", ylabel="N m", title="moments")
    ax[1, 2].legend()
    finish(fig, ax, title, path)
