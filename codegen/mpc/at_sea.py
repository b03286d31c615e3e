"""``closed_loop.c`` at sea: the plant with the scenario's (or the vessel's) waves and wind.

What :func:`rbk_sym.mpc.closed_loop.run_scenario` integrates, in C: the plant's model with the
environment's loads ``tau_env = tau_wave1 + tau_drift + tau_wind`` ({b}) as its last six
parameters, the loads evaluated at each RK4 stage's time and state by the sea's C
(:func:`rbk_sym.codegen.sea_c.sea_files`, ``<prefix>_sea.h``); with the scenario's
``wind_feedforward`` the controller's last six parameters are the wind's loads at the state
it sees, set before each step.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import casadi as ca
import numpy as np

from rbk_sym.codegen.printer import c_doubles
from rbk_sym.codegen.sea_c import sea_files
from rbk_sym.codegen.sx_kernel import sx_kernel
from rbk_sym.io.templates import render
from rbk_sym.io.vessel_checks import warn_environment_fit
from rbk_sym.marine.vessel import Vessel
from rbk_sym.mpc.scenario import Scenario

__all__ = ["SeaSetup", "controller_theta", "sea_setup"]


@dataclass(frozen=True)
class SeaSetup:
    """The plant's sea and wind in ``closed_loop.c``: its section and the sea's two files."""

    section: str
    files: dict[str, str]


def sea_setup(vessel: Vessel, scenario: Scenario, P: str, command: str) -> SeaSetup | None:
    """The at-sea section of ``closed_loop.c`` and ``P_sea.h``/``.c``; None in calm water.

    ``ValueError`` for a model whose heading is not the state ``psi`` (a quaternion's), or a
    scenario's sea or wind made for another ship (as ``run_scenario`` refuses it).
    """
    warn_environment_fit(
        float(vessel.body.m), scenario.sea, scenario.wind, "scenario ", scenario.name
    )
    sea, wind = scenario.weather(vessel)
    if sea is None and wind is None:
        return None
    ss = scenario.state_space(vessel, environment=True)
    names = ss.state_names
    if "psi" not in names or "u" not in names:
        raise ValueError(f"--scenario: {scenario.name}'s sea in C needs the states psi and u "
                         f"(dofs = {scenario.dofs} has {', '.join(names)})")  # fmt: skip
    x, u, th = ca.SX.sym("x", ss.nx), ca.SX.sym("u", ss.n_u), ca.SX.sym("theta", ss.n_p)
    f = ca.Function("plant_f", [x, u, th], [ss.f(x, u, th)])
    body = "\n".join("    " + ln for ln in sx_kernel(f, ["x", "u", "theta"], ["xdot"]).lines)
    loads = " + ".join(n for n, on in (("tau_wave1 + tau_drift", sea), ("tau_wind", wind)) if on)
    section = render(
        "rbk_sym.codegen", "closed_loop_sea.c.in", P=P, PU=P.upper(), loads=loads,
        has_waves=int(sea is not None), has_wind=int(wind is not None),
        feedforward=int(scenario.wind_feedforward),
        ipsi=names.index("psi"), iu=names.index("u"),
        iv=names.index("v") if "v" in names else -1, n_pp=ss.n_p,
        sea=c_doubles([sea.Hs, sea.beta_wave]) if sea is not None else "0.0, 0.0",
        wind=c_doubles([wind.speed, wind.direction]) if wind is not None else "0.0, 0.0",
        plant_body=body,
    )  # fmt: skip
    tree = sea_files(replace(vessel, sea=sea, wind=wind), P, command)
    files = {name.split("/")[-1]: text for name, text in tree.items()}
    return SeaSetup(section=section, files=files)


def controller_theta(scenario: Scenario) -> np.ndarray:
    """The controller's parameters before its first step.

    The scenario's, then zeros for the wind's loads when it takes them (``wind_feedforward``:
    ``closed_loop.c`` sets them before each step).
    """
    theta = np.asarray(scenario.params(None), dtype=float)
    return np.r_[theta, np.zeros(6)] if scenario.wind_feedforward else theta
