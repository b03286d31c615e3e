"""``rbk-sym simulate --manoeuvre``: every manoeuvre's log and figures, and bad options."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from rbk_sym.cli import main
from rbk_sym.io.trial_log import default_sensors, read_trial_log
from rbk_sym.io.vessel import load_vessel
from rbk_sym.marine.manoeuvre_figures import figures
from rbk_sym.marine.manoeuvres import MANOEUVRES, Manoeuvre, sail

FIGURES = {
    "zigzag": {"switches", "initial_turning_time_s", "overshoot_1_deg", "overshoot_2_deg",
               "period_s"},
    "turning": {"advance_m", "transfer_m", "tactical_diameter_m", "steady_turning_diameter_m"},
    "spiral": {"steady_yaw_rate_deg_s"},
    "pullout": {"yaw_rate_before_deg_s", "yaw_rate_after_deg_s"},
    "speed_steps": {"steady_speed_m_s"},
}  # fmt: skip


@pytest.mark.slow
@pytest.mark.parametrize("kind", MANOEUVRES)
def test_each_manoeuvre_writes_a_log_identify_reads_and_its_figures(kind: str, tmp_path: Path,
                                                                    capsys) -> None:  # fmt: skip
    T = {"zigzag": 60, "turning": 80, "spiral": 0, "pullout": 0, "speed_steps": 0}[kind]
    argv = ["simulate", "--vessel", "otter", "--dofs", "3dof", "--manoeuvre", kind,
            "--angle", "20", "--hold", "10", "--sensors", "default", "--out", str(tmp_path),
            "--json"] + (["--T", str(T)] if T else [])  # fmt: skip
    assert main(argv) == 0
    d = json.loads(capsys.readouterr().out)
    assert FIGURES[kind] <= set(d["figures"]), d["figures"]
    v = load_vessel("otter")
    log = read_trial_log(tmp_path / "log.csv", default_sensors(v), v.actuators.input_names,
                         ("x", "y", "psi", "u", "v", "r"))  # fmt: skip
    assert log.truth is not None and len(log.t) == d["samples"]


def test_a_zigzag_switches_at_the_angle_and_overshoots_it() -> None:
    """Hand check of the figures on the sailed track: the heading passes the angle by the
    overshoot before it turns back."""
    m = Manoeuvre(kind="zigzag", angle=10.0, T=80)
    s = sail(load_vessel("otter"), m, "3dof")
    f = figures(s, m)
    psi = np.degrees(s.X[:, 2] - s.X[np.searchsorted(s.t, s.start), 2])
    sw = [t for t, e in s.events if e == "switch"]
    assert abs(np.interp(sw[0], s.t, psi) - 10.0) < 0.5  # switched at +10 deg
    seg = psi[(s.t >= sw[0]) & (s.t < sw[1])]
    assert f["overshoot_1_deg"] == pytest.approx(seg.max() - 10.0) and f["overshoot_1_deg"] > 0


def test_remus_sails_a_vertical_zigzag_on_its_stern_plane() -> None:
    m = Manoeuvre(kind="zigzag", angle=10.0, T=60, plane="vertical")
    s = sail(load_vessel("remus100"), m, "6dof")
    theta = np.degrees(s.X[:, 4])
    assert figures(s, m)["switches"] >= 2 and np.abs(theta).max() > 10


@pytest.mark.parametrize(
    "extra, words",
    [(["--T", "5"], "--T: must be longer than --approach"),
     (["--throttle", "2"], "--throttle: must be in (0, 1]"),
     (["--angle", "0"], "--angle: must be in (0, 90]"),
     (["--plane", "vertical"], "the 3dof model has no pitch"),
     (["--manoeuvre", "turning", "--plane", "vertical"], "the zig-zag's only"),
     (["--vessel", "example"], "has no [[actuators]]"),
     (["--csv", "x.csv"], "--manoeuvre: sails with the vessel's actuators")],
)  # fmt: skip
def test_a_bad_option_is_one_line_and_exit_2(extra: list[str], words: str, tmp_path: Path,
                                             capsys) -> None:  # fmt: skip
    argv = ["simulate", "--vessel", "otter", "--dofs", "3dof", "--manoeuvre", "zigzag",
            "--sensors", "default", "--out", str(tmp_path / "out"), *extra]  # fmt: skip
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and words in err[0], err
    assert not (tmp_path / "out").exists()
