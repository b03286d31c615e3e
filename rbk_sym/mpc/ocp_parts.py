"""The parts an :class:`~rbk_sym.mpc.ocp.Ocp` is composed of, as acados composes its OCP.

:class:`OcpDims` (sizes and index sets, per stage, computed once), :class:`OcpModel` (the
model and its RK4 interval), :class:`OcpCost` (weights and the stage residual),
:class:`OcpConstraints` (bounds and constraint rows) and :class:`OcpNlp` (the whole NLP).
Solvers and code generators read the sizes of a stage only from :class:`OcpDims`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

from rbk_sym.marine.state_space import StateSpace

__all__ = ["OcpConstraints", "OcpCost", "OcpDims", "OcpModel", "OcpNlp"]


@dataclass(kw_only=True, frozen=True)
class OcpDims:
    """Sizes of the OCP and its stages.

    ``nx`` states, ``n_u`` inputs, ``n_s`` slacks, ``nz`` shooting states (``x``, or
    ``[x; u_prev]``), ``n_p`` online parameters, ``n_rate`` rate rows, ``ng`` constraint rows of
    a stage ``k >= 1`` (stage 0 has the rate rows only: its state is measured), ``idxbz`` and
    ``idxbv`` the bounded entries of the shooting state (stages 1..N) and of the stage input
    ``v = [u; s]`` (stages 0..N-1).
    """

    N: int
    nx: int
    n_u: int
    n_s: int
    nz: int
    n_p: int
    n_rate: int
    ng: int
    idxbz: tuple[int, ...]
    idxbv: tuple[int, ...]

    @property
    def nv(self) -> int:
        """Stage inputs ``[u; s]``."""
        return self.n_u + self.n_s

    @property
    def nw(self) -> int:
        """Decision variables ``N (nz + nv) + nz``."""
        return self.N * (self.nz + self.nv) + self.nz

    @property
    def n_ref(self) -> int:
        """Entries of the parameter vector that are references: ``nx (N + 1) + n_u``."""
        return self.nx * (self.N + 1) + self.n_u

    @property
    def rate(self) -> bool:
        """True when the shooting state carries the previous input (rate bounds or ``S``)."""
        return self.nz > self.nx

    def rows(self, k: int) -> int:
        """Constraint rows imposed on stage ``k`` (``0..N``)."""
        return self.n_rate if k == 0 else self.ng if k < self.N else 0

    @property
    def stage_nz(self) -> list[int]:
        """Shooting states per stage ``0..N`` (HPIPM's ``nx``)."""
        return [self.nz] * (self.N + 1)

    @property
    def stage_nv(self) -> list[int]:
        """Stage inputs per stage ``0..N`` (HPIPM's ``nu``; none on the last)."""
        return [self.nv] * self.N + [0]

    @property
    def stage_ng(self) -> list[int]:
        """Constraint rows per stage ``0..N`` (HPIPM's ``ng``)."""
        return [self.rows(k) for k in range(self.N + 1)]

    @property
    def stage_idxbz(self) -> list[list[int]]:
        """Bounded shooting-state entries per stage: all of ``z_0`` (fixed), then ``idxbz``."""
        return [list(range(self.nz))] + [list(self.idxbz)] * self.N

    @property
    def stage_idxbv(self) -> list[list[int]]:
        """Bounded stage-input entries per stage (none on the last)."""
        return [list(self.idxbv)] * self.N + [[]]


@dataclass(frozen=True, eq=False)
class OcpModel:
    """The model, its RK4 interval and the vessel file's online parameters.

    ``ss`` holds ``f(x, u, theta)``; ``F(x, u, theta)`` is one RK4 interval, ``Fz(z, v, theta)``
    the same on the shooting state; ``theta0`` the vessel file's parameter values.
    """

    ss: StateSpace
    F: ca.Function
    Fz: ca.Function
    theta0: np.ndarray

    @property
    def heading(self) -> int | None:
        """Index of the heading ``psi`` in the state (None for quaternion states)."""
        names = self.ss.state_names
        return names.index("psi") if "psi" in names else None


@dataclass(frozen=True, eq=False)
class OcpCost:
    """The least-squares cost.

    ``res(z, v, r, u_ref)`` is the stage residual ``y`` (weight ``W``), ``l1`` the linear cost
    of ``v``; ``Q``, ``R``, ``P`` the state, input and terminal weights.
    """

    Q: np.ndarray
    R: np.ndarray
    P: np.ndarray
    W: np.ndarray
    l1: np.ndarray
    res: ca.Function


@dataclass(kw_only=True, frozen=True, eq=False)
class OcpConstraints:
    """Bounds (finite: an open side is :data:`~rbk_sym.mpc.bounds.OPEN` away) and rows.

    ``u_lo``, ``u_hi``, ``x_lo``, ``x_hi`` the input and hard state bounds; ``du`` the rate
    bound per interval (None: no rate bound), ``rate_rows`` the inputs that have one;
    ``h(z, v)`` a stage's constraint rows (rate rows first), bounds ``h_lo``, ``h_hi``;
    ``lbw``, ``ubw`` the bounds of the whole decision vector.
    """

    u_lo: np.ndarray
    u_hi: np.ndarray
    x_lo: np.ndarray
    x_hi: np.ndarray
    du: np.ndarray | None
    rate_rows: np.ndarray
    h_lo: np.ndarray
    h_hi: np.ndarray
    h: ca.Function
    lbw: np.ndarray
    ubw: np.ndarray


@dataclass(frozen=True, eq=False)
class OcpNlp:
    """The whole problem as one CasADi NLP.

    ``problem`` has ``x = w``, ``p = [vec(r_0..r_N); u_ref; theta]``, ``f`` and ``g``; ``lbg``,
    ``ubg`` bound ``g``, and ``equality`` marks its equality rows (stage order).
    """

    problem: dict[str, Any]
    lbg: np.ndarray
    ubg: np.ndarray
    equality: list[bool]
