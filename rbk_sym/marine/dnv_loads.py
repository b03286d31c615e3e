"""The environment's forces of DNV-ST-0111 (December 2021) level 1, from the main dimensions.

Section 3 of the standard gives the mean wind (3.5), current (3.6) and wave-drift (3.7) forces
on a vessel keeping station from its main dimensions and areas alone (its Table A-2), with
wind, waves and current from the same direction (3.3). Here they are in {b}'s axes: x
forward, y to **starboard**, the moment N positive turning the bow to starboard (the standard's
y is to port and its moment bow to port: both change sign, the levers do not). Lengths along
x are from Lpp/2 (forward positive), as the standard's; forces in N, moments in N m about
Lpp/2. ``from`` is where the weather comes from relative to the bow (rad, clockwise: pi/2 from
starboard); ``beta`` is its angle off the bow in [0, pi] (the formulas are symmetric).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rbk_sym.marine.dp_weather import Weather

__all__ = ["RHO_AIR", "RHO_WATER", "TP_PER_TZ", "Hull", "level1_loads"]

#: Densities of air and sea water (kg/m^3), 3.5 and 3.6
RHO_AIR, RHO_WATER, G = 1.226, 1026.0, 9.81
#: Tp = 1.4049 Tz: the Pierson-Moskowitz sea of 3.3
TP_PER_TZ = 1.4049
#: Default bow angle (deg) when the file gives none (the standard's Figure 3-2)
BOW_ANGLE_DEG = 35.0


@dataclass(frozen=True, kw_only=True)
class Hull:
    """The main dimensions of Table A-2 (SI; x from Lpp/2, forward positive)."""

    name: str
    lpp: float
    breadth: float
    draught: float
    #: Wind: frontal and lateral projected areas above the water (m^2), the lateral's centre
    wind_area_front: float
    wind_area_side: float
    x_wind: float = 0.0
    #: Current: the lateral underwater area (m^2; Lpp T by default) and its centre
    current_area_side: float = 0.0
    x_current: float = 0.0
    #: Waves: L_OS, the length under water (Lpp by default), and X_LOS, the position of its middle
    l_os: float = 0.0
    x_los: float = 0.0
    #: The bow angle (rad) and the water-plane area coefficient aft of Lpp/2, A_WLaft / (Lpp B / 2)
    bow_angle: float = math.radians(BOW_ANGLE_DEG)
    cwl_aft: float = 1.0
    #: The aft-most points (x, y; m, y to starboard) of skegs or gondolas (3.11.5)
    skegs: tuple[tuple[float, float], ...] = ()

    def __post_init__(self) -> None:
        """``ValueError`` naming a dimension no hull has."""
        for k in ("lpp", "breadth", "draught"):
            v = getattr(self, k)
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"{k}: must be a finite length > 0 m (got {v!r})")
        for k in ("wind_area_front", "wind_area_side", "current_area_side", "l_os"):
            v = getattr(self, k)
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"{k}: must be finite and >= 0 (got {v!r})")
        if not 0 < self.bow_angle < math.pi / 2:
            raise ValueError(f"bow angle: must be between 0 and 90 deg (got "
                             f"{math.degrees(self.bow_angle):g})")  # fmt: skip

    @property
    def current_area(self) -> float:
        """A_L,current (m^2): the given one, or Lpp T."""
        return self.current_area_side or self.lpp * self.draught

    @property
    def los(self) -> float:
        """L_OS (m): the given one, or Lpp."""
        return self.l_os or self.lpp

    @property
    def cwl(self) -> float:
        """C_WLaft within the standard's range [0.85, 1.15] (3.7)."""
        return min(max(self.cwl_aft, 0.85), 1.15)


def _period(t: float) -> float:
    """3.7's f(T') = T'^-3 exp(1 - T'^-3) for T' >= 1, else 1: the drift of a longer sea."""
    if t < 1.0:
        return 1.0
    t3 = t**-3
    return t3 * math.exp(1.0 - t3)


def level1_loads(hull: Hull, weather: Weather, from_rad: float) -> dict[str, np.ndarray]:
    """The mean wind (3.5), current (3.6) and wave drift (3.7) [X, Y, N] (N, N m; no allowance).

    Each pushes the way the weather goes; N about Lpp/2.
    """
    d = from_rad % (2 * math.pi)
    beta = d if d <= math.pi else 2 * math.pi - d
    k, c, s = beta / math.pi, math.cos(d), math.sin(d)
    L = hull.lpp
    q = 0.5 * RHO_AIR * weather.wind**2
    wy = -q * hull.wind_area_side * 0.9 * s
    wind = [q * hull.wind_area_front * -0.7 * c, wy, wy * (hull.x_wind + 0.3 * (1 - 2 * k) * L)]
    q = 0.5 * RHO_WATER * weather.current**2
    cy = -q * hull.current_area * 0.6 * s
    lever = min(max(0.4 * (1 - 2 * k), -0.2), 0.25)
    current = [q * hull.breadth * hull.draught * -0.07 * c, cy, cy * (hull.x_current + lever * L)]
    waves = [0.0, 0.0, 0.0]
    if weather.Hs > 0 and weather.Tp > 0:
        tz = weather.Tp / TP_PER_TZ
        q = 0.5 * RHO_WATER * G * weather.Hs**2
        h1_bow, h1_aft = 0.8 * hull.bow_angle**0.45, 0.7 * hull.cwl**2
        h1 = h1_bow + k * (h1_aft - h1_bow)
        h2 = 0.05 + 0.95 * math.atan(1.45 * (beta - 1.75))
        surge = _period(tz / (0.9 * L**0.33))
        sway = _period(tz / (0.75 * math.sqrt(hull.breadth)))
        y = -q * hull.los * 0.09 * s * sway
        waves = [q * hull.breadth * 0.09 * h1 * h2 * surge, y,
                 y * (hull.x_los + (0.05 - 0.14 * k) * hull.los)]  # fmt: skip
    return {"wind": np.array(wind), "current": np.array(current), "waves": np.array(waves)}
