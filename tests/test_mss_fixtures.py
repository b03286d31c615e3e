"""Shipped vessels against Fossen's MSS toolbox, from values stored by a run of MSS in Octave.

``tests/fixtures/mss/make_fixtures.sh MSS_DIR`` writes the fixtures (GNU Octave runs MSS
unchanged); the tests only read them.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from rbk_sym.backend import NUMPY
from rbk_sym.cli import main
from rbk_sym.io.vessel import load_vessel
from rbk_sym.marine.craft import Online

FIXTURES = Path(__file__).resolve().parent / "fixtures" / "mss"


def test_the_otters_inertia_is_otter_m_s() -> None:
    """M = M_RB + M_A of CRAFT/USV/models/otter.m (2026, with its payload-inertia correction)."""
    ref = json.loads((FIXTURES / "otter.json").read_text())
    assert ref["mp"] == 25 and ref["rp"] == [0.05, 0, -0.35]
    v = load_vessel("otter")
    M_ref = np.asarray(ref["M"], dtype=float)
    np.testing.assert_allclose(v.model.M(), M_ref, rtol=0, atol=1e-12 * np.abs(M_ref).max())
    # M_RB: otter.m's M less its diagonal added mass (formulas of otter.m, evaluated by hand)
    Ig = v.body.I_g
    M_A = np.diag(
        [5.2815210095763945, 1.5 * 55, 55.0, 0.2 * Ig[0, 0], 0.8 * Ig[1, 1], 1.7 * Ig[2, 2]]
    )
    np.testing.assert_allclose(v.body.M_RB(), M_ref - M_A, rtol=0, atol=1e-12 * np.abs(M_ref).max())
    assert [c.name for c in v.components or ()] == ["hull", "payload"]
    assert abs(v.body.I_g[0, 0] - 10.65103875) < 1e-9  # about the CG of hull and payload


def test_the_otters_nu_dot_is_otter_m_s_at_500_random_states() -> None:
    """otter.m's x_dot = [nu_dot; eta_dot] (x = [nu; eta], shaft speeds n, a current).

    Thrust k n|n| from the shaft speed, the current as an online parameter in otter.m's planar
    form; nu_dot to 1e-9 of each component's range. eta_dot is not compared: otter.m's
    kinematics use the attitude less its trim (the Otter file says so).
    """
    ref = json.loads((FIXTURES / "otter_xdot.json").read_text())
    v = load_vessel("otter")
    assert v.model.crossflow is not None
    assert v.model.crossflow.draft == ref["draft"] and v.model.crossflow.cd == ref["cd_hoerner"]
    acts = v.actuators
    assert acts is not None
    scale = np.abs(np.asarray(ref["xdot"])[:, :6]).max(axis=0)
    worst = 0.0
    assert v.model.current_form == "planar"
    for x_mss, n, V, beta, xdot in zip(ref["x"], ref["n"], ref["V_c"], ref["beta_c"], ref["xdot"], strict=True):  # fmt: skip
        online = Online(v_c_ned=np.array([V * np.cos(beta), V * np.sin(beta), 0.0]))
        nu, eta = np.asarray(x_mss[:6]), np.asarray(x_mss[6:])
        thrust = [a.thrust(w) for a, w in zip(acts.items, n, strict=True)]
        tau = np.asarray(acts.tau(NUMPY, thrust), dtype=float).ravel()
        ours = np.asarray(v.model.xdot(np.r_[eta, nu], tau, online=online), dtype=float).ravel()[6:]
        worst = max(worst, float(np.max(np.abs(ours - np.asarray(xdot[:6])) / scale)))
    assert worst < 1e-9, worst


def test_show_gives_otter_m_s_nu_dot(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    """Through the command line, the sample's current written into a copy of the Otter's file."""
    from importlib import resources

    ref = json.loads((FIXTURES / "otter_xdot.json").read_text())
    text = resources.files("rbk_sym").joinpath("vessels", "otter.toml").read_text()
    acts = load_vessel("otter").actuators
    assert acts is not None and text.count("velocity_ned = [0.0, 0.0, 0.0]") == 1
    for k in range(0, 500, 125):
        x_mss, n, xdot = ref["x"][k], ref["n"][k], ref["xdot"][k]
        V, beta = ref["V_c"][k], ref["beta_c"][k]
        f = tmp_path / f"otter_{k}.toml"
        f.write_text(text.replace("velocity_ned = [0.0, 0.0, 0.0]",
                                  f"velocity_ned = [{float(V * np.cos(beta))!r}, {float(V * np.sin(beta))!r}, 0.0]"))  # fmt: skip
        tau = np.asarray(
            acts.tau(NUMPY, [a.thrust(w) for a, w in zip(acts.items, n, strict=True)]), dtype=float
        ).ravel()
        argv = ["show", "--vessel", str(f), "--json", "--nu", *map(repr, x_mss[:6]),
                "--eta", *map(repr, x_mss[6:]), "--tau", *map(repr, tau.tolist())]  # fmt: skip
        assert main(argv) == 0
        got = np.asarray(json.loads(capsys.readouterr().out)["nudot"])
        np.testing.assert_allclose(got, xdot[:6], rtol=1e-9, atol=1e-9 * np.abs(xdot[:6]).max())


def test_the_supply_vessel_is_supply_m() -> None:
    """MSS supply.m (the linear DP model): x_dot at 500 random states, and 60 s from rest."""
    ref = json.loads((FIXTURES / "supply_xdot.json").read_text())
    craft = load_vessel("supply").model
    assert not craft.coriolis
    X = np.asarray(ref["xdot"])
    scale = np.abs(X).max(axis=0)
    for x, tau, xdot in zip(ref["x"], ref["tau"], ref["xdot"], strict=True):
        t6 = np.array([tau[0], tau[1], 0, 0, 0, tau[2]])
        ours = np.asarray(
            craft.xdot_reduced(np.asarray(x), t6[[0, 1, 5]], "3dof"), dtype=float
        ).ravel()
        assert np.all(np.abs(ours - np.asarray(xdot)) <= 1e-9 * scale), (x, ours, xdot)


def test_a_60_s_manoeuvre_of_the_supply_vessel_ends_where_supply_m_s_does(capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    ref = json.loads((FIXTURES / "supply_xdot.json").read_text())
    X, Y, N = ref["tau_60s"]
    argv = ["simulate", "--vessel", "supply", "--T", "60", "--json", "--nu0", *["0"] * 6,
            "--tau", repr(X), repr(Y), "0", "0", "0", repr(N)]  # fmt: skip
    assert main(argv) == 0
    d = json.loads(capsys.readouterr().out)
    x, y, psi = d["eta"][0], d["eta"][1], d["eta"][5]
    u, v, r = d["nu"][0], d["nu"][1], d["nu"][5]
    x_ref = ref["x_60s"]
    assert abs(x - x_ref[0]) < 1e-6 and abs(y - x_ref[1]) < 1e-6, (x, y, x_ref)
    np.testing.assert_allclose([psi, u, v, r], [x_ref[2], *x_ref[3:]], rtol=1e-8, atol=1e-10)
