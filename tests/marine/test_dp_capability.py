"""DP capability, DNV-ST-0111 level 2: Table 2-1, the A B C D rules, and each limit held by the
thrusters and the force at 1.05 times its wind not, judged by the exact least residual
(``tests/alloc_reference.py``: Wolfe's minimum-norm point over the circumscribed discs, its
linear step an LP held equal to HiGHS in ``test_allocation.py``)."""

from __future__ import annotations

import math

import alloc_reference as ref
import numpy as np
import pytest

from rbk_sym.io.vessel import load_vessel
from rbk_sym.marine.allocation import Allocator
from rbk_sym.marine.dp_capability import (
    WIND_TOLERANCE,
    AllocatorBalance,
    CapabilityCase,
    HeadingLimit,
    capability,
    capability_numbers,
)
from rbk_sym.marine.dp_environment import Environment
from rbk_sym.marine.dp_weather import BEAUFORT, beaufort_number, weather_at
from rbk_sym.mpc.scenario import load_scenario

#: The vessels and the scenarios whose wind model and hydrodynamic data they take
VESSELS = {"osv": "dp_osv", "supply": "dp_seastate"}


def test_table_2_1_and_its_interpolation() -> None:
    assert BEAUFORT[6] == (6, 13.8, 3.1, 8.5, 0.75)  # the standard's Beaufort 6
    assert [r[0] for r in BEAUFORT] == list(range(12))
    w = weather_at(0.5 * (13.8 + 17.1))  # half way from Beaufort 6 to 7
    assert (w.Hs, w.Tp, w.current) == pytest.approx((0.5 * (3.1 + 4.2), 0.5 * (8.5 + 9.0), 0.75))
    assert weather_at(40.0).Hs == 12.1  # beyond the table: Beaufort 11's waves
    assert weather_at(0.7).Tp == 3.5 and weather_at(0.0).Hs == 0.0
    assert (beaufort_number(13.79), beaufort_number(13.8), beaufort_number(32.6)) == (5, 6, 11)
    with pytest.raises(ValueError, match="wind: must be a finite speed >= 0"):
        weather_at(-1.0)


def _case(failed: tuple[str, ...], winds: dict[float, float]) -> CapabilityCase:
    z = np.zeros(3)
    return CapabilityCase(failed=failed, headings=tuple(
        HeadingLimit(from_deg=h, limiting_wind=w, tau_limit=z, tau_over=z) for h, w in winds.items()))  # fmt: skip


def test_the_numbers_are_the_worst_near_the_bow_and_all_round() -> None:
    """A, C: the worst within 30 deg of the bow (330 and 30 count, 40 does not); B, D: all round;
    C, D: the worst failure case."""
    intact = _case((), {0.0: 30.0, 30.0: 20.0, 40.0: 5.0, 180.0: 25.0, 330.0: 18.0})
    one = _case(("a",), {0.0: 14.0, 30.0: 11.0, 40.0: 14.0, 180.0: 3.0, 330.0: 14.0})
    two = _case(("b",), {0.0: 10.8, 30.0: 25.0, 40.0: 25.0, 180.0: 25.0, 330.0: 25.0})
    assert capability_numbers([intact, one, two]) == {"A": 7, "B": 2, "C": 5, "D": 1}
    assert capability_numbers([intact]) == {"A": 7, "B": 2, "C": None, "D": None}


@pytest.fixture(scope="module", params=sorted(VESSELS))
def level_2(request: pytest.FixtureRequest) -> tuple[Allocator, Environment, list[CapabilityCase]]:
    v = load_vessel(request.param)
    sea, wind = load_scenario(VESSELS[request.param]).weather(v)
    env = Environment.of(v, sea, wind)
    A = Allocator(v.actuators)  # type: ignore[arg-type]
    cases = [(), (A.layout.names[0],), (A.layout.names[-1],)]
    return A, env, capability(AllocatorBalance(A, env), cases, [10.0 * k for k in range(36)])


@pytest.mark.slow
def test_each_limit_is_held_and_the_force_at_105_percent_of_its_wind_is_not(level_2) -> None:  # type: ignore[no-untyped-def]
    """For every heading of each case: the least residual of the limit's force is within
    0.5 % of it (held), and of the force at 1.05 times the wind above zero (not held) even
    over the circumscribed discs (a lower bound: no allocation at all could give it)."""
    A, env, cases = level_2
    L = A.layout
    checked = 0
    for c in cases:
        dead = A.failed_mask(c.failed)
        for h in c.headings:
            rad = math.radians(h.from_deg)
            np.testing.assert_allclose(h.tau_limit, env.tau(weather_at(h.limiting_wind), rad))
            size = float(np.linalg.norm(L.weight * h.tau_limit))
            assert ref.least_residual(L, -h.tau_limit, dead) <= 0.005 * max(size, 1.0)
            if h.beyond_table:  # the table's last step is held: no limit within it
                assert h.limiting_wind == BEAUFORT[-1][1]
                continue
            assert ref.least_residual(L, -h.tau_over, dead) > 0.0, (c.failed, h.from_deg)
            checked += 1
    assert checked >= 36  # most headings have a limit within the table


def test_the_bisection_ends_within_its_tolerance_of_the_edge(level_2) -> None:  # type: ignore[no-untyped-def]
    """Just above each limit (by the bisection's width) the allocation no longer holds."""
    from rbk_sym.marine.envelope import attainable

    A, env, cases = level_2
    for c in cases[:2]:
        for h in c.headings[::6]:
            if h.beyond_table or h.limiting_wind == 0.0:
                continue
            rad = math.radians(h.from_deg)
            assert attainable(A, -env.tau(weather_at(h.limiting_wind), rad), c.failed)
            above = h.limiting_wind + 1.01 * WIND_TOLERANCE
            assert not attainable(A, -env.tau(weather_at(above), rad), c.failed)


def test_the_loads_point_the_way_the_weather_goes(level_2) -> None:  # type: ignore[no-untyped-def]
    """From ahead the wind, current and drift push aft; from starboard (90 deg) to port; the
    current's loads mirror from port and starboard (the model is symmetric), and so do the
    wind's X and Y (its N is MSS's Blendermann formula, its own for winds from port only)."""
    _, env, _ = level_2
    w = weather_at(15.0)
    ahead = env.parts(w, 0.0)
    assert all(ahead[k][0] < 0 for k in ("wind", "current", "waves"))
    beam, other = env.parts(w, math.pi / 2), env.parts(w, -math.pi / 2)
    assert beam["wind"][1] < 0 and beam["current"][1] < 0 and beam["waves"][1] < 0
    mirror = np.array([1.0, -1.0, -1.0])
    np.testing.assert_allclose(other["current"], mirror * beam["current"], rtol=1e-9, atol=1e-6)
    np.testing.assert_allclose(other["wind"][:2], mirror[:2] * beam["wind"][:2], rtol=1e-9, atol=1e-6)  # fmt: skip


def test_level_2_needs_a_wind_model() -> None:
    with pytest.raises(ValueError, match=r"wind: levels 2 and 3 need the vessel's wind model"):
        Environment.of(load_vessel("osv"), None, None)
