"""The NMPC's solvers, each built from an :class:`~rbk_sym.mpc.ocp.Ocp`.

``step(w, z0, r, u_ref) -> (w_new, info)`` takes a guess of the plan ``w``, the measured
shooting state ``z0``, the state reference and the input reference:

- :class:`NlpSolver`: ipopt (exact Hessian, the reference) or fatrop (structure-exploiting
  interior point), through CasADi's ``nlpsol``, warm-started with the last multipliers;
- :class:`RtiHpipm`: SQP real-time iteration, one Gauss-Newton QP per step given to HPIPM's
  OCP-QP API directly (:mod:`rbk_sym.mpc.hpipm`), its stage data compiled to C and written
  into HPIPM's buffers (:mod:`rbk_sym.backend.compiled`);
- :class:`RtiConic`: the same QP, as one sparse matrix, through CasADi's ``conic`` to HPIPM.
"""

from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

from rbk_sym.backend.compiled import bind
from rbk_sym.mpc.ocp import Ocp
from rbk_sym.mpc.rti_qp import gauss_newton_weights, linearization, sparse_qp, stage_qp

__all__ = ["NlpSolver", "RtiConic", "RtiHpipm", "SolveInfo", "make_solver"]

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


@dataclass
class SolveInfo:
    """What one ``solve`` did: wall time, iterations, status, predicted cost."""

    solve_ms: float
    iterations: int
    status: str
    cost: float
    success: bool


class NlpSolver:
    """ipopt or fatrop on the whole NLP."""

    def __init__(self, ocp: Ocp) -> None:
        s = ocp.settings
        opts: dict[str, Any]
        if s.solver == "ipopt":
            opts = {"ipopt": {"print_level": 0, "tol": 1e-10, "sb": "yes"}, "print_time": False}
        else:
            opts = {
                "structure_detection": "auto",
                "equality": ocp.equality,
                "fatrop": {"print_level": 0, "tol": 1e-10},
                "print_time": False,
            }
        for k, v in s.solver_options.items():
            opts[k] = (
                {**opts[k], **v} if isinstance(v, dict) and isinstance(opts.get(k), dict) else v
            )
        self.ocp = ocp
        self.solver = ca.nlpsol("nmpc", s.solver, ocp.nlp, opts)
        self._lam: np.ndarray | None = None

    def step(
        self, w: np.ndarray, z0: np.ndarray, r: np.ndarray, ur: np.ndarray
    ) -> tuple[np.ndarray, SolveInfo]:
        """Solve the NLP from the guess ``w`` with ``z_0`` fixed to ``z0``."""
        o = self.ocp
        lbw, ubw = o.lbw.copy(), o.ubw.copy()
        lbw[: o.nz] = z0
        ubw[: o.nz] = z0
        args: dict[str, Any] = {
            "x0": w, "p": np.r_[r, ur], "lbx": lbw, "ubx": ubw, "lbg": o.lbg, "ubg": o.ubg,
        }  # fmt: skip
        if self._lam is not None:
            args["lam_g0"] = self._lam
        sol = self.solver(**args)
        st = self.solver.stats()
        self._lam = np.array(sol["lam_g"]).ravel()
        info = SolveInfo(0.0, int(st.get("iter_count", 0)), str(st.get("return_status", "")),
                         float(sol["f"]), bool(st.get("success", False)))  # fmt: skip
        return np.array(sol["x"]).ravel(), info

    def reset(self) -> None:
        """Forget the multipliers."""
        self._lam = None


class _Rti:
    """What both RTI solvers share: the OCP's own objective at the new plan, compiled."""

    def __init__(self, ocp: Ocp) -> None:
        self.ocp = ocp
        self._w_new, self._p, self._J = np.zeros(ocp.nw), np.zeros(ocp.nx + ocp.n_u), np.zeros(1)
        J = ca.Function("J", [ocp.nlp["x"], ocp.nlp["p"]], [ocp.nlp["f"]])
        self._cost_eval = bind(J, [self._w_new, self._p], [self._J], compile=ocp.settings.jit)

    def cost(self, w: np.ndarray, r: np.ndarray, ur: np.ndarray) -> float:
        """The OCP's objective (``nlp["f"]``) at the plan ``w``."""
        self._w_new[:] = w
        self._p[:] = np.r_[r, ur]
        self._cost_eval()
        return float(self._J[0])

    def reset(self) -> None:
        """Nothing to forget: a QP has no warm start here."""


class RtiConic(_Rti):
    """One Gauss-Newton QP per step, sparse, through CasADi's ``conic`` to HPIPM."""

    def __init__(self, ocp: Ocp) -> None:
        super().__init__(ocp)
        s = ocp.settings
        lin = linearization(ocp, dict(JIT) if s.jit else {})
        self.qp = sparse_qp(ocp, lin)
        N, nz, nu = ocp.N, ocp.nz, ocp.n_u
        ng = nu if ocp.rate else 0
        qp_opts: dict[str, Any] = {
            "N": N, "nx": [nz] * (N + 1), "nu": [nu] * N + [0], "ng": [ng] * N + [0],
            "hpipm": {"mode": "speed"},  # same solutions here, far fewer cold-start iterations
            "print_problem": False, "error_on_fail": False, **s.solver_options,
        }  # fmt: skip
        self.solver = ca.conic(
            "rti_qp", "hpipm", {"h": self.qp.H.sparsity(), "a": self.qp.A_sp}, qp_opts
        )

    def step(
        self, w: np.ndarray, z0: np.ndarray, r: np.ndarray, ur: np.ndarray
    ) -> tuple[np.ndarray, SolveInfo]:
        """One QP about ``w``; the new plan is ``w + dw``."""
        g, a, lba, uba, lbx, ubx = self.qp.data(w, z0, r, ur)
        sol = self.solver(h=self.qp.H, g=g, a=a, lba=lba, uba=uba, lbx=lbx, ubx=ubx)
        st = self.solver.stats()
        w_new = w + np.asarray(sol["x"]).ravel()
        info = SolveInfo(0.0, int(st.get("iter_count", 1) or 1), str(st.get("return_status", "")),
                         self.cost(w_new, r, ur), bool(st.get("success", True)))  # fmt: skip
        return w_new, info


class RtiHpipm(_Rti):
    """One Gauss-Newton QP per step in HPIPM's OCP-QP form: stage ``k`` has ``dz_k``, ``du_k``.

    The constant data (Hessian blocks, the rate rows' ``C`` and ``D``) are set once; a step
    fills the linearization, gradients and bounds through one compiled function.
    """

    def __init__(self, ocp: Ocp) -> None:
        from rbk_sym.mpc.hpipm import HpipmOcpQp

        super().__init__(ocp)
        s, N, nz, nu, nx = ocp.settings, ocp.N, ocp.nz, ocp.n_u, ocp.nx
        ng = nu if ocp.rate else 0
        ix = np.flatnonzero(np.isfinite(ocp.x_lo) | np.isfinite(ocp.x_hi)).tolist()
        iu = np.flatnonzero(np.isfinite(ocp.u_lo) | np.isfinite(ocp.u_hi)).tolist()
        # speed_abs: the same solutions here as "speed" in fewer flops per iteration. The
        # tolerances are absolute: with R = 1e-6 the input gradients are ~1e-3, so 1e-10.
        opts = {"mode": "speed_abs", "tol": 1e-10, **s.solver_options}
        qp = HpipmOcpQp([nz] * (N + 1), [nu] * N + [0], [ng] * N + [0],
                        [list(range(nz))] + [ix] * N, [iu] * N + [[]], **opts)  # fmt: skip
        Qz, Pz = gauss_newton_weights(ocp)
        for k in range(N):
            qp.data["Q"][k][:] = (2 * Qz).ravel(order="F")
            qp.data["R"][k][:] = (2 * ocp.R).ravel(order="F")
            if ocp.rate:
                C = np.zeros((nu, nz))
                C[:, nx:] = -np.eye(nu)
                qp.data["C"][k][:] = C.ravel(order="F")
                qp.data["D"][k][:] = np.eye(nu).ravel(order="F")
        qp.data["Q"][N][:] = (2 * Pz).ravel(order="F")
        self.solver = qp
        self._in = {
            "w": np.zeros(ocp.nw),
            "z0": np.zeros(nz),
            "r": np.zeros(nx),
            "u_ref": np.zeros(nu),
        }
        self._fill = self._compile_fill(ix, iu)

    def _compile_fill(self, ix: list[int], iu: list[int]) -> Any:
        """The compiled function that fills HPIPM's stage buffers.

        The stage terms, evaluated (compiled C when a compiler is there) straight into
        HPIPM's buffers: column-major stage columns are HPIPM's stage layout.
        """
        ocp, qp = self.ocp, self.solver
        N, nz, nu = ocp.N, ocp.nz, ocp.n_u
        fl = qp.flat
        w, z0 = ca.MX.sym("w", ocp.nw), ca.MX.sym("z0", nz)
        r, ur = ca.MX.sym("r", ocp.nx), ca.MX.sym("u_ref", nu)
        t = stage_qp(ocp, linearization(ocp), w, z0, r, ur)
        outs = [
            (t["Az"], fl["A"][: N * nz * nz]), (t["Bu"], fl["B"][: N * nz * nu]),
            (t["b"], fl["b"][: N * nz]), (t["q"], fl["q"][: (N + 1) * nz]), (t["r"], fl["r"][: N * nu]),
            (t["lbz"][:, 0], qp.data["lbx"][0]), (t["ubz"][:, 0], qp.data["ubx"][0]),
        ]  # fmt: skip
        if ix:
            n = len(ix)
            outs += [(t["lbz"][ix, 1:], fl["lbx"][nz : nz + N * n]),
                     (t["ubz"][ix, 1:], fl["ubx"][nz : nz + N * n])]  # fmt: skip
        if iu:
            outs += [(t["lbu"][iu, :], fl["lbu"][: N * len(iu)]),
                     (t["ubu"][iu, :], fl["ubu"][: N * len(iu)])]  # fmt: skip
        if ocp.rate:
            outs += [(t["lg"], fl["lg"][: N * nu]), (t["ug"], fl["ug"][: N * nu])]
        f = ca.Function("rti_stage_qp", [w, z0, r, ur], [ca.densify(e) for e, _ in outs])
        return bind(f, list(self._in.values()), [buf for _, buf in outs], compile=ocp.settings.jit)

    def step(
        self, w: np.ndarray, z0: np.ndarray, r: np.ndarray, ur: np.ndarray
    ) -> tuple[np.ndarray, SolveInfo]:
        """One QP about ``w``; the new plan is ``w + dw``."""
        N = self.ocp.N
        self._in["w"][:], self._in["z0"][:], self._in["r"][:], self._in["u_ref"][:] = w, z0, r, ur
        self._fill()
        sol = self.solver.solve()
        w_new = w + np.concatenate([np.hstack([sol.x[:N], sol.u]).ravel(), sol.x[N]])
        ok = sol.status in ("SUCCESS", "MAX_ITER")
        return w_new, SolveInfo(0.0, sol.iterations, sol.status, self.cost(w_new, r, ur), ok)


def make_solver(ocp: Ocp) -> NlpSolver | RtiHpipm | RtiConic:
    """The solver ``ocp.settings`` asks for."""
    s = ocp.settings
    if s.solver != "rti":
        return NlpSolver(ocp)
    return RtiHpipm(ocp) if s.rti_qp == "hpipm" else RtiConic(ocp)
