"""The closed-loop NMPC benchmark: one problem for every solver, so figures compare.

6-DOF, Euler kinematics, ``x = [eta; nu]`` (12), ``u = tau`` (6), the ``nmpc_benchmark``
vessel; ``|tau| <= 2000 N`` (forces) and ``5000 N m`` (moments); from rest at the origin to
``eta_ref = [10, 5, 0, 0, 0, pi/4]``; ``N = 20``, ``dt = 0.1 s``;
``Q = diag(1, 1, 1, 10, 10, 10, 1, 1, 1, 1, 1, 1)``, ``R = 1e-6 I``, ``P = 10 Q``; the plant is
the same model integrated with RK4 and 10 substeps per step.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from typing import Any, TextIO

import numpy as np

from rbk_sym.errors import NumericalError
from rbk_sym.marine.craft import MarineCraft
from rbk_sym.mpc.nmpc import NMPC, NMPCSettings, rk4_stage
from rbk_sym.mpc.ocp import wrap_angle
from rbk_sym.progress import Progress

__all__ = ["BENCHMARK", "ClosedLoop", "benchmark_settings", "run_closed_loop"]

#: Most closed-loop steps a run takes (ipopt needs about 0.1 s a step).
MAX_STEPS = 100_000
U_MAX = np.r_[2000.0, 2000.0, 2000.0, 5000.0, 5000.0, 5000.0]
Q_DIAG = np.r_[1.0, 1, 1, 10, 10, 10, 1, 1, 1, 1, 1, 1]
BENCHMARK: dict[str, Any] = {
    "x0": np.zeros(12),
    "reference": np.r_[10.0, 5.0, 0.0, 0.0, 0.0, np.pi / 4, np.zeros(6)],
    "steps": 50,
    "plant_substeps": 10,
}


def benchmark_settings(solver: str = "rti", **kw: Any) -> NMPCSettings:
    """The benchmark's horizon, weights and bounds for ``solver``."""
    base: dict[str, Any] = {
        "N": 20, "dt": 0.1, "Q": Q_DIAG, "R": 1e-6 * np.ones(6), "P": 10 * Q_DIAG,
        "u_min": -U_MAX, "u_max": U_MAX, "solver": solver,
    }  # fmt: skip
    base.update(kw)
    return NMPCSettings(**base)


@dataclass
class ClosedLoop:
    """What a closed-loop run did, step by step, and its figures."""

    solver: str
    t: np.ndarray
    X: np.ndarray
    U: np.ndarray
    solve_ms: np.ndarray
    iterations: np.ndarray
    reference: np.ndarray
    u_min: np.ndarray
    u_max: np.ndarray
    Q: np.ndarray
    R: np.ndarray
    #: The solver's status at each step, and whether it succeeded.
    statuses: tuple[str, ...] = ()
    successes: tuple[bool, ...] = ()

    @property
    def failed_steps(self) -> list[int]:
        """The steps (from 0) whose solve failed."""
        return [k for k, ok in enumerate(self.successes) if not ok]

    @property
    def closed_loop_cost(self) -> float:
        """``sum_k (x_k - r)' Q (x_k - r) + u_k' R u_k`` over the applied steps."""
        e = self.X[:-1] - self.reference
        return float(
            np.einsum("ki,ij,kj->", e, self.Q, e) + np.einsum("ki,ij,kj->", self.U, self.R, self.U)
        )

    def figures(self) -> dict[str, Any]:
        """The run's figures: solve times, iterations, cost, final errors, bound violation."""
        after_first = self.solve_ms[1:] if len(self.solve_ms) > 1 else self.solve_ms
        viol = np.maximum(self.U - self.u_max, self.u_min - self.U).max(initial=0.0)
        xf = self.X[-1]
        return {
            "solver": self.solver,
            "steps": len(self.U),
            "solve_ms": {"median": float(np.median(self.solve_ms)), "max": float(self.solve_ms.max()),
                         "max_after_first": float(after_first.max())},
            "iterations": {"median": float(np.median(self.iterations)), "max": int(self.iterations.max())},
            "closed_loop_cost": self.closed_loop_cost,
            "final_position_error": float(np.linalg.norm(xf[:3] - self.reference[:3])),
            "final_heading_error_deg": float(np.degrees(abs(wrap_angle(float(xf[5] - self.reference[5]))))),
            "max_bound_violation": float(max(viol, 0.0)),
            "status_counts": dict(Counter(self.statuses)),
            "failed_steps": len(self.failed_steps),
        }  # fmt: skip


def run_closed_loop(
    craft: MarineCraft,
    solver: str = "rti",
    steps: int = BENCHMARK["steps"],
    settings: NMPCSettings | None = None,
    progress: TextIO | None = None,
) -> ClosedLoop:
    """Run the benchmark closed loop with ``solver`` for ``steps`` steps."""
    if not 1 <= steps <= MAX_STEPS:
        raise ValueError(f"steps: must be from 1 to {MAX_STEPS} (got {steps})")
    s = settings or benchmark_settings(solver)
    ss = craft.state_space("SX")
    ctrl = NMPC(ss, s)
    plant = rk4_stage(ss, s.dt / BENCHMARK["plant_substeps"])
    x = np.array(BENCHMARK["x0"], dtype=float)
    r = BENCHMARK["reference"]
    X, U, T, It, St, Ok = [x], [], [], [], [], []
    bar = Progress(progress)
    for k in range(steps):
        u, info = ctrl.solve(x, r)
        for _ in range(BENCHMARK["plant_substeps"]):
            x = np.asarray(plant(x, u, ctrl.ocp.theta0)).ravel()
        if not np.all(np.isfinite(x)):
            bar.done()  # the error starts a line of its own
            raise NumericalError(
                f"the closed loop diverged at step {k + 1} of {steps}: the plant state is not "
                f"finite ({solver} status {info.status!r}); the benchmark's bounds and "
                "weights do not suit this vessel"
            )
        X.append(x)
        U.append(u)
        T.append(info.solve_ms)
        It.append(info.iterations)
        St.append(info.status)
        Ok.append(info.success)
        bar.update(f"{solver}: step {k + 1}/{steps}, {info.solve_ms:.2f} ms")
    bar.done()
    o = ctrl.ocp
    return ClosedLoop(solver, np.arange(steps + 1) * s.dt, np.array(X), np.array(U), np.array(T),
                      np.array(It), r, o.u_lo, o.u_hi, o.Q, o.R, tuple(St), tuple(Ok))  # fmt: skip
