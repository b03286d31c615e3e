"""The chapter's MATLAB outputs, to every printed digit, from the library, MSS aliases and CLI."""

from __future__ import annotations

import numpy as np
import sympy as sp
from support import SEED_CRB_LIN, SEED_CRB_M2C, SEED_CRB_RBODY, SEED_MRB, SEED_NU

from rbk_sym import RigidBody, load_vessel
from rbk_sym.rigid.mss import Hmtrx, Smtrx, m2c, rbody


def test_default_vessel_is_the_chapter_example() -> None:
    v = load_vessel()
    assert v.name == "example"
    np.testing.assert_array_equal(v.body.to_p(), [1000, 10, 0, 1, 1e5, 4e5, 2.5e4, 0, 0, 0])


def test_numpy_reproduces_every_printed_digit() -> None:
    b = load_vessel().body
    # The printed values are integers: the model must hit them to round-off.
    np.testing.assert_allclose(b.M_RB(), SEED_MRB, rtol=0, atol=1e-9)
    np.testing.assert_allclose(b.C_RB_rbody(SEED_NU), SEED_CRB_RBODY, rtol=0, atol=1e-9)
    np.testing.assert_allclose(b.C_RB_lagrangian(SEED_NU), SEED_CRB_M2C, rtol=0, atol=1e-9)
    np.testing.assert_allclose(b.C_RB_lin(1.0), SEED_CRB_LIN, rtol=0, atol=1e-9)


def test_mss_aliases_reproduce_the_listings() -> None:
    r_g = [10, 0, 1]
    S = Smtrx(r_g)
    I_g = 1000 * np.diag([10**2, 20**2, 5**2])
    MRB_listing = np.block([[1000 * np.eye(3), -1000 * S], [1000 * S, I_g - 1000 * S @ S]])
    np.testing.assert_allclose(MRB_listing, SEED_MRB, atol=1e-9)
    MRB, CRB = rbody(1000, 10, 20, 5, SEED_NU[3:], r_g)
    np.testing.assert_allclose(MRB, SEED_MRB, atol=1e-9)
    np.testing.assert_allclose(CRB, SEED_CRB_RBODY, atol=1e-9)
    np.testing.assert_allclose(m2c(SEED_MRB, SEED_NU), SEED_CRB_M2C, atol=1e-9)
    L = np.zeros((6, 6))
    L[1, 5], L[2, 4] = 1, -1
    np.testing.assert_allclose(1.0 * SEED_MRB @ L, SEED_CRB_LIN, atol=1e-9)
    H = Hmtrx(r_g)
    np.testing.assert_allclose(H.T @ np.diag([1000] * 3 + [1e5, 4e5, 2.5e4]) @ H, SEED_MRB)


def test_sympy_reproduces_the_listings_exactly() -> None:
    """Exact rational arithmetic: no rounding anywhere."""
    r = sp.Rational
    b = RigidBody(sp.Integer(1000), sp.Matrix([10, 0, 1]), sp.diag(10**5, 4 * 10**5, 25 * 10**3))
    nu = sp.Matrix([8, r(1, 2), r(1, 10), r(1, 5), r(-3, 10), r(1, 5)])
    assert b.M_RB() == sp.Matrix(SEED_MRB.astype(int))
    assert b.C_RB_rbody(nu) == sp.Matrix(SEED_CRB_RBODY.astype(int))
    assert b.C_RB_lagrangian(nu) == sp.Matrix(SEED_CRB_M2C.astype(int))
    assert b.C_RB_lin(1) == sp.Matrix(SEED_CRB_LIN.astype(int))
    # "they both produce the same product C_RB(nu) nu"
    assert b.C_RB_rbody(nu) @ nu == b.C_RB_lagrangian(nu) @ nu == b.coriolis(nu)


def test_linearized_forces_match_the_printed_fc() -> None:
    """f_c = C*_RB nu = [0, mUr, -mUq, -m yg U q - m zg U r, m xg U q, m xg U r] (3.67)."""
    body, p = RigidBody.symbolic("sympy")
    m, xg, yg, zg = p[0], p[1], p[2], p[3]
    U = sp.Symbol("U", real=True)
    u, v, w, pp, q, rr = sp.symbols("u v w p q r", real=True)
    nu = sp.Matrix([u, v, w, pp, q, rr])
    fc = (body.C_RB_lin(U) @ nu).expand()
    expected = sp.Matrix(
        [
            0,
            m * U * rr,
            -m * U * q,
            -m * yg * U * q - m * zg * U * rr,
            m * xg * U * q,
            m * xg * U * rr,
        ]
    )
    assert sp.simplify(fc - expected) == sp.zeros(6, 1)
