"""NMPC and linear MPC: bad settings, closed-loop quality for each solver, exports."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from rbk_sym import load_vessel
from rbk_sym.mpc.closed_loop import BENCHMARK, U_MAX, benchmark_settings, run_closed_loop
from rbk_sym.mpc.export import acados_model
from rbk_sym.mpc.lmpc import LinearMPC
from rbk_sym.mpc.nmpc import NMPC, NMPCSettings, rk4_stage

CRAFT = load_vessel("nmpc_benchmark").model
SS = CRAFT.state_space("SX")


@pytest.mark.parametrize(
    ("kw", "message"),
    [
        ({"N": 0}, "N: must be an integer >= 1"),
        ({"dt": 0.0}, "dt: must be finite and > 0"),
        ({"dt": -0.1}, "dt: must be finite and > 0"),
        ({"Q": -np.ones(12)}, "Q: must be positive semidefinite"),
        ({"R": np.ones(5)}, "R: must have 6 diagonal entries"),
        ({"P": np.ones((12, 12)) - 2 * np.eye(12)}, "P: must be positive semidefinite"),
        ({"u_min": np.ones(6), "u_max": -np.ones(6)}, "u_min[0] = 1.0 > u_max[0] = -1.0"),
        ({"x_min": np.zeros(3)}, "x_min: must have 12 entries"),
        ({"solver": "snopt"}, "solver: must be one of"),
        ({"du_max": -np.ones(6)}, "du_max: must be 6 numbers >= 0"),
    ],
)
def test_bad_settings_fail_before_any_solver_is_built(kw: dict, message: str, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    built = []
    monkeypatch.setattr(ca, "nlpsol", lambda *a, **k: built.append(a))
    monkeypatch.setattr(ca, "conic", lambda *a, **k: built.append(a))
    with pytest.raises(ValueError, match=message.replace("[", r"\[").replace("]", r"\]")):
        NMPC(SS, NMPCSettings(**kw))
    assert built == []


def test_reference_of_the_wrong_length() -> None:
    ctrl = NMPC(SS, benchmark_settings("ipopt", N=3))
    with pytest.raises(ValueError, match="reference: must be 12 states or 4 rows"):
        ctrl.solve(np.zeros(12), np.zeros(6))
    with pytest.raises(ValueError, match="x0: must have 12 entries"):
        ctrl.solve(np.zeros(13), np.zeros(12))


@pytest.fixture(scope="module")
def reference_runs() -> dict:
    """The benchmark closed loop, 50 steps, with the converged NMPC and with RTI."""
    return {s: run_closed_loop(CRAFT, s, 50) for s in ("ipopt", "rti")}


@pytest.mark.slow
def test_rti_cost_is_within_0_1_percent_of_converged_nmpc(reference_runs: dict) -> None:
    ipopt, rti = reference_runs["ipopt"].figures(), reference_runs["rti"].figures()
    rel = abs(rti["closed_loop_cost"] - ipopt["closed_loop_cost"]) / ipopt["closed_loop_cost"]
    print(
        f"\nclosed-loop cost: ipopt {ipopt['closed_loop_cost']:.6g}, rti {rti['closed_loop_cost']:.6g} ({rel:.2e})"
    )
    print(
        f"median solve: ipopt {ipopt['solve_ms']['median']:.2f} ms, rti {rti['solve_ms']['median']:.3f} ms"
    )
    assert rel < 1e-3
    for f in (ipopt, rti):
        assert f["max_bound_violation"] <= 1e-6
        assert f["steps"] == 50
    assert rti["iterations"]["max"] >= 1


@pytest.mark.slow
def test_fatrop_matches_ipopt() -> None:
    a = run_closed_loop(CRAFT, "ipopt", 8, benchmark_settings("ipopt", N=10))
    b = run_closed_loop(CRAFT, "fatrop", 8, benchmark_settings("fatrop", N=10))
    np.testing.assert_allclose(b.U, a.U, rtol=1e-5, atol=1e-3)
    assert b.figures()["max_bound_violation"] <= 1e-6


@pytest.mark.slow
def test_rti_reaches_the_target() -> None:
    """50 steps (5 s) are too few for any controller here (bang-bang minimum time is about
    5 s for the 11.2 m move at 2000 N); at 100 steps the goals hold."""
    f = run_closed_loop(CRAFT, "rti", 100).figures()
    assert f["final_position_error"] < 0.05
    assert f["final_heading_error_deg"] < 0.5
    assert f["max_bound_violation"] <= 1e-6


@pytest.mark.slow
def test_rate_bounds_hold_in_closed_loop() -> None:
    du = 4000.0 * np.ones(6)  # N/s and N m/s
    for solver in ("ipopt", "rti"):
        s = benchmark_settings(solver, N=10, du_max=du)
        ctrl = NMPC(SS, s)
        x, u_prev = np.zeros(12), np.zeros(6)
        for _ in range(6):
            u, _ = ctrl.solve(x, BENCHMARK["reference"], u_prev)
            assert np.all(np.abs(u - u_prev) <= du * 0.1 * (1 + 1e-6) + 1e-6), solver
            assert np.all(np.abs(u) <= U_MAX + 1e-6)
            x = np.asarray(ctrl.ocp.model.F(x, u, ctrl.ocp.model.theta0)).ravel()
            u_prev = u


def test_warm_start_pays_off() -> None:
    ctrl = NMPC(SS, benchmark_settings("ipopt", N=10))
    _, first = ctrl.solve(np.zeros(12), BENCHMARK["reference"])
    _, again = ctrl.solve(np.zeros(12), BENCHMARK["reference"])
    assert again.iterations < first.iterations


def test_linear_mpc_agrees_with_nmpc_near_the_trim() -> None:
    U = 1.0
    lm = LinearMPC(
        CRAFT, U, Q=(10, 1, 1, 1), R=(1e-4,) * 3, u_min=-2000 * np.ones(3), u_max=2000 * np.ones(3)
    )
    nm = NMPC(
        CRAFT.state_space("SX", dofs="3dof"),
        NMPCSettings(Q=[0, 0, 10, 1, 1, 1], R=[1e-4] * 3, P=[0, 0, 10, 1, 1, 1],
                     u_min=-2000 * np.ones(3), u_max=2000 * np.ones(3), solver="ipopt"),
    )  # fmt: skip
    r = np.r_[0, 0, 0.0, U, 0, 0]
    for dx in ([0, 0, 0.05, 0.1, 0.02, 0], [0, 0, -0.03, -0.05, 0, 0.01]):
        x = r + np.asarray(dx)
        u_l, _ = lm.solve(x, r)
        u_n, _ = nm.solve(x, r, u_ref=lm.tau_trim)
        nm.reset()
        np.testing.assert_allclose(u_n, u_l, rtol=0, atol=1e-4 * np.abs(u_l).max())


def test_acados_model_export() -> None:
    m = acados_model(CRAFT, "bench")
    assert (
        m.name == "bench"
        and m.x.shape == (12, 1)
        and m.u.shape == (6, 1)
        and m.xdot.shape == (12, 1)
    )
    f = ca.Function("f", [m.x, m.u, m.xdot], [m.f_expl_expr, m.f_impl_expr])
    x, u = np.r_[0, 0, 0, 0.1, 0.2, 0.3, 1, 0, 0, 0, 0, 0.1], np.ones(6)
    expl, _ = f(x, u, 0)
    _, impl = f(x, u, expl)
    np.testing.assert_allclose(np.array(expl).ravel(), SS.f(x, u).full().ravel())
    np.testing.assert_allclose(np.array(impl), 0, atol=1e-12)
    with pytest.raises(ValueError, match="valid identifier"):
        acados_model(CRAFT, "bad name")


# --- RTI's QP: HPIPM's OCP-QP API called directly, against CasADi's conic interface ---------
def _rti_pair(**kw):  # type: ignore[no-untyped-def]
    return [NMPC(SS, benchmark_settings("rti", N=10, rti_qp=q, **kw)) for q in ("hpipm", "conic")]


@pytest.mark.parametrize(
    "kw",
    [{}, {"du_max": 4000.0 * np.ones(6)}, {"x_min": np.r_[-np.inf * np.ones(6), -0.5 * np.ones(6)],
                                          "x_max": np.r_[np.inf * np.ones(6), 0.5 * np.ones(6)]},
     {"jit": False}],
    ids=["input-bounds", "rate-bounds", "state-bounds", "no-jit"],
)  # fmt: skip
@pytest.mark.slow
def test_direct_hpipm_equals_casadi_conic(kw: dict) -> None:
    """The same RTI iterates, closed loop, whichever way HPIPM is called."""
    direct, conic = _rti_pair(**kw)
    x, u_prev = np.zeros(12), np.zeros(6)
    for _ in range(8):
        u_d, info_d = direct.solve(x, BENCHMARK["reference"], u_prev)
        u_c, info_c = conic.solve(x, BENCHMARK["reference"], u_prev)
        np.testing.assert_allclose(u_d, u_c, rtol=0, atol=1e-5 * 2000)
        assert info_d.success and abs(info_d.cost - info_c.cost) <= 1e-6 * abs(info_c.cost)
        x = np.asarray(direct.ocp.model.F(x, u_d, direct.ocp.model.theta0)).ravel()
        u_prev = u_d
    if "x_min" in kw:
        plan = direct.last_plan[: 10 * 18].reshape(10, 18)
        assert np.all(np.abs(plan[1:, 6:12]) <= 0.5 + 1e-6)


def test_hpipm_ocp_qp_against_an_independent_qp_solver() -> None:
    from rbk_sym.backend.hpipm import HpipmOcpQp

    rng = np.random.default_rng(3)
    N, nx, nu = 8, 4, 2
    A = [np.eye(nx) + 0.1 * rng.normal(size=(nx, nx)) for _ in range(N)]
    B = [rng.normal(size=(nx, nu)) for _ in range(N)]
    b = [0.1 * rng.normal(size=nx) for _ in range(N)]
    x0 = rng.normal(size=nx)
    qp = HpipmOcpQp([nx] * (N + 1), [nu] * N + [0], [1] * N + [0],
                    [list(range(nx))] + [[0, 2]] * N, [[0, 1]] * N + [[]])  # fmt: skip
    d = qp.data
    C, D = np.array([[1.0, 0, 0, 0]]), np.array([[1.0, -1.0]])  # one general row per stage
    for k in range(N):
        d["A"][k][:], d["B"][k][:], d["b"][k][:] = A[k].ravel("F"), B[k].ravel("F"), b[k]
        d["R"][k][:] = np.eye(nu).ravel()
        d["lbu"][k][:], d["ubu"][k][:] = -0.4, 0.4
        d["C"][k][:], d["D"][k][:], d["lg"][k][:], d["ug"][k][:] = (
            C.ravel("F"),
            D.ravel("F"),
            -1.0,
            1.0,
        )
    for k in range(N + 1):
        d["Q"][k][:], d["q"][k][:] = (2 * np.eye(nx)).ravel(), 0.3
        if k:
            d["lbx"][k][:], d["ubx"][k][:] = -2.0, 2.0
    d["lbx"][0][:] = d["ubx"][0][:] = x0
    sol = qp.solve()
    assert sol.status == "SUCCESS"
    opti = ca.Opti("conic")
    X = [opti.variable(nx) for _ in range(N + 1)]
    U = [opti.variable(nu) for _ in range(N)]
    J = ca.sumsqr(X[N]) + 0.3 * ca.sum1(X[N])
    for k in range(N):
        J += 0.5 * ca.sumsqr(U[k]) + ca.sumsqr(X[k]) + 0.3 * ca.sum1(X[k])
        opti.subject_to(X[k + 1] == A[k] @ X[k] + B[k] @ U[k] + b[k])
        opti.subject_to(opti.bounded(-0.4, U[k], 0.4))
        opti.subject_to(opti.bounded(-1.0, C @ X[k] + D @ U[k], 1.0))
        opti.subject_to(opti.bounded(-2.0, X[k + 1][[0, 2]], 2.0))
    opti.subject_to(X[0] == x0)
    opti.minimize(J)
    opti.solver("qpoases", {"printLevel": "none"})
    ref = opti.solve()
    np.testing.assert_allclose(sol.u, np.array([ref.value(U[k]) for k in range(N)]), atol=1e-6)
    np.testing.assert_allclose(sol.x, np.array([ref.value(X[k]) for k in range(N + 1)]), atol=1e-6)
    with pytest.raises(ValueError, match="mode"):
        HpipmOcpQp([1, 1], [1, 0], [0, 0], [[0], []], [[0], []], mode="fast")
    with pytest.raises(ValueError, match=r"idxbu\[0\]: indices must be distinct and in 0..0"):
        HpipmOcpQp([1, 1], [1, 0], [0, 0], [[0], []], [[1], []])


@pytest.mark.needs_cc
def test_compiled_function_writes_into_its_buffers() -> None:
    from rbk_sym.backend.compiled import CompiledFunction

    x, y = ca.SX.sym("x", 3), ca.SX.sym("y", 2)
    f = ca.Function(
        "f",
        [x, y],
        [
            ca.densify(ca.vertcat(ca.sin(x) * y[0], y[1] ** 2)),
            ca.densify(ca.jacobian(ca.sin(x), x)),
        ],
    )
    xs, ys, o1, o2 = np.array([0.1, 0.2, 0.3]), np.array([2.0, 3.0]), np.zeros(4), np.zeros(9)
    cf = CompiledFunction(f, [xs, ys], [o1, o2])
    for _ in range(3):
        cf()
        r1, r2 = f(xs, ys)
        np.testing.assert_allclose(o1, np.array(r1).ravel(), rtol=1e-15)
        np.testing.assert_allclose(o2, np.array(r2).ravel(order="F"), rtol=1e-15)
        xs += 0.5  # the bound input buffer is read at every call
    with pytest.raises(ValueError, match="output 1 must be 9"):
        CompiledFunction(f, [xs, ys], [o1, np.zeros(8)])


@pytest.mark.slow
def test_a_heading_change_goes_the_short_way() -> None:
    """From psi = 3.0 to -3.0 rad: 0.28 rad the short way round, not 6 rad the long way."""
    ctrl = NMPC(SS, benchmark_settings("rti"))
    plant = rk4_stage(SS, 0.01)
    x, r = np.zeros(12), np.zeros(12)
    x[5], r[5] = 3.0, -3.0
    psi = [x[5]]
    for _ in range(60):
        u, info = ctrl.solve(x, r)
        assert info.success
        for _ in range(10):
            x = np.asarray(plant(x, u, [])).ravel()
        psi.append(x[5])
    assert max(psi) - min(psi) < 0.4  # the short turn is 2 pi - 6 = 0.283 rad
    assert abs((psi[-1] - r[5] + np.pi) % (2 * np.pi) - np.pi) < 0.05
