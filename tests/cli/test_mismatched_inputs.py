"""Inputs that do not belong together: another ship's RAOs or wind areas on a vessel, a sea on
a model without hydrostatics. Compared by their own particulars (displacement, length):
refused beyond the documented factor, warned of beyond a smaller one."""

from __future__ import annotations

from pathlib import Path

import pytest
from support import ROOT, WAVES, WIND

from rbk_sym.cli import main
from rbk_sym.io.vessel_checks import FIT_REFUSE, LOA_REFUSE

SUPPLY = (ROOT / "rbk_sym" / "vessels" / "supply.toml").read_text()
OTTER = (ROOT / "rbk_sym" / "vessels" / "otter.toml").read_text()


def _errors(capsys: pytest.CaptureFixture[str]) -> list[str]:
    return [ln for ln in capsys.readouterr().err.strip().splitlines() if "error" in ln]


def test_the_supply_ships_raos_on_the_otter_are_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    (tmp_path / "o.toml").write_text(OTTER + WAVES)
    assert main(["simulate", "--vessel", str(tmp_path / "o.toml"), "--T", "5"]) == 2
    err = _errors(capsys)
    assert len(err) == 1 and "waves.hydro: supply's data are of a 6.36e+06 kg vessel" in err[0]
    assert "this one is 80 kg" in err[0] and FIT_REFUSE < 6.36e6 / 80


def test_the_supply_ships_wind_areas_on_the_otter_are_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    (tmp_path / "o.toml").write_text(OTTER + WIND)
    assert main(["show", "--vessel", str(tmp_path / "o.toml")]) == 2
    err = _errors(capsys)
    assert len(err) == 1 and "wind.Loa: 55 m against this vessel's length scale" in err[0]
    assert LOA_REFUSE[1] < 55 / (80 / 1025) ** (1 / 3)


def test_raos_of_a_somewhat_different_ship_are_warned_of(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    """The S175's data (2.5e7 kg) on the supply vessel (6e6 kg): 4.1 times, warned of."""
    (tmp_path / "s.toml").write_text(SUPPLY + WAVES.replace('hydro = "supply"', 'hydro = "s175"'))
    assert main(["show", "--vessel", str(tmp_path / "s.toml")]) == 0
    err = capsys.readouterr().err
    assert "warning:" in err and "waves.hydro: s175's data are of a 2.46e+07 kg vessel" in err
    (tmp_path / "t.toml").write_text(SUPPLY + WAVES + WIND)
    assert main(["show", "--vessel", str(tmp_path / "t.toml")]) == 0
    assert "warning" not in capsys.readouterr().err  # the shipped pairing fits


def test_a_6_dof_sea_without_hydrostatics_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    """MSS's supply model has no [restoring]: in 6 DOF the sea's heave and roll would run away."""
    (tmp_path / "s.toml").write_text(SUPPLY + WAVES)
    assert main(["simulate", "--vessel", str(tmp_path / "s.toml"), "--T", "5"]) == 2
    err = _errors(capsys)
    assert (
        len(err) == 1
        and "dofs: the sea's heave, roll and pitch loads act on a 6dof model" in err[0]
    )
    assert "--dofs 3dof" in err[0]
    assert (
        main(["simulate", "--vessel", str(tmp_path / "s.toml"), "--T", "5", "--dofs", "3dof"]) == 0
    )


def test_a_craft_without_hydrostatics_in_6_dof_is_warned_of(capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    """MSS's supply model is 3-DOF: sailed in 6 DOF its heave, roll and pitch are held by
    nothing (an estimator cannot see them either). A bare rigid body is 6-DOF by design."""
    for argv, warned in ((["--vessel", "supply"], True), (["--vessel", "supply", "--dofs", "3dof"], False),
                         (["--vessel", "example"], False), (["--vessel", "otter"], False)):  # fmt: skip
        assert main(["simulate", *argv, "--T", "1", "--integrator", "rk", "--dt", "0.1"]) == 0
        err = [ln for ln in capsys.readouterr().err.splitlines() if "warning" in ln]
        assert len(err) == int(warned), (argv, err)
        if warned:
            assert (
                "vessel supply: has no [restoring], so in 6dof its heave, roll and pitch" in err[0]
            )
