"""What the thrust allocation knows of a vessel's thrusters (Fossen 2021, Section 11.2).

The variables of :mod:`rbk_sym.marine.allocation` are MSS ``optimalAlloc``'s: per thruster
its thrust as a fraction of its largest, ``u_i = f_i / F_i`` with ``F_i = max |f|``, then per
azimuth its angle ``alpha_j`` (rad, from x towards y). The layout holds what does not change
from call to call: the scales, positions, fixed directions, bounds, the angles an azimuth may
take (its limits less its forbidden sectors), and the convex lobes of force a cold start
searches.
The same tables are printed into the emitted C (:mod:`rbk_sym.codegen.alloc_c`).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from rbk_sym.marine.actuators import Actuators

__all__ = ["DOF_INDEX", "AllocationDofs", "AllocationLayout", "Lobe", "allowed_intervals"]

AllocationDofs = Literal["3dof", "6dof"]
#: The DOFs of ``tau = [X, Y, Z, K, M, N]`` an allocation balances
DOF_INDEX: dict[AllocationDofs, tuple[int, ...]] = {"3dof": (0, 1, 5), "6dof": (0, 1, 2, 3, 4, 5)}
#: A lobe of an azimuth's angles spans at most this (rad): with one sign of thrust a convex
#: sector of force (below pi, so that its two edges are two constraints)
PIECE_SPAN = 2.0 * np.pi / 3.0


def allowed_intervals(
    lo: float, hi: float, forbidden: tuple[tuple[float, float], ...]
) -> tuple[tuple[float, float], ...]:
    """``[lo, hi]`` (rad) less the forbidden sectors (each ``[a, b]`` and its turns by 2 pi)."""
    out = [(lo, hi)]
    for a, b in forbidden:
        for k in (-2, -1, 0, 1, 2):
            fa, fb = a + 2 * np.pi * k, b + 2 * np.pi * k
            nxt = []
            for x, y in out:
                if fb <= x or fa >= y:
                    nxt.append((x, y))
                    continue
                if fa > x:
                    nxt.append((x, fa))
                if fb < y:
                    nxt.append((fb, y))
            out = nxt
    return tuple((float(x), float(y)) for x, y in out if y > x)


#: Sides of an azimuth's disc a full turn: the polygon inscribed in it (a force at most
#: ``1 - cos(pi / SIDES)``, 0.12 %, short of the disc's)
SIDES = 64
#: A force this small (a fraction of the thruster's largest) is none: its angle is the last
ZERO_FORCE = 1e-9


@dataclass(frozen=True, kw_only=True)
class Lobe:
    """A convex set of an azimuth's forces: thrust of one sign, angles ``a0..a1``.

    The force ``u F [cos alpha, sin alpha]`` with ``sign u`` in ``[0, radius]`` (fractions)
    and ``alpha`` in ``[a0, a1]`` (rad); ``full``: every angle (a disc). Optionally a window:
    the component along ``(cos ref, sin ref)`` times ``sign`` at least ``inner``.
    """

    sign: float
    a0: float
    a1: float
    radius: float
    full: bool = False
    ref: float = 0.0
    inner: float = -np.inf

    def constraints(self) -> tuple[np.ndarray, np.ndarray]:
        """``(C, d)``: the lobe as ``C [x, y] <= d`` (rows), its arc an inscribed polygon."""
        shift = 0.0 if self.sign > 0 else np.pi
        b0, b1 = self.a0 + shift, self.a1 + shift
        n = max(1, math.ceil((b1 - b0) / (2 * np.pi / SIDES) - 1e-9))
        step = (b1 - b0) / n
        mid = b0 + step * (np.arange(n) + 0.5)
        C = [np.stack([np.cos(mid), np.sin(mid)], axis=1)]
        d = [np.full(n, self.radius * np.cos(step / 2))]
        if not self.full:
            C.append(np.array([[np.sin(b0), -np.cos(b0)], [-np.sin(b1), np.cos(b1)]]))
            d.append(np.zeros(2))
        if np.isfinite(self.inner):
            r = self.ref + shift
            C.append(np.array([[-np.cos(r), -np.sin(r)]]))
            d.append(np.array([-self.inner]))
        return np.vstack(C), np.concatenate(d)

    def inputs(self, x: float, y: float, fallback: float) -> tuple[float, float]:
        """``(u, alpha)`` of the force fractions ``[x, y]`` in this lobe.

        ``fallback``: the angle when the force is zero, below ``ZERO_FORCE`` (clipped into
        the lobe's).
        """
        f = float(np.hypot(x, y))
        if f <= ZERO_FORCE:  # its direction is rounding's
            return 0.0, min(max(fallback, self.a0), self.a1)
        a = float(np.arctan2(y, x)) - (0.0 if self.sign > 0 else np.pi)
        if not self.full:  # the turn of the angle that lies in [a0, a1]
            turns = math.floor((a - 0.5 * (self.a0 + self.a1)) / (2 * np.pi) + 0.5)
            a = min(max(a - 2 * np.pi * turns, self.a0), self.a1)
        else:
            a = a - 2 * np.pi * math.floor((a - self.a0) / (2 * np.pi))
        return self.sign * f, a


@dataclass(frozen=True, kw_only=True)
class AllocationLayout:
    """The thrusters of ``actuators`` as the allocation sees them (SI, angles in rad)."""

    names: tuple[str, ...]
    #: Largest thrust of each (N): the scale of ``u``
    scale: np.ndarray
    #: Bounds of ``u`` (fractions of ``scale``) and its rate bound (fractions per second)
    u_min: np.ndarray
    u_max: np.ndarray
    u_rate: np.ndarray
    #: Position of each in {b} from the CO (m), shape (n, 3); fixed thrusters' directions (rad)
    position: np.ndarray
    angle: np.ndarray
    #: The thruster index of each azimuth, and its angle rate bound (rad/s, inf for none)
    azimuth: tuple[int, ...]
    alpha_rate: np.ndarray
    #: The angles each azimuth may take: its limits less its forbidden sectors
    allowed: tuple[tuple[tuple[float, float], ...], ...]
    dofs: AllocationDofs
    #: Moments are weighed divided by this length (m): a N m of yaw counts as a N at it
    moment_arm: float

    @classmethod
    def of(
        cls, actuators: Actuators, dofs: AllocationDofs = "3dof", moment_arm: float | None = None
    ) -> AllocationLayout:
        """The layout of ``actuators`` (thrusters only: ``ValueError`` for fins and screws)."""
        if actuators.state_dependent:
            raise ValueError(
                "actuators: allocation needs thrusters only (propeller, tunnel, azimuth); fins "
                "and screws act through the flow"
            )
        if dofs not in DOF_INDEX:
            raise ValueError(f"dofs: must be one of {', '.join(DOF_INDEX)} (got {dofs!r})")
        items = actuators.items
        scale = np.array([max(abs(a.thrust_min), abs(a.thrust_max)) for a in items])
        pos = np.array([np.asarray(a.position, dtype=float) for a in items])
        arm = float(np.max(np.hypot(pos[:, 0], pos[:, 1]))) if moment_arm is None else moment_arm
        if not (np.isfinite(arm) and arm > 0):
            arm = 1.0 if moment_arm is None else arm
        if not (np.isfinite(arm) and arm > 0):
            raise ValueError(f"moment_arm: must be a finite number > 0 (got {moment_arm!r})")
        az = tuple(i for i, a in enumerate(items) if a.kind == "azimuth")
        allowed = tuple(
            allowed_intervals(items[i].alpha_min, items[i].alpha_max, items[i].forbidden)
            for i in az
        )
        for i, ivs in zip(az, allowed, strict=True):
            if not ivs:
                raise ValueError(f"actuators.{items[i].name}.forbidden_deg: no angle is left")
        return cls(
            names=tuple(a.name for a in items),
            scale=scale,
            u_min=np.array([a.thrust_min for a in items]) / scale,
            u_max=np.array([a.thrust_max for a in items]) / scale,
            u_rate=np.array([a.thrust_rate for a in items]) / scale,
            position=pos,
            angle=np.array([a.angle for a in items]),
            azimuth=az,
            alpha_rate=np.array([items[i].alpha_rate for i in az]),
            allowed=allowed,
            dofs=dofs,
            moment_arm=arm,
        )

    @property
    def n(self) -> int:
        """Number of thrusters."""
        return len(self.names)

    @property
    def n_z(self) -> int:
        """Number of variables: a thrust each, an angle each azimuth."""
        return self.n + len(self.azimuth)

    @property
    def weight(self) -> np.ndarray:
        """The residual's weights in the DOFs: 1 for forces, ``1 / moment_arm`` for moments."""
        return np.array([1.0 if k < 3 else 1.0 / self.moment_arm for k in DOF_INDEX[self.dofs]])

    def columns(self, alpha: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``B`` (m x n): ``tau = B u`` in the DOFs; ``dB`` (m x n): each column's d/d angle.

        Column ``i`` is ``F_i [d_i; r_i x d_i]``, ``d_i = [cos a_i, sin a_i, 0]`` with ``a_i``
        the azimuth's ``alpha`` or the fixed direction; ``dB``'s is zero for fixed thrusters.
        """
        a = self.angle.copy()
        a[list(self.azimuth)] = alpha
        c, s = np.cos(a), np.sin(a)
        d = np.stack([c, s, np.zeros_like(c)])
        dd = np.stack([-s, c, np.zeros_like(c)])
        r = self.position.T
        B = np.vstack([d, np.cross(r, d, axis=0)]) * self.scale
        dB = np.vstack([dd, np.cross(r, dd, axis=0)]) * self.scale
        fixed = np.ones(self.n, dtype=bool)
        fixed[list(self.azimuth)] = False
        dB[:, fixed] = 0.0
        rows = list(DOF_INDEX[self.dofs])
        return B[rows], dB[rows]

    def lobes(
        self, j: int, lo: float, hi: float, within: tuple[float, float] | None = None
    ) -> list[Lobe]:
        """The convex lobes of azimuth ``j`` with its thrust in ``[lo, hi]``.

        Over its allowed intervals, or the one interval ``within``. A full turn is one disc;
        other intervals are cut into spans of at most ``PIECE_SPAN``, each with each sign of
        thrust ``[lo, hi]`` allows; a reverse lobe is left out where forward ones (the angle
        turned by pi allowed) reach as far.
        """
        out = []
        for x, y in self.allowed[j] if within is None else (within,):
            if y - x >= 2 * np.pi - 1e-12:
                out.append(Lobe(sign=1.0 if hi >= -lo else -1.0, a0=x, a1=y, radius=max(hi, -lo),
                                full=True))  # fmt: skip
                continue
            k = max(1, math.ceil((y - x) / PIECE_SPAN - 1e-12))
            cuts = np.linspace(x, y, k + 1)
            for a0, a1 in itertools.pairwise(cuts):
                if hi > 0:
                    out.append(Lobe(sign=1.0, a0=float(a0), a1=float(a1), radius=hi))
                covered = within is None and -lo <= hi and self._covered(j, a0 + np.pi, a1 + np.pi)
                if lo < 0 and not covered:
                    out.append(Lobe(sign=-1.0, a0=float(a0), a1=float(a1), radius=-lo))
        return out

    def _covered(self, j: int, a0: float, a1: float) -> bool:
        """Whether every angle in ``[a0, a1]`` (mod 2 pi) is an allowed one of azimuth ``j``."""
        probe = np.linspace(a0, a1, 33)
        return all(self.interval_of(j, float(a)) is not None for a in probe)

    def interval_of(self, j: int, alpha: float) -> tuple[float, float] | None:
        """The allowed interval of azimuth ``j`` that holds ``alpha`` (or a turn of it)."""
        for x, y in self.allowed[j]:
            for k in (-1, 0, 1):
                if x - 1e-12 <= alpha + 2 * np.pi * k <= y + 1e-12:
                    return (x, y)
        return None

    def nearest_allowed(self, j: int, alpha: float) -> tuple[float, float, float]:
        """``(a_lo, a_hi, a)``: the allowed interval of azimuth ``j`` nearest ``alpha``.

        ``a`` is ``alpha`` clipped into it: a last angle in a forbidden sector leaves at its edge.
        """
        best = None
        for x, y in self.allowed[j]:
            a = min(max(alpha, x), y)
            if best is None or abs(a - alpha) < abs(best[2] - alpha):
                best = (x, y, a)
        assert best is not None
        return best
