"""A tau-level controller followed by the thrust allocation, in the closed loop.

A scenario's ``[allocation]`` (with ``inputs = "tau"``, 3 DOF): each step the controller's
``tau = [X, Y, N]`` is allocated over the vessel's thrusters
(:class:`~rbk_sym.marine.allocation.Allocator`, from the last step's solution within the
rates), and the plant gets the force the thrusters give. The thrusters in ``failed`` stop at
``fail_at`` (s); the controller is not told. The run reports the position footprint before
and after the failure and what the thrusters could not give.

Format::

    [allocation]
    failed = ["bow_tunnel_1"]     # thrusters that fail (default none)
    fail_at = 300.0               # s, when (default 0)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from rbk_sym.marine.allocation import Allocation, Allocator
from rbk_sym.marine.vessel import Vessel

__all__ = ["AllocationLoop", "AllocationSpec", "parse_allocation"]


@dataclass(frozen=True, kw_only=True)
class AllocationSpec:
    """A scenario's ``[allocation]``: which thrusters fail, and when (s)."""

    failed: tuple[str, ...] = ()
    fail_at: float = 0.0


def parse_allocation(t: Any) -> AllocationSpec:
    """The ``[allocation]`` table, checked (``ValueError`` naming the key)."""
    if not isinstance(t, dict):
        raise ValueError("allocation: must be a table")
    extra = sorted(set(t) - {"failed", "fail_at"})
    if extra:
        raise ValueError(f"allocation.{extra[0]}: unknown key (failed, fail_at)")
    failed = t.get("failed", [])
    if not isinstance(failed, list) or not all(isinstance(f, str) for f in failed):
        raise ValueError("allocation.failed: must be an array of thruster names")
    at = t.get("fail_at", 0.0)
    if isinstance(at, bool) or not isinstance(at, int | float) or not 0 <= at < 1e7:
        raise ValueError(f"allocation.fail_at: must be a time in [0, 1e7) s (got {at!r})")
    return AllocationSpec(failed=tuple(failed), fail_at=float(at))


class AllocationLoop:
    """The allocation between the controller and the plant, step by step."""

    def __init__(self, spec: AllocationSpec, vessel: Vessel, dt: float) -> None:
        if vessel.actuators is None:
            raise ValueError(f"allocation: vessel {vessel.name!r} has no [[actuators]] section")
        self.spec, self.dt = spec, dt
        self.A = Allocator(vessel.actuators, "3dof")
        try:
            self.A.failed_mask(spec.failed)
        except ValueError as e:
            raise ValueError(f"allocation.{e}") from None
        self._last: Allocation | None = None
        self.residuals: list[np.ndarray] = []

    def force(self, t: float, tau: np.ndarray) -> np.ndarray:
        """The force ``[X, Y, N]`` the thrusters give for the command ``tau`` at time ``t``."""
        failed = self.spec.failed if t >= self.spec.fail_at else ()
        r = self.A.allocate(tau, failed=failed, previous=self._last,
                            dt=None if self._last is None else self.dt)  # fmt: skip
        self._last = r
        self.residuals.append(r.residual)
        return r.tau

    def attach(self, run: Any) -> Any:
        """``run`` (a :class:`~rbk_sym.mpc.closed_loop.ClosedLoop`) with the figures."""
        n, e = run.state_names, run.errors()
        run.allocation = self.figures(run.t, np.hypot(e[:, n.index("x")], e[:, n.index("y")]))
        return run

    def figures(self, t: np.ndarray, error: np.ndarray) -> dict[str, Any]:
        """The footprints before and after the failure, and the largest residuals.

        A footprint: the 95th percentile of the horizontal position error (m), before the
        failure over the second half of the time before it.
        """
        at = self.spec.fail_at
        before = error[(t >= at / 2) & (t < at)]
        after = error[t >= at]
        res = np.abs(np.array(self.residuals)) if self.residuals else np.zeros((1, 3))

        def p95(e: np.ndarray) -> float | None:
            return float(np.percentile(e, 95)) if e.size else None

        return {
            "failed": list(self.spec.failed), "fail_at": at,
            "footprint_before_m": p95(before), "footprint_after_m": p95(after),
            "max_position_error_after_m": float(after.max()) if after.size else None,
            "max_residual": dict(zip(("X", "Y", "N"), map(float, res.max(axis=0)), strict=True)),
            "input_names": list(self.A.actuators.input_names),
        }  # fmt: skip
