"""Strip-theory cross-flow drag and a payload's weight on the springs (the Otter's, MSS otter.m)."""

from __future__ import annotations

import numpy as np
import pytest

from rbk_sym.backend import NUMPY
from rbk_sym.io.vessel import load_vessel, parse_vessel
from rbk_sym.io.writer import vessel_toml
from rbk_sym.marine.crossflow import CrossFlow
from rbk_sym.marine.kinematics import Rzyx

CF = CrossFlow(length=2.0, draft=0.2, cd=1.1, rho=1000.0, strips=20)


def test_pure_sway_and_pure_heave_by_hand() -> None:
    k = 0.5 * 1000.0 * 0.2 * 1.1 * 0.1  # per station: rho T C_d dx / 2
    f = np.asarray(CF.force(NUMPY, [0, 0.7, 0, 0, 0, 0]), dtype=float).ravel()
    np.testing.assert_allclose(f, [0, -21 * k * 0.49, 0, 0, 0, 0], atol=1e-12)  # 21 stations
    f = np.asarray(CF.force(NUMPY, [0, 0, -0.3, 0, 0, 0]), dtype=float).ravel()
    np.testing.assert_allclose(f, [0, 0, 21 * k * 0.09, 0, 0, 0], atol=1e-12)


def test_a_yaw_rate_gives_a_yaw_moment_and_no_sway_force() -> None:
    r = 0.4
    xs = np.linspace(-1.0, 1.0, 21)
    k = 0.5 * 1000.0 * 0.2 * 1.1 * 0.1
    f = np.asarray(CF.force(NUMPY, [0, 0, 0, 0, 0, r]), dtype=float).ravel()
    assert abs(f[1]) < 1e-12
    assert f[5] == pytest.approx(-k * np.sum(xs * np.abs(xs * r) * xs * r), rel=1e-12)
    assert f[5] < 0  # it damps the turn


def test_heave_and_pitch_damp_a_pitch_rate_as_mss_sums_them() -> None:
    """q > 0 lifts the bow: the drag pitches it back (M < 0). MSS's written form, w + x q with
    +x dZ, gives the same sums over its symmetric stations."""
    q, w = 0.5, 0.3
    f = np.asarray(CF.force(NUMPY, [0, 0, 0, 0, q, 0]), dtype=float).ravel()
    assert f[4] < 0
    xs = -1.0 + 0.1 * np.arange(21)
    k = 0.5 * 1000.0 * 0.2 * 1.1 * 0.1
    U = np.abs(w + xs * q) * (w + xs * q)
    f = np.asarray(CF.force(NUMPY, [0, 0, w, 0, q, 0]), dtype=float).ravel()
    assert f[2] == pytest.approx(-k * U.sum(), rel=1e-12)
    assert f[4] == pytest.approx(-k * (xs * U).sum(), rel=1e-12)


@pytest.mark.parametrize("variant", [{}, {"integral": "exact", "diameter": 0.3}])
def test_the_otters_payload_weight_and_drag_survive_a_round_trip_through_a_file(variant: dict) -> None:  # type: ignore[type-arg]  # fmt: skip
    from dataclasses import replace

    otter = load_vessel("otter")
    assert otter.model.crossflow is not None
    otter = replace(
        otter, craft=replace(otter.model, crossflow=replace(otter.model.crossflow, **variant))
    )
    again = parse_vessel(vessel_toml(otter.name, otter.model))
    assert again.model.crossflow == otter.model.crossflow
    assert again.model.kinematics == otter.model.kinematics == "trim_shifted"
    eta = np.r_[0.1, -0.2, 0.03, 0.05, -0.04, 0.3]
    nu = np.r_[1.0, 0.2, -0.1, 0.05, 0.02, 0.1]
    R = np.asarray(Rzyx(*eta[3:]), dtype=float)
    a, _ = otter.model.forces(NUMPY, eta[:3], R, nu, np.zeros(6))
    b, _ = again.model.forces(NUMPY, eta[:3], R, nu, np.zeros(6))
    np.testing.assert_allclose(np.asarray(b, float), np.asarray(a, float), rtol=1e-12, atol=1e-12)


BASE = 'name = "v"\n[rigid_body]\nmass = 80.0\nr_bg = [0.0, 0.0, 0.0]\nradii_of_gyration = [0.4, 0.5, 0.5]\n'


@pytest.mark.parametrize(
    ("section", "message"),
    [
        ("[crossflow_drag]\nlength = 2.0\ndraft = 0.2\n", "crossflow_drag.cd: missing"),
        ("[crossflow_drag]\nlength = 2.0\ndraft = -0.2\ncd = 1.0\n", r"crossflow_drag.draft: must be a number in \[1e-4, 1e4\] m \(got -0.2\)"),
        ("[crossflow_drag]\nlength = 2.0\ndraft = 0.2\ncd = 1.0\nstrips = 0\n", r"crossflow_drag.strips: must be a number in \[1, 10000\] \(got 0\)"),
        ("[crossflow_drag]\nlength = 2.0\ndraft = 0.2\ncd = 1.0\nbeam = 1\n", "crossflow_drag.beam: not with cd"),
        ("[crossflow_drag]\nlength = 2.0\ndraft = 0.2\ncd = 1.0\nspan = 1\n", "crossflow_drag.span: unknown key"),
        ("[crossflow_drag]\nlength = 2.0\nbeam = 0.25\n", "crossflow_drag.draft: missing required key"),
        ("[crossflow_drag]\nlength = 2.0\ndraft = 0.2\ncd = 1.0\nintegral = \"simpson\"\n", "crossflow_drag.integral: must be"),
        ('[restoring]\nkind = "linear"\nG = ' + str(np.eye(6).tolist()) + "\npayload_mass = 25.0\n", "restoring.payload_mass: give payload_mass and payload_position"),
        ('[restoring]\nkind = "linear"\nG = ' + str(np.eye(6).tolist()) + "\npayload_mass = -1.0\npayload_position = [0, 0, 0]\n", r"restoring.payload_mass: must be a number in \(0, 1e10\] kg \(got -1.0\)"),
        ('[model]\nkinematics = "shifted"\n', 'model.kinematics: must be "exact" or "trim_shifted"'),
        ('[model]\nkinematics = "trim_shifted"\n', 'model.kinematics: "trim_shifted" needs \\[restoring\\] with payload_mass'),
        ('[restoring]\nkind = "linear"\nG = ' + str(np.eye(6).tolist()) + '\n[model]\nkinematics = "trim_shifted"\n', "model.kinematics: .trim_shifted. needs"),
        ('[restoring]\nkind = "linear"\nG = ' + str(np.diag([0, 0, 1.0, 0, 1, 0]).tolist()) + '\npayload_mass = 1.0\npayload_position = [0, 0, 0]\n[model]\nkinematics = "trim_shifted"\n', "model.kinematics: .trim_shifted. needs heave, roll and pitch springs"),
    ],
)  # fmt: skip
def test_bad_sections_name_the_field(section: str, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        parse_vessel(BASE + section, "v.toml")


@pytest.mark.parametrize("heave_pitch", [True, False])
def test_the_exact_integral_is_the_limit_of_the_strip_sum(heave_pitch: bool, rng: np.random.Generator) -> None:  # fmt: skip
    """Against numpy's trapezoid rule on 200001 points of the same integrands, with and
    without a sign change of the cross-flow along the hull."""
    ex = CrossFlow(
        length=2.0, draft=0.2, cd=1.1, rho=1000.0, integral="exact", heave_pitch=heave_pitch
    )
    xs = np.linspace(-1.0, 1.0, 200001)
    k = 0.5 * 1000.0 * 0.2 * 1.1
    for j in range(60):
        nu = rng.uniform(-1, 1, 6) * [0, 1, 1, 0, 1, 1]
        nu[1] *= 0.01 if j % 3 == 0 else 1.0  # the sway flow changes sign along the hull
        a, c = nu[1] + xs * nu[5], nu[2] - xs * nu[4]
        Y, N = -k * np.trapezoid(a * np.abs(a), xs), -k * np.trapezoid(xs * a * np.abs(a), xs)
        Z, M = -k * np.trapezoid(c * np.abs(c), xs), k * np.trapezoid(xs * c * np.abs(c), xs)
        want = np.array([0, Y, Z, 0, M, N]) * (
            [1, 1, 1, 1, 1, 1] if heave_pitch else [1, 1, 0, 1, 0, 1]
        )
        got = np.asarray(ex.force(NUMPY, nu), dtype=float).ravel()
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-9 * max(1.0, np.abs(want).max()))


def test_the_exact_integral_has_finite_jacobians_everywhere() -> None:
    import casadi as ca

    from rbk_sym.backend import backend_for

    ex = CrossFlow(length=2.0, draft=0.2, cd=1.1, integral="exact")
    x = ca.SX.sym("x", 6)
    J = ca.Function("J", [x], [ca.jacobian(ex.force(backend_for(x), x), x)])
    for nu in (
        [0, 0, 0, 0, 0, 0],
        [0, 0.5, 0, 0, 0, 0],
        [0, 0, 0, 0, 0, 0.3],
        [0, 0.1, 0.2, 0, 0.1, 0.1],
    ):
        assert np.all(np.isfinite(np.asarray(J(nu)))), nu
