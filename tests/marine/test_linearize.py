"""The vessel's linearized model: exact Jacobians, Fossen's structured form, hand derivations."""

from __future__ import annotations

import numpy as np
import pytest

from rbk_sym import RigidBody, load_vessel
from rbk_sym.io.vessel import SHIPPED_VESSELS
from rbk_sym.marine.craft import MarineCraft
from rbk_sym.marine.linearize import linearize


def _reassembled(L):  # type: ignore[no-untyped-def]
    Mi = np.linalg.inv(L.M)
    n = len(L.K)
    A = np.block([[L.K, L.J0], [-Mi @ L.G, -Mi @ L.N]])
    B = np.vstack([np.zeros((n, L.B.shape[1])), Mi])
    return A, B


@pytest.mark.parametrize("dofs", ["6dof", "4dof", "3dof"])
@pytest.mark.parametrize("name", SHIPPED_VESSELS)
def test_M_N_G_reassemble_A_and_B(name: str, dofs: str) -> None:
    for U in (0.0, 0.7, 3.0, -1.5):
        L = linearize(load_vessel(name).model, U, dofs)
        A, B = _reassembled(L)
        np.testing.assert_allclose(A, L.A, rtol=0, atol=1e-10 * max(1.0, np.abs(L.A).max()))
        np.testing.assert_allclose(B, L.B, rtol=0, atol=1e-12 * np.abs(L.B).max())


@pytest.mark.parametrize("name", SHIPPED_VESSELS)
def test_A_B_match_finite_differences_of_x_dot_and_hold_the_trim(name: str, rng: np.random.Generator) -> None:  # fmt: skip
    craft = load_vessel(name).model
    # remus100.m's lift holds for forward speed: astern, its angle of attack wraps at +-pi
    # across w = 0 and x_dot is discontinuous there (finite differences see the jump)
    lo = 0.2 if craft.lift_drag is not None else -2.0
    for U in rng.uniform(lo, 4.0, 3):
        L = linearize(craft, float(U))
        f = lambda x, u: np.asarray(craft.xdot(x, u), dtype=float)  # noqa: E731
        assert np.abs(f(L.x0, L.u0)[6:]).max() <= 1e-9 * max(1.0, abs(U))  # nu_dot = 0 at trim
        h = 1e-6
        fdA = np.column_stack(
            [(f(L.x0 + h * e, L.u0) - f(L.x0 - h * e, L.u0)) / (2 * h) for e in np.eye(12)]
        )
        fdB = np.column_stack(
            [
                (f(L.x0, L.u0 + h * e * 1e3) - f(L.x0, L.u0 - h * e * 1e3)) / (2e3 * h)
                for e in np.eye(6)
            ]
        )
        scale = max(1.0, np.abs(L.A).max())
        np.testing.assert_allclose(L.A, fdA, rtol=0, atol=1e-6 * scale)
        np.testing.assert_allclose(L.B, fdB, rtol=0, atol=1e-6 * np.abs(L.B).max())


def test_a_diagonal_vessel_by_hand() -> None:
    m, Ig, a, d, dq = (
        50.0,
        [4.0, 6.0, 8.0],
        np.array([5.0, 30.0, 40.0, 1.0, 2.0, 3.0]),
        np.array([10.0, 20, 30, 4, 5, 6]),
        np.array([7.0, 0, 0, 0, 0, 0]),
    )
    body = RigidBody.from_inertia(m, [0, 0, 0], np.diag(Ig).tolist())
    craft = MarineCraft(body=body, M_A=np.diag(a), D=np.diag(d), d_quad=dq)
    U = 2.0
    L = linearize(craft, U)
    np.testing.assert_allclose(L.M, np.diag([m, m, m, *Ig]) + np.diag(a), rtol=1e-15)
    E = np.zeros((6, 6))
    # Theorem 3.2 with diagonal M_RB and M_A, linearized about u = U (C nu = [w x h1; v x h1 + w x h2])
    E[1, 5], E[2, 4] = m + a[0], -(m + a[0])
    E[4, 2], E[5, 1] = a[0] - a[2], a[1] - a[0]
    N = np.diag(d) + U * E
    N[0, 0] += 2 * dq[0] * abs(U)  # d(dq |u| u)/du = 2 dq |u|
    np.testing.assert_allclose(L.N, N, rtol=1e-13, atol=1e-12)
    np.testing.assert_allclose(L.G, np.zeros((6, 6)), atol=1e-14)
    K = np.zeros((6, 6))
    K[1, 5], K[2, 4] = U, -U  # y_dot = U psi, z_dot = -U theta
    np.testing.assert_allclose(L.K, K, atol=1e-15)
    np.testing.assert_allclose(L.J0, np.eye(6), atol=1e-15)
    np.testing.assert_allclose(L.u0, [d[0] * U + dq[0] * U * abs(U), 0, 0, 0, 0, 0], atol=1e-12)


def test_the_json_entry_and_the_zero_order_hold() -> None:
    L = linearize(load_vessel("otter").model, 1.0)
    j = L.to_json(0.1)
    assert {"U", "states", "inputs", "x0", "u0", "A", "B", "A_d", "B_d", "M", "N", "G"} <= set(j)
    Ad, Bd = L.discretize(0.1)
    np.testing.assert_allclose(np.array(j["A_d"]), Ad)
    # ZOH against a fine Euler sum of e^{A t} B
    n = 2000
    h = 0.1 / n
    S, E = np.zeros_like(L.B), np.eye(12)
    for _ in range(n):
        S += E @ L.B * h
        E = E @ (np.eye(12) + L.A * h)
    np.testing.assert_allclose(Bd, S, rtol=0, atol=1e-3 * np.abs(Bd).max())


def test_bad_settings_are_refused() -> None:
    craft = load_vessel().model
    with pytest.raises(ValueError, match="dofs: must be one of"):
        linearize(craft, 1.0, "5dof")
    with pytest.raises(ValueError, match="U: must be finite"):
        linearize(craft, float("inf"))
