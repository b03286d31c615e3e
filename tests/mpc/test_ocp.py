"""The OCP description and what it adds: stage references, input-change weight, soft state
bounds, path constraints, a least-squares stage cost, online parameters and actuators."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from rbk_sym.io.vessel import load_vessel, parse_vessel
from rbk_sym.mpc.closed_loop import benchmark_settings, run_scenario
from rbk_sym.mpc.nmpc import NMPC, NMPCSettings, PathConstraint
from rbk_sym.mpc.ocp import Ocp
from rbk_sym.mpc.scenario import SHIPPED_SCENARIOS, default_scenario, load_scenario, parse_scenario

BENCH = load_vessel("nmpc_benchmark").model
SS = BENCH.state_space("SX")
SS3 = BENCH.state_space("SX", dofs="3dof")
U3 = np.r_[2000.0, 2000.0, 5000.0]


def _settings3(**kw):  # type: ignore[no-untyped-def]
    base = {
        "N": 15,
        "dt": 0.1,
        "Q": [1, 1, 10, 1, 1, 1],
        "R": [1e-6] * 3,
        "u_min": -U3,
        "u_max": U3,
    }
    base.update(kw)
    return NMPCSettings(**base)


# --- every bad setting: one clear error before a solver is built ---------------------------
@pytest.mark.parametrize(
    ("kw", "message"),
    [
        ({"Q": [-1, 1, 1, 1, 1, 1]}, "Q: must be positive semidefinite"),
        ({"R": [1, 1]}, "R: must have 3 diagonal entries"),
        ({"S": np.ones((3, 2))}, "S: must be a finite 3x3"),
        ({"u_min": [1, 0, 0], "u_max": [0, 0, 0]}, r"u_min\[0\] = 1.0 > u_max\[0\] = 0.0"),
        ({"xs_min": [0] * 6, "xs_max": [-1] * 6}, r"xs_min\[0\]"),
        ({"du_max": [-1, 1, 1]}, "du_max: must be 3 numbers >= 0"),
        ({"soft_l2": 0.0}, "soft_l2: must be finite and > 0"),
        ({"soft_l1": -1.0}, "soft_l1: must be finite and >= 0"),
        ({"N": 0}, "N: must be an integer >= 1"),
        ({"path": (lambda x, u: x[0],)}, "path: must be a tuple of PathConstraint"),
        ({"path": (PathConstraint(lambda x, u: x[7], name="bad"),)}, r"path\[bad\]"),
        ({"stage_cost": lambda x, u: ca.horzcat(x, x)}, "stage_cost: must give a residual column"),
        ({"solver": "osqp"}, "solver: must be one of"),
    ],
)  # fmt: skip
def test_a_bad_setting_is_one_clear_error(kw: dict, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        Ocp.build(SS3, _settings3(**kw))


def test_a_reference_of_the_wrong_length_or_parameters_of_the_wrong_size() -> None:
    ctrl = NMPC(SS3, _settings3(N=5, solver="ipopt"))
    with pytest.raises(ValueError, match="reference: must be 6 states or 6 rows"):
        ctrl.solve(np.zeros(6), np.zeros((5, 6)))
    with pytest.raises(ValueError, match="params: must have 0 entries"):
        ctrl.solve(np.zeros(6), np.zeros(6), params=[0.5])


# --- references per stage, heading through +-pi -------------------------------------------
def test_a_reference_trajectory_is_unwrapped_stage_by_stage() -> None:
    ctrl = NMPC(SS3, _settings3(N=4, solver="ipopt"))
    R = np.zeros((5, 6))
    R[:, 2] = [3.0, 3.1, -3.1, -3.0, -2.9]  # through +-pi
    out = ctrl.reference_trajectory(np.r_[0, 0, 3.0, 0, 0, 0], R)
    assert np.all(np.diff(out[2]) > 0) and np.max(np.abs(np.diff(out[2]))) < 0.2
    out = ctrl.reference_trajectory(np.r_[0, 0, -3.0, 0, 0, 0], R)  # nearest the measured heading
    assert abs(out[2, 0] - (3.0 - 2 * np.pi)) < 1e-12


def test_a_timed_trajectory_is_tracked_and_rti_equals_ipopt() -> None:
    """A ramp in x: every stage has its own reference; RTI's plan matches ipopt's to 1e-4."""
    t = 0.1 * np.arange(16)
    R = np.zeros((16, 6))
    R[:, 0], R[:, 3] = 0.5 * t, 0.5
    plans = []
    for solver in ("ipopt", "rti"):
        ctrl = NMPC(SS3, _settings3(solver=solver))
        for _ in range(30 if solver == "rti" else 1):  # RTI converges over repeated steps
            ctrl.solve(np.zeros(6), R)
        plans.append(ctrl.last_plan)
    assert np.max(np.abs(plans[0] - plans[1])) < 1e-4 * 2000


# --- input-change weight, soft bounds, path constraints ------------------------------------
@pytest.mark.slow
def test_the_input_change_weight_smooths_the_commands() -> None:
    def total_variation(S):  # type: ignore[no-untyped-def]
        ctrl = NMPC(SS3, _settings3(S=S))
        x, us = np.zeros(6), []
        for _ in range(20):
            u, info = ctrl.solve(x, np.r_[5, 2, 0.5, 0, 0, 0], u_prev=us[-1] if us else None)
            assert info.success
            us.append(u)
            x = np.asarray(ctrl.ocp.model.F(x, u, [])).ravel()
        return np.abs(np.diff(np.array(us), axis=0)).sum()

    assert total_variation([1e-4] * 3) < 0.7 * total_variation(None)


@pytest.mark.parametrize("solver", ["rti", "ipopt"])
@pytest.mark.slow
def test_a_soft_speed_bound_holds_and_never_makes_the_qp_infeasible(solver: str) -> None:
    """u <= 0.5 m/s, soft: from u = 1.0 m/s (outside it) the solve succeeds; then u stays near."""
    xs_max = np.r_[np.inf, np.inf, np.inf, 0.5, np.inf, np.inf]
    ctrl = NMPC(SS3, _settings3(xs_max=xs_max, soft_l1=1e4, soft_l2=1e4, solver=solver))
    x = np.r_[0, 0, 0, 1.0, 0, 0]
    speeds = []
    for _ in range(40):
        u, info = ctrl.solve(x, np.r_[20, 0, 0, 0, 0, 0])
        assert info.success and np.all(np.isfinite(u))
        x = np.asarray(ctrl.ocp.model.F(x, u, [])).ravel()
        speeds.append(x[3])
    assert max(speeds[15:]) < 0.5 + 0.02
    free = NMPC(SS3, _settings3(solver=solver))  # without the bound it goes faster
    x = np.zeros(6)
    for _ in range(40):
        u, _ = free.solve(x, np.r_[20, 0, 0, 0, 0, 0])
        x = np.asarray(free.ocp.model.F(x, u, [])).ravel()
    assert x[3] > 1.0


@pytest.mark.parametrize("solver", ["rti", "ipopt"])
@pytest.mark.slow
def test_a_keep_out_circle_is_avoided(solver: str) -> None:
    """From the origin to x = 10 m past a circle of 2 m at x = 5 m: the track stays out."""
    xo, yo, rad = 5.0, 0.3, 2.0
    circle = PathConstraint(
        lambda x, u: rad**2 - (x[0] - xo) ** 2 - (x[1] - yo) ** 2, name="circle"
    )
    ctrl = NMPC(SS3, _settings3(N=25, path=(circle,), soft_l1=1e3, soft_l2=1e3, solver=solver))
    x, track = np.zeros(6), []
    for _ in range(150):
        u, _ = ctrl.solve(x, np.r_[10, 0, 0, 0, 0, 0])
        assert np.all(np.isfinite(u))
        x = np.asarray(ctrl.ocp.model.F(x, u, [])).ravel()
        track.append(x[:2])
    d = np.hypot(np.array(track)[:, 0] - xo, np.array(track)[:, 1] - yo)
    assert d.min() > rad - 0.05 and abs(x[0] - 10) < 0.5


def test_a_least_squares_stage_cost_is_added() -> None:
    """e(x, u) = 10 v: sway is penalized, so the plan sways less than without it."""

    def max_sway(cost):  # type: ignore[no-untyped-def]
        ctrl = NMPC(SS3, _settings3(solver="ipopt", stage_cost=cost))
        ctrl.solve(np.zeros(6), np.r_[0, 5, 0, 0, 0, 0])
        plan = ctrl.last_plan
        step = ctrl.ocp.dims.nz + ctrl.ocp.dims.nv
        return max(abs(plan[k * step + 4]) for k in range(ctrl.ocp.dims.N + 1))

    assert max_sway(lambda x, u: 10 * x[4]) < 0.8 * max_sway(None)


# --- online parameters ---------------------------------------------------------------------
@pytest.mark.slow
def test_the_current_is_a_parameter_one_controller_serves_two_currents() -> None:
    """Supply vessel station keeping: 0.5 m/s from the south-west, then 0.3 m/s from the
    east, the same controller (no rebuild); each run reaches the scenario's tolerance."""
    vessel = load_vessel("supply")
    sc = default_scenario(vessel)
    ss = sc.state_space(vessel)
    ctrl = NMPC(ss, sc.settings(ss, "rti"))
    built = ctrl.solver
    for current in ((0.5, np.radians(45.0)), (0.3, np.radians(-90.0))):
        run = run_scenario(vessel, sc, controller=ctrl, current=current)
        assert run.reached, run.final_errors()
        assert ctrl.solver is built
        thrust = np.abs(run.U[-1]).sum()
        assert thrust > 1e3  # it pushes against the current at the end
    assert ss.param_names == ("current.V_c", "current.beta_c")


def test_the_rigid_body_as_a_parameter_equals_the_vessel_file() -> None:
    otter = load_vessel("otter").model
    ss = otter.state_space("SX", dofs="3dof", params=("rigid_body",))
    base = otter.state_space("SX", dofs="3dof")
    x, tau = np.r_[1, 2, 0.3, 1.0, 0.1, 0.2], np.r_[50.0, 5.0, 3.0]
    np.testing.assert_allclose(ss.f(x, tau, ss.param_values), base.f(x, tau), atol=1e-12)
    heavy = ss.param_values.copy()
    heavy[0] += 40.0  # a 40 kg payload at the CG: the same forces accelerate it less
    assert abs(float(ss.f(x, tau, heavy)[3])) < abs(float(base.f(x, tau)[3]))


# --- actuators -----------------------------------------------------------------------------
def test_the_supply_vessels_configuration_is_pvs_supply_py() -> None:
    """T of the six thrusters equals supply.py's T (surge, sway, yaw rows)."""
    T = load_vessel("supply").actuators.T()  # type: ignore[union-attr]
    pvs = np.array([[0, 0, 0, 0, 1, 1], [1, 1, 1, 1, 0, 0], [30, 22, -22, -30, -8, 8]], float)
    np.testing.assert_allclose(T[[0, 1, 5]], pvs, atol=1e-12)


def test_the_otters_thrust_limits_are_from_otter_py() -> None:
    a = load_vessel("otter").actuators
    lo, hi, _ = a.bounds()  # type: ignore[union-attr]
    np.testing.assert_allclose(hi, 0.5 * 24.4 * 9.81, rtol=1e-3)  # 24.4 kgf bollard pull / 2
    np.testing.assert_allclose(lo, -0.5 * 13.6 * 9.81, rtol=1e-3)
    port = a.items[0]  # type: ignore[union-attr]
    assert abs(port.shaft_speed(100.0) - np.sqrt(100.0 / port.k_pos)) < 1e-12


AZIMUTH = """
name = "az"
[rigid_body]
mass = 1000.0
r_bg = [0.0, 0.0, 0.0]
radii_of_gyration = [1.0, 2.0, 2.0]
[[actuators]]
name = "aft"
kind = "azimuth"
position = [-5.0, 0.0, 0.0]
thrust_min = 0.0
thrust_max = 1000.0
alpha_rate_deg = 30.0
[[actuators]]
name = "bow"
kind = "tunnel"
position = [5.0, 0.0, 0.0]
thrust_min = -500.0
thrust_max = 500.0
"""


def test_an_azimuth_thruster_is_two_inputs_and_allocates_by_angle() -> None:
    v = parse_vessel(AZIMUTH)
    a = v.actuators
    assert a.input_names == ("aft.thrust", "aft.alpha", "bow.thrust")  # type: ignore[union-attr]
    rate = a.bounds()[2]  # type: ignore[union-attr]
    assert rate[1] == pytest.approx(np.radians(30.0)) and np.isinf(rate[0])
    from rbk_sym.marine.allocation import Allocator

    r = Allocator(a).allocate(np.r_[0, 400.0, 0])  # type: ignore[arg-type]
    assert np.abs(r.residual).max() < 1e-3 and abs(r.u[1] - np.pi / 2) < 0.3  # pushes sideways


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (('kind = "tunnel"', 'kind = "rudder"'), r"actuators.bow.kind: must be one of"),
        (("thrust_max = 500.0", "thrust_max = 500.0\nspin = 1"), r"actuators\[1\].spin: unknown key"),
        (("thrust_max = 500.0", "thrust_max = 500.0\nk_neg = 1.0"), r"actuators.bow.k_neg: only with"),
        (("thrust_max = 1000.0", "thrust_max = -1000.0"), r"actuators.aft.thrust_min: must be below"),
        (('name = "bow"', 'name = "aft"'), r"actuators\[1\].name: 'aft' is given twice"),
        (("alpha_rate_deg = 30.0", "angle_deg = 10.0"), r"actuators.aft.angle_deg: an azimuth"),
    ],
)  # fmt: skip
def test_a_bad_actuator_is_one_clear_error(edit: tuple[str, str], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        parse_vessel(
            AZIMUTH.replace(*edit, 1) if edit[0] != 'name = "bow"' else AZIMUTH.replace(*edit)
        )


@pytest.mark.slow
def test_the_nmpc_commands_the_otters_propellers() -> None:
    """Two propeller thrusts as inputs: RTI turns the Otter and holds the speed, in bounds."""
    vessel = load_vessel("otter")
    sc = load_scenario("otter")
    run = run_scenario(vessel, sc, "rti", steps=120)
    lo, hi, _ = vessel.actuators.bounds()  # type: ignore[union-attr]
    assert np.all(run.U >= lo - 1e-6) and np.all(run.U <= hi + 1e-6)
    assert run.final_errors()["heading_deg"] < 3.0 and not run.failed_steps


# --- scenarios ------------------------------------------------------------------------------
def test_every_shipped_vessel_has_a_default_scenario() -> None:
    from rbk_sym.io.vessel import SHIPPED_VESSELS

    assert set(SHIPPED_VESSELS) <= set(SHIPPED_SCENARIOS)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ('name = "a"\n[reference]\nkind = "circle"', "reference.kind: must be"),
        ('name = "a"\nN = 0\n[reference]\nkind = "setpoint"', r"N: must be a number in \[1, 500\] \(got 0\)"),
        ('name = "a"\ncolour = 1\n[reference]\nkind = "setpoint"', "colour: unknown key"),
        ('name = "a"\n[reference]\nkind = "waypoints"\npoints = [[0, 0]]\nspeed = 1',
         "reference.points: must be two or more"),
        ('name = "a"\n[reference]\nkind = "trajectory"\nt = [0, 0]', "reference.t: must be two"),
        ('name = "a"\n[reference]\nkind = "setpoint"\n[tolerance]\nposition = -1',
         r"tolerance.position: must be a number in \(0, 1e6\] m \(got -1\)"),
        ('name = "a"\n[reference]\nkind = "setpoint"\n[current]\nspeed = 50',
         r"current.speed: must be a number in \[0, 10\] m/s \(got 50\)"),
    ],
)  # fmt: skip
def test_a_bad_scenario_is_one_clear_error(text: str, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        parse_scenario(text, "s.toml")


@pytest.mark.slow
def test_a_scenario_names_an_unknown_state() -> None:
    sc = parse_scenario(
        'name = "a"\n[reference]\nkind = "setpoint"\nzz = 1.0\n[bounds]\nu_min = -1.0\nu_max = 1.0'
    )
    with pytest.raises(ValueError, match=r"reference\.zz: unknown name"):
        run_scenario(load_vessel("nmpc_benchmark"), sc, "rti", steps=1)


def test_waypoints_become_a_path_at_the_speed() -> None:
    sc = parse_scenario(
        'name = "w"\ndofs = "3dof"\n[reference]\nkind = "waypoints"\n'
        "points = [[0, 0], [10, 0], [10, 10]]\nspeed = 1.0"
    )
    r = sc.reference_at(SS3, np.array([0.0, 5.0, 15.0, 30.0]))
    np.testing.assert_allclose(r[:, :4], [[0, 0, 0, 1], [5, 0, 0, 1], [10, 5, np.pi / 2, 1],
                                          [10, 10, np.pi / 2, 0]], atol=1e-12)  # fmt: skip


def test_benchmark_settings_are_the_benchmark_scenarios() -> None:
    """The 6-DOF benchmark as code and as its scenario file: the same problem."""
    sc = load_scenario("nmpc_benchmark")
    a, b = Ocp.build(SS, sc.settings(SS, "rti")), Ocp.build(SS, benchmark_settings("rti"))
    for part, f in (("cost", "Q"), ("cost", "R"), ("cost", "P"), ("constraints", "u_lo"),
                    ("constraints", "u_hi")):  # fmt: skip
        np.testing.assert_array_equal(getattr(getattr(a, part), f), getattr(getattr(b, part), f))
