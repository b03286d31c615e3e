"""The NMPC's solvers, each built from an :class:`~rbk_sym.mpc.ocp.Ocp`.

``step(w, z0, R, u_ref, theta) -> (w_new, info)`` takes a guess of the plan ``w``, the
measured shooting state ``z0``, the state reference of each stage (``nx x (N + 1)``), the input
reference and the online parameters:

- :class:`NlpSolver`: ipopt (exact Hessian, the reference) or fatrop (structure-exploiting
  interior point), through CasADi's ``nlpsol``, warm-started with the last multipliers;
- :class:`RtiHpipm`: SQP real-time iteration, one Gauss-Newton QP per step given to HPIPM's
  OCP-QP API directly (:mod:`rbk_sym.backend.hpipm`), its stage data compiled to C and written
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
from rbk_sym.mpc.rti_qp import linearization, sparse_qp, stage_qp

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
        # expand: the MX graph of the stages as one SX graph, whose exact Hessian evaluates
        # in a fraction of the MX one's time (the NPS AUV II's default scenario: half)
        # show_eval_warnings off: a NaN of a diverging step is the status's, reported once
        if s.solver == "ipopt":
            opts = {"ipopt": {"print_level": 0, "tol": 1e-10, "sb": "yes"}, "print_time": False,
                    "expand": True, "show_eval_warnings": False}  # fmt: skip
        else:
            opts = {
                "expand": True,
                "structure_detection": "auto",
                "equality": ocp.nlp.equality,
                "fatrop": {"print_level": 0, "tol": 1e-10},
                "print_time": False,
                "show_eval_warnings": False,
            }
        for k, v in s.solver_options.items():
            opts[k] = (
                {**opts[k], **v} if isinstance(v, dict) and isinstance(opts.get(k), dict) else v
            )
        self.ocp = ocp
        self.solver = ca.nlpsol("nmpc", s.solver, ocp.nlp.problem, opts)
        self._lam: np.ndarray | None = None

    def step(
        self, w: np.ndarray, z0: np.ndarray, R: np.ndarray, ur: np.ndarray, th: np.ndarray
    ) -> tuple[np.ndarray, SolveInfo]:
        """Solve the NLP from the guess ``w`` with ``z_0`` fixed to ``z0``."""
        o = self.ocp
        lbw, ubw = o.constraints.lbw.copy(), o.constraints.ubw.copy()
        lbw[: o.dims.nz] = z0
        ubw[: o.dims.nz] = z0
        args: dict[str, Any] = {
            "x0": w, "p": _params(R, ur, th), "lbx": lbw, "ubx": ubw, "lbg": o.nlp.lbg, "ubg": o.nlp.ubg,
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


def _params(R: np.ndarray, ur: np.ndarray, th: np.ndarray) -> np.ndarray:
    """The NLP's parameter vector ``[vec(R); u_ref; theta]`` (``R`` column-major)."""
    return np.r_[np.asarray(R).ravel(order="F"), ur, th]


class _Rti:
    """What both RTI solvers share: the OCP's own objective at the new plan, compiled."""

    def __init__(self, ocp: Ocp) -> None:
        self.ocp = ocp
        n_par = ocp.dims.n_ref + ocp.dims.n_p
        self._w_new, self._p, self._J = np.zeros(ocp.dims.nw), np.zeros(n_par), np.zeros(1)
        J = ca.Function("J", [ocp.nlp.problem["x"], ocp.nlp.problem["p"]], [ocp.nlp.problem["f"]])
        self._cost_eval = bind(J, [self._w_new, self._p], [self._J], compile=ocp.settings.jit)

    def cost(self, w: np.ndarray, R: np.ndarray, ur: np.ndarray, th: np.ndarray) -> float:
        """The OCP's objective (``nlp["f"]``) at the plan ``w``."""
        self._w_new[:] = w
        self._p[:] = _params(R, ur, th)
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
        d = ocp.dims
        qp_opts: dict[str, Any] = {
            "N": d.N, "nx": d.stage_nz, "nu": d.stage_nv, "ng": d.stage_ng,
            "hpipm": {"mode": "speed"},  # same solutions here, far fewer cold-start iterations
            "print_problem": False, "error_on_fail": False, **s.solver_options,
        }  # fmt: skip
        self.solver = ca.conic("rti_qp", "hpipm", {"h": self.qp.H_sp, "a": self.qp.A_sp}, qp_opts)

    def step(
        self, w: np.ndarray, z0: np.ndarray, R: np.ndarray, ur: np.ndarray, th: np.ndarray
    ) -> tuple[np.ndarray, SolveInfo]:
        """One QP about ``w``; the new plan is ``w + dw``."""
        h, g, a, lba, uba, lbx, ubx = self.qp.data(w, z0, R, ur, th)
        sol = self.solver(h=h, g=g, a=a, lba=lba, uba=uba, lbx=lbx, ubx=ubx)
        st = self.solver.stats()
        w_new = w + np.asarray(sol["x"]).ravel()
        info = SolveInfo(0.0, int(st.get("iter_count", 1) or 1), str(st.get("return_status", "")),
                         self.cost(w_new, R, ur, th), bool(st.get("success", True)))  # fmt: skip
        return w_new, info


class RtiHpipm(_Rti):
    """One Gauss-Newton QP per step in HPIPM's OCP-QP form: stage ``k`` has ``dz_k``, ``dv_k``.

    A step fills the linearization, the Gauss-Newton Hessian blocks, gradients, bounds and
    constraint rows through one compiled function, straight into HPIPM's buffers.
    """

    def __init__(self, ocp: Ocp) -> None:
        from rbk_sym.backend.hpipm import HpipmOcpQp

        super().__init__(ocp)
        s, d = ocp.settings, ocp.dims
        # speed_abs: the same solutions here as "speed" in fewer flops per iteration. The
        # tolerances are absolute: with R = 1e-6 the input gradients are ~1e-3, so 1e-10.
        opts = hpipm_options(s.solver_options)
        self.solver = HpipmOcpQp(d.stage_nz, d.stage_nv, d.stage_ng, d.stage_idxbz,
                                 d.stage_idxbv, **opts)  # fmt: skip
        self._in = {
            "w": np.zeros(d.nw), "z0": np.zeros(d.nz), "r": np.zeros(d.nx * (d.N + 1)),
            "u_ref": np.zeros(d.n_u), "theta": np.zeros(d.n_p),
        }  # fmt: skip
        self._fill = self._compile_fill()

    def _compile_fill(self) -> Any:
        """The compiled function that fills HPIPM's stage buffers.

        Column-major stage blocks are HPIPM's stage layout, so each field of stages
        ``k0..k1`` is one contiguous slice of its flat buffer.
        """
        ocp, qp = self.ocp, self.solver
        N, nz, nv, ng, nr = ocp.dims.N, ocp.dims.nz, ocp.dims.nv, ocp.dims.ng, ocp.dims.n_rate
        ix, iv = list(ocp.dims.idxbz), list(ocp.dims.idxbv)
        w, z0 = ca.MX.sym("w", ocp.dims.nw), ca.MX.sym("z0", nz)
        r = ca.MX.sym("r", ocp.dims.nx * (N + 1))
        R = ca.reshape(r, ocp.dims.nx, N + 1)
        ur, th = ca.MX.sym("u_ref", ocp.dims.n_u), ca.MX.sym("theta", ocp.dims.n_p)
        t = stage_qp(ocp, linearization(ocp), w, z0, R, ur, th)

        def seg(name: str, k0: int, k1: int) -> np.ndarray:
            views = qp.data[name][k0:k1]
            start = views[0].ctypes.data - qp.flat[name].ctypes.data
            n = sum(v.size for v in views)
            return qp.flat[name][start // 8 : start // 8 + n]

        outs = [
            (t["A"], seg("A", 0, N)), (t["B"], seg("B", 0, N)), (t["b"], seg("b", 0, N)),
            (t["Hzz"], seg("Q", 0, N + 1)), (t["Hvz"], seg("S", 0, N)), (t["Hvv"], seg("R", 0, N)),
            (t["gz"], seg("q", 0, N + 1)), (t["gv"], seg("r", 0, N)),
            (t["lbz"][:, 0], qp.data["lbx"][0]), (t["ubz"][:, 0], qp.data["ubx"][0]),
        ]  # fmt: skip
        if ix:
            outs += [
                (t["lbz"][ix, 1:], seg("lbx", 1, N + 1)),
                (t["ubz"][ix, 1:], seg("ubx", 1, N + 1)),
            ]
        if iv:
            outs += [(t["lbv"][iv, :], seg("lbu", 0, N)), (t["ubv"][iv, :], seg("ubu", 0, N))]
        if nr:  # stage 0: the rate rows only
            outs += [(t["C"][:nr, :nz], qp.data["C"][0]), (t["D"][:nr, :nv], qp.data["D"][0]),
                     (t["lg"][:nr, 0], qp.data["lg"][0]), (t["ug"][:nr, 0], qp.data["ug"][0])]  # fmt: skip
        if ng and N > 1:
            outs += [(t["C"][:, nz:], seg("C", 1, N)), (t["D"][:, nv:], seg("D", 1, N)),
                     (t["lg"][:, 1:], seg("lg", 1, N)), (t["ug"][:, 1:], seg("ug", 1, N))]  # fmt: skip
        for e, buf in outs:
            if e.numel() != buf.size:
                raise RuntimeError(f"internal: a QP field of {e.numel()} entries into {buf.size}")
        f = ca.Function("rti_stage_qp", [w, z0, r, ur, th], [ca.densify(e) for e, _ in outs])
        return bind(f, list(self._in.values()), [buf for _, buf in outs], compile=ocp.settings.jit)

    def step(
        self, w: np.ndarray, z0: np.ndarray, R: np.ndarray, ur: np.ndarray, th: np.ndarray
    ) -> tuple[np.ndarray, SolveInfo]:
        """One QP about ``w``; the new plan is ``w + dw``."""
        N = self.ocp.dims.N
        i = self._in
        i["w"][:], i["z0"][:], i["u_ref"][:], i["theta"][:] = w, z0, ur, th
        i["r"][:] = np.asarray(R).ravel(order="F")
        self._fill()
        sol = self.solver.solve()
        w_new = w + np.concatenate([np.hstack([sol.x[:N], sol.u]).ravel(), sol.x[N]])
        ok = sol.status in ("SUCCESS", "MAX_ITER")
        return w_new, SolveInfo(0.0, sol.iterations, sol.status, self.cost(w_new, R, ur, th), ok)


#: What :class:`RtiHpipm` passes to HPIPM, and the options it takes.
HPIPM_DEFAULTS: dict[str, Any] = {"mode": "speed_abs", "tol": 1e-10, "iter_max": 50}


def hpipm_options(solver_options: dict[str, Any]) -> dict[str, Any]:
    """HPIPM's ``mode``, ``tol`` and ``iter_max`` for RTI, checked (``ValueError`` names the key)."""
    from rbk_sym.backend.hpipm import MODES

    bad = sorted(set(solver_options) - set(HPIPM_DEFAULTS))
    if bad:
        raise ValueError(
            f"solver_options.{bad[0]}: RTI with HPIPM takes {', '.join(HPIPM_DEFAULTS)}"
        )
    o = {**HPIPM_DEFAULTS, **solver_options}
    if o["mode"] not in MODES:
        raise ValueError(
            f"solver_options.mode: must be one of {', '.join(MODES)} (got {o['mode']!r})"
        )
    if not (isinstance(o["iter_max"], int) and o["iter_max"] >= 1):
        raise ValueError(
            f"solver_options.iter_max: must be an integer >= 1 (got {o['iter_max']!r})"
        )
    if not (isinstance(o["tol"], (int, float)) and np.isfinite(o["tol"]) and o["tol"] > 0):
        raise ValueError(f"solver_options.tol: must be a number > 0 (got {o['tol']!r})")
    return o


def make_solver(ocp: Ocp) -> NlpSolver | RtiHpipm | RtiConic:
    """The solver ``ocp.settings`` asks for."""
    s = ocp.settings
    if s.solver != "rti":
        return NlpSolver(ocp)
    return RtiHpipm(ocp) if s.rti_qp == "hpipm" else RtiConic(ocp)
