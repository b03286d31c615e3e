"""Thrusters and propellers: the allocation ``tau = T(alpha) f`` (Fossen 2021, Section 11.2).

Each actuator ``i`` sits at ``r_i`` (m, in {b}, from the CO) and pushes along the unit vector
``d_i = [cos a_i, sin a_i, 0]`` of the body's x-y plane (``a_i`` from x towards y, rad) with
the thrust ``f_i`` (N); its generalized force is ``[d_i f_i; r_i x d_i f_i]``, so
``tau = sum_i [d_i; S(r_i) d_i] f_i``. Kinds:

- ``propeller``: a fixed direction (a main propeller, ``a = 0``);
- ``tunnel``: a fixed direction across the hull (``a = pi/2``), thrust of both signs;
- ``azimuth``: the angle ``alpha_i`` is an input, within limits and a rate limit;
- ``fin``: a control surface whose angle ``delta`` (rad) is the input, its force from the flow
  (:class:`~rbk_sym.marine.control_surfaces.Fin`);
- ``screw``: a propeller whose shaft speed ``n`` (rev/s) is the input, its thrust from the
  advance speed too (:class:`~rbk_sym.marine.control_surfaces.Screw`).

Fins and screws make ``tau`` depend on the motion: :meth:`Actuators.tau` then needs ``nu``.

A propeller given by its shaft speed ``n`` makes ``f = k n|n|`` (``k_pos`` forward, ``k_neg``
astern). The controllers command the thrust ``f`` and convert it with :meth:`Actuator.shaft_speed`:
``k n|n|`` has zero slope at ``n = 0``, so a Gauss-Newton step at rest would see no control
authority in ``n``. Inputs, in order: per actuator its thrust (a fin's angle, a screw's
shaft speed), then its angle for an azimuth.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from rbk_sym.backend import NUMPY, Backend, Expr
from rbk_sym.marine.coefficients import Coefficients
from rbk_sym.marine.control_surfaces import Fin, Screw

__all__ = ["KINDS", "Actuator", "Actuators"]

KINDS = ("propeller", "tunnel", "azimuth", "fin", "screw")
Kind = Literal["propeller", "tunnel", "azimuth", "fin", "screw"]
#: The unit and name of each kind's first input
_FIRST_INPUT = {"fin": "delta", "screw": "n"}


@dataclass(kw_only=True, frozen=True)
class Actuator:
    """One thruster: where it is, how it pushes and its limits (SI; angles in rad)."""

    name: str
    kind: Kind
    position: np.ndarray
    #: Thrust direction in the x-y plane of {b} (fixed kinds), rad from x towards y.
    angle: float
    #: Bounds of the first input: the thrust (N), a fin's angle (rad), a screw's speed (rev/s)
    thrust_min: float
    thrust_max: float
    #: ``f = k n|n|``: thrust coefficients forward (n > 0) and astern; 0 when not given.
    k_pos: float = 0.0
    k_neg: float = 0.0
    #: Thrust rate limit (N/s); inf for none.
    thrust_rate: float = np.inf
    alpha_min: float = -np.pi
    alpha_max: float = np.pi
    #: Angle rate limit (rad/s) of an azimuth; inf for none.
    alpha_rate: float = np.inf
    #: Sectors ``(a, b)`` (rad, ``a < b``) of an azimuth's angle it must not point in (its
    #: jet would hit the hull or another thruster); the allocation keeps out of them.
    forbidden: tuple[tuple[float, float], ...] = ()
    #: The redundancy group a single failure loses together (DNV-ST-0111); "": its own
    group: str = ""
    #: The force law of a fin or a screw
    law: Fin | Screw | None = None

    @property
    def n_inputs(self) -> int:
        """1 (thrust), or 2 (thrust and angle) for an azimuth thruster."""
        return 2 if self.kind == "azimuth" else 1

    def shaft_speed(self, f: float) -> float:
        """The shaft speed that makes thrust ``f``: ``n = sign(f) sqrt(|f| / k)``."""
        k = self.k_pos if f >= 0 else self.k_neg
        if k <= 0:
            raise ValueError(f"actuators.{self.name}: no thrust coefficient for this direction")
        return float(np.sign(f) * np.sqrt(abs(f) / k))

    def thrust(self, n: float) -> float:
        """The thrust at shaft speed ``n``: ``k n|n|`` within the thrust limits (N).

        ``k_pos`` forward, ``k_neg`` astern; beyond the limits it saturates, as MSS ``otter.m``
        saturates the shaft speed.
        """
        k = self.k_pos if n > 0 else self.k_neg
        if self.k_pos <= 0 or self.k_neg <= 0:
            raise ValueError(f"actuators.{self.name}: no thrust coefficients (k_pos, k_neg)")
        return float(np.clip(k * n * abs(n), self.thrust_min, self.thrust_max))


@dataclass(frozen=True)
class Actuators:
    """The vessel's actuators and what the controllers need from them."""

    items: tuple[Actuator, ...]
    #: A model whose ``control(b, u, nu, nu_r)`` gives ``tau`` from all inputs at once (a
    #: derivative model's control terms, :mod:`rbk_sym.marine.coefficients`)
    joint: Coefficients | None = None

    @property
    def n_u(self) -> int:
        """Number of inputs (thrusts, and the angles of azimuths)."""
        return sum(a.n_inputs for a in self.items)

    @property
    def input_names(self) -> tuple[str, ...]:
        """``<name>.thrust`` (N) and ``<name>.alpha`` (rad), in input order."""
        out: list[str] = []
        for a in self.items:
            first = _FIRST_INPUT.get(a.kind, "thrust")
            out += [f"{a.name}.{first}"] + ([f"{a.name}.alpha"] if a.kind == "azimuth" else [])
        return tuple(out)

    def inputs_from_shaft(self, u: np.ndarray) -> np.ndarray:
        """The inputs with each thruster's first input a shaft speed (rad/s) made its thrust.

        MSS gives ``otter.m`` and ``supply.m`` shaft speeds: ``f = k n|n|``
        (:meth:`Actuator.thrust`, saturated at the thrust limits). Fins' angles, screws' speeds
        (rev/s, already the model's input) and azimuths' angles pass unchanged. ``u``: one row
        or a row per time. ``ValueError`` naming a thruster without ``k_pos`` and ``k_neg``.
        """
        u = np.array(u, dtype=float)
        j = 0
        for a in self.items:
            if a.law is None and self.joint is None:
                if a.k_pos <= 0 or a.k_neg <= 0:
                    raise ValueError(f"--u-kind shaft: actuators.{a.name} has no k_pos and k_neg "
                                     "(the thrust of a shaft speed)")  # fmt: skip
                u[..., j] = np.vectorize(a.thrust)(u[..., j])
            j += a.n_inputs
        return u

    def saturate(self, u: np.ndarray) -> tuple[np.ndarray, int, int]:
        """``u`` (a row, or a row per time) clipped to :meth:`bounds`, as the FMU takes it.

        Also the number of values clipped and the column of the first (-1 for none).
        """
        lo, hi, _ = self.bounds()
        u = np.asarray(u, dtype=float)
        out = np.clip(u, lo, hi)
        changed = out != u
        cols = np.flatnonzero(changed.reshape(-1, self.n_u).any(axis=0))
        return out, int(changed.sum()), int(cols[0]) if cols.size else -1

    def bounds(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Lower and upper input bounds and the rate bounds (per second, inf for none)."""
        lo, hi, rate = [], [], []
        for a in self.items:
            lo.append(a.thrust_min)
            hi.append(a.thrust_max)
            rate.append(a.thrust_rate)
            if a.kind == "azimuth":
                lo.append(a.alpha_min)
                hi.append(a.alpha_max)
                rate.append(a.alpha_rate)
        return np.array(lo), np.array(hi), np.array(rate)

    @property
    def state_dependent(self) -> bool:
        """True with a fin or a screw: ``tau`` depends on ``nu`` too."""
        return self.joint is not None or any(a.law is not None for a in self.items)

    def tau(self, b: Backend, u: Expr, nu: Expr | None = None, nu_r: Expr | None = None) -> Expr:
        """``tau`` (6, N and N m in {b}) for the inputs ``u``: ``T(alpha) f`` of the thrusters.

        With fins and screws, at the velocity ``nu`` and the velocity relative to the water
        ``nu_r`` (default ``nu``), both in {b}.
        """
        u = b.as_vector(u, self.n_u)
        if self.state_dependent and nu is None:
            raise ValueError("nu: the fins' and screws' forces depend on the velocity")
        if self.joint is not None:
            nu = b.as_vector(nu, 6)
            return self.joint.control(b, u, nu, nu if nu_r is None else b.as_vector(nu_r, 6))
        terms, j = [], 0
        for a in self.items:
            f = u[j]
            if a.law is not None:
                j += 1
                terms.append(_law_tau(b, a, f, b.as_vector(nu, 6), nu_r))
                continue
            ang = u[j + 1] if a.kind == "azimuth" else a.angle
            j += a.n_inputs
            c, s = (b.cos(ang), b.sin(ang)) if a.kind == "azimuth" else (np.cos(ang), np.sin(ang))
            d = b.vector([c, s, 0])
            r = b.const(a.position)
            terms.append(b.vcat([d * f, b.cross(r, d) * f]))
        total = terms[0]
        for t in terms[1:]:
            total = total + t
        return total

    def T(self, alpha: np.ndarray | None = None) -> np.ndarray:
        """The 6 x (number of actuators) configuration matrix at the azimuth angles ``alpha``."""
        self._thrusters_only("T")
        az = [a for a in self.items if a.kind == "azimuth"]
        al = np.zeros(len(az)) if alpha is None else np.asarray(alpha, dtype=float).reshape(-1)
        if al.shape != (len(az),):
            raise ValueError(f"alpha: must have {len(az)} entries (one per azimuth thruster)")
        cols, k = [], 0
        for i, a in enumerate(self.items):
            u = np.zeros(self.n_u)
            j = sum(x.n_inputs for x in self.items[:i])
            u[j] = 1.0
            if a.kind == "azimuth":
                u[j + 1] = al[k]
                k += 1
            cols.append(np.asarray(self.tau(NUMPY, u), dtype=float).reshape(6))
        return np.array(cols).T

    def _thrusters_only(self, what: str) -> None:
        if self.state_dependent:
            raise ValueError(
                f"actuators: {what} needs thrusters only (fins and screws act through the flow)"
            )


def _law_tau(b: Backend, a: Actuator, x: Expr, nu: Expr, nu_r: Expr | None) -> Expr:
    """``[F; r x F]`` of a fin at angle ``x`` or a screw at shaft speed ``x``."""
    r = b.const(a.position)
    if isinstance(a.law, Fin):
        F = a.law.force(b, x, nu if nu_r is None else b.as_vector(nu_r, 6))
        return b.vcat([F, b.cross(r, F)])
    assert isinstance(a.law, Screw)
    X, K = a.law.force(b, x, nu)
    d = b.const(np.array([np.cos(a.angle), np.sin(a.angle), 0.0]))
    return b.vcat([d * X, b.cross(r, d) * X + d * K])
