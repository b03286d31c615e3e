"""What the user sets for an NMPC: :class:`NMPCSettings`, path constraints, and the defaults.

:data:`DEFAULTS` is the one table of defaults: :class:`NMPCSettings`, scenario files
(:mod:`rbk_sym.mpc.scenario`), the benchmark (:mod:`rbk_sym.mpc.closed_loop`) and
:class:`~rbk_sym.mpc.lmpc.LinearMPC` read it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal, get_args

import casadi as ca
import numpy as np

__all__ = [
    "DEFAULTS",
    "RTI_QPS",
    "SOLVERS",
    "Defaults",
    "NMPCSettings",
    "PathConstraint",
    "RtiQp",
    "Solver",
]

#: The NMPC's solvers: full NLP solves (IPOPT, FATROP) or one SQP step a sample (RTI)
Solver = Literal["ipopt", "fatrop", "rti"]
SOLVERS: tuple[Solver, ...] = get_args(Solver)
#: RTI's QP solvers: HPIPM on its buffers, or CasADi's conic interface
RtiQp = Literal["hpipm", "conic"]
RTI_QPS: tuple[RtiQp, ...] = get_args(RtiQp)


@dataclass(kw_only=True, frozen=True)
class Defaults:
    """The defaults of an OCP: horizon, weights, slack penalties, RTI's warm-up."""

    #: shooting intervals
    N: int = 20
    #: interval, s
    dt: float = 0.1
    #: input weight: ``R = R_scale I``
    R_scale: float = 1e-6
    #: terminal weight: ``P = P_over_Q Q``
    P_over_Q: float = 10.0
    #: slack penalties, linear and quadratic
    soft_l1: float = 1e2
    soft_l2: float = 1e2
    #: RK4 steps per interval
    substeps: int = 1
    #: Gauss-Newton iterations on a cold start of RTI
    rti_warmup: int = 20

    def R(self, n_u: int) -> np.ndarray:
        """The default input weight (``n_u x n_u``)."""
        return self.R_scale * np.eye(n_u)

    def P(self, Q: np.ndarray) -> np.ndarray:
        """The default terminal weight of the state weight ``Q``."""
        return self.P_over_Q * np.asarray(Q, dtype=float)


DEFAULTS = Defaults()


@dataclass(frozen=True)
class PathConstraint:
    """``h(x, u) <= upper`` on stages 1..N-1, soft (a slack with the L1 and L2 penalties).

    ``h`` maps CasADi ``x`` and ``u`` symbols to an expression of ``len(upper)`` rows, e.g. a
    keep-out circle ``R^2 - (x[0] - xo)^2 - (x[1] - yo)^2 <= 0``.
    """

    h: Callable[[ca.SX, ca.SX], ca.SX]
    upper: Any = 0.0
    name: str = "path"


@dataclass(kw_only=True, frozen=True)
class NMPCSettings:
    """Horizon, weights and bounds (built by keyword). Vectors may be diagonals; ``None``: unbounded.

    Defaults are :data:`DEFAULTS`': ``Q = I``, ``R = R_scale I``, ``P = P_over_Q Q``.
    """

    N: int = DEFAULTS.N
    dt: float = DEFAULTS.dt
    Q: Any = None  # (nx,) or (nx, nx); default identity
    R: Any = None  # (n_u,) or (n_u, n_u); default DEFAULTS.R(n_u)
    P: Any = None  # terminal weight; default DEFAULTS.P(Q)
    S: Any = None  # weight of the input change u_k - u_{k-1}; default none
    u_min: Any = None
    u_max: Any = None
    du_max: Any = None  # input rate bound, per second (inf: none for that input)
    x_min: Any = None
    x_max: Any = None
    xs_min: Any = None  # soft state bounds (inf: none for that state)
    xs_max: Any = None
    soft_l1: float = DEFAULTS.soft_l1  # slack penalty, linear
    soft_l2: float = DEFAULTS.soft_l2  # slack penalty, quadratic (> 0)
    path: tuple[PathConstraint, ...] = ()
    #: ``e(x, u)``, CasADi symbols to a residual: ``e' e`` is added to every stage's cost.
    stage_cost: Callable[[ca.SX, ca.SX], ca.SX] | None = None
    substeps: int = DEFAULTS.substeps  # RK4 steps per interval
    solver: Solver = "rti"
    solver_options: dict[str, Any] = field(default_factory=dict)
    jit: bool = True
    #: RTI's QP: ``"hpipm"`` (HPIPM's OCP-QP API called directly, stage-wise data) or
    #: ``"conic"`` (the same HPIPM through CasADi's ``conic`` interface, sparse data)
    rti_qp: RtiQp = "hpipm"
    #: RTI on a cold start (the first solve, or after a reset): up to this many Gauss-Newton
    #: iterations on the first plan, as a converged warm start; later solves take one each.
    rti_warmup: int = DEFAULTS.rti_warmup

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
