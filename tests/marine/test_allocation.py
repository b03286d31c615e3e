"""Thrust allocation (:mod:`rbk_sym.marine.allocation`) against an exact reference.

The reference (``tests/alloc_reference.py``): the least residual over the thrusters' attainable
set by Wolfe's minimum-norm-point algorithm, each linear step an LP (HiGHS through scipy, or
its vertices, held equal here), the azimuths' discs as circumscribed polygons: a lower bound
on the exact least residual. Also: the inputs give the force reported, failed thrusters give
none, rates, angle limits and forbidden sectors hold from step to step, the envelope agrees
with the allocation.
"""

from __future__ import annotations

from importlib import resources

import alloc_reference as ref
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rbk_sym.backend import NUMPY
from rbk_sym.io.vessel import load_vessel, parse_vessel
from rbk_sym.marine.allocation import AllocationWeights, Allocator
from rbk_sym.marine.allocation_layout import allowed_intervals
from rbk_sym.marine.envelope import attainable, envelope
from rbk_sym.marine.vessel import Vessel

#: The residual may exceed the exact least one by this fraction of the demand (the issue's
#: 0.5 %; the polygon of 64 sides a turn loses at most 0.12 % of an azimuth's thrust)
GAP = 0.005


def _demands(A: Allocator, n: int, seed: int) -> list[tuple[np.ndarray, tuple[str, ...]]]:
    """``n`` seeded demands up to 1.5 times the thrusters' reach, intact and each failed."""
    L = A.layout
    rng = np.random.default_rng(seed)
    F = float(L.scale.sum())
    size = np.array([F / 3, F / 3, F * L.moment_arm / 6])
    cases: list[tuple[str, ...]] = [(), *((nm,) for nm in L.names)]
    return [(rng.normal(size=3) * size * rng.uniform(0.1, 1.5), cases[k % len(cases)])
            for k in range(n)]  # fmt: skip


def _gaps(name: str, n: int, seed: int) -> tuple[float, int, int]:
    A = Allocator(load_vessel(name).actuators)
    L = A.layout
    worst, inside, outside = 0.0, 0, 0
    for tau, failed in _demands(A, n, seed):
        r = A.allocate(tau, failed=failed)
        given_tau = np.asarray(A.actuators.tau(NUMPY, r.u), dtype=float).reshape(6)[[0, 1, 5]]
        assert np.allclose(given_tau, r.tau, rtol=1e-12, atol=1e-6)  # the inputs give it
        assert np.allclose(r.tau + r.residual, tau, rtol=1e-14, atol=1e-6)
        for i, nm in enumerate(L.names):
            if nm in failed:
                assert r.z[i] == 0.0
        ours = float(np.linalg.norm(L.weight * r.residual))
        size = float(np.linalg.norm(L.weight * tau))
        least = ref.least_residual(L, tau, A.failed_mask(failed))
        inside, outside = inside + (least == 0.0), outside + (least > 0.0)
        assert least <= ours * (1 + 1e-9) + 1e-6  # the bound is one
        worst = max(worst, (ours - least) / size)
    return worst, inside, outside


@pytest.mark.slow
@pytest.mark.parametrize("name", ["osv", "supply"])
def test_the_residual_is_the_exact_least_one_on_2000_demands(name: str) -> None:
    worst, inside, outside = _gaps(name, 2000, seed=11)
    assert worst <= GAP
    assert inside >= 400 and outside >= 400  # both sides of the attainable set are tried


def test_the_residual_is_the_least_one_on_a_few_demands() -> None:
    worst, inside, outside = _gaps("osv", 60, seed=3)
    assert worst <= GAP and inside > 0 and outside > 0


@pytest.mark.parametrize("name", ["osv", "supply"])
def test_the_reference_s_linear_step_is_the_lp_s(name: str) -> None:
    pytest.importorskip("scipy")
    A = Allocator(load_vessel(name).actuators)
    rng = np.random.default_rng(5)
    dead = np.zeros(A.layout.n, dtype=bool)
    for combo in list(__import__("itertools").product(*ref.lobes(A.layout, dead)))[:4]:
        P = ref.Polytope(A.layout, dead, combo)
        for _ in range(5):
            d = rng.normal(size=3)
            assert P.support(d)[0] == pytest.approx(P.support_lp(d), rel=1e-9)


def test_a_demand_in_reach_is_met_and_the_smallest_thrusts_do_it() -> None:
    A = Allocator(load_vessel("supply").actuators)
    r = A.allocate([1e5, 0.0, 0.0])
    assert np.abs(r.residual).max() < 1e-6
    # surge from the two mains alone, equally: the tunnels push across
    assert r.u[4] == pytest.approx(5e4, rel=1e-9) and r.u[5] == pytest.approx(5e4, rel=1e-9)
    assert np.abs(r.u[:4]).max() < 1e-6
    assert A.allocate([0.0, 0.0, 0.0]).cost == 0.0


def test_a_failed_thruster_gives_nothing_and_the_rest_take_its_share() -> None:
    A = Allocator(load_vessel("osv").actuators)
    tau = np.array([0.0, 2e5, 0.0])
    r = A.allocate(tau, failed=("bow_tunnel_1",))
    assert r.u[0] == 0.0 and np.abs(r.residual).max() < 1e-6
    with pytest.raises(ValueError, match="failed: no thruster 'nope'"):
        A.allocate(tau, failed=("nope",))


@pytest.mark.parametrize("name", ["osv", "supply"])
def test_every_thruster_failed_gives_nothing_and_says_so(name: str) -> None:
    A = Allocator(load_vessel(name).actuators)
    r = A.allocate([1e5, 0.0, 1e6], failed=A.layout.names)
    assert np.all(r.z[: A.layout.n] == 0.0) and r.residual == pytest.approx([1e5, 0.0, 1e6])
    r = A.allocate([1e5, 0.0, 1e6], failed=A.layout.names, previous=r, dt=1.0)
    assert np.all(r.z[: A.layout.n] == 0.0) and np.all(np.isfinite(r.u))


@pytest.mark.parametrize("bad", [[np.nan, 0, 0], [0, 0], [np.inf, 0, 0, 0, 0, 0]])
def test_a_bad_demand_is_refused(bad: list[float]) -> None:
    with pytest.raises(ValueError, match="tau: must be 3 finite numbers"):
        Allocator(load_vessel("osv").actuators).allocate(np.array(bad, dtype=float))


def test_six_dof_balances_every_dof_and_says_what_it_cannot_give() -> None:
    A = Allocator(load_vessel("osv").actuators, "6dof")
    r = A.allocate([1e5, 0, 5e4, 0, 0, 1e6])  # no thruster pushes down: Z is left over
    assert r.residual[2] == pytest.approx(5e4, rel=1e-9)
    assert np.abs(r.residual[[0, 1, 3, 4, 5]]).max() < 1e-3


def test_the_weights_are_checked() -> None:
    with pytest.raises(ValueError, match="weights"):
        Allocator(load_vessel("osv").actuators, weights=AllocationWeights(slack=0.0))


_RATES = """
[[actuators]]
name = "bow"
kind = "tunnel"
position = [30.0, 0.0, 0.0]
thrust_min = -1e5
thrust_max = 1e5
thrust_rate = 2e4

[[actuators]]
name = "az_port"
kind = "azimuth"
position = [-30.0, -6.0, 0.0]
thrust_min = -2e5
thrust_max = 3e5
thrust_rate = 5e4
alpha_rate_deg = 10.0
forbidden_deg = [[80.0, 100.0]]

[[actuators]]
name = "az_stbd"
kind = "azimuth"
position = [-30.0, 6.0, 0.0]
thrust_min = -2e5
thrust_max = 3e5
thrust_rate = 5e4
alpha_rate_deg = 10.0
forbidden_deg = [[-100.0, -80.0]]
"""


def _hull() -> str:
    """The shipped supply vessel's file up to its thrusters."""
    text = resources.files("rbk_sym").joinpath("vessels", "supply.toml").read_text()
    return text.split("[[actuators]]")[0]


def _rated_vessel() -> Vessel:
    return parse_vessel(_hull() + _RATES, "rated")


def test_rates_angle_limits_and_forbidden_sectors_hold_from_step_to_step() -> None:
    v = _rated_vessel()
    assert v.actuators is not None
    A = Allocator(v.actuators)
    L = A.layout
    assert L.allowed[0] == allowed_intervals(-np.pi, np.pi, ((np.radians(80), np.radians(100)),))
    dt = 0.2
    prev = A.allocate([0.0, 0.0, 0.0])
    rng = np.random.default_rng(2)
    for k in range(300):
        tau = np.array([3e5 * np.sin(0.02 * k), 2e5 * np.cos(0.013 * k), 4e6 * np.sin(0.007 * k)])
        tau += rng.normal(size=3) * [2e4, 2e4, 2e5]
        r = A.allocate(tau, previous=prev, dt=dt, failed=("bow",) if k > 200 else ())
        dz = r.z - prev.z
        if k == 201:  # the failed one stops at once, whatever its rate
            assert r.z[0] == 0.0
            dz[0] = 0.0
        assert np.all(np.abs(dz[: L.n]) <= L.u_rate * dt * (1 + 1e-9) + 1e-12)
        assert np.all(np.abs(dz[L.n :]) <= L.alpha_rate * dt * (1 + 1e-9) + 1e-12)
        for j in range(2):
            assert L.interval_of(j, float(r.z[L.n + j])) is not None  # never in a sector
        assert np.all(r.z[: L.n] >= L.u_min - 1e-12) and np.all(r.z[: L.n] <= L.u_max + 1e-12)
        prev = r


def test_the_forbidden_sector_is_checked_in_the_vessel_file() -> None:
    base = _hull()
    for bad, says in (("[[100.0, 80.0]]", "from < to"), ('"x"', r"must be a number in \[-360, 360\]"),
                      ("[[0.0, 360.0]]", "less than a turn")):  # fmt: skip
        text = _RATES.replace("forbidden_deg = [[80.0, 100.0]]", f"forbidden_deg = {bad}")
        with pytest.raises(ValueError, match=f"actuators.az_port.forbidden_deg.*{says}"):
            parse_vessel(base + text, "bad")
    tunnel = _RATES.replace(
        "thrust_rate = 2e4\n", "thrust_rate = 2e4\nforbidden_deg = [[1.0, 2.0]]\n", 1
    )
    with pytest.raises(ValueError, match=r"actuators\.bow\.forbidden_deg: only for an azimuth"):
        parse_vessel(base + tunnel, "bad")


@settings(max_examples=40, deadline=None)
@given(st.floats(-3e6, 3e6), st.floats(-3e6, 3e6), st.floats(-8e7, 8e7))
def test_any_demand_gets_finite_inputs_within_their_bounds(X: float, Y: float, N: float) -> None:
    A = _OSV
    r = A.allocate([X, Y, N])
    lo, hi, _ = A.actuators.bounds()
    assert np.all(np.isfinite(r.u)) and np.all(r.u >= lo - 1e-6) and np.all(r.u <= hi + 1e-6)
    assert float(np.linalg.norm(A.layout.weight * r.residual)) <= float(
        np.linalg.norm(A.layout.weight * np.array([X, Y, N]))) * (1 + 1e-12) + 1e-9  # fmt: skip


_OSV = Allocator(load_vessel("osv").actuators)


def test_the_envelope_is_where_the_allocation_stops_holding() -> None:
    A = _OSV
    # without its starboard azimuth, the OSV's bow tunnels and port azimuth (+-60 deg) hold a
    # yaw moment up to about 0.6 MN m: two tunnels 2 m apart
    for failed, N in (((), 1e6), (("stern_azimuth_2",), 2e5)):
        e = envelope(A, 12, yaw_moment=N, failed=failed)
        assert e.force.max() > 3e5 and e.force.min() > 0.0
        for th, f in zip(e.theta, e.force, strict=True):
            d = np.array([np.cos(th), np.sin(th), 0.0])
            assert attainable(A, 0.999 * f * d + [0, 0, N], failed)
            assert not attainable(A, 1.003 * f * d + [0, 0, N], failed)
    assert not attainable(A, np.array([0, 0, 1e6]), ("stern_azimuth_2",))
    assert np.all(envelope(A, 8, yaw_moment=1e9).force == 0.0)  # the moment alone is too much
