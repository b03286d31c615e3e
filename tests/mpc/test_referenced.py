"""A closed loop reports and plots the errors of what its scenario references, nothing else."""

from __future__ import annotations

import json
from typing import Any

import numpy as np
import pytest

from rbk_sym.cli import main
from rbk_sym.io.vessel import SHIPPED_VESSELS, load_vessel
from rbk_sym.mpc.closed_loop import ClosedLoop, run_scenario
from rbk_sym.mpc.scenario import default_scenario, parse_scenario
from rbk_sym.plots import closed_loop as mpc_plot

#: What each tolerance key measures.
MEASURES = {"position": ("x", "y"), "heading_deg": ("psi",), "speed": ("u",), "depth": ("z",)}


def _loop(name: str) -> ClosedLoop:
    """A one-step closed loop of the vessel's default scenario, without solving (errors only)."""
    vessel = load_vessel(name)
    sc = default_scenario(vessel)
    ss = sc.state_space(vessel)
    s = sc.settings(ss, "rti")
    Q = np.diag(s.Q) if np.ndim(s.Q) == 1 else np.asarray(s.Q)
    P = np.diag(s.P) if np.ndim(s.P) == 1 else np.asarray(s.P)
    nx, nu = ss.nx, ss.n_u
    X = np.ones((2, nx))  # an error in every state
    return ClosedLoop(solver="rti", t=np.array([0.0, 0.1]), X=X, U=np.zeros((1, nu)), solve_ms=np.zeros(1),
                      iterations=np.zeros(1), reference=np.zeros((2, nx)), u_min=-np.ones(nu), u_max=np.ones(nu), Q=Q, R=np.eye(nu),
                      statuses=("ok",), successes=(True,), state_names=ss.state_names, input_names=ss.input_names, tolerance=sc.tolerance,
                      referenced=sc.referenced(ss, Q, P))  # fmt: skip


@pytest.mark.parametrize("name", SHIPPED_VESSELS)
def test_final_errors_are_those_the_default_scenario_references(name: str) -> None:
    run = _loop(name)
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


def test_the_plot_draws_only_referenced_references(monkeypatch: pytest.MonkeyPatch) -> None:
    pytest.importorskip("matplotlib")
    seen: dict[str, Any] = {}
    monkeypatch.setattr(mpc_plot, "finish", lambda fig, ax, title, path: seen.update(ax=ax))
    mpc_plot.plot_closed_loop("unused.png", _loop("otter"), "t")
    ax = seen["ax"]
    dotted = lambda a: [ln for ln in a.get_lines() if ln.get_linestyle() == ":"]  # noqa: E731
    assert dotted(ax[0, 0]) == [] and dotted(ax[0, 1]) == []  # no position reference
    assert len(dotted(ax[0, 2])) == 1  # psi
    assert len(dotted(ax[1, 0])) == 3  # u, v, r (weighted)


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
