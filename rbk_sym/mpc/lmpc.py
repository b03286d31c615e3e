"""Linear MPC for speed and heading around the forward speed U (a QP per step, CasADi conic).

The 3-DOF model (surge, sway, yaw) of the vessel is linearized about the trim
``x_0 = [0, 0, 0, U, 0, 0]`` with the trim thrust ``tau_0`` that holds ``nu_dot = 0``;
``psi, u, v, r`` do not depend on the position, so the controller state is
``s = [psi, u - U, v, r]`` and the input ``du = tau - tau_0`` (X, Y, N). The continuous model
is discretized exactly (zero-order hold) at ``dt`` and condensed over the horizon.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any, Literal

import casadi as ca
import numpy as np

from rbk_sym.marine.craft import MarineCraft
from rbk_sym.marine.linearize import linearize
from rbk_sym.mpc.bounds import bound_vectors, weight_matrix
from rbk_sym.mpc.settings import DEFAULTS
from rbk_sym.mpc.solvers import SolveInfo
from rbk_sym.rigid.linear import zoh

__all__ = ["LinearMPC"]

_IDX = [2, 3, 4, 5]  # psi, u, v, r in the 3-DOF state [x, y, psi, u, v, r]


@dataclass(frozen=True)
class _Lin:
    A: np.ndarray
    B: np.ndarray
    Ad: np.ndarray
    Bd: np.ndarray


class LinearMPC:
    """Speed and heading control around ``U``: ``solve(x3, reference) -> (tau3, info)``.

    ``x3`` and ``reference`` are 3-DOF states ``[x, y, psi, u, v, r]`` (the position is
    ignored); ``Q`` weighs ``[psi, u, v, r]``, ``R`` the deviation of ``[X, Y, N]`` from trim.
    """

    def __init__(
        self,
        craft: MarineCraft,
        U: float,
        *,
        N: int = DEFAULTS.N,
        dt: float = DEFAULTS.dt,
        Q: Any = (10.0, 1.0, 1.0, 1.0),
        R: Any = (DEFAULTS.R_scale,) * 3,
        u_min: Any = None,
        u_max: Any = None,
        solver: Literal["osqp", "qpoases", "qrqp"] = "osqp",
    ) -> None:
        if not (isinstance(N, int) and N >= 1):
            raise ValueError(f"N: must be an integer >= 1 (got {N!r})")
        if not (np.isfinite(dt) and dt > 0):
            raise ValueError(f"dt: must be finite and > 0 (got {dt!r})")
        lin = linearize(craft, U, "3dof")  # the full craft's 3-DOF model about its trim
        self.x_trim, self.tau_trim = lin.x0, lin.u0
        A = lin.A[np.ix_(_IDX, _IDX)]
        B = lin.B[_IDX, :]
        Ad, Bd = zoh(A, B, dt)
        self.lin = _Lin(A, B, Ad, Bd)
        ns, nu = 4, 3
        self.Q = weight_matrix(np.asarray(Q, dtype=float), ns, "Q", np.eye(ns))
        self.R = weight_matrix(np.asarray(R, dtype=float), nu, "R", np.eye(nu))
        lo, hi = bound_vectors(u_min, u_max, nu, "u")
        self.N, self.dt = N, dt
        # Condensed prediction: S = Phi s0 + Gamma dU.
        Phi = np.vstack([np.linalg.matrix_power(Ad, k + 1) for k in range(N)])
        Gam = np.zeros((N * ns, N * nu))
        for k in range(N):
            for j in range(k + 1):
                Gam[k * ns : (k + 1) * ns, j * nu : (j + 1) * nu] = (
                    np.linalg.matrix_power(Ad, k - j) @ Bd
                )
        Qb = np.kron(np.eye(N), self.Q)
        Rb = np.kron(np.eye(N), self.R)
        self._Phi, self._Gam, self._Qb = Phi, Gam, Qb
        self.H = 2 * (Gam.T @ Qb @ Gam + Rb)
        self.H = (self.H + self.H.T) / 2
        self._lb = np.tile(lo - self.tau_trim, N)
        self._ub = np.tile(hi - self.tau_trim, N)
        opts: dict[str, Any] = {"error_on_fail": False}
        if solver == "osqp":
            opts["osqp"] = {
                "verbose": False,
                "eps_abs": 1e-10,
                "eps_rel": 1e-10,
                "polish": False,
                "max_iter": 20000,
            }
        self.solver = ca.conic(
            "lmpc", solver, {"h": ca.DM(self.H).sparsity(), "a": ca.Sparsity(0, N * nu)}, opts
        )

    def solve(self, x3: Any, reference: Any) -> tuple[np.ndarray, SolveInfo]:
        """``[X, Y, N]`` to apply now (N, N m)."""
        x3 = np.asarray(x3, dtype=float).reshape(-1)
        r = np.asarray(reference, dtype=float).reshape(-1)
        if x3.shape != (6,) or r.shape != (6,):
            raise ValueError("x3 and reference: must be 3-DOF states [x, y, psi, u, v, r]")
        s0 = (x3 - self.x_trim)[_IDX]
        sr = (r - self.x_trim)[_IDX]
        g = 2 * self._Gam.T @ self._Qb @ (self._Phi @ s0 - np.tile(sr, self.N))
        t0 = time.perf_counter()
        sol = self.solver(h=self.H, g=g, lbx=self._lb, ubx=self._ub)
        ms = 1e3 * (time.perf_counter() - t0)
        st = self.solver.stats()
        du = np.asarray(sol["x"]).ravel()
        info = SolveInfo(
            ms,
            int(st.get("iter_count", 0) or 0),
            str(st.get("return_status", "")),
            float(sol["cost"]),
            bool(st.get("success", True)),
        )
        return self.tau_trim + du[:3], info
