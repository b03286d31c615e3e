"""Multiple shooting's intervals of an output-error fit, compiled: states, outputs, sensitivities.

An interval starts at a node ``s`` and runs ``K`` samples of the log's step ``dt`` (classic
RK4 in ``m`` substeps a sample, the input held over each sample). For each sample ``i`` it
gives the outputs ``y_i = h(x_i, u_i, q)`` and their Jacobian in ``[s; q]``; at the end, the
state and its Jacobian ``[Phi_s, Phi_q]`` (forward sensitivities, ``S_{i+1} = A_i S_i +
[0, B_i]``). One CasADi Function of one interval is compiled once and called on each interval's
slices of the run's arrays.
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from typing import Any

import casadi as ca
import numpy as np

from rbk_sym.backend.compiled import CompiledFunction, bind
from rbk_sym.identify.output_error.model import OEModel
from rbk_sym.marine.manoeuvres import rk4_step

__all__ = ["Intervals"]


def _interval_function(model: OEModel, K: int, dt: float) -> ca.Function:
    nx, nq, nz = model.nx, model.nq, model.nx + model.nq
    nu = len(model.input_names)
    x, u, q = ca.SX.sym("x", nx), ca.SX.sym("u", nu), ca.SX.sym("q", nq)
    S = ca.SX.sym("S", nx, nz)
    xn = rk4_step(model.f, x, u, q, dt)
    y = model.h(x, u, q)
    zeros = ca.SX.zeros(nx, nx)
    Sn = ca.jacobian(xn, x) @ S + ca.horzcat(zeros, ca.jacobian(xn, q))
    dY = ca.jacobian(y, x) @ S + ca.horzcat(ca.SX.zeros(y.numel(), nx), ca.jacobian(y, q))
    step = ca.Function("oe_step", [x, S, u, q], [xn, Sn, y, dY])
    acc = step.mapaccum("oe_acc", K, 2)
    s, U, qm = ca.MX.sym("s", nx), ca.MX.sym("U", nu, K), ca.MX.sym("q", nq)
    S0 = ca.horzcat(ca.MX.eye(nx), ca.MX.zeros(nx, nq))
    X, Sk, Y, dYk = acc(s, S0, U, ca.repmat(qm, 1, K))
    return ca.Function("oe_interval", [s, U, qm], [X[:, -1], Sk[:, -nz:], Y, ca.densify(dYk)])


#: The compiled interval of each (model, K, dt): the model kept alive with it
_KERNELS: dict[tuple[int, int, float, bool], tuple[OEModel, list[Any]]] = {}


class Intervals:
    """Every interval of a run, evaluated at its nodes ``s`` and parameters ``q``.

    After :meth:`evaluate`, ``x_end[j]`` (nx) and ``S_end[j]`` (nz x nx, ``S^T``) are interval
    ``j``'s end and sensitivities, ``Y[j]`` (K x ny) the outputs of its samples and ``dY[j]``
    (K x nz x ny) their Jacobians, transposed (``nz = nx + nq``).
    """

    def __init__(self, model: OEModel, K: int, dt: float, U: np.ndarray, compile: bool = True):
        self.model, self.K = model, K
        nx, nz, ny = model.nx, model.nx + model.nq, len(model.y_std)
        n = U.shape[0] // K
        self.n = n
        self.U = np.ascontiguousarray(U[: n * K].reshape(n, K, -1))
        self.x_end = np.zeros((n, nx))
        self.S_end = np.zeros((n, nz, nx))
        self.Y = np.zeros((n, K, ny))
        self.dY = np.zeros((n, K, nz, ny))
        key = (id(model), K, dt, compile)
        if key not in _KERNELS:  # compiled once per model and interval (the compiler's seconds)

            def buffers() -> tuple[list[np.ndarray], list[np.ndarray]]:
                return ([np.zeros(nx), np.zeros((K, self.U.shape[2])), np.zeros(model.nq)],
                        [np.zeros(nx), np.zeros((nz, nx)), np.zeros((K, ny)),
                         np.zeros((K, nz, ny))])  # fmt: skip

            ins, outs = buffers()
            f = bind(_interval_function(model, K, dt), ins, outs, compile=compile)
            kernels = [(f, ins, outs)]
            if isinstance(f, CompiledFunction):  # a second thread's: ctypes lets go of the GIL
                ins2, outs2 = buffers()
                kernels.append((f.clone(ins2, outs2), ins2, outs2))
            _KERNELS[key] = (model, kernels)
        self._kernels = _KERNELS[key][1]
        self._f, self._ins, self._outs = self._kernels[0]
        self._s, self._q = self._ins[0], self._ins[2]

    def evaluate_one(self, j: int, s: np.ndarray, q: np.ndarray) -> None:
        """Run interval ``j`` from ``s`` with ``q`` (fills its rows of the arrays)."""
        self._q[:] = q
        self._s[:] = s
        self._ins[1][:] = self.U[j]
        self._f()
        self.x_end[j], self.S_end[j], self.Y[j], self.dY[j] = self._outs

    def evaluate(self, s: np.ndarray, q: np.ndarray) -> None:
        """Run every interval ``j`` from ``s[j]`` with ``q[j]`` (fills the arrays)."""
        parts = np.array_split(np.arange(self.n), len(self._kernels))

        def run(kernel: tuple[Any, list[np.ndarray], list[np.ndarray]], js: np.ndarray) -> None:
            f, ins, outs = kernel
            for j in js:
                ins[0][:], ins[1][:], ins[2][:] = s[j], self.U[j], q[j]
                f()
                self.x_end[j], self.S_end[j], self.Y[j], self.dY[j] = outs

        if len(parts) == 1 or self.n < 8:
            run(self._kernels[0], np.arange(self.n))
            return
        with ThreadPoolExecutor(len(parts)) as pool:
            list(pool.map(run, self._kernels, parts))

    def simulate(self, s0: np.ndarray, q: np.ndarray) -> np.ndarray:
        """The outputs (n x K x ny) of one run from ``s0`` through every interval in turn."""
        x = np.asarray(s0, dtype=float).copy()
        for j in range(self.n):
            self.evaluate_one(j, x, q)
            x = self.x_end[j].copy()
        return self.Y.copy()
