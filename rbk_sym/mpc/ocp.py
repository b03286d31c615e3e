"""The optimal control problem of the NMPC, validated once and frozen, apart from any solver.

Multiple shooting over ``N`` intervals of ``dt`` with RK4::

    min  sum_k (x_k - r)' Q (x_k - r) + (u_k - u_ref)' R (u_k - u_ref)  +  (x_N - r)' P (x_N - r)
    s.t. x_{k+1} = F(x_k, u_k),  x_0 = measured state,
         u_min <= u_k <= u_max,  |u_k - u_{k-1}| <= du_max dt,  x_min <= x_k <= x_max

The decision vector is ``w = [z_0, u_0, z_1, u_1, ..., z_N]`` with the shooting state
``z = x``, or ``z = [x; u_prev]`` with rate bounds. Every interval calls one SX stage function
``F`` from an MX graph (no inlining): the structure fatrop and HPIPM detect. Solvers
(:mod:`rbk_sym.mpc.solvers`) and exports (:mod:`rbk_sym.mpc.export`) read only the public
fields of :class:`Ocp`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import casadi as ca
import numpy as np

from rbk_sym.marine.craft import StateSpace

__all__ = [
    "SOLVERS",
    "NMPCSettings",
    "Ocp",
    "bound_vectors",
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
class NMPCSettings:
    """Horizon, weights and bounds. Vectors may be diagonals; ``None`` means unbounded."""

    N: int = 20
    dt: float = 0.1
    Q: Any = None  # (nx,) or (nx, nx); default identity
    R: Any = None  # (n_u,) or (n_u, n_u); default 1e-6 identity
    P: Any = None  # terminal weight; default 10 Q
    u_min: Any = None
    u_max: Any = None
    du_max: Any = None  # input rate bound, per second
    x_min: Any = None
    x_max: Any = None
    substeps: int = 1  # RK4 steps per interval
    solver: str = "rti"
    solver_options: dict[str, Any] = field(default_factory=dict)
    jit: bool = True
    #: RTI's QP: ``"hpipm"`` (HPIPM's OCP-QP API called directly, stage-wise data) or
    #: ``"conic"`` (the same HPIPM through CasADi's ``conic`` interface, sparse data)
    rti_qp: str = "hpipm"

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
        if self.rti_qp not in RTI_QPS:
            raise ValueError(f"rti_qp: must be 'hpipm' or 'conic' (got {self.rti_qp!r})")


def weight_matrix(W: Any, n: int, name: str, default: np.ndarray) -> np.ndarray:
    """A weight as a symmetric positive semidefinite ``n x n`` matrix (a vector is its diagonal)."""
    if W is None:
        return default
    A = np.asarray(W, dtype=float)
    if A.ndim == 1:
        if A.shape != (n,):
            raise ValueError(
                f"{name}: must have {n} diagonal entries or be {n}x{n} (got {A.shape})"
            )
        A = np.diag(A)
    if A.shape != (n, n) or not np.all(np.isfinite(A)):
        raise ValueError(f"{name}: must be a finite {n}x{n} matrix (got shape {A.shape})")
    if np.abs(A - A.T).max() > 1e-12 * max(1.0, np.abs(A).max()):
        raise ValueError(f"{name}: must be symmetric")
    if np.linalg.eigvalsh(A)[0] < -1e-12 * max(1.0, np.abs(A).max()):
        raise ValueError(f"{name}: must be positive semidefinite")
    return A


def bound_vectors(lo: Any, hi: Any, n: int, name: str) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper bounds of length ``n`` (None is unbounded); lower <= upper."""
    lo_a = -np.inf * np.ones(n) if lo is None else np.asarray(lo, dtype=float).reshape(-1)
    hi_a = np.inf * np.ones(n) if hi is None else np.asarray(hi, dtype=float).reshape(-1)
    for a, nm in ((lo_a, f"{name}_min"), (hi_a, f"{name}_max")):
        if a.shape != (n,) or np.any(np.isnan(a)):
            raise ValueError(f"{nm}: must have {n} entries (got {a.size})")
    bad = np.flatnonzero(lo_a > hi_a)
    if bad.size:
        i = int(bad[0])
        raise ValueError(
            f"{name}_min[{i}] = {lo_a[i]} > {name}_max[{i}] = {hi_a[i]}: lower bound above upper"
        )
    return lo_a, hi_a


def rk4_stage(ss: StateSpace, dt: float, substeps: int = 1) -> ca.Function:
    """``x_next = F(x, u)``: ``substeps`` RK4 steps of ``ss.f`` over ``dt``, as one SX Function."""
    x, u = ca.SX.sym("x", ss.nx), ca.SX.sym("u", ss.n_u)
    h = dt / substeps
    xk = x
    for _ in range(substeps):
        k1 = ss.f(xk, u)
        k2 = ss.f(xk + h / 2 * k1, u)
        k3 = ss.f(xk + h / 2 * k2, u)
        k4 = ss.f(xk + h * k3, u)
        xk = xk + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return ca.Function("F", [x, u], [xk], ["x", "u"], ["x_next"]).expand()


@dataclass(frozen=True, eq=False)
class Ocp:
    """The problem of :class:`NMPCSettings` on a state-space model, in its solver-ready form.

    Sizes: ``nx`` states, ``n_u`` inputs, ``nz`` shooting states, ``nw`` decision variables.
    ``F`` is one RK4 interval, ``Fz`` the same on ``z``; ``nlp`` the CasADi NLP
    (``x = w``, ``p = [r; u_ref]``, ``f``, ``g``) with bounds ``lbw``, ``ubw`` (of ``w``) and
    ``lbg``, ``ubg`` (of ``g``, ``equality`` marks its equality rows). ``du`` is the rate
    bound per interval (``None`` without rate bounds).
    """

    settings: NMPCSettings
    ss: StateSpace
    nx: int
    n_u: int
    nz: int
    Q: np.ndarray
    R: np.ndarray
    P: np.ndarray
    u_lo: np.ndarray
    u_hi: np.ndarray
    x_lo: np.ndarray
    x_hi: np.ndarray
    du: np.ndarray | None
    F: ca.Function
    Fz: ca.Function
    nlp: dict[str, Any]
    lbw: np.ndarray
    ubw: np.ndarray
    lbg: np.ndarray
    ubg: np.ndarray
    equality: list[bool]

    @property
    def N(self) -> int:
        """Shooting intervals."""
        return self.settings.N

    @property
    def nw(self) -> int:
        """Decision variables ``N (nz + n_u) + nz``."""
        return int(self.lbw.size)

    @property
    def heading(self) -> int | None:
        """Index of the heading ``psi`` in the state (None for quaternion states)."""
        names = self.ss.state_names
        return names.index("psi") if "psi" in names else None

    @property
    def rate(self) -> bool:
        """True with input-rate bounds (the shooting state carries the previous input)."""
        return self.du is not None

    @classmethod
    def build(cls, ss: StateSpace, settings: NMPCSettings | None = None) -> Ocp:
        """Validate ``settings`` against ``ss`` and build the problem (``ValueError`` first)."""
        s = settings or NMPCSettings()
        s.validate()
        nx, nu = ss.nx, ss.n_u
        Q = weight_matrix(s.Q, nx, "Q", np.eye(nx))
        R = weight_matrix(s.R, nu, "R", 1e-6 * np.eye(nu))
        P = weight_matrix(s.P, nx, "P", 10 * Q)
        u_lo, u_hi = bound_vectors(s.u_min, s.u_max, nu, "u")
        x_lo, x_hi = bound_vectors(s.x_min, s.x_max, nx, "x")
        du = None
        if s.du_max is not None:
            d = np.asarray(s.du_max, dtype=float).reshape(-1)
            if d.shape != (nu,) or np.any(d < 0) or np.any(np.isnan(d)):
                raise ValueError(f"du_max: must be {nu} numbers >= 0")
            du = d * s.dt
        nz = nx + (nu if du is not None else 0)
        F = rk4_stage(ss, s.dt, s.substeps)
        Fz = _shooting_stage(F, nx, nu, nz)
        lbz = np.r_[x_lo, -np.inf * np.ones(nz - nx)]
        ubz = np.r_[x_hi, np.inf * np.ones(nz - nx)]
        lbw = np.concatenate([np.r_[lbz, u_lo]] * s.N + [lbz])
        ubw = np.concatenate([np.r_[ubz, u_hi]] * s.N + [ubz])
        nlp, lbg, ubg, eq = _nlp(Fz, s.N, nx, nu, nz, Q, R, P, du)
        return cls(s, ss, nx, nu, nz, Q, R, P, u_lo, u_hi, x_lo, x_hi, du, F, Fz, nlp,
                   lbw, ubw, lbg, ubg, eq)  # fmt: skip


def _shooting_stage(F: ca.Function, nx: int, nu: int, nz: int) -> ca.Function:
    """Shooting dynamics on ``z = x`` or ``[x; u_prev]``."""
    z, u = ca.SX.sym("z", nz), ca.SX.sym("u", nu)
    nxt = F(z[:nx], u)
    if nz > nx:
        nxt = ca.vertcat(nxt, u)
    return ca.Function("Fz", [z, u], [nxt], ["z", "u"], ["z_next"])


def _nlp(
    Fz: ca.Function, N: int, nx: int, nu: int, nz: int, Q: np.ndarray, R: np.ndarray,
    P: np.ndarray, du: np.ndarray | None,
) -> tuple[dict[str, Any], np.ndarray, np.ndarray, list[bool]]:  # fmt: skip
    """The NLP dict, the bounds of ``g`` and which rows of ``g`` are equalities."""
    Z = [ca.MX.sym(f"z{k}", nz) for k in range(N + 1)]
    U = [ca.MX.sym(f"u{k}", nu) for k in range(N)]
    r, ur = ca.MX.sym("r", nx), ca.MX.sym("u_ref", nu)
    w, g, lbg, ubg, eq = [], [], [], [], []
    J: Any = 0
    for k in range(N):
        w += [Z[k], U[k]]
        J += ca.bilin(ca.DM(Q), Z[k][:nx] - r) + ca.bilin(ca.DM(R), U[k] - ur)
        g.append(Z[k + 1] - Fz(Z[k], U[k]))  # fatrop's gap x_{k+1} - F(x_k, u_k)
        lbg.append(np.zeros(nz))
        ubg.append(np.zeros(nz))
        eq += [True] * nz
        if du is not None:
            g.append(U[k] - Z[k][nx:])
            lbg.append(-du)
            ubg.append(du)
            eq += [False] * nu
    w.append(Z[N])
    J += ca.bilin(ca.DM(P), Z[N][:nx] - r)
    nlp = {"x": ca.vertcat(*w), "p": ca.vertcat(r, ur), "f": J, "g": ca.vertcat(*g)}
    return nlp, np.concatenate(lbg), np.concatenate(ubg), eq
