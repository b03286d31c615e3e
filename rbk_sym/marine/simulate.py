"""Simulation of the marine-craft model with CasADi's integrators.

Default: CVODES (variable-order, variable-step BDF with Newton iterations, from SUNDIALS) with
relative tolerance 1e-10 and absolute tolerance 1e-12, output on a fixed grid of step ``dt``.
Stiff restoring and damping terms are handled without a step-size search by hand; ``"rk"``
(CasADi's fixed-step RK4 between grid points) is available for comparison.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TextIO

import casadi as ca
import numpy as np

from rbk_sym.marine.craft import MarineCraft, StateSpace, embed_reduced
from rbk_sym.marine.kinematics import SINGULAR_COS, Rquat, Rzyx
from rbk_sym.progress import Progress

__all__ = ["Trajectory", "energies", "momentum_ned", "simulate"]


@dataclass(frozen=True)
class Trajectory:
    """States ``X[k]`` at times ``t[k]`` (rows), with the model that produced them."""

    t: np.ndarray
    X: np.ndarray
    model: StateSpace
    integrator: str

    @property
    def names(self) -> tuple[str, ...]:
        """Names of the states, in order."""
        return self.model.state_names


def simulate(
    craft: MarineCraft,
    x0: np.ndarray,
    tau: np.ndarray,
    T: float,
    dt: float,
    *,
    attitude: str = "euler",
    dofs: str = "6dof",
    integrator: str = "cvodes",
    rtol: float = 1e-10,
    atol: float = 1e-12,
    progress: TextIO | None = None,
) -> Trajectory:
    """Integrate ``x_dot = f(x, tau)`` from ``x0`` under a constant ``tau`` for ``T`` seconds."""
    if not (np.isfinite(T) and T > 0):
        raise ValueError(f"T: must be finite and > 0 s (got {T!r})")
    if not (np.isfinite(dt) and 0 < dt <= T):
        raise ValueError(f"dt: must be > 0 and <= T (got {dt!r})")
    ss = craft.state_space("SX", attitude=attitude, dofs=dofs)  # type: ignore[arg-type]
    x0 = np.asarray(x0, dtype=float)
    tau = np.asarray(tau, dtype=float)
    if x0.shape != (ss.nx,):
        raise ValueError(f"x0: must have {ss.nx} entries for this model (got {x0.size})")
    if tau.shape != (ss.n_u,):
        raise ValueError(f"tau: must have {ss.n_u} entries for this model (got {tau.size})")
    n = round(T / dt)
    grid = np.linspace(0.0, n * dt, n + 1)
    x, u = ca.SX.sym("x", ss.nx), ca.SX.sym("u", ss.n_u)
    dae = {"x": x, "p": u, "ode": ss.f(x, u)}
    if integrator == "cvodes":
        opts = {"abstol": atol, "reltol": rtol, "max_num_steps": 100000}
    elif integrator == "rk":
        opts = {"number_of_finite_elements": 10}
    else:
        raise ValueError(f"integrator: must be 'cvodes' or 'rk' (got {integrator!r})")
    chunk = max(1, n // 20)
    X = [x0]
    xk = x0
    bar = Progress(progress)
    for start in range(0, n, chunk):
        stop = min(n, start + chunk)
        F = ca.integrator("F", integrator, dae, grid[start], grid[start + 1 : stop + 1], opts)
        out = np.array(F(x0=xk, p=tau)["xf"]).T
        X.extend(out)
        xk = out[-1]
        euler6 = attitude == "euler" and dofs == "6dof"
        if euler6 and np.any(np.abs(np.cos(out[:, 4])) < SINGULAR_COS * 1e3):
            raise ValueError(
                "theta reached +-90 deg: the Euler-angle model is singular there; "
                "use --attitude quaternion"
            )
        if not np.all(np.isfinite(out)):
            raise ValueError(f"the integration diverged near t = {grid[stop]:.6g} s")
        bar.update(f"simulating: t = {grid[stop]:.2f} / {grid[-1]:.2f} s")
    bar.done()
    return Trajectory(grid, np.array(X), ss, integrator)


def _pos_R(traj: Trajectory, k: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    x = traj.X[k]
    if traj.model.dofs != "6dof":
        eta, nu = embed_reduced(x, traj.model.dofs)
        return eta[:3], np.asarray(Rzyx(eta[3], eta[4], eta[5])), nu
    if traj.model.attitude == "quaternion":
        q = x[3:7] / np.linalg.norm(x[3:7])
        return x[:3], np.asarray(Rquat(q)), x[7:13]
    return x[:3], np.asarray(Rzyx(x[3], x[4], x[5])), x[6:12]


def energies(craft: MarineCraft, traj: Trajectory) -> tuple[np.ndarray, np.ndarray]:
    """Kinetic ``1/2 nu^T M nu`` and potential energy (J) at every sample."""
    T, V = [], []
    for k in range(len(traj.t)):
        pos, R, nu = _pos_R(traj, k)
        T.append(craft.kinetic_energy(nu))
        V.append(craft.potential_energy(pos, R))
    return np.array(T), np.array(V)


def momentum_ned(craft: MarineCraft, traj: Trajectory) -> np.ndarray:
    """Linear momentum of body and added fluid in {n}: ``R (M11 nu1 + M12 nu2)`` (kg m/s)."""
    M = craft.M()
    out = []
    for k in range(len(traj.t)):
        _, R, nu = _pos_R(traj, k)
        out.append(R @ (M[:3, :] @ nu))
    return np.array(out)
