"""Constrained thrust allocation: thrusts and azimuth angles for a demanded force.

MSS ``SIMosv.m``'s ``optimalAlloc`` (Fossen 2021, Section 11.2.3) with its cost and weights:
the demanded ``tau`` (N, N m in {b}; the DOFs X, Y, N or all six) is met by the thrust
fractions ``u`` (``u_i = f_i / F_i``, ``F_i`` the thruster's largest thrust) and the azimuths'
angles ``alpha`` (rad) minimizing::

    J = w1 |u|^2 + w2 |W s|^2 + w3 |alpha - alpha_prev|^2 + w4 |u - u_prev|^2
    s = tau - T(alpha) K u          (the slack: the force the thrusters could not give)

within the thrust bounds and rates, the angle limits and rates and outside each azimuth's
forbidden sectors. ``W`` weighs forces by 1 and moments by ``1 / moment_arm``; MSS weighs a
N m as a N (``moment_arm = 1``); the default, the thrusters' largest lever arm, makes a yaw
moment count as the force at that arm would. With ``w2 = 100`` against thrust fractions the
slack is the first goal: a demand inside the attainable set is met to rounding.

Solved in each azimuth's force components ``F_j [x_j, y_j] = u_j F_j [cos, sin](alpha_j)``,
where ``tau`` is linear: the forces of one sign of thrust over at most 120 deg of angles (a
lobe) are a convex sector, its arc the inscribed polygon of 64 sides a turn (at most 0.12 %
of a thrust short of the disc). Each combination of the azimuths' lobes is a convex QP
(:func:`rbk_sym.marine.allocation_qp.active_set`), and the least cost of all is the
allocation:

- a cold start (no ``previous``, or no ``dt``): the lobes of every allowed angle; the least
  residual over them is the global one, which a test holds to an exact LP's;
- from the last step (``previous`` and ``dt``): the lobes within the window the rates leave
  (the angles within ``alpha_rate dt``, the thrust within ``thrust_rate dt``: the lower bound
  along the last direction), the changes' costs taken at the last solution (``du`` the force
  along the last direction, ``dalpha`` across it over the last thrust): one SQP step on the
  linearized angles, as a controller runs it each sample.

A failed thruster (``failed``) gives no thrust; the others redistribute the demand and the
residual says what they could not give.
"""

from __future__ import annotations

import itertools
from collections.abc import Collection
from dataclasses import dataclass

import numpy as np

from rbk_sym.marine.actuators import Actuators
from rbk_sym.marine.allocation_layout import DOF_INDEX, AllocationDofs, AllocationLayout
from rbk_sym.marine.allocation_problem import Problem

__all__ = ["HELD", "Allocation", "AllocationWeights", "Allocator"]

#: A demand is held when its weighted residual is at most this fraction of it (or of 1 N)
HELD = 1e-7


@dataclass(frozen=True, kw_only=True)
class AllocationWeights:
    """MSS ``optimalAlloc``'s weights (its values the defaults)."""

    #: w1: on the squared thrust fractions
    thrust: float = 1.0
    #: w2: on the squared weighted slack (per N^2)
    slack: float = 100.0
    #: w3: on the squared change of the angles (per rad^2), with a previous solution
    angle_change: float = 1.0
    #: w4: on the squared change of the thrust fractions, with a previous solution
    thrust_change: float = 0.1

    def vector(self) -> np.ndarray:
        """``[w1, w2, w3, w4]``, checked: w1 and w2 > 0, w3 and w4 >= 0, all finite."""
        w = np.array([self.thrust, self.slack, self.angle_change, self.thrust_change])
        if not np.all(np.isfinite(w)) or w[0] <= 0 or w[1] <= 0 or np.any(w[2:] < 0):
            raise ValueError("weights: thrust and slack must be > 0, the changes' >= 0, finite")
        return w


@dataclass(frozen=True, kw_only=True)
class Allocation:
    """One allocation's result (SI; angles in rad)."""

    #: The vessel's inputs in its order: each thruster's thrust (N), an azimuth's angle after it
    u: np.ndarray
    #: The demand and the force the inputs give, in the allocation's DOFs
    demand: np.ndarray
    tau: np.ndarray
    #: ``demand - tau``: what the thrusters could not give
    residual: np.ndarray
    #: MSS's cost ``J`` at the solution, the QPs' working-set changes and the QPs solved
    cost: float
    iterations: int
    pieces: int
    #: The variables ``[u fractions, alpha]``: what the next step starts from
    z: np.ndarray


class Allocator:
    """Thrust allocation over a vessel's thrusters (see the module's text)."""

    def __init__(
        self,
        actuators: Actuators,
        dofs: AllocationDofs = "3dof",
        weights: AllocationWeights | None = None,
        moment_arm: float | None = None,
    ) -> None:
        self.actuators = actuators
        self.layout = AllocationLayout.of(actuators, dofs, moment_arm)
        self.weights = weights or AllocationWeights()
        self._w = self.weights.vector()

    def held(self, r: Allocation) -> bool:
        """Whether the allocation ``r`` gives its demand: weighted residual within ``HELD``."""
        W = self.layout.weight
        size = float(np.linalg.norm(W * r.demand))
        return bool(float(np.linalg.norm(W * r.residual)) <= HELD * max(size, 1.0))

    def failed_mask(self, failed: Collection[str]) -> np.ndarray:
        """True for each thruster named in ``failed`` (``ValueError`` for an unknown name)."""
        names = self.layout.names
        for f in failed:
            if f not in names:
                raise ValueError(f"failed: no thruster {f!r} (the vessel's: {', '.join(names)})")
        return np.array([n in failed for n in names])

    def allocate(
        self,
        tau: np.ndarray,
        *,
        failed: Collection[str] = (),
        previous: Allocation | None = None,
        dt: float | None = None,
    ) -> Allocation:
        """The inputs for the demand ``tau`` (the allocation's DOFs, or all six).

        ``previous`` and ``dt`` (s): from the last step, within the rates; without ``dt`` the
        previous solution only weighs the changes.
        """
        L, m = self.layout, len(DOF_INDEX[self.layout.dofs])
        t = np.asarray(tau, dtype=float).reshape(-1)
        if t.size == 6 and m != 6:
            t = t[list(DOF_INDEX[L.dofs])]
        if t.shape != (m,) or not np.all(np.isfinite(t)):
            raise ValueError(f"tau: must be {m} finite numbers ({L.dofs}) or all six")
        if dt is not None and not (np.isfinite(dt) and dt > 0):
            raise ValueError(f"dt: must be a finite number > 0 (got {dt!r})")
        dead = self.failed_mask(failed)
        prev = None if previous is None else np.asarray(previous.z, dtype=float)
        if prev is not None and prev.shape != (L.n_z,):
            raise ValueError(f"previous: not an allocation of these {L.n} thrusters")
        P = Problem(L, self._w, t, dead, prev, dt if prev is not None else None)
        best: tuple[np.ndarray, float] | None = None
        total = count = 0
        for combo in itertools.product(*P.lobes):
            z, its = P.solve(combo)
            total, count = total + its, count + 1
            cost = P.merit(z)
            if best is None or cost < best[1]:
                best = (z, cost)
        assert best is not None
        return self._result(t, best[0], best[1], total, count)

    def _result(
        self, demand: np.ndarray, z: np.ndarray, cost: float, iterations: int, pieces: int
    ) -> Allocation:
        L = self.layout
        u: list[float] = []
        for i in range(L.n):
            u.append(float(z[i] * L.scale[i]))
            if i in L.azimuth:
                u.append(float(z[L.n + L.azimuth.index(i)]))
        B, _ = L.columns(z[L.n :])
        tau = B @ z[: L.n]
        return Allocation(u=np.array(u), demand=demand, tau=tau, residual=demand - tau,
                          cost=cost, iterations=iterations, pieces=pieces, z=z.copy())  # fmt: skip
