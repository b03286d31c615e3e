"""``[[sensors]]``, ``rbk-sym simulate --csv`` with them and ``rbk-sym estimate`` over the log."""

from __future__ import annotations

import json
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from rbk_sym.cli import main

SENSORS = """
[[sensors]]
kind = "gnss"
rate = 5.0
noise_std = 0.5
lever_arm = [0.5, 0.0, -0.5]
dropouts = [[20.0, 30.0]]

[[sensors]]
kind = "compass"
rate = 10.0
noise_std = 0.02

[[sensors]]
kind = "gyro"
rate = 20.0
noise_std = 0.002
bias_std = 0.01
bias_walk = 0.0001
"""


@pytest.fixture(scope="module")
def otter(tmp_path_factory: pytest.TempPathFactory) -> Path:
    p = tmp_path_factory.mktemp("est") / "otter.toml"
    p.write_text(resources.files("rbk_sym").joinpath("vessels", "otter.toml").read_text() + SENSORS)
    return p


def _simulate(otter: Path, csv: Path, seed: str = "3") -> None:
    argv = ["simulate", "--vessel", str(otter), "--T", "40", "--dofs", "3dof", "--nu0", *"000000",
            "--u", "60", "40", "--csv", str(csv), "--seed", seed]  # fmt: skip
    assert main(argv) == 0


def test_simulate_logs_the_inputs_and_the_sensors_seeded(otter: Path, tmp_path: Path) -> None:
    a, b, c = tmp_path / "a.csv", tmp_path / "b.csv", tmp_path / "c.csv"
    _simulate(otter, a)
    _simulate(otter, b)
    _simulate(otter, c, "4")
    assert a.read_bytes() == b.read_bytes() and a.read_bytes() != c.read_bytes()
    head = a.read_text().split("\n", 1)[0].split(",")
    assert {"port.thrust", "gnss_x", "gnss_y", "compass_psi", "gyro_r"} <= set(head)
    d = np.genfromtxt(a, delimiter=",", names=True)
    g = ~np.isnan(d["gnss_x"])
    assert g.sum() == 5 * 30 + 1  # 5 Hz over 40 s but the 10 s outage, t = 0 included
    assert not np.any(g & (d["t"] >= 20) & (d["t"] < 30))
    assert np.sum(~np.isnan(d["gyro_r"])) == 801 and np.all(d["portthrust"] == 60)
    # the antenna: x + 0.5 cos(psi), with 0.5 m noise
    e = d["gnss_x"][g] - d["x"][g] - 0.5 * np.cos(d["psi"][g])
    assert abs(np.mean(e)) < 0.15 and 0.35 < np.std(e) < 0.65


def test_estimate_follows_the_log_and_reports_its_errors(otter: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    log, out = tmp_path / "log.csv", tmp_path / "est.csv"
    _simulate(otter, log)
    capsys.readouterr()
    argv = ["estimate", "--vessel", str(otter), "--dofs", "3dof", "--log", str(log),
            "--out", str(out), "--json"]  # fmt: skip
    assert main(argv) == 0
    info = json.loads(capsys.readouterr().out)
    err = info["errors"]
    assert err["position_error_rms_m"] < 0.5 and err["heading_error_max_deg"] < 5.0
    assert info["samples_used"]["gnss"] == 151 and info["samples_rejected"]["gnss"] == 0
    est = np.genfromtxt(out, delimiter=",", names=True)
    assert {"x", "psi", "gyro_br", "std_x"} <= set(est.dtype.names or ())
    assert np.all(est["std_x"] > 0)
    # the outage: the position's standard deviation grows in it and falls after it
    t = est["t"]
    assert est["std_x"][t == 29.95][0] > 2 * est["std_x"][t == 19.95][0]


def test_estimate_by_the_mhe(otter: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    """``--estimator mhe``: the same log through the moving-horizon estimator (a window of 20
    rows); its errors as small as the EKF's, its standard deviations growing in the outage."""
    log, out = tmp_path / "log.csv", tmp_path / "est.csv"
    _simulate(otter, log)
    capsys.readouterr()
    argv = ["estimate", "--vessel", str(otter), "--dofs", "3dof", "--log", str(log),
            "--estimator", "mhe", "--out", str(out), "--json"]  # fmt: skip
    assert main(argv) == 0
    err = json.loads(capsys.readouterr().out)["errors"]
    assert err["position_error_rms_m"] < 0.5 and err["heading_error_max_deg"] < 5.0
    est = np.genfromtxt(out, delimiter=",", names=True)
    t = est["t"]
    assert est["std_x"][t == 29.95][0] > 2 * est["std_x"][t == 19.95][0]
    assert main([*argv[:-3], "--horizon", "1"]) == 2
    assert "--horizon: must be from 2 to 200" in capsys.readouterr().err


def test_bad_samples_in_the_log_are_counted_and_bad_logs_exit_2(otter: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    log = tmp_path / "log.csv"
    _simulate(otter, log)
    lines = log.read_text().splitlines()
    head = lines[0].split(",")
    i = head.index("compass_psi")
    for k in (5, 7):
        row = lines[k].split(",")
        row[i] = "nan" if k == 5 else "inf"
        lines[k] = ",".join(row)
    log.write_text("\n".join(lines) + "\n")
    capsys.readouterr()
    assert (
        main(["estimate", "--vessel", str(otter), "--dofs", "3dof", "--log", str(log), "--json"])
        == 0
    )
    assert json.loads(capsys.readouterr().out)["samples_rejected"]["compass"] == 2
    j = head.index("port.thrust")
    row = lines[9].split(",")
    row[j] = ""
    lines[9] = ",".join(row)
    log.write_text("\n".join(lines) + "\n")
    assert main(["estimate", "--vessel", str(otter), "--dofs", "3dof", "--log", str(log)]) == 2
    err = capsys.readouterr().err.strip()
    assert "row 10, column port.thrust: empty" in err and "\n" not in err
    plain = tmp_path / "plain.toml"
    plain.write_text(resources.files("rbk_sym").joinpath("vessels", "otter.toml").read_text())
    assert main(["estimate", "--vessel", str(plain), "--log", str(log)]) == 2
    assert (
        "--sensors: vessel 'otter' has no [[sensors]]; give --sensors default or a file"
        in capsys.readouterr().err
    )


@pytest.mark.parametrize(
    ("old", "new", "says"),
    [('kind = "gnss"', 'kind = "lidar"', "sensors[0].kind: must be one of gnss"),
     ("rate = 5.0", "rate = 0.0", "sensors[0].rate: must be a number in (0, 1000] Hz"),
     ("dropouts = [[20.0, 30.0]]", "dropouts = [[30.0, 20.0]]", "the end must be after the start"),
     ('kind = "compass"', 'kind = "compass"\nlever_arm = [1.0, 0.0, 0.0]', "a compass reads the same"),
     ('kind = "compass"', 'kind = "compass"\nbias_std = 0.1', "a gyro's or an accelerometer's only"),
     ('kind = "compass"', 'kind = "gnss"', "'gnss' is given twice"),
     ("noise_std = 0.5", 'noise_std = "big"', "sensors[0].noise_std: must be a number in [0, 1e6] (got the string 'big')")],
)  # fmt: skip
def test_a_bad_sensor_is_one_line(old: str, new: str, says: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    v = tmp_path / "v.toml"
    v.write_text(resources.files("rbk_sym").joinpath("vessels", "otter.toml").read_text()
                 + SENSORS.replace(old, new, 1))  # fmt: skip
    out = tmp_path / "s.csv"
    assert main(["simulate", "--vessel", str(v), "--T", "1", "--csv", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert says in err and "\n" not in err and not out.exists(), err


@pytest.mark.slow
def test_the_readme_zig_zag_log_is_estimated_with_the_default_sensors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    """``simulate --manoeuvre --sensors default`` then ``estimate --sensors default`` on the
    shipped Otter: the log's record gives the model (3 DOF here), the accelerometer's bias is
    estimated, and the position stays within 0.05 m rms."""
    argv = ["simulate", "--vessel", "otter", "--dofs", "3dof", "--manoeuvre", "zigzag", "--angle",
            "20", "--T", "150", "--sensors", "default", "--out", str(tmp_path / "zz"), "--json"]  # fmt: skip
    assert main(argv) == 0
    capsys.readouterr()
    log = str(tmp_path / "zz" / "log.csv")
    assert main(["estimate", "--vessel", "otter", "--log", log, "--json"]) == 2
    assert "--sensors default or a file" in capsys.readouterr().err
    assert (
        main(["estimate", "--vessel", "otter", "--sensors", "default", "--log", log, "--json"]) == 0
    )
    d = json.loads(capsys.readouterr().out)
    assert d["states"][:6] == ["x", "y", "psi", "u", "v", "r"]  # the log's 3-DOF model
    assert "acc_bfx" in d["states"] and d["errors"]["position_error_rms_m"] < 0.05
    out = tmp_path / "zz" / "log.json"  # an output that is an input (here the log's record)
    assert main(["estimate", "--vessel", "otter", "--sensors", "default", "--log", log,
                 "--out", log]) == 2  # fmt: skip
    assert "is also log; refusing to overwrite it" in capsys.readouterr().err and out.exists()
    v = tmp_path / "v.toml"
    assert main(["vessels", "--copy", "otter", str(v)]) == 0
    text = v.read_text()
    assert main(["estimate", "--vessel", str(v), "--sensors", "default", "--log", log,
                 "--out", str(v)]) == 2  # fmt: skip
    assert "is also vessel; refusing to overwrite it" in capsys.readouterr().err
    assert v.read_text() == text
