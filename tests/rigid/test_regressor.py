"""The regressor form against independent references: Pinocchio, the model, the simulator."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
import sympy as sp

from rbk_sym import load_vessel
from rbk_sym.backend import NUMPY
from rbk_sym.identify.physical import CONSTRAINTS, is_consistent, phi_from_pi, pi_from_phi, project
from rbk_sym.marine.kinematics import Rzyx
from rbk_sym.marine.regressor import Structure, craft_from_theta, regressor_full, theta_from_craft
from rbk_sym.rigid.body import RigidBody
from rbk_sym.rigid.random_bodies import random_body, random_nu
from rbk_sym.rigid.regressor import PI_NAMES, body_from_pi, pi_from_body, regressor

pin = pytest.importorskip("pinocchio")

# pi (ours) -> Pinocchio's dynamic parameters [m, h, Ixx, Ixy, Iyy, Ixz, Iyz, Izz] about the
# frame origin, with the tensor's signs (ours are the book's: I_xy = -tensor[0, 1]).
T_PIN = np.zeros((10, 10))
for _row, (_col, _sign) in enumerate(
    [(0, 1), (1, 1), (2, 1), (3, 1), (4, 1), (7, -1), (5, 1), (8, -1), (9, -1), (6, 1)]
):
    T_PIN[_row, _col] = _sign


def _pin_regressor(
    body: RigidBody, nu: np.ndarray, nu_dot: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Pinocchio's joint-torque regressor of one free-flyer body (gravity off) and its parameters."""
    model = pin.Model()
    jid = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "body")
    inertia = pin.Inertia(float(body.m), np.asarray(body.r_bg, float), np.asarray(body.I_g, float))
    model.appendBodyToJoint(jid, inertia, pin.SE3.Identity())
    model.gravity = pin.Motion.Zero()
    Y = pin.computeJointTorqueRegressor(model, model.createData(), pin.neutral(model), nu, nu_dot)
    return np.array(Y), inertia.toDynamicParameters()


def test_regressor_equals_pinocchio_column_by_column(rng: np.random.Generator) -> None:
    for _ in range(200):
        b = random_body(rng)
        nu, nud = random_nu(rng), random_nu(rng)
        Y_pin, dp = _pin_regressor(b, nu, nud)
        pi = np.asarray(pi_from_body(b.m, b.r_bg, b.I_g), dtype=float)
        np.testing.assert_allclose(T_PIN @ pi, dp, rtol=1e-12, atol=1e-9 * np.abs(dp).max())
        np.testing.assert_allclose(regressor(nu, nud), Y_pin @ T_PIN, rtol=1e-12, atol=1e-12)


def test_regressor_times_pi_is_the_model_in_every_backend(rng: np.random.Generator) -> None:
    nu_s, nud_s = ca.SX.sym("nu", 6), ca.SX.sym("nud", 6)
    Y_sx = ca.Function("Y", [nu_s, nud_s], [regressor(nu_s, nud_s)])
    assert not ca.depends_on(regressor(nu_s, nud_s), ca.SX.sym("unused"))
    syms = sp.symbols("u v w p q r"), sp.symbols("ud vd wd pd qd rd")
    Y_sp = sp.lambdify(syms, regressor(sp.Matrix(syms[0]), sp.Matrix(syms[1])), "numpy")
    for _ in range(200):
        b = random_body(rng)
        nu, nud = random_nu(rng), random_nu(rng)
        pi = np.asarray(pi_from_body(b.m, b.r_bg, b.I_g), dtype=float)
        ref = np.asarray(b.M_RB(), float) @ nud + np.asarray(b.C_RB_rbody(nu), float) @ nu
        scale = np.abs(ref).max()
        for Y in (
            regressor(nu, nud),
            np.array(Y_sx(nu, nud)),
            np.array(Y_sp(nu, nud), dtype=float),
        ):
            assert np.abs(Y @ pi - ref).max() <= 1e-12 * scale


def test_regressor_is_free_of_the_parameters() -> None:
    nu, nud = (
        sp.Matrix(sp.symbols("u v w p q r", real=True)),
        sp.Matrix(sp.symbols("ud vd wd pd qd rd", real=True)),
    )
    Y = regressor(nu, nud)
    assert Y.shape == (6, 10) and Y.free_symbols <= set(nu) | set(nud)
    # the first column is the body's acceleration felt by the mass: [nu1' + nu2 x nu1; 0]
    _, v, w, _, q, r = nu
    assert sp.expand(Y[0, 0] - (nud[0] + q * w - r * v)) == 0 and all(
        Y[i, 0] == 0 for i in range(3, 6)
    )


def test_pi_and_body_round_trip_and_reject_bad_parameters(rng: np.random.Generator) -> None:
    for _ in range(100):
        b = random_body(rng)
        b2 = body_from_pi(np.asarray(pi_from_body(b.m, b.r_bg, b.I_g), dtype=float))
        np.testing.assert_allclose(
            b2.to_p(), b.to_p(), rtol=1e-9, atol=1e-9 * np.abs(b.to_p()).max()
        )
    with pytest.raises(ValueError, match="mass"):
        body_from_pi(np.r_[-1.0, np.zeros(3), 1, 1, 1, 0, 0, 0])
    with pytest.raises(ValueError, match="positive definite"):
        body_from_pi(np.r_[1.0, np.zeros(3), 1, 1, -1, 0, 0, 0])


def test_consistent_parametrizations_are_onto_and_exact(rng: np.random.Generator) -> None:
    for _ in range(50):
        b = random_body(rng)
        pi = np.asarray(pi_from_body(b.m, b.r_bg, b.I_g), dtype=float)
        for c in CONSTRAINTS:
            assert is_consistent(pi, c)
            phi = phi_from_pi(pi, c, float(b.m) * 2, 3.0)
            np.testing.assert_allclose(
                pi_from_phi(phi, c, float(b.m) * 2, 3.0),
                pi,
                rtol=1e-9,
                atol=1e-9 * np.abs(pi).max(),
            )
            for _ in range(3):  # every phi gives a consistent body
                assert is_consistent(pi_from_phi(rng.normal(size=10), c, 10.0, 2.0), c, rtol=0)
    # the book's example breaks the triangle inequality: consistent only in the weaker sense
    ex = load_vessel().body
    pi = np.asarray(pi_from_body(ex.m, ex.r_bg, ex.I_g), dtype=float)
    assert is_consistent(pi, "positive") and not is_consistent(pi, "triangle")
    assert is_consistent(project(pi, "triangle"), "triangle")


def test_terms_not_linear_in_parameters_are_refused_by_name() -> None:
    with pytest.raises(ValueError, match="hull_lift_drag: the regressor does not model"):
        Structure.of_craft(load_vessel("remus100").model)


@pytest.mark.parametrize("name", ["otter", "supply", "nmpc_benchmark"])
@pytest.mark.slow
def test_extended_regressor_equals_the_simulated_model(name: str, rng: np.random.Generator) -> None:
    """Y_full theta = M nu_dot + C(nu) nu + D(nu) nu + g(eta), as the simulator computes it."""
    craft = load_vessel(name).model
    st = Structure.of_craft(craft)
    theta = theta_from_craft(craft, st)
    assert len(theta) == st.n_params == len(st.names())
    nb = NUMPY
    for _ in range(100):
        nu, nud = random_nu(rng, 2.0), random_nu(rng, 2.0)
        eta = np.r_[rng.normal(size=3), rng.uniform(-1.0, 1.0, 3)]
        rhs, _ = craft.forces(nb, eta[:3], np.asarray(Rzyx(*eta[3:])), nu, np.zeros(6))
        ref = craft.M() @ nud - rhs
        got = regressor_full(st, nu, nud, eta if st.needs_eta else None) @ theta
        assert np.abs(got - ref).max() <= 1e-12 * np.abs(ref).max()
    # and back: the parameters rebuild the same craft
    theta2 = theta_from_craft(craft_from_theta(st, theta, craft), st)
    np.testing.assert_allclose(theta2, theta, rtol=1e-12, atol=1e-12 * np.abs(theta).max())


def test_structure_names_and_bad_structures() -> None:
    st = Structure(
        added_mass="symmetric", linear_damping="full", quadratic_damping=True, restoring="submerged"
    )
    assert st.n_params == 10 + 21 + 36 + 6 + 4 and st.names()[:10] == PI_NAMES
    assert st.names()[10] == "M_A11" and st.names()[-1] == "Wz_g-Bz_b"
    with pytest.raises(ValueError, match="added_mass"):
        Structure(added_mass="dense")
    with pytest.raises(ValueError, match="restoring"):
        theta_from_craft(
            load_vessel("otter").model,
            Structure(
                added_mass="diagonal",
                linear_damping="diagonal",
                quadratic_damping=True,
                restoring="none",
            ),
        )
