"""Paths to follow: straight legs between waypoints, a lawn-mower pattern, and their errors.

A :class:`WaypointPath` is MSS's ``wpt`` (``{"pos": {"x", "y"[, "z"]}}``, positions in {n}, m,
``z`` down) with its switching radius, checked once: at least 2 waypoints, finite, no two in a
row the same, ``R_switch`` below the shortest leg (MSS's rule). Its errors of a position are
along the leg nearest the along-track progress so far: ``along`` (m, from the leg's start),
``cross`` (m, to the right of the leg, MSS's ``y_e``) and, in 3-D, ``vertical`` (m, below,
MSS's ``z_e``), in the leg's frame ``Ry(pi_v)' Rz(pi_h)'`` (Fossen 2021, Ch. 12).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["PathErrors", "WaypointPath", "lawn_mower"]


@dataclass(frozen=True)
class PathErrors:
    """A position's errors against a :class:`WaypointPath` (m) on leg ``leg`` (0-based)."""

    along: float
    cross: float
    vertical: float
    leg: int
    #: the distance travelled along the path to the position's projection (m)
    progress: float


@dataclass(frozen=True, eq=False)
class WaypointPath:
    """Straight legs between ``points`` (``n x 2`` or ``n x 3``, m in {n}); see the module."""

    points: np.ndarray
    R_switch: float = 5.0

    def __post_init__(self) -> None:
        """Check the waypoints and the switch radius (``ValueError`` naming the field)."""
        P = np.asarray(self.points, dtype=float)
        if P.ndim != 2 or P.shape[1] not in (2, 3) or P.shape[0] < 2:
            raise ValueError("points: must be 2 or more waypoints of [x, y] or [x, y, z] (m)")
        if not np.all(np.isfinite(P)):
            raise ValueError("points: must be finite")
        legs = np.linalg.norm(np.diff(P, axis=0), axis=1)
        if np.any(legs <= 0):
            i = int(np.argmin(legs))
            raise ValueError(f"points: waypoints {i} and {i + 1} are the same (repeated point)")
        R = float(self.R_switch)
        if not (math.isfinite(R) and R >= 0):
            raise ValueError(f"R_switch: must be a finite number >= 0 m (got {self.R_switch!r})")
        if R >= legs.min():
            raise ValueError(
                f"R_switch: {R:g} m must be shorter than the shortest leg ({legs.min():g} m)"
            )
        object.__setattr__(self, "points", P)

    @property
    def dim(self) -> int:
        """2 (x, y) or 3 (x, y, z)."""
        return int(self.points.shape[1])

    @property
    def lengths(self) -> np.ndarray:
        """Each leg's length (m)."""
        return np.linalg.norm(np.diff(self.points, axis=0), axis=1)

    @property
    def length(self) -> float:
        """The whole path's length (m)."""
        return float(self.lengths.sum())

    @property
    def wpt(self) -> dict[str, Any]:
        """MSS's ``wpt`` structure of these waypoints."""
        names = "xyz"[: self.dim]
        return {"pos": {a: self.points[:, i].tolist() for i, a in enumerate(names)}}

    def angles(self, leg: int) -> tuple[float, float]:
        """``(pi_h, pi_v)`` (rad): leg ``leg``'s azimuth and its climb (MSS's signs)."""
        d = self.points[leg + 1] - self.points[leg]
        pi_v = math.atan2(-d[2], math.hypot(d[0], d[1])) if self.dim == 3 else 0.0
        return math.atan2(d[1], d[0]), pi_v

    def errors(self, p: Sequence[float] | np.ndarray, leg: int = 0) -> PathErrors:
        """The errors of position ``p`` on leg ``leg``, or a later one if ``p`` is past it.

        The leg switches when the along-track distance left is under ``R_switch`` (as MSS's
        2-D laws); past the last waypoint the last leg continues.
        """
        L = self.lengths
        k = max(0, min(int(leg), L.size - 1))
        while True:
            e = self._on_leg(np.asarray(p, dtype=float), k)
            if k < L.size - 1 and L[k] - e[0] < self.R_switch:
                k += 1
                continue
            return PathErrors(e[0], e[1], e[2], k, float(L[:k].sum() + e[0]))

    def _on_leg(self, p: np.ndarray, k: int) -> tuple[float, float, float]:
        pi_h, pi_v = self.angles(k)
        d = p[: self.dim] - self.points[k]
        ch, sh, cv, sv = math.cos(pi_h), math.sin(pi_h), math.cos(pi_v), math.sin(pi_v)
        a = ch * d[0] + sh * d[1]
        c = -sh * d[0] + ch * d[1]
        if self.dim == 2:
            return a, c, 0.0
        return cv * a - sv * d[2], c, sv * a + cv * d[2]


def lawn_mower(
    origin: Sequence[float], heading_deg: float, length: float, spacing: float, lanes: int,
    depth: float | None = None, depth_step: float = 0.0, turn_points: int = 0,
) -> np.ndarray:  # fmt: skip
    """A lawn-mower (boustrophedon) survey: ``lanes`` parallel lanes of ``length`` (m).

    From ``origin`` (x, y in {n}, m) the first lane goes ``heading_deg`` (from north); the
    next lanes are ``spacing`` (m) to starboard of it, alternating direction. Each lane's end
    joins the next lane's start by a straight leg, or with ``turn_points`` > 0 by a half circle
    of diameter ``spacing`` through that many points (a turn a craft can sail). With ``depth``
    (m, down) the waypoints are 3-D: each lane ``depth_step`` deeper than the last, the depth
    changing along the turn. Returns the waypoints (rows of x, y[, z]).
    """
    if not (isinstance(lanes, int) and lanes >= 1):
        raise ValueError(f"lanes: must be an integer >= 1 (got {lanes!r})")
    if not (length > 0 and spacing > 0 and math.isfinite(length) and math.isfinite(spacing)):
        raise ValueError("length and spacing: must be finite numbers > 0 (m)")
    if not (isinstance(turn_points, int) and 0 <= turn_points <= 1000):
        raise ValueError(f"turn_points: must be an integer from 0 to 1000 (got {turn_points!r})")
    h = math.radians(heading_deg)
    along, side = np.array([math.cos(h), math.sin(h)]), np.array([-math.sin(h), math.cos(h)])
    o = np.asarray(origin, dtype=float)[:2]
    pts: list[list[float]] = []

    def add(xy: np.ndarray, z: float) -> None:
        pts.append([*xy, z] if depth is not None else list(xy))

    z0 = 0.0 if depth is None else depth
    for i in range(lanes):
        a, b = (0.0, length) if i % 2 == 0 else (length, 0.0)
        z = z0 + i * depth_step
        add(o + a * along + i * spacing * side, z)
        add(o + b * along + i * spacing * side, z)
        if turn_points and i < lanes - 1:  # the half circle to the next lane's start
            c = o + b * along + (i + 0.5) * spacing * side
            out = along if i % 2 == 0 else -along
            for j in range(1, turn_points + 1):
                q = math.pi * j / (turn_points + 1)
                xy = c - 0.5 * spacing * math.cos(q) * side + 0.5 * spacing * math.sin(q) * out
                add(xy, z + depth_step * j / (turn_points + 1))
    return np.array(pts)
