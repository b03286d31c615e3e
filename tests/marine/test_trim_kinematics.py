"""MSS ``otter.m``'s kinematics ``eta_dot = J(eta - eta_0) nu`` (``[model] kinematics``).

``eta_0 = [0, 0, G_35^-1 g_0(3:5), 0]`` is the trim the payload's weight holds the springs at.
otter.m's own values are in ``test_mss_fixtures.py``; here the rule itself, by hand, and the
quaternion model that must move the same way.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from rbk_sym.backend import NUMPY
from rbk_sym.io.vessel import load_vessel
from rbk_sym.marine.kinematics import J_euler, Rzyx, Tzyx, Tzyx_inv, euler_to_quat
from rbk_sym.marine.restoring import Surface


def _otter():  # type: ignore[no-untyped-def]
    return load_vessel("otter").model


def test_the_trim_balances_the_payload_by_hand() -> None:
    """At level attitude: G_35 eta_0(3:5) = [m g, -m g y_p, m g x_p] (NED, z down)."""
    craft = _otter()
    rs = craft.restoring
    assert isinstance(rs, Surface) and rs.payload is not None
    m, r_p = rs.payload
    e0 = np.asarray(rs.trim(NUMPY, np.eye(3)), dtype=float).ravel()
    want = m * rs.g * np.array([1.0, r_p[1], -r_p[0]])  # S(r_p) [0, 0, 1] = [y_p, -x_p, 0]
    np.testing.assert_allclose(rs.G[2:5, 2:5] @ e0[2:5], want, rtol=1e-13)
    assert e0[[0, 1, 5]].tolist() == [0, 0, 0]
    assert e0[2] > 0 and e0[4] < 0  # it sinks, and the payload ahead of the CF trims it by the bow
    # at rest in the trim the springs balance the payload: no restoring force is left
    g = np.asarray(rs.force(NUMPY, e0, np.eye(3)), dtype=float).ravel()
    np.testing.assert_allclose(g, 0, atol=1e-9)


def test_euler_rates_are_j_of_the_shifted_angles(rng: np.random.Generator) -> None:
    craft = _otter()
    exact = replace(craft, kinematics="exact")
    rs = craft.restoring
    assert isinstance(rs, Surface)
    for _ in range(20):
        eta = rng.uniform(-0.4, 0.4, 6)
        nu = rng.uniform(-1, 1, 6)
        x = np.r_[eta, nu]
        e0 = np.asarray(rs.trim(NUMPY, np.asarray(Rzyx(*eta[3:]), float)), dtype=float).ravel()
        shifted = eta - np.r_[0, 0, 0, e0[3], e0[4], 0]
        want = np.asarray(J_euler(shifted), dtype=float) @ nu
        got = np.asarray(craft.xdot(x, np.zeros(6)), dtype=float).ravel()
        np.testing.assert_allclose(got[:6], want, rtol=0, atol=1e-14)
        plain = np.asarray(exact.xdot(x, np.zeros(6)), dtype=float).ravel()
        np.testing.assert_allclose(got[6:], plain[6:], rtol=0, atol=0)  # the kinetics are one
        assert np.abs(got[:6] - plain[:6]).max() > 1e-4  # and the kinematics do differ


def test_the_quaternion_model_moves_as_the_euler_one(rng: np.random.Generator) -> None:
    """q_dot is d/dt of the quaternion of the Euler angles whose rates the Euler model gives."""
    craft = _otter()
    for _ in range(20):
        eta = rng.uniform(-0.5, 0.5, 6)
        nu = rng.uniform(-1, 1, 6)
        xe = np.asarray(craft.xdot(np.r_[eta, nu], np.zeros(6)), dtype=float).ravel()
        q = np.asarray(euler_to_quat(NUMPY, *eta[3:]), dtype=float).ravel()
        xq = np.asarray(craft.xdot(np.r_[eta[:3], q, nu], np.zeros(6), "quaternion"), float)
        xq = xq.ravel()
        h = 1e-6
        dq = (
            np.asarray(euler_to_quat(NUMPY, *(eta[3:] + h * xe[3:6])), dtype=float).ravel()
            - np.asarray(euler_to_quat(NUMPY, *(eta[3:] - h * xe[3:6])), dtype=float).ravel()
        ) / (2 * h)
        np.testing.assert_allclose(xq[:3], xe[:3], rtol=0, atol=1e-13)
        np.testing.assert_allclose(xq[3:7], dq, rtol=0, atol=1e-8)
        np.testing.assert_allclose(xq[7:], xe[6:], rtol=0, atol=1e-12)


def test_tzyx_inv_inverts_tzyx(rng: np.random.Generator) -> None:
    for _ in range(20):
        phi, theta = rng.uniform(-1.5, 1.5, 2)
        T = np.asarray(Tzyx(phi, theta), dtype=float) @ np.asarray(Tzyx_inv(phi, theta), float)
        np.testing.assert_allclose(T, np.eye(3), atol=1e-12)


def test_an_unknown_kinematics_or_one_without_a_trim_is_refused() -> None:
    import pytest

    from rbk_sym.marine.craft import MarineCraft

    craft = _otter()
    x = np.r_[np.zeros(6), 1.0, np.zeros(5)]
    with pytest.raises(ValueError, match="kinematics: must be exact or trim_shifted"):
        replace(craft, kinematics="shifted").xdot(x, np.zeros(6))
    with pytest.raises(ValueError, match=r"trim_shifted.* needs a surface"):
        MarineCraft(body=craft.body, kinematics="trim_shifted").xdot(x, np.zeros(6))
