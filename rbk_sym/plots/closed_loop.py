"""Plot of a closed-loop NMPC run: track, position, attitude, velocities and inputs with bounds.

Works for every model (3-, 4- or 6-DOF, tau or actuator inputs): states are found by name.
Angles in degrees, the heading unwrapped (a turn through +-180 deg is drawn as one curve).
Station keeping draws the 95% position footprint; at sea a third row shows the spectrum, the
wave elevation and the loads the plant met (:func:`~rbk_sym.plots.sea.sea_row`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from rbk_sym.marine.kinematics import ssa
from rbk_sym.marine.sea import loads_along, loads_function
from rbk_sym.mpc.closed_loop import ClosedLoop
from rbk_sym.names import ETA_NAMES, NU_NAMES
from rbk_sym.plots.common import finish, pyplot
from rbk_sym.plots.sea import sea_row

__all__ = ["plot_closed_loop"]

_ANGLES = ETA_NAMES[3:]


def _positions(a: Any, run: ClosedLoop) -> None:
    """The track in {n} on axes ``a``: estimate, reference, path and footprint where there."""
    t, X, Rf, n = run.t, run.X, run.reference, run.state_names
    ix, iy = n.index("x"), n.index("y")
    a.plot(X[:, iy], X[:, ix], label="track")
    if run.X_hat is not None:  # what the controller saw
        a.plot(run.X_hat[:, iy], run.X_hat[:, ix], "--", lw=0.9,
                      label=f"{run.estimator.upper()} estimate")  # fmt: skip
    if run.is_referenced("x") or run.is_referenced("y"):
        a.plot(Rf[:, iy], Rf[:, ix], ":", label="reference")
    if run.path_points is not None:  # the legs to follow
        a.plot(*run.path_points[:, 1::-1].T, "k--o", ms=3, lw=0.8, label="path")
    footprint = run.footprint()
    held = np.ptp(Rf[len(t) // 2 :][:, [ix, iy]], axis=0).max() < 1e-9  # station keeping
    if footprint is not None and held:  # about the position held in the run's second half
        q = np.linspace(0, 2 * np.pi, 100)
        a.plot(Rf[-1, iy] + footprint * np.sin(q), Rf[-1, ix] + footprint * np.cos(q),
                      "--", lw=0.8, label=f"95% footprint {footprint:.2f} m")  # fmt: skip


def plot_closed_loop(path: str | Path, run: ClosedLoop, title: str) -> None:
    """Plot the closed loop's states, references, inputs and bounds to a PNG at ``path``.

    A reference is drawn only for the states the scenario references (``run.referenced``).
    """
    plt = pyplot()
    t, X, U, Rf, n = run.t, run.X, run.U, run.reference, run.state_names
    at_sea = run.sea is not None or run.wind is not None
    fig, ax = plt.subplots(3 if at_sea else 2, 3, figsize=(13, 10.5 if at_sea else 7),
                           constrained_layout=True)  # fmt: skip
    if at_sea:
        sea_row(
            fig,
            ax[2],
            t,
            loads_along(loads_function(n, run.sea, run.wind), t, X),
            run.sea,
            run.wind,
        )
        ax = ax[:2]
    _positions(ax[0, 0], run)
    ax[0, 0].set(xlabel="y, east (m)", ylabel="x, north (m)", title="position in {n}")
    ax[0, 0].axis("equal")
    ax[0, 0].legend()
    for j, pname in enumerate(k for k in ("x", "y", "z") if k in n):
        i = n.index(pname)
        ax[0, 1].plot(t, X[:, i], label=pname, color=f"C{j}")
        if run.is_referenced(pname):
            ax[0, 1].plot(t, Rf[:, i], ":", color=f"C{j}")
    ax[0, 1].set(xlabel="t (s)", ylabel="m", title="position, reference dotted")
    ax[0, 1].legend()
    for j, aname in enumerate(k for k in _ANGLES if k in n):
        i = n.index(aname)
        ax[0, 2].plot(t, np.degrees(np.unwrap(X[:, i])), label=aname, color=f"C{j}")
        if run.is_referenced(aname):
            ax[0, 2].plot(t, np.degrees(np.unwrap(Rf[:, i])), ":", color=f"C{j}")
    ax[0, 2].set(xlabel="t (s)", ylabel="deg", title="attitude (unwrapped), reference dotted")
    ax[0, 2].legend()
    vel = [k for k in NU_NAMES if k in n]
    for j, vname in enumerate(vel):
        ax[1, 0].plot(t, X[:, n.index(vname)], label=vname, color=f"C{j}")
        if run.is_referenced(vname):
            ax[1, 0].plot(t, Rf[:, n.index(vname)], ":", color=f"C{j}")
    ax[1, 0].set(
        xlabel="t (s)",
        ylabel="m/s (u, v, w), rad/s (p, q, r)",
        title="velocities, reference dotted",
    )
    ax[1, 0].legend(ncol=2)
    tu = t[:-1]
    names = run.input_names or tuple(f"u{i}" for i in range(U.shape[1]))
    groups = _input_groups(names)
    for a, (label, unit, idx) in zip((ax[1, 1], ax[1, 2]), groups, strict=False):
        for j, i in enumerate(idx):
            scale = np.degrees(1.0) if unit == "deg" else 1.0
            a.step(tu, U[:, i] * scale, where="post", label=names[i], color=f"C{j}")
            for b in (run.u_min[i], run.u_max[i]):
                if np.isfinite(b):
                    a.axhline(b * scale, color=f"C{j}", ls="--", lw=0.7)
        a.set(xlabel="t (s)", ylabel=unit, title=f"{label}, bounds dashed")
        a.legend(fontsize="small", ncol=2)
    free = list((ax[1, 1], ax[1, 2])[len(groups) :])
    if run.X_hat is not None and free:  # the estimator's errors in the panel left free
        a = free.pop(0)
        E = run.X_hat - X
        a.plot(t, np.hypot(E[:, n.index("x")], E[:, n.index("y")]), label="position (m)")
        if "psi" in n:
            e = ssa(E[:, n.index("psi")])
            a.plot(t, np.degrees(np.abs(e)), label="heading (deg)")
        a.set(xlabel="t (s)", title=f"{run.estimator.upper()} estimate's errors")
        a.legend(fontsize="small")
    for a in free:
        a.axis("off")
    finish(fig, ax, title, path)


def _input_groups(names: tuple[str, ...]) -> list[tuple[str, str, list[int]]]:
    """Inputs by unit.

    Forces (N), moments (N m), thrusts (N), azimuth angles (deg), fin angles (deg), shaft
    speeds (rev/s).
    """
    forces = [i for i, k in enumerate(names) if k in ("X", "Y", "Z")]
    moments = [i for i, k in enumerate(names) if k in ("K", "M", "N")]
    thrusts = [i for i, k in enumerate(names) if k.endswith(".thrust")]
    angles = [i for i, k in enumerate(names) if k.endswith(".alpha")]
    fins = [i for i, k in enumerate(names) if k.endswith(".delta")]
    shafts = [i for i, k in enumerate(names) if k.endswith(".n")]
    out = [("forces", "N", forces), ("moments", "N m", moments), ("thrusts", "N", thrusts),
           ("azimuth angles", "deg", angles), ("fin angles", "deg", fins),
           ("shaft speeds", "rev/s", shafts)]  # fmt: skip
    return [g for g in out if g[2]]
