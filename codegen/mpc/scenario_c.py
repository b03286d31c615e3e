"""The C controller of a scenario, with ``closed_loop.c`` running it as Python's closed loop.

``rbk-sym mpc-c``'s tree: :func:`~.controller.controller_files` of the scenario's RTI problem,
with the EKF (:mod:`rbk_sym.codegen.est_c`), the thrust allocation
(:mod:`rbk_sym.codegen.alloc_c`) and the sea (:mod:`.at_sea`) where the scenario has them.
"""

from __future__ import annotations

import numpy as np

from rbk_sym.codegen.mpc.at_sea import controller_theta, sea_setup
from rbk_sym.codegen.mpc.controller import CBuild, ClosedLoopSetup, controller_files
from rbk_sym.estimation.ekf import ModelEKF
from rbk_sym.io.sensor_section import Estimator
from rbk_sym.marine.vessel import Vessel
from rbk_sym.mpc.ocp import Ocp
from rbk_sym.mpc.scenario import Scenario

__all__ = ["scenario_controller"]


def scenario_controller(
    vessel: Vessel,
    scenario: Scenario,
    prefix: str,
    command: str,
    estimator: Estimator = "none",
    build: CBuild | None = None,
    allocation: bool = False,
) -> tuple[Ocp, dict[str, str]]:
    """The RTI controller of ``scenario`` on ``vessel`` and its C files with ``closed_loop.c``.

    The example runs what :func:`rbk_sym.mpc.closed_loop.run_scenario` runs: the same initial
    state, references, parameters (the scenario's current) and plant substeps. ``estimator
    = "ekf"`` adds ``<prefix>_est.h``/``.c``: the model's EKF on the scenario's sensors (or the
    vessel's), as ``run_scenario`` runs it. With the scenario's ``[allocation]`` (or
    ``allocation``: none failing) the thrust allocation ``<prefix>_alloc.h``/``.c``
    (:mod:`rbk_sym.codegen.alloc_c`) drives the vessel's thrusters for the controller's tau.
    With waves or wind (the scenario's, else the vessel's) the plant meets them
    (:mod:`.at_sea`, ``<prefix>_sea.h``/``.c``), and the controller takes the wind's loads
    as ``run_scenario``'s does (``wind_feedforward``).
    """
    ss = scenario.state_space(vessel)
    at_sea, wind = sea_setup(vessel, scenario, prefix, command), scenario.weather(vessel)[1]
    if scenario.wind_feedforward and wind is None:
        raise ValueError(f"--scenario: {scenario.name}'s wind_feedforward needs a [wind] in "
                         "the scenario or the vessel")  # fmt: skip
    est_files = None
    sensors = scenario.sensors or vessel.sensors
    if estimator == "ekf":
        from dataclasses import replace

        from rbk_sym.codegen.est_c import estimator_files
        from rbk_sym.mpc.on_estimates import estimator as build_estimator

        if not sensors:
            raise ValueError("--estimator: ekf needs [[sensors]] in the scenario or the vessel")
        theta = np.asarray(scenario.params(None), dtype=float)
        ekf = build_estimator(replace(scenario, estimator="ekf", sensors=sensors), ss,
                              scenario.initial_state(ss), theta)  # fmt: skip
        assert isinstance(ekf, ModelEKF)
        est_files = estimator_files(ekf, prefix, command)
    ss_c = scenario.state_space(vessel, environment=True) if scenario.wind_feedforward else ss
    x0, st = scenario.initial_state(ss), scenario.settings(ss_c, "rti")
    if scenario.path is not None:  # the path-following NMPC: its model carries s (from 0)
        if est_files or ss_c is not ss:
            raise ValueError("--scenario: a [path] with --estimator ekf or wind_feedforward "
                             "is not emitted in C (run nmpc)")  # fmt: skip
        from rbk_sym.mpc.path_task import PathTask

        task = PathTask(scenario.path, ss, st.dt)
        if task.follow != "nmpc":
            raise ValueError(f"path.follow: {task.follow} runs in Python (nmpc --guidance); "
                             "mpc-c emits the path-following NMPC (follow = \"nmpc\")")  # fmt: skip
        ss_c, st, x0 = task.controller_model(), task.controller_settings(st), np.r_[x0, 0.0]
    o = Ocp.build(ss_c, st)
    refs = scenario.step_references(ss, o.settings.dt, o.dims.N, scenario.steps)
    if ss_c is not ss:
        refs = np.zeros((refs.shape[0], ss_c.nx))  # the path's cost is in the stages
    failed: tuple[int, ...] | None = None
    fail_at, alloc = 0.0, dict[str, str]()
    if scenario.allocation is not None or allocation:
        failed, fail_at, alloc = _allocation(vessel, scenario, prefix, command)
    setup = ClosedLoopSetup(
        name=scenario.name, steps=scenario.steps, plant_substeps=scenario.plant_substeps, x0=x0, references=refs,
        theta=controller_theta(scenario), sensors=sensors if est_files else (),
        seed=scenario.seed, input_noise=scenario.input_noise if est_files else 0.0,
        failed=failed, fail_at=fail_at, sea_section=at_sea.section if at_sea else "",
    )  # fmt: skip
    library = {**alloc, **(at_sea.files if at_sea else {})}
    return o, controller_files(
        o, prefix, command, setup, est_files, build or CBuild(), library or None
    )


def _allocation(
    vessel: Vessel, scenario: Scenario, P: str, command: str
) -> tuple[tuple[int, ...], float, dict[str, str]]:
    """The failing mask, its time and the allocator's two files (in the tree's top)."""
    from rbk_sym.codegen.alloc_c import alloc_files
    from rbk_sym.marine.allocation import Allocator
    from rbk_sym.mpc.allocation_loop import AllocationSpec

    if (scenario.inputs, scenario.dofs) != ("tau", "3dof"):
        raise ValueError('--allocation: the scenario must have inputs = "tau" and dofs = "3dof"')
    if vessel.actuators is None:
        raise ValueError(f"--allocation: vessel {vessel.name!r} has no [[actuators]] section")
    spec = scenario.allocation or AllocationSpec()
    A = Allocator(vessel.actuators, "3dof")
    mask = A.failed_mask(spec.failed)
    files = alloc_files(A, vessel.name, P, command, bench=False)
    return (tuple(int(f) for f in mask), spec.fail_at,
            {f"{P}_alloc.h": files[f"include/{P}_alloc.h"], f"{P}_alloc.c": files[f"src/{P}_alloc.c"]})  # fmt: skip
