"""The weather of DNV-ST-0111 (December 2021), Table 2-1, and its interpolation.

For each Beaufort number: the step's upper wind speed (m/s, at 10 m above the sea), the
significant wave height Hs (m), the peak period Tp (s) and the current (m/s). Between two
steps, Hs, Tp and the current are interpolated linearly in the wind speed, for a limiting wind
found between them. Wind, waves and current come from the same direction.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["BEAUFORT", "DYNAMIC_ALLOWANCE", "Weather", "beaufort_number", "weather_at"]

#: The factor on the environment's mean loads at levels 1 and 2 (3.2.2)
DYNAMIC_ALLOWANCE = 1.25

#: Table 2-1: (Beaufort number, wind (m/s), Hs (m), Tp (s), current (m/s))
BEAUFORT: tuple[tuple[int, float, float, float, float], ...] = (
    (0, 0.0, 0.0, 0.0, 0.0),
    (1, 1.5, 0.1, 3.5, 0.25),
    (2, 3.4, 0.4, 4.5, 0.5),
    (3, 5.4, 0.8, 5.5, 0.75),
    (4, 7.9, 1.3, 6.5, 0.75),
    (5, 10.7, 2.1, 7.5, 0.75),
    (6, 13.8, 3.1, 8.5, 0.75),
    (7, 17.1, 4.2, 9.0, 0.75),
    (8, 20.7, 5.7, 10.0, 0.75),
    (9, 24.4, 7.4, 10.5, 0.75),
    (10, 28.4, 9.5, 11.5, 0.75),
    (11, 32.6, 12.1, 12.0, 0.75),
)
_TABLE = np.array([row[1:] for row in BEAUFORT])


@dataclass(frozen=True)
class Weather:
    """One weather condition: wind (m/s), Hs (m), Tp (s) and current (m/s)."""

    wind: float
    Hs: float
    Tp: float
    current: float


def weather_at(wind: float) -> Weather:
    """The weather of Table 2-1 at the wind speed ``wind`` (m/s).

    Hs, Tp and the current interpolated linearly between the two steps around it; from calm
    to Beaufort 1 the period is Beaufort 1's (a wave of no height has no period of its own);
    beyond Beaufort 11 the waves and current stay as at 11. ``ValueError`` for a wind < 0.
    """
    if not np.isfinite(wind) or wind < 0:
        raise ValueError(f"wind: must be a finite speed >= 0 m/s (got {wind!r})")
    w = _TABLE[:, 0]
    Hs, Tp, cur = (float(np.interp(wind, w, _TABLE[:, k])) for k in (1, 2, 3))
    if wind <= w[1]:
        Tp = float(_TABLE[1, 2])
    return Weather(wind=float(wind), Hs=Hs, Tp=Tp, current=cur)


def beaufort_number(wind: float) -> int:
    """The DP capability number of a limiting wind: the highest step whose wind it reaches."""
    return max(b for b, w, *_ in BEAUFORT if w <= wind + 1e-9)
