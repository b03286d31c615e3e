"""The chapter's properties against independent references: Pinocchio, numpy, hand values."""

from __future__ import annotations

import numpy as np
import pytest

from rbk_sym import (
    C_lagrangian,
    C_lagrangian_3dof,
    H,
    H_inv,
    I_b_expanded,
    I_b_outer,
    L_matrix,
    M_RB_property31,
    S,
)
from rbk_sym.backend import NUMPY
from rbk_sym.rigid.mss import m2c
from rbk_sym.rigid.random_bodies import random_body, random_nu

pin = pytest.importorskip("pinocchio")

N = 300


def test_S_is_the_cross_product_and_H_inverse(rng: np.random.Generator) -> None:
    for _ in range(50):
        a, b = rng.normal(size=3), rng.normal(size=3)
        np.testing.assert_allclose(S(a) @ b, np.cross(a, b), rtol=1e-14, atol=1e-14)
        np.testing.assert_array_equal(S(a), -S(a).T)
        np.testing.assert_allclose(H(a) @ H_inv(a), np.eye(6), atol=1e-14)


def test_pinocchio_spatial_inertia_and_bias_force(rng: np.random.Generator) -> None:
    """Pinocchio: I.matrix() is M_RB at the CO, and v x* (I v) is C_RB(nu) nu."""
    for _ in range(N):
        body = random_body(rng)
        nu = random_nu(rng)
        inertia = pin.Inertia(body.m, body.r_bg, body.I_g)
        M_pin = inertia.matrix()
        scale = np.abs(M_pin).max()
        np.testing.assert_allclose(body.M_RB(), M_pin, rtol=0, atol=1e-12 * scale)
        np.testing.assert_allclose(
            M_RB_property31(body.m, body.r_bg, body.I_g), M_pin, atol=1e-12 * scale
        )
        v = pin.Motion(nu)
        f_pin = v.cross(inertia * v).vector
        fs = np.abs(f_pin).max()
        for C in (body.C_RB_rbody(nu), body.C_RB_co(nu), body.C_RB_lagrangian(nu)):
            np.testing.assert_allclose(C @ nu, f_pin, rtol=0, atol=1e-11 * fs)
        np.testing.assert_allclose(body.coriolis(nu), f_pin, rtol=0, atol=1e-11 * fs)


def test_parametrizations_skew_differ_and_agree(rng: np.random.Generator) -> None:
    for _ in range(N):
        body = random_body(rng)
        nu = random_nu(rng)
        Cs = [body.C_RB_rbody(nu), body.C_RB_co(nu), body.C_RB_lagrangian(nu)]
        scale = max(np.abs(C).max() for C in Cs)
        for C in Cs:
            np.testing.assert_allclose(C, -C.T, rtol=0, atol=1e-13 * scale)
            assert abs(nu @ C @ nu) <= 1e-12 * scale * (nu @ nu)
        # As matrices they differ; the difference of rbody and (3.63) is m |r|^2 S(nu2) in C22.
        r = body.r_bg
        D = Cs[1] - Cs[0]
        np.testing.assert_allclose(D[3:, 3:], -body.m * (r @ r) * S(nu[3:]), atol=1e-11 * scale)
        np.testing.assert_allclose(D[:3, :], 0, atol=1e-12 * scale)
        assert np.abs(Cs[2] - Cs[0]).max() > 1e-3 * scale
        # C_RB(nu) nu is the same for all.
        for C in Cs[1:]:
            np.testing.assert_allclose(C @ nu, Cs[0] @ nu, rtol=0, atol=1e-12 * scale * 10)


def test_parallel_axis_forms_and_mass_matrix(rng: np.random.Generator) -> None:
    for _ in range(N):
        body = random_body(rng)
        Ib = body.I_b()
        s = np.abs(Ib).max()
        np.testing.assert_allclose(I_b_outer(body.m, body.r_bg, body.I_g), Ib, atol=1e-13 * s)
        np.testing.assert_allclose(I_b_expanded(body.m, body.r_bg, body.I_g), Ib, atol=1e-13 * s)
        M = body.M_RB()
        np.testing.assert_allclose(M, M.T, rtol=0, atol=1e-14 * np.abs(M).max())
        assert np.linalg.eigvalsh(M)[0] > 0
        np.testing.assert_allclose(body.M_RB_inv() @ M, np.eye(6), atol=1e-8)


def test_forward_dynamics_inverts_inverse_dynamics(rng: np.random.Generator) -> None:
    for _ in range(N):
        body = random_body(rng)
        nu, nud = random_nu(rng), random_nu(rng)
        tau = body.tau_RB(nu, nud)
        np.testing.assert_allclose(body.nudot(nu, tau), nud, rtol=1e-7, atol=1e-7)
        np.testing.assert_allclose(
            body.nudot(nu, tau),
            np.linalg.solve(body.M_RB(), tau - body.C_RB_co(nu) @ nu),
            atol=1e-7,
        )


def test_linear_model_is_minus_LU(rng: np.random.Generator) -> None:
    """Hand derivation: A = -M^-1 M L U = -L U for the bare rigid body."""
    L = L_matrix(NUMPY)
    for _ in range(50):
        body = random_body(rng)
        U = float(rng.uniform(0.0, 10.0))
        A, B = body.linss(U)
        np.testing.assert_allclose(A, -L * U, atol=1e-9 * max(U, 1))
        np.testing.assert_allclose(B @ body.M_RB(), np.eye(6), atol=1e-8)
        Cl = body.C_RB_lin(U)
        assert U == 0 or np.abs(Cl + Cl.T).max() > 0  # not skew-symmetric


def test_jacobian_of_coriolis_at_nu0_is_C_lin(rng: np.random.Generator) -> None:
    for _ in range(30):
        body = random_body(rng)
        U = float(rng.uniform(0.5, 5.0))
        nu0 = np.array([U, 0, 0, 0, 0, 0.0])
        h = 1e-5
        J = np.column_stack(
            [(body.coriolis(nu0 + h * e) - body.coriolis(nu0 - h * e)) / (2 * h) for e in np.eye(6)]
        )
        np.testing.assert_allclose(J, body.C_RB_lin(U), rtol=1e-6, atol=1e-6 * np.abs(J).max())


def test_theorem32_for_any_symmetric_M_and_m2c_symmetrizes(rng: np.random.Generator) -> None:
    for _ in range(50):
        X = rng.normal(size=(6, 6))
        M = X @ X.T + 6 * np.eye(6)
        nu = random_nu(rng)
        C = C_lagrangian(M, nu)
        np.testing.assert_allclose(C, -C.T, atol=1e-12)
        Ns = X - X.T  # skew part must not matter
        np.testing.assert_allclose(m2c(M + Ns, nu), C, atol=1e-12)


def test_three_dof_case(rng: np.random.Generator) -> None:
    for _ in range(50):
        M3 = np.diag(rng.uniform(1, 10, 3))
        M3[1, 2] = M3[2, 1] = rng.normal()
        nu3 = rng.normal(size=3)
        # MSS's 3-DOF branch equals the restriction of Theorem 3.2 when M12 = M13 = 0.
        np.testing.assert_allclose(C_lagrangian_3dof(M3, nu3), m2c(M3, nu3), atol=1e-12)
        M3[0, 1] = M3[1, 0] = 0.3
        C = C_lagrangian_3dof(M3, nu3)
        np.testing.assert_allclose(C, -C.T, atol=1e-12)
        # Consistent with the 6-DOF C restricted to the horizontal plane:
        M6 = np.eye(6)
        idx = [0, 1, 5]
        M6[np.ix_(idx, idx)] = M3
        nu6 = np.zeros(6)
        nu6[idx] = nu3
        np.testing.assert_allclose(C @ nu3, (C_lagrangian(M6, nu6) @ nu6)[idx], atol=1e-12)
