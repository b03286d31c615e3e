"""A closed loop reports and plots the errors of what its scenario references, nothing else."""

from __future__ import annotations

import json

import pytest
from support import unsolved_loop

from rbk_sym.cli import main
from rbk_sym.io.vessel import SHIPPED_VESSELS, load_vessel
from rbk_sym.mpc.closed_loop import run_scenario
from rbk_sym.mpc.scenario import default_scenario, parse_scenario

#: What each tolerance key measures.
MEASURES = {"position": ("x", "y"), "heading_deg": ("psi",), "speed": ("u",), "depth": ("z",)}


@pytest.mark.parametrize("name", SHIPPED_VESSELS)
def test_final_errors_are_those_the_default_scenario_references(name: str) -> None:
    run = unsolved_loop(name)
    sc = default_scenario(load_vessel(name))
    assert run.referenced is not None
    expected = {k for k, states in MEASURES.items() if set(states) & set(run.referenced)}
    assert set(run.final_errors()) == expected
    # every tolerance is on a referenced quantity, and the named states are referenced
    assert set(sc.tolerance) <= expected
    named = {k.removesuffix("_deg") for k in sc.reference if k not in ("kind", "t")}
    assert named <= set(run.referenced)
    if name == "npsauv":  # on its way to a depth and a heading: x and y are free
        assert set(run.final_errors()) == {"heading_deg", "speed", "depth"}
        assert run.final_errors()["depth"] == 1.0


@pytest.mark.slow
def test_a_surface_vessel_without_a_position_reference_reports_none(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["nmpc", "--vessel", "otter", "--steps", "1", "--json"]) == 0
    fig = json.loads(capsys.readouterr().out)
    assert fig["final_position_error"] is None
    assert set(fig["final_errors"]) == {"heading_deg", "speed"}
    assert main(["nmpc", "--vessel", "otter", "--steps", "1"]) == 0
    text = capsys.readouterr().out
    assert "position" not in text and "final errors (what the scenario references)" in text


def test_a_tolerance_on_what_the_scenario_does_not_steer_is_refused() -> None:
    vessel = load_vessel("otter")
    sc = parse_scenario(
        'name = "t"\ndofs = "3dof"\ninputs = "actuators"\nsteps = 2\n'
        '[reference]\nkind = "setpoint"\nu = 1.0\n[weights]\nQ = {u = 1.0}\n'
        "[tolerance]\nposition = 0.5\n"
    )
    with pytest.raises(ValueError, match=r"tolerance\.position: the scenario neither references"):
        run_scenario(vessel, sc, "rti")


def test_every_tolerance_key_has_its_measure() -> None:
    from rbk_sym.io.schema import SCENARIO
    from rbk_sym.mpc import closed_loop

    tolerances = {k.name for k in SCENARIO["tolerance"].keys}
    assert set(closed_loop.MEASURES) == tolerances == set(MEASURES)
