"""A craft driven by tau keeps every hull force; the actuators add only their own.

npsauv.m keeps the hull's resistance inside its propeller term: a tau-level model that drops the
propeller model must not lose it. Checked on every shipped vessel.
"""

from __future__ import annotations

import numpy as np
import pytest

from rbk_sym.backend import NUMPY
from rbk_sym.io.vessel import SHIPPED_VESSELS, load_vessel
from rbk_sym.marine.kinematics import Rzyx
from rbk_sym.marine.state_space import actuated_tau

#: Shipped vessels with no hydrodynamic model: the rigid body alone, nothing to lose.
RIGID_ONLY = {"example"}


def _state(speed: float) -> np.ndarray:
    return np.r_[np.zeros(6), speed, np.zeros(5)]


@pytest.mark.parametrize("name", SHIPPED_VESSELS)
def test_tau_zero_at_speed_decelerates(name: str) -> None:
    craft = load_vessel(name).model
    u_dot = craft.xdot(_state(2.0), np.zeros(6))[6]
    if name in RIGID_ONLY:
        assert u_dot == 0.0
    else:
        assert u_dot < -1e-3, f"{name}: no surge resistance under tau (u_dot = {u_dot:g})"


@pytest.mark.parametrize("name", [v for v in SHIPPED_VESSELS if load_vessel(v).actuators])
def test_zero_inputs_differ_from_zero_tau_by_the_actuators_own_force(name: str) -> None:
    vessel = load_vessel(name)
    craft, act = vessel.model, vessel.actuators
    assert act is not None
    rng = np.random.default_rng(3)
    for _ in range(5):
        x = _state(1.5) + np.r_[np.zeros(3), 0.1 * rng.normal(size=3), 0.2 * rng.normal(size=6)]
        u0 = np.zeros(act.n_u)
        with_u = craft.xdot(x, actuated_tau(act, u0, NUMPY))
        with_tau = craft.xdot(x, np.zeros(6))
        nu = x[6:]
        nu_r = nu - np.asarray(craft.nu_c(NUMPY, Rzyx(*x[3:6]))).ravel()
        own = act.tau(NUMPY, u0, nu, nu_r) if act.state_dependent else act.tau(NUMPY, u0)
        expected = np.linalg.solve(craft.M(), np.asarray(own, float).ravel())
        np.testing.assert_allclose(with_u[6:] - with_tau[6:], expected, rtol=1e-9, atol=1e-12)
