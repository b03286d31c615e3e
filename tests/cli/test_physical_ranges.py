"""Values beyond what a vessel, a sensor or a log can physically hold: each refused in one line
naming the file, row, column, key or flag (or, for a sensor's sample, rejected and counted),
with nothing written; one rule for a value wherever it is read."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from support import ROOT

from rbk_sym.cli import main

OTTER = (ROOT / "rbk_sym" / "vessels" / "otter.toml").read_text()


def _one_error(capsys: pytest.CaptureFixture[str]) -> str:
    err = [ln for ln in capsys.readouterr().err.strip().splitlines() if "error" in ln]
    assert len(err) == 1, err
    assert "Traceback" not in err[0]
    return err[0]


@pytest.mark.parametrize(
    ("current", "says"),
    [(["100", "0"], "--current: SPEED: must be a number in [0, 10] m/s (got 100.0)"),
     (["11", "0"], "--current: SPEED: must be a number in [0, 10] m/s"),
     (["1", "1e308"], "--current: DIRECTION_DEG: must be a number in [-360, 360] deg"),
     (["1", "0", "1e308"], "--current: W_C: must be a number in [-20, 20] m/s")],
)  # fmt: skip
def test_a_current_is_held_to_the_scenario_files_rule(current: list[str], says: str, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    assert main(["simulate", "--vessel", "remus100", "--current", *current, "--T", "1"]) == 2
    assert says in _one_error(capsys)


SENSOR = '\n[[sensors]]\nkind = "{kind}"\nrate = 5.0\nnoise_std = {noise}\n{extra}\n'


@pytest.mark.parametrize(
    ("kind", "noise", "extra", "says"),
    [("gnss", "1e6", "", "sensors.gnss.noise_std: at most 100 m for a gnss (got 1e+06)"),
     ("gnss", "0.1", "lever_arm = [1e4, 0.0, 0.0]", "sensors.gnss.lever_arm: at most 300 m for a gnss"),
     ("gyro", "0.001", "bias_std = 1e3", "sensors.gyro.bias_std: at most 0.5 rad/s for a gyro"),
     ("accelerometer", "0.02", "bias_walk = 10.0", "sensors.accelerometer.bias_walk: at most 0.5")],
)  # fmt: skip
def test_a_sensor_no_vessel_carries_is_refused(kind: str, noise: str, extra: str, says: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    v = tmp_path / "v.toml"
    v.write_text(OTTER + SENSOR.format(kind=kind, noise=noise, extra=extra))
    assert main(["show", "--vessel", str(v)]) == 2
    assert says in _one_error(capsys)


def test_a_wind_area_no_ship_has_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    from support import WIND

    supply = (ROOT / "rbk_sym" / "vessels" / "supply.toml").read_text()
    (tmp_path / "v.toml").write_text(supply + WIND.replace("AFw = 160.7", "AFw = 1e8"))
    assert main(["show", "--vessel", str(tmp_path / "v.toml")]) == 2
    assert "wind.AFw: must be a number in [1e-6, 1e5] m^2" in _one_error(capsys)


def test_a_sensor_faster_than_the_logs_rows_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    """A 1000 Hz gyro logged with --dt 0.5 would be a 2 Hz gyro without a word."""
    v = tmp_path / "v.toml"
    v.write_text(
        OTTER
        + SENSOR.format(kind="gyro", noise="0.001", extra="").replace("rate = 5.0", "rate = 1000.0")
    )
    csv = tmp_path / "log.csv"
    assert main(["simulate", "--vessel", str(v), "--dt", "0.5", "--csv", str(csv)]) == 2
    assert (
        "--dt: 0.5 s rows give sensors.gyro (1000 Hz) a sample every row only, 2 Hz"
        in _one_error(capsys)
    )
    assert not csv.exists()
    assert (
        main(["simulate", "--vessel", str(v), "--dt", "0.001", "--T", "0.1", "--csv", str(csv)])
        == 0
    )


def _log(tmp_path: Path, jump: float = 0.0, psi: float = 0.1) -> Path:
    t = np.arange(0, 20, 0.1)
    t[100:] += jump
    rows = ["t,X,Y,N,compass_psi"] + [
        f"{float(x)!r},0,0,0,{psi if k % 2 == 0 else 0.1!r}" for k, x in enumerate(t)
    ]
    p = tmp_path / "log.csv"
    p.write_text("\n".join(rows) + "\n")
    return p


COMPASS = '\n[[sensors]]\nkind = "compass"\nrate = 10.0\nnoise_std = 0.01\n'


def test_a_log_whose_time_jumps_by_1e6_s_is_refused_as_identify_refuses_it(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    """estimate would predict across it step by step for minutes: one rule for every log."""
    v = tmp_path / "v.toml"
    v.write_text(OTTER + COMPASS)
    log = _log(tmp_path, jump=1e6)
    assert main(["estimate", "--vessel", str(v), "--dofs", "3dof", "--log", str(log)]) == 2
    err = _one_error(capsys)
    assert f"{log}: row 102, column t: a step of 1e+06 s" in err and "split the log there" in err


@pytest.mark.slow
def test_compass_samples_of_1e6_rad_are_rejected_and_counted(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    """Wrapped, 1e6 rad would be a heading off by up to 180 deg; beyond 2 pi it is a fault."""
    v = tmp_path / "v.toml"
    v.write_text(OTTER + COMPASS)
    log = _log(tmp_path, psi=1e6)
    for estimator in ("ekf", "mhe"):
        argv = ["estimate", "--vessel", str(v), "--dofs", "3dof", "--log", str(log), "--json",
                "--estimator", estimator]  # fmt: skip
        assert main(argv) == 0
        d = json.loads(capsys.readouterr().out)
        assert d["samples_rejected"]["compass"] == 100 and d["samples_used"]["compass"] == 100
        assert abs(d["final"]["psi"] - 0.1) < 0.05 and all(
            np.isfinite(list(d["final_std"].values()))
        )


def test_the_ekfs_horizon_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    text = (ROOT / "rbk_sym" / "scenarios" / "gnss_dropout.toml").read_text()
    assert 'estimator = "ekf"' in text
    (tmp_path / "s.toml").write_text(text.replace("[estimation]", "[estimation]\nhorizon = 10", 1)
                                     if "[estimation]" in text else text + "\n[estimation]\nhorizon = 10\n")  # fmt: skip
    assert (
        main(["nmpc", "--vessel", "otter", "--scenario", str(tmp_path / "s.toml"), "--steps", "1"])
        == 2
    )
    assert "estimation.horizon: the MHE's window" in _one_error(capsys)


def test_a_wave_filter_beyond_its_range_is_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    text = (ROOT / "rbk_sym" / "scenarios" / "dp_wave_filter.toml").read_text()
    bad = text.replace(
        "wave_filter = {x = [0.6981317007977318, 0.1]", "wave_filter = {x = [1e300, 1e300]", 1
    )
    assert bad != text
    (tmp_path / "s.toml").write_text(bad)
    assert (
        main(["nmpc", "--vessel", "supply", "--scenario", str(tmp_path / "s.toml"), "--steps", "1"])
        == 2
    )
    assert "estimation.wave_filter.x[0]: must be a number in [0, 100]" in _one_error(capsys)


def test_an_input_file_that_is_a_device_is_refused_at_once(capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    assert main(["simulate", "--vessel", "otter", "--u-file", "/dev/zero"]) == 2
    assert "--u-file: /dev/zero is not a regular file" in _one_error(capsys)


def test_a_trial_log_sample_beyond_its_sensors_range_names_the_row(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    assert main(["simulate", "--vessel", "otter", "--dofs", "3dof", "--manoeuvre", "zigzag", "--T", "40",
                 "--sensors", "default", "--out", str(tmp_path / "z"), "--json"]) == 0  # fmt: skip
    capsys.readouterr()
    p = tmp_path / "z" / "log.csv"
    lines = p.read_text().splitlines()
    j = lines[0].split(",").index("gnss_x")
    k = next(i for i, ln in enumerate(lines[1:], start=1) if ln.split(",")[j])
    cells = lines[k].split(",")
    cells[j] = "1e300"
    lines[k] = ",".join(cells)
    p.write_text("\n".join(lines) + "\n")
    argv = [
        "identify",
        "--vessel",
        "otter",
        "--log",
        str(p),
        "--free",
        "damping.linear_diagonal[1]",
    ]
    assert main(argv) == 2
    assert f"row {k + 1}, column gnss_x: 1e+300 is beyond a gnss's physical range" in _one_error(
        capsys
    )


@pytest.fixture(scope="module")
def zigzag(tmp_path_factory: pytest.TempPathFactory) -> Path:
    d = tmp_path_factory.mktemp("zz")
    assert main(["simulate", "--vessel", "otter", "--dofs", "3dof", "--manoeuvre", "zigzag", "--T",
                 "60", "--sensors", "default", "--out", str(d), "--json"]) == 0  # fmt: skip
    return d / "log.csv"


def _identify(log: Path, key: str = "damping.linear_diagonal[1]") -> list[str]:
    return ["identify", "--vessel", "otter", "--log", str(log), "--free", key]


def test_an_interval_longer_than_the_logs_names_interval(zigzag: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    capsys.readouterr()
    assert main([*_identify(zigzag), "--interval", "1e9"]) == 2
    assert (
        "--interval: must be from the logs' step 0.01 s to half the shortest log, 30 s"
        in _one_error(capsys)
    )


def test_a_held_out_log_of_another_rate_names_validate(zigzag: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    capsys.readouterr()
    lines = zigzag.read_text().splitlines()
    (tmp_path / "v.csv").write_text("\n".join([lines[0], *lines[1::2]]) + "\n")  # every other row
    assert main([*_identify(zigzag), "--validate", str(tmp_path / "v.csv")]) == 2
    assert "--validate: its time step is not the logs' (0.01 s)" in _one_error(capsys)


@pytest.mark.slow
def test_a_key_fitted_past_its_physical_range_names_the_key_not_the_shipped_file(zigzag: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    """The Otter's sway quadratic damping is 0 in its file: these logs pull it negative."""
    capsys.readouterr()
    assert main(_identify(zigzag, "damping.quadratic_diagonal[1]")) == 1
    err = _one_error(capsys)
    assert (
        "damping.quadratic_diagonal[1] fitted to -" in err and "outside its range [0, 1e18]" in err
    )
    assert "built-in" not in err and "leave it out of --free" in err
