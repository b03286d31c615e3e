"""The output-error fit of sea-trial logs (``rbk-sym identify --log``), on logs the tests make.

The truth is the shipped vessel with the free coefficients moved by 15-30 %; the logs are its
manoeuvres seen by the default sensors (their noise and biases); the fit starts from the
shipped vessel.
"""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rbk_sym.cli import main
from rbk_sym.identify.free_keys import free_keys, with_values
from rbk_sym.identify.output_error import OESettings, identify_output_error
from rbk_sym.io.sensor_log import SensorLog
from rbk_sym.io.trial_log import default_sensors, trial_log_text
from rbk_sym.io.vessel import load_vessel
from rbk_sym.marine.manoeuvres import Manoeuvre, sail
from rbk_sym.marine.sensors import sample

OTTER_KEYS = ["damping.linear_diagonal[0]", "damping.linear_diagonal[1]",
              "damping.linear_diagonal[5]", "damping.quadratic_diagonal[5]",
              "added_mass.diagonal[1]", "added_mass.diagonal[5]"]  # fmt: skip
OTTER_FACTORS = [1.2, 0.8, 1.3, 0.75, 1.25, 0.85]
REMUS_KEYS = ["damping.linear_diagonal[1]", "damping.linear_diagonal[5]",
              "damping.linear_diagonal[2]", "damping.linear_diagonal[4]"]  # fmt: skip
REMUS_FACTORS = [1.2, 0.8, 1.3, 0.75]
OTTER = load_vessel("otter")


def _truth(name: str, keys: list[str], factors: list[float]):  # type: ignore[no-untyped-def]
    start = load_vessel(name)
    fk = free_keys(start, keys)
    truth = with_values(start, {k.path: k.value * f for k, f in zip(fk, factors, strict=True)})
    return start, truth, {k.key: k.value * f for k, f in zip(fk, factors, strict=True)}


def _log(vessel, m: Manoeuvre, dofs: str, sensors, seed: int) -> SensorLog:  # type: ignore[no-untyped-def]
    s = sail(vessel, m, dofs)
    smp = sample(sensors, s.state_names, s.t, s.X, s.Xdot, seed=seed)
    return SensorLog(s.t, s.U, smp, {c: ~np.isnan(v) for c, v in smp.items()}, s.X)


def _rel(res, true: dict[str, float]) -> dict[str, float]:  # type: ignore[no-untyped-def]
    return {k: abs(res.estimates[k] / v - 1) for k, v in true.items()}


@pytest.fixture(scope="module")
def otter_logs():  # type: ignore[no-untyped-def]
    start, truth, true = _truth("otter", OTTER_KEYS, OTTER_FACTORS)
    sensors = default_sensors(start)
    logs = [_log(truth, Manoeuvre(kind="zigzag", angle=20, T=150), "3dof", sensors, 1),
            _log(truth, Manoeuvre(kind="turning", angle=20, T=100), "3dof", sensors, 2)]  # fmt: skip
    return start, truth, true, sensors, logs


@pytest.mark.slow
def test_otter_from_a_zigzag_and_a_turning_circle(otter_logs) -> None:  # type: ignore[no-untyped-def]
    start, _, true, sensors, logs = otter_logs
    res = identify_output_error(start, OTTER_KEYS, logs, sensors, "3dof")
    err = _rel(res, true)
    for k in OTTER_KEYS:  # damping within 5 %, added mass within 10 %
        assert err[k] < (0.10 if k.startswith("added_mass") else 0.05), (k, err[k])
        assert res.identifiable[k]
        # the stated std covers the error (3 sigma)
        assert abs(res.estimates[k] - true[k]) < 3 * res.std[k] + 1e-9 * true[k], k
    v = res.validation
    for what in ("position_rms_m", "heading_rms_deg"):
        assert v["fitted"][what] <= 0.5 * v["start"][what], (what, v)
    assert v["start"]["position_rms_m"] > 1.0  # the start model is visibly wrong
    corr = np.array(res.correlation)
    assert np.allclose(np.diag(corr), 1) and np.all(np.abs(corr) <= 1 + 1e-9)


@pytest.mark.slow
def test_noise_free_logs_recover_the_truth(otter_logs) -> None:  # type: ignore[no-untyped-def]
    start, truth, true, sensors, _ = otter_logs
    clean = tuple(replace(s, noise_std=0.0) for s in sensors)  # the biases stay: nuisances
    logs = [_log(truth, Manoeuvre(kind="zigzag", angle=20, T=80), "3dof", clean, 3),
            _log(truth, Manoeuvre(kind="turning", angle=20, T=60), "3dof", clean, 4)]  # fmt: skip
    res = identify_output_error(start, OTTER_KEYS, logs, sensors, "3dof",
                                OESettings(prior_weight=0.0))  # fmt: skip
    assert max(_rel(res, true).values()) < 1e-6


@pytest.mark.slow
def test_remus100_sway_yaw_heave_pitch_damping() -> None:
    start, truth, true = _truth("remus100", REMUS_KEYS, REMUS_FACTORS)
    sensors = default_sensors(start)  # DVL, depth, compass, IMU: no GNSS under water
    logs = [
        _log(truth, Manoeuvre(kind="zigzag", angle=20, T=80), "6dof", sensors, 1),
        _log(truth, Manoeuvre(kind="zigzag", angle=10, T=80, plane="vertical"), "6dof", sensors, 2),
    ]
    held = _log(
        truth, Manoeuvre(kind="zigzag", angle=20, T=150, plane="vertical"), "6dof", sensors, 5
    )
    res = identify_output_error(start, REMUS_KEYS, logs, sensors, "6dof", validation=held)
    err = _rel(res, true)
    assert max(err.values()) < 0.05, err
    v = res.validation
    assert v["fitted"]["depth_rms_m"] <= 0.5 * v["start"]["depth_rms_m"], v


@pytest.mark.slow
def test_an_unexcited_key_is_named_with_the_manoeuvre_that_excites_it(capsys,
                                                                      tmp_path: Path) -> None:  # fmt: skip
    """REMUS 100's heave damping from a horizontal zig-zag: it hardly moves in heave."""
    start = load_vessel("remus100")
    log = _log(start, Manoeuvre(kind="zigzag", angle=20, T=60), "6dof", default_sensors(start), 7)
    p = tmp_path / "zz.csv"
    p.write_text(_csv(log, start))
    base = ["identify", "--vessel", "remus100", "--dofs", "6dof", "--log", str(p), "--free",
            "damping.linear_diagonal[2],damping.linear_diagonal[5]"]  # fmt: skip
    assert main([*base, "--unexcited", "refuse"]) == 2
    err = [e for e in capsys.readouterr().err.splitlines() if "error" in e]  # progress aside
    assert len(err) == 1 and "do not excite" in err[0], err
    assert "damping.linear_diagonal[2]" in err[0] and "zigzag --plane vertical" in err[0]
    assert main([*base, "--json"]) == 0  # "fix": held at the start's value, and said so
    cap = capsys.readouterr()
    js = json.loads(cap.out)
    assert js["identifiable"] == {"damping.linear_diagonal[2]": False,
                                  "damping.linear_diagonal[5]": True}  # fmt: skip
    assert js["estimates"]["damping.linear_diagonal[2]"] == start.model.D[2, 2]
    assert js["crlb_relative_std"]["damping.linear_diagonal[2]"] > 0.5
    assert "do not excite damping.linear_diagonal[2]" in cap.err


def _csv(log: SensorLog, vessel) -> str:  # type: ignore[no-untyped-def]
    names = vessel.actuators.input_names
    inputs = {n: log.u[:, j] for j, n in enumerate(names)}
    return trial_log_text(log.t, inputs, log.samples, {})


@pytest.mark.slow
def test_the_cli_fits_writes_a_vessel_verify_passes_and_a_plot(otter_logs, capsys,
                                                               tmp_path: Path) -> None:  # fmt: skip
    start, _, true, _, logs = otter_logs
    paths = []
    for i, lg in enumerate(logs):
        paths += ["--log", str(tmp_path / f"log{i}.csv")]
        (tmp_path / f"log{i}.csv").write_text(_csv(lg, start))
    out = tmp_path / "fitted.toml"
    rc = main(["identify", "--vessel", "otter", *paths, "--free", ",".join(OTTER_KEYS),
               "--out-vessel", str(out), "--plot", str(tmp_path / "fit.png"), "--json"])  # fmt: skip
    assert rc == 0
    js = json.loads(capsys.readouterr().out)
    assert set(js) >= {"estimates", "std", "correlation", "validation", "identifiable"}
    assert max(abs(js["estimates"][k] / v - 1) for k, v in true.items()) < 0.1
    fitted = load_vessel(str(out))
    assert fitted.model.D[1, 1] == pytest.approx(js["estimates"]["damping.linear_diagonal[1]"])
    assert main(["verify", "--vessel", str(out)]) == 0
    assert (tmp_path / "fit.png").stat().st_size > 10_000


@pytest.mark.parametrize(
    "edit, where",
    [("drop_rows", "row 52, column t"), ("repeat_t", "row 52, column t"),
     ("nan_row", "row 52, column port.thrust"), ("nan_sample", "row 52, column compass_psi"),
     ("no_column", "column compass_psi: missing"),
     ("silent_gnss", "column gnss_x")],
)  # fmt: skip
def test_a_bad_log_exits_2_naming_the_row_or_column(otter_logs, capsys, tmp_path: Path,
                                                    edit: str, where: str) -> None:  # fmt: skip
    start, _, _, _, logs = otter_logs
    lines = _csv(logs[0], start).splitlines()[:3000]
    header = lines[0].split(",")
    if edit == "drop_rows":
        del lines[51:60]
    elif edit == "repeat_t":
        lines[51] = lines[50]
    elif edit == "nan_row":
        lines[51] = ",".join([lines[51].split(",")[0]] + ["nan"] * (len(header) - 1))
    elif edit == "nan_sample":
        cells = lines[51].split(",")
        cells[header.index("compass_psi")] = "nan"
        lines[51] = ",".join(cells)
    elif edit == "no_column":
        j = header.index("compass_psi")
        lines = [",".join(c for i, c in enumerate(r.split(",")) if i != j) for r in lines]
    elif edit == "silent_gnss":
        j = header.index("gnss_x")
        for r in range(400, 1400):
            cells = lines[r].split(",")
            cells[j] = cells[j + 1] = ""
            lines[r] = ",".join(cells)
    p = tmp_path / "bad.csv"
    p.write_text("\n".join(lines) + "\n")
    out = tmp_path / "fitted.toml"
    rc = main(["identify", "--vessel", "otter", "--log", str(p), "--free",
               "damping.linear_diagonal[1]", "--out-vessel", str(out)])  # fmt: skip
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and where in err[0], err
    assert "Traceback" not in err[0]
    assert not out.exists()


@pytest.mark.parametrize(
    "key, words",
    [("damping.linear_diagonal[3]", "roll (p) is not in the 3dof model"),
     ("rigid_body.components[0].mass", "moves the rigid body"),
     ("damping.linear_diagonal[9]", "out of range"),
     ("damping.nonexistent", "has no damping.nonexistent"),
     ("crossflow_drag.length", "moves the cross-flow drag's form"),
     ("not a key", "not a vessel-file key")],
)  # fmt: skip
def test_a_bad_free_key_exits_2(otter_logs, capsys, tmp_path: Path, key: str, words: str) -> None:
    start, _, _, _, logs = otter_logs
    p = tmp_path / "log.csv"
    p.write_text(_csv(logs[1], start))
    rc = main(["identify", "--vessel", "otter", "--log", str(p), "--free", key])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and words in err[0], err


@settings(max_examples=200, deadline=None)
@given(st.text(alphabet="abcdgilmnr_.[]0123456789xyzAGT ", max_size=40))
def test_any_key_is_taken_or_refused_naming_it(key: str) -> None:
    """A free key is a vessel-file value, or a ValueError that starts with ``free:``."""
    try:
        (k,) = free_keys(OTTER, [key])
    except ValueError as e:
        assert str(e).startswith("free:"), e
    else:
        assert k.key == key and (k.slopes or k.hoerner_draft is not None)


@pytest.fixture(scope="module")
def six_dof_logs(tmp_path_factory):  # type: ignore[no-untyped-def]
    """The README's path: a perturbed Otter made by ``vessels --copy --scale``, sailing the
    default (6-DOF) zig-zag and turning circle with the default sensors."""
    d = tmp_path_factory.mktemp("six_dof")
    scales = ",".join(f"{k}={f}" for k, f in zip(OTTER_KEYS, OTTER_FACTORS, strict=True))
    assert main(["vessels", "--copy", "otter", str(d / "otter_true.toml"), "--scale", scales]) == 0
    for m, T, seed in (("zigzag", "150", "0"), ("turning", "100", "1")):
        assert main(["simulate", "--vessel", str(d / "otter_true.toml"), "--manoeuvre", m,
                     "--angle", "20", "--T", T, "--sensors", "default", "--seed", seed,
                     "--out", str(d / m)]) == 0  # fmt: skip
    record = json.loads((d / "zigzag" / "log.json").read_text())
    assert record["dofs"] == "6dof" and record["vessel"] == "otter_true"
    _, _, true = _truth("otter", OTTER_KEYS, OTTER_FACTORS)
    return [str(d / m / "log.csv") for m in ("zigzag", "turning")], true


@pytest.mark.slow
def test_the_default_manoeuvres_and_fit_recover_a_perturbed_otter(six_dof_logs, capsys) -> None:  # type: ignore[no-untyped-def]
    """The defaults agree: the fit takes the logs' 6-DOF model, recovers the six coefficients
    (damping within 5 %, added mass within 10 %), its residuals are white and its std covers
    the error."""
    logs, true = six_dof_logs
    argv = ["identify", "--vessel", "otter", "--log", logs[0], "--log", logs[1], "--free",
            ",".join(OTTER_KEYS), "--json"]  # fmt: skip
    assert main(argv) == 0
    cap = capsys.readouterr()
    js = json.loads(cap.out)
    assert "warning" not in cap.err and js["adequate"] is True
    for k, v in true.items():
        assert abs(js["estimates"][k] / v - 1) < (0.10 if k.startswith("added_mass") else 0.05), k
        assert abs(js["estimates"][k] - v) < 3 * js["std"][k], k
    assert all(w["white"] for w in js["whiteness"].values())


@pytest.mark.slow
def test_a_fit_in_a_model_smaller_than_the_logs_warns(six_dof_logs, capsys) -> None:  # type: ignore[no-untyped-def]
    """``--dofs 3dof`` on 6-DOF logs: the fit is off by more than its std says, and says so
    twice: the logs' model is larger, and the residuals are correlated (not adequate)."""
    logs, true = six_dof_logs
    argv = ["identify", "--vessel", "otter", "--dofs", "3dof", "--log", logs[0], "--log",
            logs[1], "--free", ",".join(OTTER_KEYS), "--json"]  # fmt: skip
    assert main(argv) == 0
    cap = capsys.readouterr()
    js = json.loads(cap.out)
    assert "was made by the 6dof model; the 3dof model lacks 3 of its DOFs" in cap.err
    assert "the residuals are correlated" in cap.err and js["adequate"] is False
    k = "damping.linear_diagonal[1]"
    assert abs(js["estimates"][k] - true[k]) > 10 * js["std"][k]  # the stated std does not cover
    assert js["std_inflated"][k] > 5 * js["std"][k]
    assert not js["whiteness"]["gnss_x"]["white"]
