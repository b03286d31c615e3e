"""NMPC from the marine-craft model: a builder, three solvers, warm starts.

The optimal control problem, multiple shooting over ``N`` intervals of ``dt`` with RK4::

    min  sum_k (x_k - r)' Q (x_k - r) + u_k' R u_k  +  (x_N - r)' P (x_N - r)
    s.t. x_{k+1} = F(x_k, u_k),  x_0 = measured state,
         u_min <= u_k <= u_max,  |u_k - u_{k-1}| <= du_max dt,  x_min <= x_k <= x_max

The decision vector is ordered ``[x_0, u_0, x_1, u_1, ..., x_N]`` and every interval calls one
SX stage function ``F`` from an MX graph (no inlining), which is the structure fatrop and hpipm
detect. With rate bounds the state is augmented by the previous input.

Solvers: ``ipopt`` (exact Hessian, the reference), ``fatrop`` (structure-exploiting interior
point) and ``rti`` (SQP real-time iteration: one Gauss-Newton QP per step). RTI's QP goes to
HPIPM's OCP-QP API directly (:mod:`rbk_sym.hpipm_ocp`), stage by stage, with the
linearization compiled to C and writing the stage matrices into HPIPM's buffers
(:mod:`rbk_sym.cfunction`); ``rti_qp="conic"`` sends the same QP, as one sparse matrix,
through CasADi's ``conic`` interface to the same HPIPM.
"""

from __future__ import annotations

import os
import tempfile
import time
from dataclasses import dataclass, field
from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

from rbk_sym.cfunction import bind
from rbk_sym.craft import StateSpace

__all__ = ["NMPC", "NMPCSettings", "SolveInfo", "bound_vectors", "rk4_stage", "weight_matrix"]

SOLVERS = ("ipopt", "fatrop", "rti")
#: CasADi's JIT (the conic path), its temporary files in the system's temp directory, not
#: the working directory.
JIT: dict[str, Any] = {
    "jit": True,
    "compiler": "shell",
    "jit_name": "rbk_rti_jit",
    "jit_options": {
        "compiler": "gcc",
        "flags": ["-O2"],
        "directory": tempfile.gettempdir() + os.sep,
    },
}


@dataclass(frozen=True)
class NMPCSettings:
    """Horizon, weights and bounds. Vectors may be diagonals; ``None`` means unbounded."""

    N: int = 20
    dt: float = 0.1
    Q: Any = None  # (nx,) or (nx, nx); default identity
    R: Any = None  # (nu,) or (nu, nu); default 1e-6 identity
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
    x, u = ca.SX.sym("x", ss.nx), ca.SX.sym("u", ss.nu)
    h = dt / substeps
    xk = x
    for _ in range(substeps):
        k1 = ss.f(xk, u)
        k2 = ss.f(xk + h / 2 * k1, u)
        k3 = ss.f(xk + h / 2 * k2, u)
        k4 = ss.f(xk + h * k3, u)
        xk = xk + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return ca.Function("F", [x, u], [xk], ["x", "u"], ["x_next"]).expand()


@dataclass
class SolveInfo:
    """What one ``solve`` did: wall time, iterations, status, predicted cost."""

    solve_ms: float
    iterations: int
    status: str
    cost: float
    success: bool


class NMPC:
    """An NMPC controller: ``solve(x0, reference) -> (u0, info)``, warm-started.

    ``problem`` holds the CasADi NLP (``x``, ``p``, ``f``, ``g`` and the bounds) for users who
    want to extend it; ``solver`` is the CasADi solver (``nlpsol``) or, for RTI, the QP: a
    :class:`~rbk_sym.hpipm_ocp.HpipmOcpQp` (``rti_qp="hpipm"``) or CasADi's conic QP.
    """

    solver: Any

    def __init__(self, ss: StateSpace, settings: NMPCSettings | None = None) -> None:
        s = settings or NMPCSettings()
        self.settings = s
        if not (isinstance(s.N, int) and s.N >= 1):
            raise ValueError(f"N: must be an integer >= 1 (got {s.N!r})")
        if not (np.isfinite(s.dt) and s.dt > 0):
            raise ValueError(f"dt: must be finite and > 0 (got {s.dt!r})")
        if not (isinstance(s.substeps, int) and s.substeps >= 1):
            raise ValueError(f"substeps: must be an integer >= 1 (got {s.substeps!r})")
        if s.solver not in SOLVERS:
            raise ValueError(f"solver: must be one of {', '.join(SOLVERS)} (got {s.solver!r})")
        if s.rti_qp not in ("hpipm", "conic"):
            raise ValueError(f"rti_qp: must be 'hpipm' or 'conic' (got {s.rti_qp!r})")
        self.ss = ss
        nx, nu = ss.nx, ss.nu
        self.nx, self.nu = nx, nu
        self.Q = weight_matrix(s.Q, nx, "Q", np.eye(nx))
        self.R = weight_matrix(s.R, nu, "R", 1e-6 * np.eye(nu))
        self.P = weight_matrix(s.P, nx, "P", 10 * self.Q)
        self.u_lo, self.u_hi = bound_vectors(s.u_min, s.u_max, nu, "u")
        self.x_lo, self.x_hi = bound_vectors(s.x_min, s.x_max, nx, "x")
        self.rate = s.du_max is not None
        if self.rate:
            du = np.asarray(s.du_max, dtype=float).reshape(-1)
            if du.shape != (nu,) or np.any(du < 0) or np.any(np.isnan(du)):
                raise ValueError(f"du_max: must be {nu} numbers >= 0")
            self.du = du * s.dt
        self.F = rk4_stage(ss, s.dt, s.substeps)
        self.nz = nx + (nu if self.rate else 0)  # shooting state: x, or [x; u_prev]
        self._build_problem()
        self._w: np.ndarray | None = None
        self._lam: np.ndarray | None = None
        if s.solver == "rti":
            self._build_rti()
        else:
            self._build_nlpsol()

    # --- the problem ------------------------------------------------------------------
    def _stage_z(self) -> ca.Function:
        """Shooting dynamics on z = x or [x; u_prev]."""
        z, u = ca.SX.sym("z", self.nz), ca.SX.sym("u", self.nu)
        nxt = self.F(z[: self.nx], u)
        if self.rate:
            nxt = ca.vertcat(nxt, u)
        return ca.Function("Fz", [z, u], [nxt], ["z", "u"], ["z_next"])

    def _build_problem(self) -> None:
        N, nz, nu, nx = self.settings.N, self.nz, self.nu, self.nx
        self.Fz = self._stage_z()
        Z = [ca.MX.sym(f"z{k}", nz) for k in range(N + 1)]
        U = [ca.MX.sym(f"u{k}", nu) for k in range(N)]
        r = ca.MX.sym("r", nx)
        ur = ca.MX.sym("u_ref", nu)
        w, g, lbg, ubg, eq = [], [], [], [], []
        J: Any = 0
        for k in range(N):
            w += [Z[k], U[k]]
            e = Z[k][:nx] - r
            J += ca.bilin(ca.DM(self.Q), e) + ca.bilin(ca.DM(self.R), U[k] - ur)
            g.append(Z[k + 1] - self.Fz(Z[k], U[k]))  # fatrop's gap x_{k+1} - F(x_k, u_k)
            lbg.append(np.zeros(nz))
            ubg.append(np.zeros(nz))
            eq += [True] * nz
            if self.rate:
                g.append(U[k] - Z[k][nx:])
                lbg.append(-self.du)
                ubg.append(self.du)
                eq += [False] * nu
        w.append(Z[N])
        e = Z[N][:nx] - r
        J += ca.bilin(ca.DM(self.P), e)
        self.problem = {"x": ca.vertcat(*w), "p": ca.vertcat(r, ur), "f": J, "g": ca.vertcat(*g)}
        self.lbg, self.ubg = np.concatenate(lbg), np.concatenate(ubg)
        self.equality = eq
        lbz = np.r_[self.x_lo, -np.inf * np.ones(nz - nx)]
        ubz = np.r_[self.x_hi, np.inf * np.ones(nz - nx)]
        self.lbw = np.concatenate([np.r_[lbz, self.u_lo]] * N + [lbz])
        self.ubw = np.concatenate([np.r_[ubz, self.u_hi]] * N + [ubz])
        self.nw = self.lbw.size

    def _build_nlpsol(self) -> None:
        s = self.settings
        opts: dict[str, Any]
        if s.solver == "ipopt":
            opts = {
                "ipopt": {"print_level": 0, "tol": 1e-10, "sb": "yes"},
                "print_time": False,
            }
        else:
            opts = {
                "structure_detection": "auto",
                "equality": self.equality,
                "fatrop": {"print_level": 0, "tol": 1e-10},
                "print_time": False,
            }
        for k, v in s.solver_options.items():
            if isinstance(v, dict) and isinstance(opts.get(k), dict):
                opts[k] = {**opts[k], **v}
            else:
                opts[k] = v
        self.solver = ca.nlpsol("nmpc", s.solver, self.problem, opts)

    def _build_rti(self) -> None:
        """One Gauss-Newton QP per step in the increment dw, solved by hpipm.

        The Hessian is constant (quadratic cost): 2 blkdiag(Q, R, ..., P). The stage
        linearizations come from one mapped, JIT-compiled Function.
        """
        s, N, nz, nu, nx = self.settings, self.settings.N, self.nz, self.nu, self.nx
        z, u = ca.SX.sym("z", nz), ca.SX.sym("u", nu)
        nxt = self.Fz(z, u)
        # CasADi's JIT for the conic path; the direct path compiles its own copy (cfunction)
        opts: dict[str, Any] = dict(JIT) if s.jit and s.rti_qp == "conic" else {}
        lin = ca.Function("lin", [z, u], [nxt, ca.jacobian(nxt, z), ca.jacobian(nxt, u)], opts)
        self.lin = lin.map(N, "serial")  # one call, N stage evaluations
        # The previous-input states carry no cost; a tiny weight keeps hpipm's Riccati
        # recursion well conditioned without changing the solution measurably.
        reg = 1e-9 * max(1.0, float(np.abs(self.R).max()))
        Qz = reg * np.eye(nz)
        Qz[:nx, :nx] = self.Q
        Pz = reg * np.eye(nz)
        Pz[:nx, :nx] = self.P
        blocks = [m for _ in range(N) for m in (2 * Qz, 2 * self.R)] + [2 * Pz]
        self.H = ca.DM(ca.diagcat(*[ca.DM(b) for b in blocks]))
        # Constraint rows per stage: dynamics A_k dz_k + B_k du_k - dz_{k+1}, then rate rows.
        ng = nu if self.rate else 0
        self._ng_rows = ng
        nrow = N * (nz + ng)
        A = np.zeros((nrow, self.nw))
        pat_z = np.array(ca.DM(lin.sparsity_out(1), 1))  # structural nonzeros of dF/dz
        pat_u = np.array(ca.DM(lin.sparsity_out(2), 1))
        for k in range(N):
            r0 = k * (nz + ng)
            c0 = k * (nz + nu)
            A[r0 : r0 + nz, c0 : c0 + nz] = pat_z
            A[r0 : r0 + nz, c0 + nz : c0 + nz + nu] = pat_u
            A[r0 : r0 + nz, c0 + nz + nu : c0 + 2 * nz + nu] += np.eye(nz)
            if self.rate:
                A[r0 + nz : r0 + nz + nu, c0 + nz : c0 + nz + nu] = np.eye(nu)
                A[r0 + nz : r0 + nz + nu, c0 + nx : c0 + nz] = np.eye(nu)
        self.A_sp = ca.sparsify(ca.DM(A)).sparsity()
        self._a_map(pat_z, pat_u)
        qp_opts: dict[str, Any] = {
            "N": N,
            "nx": [nz] * (N + 1),
            "nu": [nu] * N + [0],
            "ng": [ng] * N + [0],
            "hpipm": {"mode": "speed"},  # same solutions here, far fewer cold-start iterations
            "print_problem": False,
            "error_on_fail": False,
        }
        self._nrow = nrow
        self._Qz, self._Pz = Qz, Pz
        self.qp_data = self._qp_data_function()
        # the OCP's own objective at the new plan, for the reported cost
        self._w_new, self._p, self._J = np.zeros(self.nw), np.zeros(nx + nu), np.zeros(1)
        J = ca.Function("J", [self.problem["x"], self.problem["p"]], [self.problem["f"]])
        self._cost_eval = bind(J, [self._w_new, self._p], [self._J], compile=s.jit)
        if s.rti_qp == "conic":
            qp_opts.update(s.solver_options)
            sp = {"h": self.H.sparsity(), "a": self.A_sp}
            self.solver = ca.conic("rti_qp", "hpipm", sp, qp_opts)
        else:
            self._build_ocp_qp()

    def _build_ocp_qp(self) -> None:
        """HPIPM's OCP QP in the increments: stage k has ``dz_k``, ``du_k`` (k < N).

        Constant data (the Gauss-Newton Hessian blocks, the rate rows' C and D) are set here;
        :meth:`_rti_step_ocp` fills the linearization, gradients and bounds.
        """
        from rbk_sym.hpipm_ocp import HpipmOcpQp

        s, N, nz, nu, nx = self.settings, self.settings.N, self.nz, self.nu, self.nx
        ng = nu if self.rate else 0
        self._ix = np.flatnonzero(np.isfinite(self.x_lo) | np.isfinite(self.x_hi))
        self._iu = np.flatnonzero(np.isfinite(self.u_lo) | np.isfinite(self.u_hi))
        # speed_abs: the same solutions here as "speed" in fewer flops per iteration. The
        # tolerances are absolute: with R = 1e-6 the input gradients are ~1e-3, so 1e-10.
        opts = {"mode": "speed_abs", "tol": 1e-10, **s.solver_options}
        qp = HpipmOcpQp(
            [nz] * (N + 1), [nu] * N + [0], [ng] * N + [0],
            [list(range(nz))] + [self._ix.tolist()] * N, [self._iu.tolist()] * N + [[]],
            **opts,
        )  # fmt: skip
        for k in range(N):
            qp.data["Q"][k][:] = (2 * self._Qz).ravel(order="F")
            qp.data["R"][k][:] = (2 * self.R).ravel(order="F")
            if self.rate:
                C = np.zeros((nu, nz))
                C[:, nx:] = -np.eye(nu)
                qp.data["C"][k][:] = C.ravel(order="F")
                qp.data["D"][k][:] = np.eye(nu).ravel(order="F")
        qp.data["Q"][N][:] = (2 * self._Pz).ravel(order="F")
        self.solver = qp
        # The stage terms, evaluated (compiled C when a compiler is there) straight into
        # HPIPM's buffers: column-major stage columns are HPIPM's stage layout.
        fl, ix, iu = qp.flat, self._ix.tolist(), self._iu.tolist()
        w, z0 = ca.MX.sym("w", self.nw), ca.MX.sym("z0", nz)
        r, ur = ca.MX.sym("r", nx), ca.MX.sym("u_ref", nu)
        t = self._stage_qp(w, z0, r, ur)
        outs = [
            (t["Az"], fl["A"][: N * nz * nz]), (t["Bu"], fl["B"][: N * nz * nu]),
            (t["b"], fl["b"][: N * nz]), (t["q"], fl["q"][: (N + 1) * nz]), (t["r"], fl["r"][: N * nu]),
            (t["lbz"][:, 0], qp.data["lbx"][0]), (t["ubz"][:, 0], qp.data["ubx"][0]),
        ]  # fmt: skip
        if ix:
            n = len(ix)
            outs += [
                (t["lbz"][ix, 1:], fl["lbx"][nz : nz + N * n]),
                (t["ubz"][ix, 1:], fl["ubx"][nz : nz + N * n]),
            ]
        if iu:
            outs += [
                (t["lbu"][iu, :], fl["lbu"][: N * len(iu)]),
                (t["ubu"][iu, :], fl["ubu"][: N * len(iu)]),
            ]
        if self.rate:
            outs += [(t["lg"], fl["lg"][: N * nu]), (t["ug"], fl["ug"][: N * nu])]
        self._in = {
            "w": np.zeros(self.nw),
            "z0": np.zeros(nz),
            "r": np.zeros(nx),
            "u_ref": np.zeros(nu),
        }
        f = ca.Function("rti_stage_qp", [w, z0, r, ur], [ca.densify(e) for e, _ in outs])
        self._fill = bind(f, list(self._in.values()), [buf for _, buf in outs], compile=s.jit)

    def _stage_qp(self, w: ca.MX, z0: ca.MX, r: ca.MX, ur: ca.MX) -> dict[str, ca.MX]:
        """The RTI QP in the increments, stage by stage (column k is stage k): the one
        definition that both QP layouts (:meth:`_qp_data_function`, :meth:`_build_ocp_qp`)
        are assembled from.

        ``dz_{k+1} = Az_k dz_k + Bu_k du_k + b_k``, ``b_k = F(z_k, u_k) - z_{k+1}``; gradients
        ``q`` (of dz, N + 1 columns) and ``r`` (of du) of the Gauss-Newton cost; bounds of
        ``dz`` (the first column fixes ``dz_0 = z0 - z_0``) and ``du``; rate rows
        ``lg <= du_k - dz_k[nx:] <= ug``.
        """
        N, nz, nu, nx = self.settings.N, self.nz, self.nu, self.nx
        step = nz + nu
        stages = ca.reshape(w[: N * step], step, N)
        Z, U = stages[:nz, :], stages[nz:, :]
        Zall = ca.horzcat(Z, w[N * step :])
        Zn, Az, Bu = self.lin(Z, U)
        mask = ca.DM(np.r_[np.ones(nx), np.zeros(nz - nx)])
        E = (Zall - ca.repmat(ca.vertcat(r, ca.DM.zeros(nz - nx)), 1, N + 1)) * ca.repmat(
            mask, 1, N + 1
        )
        lbz, ubz = ca.DM(self.lbw[:nz]), ca.DM(self.ubw[:nz])
        t = {
            "Az": Az, "Bu": Bu, "b": Zn - Zall[:, 1:],
            "q": ca.horzcat(ca.mtimes(ca.DM(2 * self._Qz), E[:, :N]), ca.mtimes(ca.DM(2 * self._Pz), E[:, N])),
            "r": ca.mtimes(ca.DM(2 * self.R), U - ca.repmat(ur, 1, N)),
            "lbz": ca.horzcat(z0 - Zall[:, 0], ca.repmat(lbz, 1, N) - Zall[:, 1:]),
            "ubz": ca.horzcat(z0 - Zall[:, 0], ca.repmat(ubz, 1, N) - Zall[:, 1:]),
            "lbu": ca.repmat(ca.DM(self.u_lo), 1, N) - U,
            "ubu": ca.repmat(ca.DM(self.u_hi), 1, N) - U,
        }  # fmt: skip
        if self.rate:
            d = U - Z[nx:, :]
            t["lg"] = ca.repmat(ca.DM(-self.du), 1, N) - d
            t["ug"] = ca.repmat(ca.DM(self.du), 1, N) - d
        return t

    def _qp_data_function(self) -> ca.Function:
        """The RTI QP in the increment ``dw``: ``(w, z0, r, u_ref) -> (g, a, lba, uba, lbx, ubx)``.

        One MX Function (the Hessian ``H`` is constant) in the sparse layout of the whole
        ``dw`` (CasADi's conic interface, and :mod:`rbk_sym.mpc_export`'s qrqp for C).
        ``z0`` is the measured shooting state (``x0``, or ``[x0; u_prev]`` with rate bounds);
        ``a`` has the sparsity ``A_sp``.
        """
        N, nz, nu, nx = self.settings.N, self.nz, self.nu, self.nx
        w = ca.MX.sym("w", self.nw)
        z0, r, ur = ca.MX.sym("z0", nz), ca.MX.sym("r", nx), ca.MX.sym("u_ref", nu)
        t = self._stage_qp(w, z0, r, ur)
        # A's nonzeros in its fixed pattern: stage Jacobians, or the constant -I and rate entries.
        nnz, nAz = self.A_sp.nnz(), N * nz * nz
        index = nAz + N * nz * nu + np.arange(nnz)
        index[self._a_dst[0]] = self._a_src[0]
        index[self._a_dst[1]] = nAz + self._a_src[1]
        src = ca.vertcat(ca.vec(t["Az"]), ca.vec(t["Bu"]), ca.DM(self._a_vals))
        A = ca.MX(self.A_sp, src[index.tolist()])

        def interleave(zs: ca.MX, us: ca.MX) -> ca.MX:  # stage columns -> [z0, u0, ..., zN]
            return ca.vertcat(*[ca.vertcat(zs[:, k], us[:, k]) for k in range(N)], zs[:, N])

        # Dynamics rows A_k dz_k + B_k du_k - dz_{k+1} = -b_k, then the rate rows.
        lo = [t["lg"]] if self.rate else []
        hi = [t["ug"]] if self.rate else []
        lba = ca.vec(ca.vertcat(-t["b"], *lo))
        uba = ca.vec(ca.vertcat(-t["b"], *hi))
        return ca.Function(
            "rti_qp_data", [w, z0, r, ur],
            [interleave(t["q"], t["r"]), A, lba, uba, interleave(t["lbz"], t["lbu"]), interleave(t["ubz"], t["ubu"])],
            ["w", "z0", "r", "u_ref"], ["g", "a", "lba", "uba", "lbx", "ubx"],
        )  # fmt: skip

    def _a_map(self, pat_z: np.ndarray, pat_u: np.ndarray) -> None:
        """Where each nonzero of the QP's A comes from: dF/dz, dF/du, -I or the rate rows.

        Filled once; :meth:`_qp_data_function` gathers A's nonzeros with these indices.
        """
        N, nz, nu, nx, ng = self.settings.N, self.nz, self.nu, self.nx, self._ng_rows
        rows, cols = (np.array(v) for v in self.A_sp.get_triplet())
        pos = {(int(r), int(c)): i for i, (r, c) in enumerate(zip(rows, cols, strict=True))}
        dz, sz, du_, su, const_i, const_v = [], [], [], [], [], []
        for k in range(N):
            r0, c0 = k * (nz + ng), k * (nz + nu)
            for i, j in zip(*np.nonzero(pat_z), strict=True):
                dz.append(pos[(r0 + i, c0 + j)])
                sz.append(k * nz * nz + j * nz + i)  # column-major in the mapped output
            for i, j in zip(*np.nonzero(pat_u), strict=True):
                du_.append(pos[(r0 + i, c0 + nz + j)])
                su.append(k * nz * nu + j * nz + i)
            for i in range(nz):
                const_i.append(pos[(r0 + i, c0 + nz + nu + i)])
                const_v.append(-1.0)
            if self.rate:
                for i in range(nu):
                    const_i += [pos[(r0 + nz + i, c0 + nz + i)], pos[(r0 + nz + i, c0 + nx + i)]]
                    const_v += [1.0, -1.0]
        self._a_dst = (np.array(dz, dtype=int), np.array(du_, dtype=int))
        self._a_src = (np.array(sz, dtype=int), np.array(su, dtype=int))
        self._a_vals = np.zeros(self.A_sp.nnz())
        self._a_vals[np.array(const_i, dtype=int)] = const_v

    # --- solving ----------------------------------------------------------------------
    def _check(
        self, x0: ArrayLike, reference: ArrayLike, u_prev: ArrayLike | None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        x0a = np.asarray(x0, dtype=float).reshape(-1)
        ra = np.asarray(reference, dtype=float).reshape(-1)
        if x0a.shape != (self.nx,):
            raise ValueError(f"x0: must have {self.nx} entries (got {x0a.size})")
        if ra.shape != (self.nx,):
            raise ValueError(f"reference: must have {self.nx} entries (got {ra.size})")
        up = np.zeros(self.nu) if u_prev is None else np.asarray(u_prev, dtype=float).reshape(-1)
        return x0a, ra, up

    def initial_guess(self, x0: np.ndarray, u_prev: np.ndarray) -> np.ndarray:
        """Hold ``x0`` and zero input over the horizon (clipped into the bounds)."""
        z0 = np.r_[x0, u_prev] if self.rate else x0
        u0 = np.clip(np.zeros(self.nu), self.u_lo, self.u_hi)
        return np.concatenate([np.r_[z0, u0]] * self.settings.N + [z0])

    def _shift(self, w: np.ndarray) -> np.ndarray:
        """Warm start: drop the first interval, repeat the last input and state."""
        step = self.nz + self.nu
        return np.r_[w[step:], w[-step:]]

    def solve(
        self,
        x0: ArrayLike,
        reference: ArrayLike,
        u_prev: ArrayLike | None = None,
        u_ref: ArrayLike | None = None,
    ) -> tuple[np.ndarray, SolveInfo]:
        """First input of the optimal plan for state ``x0`` and state reference ``reference``.

        ``u_prev`` is the input applied last (for rate bounds), ``u_ref`` the input the
        ``R`` weight pulls towards (default 0, e.g. a trim thrust).
        """
        x0a, ra, up = self._check(x0, reference, u_prev)
        ura = np.zeros(self.nu) if u_ref is None else np.asarray(u_ref, dtype=float).reshape(-1)
        if ura.shape != (self.nu,):
            raise ValueError(f"u_ref: must have {self.nu} entries (got {ura.size})")
        z0 = np.r_[x0a, up] if self.rate else x0a
        w = self.initial_guess(x0a, up) if self._w is None else self._w
        t0 = time.perf_counter()
        if self.settings.solver == "rti":
            w_new, info = self._rti_step(w, z0, ra, ura)
        else:
            lbw, ubw = self.lbw.copy(), self.ubw.copy()
            lbw[: self.nz] = z0
            ubw[: self.nz] = z0
            args: dict[str, Any] = {
                "x0": w, "p": np.r_[ra, ura], "lbx": lbw, "ubx": ubw, "lbg": self.lbg, "ubg": self.ubg,
            }  # fmt: skip
            if self._lam is not None:
                args["lam_g0"] = self._lam
            sol = self.solver(**args)
            st = self.solver.stats()
            w_new = np.array(sol["x"]).ravel()
            self._lam = np.array(sol["lam_g"]).ravel()
            info = SolveInfo(
                0.0,
                int(st.get("iter_count", 0)),
                str(st.get("return_status", "")),
                float(sol["f"]),
                bool(st.get("success", False)),
            )
        info.solve_ms = 1e3 * (time.perf_counter() - t0)
        self._w = self._shift(w_new)
        self.last_plan = w_new
        # Interior-point solvers stop within their tolerance of a bound: never command past it.
        u0 = np.clip(w_new[self.nz : self.nz + self.nu], self.u_lo, self.u_hi)
        return u0, info

    def _cost(self, w: np.ndarray, r: np.ndarray, ur: np.ndarray) -> float:
        """The OCP's objective (``problem["f"]``) at the plan ``w``."""
        self._w_new[:] = w
        self._p[:] = np.r_[r, ur]
        self._cost_eval()
        return float(self._J[0])

    def _rti_step_ocp(
        self, w: np.ndarray, z0: np.ndarray, r: np.ndarray, ur: np.ndarray
    ) -> tuple[np.ndarray, SolveInfo]:
        N = self.settings.N
        self._in["w"][:], self._in["z0"][:], self._in["r"][:], self._in["u_ref"][:] = w, z0, r, ur
        self._fill()
        sol = self.solver.solve()
        dw = np.concatenate([np.hstack([sol.x[:N], sol.u]).ravel(), sol.x[N]])
        w_new = w + dw
        ok = sol.status in ("SUCCESS", "MAX_ITER")
        return w_new, SolveInfo(0.0, sol.iterations, sol.status, self._cost(w_new, r, ur), ok)

    def _rti_step(
        self, w: np.ndarray, z0: np.ndarray, r: np.ndarray, ur: np.ndarray
    ) -> tuple[np.ndarray, SolveInfo]:
        if self.settings.rti_qp == "hpipm":
            return self._rti_step_ocp(w, z0, r, ur)
        g, a, lba, uba, lbx, ubx = self.qp_data(w, z0, r, ur)
        sol = self.solver(h=self.H, g=g, a=a, lba=lba, uba=uba, lbx=lbx, ubx=ubx)
        st = self.solver.stats()
        w_new = w + np.asarray(sol["x"]).ravel()
        return w_new, SolveInfo(
            0.0,
            int(st.get("iter_count", 1) or 1),
            str(st.get("return_status", "")),
            self._cost(w_new, r, ur),
            bool(st.get("success", True)),
        )

    def reset(self) -> None:
        """Forget the warm start."""
        self._w = None
        self._lam = None
