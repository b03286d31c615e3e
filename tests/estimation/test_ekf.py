"""The vessel model's own EKF (rbk_sym.estimation.ekf) on the Otter: convergence from a heading
wrong by 180 deg, dead reckoning through a GNSS outage, consistency (NEES over Monte Carlo
runs within its chi-square band), and bad samples that never reach the estimate."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rbk_sym.estimation.ekf import EKFSettings, ModelEKF
from rbk_sym.io.vessel import load_vessel
from rbk_sym.marine.sensors import Sensor, measurement

OTTER = load_vessel("otter")
SS = OTTER.model.state_space("SX", dofs="3dof", actuators=OTTER.actuators)
U = np.array([60.0, 40.0])  # N: a turn to starboard
GNSS = Sensor(
    kind="gnss", name="gnss", rate=5.0, noise_std=0.5, r=(0.5, 0.0, -0.5), dropouts=((30.0, 60.0),)
)
COMPASS = Sensor(kind="compass", name="compass", rate=10.0, noise_std=0.02)
GYRO = Sensor(kind="gyro", name="gyro", rate=20.0, noise_std=0.002, bias_std=0.01, bias_walk=1e-4)
SENSORS = (GNSS, COMPASS, GYRO)


def _truth(T: float, dt: float, rng: np.random.Generator, ekf: ModelEKF,
           noise: bool = False) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """States (with gyro biases) by the filter's own RK4 map; with ``noise``, the filter's
    process noise added each step (its Q dt), so the truth is the filter's model exactly."""
    z = np.r_[np.zeros(SS.nx), rng.normal(0.0, GYRO.bias_std, 3)]
    t, Z = np.arange(0.0, T + dt / 2, dt), [z]
    L = np.linalg.cholesky(ekf.Qc * dt + 1e-300 * np.eye(ekf.n)) if noise else None
    for _ in t[1:]:
        z = np.asarray(ekf.step(z, U, ekf.theta, dt)[0]).ravel()
        if L is not None:
            z = z + L @ rng.normal(size=ekf.n)
        Z.append(z)
    return t, np.array(Z)


def _h(sensor: Sensor):  # type: ignore[no-untyped-def]
    import casadi as ca

    x = ca.SX.sym("x", SS.nx)
    return ca.Function("h", [x], [measurement(sensor, SS.state_names, x)])


H = {s.name: _h(s) for s in SENSORS}


def _samples(sensor: Sensor, z: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    y = np.asarray(H[sensor.name](z[: SS.nx])).ravel()
    if sensor.kind == "gyro":
        y = y + z[SS.nx : SS.nx + 3]
    return y + rng.normal(0.0, sensor.noise_std, sensor.size)


def _run(ekf: ModelEKF, t: np.ndarray, Z: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    out = []
    for k, tk in enumerate(t):
        ekf.predict(tk, U)
        for s in SENSORS:
            period = math.floor(tk * s.rate + 1e-9) - math.floor(
                (tk - (t[1] - t[0])) * s.rate + 1e-9
            )
            if (k == 0 or period > 0) and not s.out(tk):
                ekf.update(s.name, _samples(s, Z[k], rng))
        out.append(ekf.x.copy())
    return np.array(out)


def _heading_error(E: np.ndarray) -> np.ndarray:
    i = SS.state_names.index("psi")
    return np.degrees(np.abs(np.mod(E[:, i] + math.pi, 2 * math.pi) - math.pi))


def test_from_a_heading_wrong_by_180_deg_it_converges_and_rides_out_a_gnss_outage() -> None:
    """A start at psi + 180 deg: within 2 deg by 10 s, the position within 1 m by 20 s, and
    under 3 m all through the 30 s outage (30 to 60 s) and after it."""
    rng = np.random.default_rng(7)
    ekf = ModelEKF(SS, SENSORS, np.zeros(SS.nx), EKFSettings(p0={"psi": math.pi, "x": 5, "y": 5}))
    t, Z = _truth(90.0, 0.05, rng, ekf)
    x0 = Z[0, : SS.nx].copy()
    x0[SS.state_names.index("psi")] += math.pi
    ekf = ModelEKF(SS, SENSORS, x0, EKFSettings(p0={"psi": math.pi, "x": 5, "y": 5}))
    X = _run(ekf, t, Z, rng)
    E = X - Z
    heading, pos = _heading_error(E), np.hypot(E[:, 0], E[:, 1])
    assert heading[t >= 10].max() < 2.0, heading[t >= 10].max()
    assert pos[t >= 20].max() < 1.0 and pos[(t >= 30) & (t < 60)].max() < 3.0, pos.max()
    assert np.abs(E[t >= 60, SS.nx :]).max() < 3e-3  # the gyro's biases (rad/s) found


@pytest.mark.slow
def test_the_filter_is_consistent_over_500_monte_carlo_runs() -> None:
    """NEES e^T P^-1 e at the end of 10 s, averaged over 500 runs (truth by the filter's own
    model and noises): N times it is chi-square with N n degrees of freedom; the average lies
    in that distribution's 95 % band."""
    from scipy.stats import chi2

    N, rng = 500, np.random.default_rng(11)
    s = EKFSettings(p0={"x": 1.0, "y": 1.0, "psi": 0.1, "u": 0.1, "v": 0.1, "r": 0.02},
                    q_default_velocity=1e-3, q_default_position=1e-4, q_bias=1e-8,
                    p0_bias=GYRO.bias_std, dt_max=0.1)  # fmt: skip
    nees = []
    ekf = ModelEKF(SS, SENSORS, np.zeros(SS.nx), s)
    for _ in range(N):
        t, Z = _truth(10.0, 0.1, rng, ekf, noise=True)
        ekf.reset(Z[0, : SS.nx] + rng.normal(size=SS.nx) * np.sqrt(np.diag(ekf.P0)[: SS.nx]))
        X = _run(ekf, t, Z, rng)
        e = X[-1] - Z[-1]
        nees.append(float(e @ np.linalg.solve(ekf.P, e)))
    n = ekf.n
    lo, hi = chi2.ppf([0.025, 0.975], N * n) / N  # the filter steps as the truth: dt_max = 0.1
    assert lo < np.mean(nees) < hi, (np.mean(nees), lo, hi)


bad = st.sampled_from([math.nan, math.inf, -math.inf, 1e308])


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.sampled_from(["gnss", "compass", "gyro"]), st.integers(0, 2), bad),
                min_size=1, max_size=20),
       st.lists(st.floats(0.0, 5.0), min_size=1, max_size=20))  # fmt: skip
def test_bad_and_missing_samples_never_reach_the_estimate(
    spoil: list[tuple[str, int, float]], gaps: list[float]
) -> None:
    """NaN and inf entries are rejected and counted; 1e308 is a finite (wild) sample the filter
    takes; gaps of any length between updates: the estimate and P stay finite."""
    ekf = ModelEKF(SS, SENSORS, np.zeros(SS.nx))
    t = 0.0
    rejected = 0
    for (name, j, v), gap in zip(spoil, gaps * (len(spoil) // len(gaps) + 1), strict=False):
        t += gap
        ekf.predict(t, U)
        s = next(x for x in SENSORS if x.name == name)
        y = np.zeros(s.size)
        y[min(j, s.size - 1)] = v
        if math.isfinite(v):
            continue  # a wild but finite value is a measurement: not this test's
        assert not ekf.update(name, y)
        rejected += 1
    assert sum(ekf.rejected.values()) == rejected
    assert np.all(np.isfinite(ekf.x)) and np.all(np.isfinite(ekf.P))


def test_a_quaternion_state_is_refused() -> None:
    """An additive update would not keep the quaternion's unit norm: Euler or reduced only."""
    ss = OTTER.model.state_space("SX", attitude="quaternion")
    with pytest.raises(ValueError, match="the EKF takes Euler angles"):
        ModelEKF(ss, (COMPASS,), np.zeros(ss.nx))


def test_the_wave_filter_keeps_the_wave_motion_out_of_the_low_frequency_estimate() -> None:
    """GNSS and compass see the craft plus a 0.5 m (x, y) and 2 deg (psi) oscillation at
    0.8 rad/s, a wave's first-order motion. With the 2nd-order wave model of those DOFs the
    model's states stay on the low-frequency motion and the wave states take the oscillation;
    without it the oscillation leaks into the estimate the controller would see."""
    rng = np.random.default_rng(5)
    w0 = 0.8
    probe = ModelEKF(SS, SENSORS, np.zeros(SS.nx))
    t, Z = _truth(120.0, 0.05, rng, probe)
    wave = {"x": 0.5 * np.sin(w0 * t), "y": 0.5 * np.cos(w0 * t + 0.3),
            "psi": np.radians(2.0) * np.sin(w0 * t + 1.0)}  # fmt: skip
    sensors = SENSORS

    def run(settings: EKFSettings) -> tuple[np.ndarray, ModelEKF]:
        ekf = ModelEKF(SS, sensors, Z[0, : SS.nx], settings)
        out = []
        for k, tk in enumerate(t):
            ekf.predict(tk, U)
            for s in sensors:
                if k % round(20 / s.rate) == 0:
                    y = _samples(s, Z[k], rng)
                    if s.kind == "gnss":
                        y = y + np.array([wave["x"][k], wave["y"][k]])
                    elif s.kind == "compass":
                        y = y + wave["psi"][k]
                    ekf.update(s.name, y)
            out.append(ekf.x.copy())
        return np.array(out), ekf

    filt = {d: (w0, 0.05) for d in ("x", "y", "psi")}
    with_wf, ekf = run(EKFSettings(wave_filter=filt, q_wave=0.05))
    without, _ = run(EKFSettings())
    late = t > 40
    basis = np.c_[np.sin(w0 * t[late]), np.cos(w0 * t[late])]

    def at_w0(X: np.ndarray) -> float:
        """The amplitude (m) of the estimate's x, y error at the wave's frequency."""
        E = X[late, :2] - Z[late, :2]
        return float(np.hypot(*np.linalg.lstsq(basis, E, rcond=None)[0]).max())

    assert at_w0(with_wf) < 0.05 and at_w0(without) > 0.15  # 0.5 m of wave motion
    lf = np.hypot(*(with_wf[late, :2] - Z[late, :2]).T)
    assert np.sqrt(np.mean(lf**2)) < 0.15  # the low-frequency estimate
    xi = with_wf[late, ekf.state_names.index("wave_x")]
    assert np.corrcoef(xi, wave["x"][late])[0, 1] > 0.85  # the wave state took the oscillation
    with pytest.raises(ValueError, match=r"wave_filter\.u: must be a position or an angle"):
        ModelEKF(SS, sensors, np.zeros(SS.nx), EKFSettings(wave_filter={"u": (0.8, 0.1)}))


@pytest.mark.slow
def test_the_default_sensors_accelerometer_bias_is_estimated_on_the_readme_zig_zag() -> None:
    """The README's zig-zag 20/20 (Otter, 3-DOF, 150 s) with the default sensors, whose
    accelerometer has a constant bias of 0.05 m/s^2 std: the filter estimates it as it does the
    gyro's, so the position stays within 0.05 m rms (several times that with the bias left out;
    0.019 m with no accelerometer), and the bias estimate meets the drawn one."""
    from rbk_sym.estimation.run import estimate_log, state_errors
    from rbk_sym.io.trial_log import default_sensors
    from rbk_sym.marine.manoeuvres import Manoeuvre, sail
    from rbk_sym.marine.sensors import SensorStream, sample

    sensors = default_sensors(OTTER)
    s = sail(OTTER, Manoeuvre(kind="zigzag", angle=20, T=150), "3dof")
    smp = sample(sensors, s.state_names, s.t, s.X, s.Xdot, seed=2)
    acc = next(i for i, x in enumerate(sensors) if x.kind == "accelerometer")
    drawn = SensorStream(sensors, s.state_names, 2).bias[acc]
    assert drawn is not None and np.abs(drawn).max() > 0.02
    ss = OTTER.model.state_space("SX", dofs="3dof", actuators=OTTER.actuators)
    est = estimate_log(ss, sensors, s.t, s.U, smp, s.X[0])
    rms = state_errors(est.X, s.X, ss.state_names)["position_error_rms_m"]
    assert rms < 0.05
    names = [f"{sensors[acc].name}_b{c}" for c in ("fx", "fy", "fz")]
    got = est.X[-1, [est.names.index(n) for n in names]]
    np.testing.assert_allclose(got[:2], drawn[:2], atol=0.01)
    without = estimate_log(
        ss, sensors, s.t, s.U, smp, s.X[0], EKFSettings(accelerometer_bias=False)
    )
    assert state_errors(without.X, s.X, ss.state_names)["position_error_rms_m"] > 5 * rms
