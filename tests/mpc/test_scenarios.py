"""Every shipped vessel's default scenario with every solver: the issue's goals as tests.

No NaN, input bounds held to 1e-6, ``reached`` true, and RTI's closed-loop cost within 0.5 %
of ipopt's (RTI iterates its first plan to convergence, then takes one QP a step).
"""

from __future__ import annotations

import numpy as np
import pytest

from rbk_sym.io.vessel import SHIPPED_VESSELS, load_vessel
from rbk_sym.mpc.closed_loop import run_scenario
from rbk_sym.mpc.scenario import default_scenario


def _reached(name: str, solver: str) -> float:
    """Run the vessel's default scenario with ``solver``: finite, within bounds, reached; its cost."""
    vessel = load_vessel(name)
    sc = default_scenario(vessel)
    run = run_scenario(vessel, sc, solver)
    f = run.figures()
    assert np.all(np.isfinite(run.U)) and np.all(np.isfinite(run.X)), solver
    assert f["max_bound_violation"] <= 1e-6, (solver, f["max_bound_violation"])
    assert f["reached"], (solver, f["final_errors"], sc.tolerance)
    return float(f["closed_loop_cost"])


@pytest.mark.slow
@pytest.mark.parametrize("name", SHIPPED_VESSELS)
def test_the_default_scenario_is_reached_by_ipopt_and_rti_within_half_a_percent(name: str) -> None:
    cost = {solver: _reached(name, solver) for solver in ("ipopt", "rti")}
    rel = abs(cost["rti"] - cost["ipopt"]) / cost["ipopt"]
    assert rel < 5e-3, cost


@pytest.mark.slow
@pytest.mark.parametrize("name", SHIPPED_VESSELS)
def test_the_default_scenario_is_reached_by_fatrop(name: str) -> None:
    _reached(name, "fatrop")


AZIMUTH_SIDEWAYS = """
name = "az_sideways"
dofs = "3dof"
inputs = "actuators"
N = 20
dt = 0.2
steps = 150
plant_substeps = 5
[reference]
kind = "setpoint"
y = 5.0
[weights]
Q = {x = 1.0, y = 1.0, psi = 50.0, u = 10.0, v = 10.0, r = 10.0}
R = 1e-6
S = 1e-4
[tolerance]
position = 0.2
heading_deg = 2.0
"""


@pytest.mark.parametrize(
    ("thrust_min", "solvers"), [(-1000.0, ("rti", "ipopt")), (0.0, ("ipopt",))]
)
@pytest.mark.slow
def test_an_azimuth_thruster_moves_a_craft_sideways(thrust_min: float, solvers: tuple[str, ...]) -> None:  # fmt: skip
    """5 m sideways with an aft azimuth and a bow tunnel: the angle turns within its rate.

    A one-way azimuth (thrust >= 0) is left to ipopt: at zero thrust its angle has no
    first-order effect, so one Gauss-Newton QP a step (RTI) does not turn it (README).
    """
    from test_ocp import AZIMUTH

    from rbk_sym.io.vessel import parse_vessel
    from rbk_sym.mpc.scenario import parse_scenario

    text = AZIMUTH.replace("thrust_min = 0.0", f"thrust_min = {thrust_min}")
    vessel = parse_vessel(text.replace("thrust_max = 1000.0", "thrust_max = 1000.0\nthrust_rate = 500.0"))  # fmt: skip
    lo, hi, rate = vessel.actuators.bounds()  # type: ignore[union-attr]
    for solver in solvers:
        run = run_scenario(vessel, parse_scenario(AZIMUTH_SIDEWAYS), solver)
        assert run.reached and not run.failed_steps, (solver, run.final_errors())
        assert np.all(run.U >= lo - 1e-6) and np.all(run.U <= hi + 1e-6)
        du = np.abs(np.diff(np.vstack([np.zeros(3), run.U]), axis=0)) / 0.2
        assert np.all(du <= rate * (1 + 1e-7) + 1e-6), solver  # ipopt: within its tol
        assert np.ptp(run.U[:, 1]) > np.pi / 3  # the angle is used
