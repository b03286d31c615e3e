"""Line-of-sight guidance in the project's style: a law, a path, its parameters, one object.

:class:`LOSGuidance` steps one of MSS's laws (:mod:`rbk_sym.guidance.mss`, the one definition of
each) along a :class:`~rbk_sym.guidance.paths.WaypointPath`, carrying the law's state:
``los`` (``LOSchi``: the course), ``ilos`` (``ILOSpsi``: integral), ``alos`` (``ALOSpsi``: the
crab angle adapted); on a 3-D path ``ALOS3D`` (heading and pitch; ``los`` is it without
adaptation). Each :meth:`~LOSGuidance.step` gives the references an inner loop tracks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from rbk_sym.guidance.mss import ALOS3D, ALOSpsi, ILOSpsi, LOSchi
from rbk_sym.guidance.paths import WaypointPath

__all__ = ["LAWS", "LOSGuidance", "LOSSettings"]

#: The laws by name
LAWS = ("los", "ilos", "alos")


@dataclass(kw_only=True, frozen=True)
class LOSSettings:
    """A law and its parameters (MSS's names; m, rad, 1/s).

    ``Delta_h``, ``Delta_v`` the look-ahead distances; ``gamma_h``, ``gamma_v`` the adaptive
    gains (``alos``); ``kappa`` the integral gain (``ilos``); ``M_theta_deg`` ``ALOS3D``'s bound
    on its estimates.
    """

    law: str = "alos"
    Delta_h: float = 10.0
    Delta_v: float = 20.0
    gamma_h: float = 0.001
    gamma_v: float = 0.0005
    kappa: float = 0.001
    M_theta_deg: float = 20.0

    def validate(self) -> None:
        """``ValueError`` naming the first bad field."""
        if self.law not in LAWS:
            raise ValueError(f"law: must be one of {', '.join(LAWS)} (got {self.law!r})")
        for name in ("Delta_h", "Delta_v"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"{name}: the look-ahead distance must be > 0 m (got {v!r})")
        for name in ("gamma_h", "gamma_v", "kappa", "M_theta_deg"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"{name}: must be a finite number >= 0 (got {v!r})")


@dataclass(frozen=True)
class Guidance:
    """One step's references: heading (or course) and pitch (rad), cross-track errors (m)."""

    psi: float
    theta: float
    cross: float
    vertical: float
    leg: int


class LOSGuidance:
    """MSS's law ``settings.law`` on ``path``, stepped every ``h`` seconds."""

    def __init__(self, path: WaypointPath, settings: LOSSettings, h: float) -> None:
        settings.validate()
        if not (math.isfinite(h) and h > 0):
            raise ValueError(f"h: the guidance step must be > 0 s (got {h!r})")
        self.path, self.settings, self.h = path, settings, float(h)
        self.reset()

    def reset(self) -> None:
        """MSS's ``clear``: the first waypoint active, the estimates zero."""
        self.state: Any = None

    def step(self, x: float, y: float, z: float = 0.0) -> Guidance:
        """The references at position ``(x, y[, z])`` (m in {n}); the law's state moves on."""
        s, p, h, wpt = self.settings, self.path, self.h, self.path.wpt
        if p.dim == 3:
            gamma = (s.gamma_h, s.gamma_v) if s.law == "alos" else (0.0, 0.0)
            psi, theta, ye, ze, _, _, self.state = ALOS3D(
                x, y, z, s.Delta_h, s.Delta_v, gamma[0], gamma[1], math.radians(s.M_theta_deg),
                h, p.R_switch, wpt, state=self.state,
            )  # fmt: skip
            return Guidance(psi, theta, ye, ze, self.state.k - 1)
        if s.law == "los":
            psi, ye, self.state = LOSchi(x, y, s.Delta_h, p.R_switch, wpt, state=self.state)
        elif s.law == "ilos":
            psi, ye, self.state = ILOSpsi(x, y, s.Delta_h, s.kappa, h, p.R_switch, wpt,
                                          state=self.state)  # fmt: skip
        else:
            psi, ye, _, _, self.state = ALOSpsi(x, y, s.Delta_h, s.gamma_h, h, p.R_switch, wpt,
                                                state=self.state)  # fmt: skip
        return Guidance(psi, 0.0, ye, 0.0, self.state.k - 1)
