"""NMPC from the marine-craft model: ``solve(x0, reference) -> (u0, info)``, warm-started.

A solve takes the measured state, a reference (one state, or one per stage: ``N + 1`` rows),
the online parameters (``params``, e.g. the current) and never returns NaN: a failed or
non-finite solve reports its status and commands the previous plan's next input.

The problem is :class:`~rbk_sym.mpc.ocp.Ocp` (validated once, solver-independent); the solver
one of :mod:`rbk_sym.mpc.solvers`: ``ipopt`` (the reference), ``fatrop``, or ``rti`` (one
Gauss-Newton QP per step, HPIPM).
"""

from __future__ import annotations

import time

import numpy as np
from numpy.typing import ArrayLike

from rbk_sym.marine.craft import StateSpace
from rbk_sym.mpc.ocp import (
    SOLVERS,
    NMPCSettings,
    Ocp,
    PathConstraint,
    bound_vectors,
    rk4_stage,
    weight_matrix,
    wrap_angle,
)
from rbk_sym.mpc.solvers import SolveInfo, make_solver

__all__ = [
    "NMPC",
    "SOLVERS",
    "NMPCSettings",
    "PathConstraint",
    "SolveInfo",
    "bound_vectors",
    "rk4_stage",
    "weight_matrix",
]


class NMPC:
    """An NMPC controller on a state-space model.

    ``ocp`` is the problem (its ``nlp`` is the CasADi NLP for users who extend it), ``solver``
    the :mod:`~rbk_sym.mpc.solvers` object; ``last_plan`` the plan of the last solve.
    """

    def __init__(self, ss: StateSpace, settings: NMPCSettings | None = None) -> None:
        self.ocp = Ocp.build(ss, settings)
        self.solver = make_solver(self.ocp)
        self._w: np.ndarray | None = None
        self.last_plan: np.ndarray | None = None

    @property
    def settings(self) -> NMPCSettings:
        """The settings the problem was built from."""
        return self.ocp.settings

    @staticmethod
    def _vector(v: ArrayLike | None, n: int, name: str, optional: bool = False) -> np.ndarray:
        if v is None and not optional:
            raise ValueError(f"{name}: must be given ({n} entries)")
        a = np.zeros(n) if v is None else np.asarray(v, dtype=float).reshape(-1)
        if a.shape != (n,):
            raise ValueError(f"{name}: must have {n} entries (got {a.size})")
        return a

    def initial_guess(self, x0: np.ndarray, u_prev: np.ndarray) -> np.ndarray:
        """Hold ``x0`` and zero input (clipped into the bounds), zero slacks, over the horizon."""
        o = self.ocp
        z0 = np.r_[x0, u_prev] if o.dims.rate else x0
        v0 = np.r_[
            np.clip(np.zeros(o.dims.n_u), o.constraints.u_lo, o.constraints.u_hi),
            np.zeros(o.dims.n_s),
        ]
        return np.concatenate([np.r_[z0, v0]] * o.dims.N + [z0])

    def _shift(self, w: np.ndarray) -> np.ndarray:
        """Warm start: drop the first interval, repeat the last input and state."""
        step = self.ocp.dims.nz + self.ocp.dims.nv
        return np.r_[w[step:], w[-step:]]

    def reference_trajectory(self, x0: np.ndarray, reference: ArrayLike) -> np.ndarray:
        """The reference as ``nx x (N + 1)`` columns, the heading unwrapped from ``x0``'s.

        One state is held over the horizon. A heading reference is taken modulo ``2 pi``
        nearest the measured heading, and each stage's nearest the stage before, so a turn
        goes the short way and a trajectory through +-pi has no jump.
        """
        o = self.ocp
        r = np.asarray(reference, dtype=float)
        if r.shape == (o.dims.nx,):
            r = np.tile(r, (o.dims.N + 1, 1))
        if r.shape != (o.dims.N + 1, o.dims.nx):
            raise ValueError(
                f"reference: must be {o.dims.nx} states or {o.dims.N + 1} rows of them (one per stage, "
                f"N + 1) (got shape {r.shape})"
            )
        if not np.all(np.isfinite(r)):
            raise ValueError("reference: must be finite")
        r = r.copy()
        if o.model.heading is not None:
            k, prev = o.model.heading, float(x0[o.model.heading])
            for j in range(o.dims.N + 1):
                r[j, k] = prev + wrap_angle(float(r[j, k] - prev))
                prev = float(r[j, k])
        return r.T

    def solve(
        self,
        x0: ArrayLike,
        reference: ArrayLike,
        u_prev: ArrayLike | None = None,
        u_ref: ArrayLike | None = None,
        params: ArrayLike | None = None,
    ) -> tuple[np.ndarray, SolveInfo]:
        """First input of the optimal plan for state ``x0`` and ``reference``.

        ``reference`` is one state or ``N + 1`` rows (:meth:`reference_trajectory`);
        ``u_prev`` the input applied last (rate bounds and the ``S`` weight), ``u_ref`` the
        input the ``R`` weight pulls towards (default 0, e.g. a trim thrust); ``params`` the
        online parameters in ``ocp.model.ss.param_names`` order (default: the vessel file's).
        """
        o = self.ocp
        x0a = self._vector(x0, o.dims.nx, "x0")
        up = self._vector(u_prev, o.dims.n_u, "u_prev", optional=True)
        ura = self._vector(u_ref, o.dims.n_u, "u_ref", optional=True)
        th = o.model.theta0 if params is None else self._vector(params, o.dims.n_p, "params")
        for name, v in (("x0", x0a), ("u_prev", up), ("u_ref", ura), ("params", th)):
            if not np.all(np.isfinite(v)):
                raise ValueError(f"{name}: must be finite (got {v.tolist()})")
        R = self.reference_trajectory(x0a, reference)
        z0 = np.r_[x0a, up] if o.dims.rate else x0a
        cold = self._w is None
        w = self.initial_guess(x0a, up) if self._w is None else self._w
        t0 = time.perf_counter()
        w_new, info = self.solver.step(w, z0, R, ura, th)
        if cold and o.settings.solver == "rti":  # iterate the first plan to convergence
            for _ in range(o.settings.rti_warmup - 1):
                if not np.all(np.isfinite(w_new)):
                    break
                w_prev = w_new
                w_new, info = self.solver.step(w_new, z0, R, ura, th)
                if np.abs(w_new - w_prev).max() <= 1e-9 * max(1.0, np.abs(w_new).max()):
                    break
        info.solve_ms = 1e3 * (time.perf_counter() - t0)
        if not (np.all(np.isfinite(w_new)) and np.isfinite(info.cost)):
            return self._fallback(w, info), info
        self._w = self._shift(w_new)
        self.last_plan = w_new
        # A QP whose iterations ran out commands the plan the step started from (the last plan,
        # shifted: it met the rate bounds); its unfinished iterate is the next warm start. As
        # the C controller (rbk-sym mpc-c --max-qp-iterations) does.
        budget = info.status == "MAX_ITER" and not cold and o.settings.solver == "rti"
        # Interior-point solvers stop within their tolerance of a bound: never command past it.
        u0 = np.clip(
            (w if budget else w_new)[o.dims.nz : o.dims.nz + o.dims.n_u],
            o.constraints.u_lo, o.constraints.u_hi,
        )  # fmt: skip
        return u0, info

    def _fallback(self, w: np.ndarray, info: SolveInfo) -> np.ndarray:
        """The command after a non-finite solve, which is reported as failed.

        It is the first input of the plan the solve started from (the previous plan, shifted),
        within the bounds; never NaN.
        """
        o = self.ocp
        info.success = False
        info.status = f"{info.status or 'failed'} (non-finite plan)"
        info.cost = float("nan")
        u = np.clip(
            np.nan_to_num(w[o.dims.nz : o.dims.nz + o.dims.n_u]),
            o.constraints.u_lo,
            o.constraints.u_hi,
        )
        self.reset()  # the next solve starts cold: the warm start led here
        return u

    def reset(self) -> None:
        """Forget the warm start."""
        self._w = None
        self.solver.reset()
