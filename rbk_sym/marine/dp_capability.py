"""DP capability per DNV-ST-0111 (December 2021): the weather a vessel holds from each heading.

For each heading of the weather (``from``, deg from the bow, clockwise: 90 from starboard) and
each failure case (intact, then each redundancy group lost in turn: the worst single failure
is the worst of them), the limiting wind: the highest wind whose environment (its weather
from Table 2-1 of :mod:`~rbk_sym.marine.dp_weather`) the thrusters balance (a
:class:`Balance`: level 1's :class:`~rbk_sym.marine.dnv_balance.Level1`, the standard's
formulas against an exact MILP; level 2's :class:`AllocatorBalance`, the vessel's own models
against its constrained allocation). It is found as the standard counts
it, up from the lowest condition: the steps of Table 2-1 in turn until one is not held, then
bisection between the last held step and that one (Hs, Tp and current interpolated in the
wind), to ``WIND_TOLERANCE``. At level 2 a force is held when the constrained allocation
(:class:`~rbk_sym.marine.allocation.Allocator`, cold: every lobe of every azimuth) gives it
within :data:`~rbk_sym.marine.allocation.HELD`.

The DP capability numbers (the Beaufort numbers of the limiting winds): A the worst intact
within 30 deg of the bow, B the worst intact all round, C and D the same after the worst single
failure.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Collection, Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from rbk_sym.marine.allocation import Allocator
from rbk_sym.marine.dnv_balance import redundancy_groups
from rbk_sym.marine.dp_environment import Environment
from rbk_sym.marine.dp_weather import BEAUFORT, Weather, beaufort_number, weather_at
from rbk_sym.marine.envelope import attainable

__all__ = [
    "WIND_TOLERANCE",
    "AllocatorBalance",
    "Balance",
    "CapabilityCase",
    "HeadingLimit",
    "capability",
    "capability_numbers",
]

#: The bisection's width (m/s): far below the 5 % the check at 1.05 times the wind needs
WIND_TOLERANCE = 0.01
#: The headings within this of the bow count for A and C (deg)
BOW_SECTOR_DEG = 30.0
#: The steps' winds (m/s), Beaufort 1 to 11
_STEPS = tuple(row[1] for row in BEAUFORT[1:])


@dataclass(frozen=True)
class HeadingLimit:
    """The limiting wind from one heading and the forces [X, Y, N] (N, N m) around it."""

    from_deg: float
    limiting_wind: float
    #: The environment's load (with the allowance) at the limiting wind and at 1.05 times it:
    #: the thrusters give the first's negative, not the second's
    tau_limit: np.ndarray
    tau_over: np.ndarray
    #: True when the table's highest wind is held: the limit is beyond Table 2-1
    beyond_table: bool = False

    @property
    def beaufort(self) -> int:
        """The Beaufort number of the limiting wind."""
        return beaufort_number(self.limiting_wind)


@dataclass(frozen=True)
class CapabilityCase:
    """One failure case: the thrusters lost (none: intact) and each heading's limit."""

    failed: tuple[str, ...]
    headings: tuple[HeadingLimit, ...]


def _limit(held: Callable[[float], bool]) -> tuple[float, bool]:
    """The highest wind held, and whether it is beyond the table (``held`` at its last step)."""
    lo = 0.0
    for w in _STEPS:
        if not held(w):
            hi = w
            break
        lo = w
    else:
        return lo, True
    while hi - lo > WIND_TOLERANCE:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if held(mid) else (lo, mid)
    return lo, False


class Balance(Protocol):
    """What a level balances: the environment's load and whether the thrusters hold it."""

    def tau(self, weather: Weather, from_rad: float) -> np.ndarray:
        """The environment's load [X, Y, N] (N, N m) with the allowance."""
        ...

    def holds(self, weather: Weather, from_rad: float, failed: Collection[str] = ()) -> bool:
        """Whether the thrusters, less ``failed``, give its negative."""
        ...

    def groups(self) -> dict[str, tuple[str, ...]]:
        """The thrusters of each redundancy group, lost together."""
        ...


@dataclass(frozen=True)
class AllocatorBalance:
    """Level 2: the vessel's own loads against the constrained allocation of its actuators."""

    allocator: Allocator
    environment: Environment

    def tau(self, weather: Weather, from_rad: float) -> np.ndarray:
        """The vessel's own models' load (:meth:`Environment.tau`)."""
        return self.environment.tau(weather, from_rad)

    def holds(self, weather: Weather, from_rad: float, failed: Collection[str] = ()) -> bool:
        """Held when the allocation (cold: every lobe) gives the load's negative."""
        return attainable(self.allocator, -self.tau(weather, from_rad), failed)

    def groups(self) -> dict[str, tuple[str, ...]]:
        """The actuators' ``group`` (one without: its own)."""
        return redundancy_groups((a.name, a.group) for a in self.allocator.actuators.items)


def capability(
    balance: Balance, cases: Sequence[tuple[str, ...]], headings_deg: Sequence[float],
    progress: Callable[[str], None] | None = None,
) -> list[CapabilityCase]:  # fmt: skip
    """The limiting wind of each failure case (thruster names lost) from each heading."""
    out = []
    total, done = len(cases) * len(headings_deg), 0
    for failed in cases:
        rows = []
        for h in headings_deg:
            rad = math.radians(h)

            def held(w: float, rad: float = rad, failed: tuple[str, ...] = failed) -> bool:
                return balance.holds(weather_at(w), rad, failed)

            wind, beyond = _limit(held)
            rows.append(HeadingLimit(
                from_deg=float(h), limiting_wind=wind, beyond_table=beyond,
                tau_limit=balance.tau(weather_at(wind), rad),
                tau_over=balance.tau(weather_at(1.05 * wind), rad),
            ))  # fmt: skip
            done += 1
            if progress is not None:
                name = ", ".join(failed) or "intact"
                progress(f"dp-capability: {done}/{total} ({name}, {h:g} deg: {wind:.2f} m/s)")
        out.append(CapabilityCase(failed=tuple(failed), headings=tuple(rows)))
    return out


def capability_numbers(cases: Sequence[CapabilityCase]) -> dict[str, int | None]:
    """The DP capability numbers A B C D of the cases.

    The worst Beaufort number intact (A, B) and after the worst failure (C, D), within
    :data:`BOW_SECTOR_DEG` of the bow (A, C) or all round (B, D); C and D None without a
    failure case.
    """

    def near_bow(h: HeadingLimit) -> bool:
        return abs((h.from_deg + 180) % 360 - 180) <= BOW_SECTOR_DEG + 1e-9

    def worst(case_list: Sequence[CapabilityCase], bow: bool) -> int | None:
        nums = [h.beaufort for c in case_list for h in c.headings if not bow or near_bow(h)]
        return min(nums) if nums else None

    intact = [c for c in cases if not c.failed]
    failures = [c for c in cases if c.failed]
    return {"A": worst(intact, True), "B": worst(intact, False),
            "C": worst(failures, True), "D": worst(failures, False)}  # fmt: skip
