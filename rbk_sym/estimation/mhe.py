"""A moving-horizon estimator on the model's EKF pieces, solved by RTI on HPIPM.

The window holds ``N + 1`` nodes (the times of :meth:`ModelMHE.predict`) and the ``N`` intervals
between them. Its unknowns are the augmented states ``z_0..z_N`` of
:class:`~rbk_sym.estimation.ekf.ModelEKF` (the model's ``x``, gyro and accelerometer biases,
wave states) and a process noise ``w_k`` on each interval, entering as ``z_{k+1} = Phi(z_k, u_k,
h_k) + G w_k`` (``Phi`` the EKF's RK4 map over the interval, ``G`` the states with process
noise). The cost (Rao, Rawlings and Mayne 2003)::

    |z_0 - zbar_0|^2_{Pbar^-1} + sum_k |w_k|^2_{(Q_c h_k)^-1}
        + sum_k sum_s n_ks |ybar_ks - h_s(z_k)|^2_{R_s^-1}

with ``ybar_ks`` the mean of sensor ``s``'s ``n_ks`` samples taken at node ``k`` (a compass's
residual wrapped), and bounds on states by name (a bias, a speed). Each new node costs one
Gauss-Newton QP in the increments (real-time iteration: the window shifted, the model and the
sensors linearized at the shifted solution in one mapped CasADi call each), solved by HPIPM
as a stage-wise OCP-QP (:class:`~rbk_sym.backend.hpipm.HpipmOcpQp`, the NMPC's QP solver). When
the window moves on, the arrival cost follows by the EKF's recursion at the dropped node's
filtered estimate (node 0's prior and samples, linearized at the window's ``z_0``): ``Pbar <-
A (Pbar^-1 + H' R^-1 H)^-1 A' + Q_c h_0``, so no sample counts twice. Until the
window is full the estimate is the EKF's, and the EKF's a-priori estimate at the first node
is the first arrival cost.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from rbk_sym.estimation.ekf import EKFSettings, ModelEKF
from rbk_sym.estimation.mhe_window import Window
from rbk_sym.marine.kinematics import ssa
from rbk_sym.marine.sensors import Sensor
from rbk_sym.marine.state_space import StateSpace

__all__ = ["MHESettings", "ModelMHE"]


@dataclass(frozen=True)
class MHESettings:
    """The window (``N`` intervals of nominal length ``dt`` s), bounds and the filter's tuning.

    ``bounds``: by augmented state name (``u``, ``gyro_br``, ...), ``(lower, upper)`` in SI
    units; ``iterations`` Gauss-Newton QPs per node (1: RTI); ``compile``: the window's model
    and sensors compiled by the C compiler (else evaluated by CasADi); ``ekf`` the model, noise
    and prior tuning shared with :class:`~rbk_sym.estimation.ekf.ModelEKF`.
    """

    N: int = 20
    dt: float = 0.1
    bounds: Mapping[str, tuple[float, float]] = field(default_factory=dict)
    iterations: int = 1
    compile: bool = True
    ekf: EKFSettings = field(default_factory=EKFSettings)


class ModelMHE:
    """The MHE of state space ``ss`` with ``sensors``, from ``x0``: :class:`ModelEKF`'s API.

    :meth:`predict` adds a node, :meth:`update` a sample at the newest node; :attr:`x` is the
    estimate at the newest node (the window's QP solved on the first read after a sample).
    """

    def __init__(
        self, ss: StateSpace, sensors: tuple[Sensor, ...], x0: np.ndarray,
        settings: MHESettings | None = None, theta: np.ndarray | None = None,
    ) -> None:  # fmt: skip
        self.settings = s = settings or MHESettings()
        if not (isinstance(s.N, int) and s.N >= 2 and s.iterations >= 1):
            raise ValueError(f"N: the window needs at least 2 intervals (got {s.N!r})")
        if not (math.isfinite(s.dt) and s.dt > 0):
            raise ValueError(f"dt: must be a positive number of seconds (got {s.dt!r})")
        self.ekf = ModelEKF(ss, sensors, x0, s.ekf, theta)
        self.ss, self.sensors = ss, self.ekf.sensors
        self.state_names, self.n = self.ekf.state_names, self.ekf.n
        self.theta = self.ekf.theta
        self.window = Window(self.ekf, s.N, s.dt, *self._bounds(s.bounds), compile=s.compile)
        self.reset(x0)

    def _bounds(
        self, bounds: Mapping[str, tuple[float, float]]
    ) -> tuple[list[int], np.ndarray, np.ndarray]:
        lo, hi, ib = [], [], []
        for name, (a, b) in bounds.items():
            if name not in self.state_names:
                raise ValueError(
                    f"bounds.{name}: not a state of the estimator ({', '.join(self.state_names)})"
                )
            if not (a < b) or math.isnan(a) or math.isnan(b):
                raise ValueError(f"bounds.{name}: lower < upper (got {a!r}, {b!r})")
            ib.append(self.state_names.index(name))
            lo.append(float(a))
            hi.append(float(b))
        return ib, np.array(lo), np.array(hi)

    def reset(self, x0: np.ndarray, t: float = 0.0) -> None:
        """Start again from ``x0`` at time ``t``: an empty window, the EKF's prior."""
        self.ekf.reset(x0, t)
        self.t = float(t)
        self.rejected: dict[str, int] = {x.name: 0 for x in self.sensors}
        self.window.clear(self.ekf.x, self.ekf.P, t)
        self._k = 0  # the newest node's column
        self._dirty = False
        self._P_last: np.ndarray | None = None

    @property
    def full(self) -> bool:
        """Whether the window holds ``N + 1`` nodes (before, the estimate is the EKF's)."""
        return self._k == self.settings.N

    @property
    def u(self) -> np.ndarray:
        """The inputs held since the last :meth:`predict`."""
        return self.ekf.u

    def predict(self, t: float, u: np.ndarray) -> None:
        """The window to time ``t`` (s) with the inputs ``u`` held: a node at ``t``.

        A gap longer than ``dt`` gets nodes without samples every ``dt`` or less, so each
        interval stays as long as the one the window's RK4 map was built for.
        """
        uu = np.asarray(u, dtype=float).ravel()
        T = float(t) - self.t
        if uu.size != self.ss.n_u or not np.all(np.isfinite(uu)):
            raise ValueError(f"u: must be {self.ss.n_u} finite numbers (the inputs)")
        if not (T >= 0 and T / self.settings.dt <= 1e6):
            raise ValueError(
                f"t: {t} s must be finite, not before the MHE's {self.t} s and not 1e6 steps on"
            )
        self._solved()
        steps = math.ceil(T / self.settings.dt - 1e-9) if T > 0 else 0
        for i in range(steps):
            self._add_node(self.t + T / steps if i < steps - 1 else float(t), uu)
        if not steps:
            self.ekf.predict(self.ekf.t, uu)  # the inputs change; the EKF's time stays
            self.window.U[:, self._k] = uu
        self._dirty = self.full

    def _add_node(self, t: float, u: np.ndarray) -> None:
        """A node at ``t``, ``u`` held from the newest: the EKF's, or the window shifted."""
        N = self.settings.N
        if not self.full:
            self.ekf.predict(t, u)
            self._k += 1
            self.window.Z[:, self._k] = self.ekf.x
        else:
            self.ekf.predict(self.ekf.t, u)  # only holds u: the EKF's time stays
            self.window.shift()
            self.window.Z[:, N] = self.window.phi_at(self.window.Z[:, N - 1], u, u, t - self.t)
        self.window.open_node(self._k, t, u)
        self.t = t
        self._P_last = None

    def update(self, name: str, y: np.ndarray) -> bool:
        """Sensor ``name``'s sample ``y`` at the newest node; False (counted) if not usable.

        Not usable: not finite, or beyond the sensor's physical range (``Sensor.usable``).
        """
        if name not in self.window.rows:
            raise ValueError(f"sensor: no sensor named {name!r}")
        rows, k = self.window.rows[name], self._k
        y = np.asarray(y, dtype=float).ravel()
        sensor = next(s for s in self.sensors if s.name == name)
        if not sensor.usable(y):
            self.rejected[name] += 1
            return False
        c = self.window.ycnt[rows.start, k]
        if c and self.window.compass[rows.start]:  # a mean of headings near the first one
            ref = self.window.ysum[rows, k] / c
            y = ref + ssa(y - ref)
        self.window.ysum[rows, k] += y
        self.window.ycnt[rows, k] += 1
        if not self.full:
            self.ekf.update(name, y)
            self.window.Z[:, k] = self.ekf.x
        self._dirty = self.full
        self._P_last = None
        return True

    def _solved(self) -> None:
        """The window's QP(s) solved if a sample or a node came since the last solve."""
        if self._dirty:
            self.window.solve(self.settings.iterations)
            self._dirty = False

    @property
    def x(self) -> np.ndarray:
        """The estimate at the newest node (augmented state, :attr:`state_names`)."""
        self._solved()
        return self.window.Z[:, self._k].copy() if self.full else self.ekf.x.copy()

    @property
    def std(self) -> np.ndarray:
        """Standard deviations at the newest node: the window's Kalman recursion from the prior."""
        if not self.full:
            return self.ekf.std
        self._solved()
        if self._P_last is None:
            self._P_last = self.window.covariance()
        return np.sqrt(np.maximum(np.diag(self._P_last), 0.0))
