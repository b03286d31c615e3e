"""No command writes over a file it reads: every output is checked against every input (vessel,
scenario, sensors, logs and their records, hydro data, ``--u-file``) before any work, and the
refusal is one line naming the flag; the input is left as it was."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from support import ROOT, WAVES

from rbk_sym.cli import main

OTTER = (ROOT / "rbk_sym" / "vessels" / "otter.toml").read_text()
SENSORS = '[[sensors]]\nkind = "compass"\nrate = 10.0\nnoise_std = 0.01\n'


def _case(name: str, d: Path) -> tuple[list[str], Path]:
    """The argv of case ``name`` in directory ``d`` and the input it would overwrite."""
    v = d / "v.toml"
    v.write_text(OTTER)
    if name == "estimate --out the vessel":
        (d / "log.csv").write_text("t,port.thrust,starboard.thrust,compass_psi\n0,0,0,0\n1,0,0,0\n")
        (d / "s.toml").write_text(SENSORS)
        return [
            "estimate",
            "--vessel",
            str(v),
            "--sensors",
            str(d / "s.toml"),
            "--log",
            str(d / "log.csv"),
            "--out",
            str(v),
        ], v
    if name == "manoeuvre --out over its sensors":
        (d / "D").mkdir()
        (d / "D" / "log.csv").write_text(SENSORS)
        return [
            "simulate",
            "--vessel",
            "otter",
            "--manoeuvre",
            "zigzag",
            "--sensors",
            str(d / "D" / "log.csv"),
            "--out",
            str(d / "D"),
        ], d / "D" / "log.csv"
    if name == "simulate --csv the vessel":
        return ["simulate", "--vessel", str(v), "--csv", str(v)], v
    if name == "simulate --csv the u-file":
        (d / "u.csv").write_text("t,port.thrust,starboard.thrust\n0,10,10\n")
        return [
            "simulate",
            "--vessel",
            "otter",
            "--u-file",
            str(d / "u.csv"),
            "--csv",
            str(d / "u.csv"),
        ], d / "u.csv"
    if name == "simulate --csv the hydro data":
        shutil.copy(ROOT / "rbk_sym" / "hydro" / "supply.npz", d / "h.npz")
        sea = WAVES.replace('hydro = "supply"', 'hydro = "h.npz"')
        (d / "s.toml").write_text((ROOT / "rbk_sym" / "vessels" / "supply.toml").read_text() + sea)
        return [
            "simulate",
            "--vessel",
            str(d / "s.toml"),
            "--dofs",
            "3dof",
            "--csv",
            str(d / "h.npz"),
        ], d / "h.npz"
    if name == "identify --out-vessel its sensors":
        (d / "s.toml").write_text(SENSORS)
        (d / "log.csv").write_text("t\n0\n")
        return [
            "identify",
            "--vessel",
            "otter",
            "--log",
            str(d / "log.csv"),
            "--sensors",
            str(d / "s.toml"),
            "--free",
            "damping.linear_diagonal[1]",
            "--out-vessel",
            str(d / "s.toml"),
        ], d / "s.toml"
    if name == "nmpc --plot its scenario":
        shutil.copy(ROOT / "rbk_sym" / "scenarios" / "otter.toml", d / "s.png")
        return [
            "nmpc",
            "--vessel",
            "otter",
            "--scenario",
            str(d / "s.png"),
            "--plot",
            str(d / "s.png"),
        ], d / "s.png"
    if name == "fmu --out the vessel":
        return ["fmu", "--vessel", str(v), "--out", str(v)], v
    if name == "verify --out over the vessel":
        (d / "R").mkdir()
        shutil.copy(v, d / "R" / "verification.md")
        return [
            "verify",
            "--vessel",
            str(d / "R" / "verification.md"),
            "--out",
            str(d / "R"),
        ], d / "R" / "verification.md"
    if name == "identify --data --out the data":
        (d / "fit.toml").write_text("t,u\n")
        return [
            "identify",
            "--data",
            str(d / "fit.toml"),
            "--vessel",
            "example",
            "--out",
            str(d / "fit.toml"),
        ], d / "fit.toml"
    raise AssertionError(name)


CASES = ["estimate --out the vessel", "manoeuvre --out over its sensors", "simulate --csv the vessel",
         "simulate --csv the u-file", "simulate --csv the hydro data", "identify --out-vessel its sensors",
         "nmpc --plot its scenario", "fmu --out the vessel", "verify --out over the vessel",
         "identify --data --out the data"]  # fmt: skip


@pytest.mark.parametrize("name", CASES)
def test_an_output_that_is_an_input_is_refused_before_any_work(name: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    argv, victim = _case(name, tmp_path)
    before = victim.read_bytes()
    assert main(argv) == 2
    err = [ln for ln in capsys.readouterr().err.strip().splitlines() if "error" in ln]
    assert len(err) == 1 and "refusing to overwrite it" in err[0], err
    assert victim.read_bytes() == before


def test_a_logs_record_is_an_input_too(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """``estimate --log L.csv --out L.json``: the estimates would replace the log's record."""
    (tmp_path / "L.csv").write_text("t\n0\n")
    (tmp_path / "L.json").write_text('{"dofs": "3dof"}')
    argv = ["estimate", "--vessel", "otter", "--sensors", "default", "--log", str(tmp_path / "L.csv"),
            "--out", str(tmp_path / "L.json")]  # fmt: skip
    assert main(argv) == 2
    assert "is also log's record; refusing" in capsys.readouterr().err
    assert np.array_equal(np.frombuffer((tmp_path / "L.json").read_bytes(), np.uint8),
                          np.frombuffer(b'{"dofs": "3dof"}', np.uint8))  # fmt: skip
