"""``[waves]`` and ``[wind]`` in a vessel file: ``rbk-sym simulate`` sees them; bad ones exit 2."""

from __future__ import annotations

import re
from importlib import resources
from pathlib import Path

import numpy as np
import pytest
from support import WAVES, WIND

from rbk_sym.cli import main
from rbk_sym.io.vessel import parse_vessel

SUPPLY = resources.files("rbk_sym").joinpath("vessels", "supply.toml").read_text()


def test_simulate_writes_the_loads_and_the_elevation(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    v = tmp_path / "v.toml"
    v.write_text(SUPPLY + WAVES + WIND)
    csv = tmp_path / "s.csv"
    argv = ["simulate", "--vessel", str(v), "--T", "30", "--dofs", "3dof", "--nu0", *"000000"]
    assert main([*argv, "--csv", str(csv)]) == 0
    d = np.genfromtxt(csv, delimiter=",", names=True)
    assert {"wave1_X", "drift_Y", "wind_N", "zeta"} <= set(d.dtype.names or ())
    assert 0.3 < np.std(d["zeta"]) < 1.2  # Hs / 4 = 0.63 m, over 30 s
    assert (
        all(np.all(np.isfinite(d[c])) for c in d.dtype.names or ()) and np.std(d["wave1_X"]) > 1e4
    )
    still = tmp_path / "calm.csv"
    v.write_text(SUPPLY)
    assert main([*argv, "--csv", str(still)]) == 0
    assert np.abs(np.genfromtxt(still, delimiter=",", names=True)["x"]).max() == 0  # at rest
    assert np.abs(d["x"]).max() > 0.1  # the sea moves it


@pytest.mark.parametrize(
    ("section", "old", "new", "says"),
    [(WAVES, "Hs = 2.5", "Hs = 0.0", "waves.Hs: must be a number in (0, 30] m"),
     (WAVES, "Hs = 2.5", "Hs = nan", "waves.Hs: must be a number in (0, 30] m (got nan)"),
     (WAVES, 'hydro = "supply"', 'hydro = "nowhere.npz"', "waves.hydro: hydro: cannot read"),
     (WAVES, 'spectrum = "JONSWAP"', 'spectrum = "PM"', "waves.spectrum: must be one of"),
     (WAVES, "gamma = 3.3\n", "", 'waves.gamma: given with spectrum = "JONSWAP" only'),
     (WAVES, "w0 = 0.7", "w0 = 2.0", "w0 sqrt(Hs) in [0, 1.75]"),
     (WAVES, "frequencies = 40", "frequencies = 1.5", "waves.frequencies: must be an integer"),
     (WAVES, "frequencies = 40", "colour = 1", "waves.colour: unknown key"),
     (WIND, "vessel_type = 11", "vessel_type = 18", "wind.vessel_type: must be a number in [1, 17]"),
     (WIND, "speed = 10.0", 'speed = "10"', "wind.speed: must be a number in [0, 80] m/s"),
     (WIND, "Loa = 55.0\n", "", "wind.Loa: missing required key"),
     (WIND, "Loa = 55.0", 'Loa = 55.0\ngusts = "Davenport"', "wind.gusts: must be one of Harris, NORSOK"),
     (WIND, "Loa = 55.0", "Loa = 55.0\ngust_seed = 3", "wind.gusts: needed with gust_seed"),
     (WIND, "Loa = 55.0", 'Loa = 55.0\ngusts = "Harris"\nheight = 30.0', "wind.height: NORSOK's only"),
     (WIND, "Loa = 55.0", 'Loa = 55.0\ngusts = "NORSOK"\nheight = 0.5', "wind.height: must be a number in [1, 200] m"),
     (WIND, "Loa = 55.0", 'Loa = 55.0\ngusts = "NORSOK"\ngust_frequencies = 0', "wind.gust_frequencies: must be a number in [1, 1000]"),
     (WIND, "speed = 10.0", 'speed = 0.0\ngusts = "NORSOK"', "wind.speed: gusts need a mean wind > 0 m/s")],
)  # fmt: skip
def test_a_bad_sea_or_wind_is_one_line(section: str, old: str, new: str, says: str, tmp_path: Path,
                                      capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    v = tmp_path / "v.toml"
    assert old in section
    v.write_text(SUPPLY + section.replace(old, new))
    out = tmp_path / "s.csv"
    assert main(["simulate", "--vessel", str(v), "--T", "1", "--csv", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert says in err and "\n" not in err and not out.exists(), err
    with pytest.raises(ValueError, match=re.escape(says)):
        parse_vessel(SUPPLY + section.replace(old, new), str(v))


@pytest.mark.slow
def test_the_supply_vessel_keeps_station_at_sea(capsys: pytest.CaptureFixture[str]) -> None:
    """dp_seastate: JONSWAP Hs = 2.5 m, Tp = 9 s from 30 deg off the bow, 10 m/s wind and
    0.5 m/s current; the controller knows only the current. It reaches and keeps the position."""
    import json

    assert main(["nmpc", "--vessel", "supply", "--scenario", "dp_seastate", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["reached"] and d["failed_steps"] == 0
    assert d["position_footprint_95"] < 2.0 and d["final_heading_error_deg"] < 3.0
    used = d["mean_abs_input"]
    assert set(used) >= {"main_port.thrust", "bow_tunnel_1.thrust"} and all(
        v > 0 for v in used.values()
    )
    calm = "supply"  # the same station keeping without the sea needs less thrust
    assert main(["nmpc", "--vessel", "supply", "--scenario", calm, "--json"]) in (0, 1)
    d0 = json.loads(capsys.readouterr().out)
    assert sum(used.values()) > sum(d0["mean_abs_input"].values())


@pytest.mark.slow
def test_a_known_wind_fed_forward_tightens_the_footprint(tmp_path: Path) -> None:
    """wind_feedforward: the controller's model takes the wind's loads at the state it sees
    (an anemometer); on dp_seastate the footprint shrinks (1.06 to 0.91 m here)."""
    from support import ROOT

    from rbk_sym.io.vessel import load_vessel
    from rbk_sym.mpc.closed_loop import run_scenario
    from rbk_sym.mpc.scenario import load_scenario, parse_scenario

    text = (ROOT / "rbk_sym" / "scenarios" / "dp_seastate.toml").read_text()
    ff = parse_scenario(text.replace("steps = 300", "steps = 300\nwind_feedforward = true"), "ff")
    supply = load_vessel("supply")
    with_ff, without = run_scenario(supply, ff), run_scenario(supply, load_scenario("dp_seastate"))
    assert with_ff.reached and with_ff.footprint() < 0.95 * without.footprint()
    with pytest.raises(ValueError, match=r"wind_feedforward: needs the scenario's \[wind\]"):
        calm = text.replace("steps = 300", "steps = 300\nwind_feedforward = true")
        parse_scenario(calm[: calm.index("[wind]")], "s.toml")


@pytest.mark.slow
def test_the_plot_gets_a_row_of_the_sea(tmp_path: Path) -> None:
    import struct

    v = tmp_path / "v.toml"
    v.write_text(SUPPLY + WAVES + WIND)
    heights = {}
    for name, text in (("sea", SUPPLY + WAVES + WIND), ("calm", SUPPLY)):
        v.write_text(text)
        png = tmp_path / f"{name}.png"
        assert (
            main(
                ["simulate", "--vessel", str(v), "--T", "10", "--dofs", "3dof", "--plot", str(png)]
            )
            == 0
        )
        data = png.read_bytes()
        assert data.startswith(b"\x89PNG\r\n\x1a\n")
        heights[name] = struct.unpack(">I", data[20:24])[0]  # IHDR height
    assert heights["sea"] == pytest.approx(1.5 * heights["calm"], rel=0.02)


def test_show_prints_the_sea_and_wind_and_their_loads(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    """``show --t``: the sea state, the wind and their loads at that time and state, as the
    simulation's (environment_loads); nothing of the kind for a vessel in calm water."""
    import json

    import casadi as ca

    from rbk_sym.io.vessel import load_vessel
    from rbk_sym.marine.sea import environment_loads

    v = tmp_path / "v.toml"
    v.write_text(SUPPLY + WAVES + WIND.replace("Loa = 55.0", 'Loa = 55.0\ngusts = "Harris"'))
    eta, nu = [1.0, 2.0, 0.0, 0.0, 0.0, 0.4], [0.5, -0.2, 0.0, 0.0, 0.0, 0.01]
    argv = [
        "show",
        "--vessel",
        str(v),
        "--t",
        "12.5",
        "--eta",
        *map(str, eta),
        "--nu",
        *map(str, nu),
    ]
    assert main([*argv, "--json"]) == 0
    env = json.loads(capsys.readouterr().out)["environment"]
    vessel = load_vessel(str(v))
    names = ("x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r")
    w1, dr, wi, z = (np.asarray(ca.DM(a)).ravel() for a in environment_loads(
        names, 12.5, ca.DM(eta + nu), vessel.sea, vessel.wind))  # fmt: skip
    np.testing.assert_allclose(env["waves"]["tau_wave1"], w1, rtol=1e-12)
    np.testing.assert_allclose(env["waves"]["tau_drift"], dr, rtol=1e-12)
    np.testing.assert_allclose(env["wind"]["tau_wind"], wi, rtol=1e-12)
    assert env["waves"]["zeta"] == pytest.approx(float(z[0]), rel=1e-12)
    assert env["waves"]["spectrum"] == "JONSWAP" and env["waves"]["parameters"] == [2.5, 0.7, 3.3]
    assert 2.0 < env["waves"]["Hs_components"] < 3.0 and env["wind"]["gusts"] == "Harris"
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert "waves: JONSWAP [2.5, 0.7, 3.3] on supply's RAOs" in text and "Harris gusts" in text
    assert "tau_wave1 =" in text and "tau_wind =" in text and "zeta = " in text
    v.write_text(SUPPLY)
    assert main(["show", "--vessel", str(v), "--json"]) == 0
    assert "environment" not in json.loads(capsys.readouterr().out)
