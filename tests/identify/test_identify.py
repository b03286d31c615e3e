"""Identification from logs: recovery with noise, excitation warnings, consistency, bad CSV."""

from __future__ import annotations

import json
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from rbk_sym import load_vessel
from rbk_sym.identify.estimate import identify
from rbk_sym.identify.excitation import excitation_log
from rbk_sym.identify.noise_bias import noise_bias
from rbk_sym.identify.physical import is_consistent
from rbk_sym.identify.smoothing import savitzky_golay
from rbk_sym.io.logs import LogData, read_log, write_log
from rbk_sym.marine.craft import MarineCraft
from rbk_sym.marine.regressor import theta_from_craft
from rbk_sym.rigid.body import RigidBody
from rbk_sym.rigid.random_bodies import random_body
from rbk_sym.rigid.regressor import pi_from_body


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "rbk_sym", *args], capture_output=True, text=True, check=False
    )


def _pi(body: RigidBody) -> np.ndarray:
    return np.asarray(pi_from_body(body.m, body.r_bg, body.I_g), dtype=float)


def _noisy(log: LogData, level: float, seed: int) -> LogData:
    """Gaussian noise of ``level`` times each channel's RMS on nu and tau (no nu_dot)."""
    rng = np.random.default_rng(seed)
    add = lambda a: a + level * np.sqrt(np.mean(a**2, axis=0)) * rng.normal(size=a.shape)  # noqa: E731
    return replace(log, nu=add(log.nu), tau=add(log.tau), nu_dot=None)


def _damped(body: RigidBody) -> MarineCraft:
    """A random body with linear damping (time constants of 5 s), so the log stays bounded."""
    return MarineCraft(body=body, D=0.2 * np.diag(np.diag(np.asarray(body.M_RB(), dtype=float))))


# --- the filter -----------------------------------------------------------------------------
def test_savitzky_golay_is_exact_for_quartics_on_any_grid() -> None:
    rng = np.random.default_rng(1)
    t = np.cumsum(rng.uniform(0.5, 1.5, 200)) * 0.01
    y = 3 - 2 * t + 0.5 * t**2 - 4 * t**3 + 7 * t**4
    s, d = savitzky_golay(t, y, 3)
    np.testing.assert_allclose(s, y, rtol=1e-9)
    np.testing.assert_allclose(d, -2 + t - 12 * t**2 + 28 * t**3, rtol=1e-7, atol=1e-9)


def test_savitzky_golay_on_a_sine_and_on_noise() -> None:
    """The stated error: O((w h k)^4) on a sine; noise gain at least 1 / (h sqrt(sum j^2))."""
    h, k = 0.05, 3
    t = np.arange(2000) * h
    for w in (0.5, 1.0, 2.0):
        _, d = savitzky_golay(t, np.sin(w * t), k)
        err = np.abs(d - w * np.cos(w * t))[k:-k].max() / w
        assert err <= 2 * (w * h * k) ** 4, (w, err)
    noise = np.random.default_rng(2).normal(size=t.size)
    _, d = savitzky_golay(t, noise, k)
    gain = np.std(d[k:-k]) * h
    j = np.arange(-k, k + 1)
    assert 1 / np.sqrt((j**2).sum()) <= gain <= 4 / np.sqrt((j**2).sum())


# --- recovery -------------------------------------------------------------------------------
@pytest.mark.slow
def test_exact_logs_recover_random_vessels_to_rounding() -> None:
    rng = np.random.default_rng(7)
    for trial in range(3):
        craft = _damped(random_body(rng))
        log = excitation_log(craft, 60.0, 0.05, seed=trial, with_accel=True)
        est = identify(log, "rigid", craft)
        pi = _pi(craft.body)
        assert est.unexcited == () and est.least_squares_consistent
        assert np.abs(est.theta - pi).max() <= 1e-8 * np.abs(pi).max()
        assert est.residual_rms.max() <= 1e-6 * np.abs(log.tau).max()


@pytest.mark.parametrize("level", [1e-3, 3e-3])
@pytest.mark.slow
def test_noisy_logs_recover_within_a_tolerance_that_scales_with_the_noise(level: float) -> None:
    """Noise of ``level`` x RMS on nu and tau, nu differentiated by the filter: the relative
    error of every parameter (to the largest of its kind) stays below ``5 level + 1e-5``."""
    rng = np.random.default_rng(11)
    for trial in range(3):
        craft = _damped(random_body(rng))
        log = _noisy(excitation_log(craft, 120.0, 0.05, seed=trial), level, trial)
        est = identify(log, "rigid", craft, half_width=6)
        pi = _pi(craft.body)
        groups = (slice(0, 1), slice(1, 4), slice(4, 10))  # kg, kg m, kg m^2
        for g in groups:
            rel = np.abs(est.theta[g] - pi[g]).max() / np.abs(pi[g]).max()
            assert rel <= 5 * level + 1e-5, (trial, g, rel)
        se = np.array(est.std_errors, dtype=float)
        assert np.all(np.isfinite(se)) and np.all(se > 0)
        assert is_consistent(est.theta[:10])


def test_a_surge_only_log_is_flagged_and_stays_consistent() -> None:
    body = RigidBody.from_inertia(500.0, [0.0, 0.0, 0.0], np.diag([200.0, 900.0, 1000.0]).tolist())
    craft = _damped(body)
    log = _noisy(excitation_log(craft, 120.0, 0.05, dofs=(0,)), 1e-3, 0)
    for prior in (None, craft):
        est = identify(log, "rigid", craft if prior is None else prior)
        assert set(est.unexcited) == {"mx_g", "I_xx", "I_yy", "I_zz", "I_xy", "I_xz", "I_yz"}
        assert is_consistent(est.theta[:10]) and est.condition_number > 1e12
        assert abs(est.theta[0] - 500.0) <= 2.0  # mass is excited by surge
        assert all(est.std_errors[est.names.index(n)] is None for n in est.unexcited)
    # with the prior, the unexcited inertia keeps the prior's values
    np.testing.assert_allclose(est.theta[4:7], [200.0, 900.0, 1000.0], rtol=1e-6)
    # without a prior the estimate is still a valid vessel
    est = identify(log, "rigid", None)
    assert is_consistent(est.theta[:10]) and "I_xx" in est.unexcited


def test_an_unphysical_least_squares_fit_comes_back_physical() -> None:
    """The book's radii break the triangle inequality: the exact fit does too, the estimate not."""
    vessel = load_vessel()
    log = excitation_log(vessel.model, 60.0, 0.05, with_accel=True)
    est = identify(log, "rigid", None, constraint="triangle")
    assert not est.least_squares_consistent
    assert is_consistent(est.theta[:10], "triangle")
    RigidBody.from_inertia(est.craft.body.m, est.craft.body.r_bg, est.craft.body.I_g, triangle=True)
    # the weaker constraint holds the truth, so the fit is exact again
    est = identify(log, "rigid", None, constraint="positive")
    assert est.least_squares_consistent
    assert np.abs(est.theta - _pi(vessel.body)).max() <= 1e-8 * np.abs(_pi(vessel.body)).max()


@pytest.mark.slow
def test_a_noisy_thin_body_is_pulled_inside() -> None:
    """A nearly planar body (one principal moment ~ the sum of the others): noise makes the
    least-squares fit break the triangle inequality; the estimate does not."""
    thin = RigidBody.from_inertia(100.0, [0.3, 0.0, 0.1], np.diag([10.0, 10.001, 20.0]).tolist())
    craft = _damped(thin)
    broke = 0
    for seed in range(4):
        log = _noisy(excitation_log(craft, 60.0, 0.05, seed=seed), 3e-3, seed)
        est = identify(log, "rigid", craft, half_width=6)
        broke += not est.least_squares_consistent
        assert is_consistent(est.theta[:10], "triangle")
    assert broke >= 1


@pytest.mark.slow
def test_full_model_recovers_damping_and_flags_what_added_mass_hides() -> None:
    # REMUS 100's rigid body, added mass, linear damping and restoring; without its lift and
    # drag, cross-flow drag, damping fade and zeroed C_A entries, which the regressor does
    # not hold (identify refuses them by name)
    craft = replace(load_vessel("remus100").model, lift_drag=None, crossflow=None,
                    damping_fade=None, c_a_zero=())  # fmt: skip
    log = excitation_log(craft, 120.0, 0.05, with_accel=True)
    est = identify(log, "full", craft)
    truth = theta_from_craft(craft, est.structure)
    for n in ("D11", "D22", "D66", "W-B", "Wz_g-Bz_b", "m"):
        j = est.names.index(n)
        assert abs(est.theta[j] - truth[j]) <= 1e-6 * np.abs(truth).max(), n
    # a diagonal added mass adds to the rigid-body mass in the same columns of M nu_dot:
    # only the Coriolis terms tell them apart, and not every pair is separable
    assert est.unexcited and all(n.startswith(("I_", "M_A")) for n in est.unexcited)


# --- CSV and CLI ----------------------------------------------------------------------------
def test_log_round_trip(tmp_path: Path) -> None:
    log = excitation_log(load_vessel("otter").model, 10.0, 0.1, with_accel=True)
    write_log(tmp_path / "l.csv", log)
    back = read_log(tmp_path / "l.csv")
    for a, b in (
        (back.t, log.t),
        (back.nu, log.nu),
        (back.tau, log.tau),
        (back.eta, log.eta),
        (back.nu_dot, log.nu_dot),
    ):
        np.testing.assert_array_equal(a, b)


HEADER = "t,u,v,w,p,q,r,X,Y,Z,K,M,N"


def _rows(n: int = 30) -> list[str]:
    return [",".join(str(x) for x in [0.1 * k, *(0.1,) * 6, *(1.0,) * 6]) for k in range(n)]


@pytest.mark.parametrize(
    ("lines", "message"),
    [
        (
            [HEADER.replace(",q", ""), *(",".join(r.split(",")[:-1]) for r in _rows())],
            "column q: missing",
        ),
        (
            [HEADER, *_rows()[:5], "0.5,0.1,0.1,abc,0.1,0.1,0.1,1,1,1,1,1,1", *_rows()[6:]],
            "row 7, column w: not a number",
        ),
        (
            [HEADER, *_rows()[:9], "0.3,0.1,0.1,0.1,0.1,0.1,0.1,1,1,1,1,1,1", *_rows()[10:]],
            "row 11, column t: time must increase",
        ),
        (
            [HEADER, *_rows()[:3], "0.3,0.1,0.1,0.1,0.1,0.1,0.1,1,nan,1,1,1,1", *_rows()[4:]],
            "row 5, column Y: must be finite",
        ),
        ([HEADER + ",x,y", *(r + ",0,0" for r in _rows())], "column z: missing"),
        ([HEADER, *_rows(5)], "at least 20"),
        ([HEADER, *_rows()[:2], "0.2,0.1", *_rows()[3:]], "row 4: 2 cells"),
    ],
    ids=[
        "missing-column",
        "non-numeric",
        "non-monotonic-time",
        "nan",
        "partial-pose",
        "too-short",
        "short-row",
    ],
)
def test_bad_csv_is_one_line_naming_row_and_column(
    tmp_path: Path, lines: list[str], message: str
) -> None:
    f = tmp_path / "bad.csv"
    f.write_text("\n".join(lines) + "\n")
    r = _cli("identify", "--data", str(f), "--out", str(tmp_path / "fit.toml"))
    assert r.returncode == 2, r.stderr
    assert r.stderr.count("\n") == 1 and message in r.stderr and str(f) in r.stderr
    assert not (tmp_path / "fit.toml").exists()


@pytest.mark.slow
def test_cli_identifies_the_default_vessel_from_its_own_log(tmp_path: Path) -> None:
    log, fit = tmp_path / "log.csv", tmp_path / "fitted.toml"
    r = _cli("simulate", "--excite", "--log", str(log), "--T", "60", "--noise", "0.001")
    assert r.returncode == 0, r.stderr
    r = _cli("identify", "--data", str(log), "--vessel", "example", "--out", str(fit), "--json")
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert {
        "mass",
        "r_bg",
        "inertia_cg",
        "std_errors",
        "condition_number",
        "residual_rms",
        "unexcited",
    } <= set(d)
    assert abs(d["mass"] - 1000.0) < 5.0 and abs(d["r_bg"][0] - 10.0) < 0.05
    assert d["unexcited"] == [] and set(d["std_errors"]) >= {"m", "mx_g", "I_xx"}
    fitted = load_vessel(fit)
    assert not fitted.triangle and abs(float(fitted.body.m) - d["mass"]) < 1e-9
    r = _cli("identify", "--data", str(log))
    assert r.returncode == 0 and "not physically consistent" in r.stderr and "mass" in r.stdout


@pytest.mark.slow
def test_a_bias_from_noise_on_nu_is_measured_and_warned_of(tmp_path: Path) -> None:
    """1 % noise on the undamped example, differentiated over 11 samples: the fit is 19 % low
    (errors in variables) while the standard error of m is 0.5 %. Doubling the noise moves the
    estimate by about that bias, and the CLI says so; the noise-free log moves by < 2 %."""
    moves, mass = {}, {}
    for level in ("0.01", "0"):
        log = tmp_path / f"log{level}.csv"
        r = _cli("simulate", "--excite", "--log", str(log), "--noise", level)
        assert r.returncode == 0, r.stderr
        r = _cli("identify", "--data", str(log), "--json", "--half-width", "5")
        assert r.returncode == 0, r.stderr
        d = json.loads(r.stdout)
        moves[level], mass[level] = d["noise_bias"], d["mass"]
        warned = "noise on nu biases the estimate" in r.stderr
        assert warned == (level != "0"), r.stderr
    assert mass["0.01"] < 900.0 and abs(mass["0"] - 1000.0) < 10.0  # the bias is real
    assert moves["0"] < 0.02 and 0.1 < moves["0.01"] < 0.4
    # the default window, chosen from this slow motion, is wider: far less noise gets through
    r = _cli("identify", "--data", str(tmp_path / "log0.01.csv"), "--json")
    d = json.loads(r.stdout)
    assert d["half_width"] > 5 and abs(d["mass"] - 1000.0) < 50.0 and d["noise_bias"] < 0.05


@pytest.mark.parametrize("name", ["supply", "otter"])
def test_the_noise_check_stays_quiet_on_low_noise_logs_also_with_the_cg_at_the_co(name: str) -> None:  # fmt: skip
    """0.1 % noise: the mass is within 2 % and doubling the noise moves it < 2 % (the
    supply vessel's CG is at the CO: its m r_bg is measured against m times its size)."""
    craft = load_vessel(name).model
    log = _noisy(excitation_log(craft, 60.0, 0.05), 1e-3, 0)
    est = identify(log, "rigid", craft)
    assert abs(est.theta[0] / float(craft.body.m) - 1) < 0.02
    assert noise_bias(log, est, model="rigid", prior=craft) < 0.02


@pytest.mark.slow
def test_excitation_amplitude_scales_the_forcing_and_a_failure_names_it(tmp_path: Path) -> None:
    rms = {}
    for a in ("1", "0.25"):
        log = tmp_path / f"log{a}.csv"
        r = _cli("simulate", "--excite", "--T", "30", "--amplitude", a, "--log", str(log))
        assert r.returncode == 0, r.stderr
        rms[a] = np.sqrt(np.mean(read_log(log).tau ** 2, axis=0))
    np.testing.assert_allclose(rms["0.25"], 0.25 * rms["1"], rtol=0.05)
    # MSS remus100.m's lift and drag (alpha = atan2(w, u)) change abruptly at low speed
    r = _cli(
        "simulate",
        "--excite",
        "--vessel",
        "remus100",
        "--T",
        "60",
        "--log",
        str(tmp_path / "r.csv"),
    )
    assert r.returncode == 1 and "try a smaller --amplitude (now 1)" in r.stderr
    assert r.stderr.count("error") == 1 and not (tmp_path / "r.csv").exists()


def test_a_doubled_noise_refit_that_fails_counts_as_the_whole_estimate(monkeypatch: pytest.MonkeyPatch) -> None:  # fmt: skip
    import rbk_sym.identify.noise_bias as nb
    from rbk_sym.errors import NumericalError

    craft = load_vessel("example").model
    log = _noisy(excitation_log(craft, 30.0, 0.05), 1e-3, 0)
    est = identify(log, "rigid", craft)
    assert noise_bias(log, est, model="rigid", prior=craft) < 0.05

    def fails(*args: object, **kwargs: object) -> None:
        raise NumericalError("the fit ends at a body that is not physical")

    monkeypatch.setattr(nb, "identify", fails)
    assert noise_bias(log, est, model="rigid", prior=craft) == 1.0


@pytest.mark.slow
def test_a_fit_that_ends_at_an_unphysical_body_is_a_numerical_failure(tmp_path: Path) -> None:
    """1 % noise on nu at 0.01 s through an 11-sample window shrinks the fit onto the edge of
    I_g > 0: exit 1 with one line (it is not the user's inertia_cg that is wrong), and no vessel
    file written. (The default window, chosen from the log, is wider and fits.)"""
    log, fit = tmp_path / "log.csv", tmp_path / "fit.toml"
    r = _cli(
        "simulate", "--excite", "--T", "1000", "--dt", "0.01", "--noise", "0.01", "--log", str(log)
    )
    assert r.returncode == 0, r.stderr
    r = _cli("identify", "--data", str(log), "--vessel", "example", "--out", str(fit),
             "--half-width", "5")  # fmt: skip
    errors = [ln for ln in r.stderr.splitlines() if ": error: " in ln]
    assert r.returncode == 1 and len(errors) == 1 and "does not determine one" in errors[0]
    assert "Traceback" not in r.stderr and not fit.exists()


@pytest.mark.slow
def test_cli_bad_options(tmp_path: Path) -> None:
    assert _cli("identify", "--data", str(tmp_path / "none.csv")).returncode == 2
    log = tmp_path / "l.csv"
    assert (
        _cli("simulate", "--excite", "--log", str(log), "--T", "10", "--dt", "0.1").returncode == 0
    )
    r = _cli("identify", "--data", str(log), "--half-width", "1")
    assert r.returncode == 2 and "--half-width" in r.stderr
    r = _cli("simulate", "--log", str(log))
    assert r.returncode == 2 and "--excite" in r.stderr


@pytest.mark.slow
def test_cli_full_model_writes_a_vessel_that_reads_back(tmp_path: Path) -> None:
    log, fit = tmp_path / "otter.csv", tmp_path / "otter_fit.toml"
    assert (
        _cli(
            "simulate", "--vessel", "otter", "--excite", "--log", str(log), "--T", "40", "--accel"
        ).returncode
        == 0
    )
    r = _cli(
        "identify", "--data", str(log), "--vessel", "otter", "--model", "full", "--out", str(fit)
    )
    assert r.returncode == 0, r.stderr
    assert "warning: the data do not excite" in r.stderr and "D11" in r.stdout
    fitted, prior = load_vessel(fit).model, load_vessel("otter").model
    np.testing.assert_allclose(fitted.D, prior.D, rtol=1e-5, atol=1e-6 * np.abs(prior.D).max())
    np.testing.assert_allclose(
        fitted.d_quad, prior.d_quad, rtol=1e-5, atol=1e-6 * prior.d_quad.max()
    )
    assert fitted.restoring is not None
    np.testing.assert_allclose(
        fitted.restoring.G,
        prior.restoring.G,
        rtol=1e-6,
        atol=1e-6 * np.abs(prior.restoring.G).max(),
    )  # type: ignore[union-attr]
    assert "rbk-sym identify --data otter.csv --model full --vessel otter" in fit.read_text()
