"""The closed loop on estimates: the controller sees the model's EKF on the scenario's sensors.

The shipped ``gnss_dropout`` (the Otter, 1 % thrust noise, GNSS with a 30 s outage, compass,
gyro with bias) reaches with the estimate within 3 m of the truth all the way; the same run on
the true state, and bad estimator settings, for contrast.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from support import ROOT

from rbk_sym.cli import main
from rbk_sym.io.vessel import load_vessel
from rbk_sym.mpc.closed_loop import run_scenario
from rbk_sym.mpc.scenario import load_scenario, parse_scenario

GNSS_DROPOUT = (ROOT / "rbk_sym" / "scenarios" / "gnss_dropout.toml").read_text()


@pytest.mark.slow
def test_gnss_dropout_reaches_on_estimates(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["nmpc", "--vessel", "otter", "--scenario", "gnss_dropout", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    e = d["estimator"]
    assert d["reached"] and e["kind"] == "ekf"
    assert e["position_error_max_m"] < 3.0 and e["heading_error_max_deg"] < 3.0
    assert e["velocity_error_rms"] < 0.1 and e["samples_rejected"] == {
        "gnss": 0,
        "compass": 0,
        "gyro": 0,
    }


@pytest.mark.slow
def test_gnss_dropout_reaches_on_the_mhe(capsys: pytest.CaptureFixture[str]) -> None:
    """The same scenario seen through the moving-horizon estimator (RTI on HPIPM, 20 steps)."""
    assert main(["nmpc", "--vessel", "otter", "--scenario", "gnss_dropout", "--estimator", "mhe",
                 "--json"]) == 0  # fmt: skip
    d = json.loads(capsys.readouterr().out)
    e = d["estimator"]
    assert d["reached"] and e["kind"] == "mhe"
    assert e["position_error_max_m"] < 3.0 and e["heading_error_max_deg"] < 3.0


@pytest.mark.slow
def test_the_outage_is_ridden_out_and_the_estimate_is_what_the_controller_saw() -> None:
    """Shortened to 100 s: the error in the outage (60 to 90 s) stays under 3 m and the
    estimate differs from the truth (the controller did not see the true state)."""
    otter = load_vessel("otter")
    loop = run_scenario(otter, load_scenario("gnss_dropout"), steps=1000)
    assert loop.X_hat is not None and loop.X_hat.shape == loop.X.shape
    E = np.hypot(*(loop.X_hat - loop.X)[:, :2].T)
    out = (loop.t >= 60) & (loop.t < 90)
    assert E[out].max() < 3.0 and 0 < np.abs(loop.X_hat - loop.X).max()
    truth = run_scenario(otter, load_scenario("gnss_dropout"), steps=1000, estimator="none")
    assert truth.X_hat is None and truth.figures()["estimator"] is None


@pytest.mark.parametrize(
    ("old", "new", "says"),
    [('estimator = "ekf"', 'estimator = "ukf"', "estimator: must be one of none, ekf"),
     ("input_noise = 0.01", "input_noise = 2.0", "input_noise: must be a number in [0, 1]"),
     ("[[sensors]]\nkind = \"gnss\"", "[[sensors]]\nkind = \"radar\"", "sensors[0].kind: must be one of")],
)  # fmt: skip
def test_bad_estimator_settings_are_one_line(old: str, new: str, says: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    assert old in GNSS_DROPOUT
    f = tmp_path / "s.toml"
    f.write_text(GNSS_DROPOUT.replace(old, new, 1))
    assert main(["nmpc", "--vessel", "otter", "--scenario", str(f), "--steps", "2"]) == 2
    err = capsys.readouterr().err.strip()
    assert says in err and "\n" not in err, err


@pytest.mark.parametrize(
    ("add", "says"),
    [('[estimation]\nhorizon = 1', "estimation.horizon: must be a number in [2, 200]"),
     ('[estimation]\nhorizon = 2.5', "estimation.horizon: must be an integer from 2 to 200"),
     ('[estimation]\nbounds = {speed = [0, 1]}', "estimation.bounds.speed: not a state of the"),
     ('[estimation]\nbounds = {u = [0, 1]}', "estimation.bounds: the MHE's"),
     ('[estimation]\nwave_filter = {u = [0.6, 0.1]}', "estimation.wave_filter.u: must be a position"),
     ('[estimation]\nwave_filter = {x = [0.6]}', "estimation.wave_filter.x: must have 2 entries"),
     ('[estimation]\nq = {speed = 1.0}', "estimation.q.speed: not a state of the filter"),
     ('[estimation]\ngyro_bias = 1', "estimation.gyro_bias: must be true or false"),
     ('[estimation]\nhorizon = 10\ncolour = 1', "estimation.colour: unknown key")],
)  # fmt: skip
def test_bad_estimation_tables_are_one_line(add: str, says: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    f = tmp_path / "s.toml"
    f.write_text(GNSS_DROPOUT.replace("[reference]", add + "\n\n[reference]", 1))
    mhe = ["--estimator", "mhe"] if "speed = [0, 1]" in add else []  # bounds are the MHE's
    assert main(["nmpc", "--vessel", "otter", "--scenario", str(f), "--steps", "2", *mhe]) == 2
    err = (
        capsys.readouterr()
        .err.strip()
        .removeprefix("rbk-sym nmpc: building the rti controller ...\n")
    )
    assert says in err and "\n" not in err, err


def test_estimation_needs_an_estimator() -> None:
    text = GNSS_DROPOUT.replace('estimator = "ekf"', "").replace(
        "[reference]", "[estimation]\nhorizon = 5\n\n[reference]"
    )
    with pytest.raises(ValueError, match=r"estimation: tunes an estimator"):
        parse_scenario(text, "s.toml")


def test_an_estimator_needs_sensors() -> None:
    text = GNSS_DROPOUT[: GNSS_DROPOUT.index("[[sensors]]")]
    with pytest.raises(ValueError, match=r"estimator: ekf needs the plant's \[\[sensors\]\]"):
        parse_scenario(text, "s.toml")
