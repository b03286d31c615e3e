"""The optimal control problem of the NMPC, validated once and frozen, apart from any solver.

Multiple shooting over ``N`` intervals of ``dt`` with RK4, on a model ``x_dot = f(x, u, theta)``
(``u`` is ``tau`` or the actuators' inputs, ``theta`` the online parameters)::

    min  sum_{k<N} [ y_k' W y_k + l1' s_k ]  +  (x_N - r_N)' P (x_N - r_N)
    y_k = [x_k - r_k;  u_k - u_ref;  u_k - u_{k-1} (with S);  s_k;  e(x_k, u_k)]
    W   = blkdiag(Q, R, S, soft_l2 I, I)
    s.t. x_{k+1} = F(x_k, u_k, theta),  x_0 = measured state,
         u_min <= u_k <= u_max,  |u_k - u_{k-1}| <= du_max dt,  x_min <= x_k <= x_max (k >= 1),
         xs_min - s <= x_k <= xs_max + s,  h_j(x_k, u_k) <= upper_j + s  (k = 1..N-1),  s >= 0

``r_k`` is one reference per stage (``N + 1``, set per solve), ``e`` the user's extra
least-squares residual (``stage_cost``); the slacks ``s`` make the soft state bounds and the
path constraints ``h`` never infeasible (L1 weight ``soft_l1``, L2 weight ``soft_l2``). The
decision vector is ``w = [z_0, v_0, z_1, v_1, ..., z_N]`` with the shooting state ``z = x``,
or ``z = [x; u_prev]`` with rate bounds or an ``S`` weight, and the stage input
``v = [u; s]``. Every interval calls one SX stage function from an MX graph (no inlining): the
structure fatrop and HPIPM detect. Solvers (:mod:`rbk_sym.mpc.solvers`) and exports
(:mod:`rbk_sym.mpc.export`) read only the public fields of :class:`Ocp`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import casadi as ca
import numpy as np

from rbk_sym.marine.craft import StateSpace
from rbk_sym.mpc.bounds import OPEN, bound_vectors, closed, weight_matrix

__all__ = [
    "OPEN",
    "SOLVERS",
    "NMPCSettings",
    "Ocp",
    "PathConstraint",
    "bound_vectors",
    "closed",
    "rk4_stage",
    "weight_matrix",
    "wrap_angle",
]


def wrap_angle(a: float) -> float:
    """The angle in ``[-pi, pi)`` equal to ``a`` modulo ``2 pi`` (rad)."""
    return float((a + np.pi) % (2 * np.pi) - np.pi)


SOLVERS = ("ipopt", "fatrop", "rti")
RTI_QPS = ("hpipm", "conic")


@dataclass(frozen=True)
class PathConstraint:
    """``h(x, u) <= upper`` on stages 1..N-1, soft (a slack with the L1 and L2 penalties).

    ``h`` maps CasADi ``x`` and ``u`` symbols to an expression of ``len(upper)`` rows, e.g. a
    keep-out circle ``R^2 - (x[0] - xo)^2 - (x[1] - yo)^2 <= 0``.
    """

    h: Callable[[ca.SX, ca.SX], ca.SX]
    upper: Any = 0.0
    name: str = "path"


@dataclass(frozen=True)
class NMPCSettings:
    """Horizon, weights and bounds. Vectors may be diagonals; ``None`` means unbounded."""

    N: int = 20
    dt: float = 0.1
    Q: Any = None  # (nx,) or (nx, nx); default identity
    R: Any = None  # (n_u,) or (n_u, n_u); default 1e-6 identity
    P: Any = None  # terminal weight; default 10 Q
    S: Any = None  # weight of the input change u_k - u_{k-1}; default none
    u_min: Any = None
    u_max: Any = None
    du_max: Any = None  # input rate bound, per second (inf: none for that input)
    x_min: Any = None
    x_max: Any = None
    xs_min: Any = None  # soft state bounds (inf: none for that state)
    xs_max: Any = None
    soft_l1: float = 1e2  # slack penalty, linear
    soft_l2: float = 1e2  # slack penalty, quadratic (> 0)
    path: tuple[PathConstraint, ...] = ()
    #: ``e(x, u)``, CasADi symbols to a residual: ``e' e`` is added to every stage's cost.
    stage_cost: Callable[[ca.SX, ca.SX], ca.SX] | None = None
    substeps: int = 1  # RK4 steps per interval
    solver: str = "rti"
    solver_options: dict[str, Any] = field(default_factory=dict)
    jit: bool = True
    #: RTI's QP: ``"hpipm"`` (HPIPM's OCP-QP API called directly, stage-wise data) or
    #: ``"conic"`` (the same HPIPM through CasADi's ``conic`` interface, sparse data)
    rti_qp: str = "hpipm"
    #: RTI on a cold start (the first solve, or after a reset): up to this many Gauss-Newton
    #: iterations on the first plan, as a converged warm start; later solves take one each.
    rti_warmup: int = 20

    def validate(self) -> None:
        """``ValueError`` naming the first setting that is out of range."""
        if not (isinstance(self.N, int) and self.N >= 1):
            raise ValueError(f"N: must be an integer >= 1 (got {self.N!r})")
        if not (np.isfinite(self.dt) and self.dt > 0):
            raise ValueError(f"dt: must be finite and > 0 (got {self.dt!r})")
        if not (isinstance(self.substeps, int) and self.substeps >= 1):
            raise ValueError(f"substeps: must be an integer >= 1 (got {self.substeps!r})")
        if self.solver not in SOLVERS:
            raise ValueError(f"solver: must be one of {', '.join(SOLVERS)} (got {self.solver!r})")
        if not (isinstance(self.rti_warmup, int) and self.rti_warmup >= 1):
            raise ValueError(f"rti_warmup: must be an integer >= 1 (got {self.rti_warmup!r})")
        if self.rti_qp not in RTI_QPS:
            raise ValueError(f"rti_qp: must be 'hpipm' or 'conic' (got {self.rti_qp!r})")
        if not (np.isfinite(self.soft_l1) and self.soft_l1 >= 0):
            raise ValueError(f"soft_l1: must be finite and >= 0 (got {self.soft_l1!r})")
        if not (np.isfinite(self.soft_l2) and self.soft_l2 > 0):
            raise ValueError(f"soft_l2: must be finite and > 0 (got {self.soft_l2!r})")
        if not isinstance(self.path, tuple) or not all(
            isinstance(c, PathConstraint) for c in self.path
        ):
            raise ValueError("path: must be a tuple of PathConstraint")
        if self.stage_cost is not None and not callable(self.stage_cost):
            raise ValueError("stage_cost: must be a function of (x, u) giving a residual")


def rk4_stage(ss: StateSpace, dt: float, substeps: int = 1) -> ca.Function:
    """``x_next = F(x, u, theta)``: ``substeps`` RK4 steps of ``ss.f`` over ``dt``, one SX Function."""
    x, u, th = ca.SX.sym("x", ss.nx), ca.SX.sym("u", ss.n_u), ca.SX.sym("theta", ss.n_p)
    f = (lambda a, b: ss.f(a, b, th)) if ss.n_p else ss.f
    h = dt / substeps
    xk = x
    for _ in range(substeps):
        k1 = f(xk, u)
        k2 = f(xk + h / 2 * k1, u)
        k3 = f(xk + h / 2 * k2, u)
        k4 = f(xk + h * k3, u)
        xk = xk + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return ca.Function("F", [x, u, th], [xk], ["x", "u", "theta"], ["x_next"]).expand()


@dataclass(frozen=True, eq=False)
class Ocp:
    """The problem of :class:`NMPCSettings` on a state-space model, in its solver-ready form.

    Sizes: ``nx`` states, ``n_u`` inputs, ``n_s`` slacks, ``nv = n_u + n_s`` stage inputs,
    ``nz`` shooting states, ``n_p`` online parameters, ``nw`` decision variables.
    Functions (SX): ``F(x, u, theta)`` one RK4 interval; ``Fz(z, v, theta)`` the same on the
    shooting state; ``res(z, v, r, u_ref)`` the stage residual ``y`` (weight ``W``);
    ``h(z, v)`` the stage's constraint rows (rate rows first, ``n_rate`` of them; the rows
    after them are not imposed on stage 0), bounds ``h_lo``, ``h_hi``. ``l1`` is the linear
    cost of ``v``. ``nlp`` is the CasADi NLP (``x = w``, ``p = [vec(r_0..r_N); u_ref; theta]``)
    with bounds ``lbw``, ``ubw`` and ``lbg``, ``ubg`` (``equality`` marks its equality rows).
    Bounds here are finite: an open side is :data:`OPEN` away (see :func:`closed`).
    """

    settings: NMPCSettings
    ss: StateSpace
    nx: int
    n_u: int
    n_s: int
    nz: int
    n_p: int
    Q: np.ndarray
    R: np.ndarray
    P: np.ndarray
    W: np.ndarray
    l1: np.ndarray
    u_lo: np.ndarray
    u_hi: np.ndarray
    x_lo: np.ndarray
    x_hi: np.ndarray
    du: np.ndarray | None
    rate_rows: np.ndarray
    h_lo: np.ndarray
    h_hi: np.ndarray
    F: ca.Function
    Fz: ca.Function
    res: ca.Function
    h: ca.Function
    nlp: dict[str, Any]
    lbw: np.ndarray
    ubw: np.ndarray
    lbg: np.ndarray
    ubg: np.ndarray
    equality: list[bool]
    theta0: np.ndarray

    @property
    def N(self) -> int:
        """Shooting intervals."""
        return self.settings.N

    @property
    def nv(self) -> int:
        """Stage inputs ``[u; s]``."""
        return self.n_u + self.n_s

    @property
    def nw(self) -> int:
        """Decision variables ``N (nz + nv) + nz``."""
        return int(self.lbw.size)

    @property
    def ng(self) -> int:
        """Constraint rows of a stage ``k >= 1`` (``n_rate`` of them on stage 0)."""
        return int(self.h_lo.size)

    @property
    def n_rate(self) -> int:
        """Rate rows (inputs with a finite rate bound)."""
        return int(self.rate_rows.size)

    @property
    def n_ref(self) -> int:
        """Entries of the parameter vector that are references: ``nx (N + 1) + n_u``."""
        return self.nx * (self.N + 1) + self.n_u

    @property
    def heading(self) -> int | None:
        """Index of the heading ``psi`` in the state (None for quaternion states)."""
        names = self.ss.state_names
        return names.index("psi") if "psi" in names else None

    @property
    def rate(self) -> bool:
        """True when the shooting state carries the previous input (rate bounds or ``S``)."""
        return self.nz > self.nx

    @classmethod
    def build(cls, ss: StateSpace, settings: NMPCSettings | None = None) -> Ocp:
        """Validate ``settings`` against ``ss`` and build the problem (``ValueError`` first)."""
        from rbk_sym.mpc.ocp_build import build

        return cls(*build(ss, settings or NMPCSettings()))
