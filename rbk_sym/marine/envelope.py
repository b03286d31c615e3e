"""The attainable set of a vessel's thrusters: the polar envelope DP engineers draw.

For a health mask and a yaw moment ``N`` (N m), the largest horizontal force (N, in {b}) the
thrusters hold in each direction ``theta`` (rad from x, the bow, towards y, starboard): the
largest ``F`` with ``[F cos theta, F sin theta, N]`` given with no residual. It is found with
the allocation's own model (:mod:`rbk_sym.marine.allocation_problem`: its lobes, polygons and
bounds) and QP (:func:`~rbk_sym.marine.allocation_qp.active_set`): per lobe combination, the
fraction ``lam`` of the thrusters' summed capacity is one more variable, the force
``T x - lam F d`` held to ``[0, 0, N]`` by the slack's weight, and ``-lam`` the cost (with
``1e-9 |x|^2``, so that the QP is strictly convex). The DP-capability plot is this envelope
set against the weather's force.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Collection
from dataclasses import dataclass

import numpy as np

from rbk_sym.marine.allocation import HELD, Allocator
from rbk_sym.marine.allocation_problem import Problem
from rbk_sym.marine.allocation_qp import active_set

__all__ = ["Envelope", "attainable", "envelope"]


def attainable(A: Allocator, tau: np.ndarray, failed: Collection[str] = ()) -> bool:
    """Whether the thrusters give ``tau`` (the allocation's DOFs) with no residual."""
    return A.held(A.allocate(tau, failed=failed))


@dataclass(frozen=True, kw_only=True)
class Envelope:
    """The largest force per direction: ``theta`` (rad), ``force`` (N), at ``yaw_moment``."""

    theta: np.ndarray
    force: np.ndarray
    yaw_moment: float
    failed: tuple[str, ...]


def _largest(P: Problem, top: float, d: np.ndarray) -> float:
    """The largest ``F`` (N) along ``d`` (in the DOFs) over every lobe combination."""
    best = 0.0
    W = P.L.weight
    for combo in itertools.product(*P.lobes):
        C, rhs, x0 = P.constraints(combo)
        nx = C.shape[1]
        T = np.c_[P.T, -top * d]
        H = np.eye(nx + 1) * 1e-9
        g = np.r_[np.zeros(nx), -1.0]
        Cl = np.vstack([np.c_[C, np.zeros(len(C))], np.r_[np.zeros(nx), -1.0]])
        x, _ = active_set(H, g, T, P.tau, P.sigma, Cl, np.r_[rhs, 0.0], np.r_[x0, 0.0])
        s = W * (P.tau - T @ x)
        if np.linalg.norm(s) <= HELD * max(float(np.linalg.norm(W * P.tau)), 1.0) + 1e-3:
            best = max(best, float(x[-1]) * top)
    return best


def envelope(
    A: Allocator,
    directions: int = 36,
    yaw_moment: float = 0.0,
    failed: Collection[str] = (),
    progress: Callable[[int, int], None] | None = None,
) -> Envelope:
    """The envelope at ``directions`` equally spaced directions (a 3-DOF allocator).

    ``force`` is 0 in every direction when the yaw moment alone is out of reach.
    ``progress(done, total)`` is called after each direction.
    """
    if A.layout.dofs != "3dof":
        raise ValueError("envelope: needs a 3-DOF allocator (X, Y, N)")
    if directions < 4:
        raise ValueError(f"directions: must be at least 4 (got {directions})")
    failed = tuple(failed)
    dead = A.failed_mask(failed)
    theta = 2 * np.pi * np.arange(directions) / directions
    top = float(A.layout.scale.sum())
    P = Problem(A.layout, A._w, np.array([0.0, 0.0, yaw_moment]), dead, None, None)
    force = np.zeros(directions)
    if attainable(A, np.array([0.0, 0.0, yaw_moment]), failed):
        for k, th in enumerate(theta):
            force[k] = _largest(P, top, np.array([np.cos(th), np.sin(th), 0.0]))
            if progress:
                progress(k + 1, directions)
    return Envelope(theta=theta, force=force, yaw_moment=yaw_moment, failed=failed)
