"""The flow-dependent force models: curves, hull lift and drag, the damping fade, fins, screws.

Hand values from the formulas of their docstrings, the Hoerner value MSS computed (stored in
``tests/fixtures/mss/otter_xdot.json``), and finite Jacobians at rest.
"""

from __future__ import annotations

import json
import re
from importlib import resources
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rbk_sym.backend import NUMPY, backend_for
from rbk_sym.cli import main
from rbk_sym.io.vessel import load_vessel
from rbk_sym.marine.control_surfaces import Fin, Screw
from rbk_sym.marine.curves import CYLINDER_CD, HOERNER, cylinder_cd, hoerner, interp1, kappa
from rbk_sym.marine.hull import DampingFade, LiftDrag

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures" / "mss"


def test_hoerner_is_mss_s_at_the_otter_s_pontoon() -> None:
    ref = json.loads((FIXTURES / "otter_xdot.json").read_text())
    assert hoerner(0.25, ref["draft"]) == pytest.approx(ref["cd_hoerner"], rel=1e-15)
    assert hoerner(0.1, 100.0) == HOERNER[0][1] and hoerner(100.0, 0.1) == HOERNER[-1][1]


@settings(max_examples=60, deadline=None)
@given(st.floats(-1e5, 6e6, allow_nan=False))
def test_interp1_is_numpy_s_interp_in_numpy_and_casadi(x: float) -> None:
    xs, ys = np.asarray(CYLINDER_CD).T
    want = np.interp(x, xs, ys)
    assert interp1(NUMPY, x, CYLINDER_CD) == pytest.approx(want, rel=1e-13, abs=1e-13)
    s = ca.SX.sym("s")
    f = ca.Function("f", [s], [interp1(backend_for(s), s, CYLINDER_CD)])
    assert float(f(x)) == pytest.approx(want, rel=1e-13, abs=1e-13)


def test_the_cylinder_coefficient_switches_at_the_critical_reynolds_number() -> None:
    L, D = 1.6, 0.19
    k_sub, k_sup = kappa(L / D)
    assert (k_sub, k_sup) == pytest.approx(
        (0.62 + 0.06 * (L / D - 5) / 5, 0.80 + 0.02 * (L / D - 5) / 5)
    )
    U = 2e5 * 1e-6 / L  # Re = U L / 1e-6
    below, above = (float(cylinder_cd(NUMPY, u, L, D)) for u in (U * (1 - 1e-9), U))
    assert below == pytest.approx(np.interp(2e5, *np.asarray(CYLINDER_CD).T) * k_sub, rel=1e-8)
    assert above == pytest.approx(np.interp(2e5, *np.asarray(CYLINDER_CD).T) * k_sup, rel=1e-8)


def test_lift_and_drag_by_hand() -> None:
    ld = LiftDrag(span=0.19, area=0.2128, cd0=0.057, oswald=0.3, rho=1026.0)
    AR = 0.19**2 / 0.2128
    cla = np.pi * AR / (1 + np.sqrt(1 + (AR / 2) ** 2))
    u, w = 1.5, 0.1
    a = np.arctan2(w, u)
    q = 0.5 * 1026.0 * (u * u + w * w) * 0.2128
    FD, FL = q * (0.057 + (cla * a) ** 2 / (np.pi * 0.3 * AR)), q * cla * a
    f = np.asarray(ld.force(NUMPY, [u, 0, w, 0, 0, 0]), dtype=float)
    np.testing.assert_allclose(f, [-np.cos(a) * FD + np.sin(a) * FL, 0, -np.sin(a) * FD - np.cos(a) * FL, 0, 0, 0])  # fmt: skip
    assert f[0] < 0 and f[2] < 0  # drag against the motion, lift against the heave
    x = ca.SX.sym("x", 6)
    J = ca.Function("J", [x], [ca.jacobian(ld.force(backend_for(x), x), x)])
    assert np.all(np.isfinite(np.asarray(J(np.zeros(6))))), "a NaN in the Jacobian at rest"


@pytest.mark.parametrize("speed", ["horizontal", "mss_remus100"])
def test_the_fade_is_one_at_rest_and_vanishes_at_speed(speed: str) -> None:
    fade = DampingFade(3.0, speed)  # type: ignore[arg-type]
    assert float(fade.factor(NUMPY, [0, 0, 0, 0, 0, 0])) == 1.0
    U = 2.0 if speed == "horizontal" else np.sqrt(2.0)
    assert float(fade.factor(NUMPY, [2.0, 0, 0, 0, 0, 0])) == pytest.approx(np.exp(-3 * U))
    x = ca.SX.sym("x", 6)
    J = ca.Function("J", [x], [ca.jacobian(fade.factor(backend_for(x), x), x)])
    assert np.all(np.isfinite(np.asarray(J(np.zeros(6)))))


def test_a_rudder_and_a_stern_plane_by_hand() -> None:
    rudder = Fin(0.0133, 0.5, "vertical", 1026.0)
    u, v, d = 1.5, 0.2, 0.1
    k = -0.5 * 1026.0 * (u * u + v * v) * 0.0133 * 0.5
    np.testing.assert_allclose(np.asarray(rudder.force(NUMPY, d, [u, v, 0.3, 0, 0, 0]), dtype=float), [k * d * d, k * d, 0])  # fmt: skip
    plane = Fin(0.0133, 0.7, "horizontal", 1026.0)
    k = -0.5 * 1026.0 * (u * u + 0.3**2) * 0.0133 * 0.7
    np.testing.assert_allclose(np.asarray(plane.force(NUMPY, d, [u, v, 0.3, 0, 0, 0]), dtype=float), [k * d * d, 0, k * d])  # fmt: skip


def test_remus100_s_fins_turn_and_pitch_it_as_mss_says() -> None:
    """A positive rudder angle: Y < 0, N = x_r Y > 0 (x_r < 0); a positive stern plane: Z < 0,
    M = -x_s Z < 0 (remus100.m, 2024-06-23)."""
    acts = load_vessel("remus100").actuators
    assert acts is not None
    nu = np.array([1.5, 0, 0, 0, 0, 0])
    tau = np.asarray(acts.tau(NUMPY, [0.1, 0, 0], nu), dtype=float)
    assert tau[1] < 0 and tau[5] > 0
    tau = np.asarray(acts.tau(NUMPY, [0, 0.1, 0], nu), dtype=float)
    assert tau[2] < 0 and tau[4] < 0
    with pytest.raises(ValueError, match="nu: the fins"):
        acts.tau(NUMPY, [0, 0, 0])
    with pytest.raises(ValueError, match="thrusters only"):
        acts.T()


def test_the_screw_by_hand_forward_and_astern() -> None:
    s = Screw(
        diameter=0.14,
        kt=(0.4566, 0.1798),
        kq=(0.07, 0.0312),
        j_max=0.6632,
        wake_fraction=0.056,
        thrust_deduction=0.1,
        torque_scale=0.1,
        rho=1026.0,
    )
    n, U = 20.0, 1.5
    Va = 0.944 * U
    T = 1026.0 * 0.14**4 * (0.4566 * n * n + (0.1798 - 0.4566) / 0.6632 * Va / 0.14 * n)
    Q = 1026.0 * 0.14**5 * (0.07 * n * n + (0.0312 - 0.07) / 0.6632 * Va / 0.14 * n)
    X, K = s.force(NUMPY, n, [U, 0, 0, 0, 0, 0])
    assert (X, K) == pytest.approx((0.9 * T, 0.1 * Q), rel=1e-14)
    X, _ = s.force(NUMPY, -n, [U, 0, 0, 0, 0, 0])
    assert X == pytest.approx(-0.9 * 1026.0 * 0.14**4 * 0.4566 * n * n, rel=1e-14)
    assert s.force(NUMPY, 0.0, [U, 0, 0, 0, 0, 0]) == (0.0, 0.0)


def test_remus100_s_model_and_jacobians_are_finite_at_rest() -> None:
    v = load_vessel("remus100")
    ss = v.model.state_space("SX", actuators=v.actuators)
    A, B = (np.asarray(M) for M in ss.jac(np.zeros(12), np.zeros(3)))
    assert np.all(np.isfinite(A)) and np.all(np.isfinite(B))
    assert np.allclose(np.asarray(ss.f(np.zeros(12), np.zeros(3))), 0)


def _refused(vessel: str, edit: tuple[str, str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> str:  # fmt: skip
    """The shipped ``vessel``'s file with ``edit``: ``show`` exits 2 with one line matching ``message``."""
    text = resources.files("rbk_sym").joinpath("vessels", f"{vessel}.toml").read_text()
    f = tmp_path / "bad.toml"
    f.write_text(text.replace(*edit, 1))
    assert main(["show", "--vessel", str(f)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and re.search(message, err[0]), err
    return text


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (("area = 0.0133", "area = -0.0133"), r"actuators.rudder.area: must be a number in \[1e-8, 1e8\] m\^2 \(got -0.0133\)"),
        (('plane = "vertical"', 'plane = "sideways"'), r"actuators.rudder.plane: must be"),
        (("delta_max_deg = 20.0", "delta_max = 20.0"), r"actuators\[0\].delta_max: unknown key"),
        (("kt = [0.4566, 0.1798]", ""), r"actuators.propeller.kt: missing required key"),
        (("wake_fraction = 0.056", "wake_fraction = 1.5"), r"actuators.propeller.wake_fraction: must be a number in \[0, 1\) \(got 1.5\)"),
        (("cd0 = 0.05703920106809604", "cd0 = -1.0"), r"hull_lift_drag.cd0: must be a number in \(0, 10\] \(got -1.0\)"),
        (('fade_speed = "mss_remus100"', 'fade_speed = "fast"'), r"damping.fade_speed: must be one of"),
        (("coriolis_zero = [[5, 3]", "coriolis_zero = [[7, 3]"), r"added_mass.coriolis_zero\[0\]\[0\]: must be a number in \[1, 6\] \(got 7\)"),
        (('form = "planar_yaw"', 'form = "sideways"'), r"current.form: must be one of"),
    ],
)  # fmt: skip
def test_a_bad_force_model_exits_2_naming_the_field(edit: tuple[str, str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    assert _refused("remus100", edit, message, tmp_path, capsys).count(edit[0]) >= 1


def test_u_and_tau_together_or_without_actuators_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["show", "--vessel", "remus100", "--u", "0", "0", "0", "--tau", *["1"] * 6]) == 2
    assert "not both" in capsys.readouterr().err
    assert main(["show", "--vessel", "example", "--u", "1"]) == 2
    assert "no [[actuators]]" in capsys.readouterr().err
    assert main(["show", "--vessel", "remus100", "--u", "0", "0"]) == 2
    assert "must be 3 numbers" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (("surge_blend = [-55362.002362844476, -18131.219429920726]", "surge_blend = [55362.0, -18131.2]"), r"damping.surge_blend\[0\]: must be a number in \[-1e18, 0\] kg/s, kg/m \(got 55362.0\)"),
        (("surge_blend = [-55362.002362844476, -18131.219429920726]", "surge_blend = [-55362.0]"), r"damping.surge_blend"),
        (("linear = [[0.0, ", "linear = [[1000.0, "), r"damping.surge_blend: the blend is the surge damping; linear\[0\]\[0\] must be 0"),
        (("surge_blend = [-55362.002362844476, -18131.219429920726]", "surge_crossover = 2.0"), r"damping.surge_crossover: only with surge_blend"),
        (("surge_blend = [-55362.002362844476, -18131.219429920726]", "surge_blend = [-55362.0, -18131.2]\nsurge_crossover = 0.0"), r"damping.surge_crossover: must be a number in \(0, 100\]"),
    ],
)  # fmt: skip
def test_a_bad_surge_blend_exits_2_naming_the_field(edit: tuple[str, str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    assert _refused("osv", edit, message, tmp_path, capsys).count(edit[0]) == 1


def test_the_surge_blend_by_hand() -> None:
    """MSS forceSurgeDamping.m: linear at rest, quadratic at speed, sigma = 1 - tanh(u / 2)."""
    from rbk_sym.marine.hull import SurgeBlend

    s = SurgeBlend(-55362.0, -18131.2)
    for u in (-1.0, 0.0, 0.3, 2.0, 7.7):
        sigma = 1 - np.tanh(u / 2)
        want = sigma * -55362.0 * u + (1 - sigma) * -18131.2 * abs(u) * u
        got = float(np.asarray(s.force(NUMPY, np.array([u, 0, 0, 0, 0, 0])))[0])
        assert got == pytest.approx(want, rel=1e-15, abs=1e-12)
    assert float(np.asarray(s.force(NUMPY, np.r_[7.7, 0, 0, 0, 0, 0]))[0]) == pytest.approx(
        -1.07e6, rel=0.02
    )
