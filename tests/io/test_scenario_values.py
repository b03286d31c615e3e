"""A scenario's values: finite, its reference numbers by name once."""

from __future__ import annotations

import re
from importlib import resources

import numpy as np
import pytest

from rbk_sym.io.vessel import load_vessel
from rbk_sym.mpc.scenario import parse_scenario

SCENARIO = resources.files("rbk_sym").joinpath("scenarios", "otter.toml").read_text()


@pytest.mark.parametrize(
    ("old", "new", "says"),
    [("[tolerance]", "[current]\nspeed = 0.3\ndirection_deg = nan\n\n[tolerance]",
      "current.direction_deg: must be a number in [-360, 360] deg (got nan)"),
     ("heading_deg = 3.0", "heading_deg = inf", "tolerance.heading_deg: must be a number in (0, 180] deg (got inf)"),
     ("psi = 20.0", "psi = nan", "weights.Q.psi: must be a number in [0, 1e12] (got nan)")],
)  # fmt: skip
def test_scenario_values_are_finite(old: str, new: str, says: str) -> None:
    text = SCENARIO.replace(old, new, 1)
    assert text != SCENARIO
    with pytest.raises(ValueError, match=re.escape(says)):
        sc = parse_scenario(text)
        ss = sc.state_space(load_vessel("otter"))
        sc.settings(ss, "rti")


TRAJECTORY = 'name = "t"\n[reference]\nkind = "trajectory"\nt = [0.0, 10.0]\nu = [0.0, 1.0]\n'


WAYPOINTS = 'name = "w"\n[reference]\nkind = "waypoints"\npoints = [[0, 0], [10, 0]]\nspeed = 1.0\n'


@pytest.mark.parametrize(
    ("text", "says"),
    [
        (TRAJECTORY.replace("t = [0.0, 10.0]", 't = ["0", "10"]'),
         "reference.t[0]: must be a number in [0, 1e7] s (got the string '0')"),
        (TRAJECTORY.replace("u = [0.0, 1.0]", 'u = ["0", "1"]'),
         "reference.u: must hold finite numbers (got '0')"),
        (TRAJECTORY.replace("u = [0.0, 1.0]", "u = 1.0"),
         "reference.u: must be a list of numbers, one per time in reference.t"),
        (TRAJECTORY.replace("u = [0.0, 1.0]", "u = [0.0, 1.0, 2.0]"),
         "reference.u: must have one value per time in reference.t (2); got 3"),
        (WAYPOINTS.replace("[10, 0]]", '["10", 0]]'),
         "reference.points[1][0]: must be a number in [-1e7, 1e7] m (got the string '10')"),
        (SCENARIO.replace("psi_deg = 90.0", "x_deg = 90.0"),
         "reference.x_deg: x is not an angle; give it as x (no _deg)"),
        (SCENARIO.replace("psi_deg = 90.0", "psi_deg = 90.0\npsi = 2.6"),
         "reference.psi_deg: psi is given too; give one of psi, psi_deg"),
        (SCENARIO.replace("psi_deg = 90.0", 'psi_deg = "90"'),
         "reference.psi_deg: must hold finite numbers (got '90')"),
    ],
    ids=["t strings", "values strings", "values not a list", "too many values", "point string", "x_deg", "psi twice",
         "string setpoint"],
)  # fmt: skip
def test_a_scenario_s_reference_is_numbers_by_name_once(text: str, says: str) -> None:
    with pytest.raises(ValueError, match=re.escape(says)):
        sc = parse_scenario(text, "s.toml")
        sc.reference_at(load_vessel("otter").model.state_space("SX"), np.array([0.0]))
