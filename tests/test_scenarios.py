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


@pytest.mark.parametrize("name", SHIPPED_VESSELS)
def test_the_default_scenario_is_reached_by_every_solver(name: str) -> None:
    vessel = load_vessel(name)
    sc = default_scenario(vessel)
    cost = {}
    for solver in ("ipopt", "fatrop", "rti"):
        run = run_scenario(vessel, sc, solver)
        f = run.figures()
        assert np.all(np.isfinite(run.U)) and np.all(np.isfinite(run.X)), solver
        assert f["max_bound_violation"] <= 1e-6, (solver, f["max_bound_violation"])
        assert f["reached"], (solver, f["final_errors"], sc.tolerance)
        cost[solver] = f["closed_loop_cost"]
    rel = abs(cost["rti"] - cost["ipopt"]) / cost["ipopt"]
    assert rel < 5e-3, cost
