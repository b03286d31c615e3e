"""Shipped vessels against Fossen's MSS toolbox, from values stored by a run of MSS in Octave.

``tests/fixtures/mss/make_fixtures.sh MSS_DIR`` writes the fixtures (GNU Octave runs MSS
unchanged); the tests only read them.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from support import with_current

from rbk_sym.backend import NUMPY
from rbk_sym.cli import main
from rbk_sym.io.vessel import load_vessel
from rbk_sym.marine.craft import Online

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures" / "mss"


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
    form; nu_dot to 1e-9 of each component's range, eta_dot (otter.m's J(eta - eta_0) nu, the
    file's ``kinematics = "trim_shifted"``) to 1e-12 m/s, rad/s.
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
        ours = np.asarray(v.model.xdot(np.r_[eta, nu], tau, online=online), dtype=float).ravel()
        worst = max(worst, float(np.max(np.abs(ours[6:] - np.asarray(xdot[:6])) / scale)))
        np.testing.assert_allclose(ours[:6], xdot[6:], rtol=0, atol=1e-12)
    assert worst < 1e-9, worst


def test_a_60_s_run_of_the_otter_ends_where_otter_m_s_does(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:  # fmt: skip
    """exOtter.m's open-loop run (n = [80, 60] rad/s held, rk4.m at 20 ms) in a current.

    The thrusts k n|n| of the shaft speeds are the inputs; the run turns, heels and pitches
    with the payload, so the trim-shifted kinematics and the current's planar form both act.
    """
    ref = json.loads((FIXTURES / "otter_xdot.json").read_text())
    acts = load_vessel("otter").actuators
    assert acts is not None
    f = with_current("otter", ref["V_c_60s"], ref["beta_c_60s"], tmp_path / "otter.toml")
    x0 = ref["x0_60s"]
    thrust = [a.thrust(w) for a, w in zip(acts.items, ref["n_60s"], strict=True)]
    argv = ["simulate", "--vessel", str(f), "--T", "60", "--dt", repr(ref["h_60s"]), "--json",
            "--integrator", "rk", "--attitude", "euler", "--nu0", *map(repr, x0[:6]),
            "--eta0", *map(repr, x0[6:]), "--u", *map(repr, thrust)]  # fmt: skip
    assert main(argv) == 0
    d = json.loads(capsys.readouterr().out)
    x_ref = np.asarray(ref["x_60s"])
    assert np.abs(np.asarray(d["eta"][:3]) - x_ref[6:9]).max() < 1e-6, (d["eta"], x_ref)
    np.testing.assert_allclose(d["eta"][3:], x_ref[9:], rtol=0, atol=1e-9)
    np.testing.assert_allclose(d["nu"], x_ref[:6], rtol=0, atol=1e-9)
    assert np.linalg.norm(x_ref[6:8]) > 20 and abs(x_ref[11]) > 1  # it went and turned


def test_show_gives_otter_m_s_nu_dot(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    """Through the command line, the sample's current written into a copy of the Otter's file."""
    ref = json.loads((FIXTURES / "otter_xdot.json").read_text())
    acts = load_vessel("otter").actuators
    assert acts is not None
    for k in range(0, 500, 125):
        x_mss, n, xdot = ref["x"][k], ref["n"][k], ref["xdot"][k]
        f = with_current("otter", ref["V_c"][k], ref["beta_c"][k], tmp_path / f"otter_{k}.toml")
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


def _remus() -> tuple[dict, object]:  # type: ignore[type-arg]
    return json.loads((FIXTURES / "remus100_xdot.json").read_text()), load_vessel("remus100")


def test_remus100_s_inertia_is_remus100_m_s() -> None:
    """M = M_RB + M_A: the spheroid of MSS spheroid.m and Imlay's added mass (imlay61.m)."""
    ref, v = _remus()
    np.testing.assert_allclose(v.model.M(), ref["M"], rtol=0, atol=1e-12)  # type: ignore[attr-defined]
    assert [c.name for c in v.components or ()] == ["hull"]  # type: ignore[attr-defined]


def test_remus100_s_x_dot_is_remus100_m_s_at_500_random_states() -> None:
    """remus100.m's x_dot = [nu_dot; eta_dot] at random states, fin angles, shaft speeds, currents.

    Lift and drag, cylinder cross-flow drag, fins, propeller, damping fade and Munk-moment
    zeroing all take part; the inputs are the actuators' (n in rev/s = rpm / 60), the current
    an online parameter. nu_dot to 1e-9 of each component's range, eta_dot to 1e-12.
    """
    ref, v = _remus()
    ss = v.model.state_space("SX", actuators=v.actuators, params=("current",))  # type: ignore[attr-defined]
    assert ss.input_names == ("rudder.delta", "stern_plane.delta", "propeller.n")
    X = np.asarray(ref["xdot"])
    scale = np.abs(X[:, :6]).max(axis=0)
    worst = 0.0
    for x, ui, V, beta, xdot in zip(ref["x"], ref["ui"], ref["V_c"], ref["beta_c"], X, strict=True):  # fmt: skip
        x = np.asarray(x)
        ours = np.asarray(ss.f(np.r_[x[6:], x[:6]], [ui[0], ui[1], ui[2] / 60], [V, beta])).ravel()
        worst = max(worst, float(np.max(np.abs(ours[6:] - xdot[:6]) / scale)))
        np.testing.assert_allclose(ours[:6], xdot[6:], rtol=0, atol=1e-12)
    assert worst < 1e-9, worst


def test_show_gives_remus100_m_s_nu_dot(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    """Through ``show --u``, the sample's current written into a copy of the vessel file."""
    ref, _ = _remus()
    for k in range(0, 500, 100):
        x, ui, xdot = ref["x"][k], ref["ui"][k], ref["xdot"][k]
        f = with_current("remus100", ref["V_c"][k], ref["beta_c"][k], tmp_path / f"remus_{k}.toml")
        argv = ["show", "--vessel", str(f), "--json", "--nu", *map(repr, x[:6]),
                "--eta", *map(repr, x[6:]), "--u", repr(ui[0]), repr(ui[1]), repr(ui[2] / 60)]  # fmt: skip
        assert main(argv) == 0
        d = json.loads(capsys.readouterr().out)
        assert list(d["u"]) == ["rudder.delta", "stern_plane.delta", "propeller.n"]
        np.testing.assert_allclose(
            d["nudot"], xdot[:6], rtol=1e-9, atol=1e-9 * np.abs(xdot[:6]).max()
        )


@pytest.mark.slow
def test_a_60_s_run_of_remus100_ends_where_mss_s_does(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:  # fmt: skip
    """60 s of MSS rk4.m (SIMremus100.m's integrator) and of ``simulate --integrator rk``.

    Both take classic RK4 steps of 5 ms under constant fin angles, shaft speed and current.
    """
    ref, _ = _remus()
    f = with_current("remus100", ref["V_c_60s"], ref["beta_c_60s"], tmp_path / "remus.toml")
    x0, ui = ref["x0_60s"], ref["ui_60s"]
    argv = ["simulate", "--vessel", str(f), "--T", "60", "--dt", repr(ref["h_60s"]), "--json",
            "--integrator", "rk", "--attitude", "euler", "--nu0", *map(repr, x0[:6]),
            "--eta0", *map(repr, x0[6:]), "--u", repr(ui[0]), repr(ui[1]), repr(ui[2] / 60)]  # fmt: skip
    assert main(argv) == 0
    d = json.loads(capsys.readouterr().out)
    x_ref = np.asarray(ref["x_60s"])
    assert np.abs(np.asarray(d["eta"][:3]) - x_ref[6:9]).max() < 1e-6, (d["eta"], x_ref)
    np.testing.assert_allclose(d["nu"], x_ref[:6], rtol=0, atol=1e-9)
    assert np.linalg.norm(x_ref[6:8]) > 50  # it went somewhere: 90 m in 60 s


def test_the_nps_auv_ii_is_npsauv_m_at_500_random_states() -> None:
    """npsauv.m's x_dot (its 17 states less the 5 actuator lags: the actual fin angles and
    shaft speed are the inputs here, rpm / 60), with products of inertia and a current."""
    ref = json.loads((FIXTURES / "npsauv_xdot.json").read_text())
    v = load_vessel("npsauv")
    np.testing.assert_allclose(v.model.M(), ref["M"], rtol=0, atol=1e-12 * np.abs(ref["M"]).max())
    assert v.body.I_g[0, 1] != 0 and v.body.r_bg[2] == 0.061
    ss = v.model.state_space("SX", actuators=v.actuators, params=("current",))
    X = np.asarray(ref["xdot"])
    scale = np.abs(X[:, :6]).max(axis=0)
    worst = 0.0
    for x, V, beta, xdot in zip(ref["x"], ref["V_c"], ref["beta_c"], X, strict=True):
        x = np.asarray(x)
        ours = np.asarray(
            ss.f(np.r_[x[6:12], x[:6]], np.r_[x[12:16], x[16] / 60], [V, beta])
        ).ravel()
        worst = max(worst, float(np.max(np.abs(ours[6:] - xdot[:6]) / scale)))
        np.testing.assert_allclose(ours[:6], xdot[6:12], rtol=0, atol=1e-12)
    assert worst < 1e-9, worst


@pytest.mark.slow
def test_a_60_s_run_of_the_nps_auv_ii_ends_where_mss_s_does(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:  # fmt: skip
    """rk4.m at 5 ms with the commands equal to the actual inputs (npsauv.m's lags then rest)."""
    ref = json.loads((FIXTURES / "npsauv_xdot.json").read_text())
    f = with_current("npsauv", ref["V_c_60s"], ref["beta_c_60s"], tmp_path / "nps.toml")
    x0 = ref["x0_60s"]
    u = [*x0[12:16], x0[16] / 60]
    argv = ["simulate", "--vessel", str(f), "--T", "60", "--dt", repr(ref["h_60s"]), "--json",
            "--integrator", "rk", "--attitude", "euler", "--nu0", *map(repr, x0[:6]),
            "--eta0", *map(repr, x0[6:12]), "--u", *map(repr, u)]  # fmt: skip
    assert main(argv) == 0
    d = json.loads(capsys.readouterr().out)
    x_ref = np.asarray(ref["x_60s"])
    assert np.abs(np.asarray(d["eta"][:3]) - x_ref[6:9]).max() < 1e-6, (d["eta"], x_ref)
    np.testing.assert_allclose(d["nu"], x_ref[:6], rtol=0, atol=1e-9)
    assert np.linalg.norm(x_ref[6:8]) > 50


def test_npsauv_m_s_rigid_body_terms_differ_from_the_chapter_s_in_heave_and_pitch(tmp_path: Path) -> None:  # fmt: skip
    """rigid_body = "chapter" swaps in C_RB(nu_r) nu_r: the same in surge, sway, roll, yaw."""
    from importlib import resources

    from rbk_sym.io.vessel import parse_vessel

    text = resources.files("rbk_sym").joinpath("vessels", "npsauv.toml").read_text()
    nps = load_vessel("npsauv").model
    chapter = parse_vessel(
        text.replace('form = "npsauv"', 'form = "npsauv"\nrigid_body = "chapter"')
    ).model
    nu = np.array([1.5, 0.1, 0.05, 0.02, 0.03, 0.04])
    a, _ = nps.forces(NUMPY, np.zeros(3), np.eye(3), nu, np.zeros(6))
    b, _ = chapter.forces(NUMPY, np.zeros(3), np.eye(3), nu, np.zeros(6))
    d = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
    assert np.abs(d[[0, 1, 3, 5]]).max() < 1e-9 * np.abs(a).max()
    assert abs(d[2]) > 100 and abs(d[4]) > 10  # N and N m


@pytest.mark.parametrize("name", ["remus100", "npsauv"])
def test_the_auvs_vertical_current_is_mss_w_c(name: str) -> None:
    """remus100.m and npsauv.m in a 3-D current (auv_vertical_current.json, w_c up to 0.25 m/s):
    under ``form = "planar_yaw"`` the third entry of ``velocity_ned`` is MSS's ``w_c`` along body
    z, unrotated. nu_dot to 1e-9 of each component's range, eta_dot to 1e-12."""
    import casadi as ca

    from rbk_sym.backend import backend_for
    from rbk_sym.marine.state_space import current_ned, model_xdot

    ref = json.loads((FIXTURES / "auv_vertical_current.json").read_text())[name]
    v = load_vessel(name)
    assert v.model.current_form == "planar_yaw"
    x, u, c = ca.SX.sym("x", 12), ca.SX.sym("u", v.actuators.n_u), ca.SX.sym("c", 3)
    online = Online(v_c_ned=current_ned(backend_for(c), c[0], c[1], c[2]))
    f = ca.Function(
        "f", [x, u, c], [model_xdot(v.model, x, u, "6dof", "euler", v.actuators, online)]
    )
    X = np.asarray(ref["xdot"])
    scale = np.abs(X[:, :6]).max(axis=0)
    worst = 0.0
    for k, xk in enumerate(np.asarray(ref["x"])):
        ui = ref["ui"][k] if name == "remus100" else xk[12:17]
        ours = np.asarray(f(np.r_[xk[6:12], xk[:6]], np.r_[ui[:-1], ui[-1] / 60],
                            [ref["V_c"][k], ref["beta_c"][k], ref["w_c"][k]])).ravel()  # fmt: skip
        worst = max(worst, float(np.max(np.abs(ours[6:] - X[k, :6]) / scale)))
        np.testing.assert_allclose(ours[:6], X[k, 6:12], rtol=0, atol=1e-12)
    assert max(abs(w) for w in ref["w_c"]) > 0.2
    assert worst < 1e-9, worst


def test_simulate_takes_the_auvs_w_c(capsys: pytest.CaptureFixture[str]) -> None:
    """``simulate --current SPEED DIRECTION_DEG W_C``: REMUS 100 sinks relative to the water
    with a w_c of 0.1 m/s as with the vessel file's velocity_ned[2]."""
    base = ["simulate", "--vessel", "remus100", "--T", "2", "--json", "--u", "0", "0", "20"]
    assert main([*base, "--current", "0.3", "30", "0.1"]) == 0
    with_w = json.loads(capsys.readouterr().out)
    assert main([*base, "--current", "0.3", "30"]) == 0
    without = json.loads(capsys.readouterr().out)
    assert with_w["nu"][2] - without["nu"][2] > 0.01
    assert main([*base, "--current", "0.3"]) == 2
    assert "--current: takes SPEED DIRECTION_DEG [W_C] (got 1 numbers)" in capsys.readouterr().err


def _osv():  # type: ignore[no-untyped-def]
    return json.loads((FIXTURES / "osv_xdot.json").read_text()), load_vessel("osv")


def _osv_shaft(ui: list[float]) -> np.ndarray:
    """osv.m's ``ui = [n1..n4 (rpm), alpha1, alpha2]`` in the vessel's input order, n in rad/s."""
    n = np.asarray(ui[:4]) * 2 * np.pi / 60
    return np.array([n[0], n[1], n[2], ui[4], n[3], ui[5]])


def test_the_osv_is_osv_m_at_200_random_states() -> None:
    """osv.m's x_dot at random states and inputs (no current): the surge blend of
    forceSurgeDamping.m, cross-flow drag, linear restoring, C_RB and C_A, the four thrusters
    given as shaft speeds (``--u-kind shaft``). nu_dot to 1e-9 of each component's range,
    eta_dot to 1e-12; the thrusters' force is thrConfig.m's T(alpha) K u to 1e-9."""
    ref, v = _osv()
    acts = v.actuators
    assert acts.input_names == ("bow_tunnel_1.thrust", "bow_tunnel_2.thrust", "stern_azimuth_1.thrust",
                                "stern_azimuth_1.alpha", "stern_azimuth_2.thrust", "stern_azimuth_2.alpha")  # fmt: skip
    ss = v.model.state_space("SX", actuators=acts)
    X = np.asarray(ref["xdot"])
    scale = np.abs(X[:, :6]).max(axis=0)
    worst = worst_tau = 0.0
    for x, ui, xdot, tau in zip(ref["x"], ref["ui"], X, ref["tau_thr"], strict=True):
        x = np.asarray(x)
        u = acts.inputs_from_shaft(_osv_shaft(ui))
        ours = np.asarray(ss.f(np.r_[x[6:], x[:6]], u)).ravel()
        worst = max(worst, float(np.max(np.abs(ours[6:] - xdot[:6]) / scale)))
        np.testing.assert_allclose(ours[:6], xdot[6:], rtol=0, atol=1e-12)
        t6 = np.asarray(acts.tau(NUMPY, u, x[:6], x[:6])).ravel()
        worst_tau = max(worst_tau, float(np.max(np.abs(t6[[0, 1, 5]] - tau)) / 1.4e6))
        assert np.abs(t6[[2, 3, 4]]).max() == 0
    assert worst < 1e-9 and worst_tau < 1e-12, (worst, worst_tau)
