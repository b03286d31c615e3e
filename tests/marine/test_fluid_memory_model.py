"""The fluid memory in the vessel model (``[added_mass] fluid_memory``): Cummins' equation.

The ``semisub`` of tests/fixtures/vessels (MSS's WAMIT semi-submersible): its heave decay, simulated with the
memory's 66 states, against Cummins' equation integrated here directly, with the convolution of
the heave retardation function (Ogilvie's cosine transform of the model's Re K_33) and nothing
of the vessel model; and the places that take 12 states only, refused in one line.
"""

from __future__ import annotations

import numpy as np
import pytest
from support import ROOT, retardation

from rbk_sym.cli import main
from rbk_sym.io.vessel import load_vessel
from rbk_sym.marine.simulate import simulate

SEMISUB = ROOT / "tests" / "fixtures" / "vessels" / "semisub.toml"


def test_the_semisub_has_cummins_states() -> None:
    v = load_vessel(SEMISUB)
    craft = v.model
    assert craft.fluid_memory is not None and craft.n_memory == 66
    np.testing.assert_array_equal(craft.M_A, craft.fluid_memory.MA)
    ss = craft.state_space(attitude="euler")
    assert ss.nx == 12 + 66 and ss.state_names[12] == "z_K11_1"
    assert ss.state_names[-1].startswith("z_K66_")


@pytest.mark.slow
def test_heave_decay_is_cummins_equation_integrated_directly() -> None:
    """(m + A33_inf) w' + int k33(t - s) w(s) ds + C33 z = 0 from z = 1 m at rest, 60 s: the
    semisub's heave is decoupled (its MRB, A_inf, K and C have no heave coupling)."""
    craft = load_vessel(SEMISUB).model
    dt, T = 0.5, 60.0
    x0 = np.r_[0, 0, 1.0, 0, 0, 0, np.zeros(6)]
    traj = simulate(craft, x0, np.zeros(6), T, dt, attitude="euler")
    h = 0.01
    t = np.arange(0.0, T + h / 2, h)
    k = retardation(craft.fluid_memory.couplings[(2, 2)], h, 1 << 17)[: t.size]
    m = craft.body.m + craft.M_A[2, 2]
    c33 = craft.restoring.G[2, 2]
    z, w = np.zeros(t.size), np.zeros(t.size)
    z[0] = 1.0
    wts = np.full(t.size, h)
    wts[0] = h / 2
    for n in range(t.size - 1):  # semi-implicit Euler; the convolution by the trapezoid rule
        mu = np.dot(k[: n + 1][::-1] * wts[: n + 1], w[: n + 1])
        w[n + 1] = w[n] + h * (-mu - c33 * z[n]) / m
        z[n + 1] = z[n] + h * w[n + 1]
    ref = np.interp(traj.t, t, z)
    err = np.sqrt(np.mean((traj.X[:, 2] - ref) ** 2))
    assert err < 0.01, err
    assert traj.X[-1, 2] < 0.9 * abs(traj.X[0, 2])  # it decays (radiation damping)


def test_a_reduced_model_keeps_the_memory_of_its_dofs() -> None:
    """3 DOF: K11, K22, K66 (the semisub has no K26), each state's derivative that of the 6-DOF
    model at the same state, the other couplings' states at rest."""
    craft = load_vessel(SEMISUB).model
    ss3, ss6 = craft.state_space(dofs="3dof"), craft.state_space(attitude="euler")
    memory = [n for n in ss3.state_names if n.startswith("z_")]
    assert {n.split("_")[1] for n in memory} == {"K11", "K22", "K66"} and ss3.nx == 6 + 18
    rng = np.random.default_rng(3)
    x3, tau3 = rng.normal(size=ss3.nx) * 0.1, rng.normal(size=3) * 1e5
    x6 = np.zeros(ss6.nx)
    where = [ss6.state_names.index(n) for n in ss3.state_names]
    x6[where] = x3
    f3 = np.asarray(ss3.f(x3, tau3)).ravel()
    f6 = np.asarray(ss6.f(x6, np.r_[tau3[:2], 0, 0, 0, tau3[2]])).ravel()
    np.testing.assert_allclose(f3[6:], f6[where][6:], rtol=1e-12, atol=1e-12)
    args = ["simulate", "--vessel", str(SEMISUB), "--dofs", "3dof", "--nu0", "1", "0", "0", "0",
            "0", "0", "--T", "5", "--dt", "0.5", "--json"]  # fmt: skip
    assert main(args) == 0
