"""Station keeping in waves on estimates with wave filtering: the shipped ``dp_wave_filter``.

The supply vessel in dp_seastate's sea, the controller on the model's EKF with a 2nd-order
wave model per x, y and psi. Against the same run on the EKF without the wave model: the
thrust's content at the waves' frequencies (0.4 to 1.3 rad/s, about the peak 0.70 rad/s) is
under 40 % of it for every actuator, while the vessel stays within 3 m of the setpoint and
4 deg of its heading (7 deg in the filter's first minute, as the sea's mean yaw drift sets in
before the filter has learnt it) and reaches.
"""

from __future__ import annotations

import numpy as np
import pytest
from support import ROOT

from rbk_sym.io.vessel import load_vessel
from rbk_sym.mpc.closed_loop import ClosedLoop, run_scenario
from rbk_sym.mpc.scenario import load_scenario, parse_scenario

TEXT = (ROOT / "rbk_sym" / "scenarios" / "dp_wave_filter.toml").read_text()


def _band(x: np.ndarray, dt: float, lo: float = 0.4, hi: float = 1.3) -> np.ndarray:
    """``x`` (mean removed) with only its content from ``lo`` to ``hi`` rad/s."""
    X = np.fft.rfft(x - x.mean())
    w = 2 * np.pi * np.fft.rfftfreq(x.size, dt)
    return np.fft.irfft(np.where((w > lo) & (w < hi), X, 0.0), x.size)


def _wave_thrust(loop: ClosedLoop) -> np.ndarray:
    """Per actuator, the rms of the thrust in the waves' band (after the first 100 s)."""
    dt = float(loop.t[1] - loop.t[0])
    U = loop.U[100:]
    return np.array([_band(U[:, j], dt).std() for j in range(U.shape[1])])


@pytest.fixture(scope="module")
def runs() -> dict[str, ClosedLoop]:
    supply = load_vessel("supply")
    a, b = TEXT.index("[estimation]"), TEXT.index("[tolerance]")
    plain = parse_scenario(TEXT[:a] + TEXT[b:], "no wave filter")
    return {"filtered": run_scenario(supply, load_scenario("dp_wave_filter")),
            "plain": run_scenario(supply, plain)}  # fmt: skip


def test_the_thrusters_do_not_chase_the_waves(runs: dict[str, ClosedLoop]) -> None:
    f, p = _wave_thrust(runs["filtered"]), _wave_thrust(runs["plain"])
    assert np.all(f < 0.4 * p), (f, p)


def test_it_keeps_station_on_the_filtered_estimates(runs: dict[str, ClosedLoop]) -> None:
    loop = runs["filtered"]
    assert loop.reached and loop.estimator == "ekf" and loop.X_hat is not None
    on = loop.t >= 60.0  # after the filter's first minute (it starts knowing no bias or wave)
    assert np.hypot(loop.X[:, 0], loop.X[:, 1]).max() < 3.0
    assert (
        np.degrees(np.abs(loop.X[on, 2]).max()) < 4.0
        and np.degrees(np.abs(loop.X[:, 2]).max()) < 7.0
    )
