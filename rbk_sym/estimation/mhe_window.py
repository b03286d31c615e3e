"""The MHE's window (:mod:`rbk_sym.estimation.mhe`): buffers, linearization, QP, shift.

Its compiled linearization, its Gauss-Newton QP on HPIPM, the shift and the arrival cost.

Column ``k`` of ``Z`` (n x (N+1)) is node ``k``'s augmented state, of ``U`` the inputs held
into node ``k``; ``W`` (noisy states x N) the process noise of each interval; ``ysum`` and
``ycnt`` (sensor rows x (N+1)) each row's samples at each node, summed and counted; ``T`` the
nodes' times; ``prior`` the arrival cost's mean and covariance at node 0.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from rbk_sym.backend.compiled import bind
from rbk_sym.backend.hpipm import HpipmOcpQp
from rbk_sym.errors import NumericalError
from rbk_sym.estimation.ekf import ModelEKF
from rbk_sym.marine.kinematics import ssa

__all__ = ["Window", "window_functions"]


def window_functions(ekf: ModelEKF, N: int, dt: float) -> tuple[ca.Function, ca.Function]:
    """The window's and one node's CasADi Functions of the filter ``ekf``'s model and sensors.

    ``mhe_window(Z, U, theta, h) -> (Phi(z_k), A_k, y(z_k), dy/dz(z_k))`` over the ``N``
    intervals and ``N + 1`` nodes (``Phi`` RK4 in substeps of at most ``dt_max`` of the
    nominal ``dt``); ``mhe_node(z, u_in, u, theta, h) -> (Phi(z), A, y(z), dy/dz)`` at one.
    """
    ss, n = ekf.ss, ekf.n
    m = max(1, math.ceil(dt / ekf.settings.dt_max - 1e-9))
    z, u, h = ca.SX.sym("z", n), ca.SX.sym("u", ss.n_u), ca.SX.sym("h")
    th, u_in = ca.SX.sym("theta", ss.n_p), ca.SX.sym("u_in", ss.n_u)
    zk = z
    for _ in range(m):
        zk = ekf.step(zk, u, th, h / m)[0]
    phi = ca.Function("phi", [z, u, th, h], [zk, ca.jacobian(zk, z)])
    y = ca.vertcat(*[f(z, u, th)[0] for f in ekf.h.values()])
    hy = ca.Function("h_all", [z, u, th], [y, ca.jacobian(y, z)])
    Zs, Us = ca.MX.sym("Z", n, N + 1), ca.MX.sym("U", ss.n_u, N + 1)
    ths, hs = ca.MX.sym("theta", ss.n_p), ca.MX.sym("h", 1, N)
    Zn, A = phi.map(N, [False, False, True, False], [False, False], {})(
        Zs[:, :N], Us[:, 1:], ths, hs
    )
    Y, J = hy.map(N + 1, [False, False, True], [False, False], {})(Zs, Us, ths)
    F = ca.Function("mhe_window", [Zs, Us, ths, hs], [Zn, ca.densify(A), Y, ca.densify(J)])
    yn, Jn = hy(z, u_in, th)
    node = ca.Function("mhe_node", [z, u_in, u, th, h],
                       [zk, ca.densify(ca.jacobian(zk, z)), yn, ca.densify(Jn)])  # fmt: skip
    return F, node


class Window:
    """The window of ``N`` intervals of nominal length ``dt`` of the filter ``ekf``'s model.

    ``ib``, ``lo``, ``hi``: the bounded states and their bounds; ``compile``: the model and
    sensors compiled by the C compiler (else evaluated by CasADi).
    """

    def __init__(
        self, ekf: ModelEKF, N: int, dt: float, ib: list[int], lo: np.ndarray, hi: np.ndarray,
        compile: bool = True,
    ) -> None:  # fmt: skip
        self.ekf, self.N, self.dt, self.compile = ekf, N, dt, compile
        self.n, self.theta = ekf.n, ekf.theta
        self.ib, self.lo, self.hi = ib, lo, hi
        self.noisy = np.flatnonzero(np.diag(ekf.Qc) > 0)
        self._build()
        self.qp = HpipmOcpQp(
            [self.n] * (N + 1), [len(self.noisy)] * N + [0], [0] * (N + 1),
            [ib] * (N + 1), [[]] * (N + 1), iter_max=30,
        )  # fmt: skip

    def clear(self, z0: np.ndarray, P0: np.ndarray, t: float) -> None:
        """One node, ``z0`` at time ``t`` with the prior ``(z0, P0)``; no samples."""
        N = self.N
        self.T = [float(t)]
        for buf in (self._zbuf, self._ubuf):
            buf[:] = 0.0
        self.W = np.zeros((len(self.noisy), N))
        self.ysum = np.zeros((self.ny, N + 1))
        self.ycnt = np.zeros((self.ny, N + 1))
        self.set_prior(z0.copy(), P0.copy())  # node 0's, without its samples
        self.Z[:, 0] = z0

    def _build(self) -> None:
        """One compiled call for the window: ``Phi`` on each interval, every sensor at each node.

        ``(Z, U, theta, h) -> (Phi(z_k), A_k, y(z_k), dy/dz(z_k))`` over buffers this object
        keeps (column-major views ``Z``, ``U``, ``Zn``, ``Y``); ``A_k`` is written straight
        into HPIPM's buffer of the dynamics.
        """
        ss, n, N = self.ekf.ss, self.n, self.N
        F, node = window_functions(self.ekf, N, self.dt)
        self.rows, o = {}, 0
        for sensor in self.ekf.sensors:
            self.rows[sensor.name] = slice(o, o + sensor.size)
            o += sensor.size
        self.ny = ny = o
        self._zbuf, self._ubuf = np.zeros(n * (N + 1)), np.zeros(ss.n_u * (N + 1))
        self._hbuf, self._znbuf = np.zeros(N), np.zeros(n * N)
        self._ybuf, self._jbuf = np.zeros(ny * (N + 1)), np.zeros(ny * n * (N + 1))
        self.Z = self._zbuf.reshape(N + 1, n).T
        self.U = self._ubuf.reshape(N + 1, ss.n_u).T
        self.Zn = self._znbuf.reshape(N, n).T
        self.Y = self._ybuf.reshape(N + 1, ny).T
        self.J = self._jbuf.reshape(N + 1, n, ny)  # [k, j, i]: dy_i/dz_j at node k
        self._a_buf = np.zeros(n * n * N)
        th_buf = np.array(self.theta, dtype=float)
        self._window = bind(
            F, [self._zbuf, self._ubuf, th_buf, self._hbuf],
            [self._znbuf, self._a_buf, self._ybuf, self._jbuf], compile=self.compile,
        )  # fmt: skip
        self._nin = [np.zeros(n), np.zeros(ss.n_u), np.zeros(ss.n_u), th_buf, np.zeros(1)]
        self._nout = [np.zeros(n), np.zeros(n * n), np.zeros(ny), np.zeros(ny * n)]
        self._node = bind(node, self._nin, self._nout, compile=self.compile)
        self.compass = np.zeros(ny, dtype=bool)
        self._sigma2 = np.ones(ny)
        nw = len(self.noisy)
        B = np.zeros((N, nw, n))  # HPIPM's B_k (n x nw, column-major): the noisy states
        B[:, np.arange(nw), self.noisy] = 1.0
        self._B = B.ravel()
        self._rdiag = (np.arange(N)[:, None] * nw * nw + np.arange(nw) * (nw + 1)).ravel()
        for sensor in self.ekf.sensors:
            self.compass[self.rows[sensor.name]] = sensor.spec.angular
            self._sigma2[self.rows[sensor.name]] = max(sensor.noise_std, 1e-12) ** 2

    def open_node(self, k: int, t: float, u: np.ndarray) -> None:
        """Node ``k`` (the newest) at time ``t``, reached with ``u``, without samples yet."""
        self.T.append(t)
        del self.T[: max(0, len(self.T) - (self.N + 1))]
        self.ysum[:, k] = 0.0
        self.ycnt[:, k] = 0.0
        self.U[:, k] = u

    @property
    def t(self) -> float:
        """The newest node's time (s)."""
        return self.T[-1]

    def linearize(self) -> tuple[np.ndarray, np.ndarray]:
        """The window at ``_Z``: ``_Zn``, ``A``, and the sensors' Gauss-Newton terms.

        Per node ``k`` the Hessian ``sum n H'R^-1 H`` and the gradient ``-sum n H'R^-1 e``.
        """
        self._hbuf[:] = np.diff(self.T)
        self._window()
        here = self.ycnt > 0
        with np.errstate(over="ignore", invalid="ignore"):  # a wild sample: checked below
            e = np.where(here, self.ysum / np.maximum(self.ycnt, 1) - self.Y, 0.0)
            e[self.compass] = ssa(e[self.compass])
            Jw = self.J * (self.ycnt / self._sigma2[:, None]).T[:, None, :]
            Hs, gs = Jw @ self.J.transpose(0, 2, 1), -(Jw @ e.T[:, :, None])[:, :, 0]
        if not (np.all(np.isfinite(Hs)) and np.all(np.isfinite(gs))):
            raise NumericalError(
                f"estimator: the MHE's window at t = {self.t:g} s is not finite (a wild sample?)"
            )
        return Hs, gs

    def phi_at(self, z: np.ndarray, u_in: np.ndarray, u: np.ndarray, h: float) -> np.ndarray:
        """``Phi(z, u, h)`` (the one-node function's first output; ``u_in`` its inputs into z)."""
        for buf, v in zip(self._nin, (z, u_in, u, self.theta, h), strict=True):
            buf[:] = v
        self._node()
        return self._nout[0].copy()

    def at_node(
        self, z: np.ndarray, u_in: np.ndarray, u: np.ndarray, h: float
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(Phi(z, u, h), A, H'R^-1 H, -H'R^-1 e)`` at one node, ``u_in`` the inputs into it.

        The sensors' terms are of the window's node 0 (its samples).
        """
        n = self.n
        zn = self.phi_at(z, u_in, u, h)
        _, A, y, Jflat = self._nout
        J = Jflat.reshape(n, self.ny)  # [j, i]
        cnt = self.ycnt[:, 0]
        with np.errstate(over="ignore", invalid="ignore"):  # _shift checks what follows
            e = np.where(cnt > 0, self.ysum[:, 0] / np.maximum(cnt, 1) - y, 0.0)
            e[self.compass] = ssa(e[self.compass])
            Jw = J * (cnt / self._sigma2)
            return zn, A.reshape(n, n).T.copy(), Jw @ J.T, -(Jw @ e)

    def solve(self, iterations: int = 1) -> None:
        """The window's Gauss-Newton QP(s) by HPIPM, the solution moved by the increments."""
        N, n, nw, ib = self.N, self.n, len(self.noisy), self.ib
        zbar, Pinv = self.prior[0], self.prior_inv
        qd = np.diag(self.ekf.Qc)[self.noisy]
        d = self.qp.flat
        for _ in range(iterations):
            Hs, gs = self.linearize()
            b = self.Zn - self.Z[:, 1:]
            b[self.noisy] += self.W
            Hs[0] += Pinv
            gs[0] += Pinv @ (self.Z[:, 0] - zbar)
            Rw = 1.0 / (qd[:, None] * self._hbuf[None, :])  # nw x N, the noise's inverses
            d["A"][: N * n * n] = self._a_buf
            d["B"][: N * n * nw] = self._B
            d["b"][: N * n] = b.ravel(order="F")
            d["Q"][:] = Hs.ravel()
            d["q"][:] = gs.ravel()
            d["R"][self._rdiag] = Rw.ravel(order="F")
            d["r"][: N * nw] = (Rw * self.W).ravel(order="F")
            if ib:
                d["lbx"][:] = (self.lo[:, None] - self.Z[ib]).ravel(order="F")
                d["ubx"][:] = (self.hi[:, None] - self.Z[ib]).ravel(order="F")
            sol = self.qp.solve()
            if sol.status not in ("SUCCESS", "MAX_ITER") or not np.all(np.isfinite(sol.x)):
                raise NumericalError(f"estimator: the MHE's QP at t = {self.t:g} s: {sol.status}")
            self.Z += sol.x.T
            self.W += sol.u.T

    def set_prior(self, zbar: np.ndarray, Pbar: np.ndarray) -> None:
        """The arrival cost's mean and covariance (and the covariance's inverse, kept)."""
        self.prior = (zbar, Pbar)
        self.prior_inv = np.linalg.inv(Pbar)

    def shift(self) -> None:
        """Drop node 0: its arrival cost moves to node 1 by the EKF's update and prediction."""
        N, Z = self.N, self.Z
        zbar = self.prior[0]
        z1, A, H, g = self.at_node(Z[:, 0], self.U[:, 0], self.U[:, 1], self.T[1] - self.T[0])
        if not (np.all(np.isfinite(H)) and np.all(np.isfinite(g))):
            raise NumericalError(f"estimator: the MHE's arrival cost at t = {self.t:g} s")
        Ppost = np.linalg.inv(self.prior_inv + H)
        # the filtered estimate at node 0 (its samples only), linearized at the window's
        zpost = zbar + Ppost @ (H @ (Z[:, 0] - zbar) - g)
        P1 = A @ Ppost @ A.T + self.ekf.Qc * (self.T[1] - self.T[0])
        zbar1 = z1 + A @ (zpost - Z[:, 0])
        if not (np.all(np.isfinite(P1)) and np.all(np.isfinite(zbar1))):
            raise NumericalError(f"estimator: the MHE's arrival cost at t = {self.t:g} s")
        self.set_prior(zbar1, 0.5 * (P1 + P1.T))
        Z[:, :N] = Z[:, 1:].copy()
        self.U[:, :N] = self.U[:, 1:].copy()
        self.W[:, : N - 1] = self.W[:, 1:].copy()
        self.W[:, N - 1] = 0.0
        self.ysum[:, :N] = self.ysum[:, 1:].copy()
        self.ycnt[:, :N] = self.ycnt[:, 1:].copy()

    def covariance(self) -> np.ndarray:
        """The covariance at the newest node: a Kalman recursion over the window's linearization."""
        N, n = self.N, self.n
        Hs, _ = self.linearize()
        P = self.prior[1]
        for k in range(N + 1):
            P = np.linalg.inv(np.linalg.inv(P) + Hs[k])
            if k < N:
                A = self._a_buf[k * n * n : (k + 1) * n * n].reshape(n, n).T
                P = A @ P @ A.T + self.ekf.Qc * self._hbuf[k]
        return P
