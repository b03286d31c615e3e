"""Standard manoeuvres (ITTC 7.5-04-02-01): a vessel's own actuators sail them, closed loop.

Every manoeuvre starts from rest (or at the surge speed ``u0``) with an approach of
``approach`` seconds straight ahead at the throttle, then (``angle`` in degrees, the "rudder"
of the manoeuvre):

- ``zigzag``: rudder ``+angle``; each time the heading (with ``plane = "vertical"``, the pitch)
  passes ``angle`` from its value at the start, the rudder goes to the other side (10/10, 20/20);
- ``turning``: rudder ``angle`` held until the heading has turned 540 deg (or the time ends);
- ``spiral``: Dieudonne's: the rudder stepped ``angle, angle/2, angle/4, 0, -angle/4, ...,
  -angle`` and back, each held ``hold`` seconds;
- ``pullout``: rudder ``angle`` for ``hold`` seconds, then amidships for ``hold``;
- ``speed_steps``: rudder amidships, the throttle stepped 0.3, 0.6, 0.9, 0.6, 0.3 of its
  largest, each held ``hold`` seconds.

The rudder is the vessel's vertical fin (its stern plane, the horizontal fin, in the vertical
plane) at ``angle`` deg, clipped to its limit; a craft steered by thrust alone gets the yaw
moment ``angle / 35`` of its thrusters' at the throttle (``angle / 35`` of full rudder),
allocated with the surge force (:class:`rbk_sym.marine.allocation.Allocator`). The
throttle is a fraction of the largest forward thrust (a screw's: of its largest shaft speed).
Positive rudder turns to starboard (pitches the bow up). States in Euler angles of the chosen
DOFs; the step is ``dt`` (RK4 in substeps of at most 0.02 s, the input held over a step).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, Literal, get_args

import casadi as ca
import numpy as np

from rbk_sym.backend import NUMPY
from rbk_sym.marine.allocation import Allocator
from rbk_sym.marine.vessel import Vessel
from rbk_sym.names import Dofs

__all__ = [
    "MANOEUVRES",
    "Helm",
    "Manoeuvre",
    "ManoeuvreKind",
    "Plan",
    "Sailed",
    "rk4_step",
    "sail",
    "substeps",
]

#: The standard manoeuvres (IMO MSC.137(76), ITTC)
ManoeuvreKind = Literal["zigzag", "turning", "spiral", "pullout", "speed_steps"]
MANOEUVRES: tuple[ManoeuvreKind, ...] = get_args(ManoeuvreKind)
#: Largest RK4 substep (s) of a manoeuvre's step, and of the fit's (:mod:`rbk_sym.identify`)
DT_MAX = 0.02
#: The rudder angle (deg) a thrust-steered craft's full yaw moment stands for
FULL_RUDDER_DEG = 35.0
SPEED_STEPS = (0.3, 0.6, 0.9, 0.6, 0.3)


@dataclass(kw_only=True, frozen=True)
class Manoeuvre:
    """One manoeuvre and its settings (s, deg; throttle a fraction of the largest)."""

    kind: ManoeuvreKind
    angle: float = 10.0
    throttle: float = 0.7
    approach: float = 20.0
    hold: float = 30.0
    T: float | None = None
    plane: str = "horizontal"
    #: The surge speed at the start (m/s): a model whose thrust needs way on (MSS npsauv.m)
    u0: float = 0.0

    def duration(self) -> float:
        """Its length (s): ``T``, else what the manoeuvre needs."""
        if self.T is not None:
            return self.T
        n = {"zigzag": 4.0, "turning": 8.0, "spiral": 13.0, "pullout": 2.0, "speed_steps": 5.0}
        return self.approach + n[self.kind] * self.hold


class Helm:
    """The inputs of ``vessel``'s actuators for a rudder (deg) and a throttle (fraction)."""

    def __init__(self, vessel: Vessel, plane: str = "horizontal") -> None:
        act = vessel.actuators
        if act is None:
            raise ValueError(f"vessel {vessel.name!r}: has no [[actuators]] to sail a manoeuvre")
        self.act, self.plane = act, plane
        want = "vertical" if plane == "horizontal" else "horizontal"
        fins = [i for i, a in enumerate(act.items) if a.kind == "fin"]
        named = "rudder" if plane == "horizontal" else "stern_plane"  # a coefficient model's
        self.fin = next((i for i in fins if getattr(act.items[i].law, "plane", "") == want
                         or (act.joint is not None and act.items[i].name == named)),
                        None)  # fmt: skip
        if plane == "vertical" and self.fin is None:
            raise ValueError(f"--plane vertical: vessel {vessel.name!r} has no stern plane "
                             "(a horizontal fin)")  # fmt: skip
        self._cache: dict[tuple[float, float], np.ndarray] = {}
        self._sign = self._rudder_sign() if self.fin is not None else 1.0

    def _index(self, i: int) -> int:
        return sum(a.n_inputs for a in self.act.items[:i])

    def _rudder_sign(self) -> float:
        """+1 or -1: the sign that makes a positive rudder turn to starboard (pitch up)."""
        u = self._throttled(0.5)
        nu = np.array([1.0, 0, 0, 0, 0, 0])
        d = 5 if self.plane == "horizontal" else 4
        j = self._index(self.fin)  # type: ignore[arg-type]
        up = u.copy()
        up[j] = 0.1
        t1 = np.asarray(self.act.tau(NUMPY, up, nu, nu), float).ravel()[d]
        t0 = np.asarray(self.act.tau(NUMPY, u, nu, nu), float).ravel()[d]
        return 1.0 if t1 > t0 else -1.0

    def _throttled(self, throttle: float) -> np.ndarray:
        u = np.zeros(self.act.n_u)
        for i, a in enumerate(self.act.items):
            if a.kind in ("screw", "propeller") or (a.kind == "azimuth" and a.angle == 0):
                u[self._index(i)] = throttle * a.thrust_max
        return u

    def inputs(self, rudder_deg: float, throttle: float) -> np.ndarray:
        """The actuators' inputs (their units) for the rudder and the throttle."""
        key = (rudder_deg, throttle)
        if key in self._cache:
            return self._cache[key]
        if self.fin is not None:
            u = self._throttled(throttle)
            a = self.act.items[self.fin]
            u[self._index(self.fin)] = float(np.clip(
                self._sign * math.radians(rudder_deg), a.thrust_min, a.thrust_max))  # fmt: skip
        else:
            u = self._allocated(rudder_deg, throttle)
        self._cache[key] = u
        return u

    def _allocated(self, rudder_deg: float, throttle: float) -> np.ndarray:
        fwd = [a for a in self.act.items if a.kind != "tunnel"]
        X = throttle * sum(a.thrust_max for a in fwd)
        arm = max(abs(float(a.position[1])) for a in self.act.items)
        N = rudder_deg / FULL_RUDDER_DEG * X * max(arm, 1e-3)
        return self._allocator.allocate(np.array([X, 0.0, N])).u

    @cached_property
    def _allocator(self) -> Allocator:
        """X and N over the thrusters (a craft steered by thrust alone)."""
        return Allocator(self.act, "3dof")


SPIRAL = (1.0, 0.5, 0.25, 0.0, -0.25, -0.5, -1.0, -0.5, -0.25, 0.0, 0.25, 0.5, 1.0)


class Plan:
    """The commands of manoeuvre ``m``: :meth:`command` at each time, in order."""

    def __init__(self, m: Manoeuvre) -> None:
        self.m = m
        self.side = 1.0
        self.ref: float | None = None
        self.events: list[tuple[float, str]] = []

    def command(self, t: float, angle: float) -> tuple[float, float]:
        """``(rudder_deg, throttle)`` at time ``t`` (s) with the heading or pitch ``angle``."""
        m = self.m
        if t < m.approach:
            return 0.0, (SPEED_STEPS[0] if m.kind == "speed_steps" else m.throttle)
        if self.ref is None:
            self.ref = angle
            self.events.append((t, "start"))
        k = int((t - m.approach) // m.hold)
        if m.kind == "zigzag":
            d = math.degrees(angle - self.ref)
            if self.side * d >= m.angle:
                self.side = -self.side
                self.events.append((t, "switch"))
            return self.side * m.angle, m.throttle
        if m.kind == "turning":
            return m.angle, m.throttle
        if m.kind == "spiral":
            return m.angle * SPIRAL[min(k, len(SPIRAL) - 1)], m.throttle
        if m.kind == "pullout":
            return (m.angle if k == 0 else 0.0), m.throttle
        if m.kind == "speed_steps":
            return 0.0, SPEED_STEPS[min(k, len(SPEED_STEPS) - 1)]
        raise ValueError(f"manoeuvre: must be one of zigzag, turning, spiral, pullout, "
                         f"speed_steps (got {m.kind!r})")  # fmt: skip


@dataclass(kw_only=True)
class Sailed:
    """A sailed manoeuvre: times, states, inputs (a row per time) and events (s, what)."""

    t: np.ndarray
    X: np.ndarray
    U: np.ndarray
    Xdot: np.ndarray
    state_names: tuple[str, ...]
    rudder: np.ndarray
    start: float
    events: list[tuple[float, str]] = field(default_factory=list)


def substeps(dt: float) -> int:
    """RK4 substeps of a step of ``dt`` seconds: at most :data:`DT_MAX` each."""
    return max(1, math.ceil(dt / DT_MAX - 1e-9))


def rk4_step(f: Callable[..., Any], x: Any, u: Any, q: Any, dt: float) -> Any:
    """``x`` after ``dt`` seconds of ``x_dot = f(x, u, q)``: classic RK4, input held.

    In :func:`substeps` steps; CasADi expressions (the manoeuvres' and the fit's one RK4).
    """
    m = substeps(dt)
    h = dt / m
    for _ in range(m):
        k1 = f(x, u, q)
        k2 = f(x + h / 2 * k1, u, q)
        k3 = f(x + h / 2 * k2, u, q)
        k4 = f(x + h * k3, u, q)
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return x


def _stepper(vessel: Vessel, dofs: Dofs, dt: float) -> tuple[ca.Function, tuple[str, ...]]:
    ss = vessel.model.state_space("SX", "euler", dofs, actuators=vessel.actuators)
    x, u = ca.SX.sym("x", ss.nx), ca.SX.sym("u", ss.n_u)
    xk = rk4_step(lambda x_, u_, _q: ss.f(x_, u_), x, u, None, dt)
    return ca.Function("sail", [x, u], [xk, ss.f(x, u)]), ss.state_names


def sail(vessel: Vessel, m: Manoeuvre, dofs: Dofs = "3dof", dt: float = 0.01,
         progress: Callable[[str], None] | None = None) -> Sailed:  # fmt: skip
    """Sail manoeuvre ``m`` with ``vessel`` (``ValueError`` for a bad setting)."""
    helm = Helm(vessel, m.plane)
    F, names = _stepper(vessel, dofs, dt)
    n = round(m.duration() / dt)
    angle = "psi" if m.plane == "horizontal" else "theta"
    if angle not in names:
        raise ValueError(f"--plane {m.plane}: the {dofs} model has no {angle}; give --dofs 6dof")
    angle_state = names.index(angle)
    X, Xd = np.zeros((n + 1, len(names))), np.zeros((n + 1, len(names)))
    U, rud = np.zeros((n + 1, helm.act.n_u)), np.zeros(n + 1)
    plan = Plan(m)
    X[0, names.index("u")] = m.u0
    for k in range(n + 1):
        t = k * dt
        rud[k], thr = plan.command(t, float(X[k, angle_state]))
        U[k] = helm.inputs(rud[k], thr)
        xn, xd = F(X[k], U[k])
        Xd[k] = np.asarray(xd).ravel()
        if k < n:
            X[k + 1] = np.asarray(xn).ravel()
            if not np.all(np.isfinite(X[k + 1])):
                from rbk_sym.errors import NumericalError

                raise NumericalError(f"manoeuvre {m.kind}: the state is not finite at t = {t:g} s")
        if progress is not None and k % max(1, n // 10) == 0:
            progress(f"manoeuvre {m.kind}: {t:.0f} of {n * dt:.0f} s")
    return Sailed(
        t=np.arange(n + 1) * dt,
        X=X,
        U=U,
        Xdot=Xd,
        state_names=names,
        rudder=rud,
        start=m.approach,
        events=plan.events,
    )
