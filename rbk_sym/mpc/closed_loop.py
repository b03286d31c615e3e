"""Closed-loop runs of an NMPC scenario (:mod:`rbk_sym.mpc.scenario`), and the benchmark.

The plant is the controller's own model (with the scenario's current) integrated with RK4 and
``plant_substeps`` substeps per step. The benchmark is the ``nmpc_benchmark`` scenario:
6-DOF, Euler kinematics, ``x = [eta; nu]`` (12), ``u = tau`` (6); ``|tau| <= 2000 N``
(forces) and ``5000 N m`` (moments); from rest at the origin to
``eta_ref = [10, 5, 0, 0, 0, pi/4]``; ``N = 20``, ``dt = 0.1 s``;
``Q = diag(1, 1, 1, 10, 10, 10, 1, 1, 1, 1, 1, 1)``, ``R = 1e-6 I``, ``P = 10 Q``.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from typing import Any, Literal, TextIO

import casadi as ca
import numpy as np

from rbk_sym.errors import NumericalError
from rbk_sym.io.sensor_section import Estimator
from rbk_sym.io.vessel import Vessel, load_vessel
from rbk_sym.io.vessel_checks import warn_environment_fit
from rbk_sym.marine.craft import MarineCraft, StateSpace
from rbk_sym.marine.kinematics import ssa
from rbk_sym.marine.sea import Sea, Wind, environment_loads
from rbk_sym.marine.simulate import rk4_step
from rbk_sym.mpc.allocation_loop import AllocationLoop
from rbk_sym.mpc.nmpc import NMPC
from rbk_sym.mpc.ocp_build import rk4_stage
from rbk_sym.mpc.on_estimates import Estimation
from rbk_sym.mpc.path_task import controller_task
from rbk_sym.mpc.scenario import Scenario, load_scenario
from rbk_sym.mpc.settings import DEFAULTS, NMPCSettings, Solver
from rbk_sym.progress import Progress

__all__ = ["BENCHMARK", "ClosedLoop", "benchmark_settings", "run_closed_loop", "run_scenario"]

#: Most closed-loop steps a run takes (ipopt needs about 0.1 s a step).
MAX_STEPS = 100_000
U_MAX = np.r_[2000.0, 2000.0, 2000.0, 5000.0, 5000.0, 5000.0]
Q_DIAG = np.r_[1.0, 1, 1, 10, 10, 10, 1, 1, 1, 1, 1, 1]
BENCHMARK: dict[str, Any] = {
    "x0": np.zeros(12),
    "reference": np.r_[10.0, 5.0, 0.0, 0.0, 0.0, np.pi / 4, np.zeros(6)],
    "steps": 50,
    "plant_substeps": 10,
}


def benchmark_settings(solver: Solver = "rti", **kw: Any) -> NMPCSettings:
    """The benchmark's horizon, weights and bounds for ``solver``."""
    base: dict[str, Any] = {
        "N": DEFAULTS.N, "dt": DEFAULTS.dt, "Q": Q_DIAG, "R": DEFAULTS.R(6),
        "P": DEFAULTS.P(Q_DIAG),
        "u_min": -U_MAX, "u_max": U_MAX, "solver": solver,
    }  # fmt: skip
    base.update(kw)
    return NMPCSettings(**base)


#: Each final error (the scenario's tolerance keys): the states that make it reported (any one
#: referenced) and its scale to the unit of the key.
MEASURES: dict[str, tuple[tuple[str, ...], float]] = {
    "position": (("x", "y"), 1.0), "heading_deg": (("psi",), 180 / np.pi),
    "speed": (("u",), 1.0), "depth": (("z",), 1.0),
}  # fmt: skip


@dataclass(kw_only=True)
class ClosedLoop:
    """What a closed-loop run did, step by step, and its figures.

    ``reference`` holds the reference of each step (rows, ``steps + 1``); ``tolerance`` the
    scenario's (``reached`` checks them at the end); ``referenced`` the states the scenario
    steers (``None``: every state), the only ones whose errors are reported and plotted.
    """

    solver: Solver
    t: np.ndarray
    X: np.ndarray
    U: np.ndarray
    solve_ms: np.ndarray
    iterations: np.ndarray
    reference: np.ndarray
    u_min: np.ndarray
    u_max: np.ndarray
    Q: np.ndarray
    R: np.ndarray
    #: The solver's status at each step, and whether it succeeded.
    statuses: tuple[str, ...] = ()
    successes: tuple[bool, ...] = ()
    state_names: tuple[str, ...] = ()
    input_names: tuple[str, ...] = ()
    tolerance: dict[str, float] | None = None
    referenced: tuple[str, ...] | None = None
    #: The sea and the wind the plant met (not the controller), if any
    sea: Sea | None = None
    wind: Wind | None = None
    #: With an estimator: its name, the estimates the controller saw (rows as ``X``) and the
    #: sensors' samples it rejected
    estimator: Literal["", "ekf", "mhe"] = ""
    X_hat: np.ndarray | None = None
    rejected: dict[str, int] | None = None
    #: With a ``[path]``: how well it was followed (:meth:`PathTask.figures`), its waypoints
    path: dict[str, Any] | None = None
    path_points: np.ndarray | None = None
    #: With an ``[allocation]``: its figures (U: the force the thrusters gave)
    allocation: dict[str, Any] | None = None

    @property
    def failed_steps(self) -> list[int]:
        """The steps (from 0) whose solve failed."""
        return [k for k, ok in enumerate(self.successes) if not ok]

    @property
    def closed_loop_cost(self) -> float:
        """``sum_k (x_k - r_k)' Q (x_k - r_k) + u_k' R u_k`` over the applied steps (heading wrapped)."""
        e = self.errors()[:-1]
        return float(
            np.einsum("ki,ij,kj->", e, self.Q, e) + np.einsum("ki,ij,kj->", self.U, self.R, self.U)
        )

    def errors(self) -> np.ndarray:
        """``x_k - r_k`` per step, the heading error as the smallest signed angle."""
        e = self.X - self.reference
        if "psi" in self.state_names:
            k = self.state_names.index("psi")
            e[:, k] = ssa(e[:, k])
        return e

    def is_referenced(self, name: str) -> bool:
        """True when the run steers state ``name`` (it has one)."""
        return name in self.state_names and (self.referenced is None or name in self.referenced)

    def final_errors(self) -> dict[str, float]:
        """Position (m), heading (deg), speed (m/s) and depth (m) errors at the end.

        Only what the scenario references: ``position`` when it steers x or y (the norm over
        the referenced of x, y, z), ``heading_deg`` psi, ``speed`` u, ``depth`` z.
        """
        e, n = self.errors()[-1], self.state_names
        out: dict[str, float] = {}
        for key, (states, scale) in MEASURES.items():
            if any(self.is_referenced(k) for k in states):
                # position: the norm over the referenced of x, y, z
                idx = [n.index(k) for k in (("x", "y", "z") if key == "position" else states)
                       if self.is_referenced(k)]  # fmt: skip
                out[key] = float(np.linalg.norm(e[idx]) * scale)
        return out

    @property
    def reached(self) -> bool:
        """Every tolerance of the scenario holds at the end (no tolerance: position <= 0.1 m)."""
        if self.path is not None:
            return bool(self.path["completed"]) and not self.failed_steps
        tol = self.tolerance or {"position": 0.1}
        fin = self.final_errors()
        return all(fin.get(k, 0.0) <= v for k, v in tol.items()) and not self.failed_steps

    def figures(self) -> dict[str, Any]:
        """The run's figures: solve times, iterations, cost, final errors, bound violation."""
        after_first = self.solve_ms[1:] if len(self.solve_ms) > 1 else self.solve_ms
        with np.errstate(invalid="ignore"):
            viol = np.maximum(self.U - self.u_max, self.u_min - self.U).max(initial=0.0)
        fin = self.final_errors()
        return {
            "solver": self.solver,
            "steps": len(self.U),
            "solve_ms": {"median": float(np.median(self.solve_ms)), "max": float(self.solve_ms.max()),
                         "max_after_first": float(after_first.max())},
            "iterations": {"median": float(np.median(self.iterations)), "max": int(self.iterations.max())},
            "closed_loop_cost": self.closed_loop_cost,
            "final_position_error": fin.get("position"),
            "final_heading_error_deg": fin.get("heading_deg"),
            "max_bound_violation": float(max(viol, 0.0)),
            "status_counts": dict(Counter(self.statuses)),
            "failed_steps": len(self.failed_steps),
            "final_errors": fin,
            "reached": self.reached,
            "final_state": dict(zip(self.state_names, map(float, self.X[-1]), strict=True)),
            "position_footprint_95": self.footprint(),
            "estimator": self.estimation_errors(),
            "path": self.path,
            "allocation": self.allocation,
            "mean_abs_input": dict(zip(self.input_names, map(float, np.abs(self.U).mean(axis=0)),
                                       strict=True)),
        }  # fmt: skip

    def estimation_errors(self) -> dict[str, Any] | None:
        """The estimator's errors over the run (None without one).

        ``position_error_max_m`` and ``_rms_m`` (horizontal), ``heading_error_max_deg``,
        ``velocity_error_rms`` (m/s), and the samples rejected by sensor.
        """
        if self.X_hat is None:
            return None
        from rbk_sym.estimation.run import state_errors

        out: dict[str, Any] = {"kind": self.estimator}
        out |= state_errors(self.X_hat, self.X, self.state_names)
        out["samples_rejected"] = dict(self.rejected or {})
        return out

    def footprint(self) -> float | None:
        """The 95th percentile of the horizontal position error (m) over the run's second half.

        Station keeping's figure (the radius it stays within once settled); None without x, y.
        """
        if not (self.is_referenced("x") and self.is_referenced("y")):
            return None
        n = self.state_names
        e = self.errors()[len(self.t) // 2 :]
        return float(np.percentile(np.hypot(e[:, n.index("x")], e[:, n.index("y")]), 95))


def _plant(
    scenario: Scenario, vessel: Vessel, ss: StateSpace, h: float, sea: Sea | None,
    wind: Wind | None,
) -> Any:  # fmt: skip
    """One RK4 step ``x_next = plant(x, u, theta, t)`` of the plant, in calm water or at sea."""
    if sea is None and wind is None:
        calm = rk4_stage(ss, h)
        return lambda x, u, th, t: calm(x, u, th)
    return _plant_at_sea(scenario.state_space(vessel, environment=True), h, sea, wind)


def _wind_feedforward(ss: StateSpace, wind: Wind | None) -> ca.Function:
    """``tau_wind(t, x)`` (6, {b}): the wind's loads at a state, the controller's known parameter."""
    if wind is None:
        raise ValueError("wind_feedforward: needs a [wind] in the scenario or the vessel")
    t, x = ca.SX.sym("t"), ca.SX.sym("x", ss.nx)
    return ca.Function("tau_wind", [t, x], [environment_loads(ss.state_names, t, x, None, wind)[2]])


def _plant_at_sea(ss: StateSpace, h: float, sea: Sea | None, wind: Wind | None) -> ca.Function:
    """One RK4 step ``x_next = F(x, u, theta, t)`` of the plant with the sea's and wind's loads.

    ``ss`` takes the controller's parameters then the environment's (``params`` ending in
    ``"environment"``); the loads are evaluated at each stage's time and state.
    """
    x, u = ca.SX.sym("x", ss.nx), ca.SX.sym("u", ss.n_u)
    th, t = ca.SX.sym("theta", ss.n_p - 6), ca.SX.sym("t")

    def f(xx: ca.SX, tt: ca.SX) -> ca.SX:
        w1, drift, wi, _ = environment_loads(ss.state_names, tt, xx, sea, wind)
        return ss.f(xx, u, ca.vertcat(th, w1 + drift + wi))

    return ca.Function("F", [x, u, th, t], [rk4_step(f, x, h, t)])


def _check_tolerance(scenario: Scenario, ss: StateSpace, s: NMPCSettings) -> None:
    """``ValueError`` for a tolerance on what the scenario does not steer."""

    def weight(W: Any, default: np.ndarray) -> np.ndarray:
        if W is None:
            return default
        W = np.asarray(W, dtype=float)
        return np.diag(W) if W.ndim == 1 else W

    Q = weight(s.Q, np.eye(ss.nx))
    ref = scenario.referenced(ss, Q, weight(s.P, Q))
    for key in scenario.tolerance:
        if not any(n in ref for n in MEASURES[key][0]):
            names = " or ".join(MEASURES[key][0])
            raise ValueError(
                f"tolerance.{key}: the scenario neither references nor weights {names}"
            )


def run_scenario(
    vessel: Vessel, scenario: Scenario, solver: Solver = "rti", steps: int | None = None,
    progress: TextIO | None = None, *, current: tuple[float, float] | None = None,
    controller: NMPC | None = None, settings: NMPCSettings | None = None,
    estimator: Estimator | None = None, guidance: str | None = None,
) -> ClosedLoop:  # fmt: skip
    """Run ``scenario`` on ``vessel`` with ``solver`` (``steps`` overrides the scenario's).

    ``current`` (m/s, rad) replaces the scenario's; ``controller`` reuses an NMPC built for it.
    ``estimator`` (none, ekf, mhe) replaces the scenario's: the controller sees the model's EKF
    or MHE (:mod:`rbk_sym.mpc.on_estimates`) on its sensors. A ``[path]``: by the path-following
    NMPC, or an LOS law (``guidance``) feeding it (:class:`~rbk_sym.mpc.path_task.PathTask`).
    An ``[allocation]``: the thrusters give the controller's tau (:class:`AllocationLoop`).
    """
    steps = scenario.steps if steps is None else steps
    if not 1 <= steps <= MAX_STEPS:
        raise ValueError(f"steps: must be from 1 to {MAX_STEPS} (got {steps})")
    warn_environment_fit(
        float(vessel.body.m), scenario.sea, scenario.wind, "scenario ", scenario.name
    )
    ss = scenario.state_space(vessel)
    ff = scenario.wind_feedforward  # the controller's model takes tau_env: the wind's loads
    ss_c = scenario.state_space(vessel, environment=ff)
    base = settings or scenario.settings(ss_c, solver)
    _check_tolerance(scenario, ss_c, base)
    theta, x = scenario.params(current), scenario.initial_state(ss)
    est = Estimation(scenario, ss, x, theta, estimator)  # its errors before the build
    task = controller_task(scenario, ss_c, base.dt, guidance)
    ctrl = controller or NMPC(task.controller_model(), task.controller_settings(base))
    ctrl.reset()
    o = ctrl.ocp
    dt, N, sub = o.settings.dt, o.dims.N, scenario.plant_substeps
    sea, wind = scenario.weather(vessel)
    known = _wind_feedforward(ss, wind) if ff else None
    plant = _plant(scenario, vessel, ss, dt / sub, sea, wind)
    rng = np.random.default_rng(np.random.SeedSequence(scenario.seed).spawn(2)[1])
    Rall = scenario.step_references(ss, dt, N, steps)
    X, U, T, It, St, Ok, seen_refs = [x], [], [], [], [], [], []
    u_prev = np.zeros(o.dims.n_u)
    alloc = AllocationLoop(scenario.allocation, vessel, dt) if scenario.allocation else None
    bar = Progress(progress)
    for k in range(steps):
        seen = est.seen(x)
        th_c = theta if known is None else np.r_[theta, np.asarray(known(dt * k, seen)).ravel()]
        R_k = task.references(seen, Rall[k : k + N + 1])
        seen_refs.append(R_k[0, : ss.nx])
        u_c, info = ctrl.solve(task.seen(seen), R_k, u_prev=u_prev, params=th_c)
        u = task.plant_input(u_c)
        u = u if alloc is None else alloc.force(dt * k, u)  # the force the thrusters give
        u_plant = u * (1 + scenario.input_noise * rng.normal(size=u.size))  # 0: u itself
        for i in range(sub):
            x = np.asarray(plant(x, u_plant, theta, dt * (k + i / sub))).ravel()
            est.step(dt * (k + (i + 1) / sub), x, u)
        if not np.all(np.isfinite(x)):
            bar.done()  # the error starts a line of its own
            raise _diverged(k, steps, ctrl.settings.solver, info.status)
        X.append(x)
        est.record()
        task.record(x)
        U.append(u)
        u_prev = u_c
        T.append(info.solve_ms)
        It.append(info.iterations)
        St.append(info.status)
        Ok.append(info.success)
        bar.update(f"{ctrl.settings.solver}: step {k + 1}/{steps}, {info.solve_ms:.2f} ms")
    bar.done()
    Xa, nu, nx = np.array(X), ss.n_u, ss.nx  # the craft's (a path's s and v_s: the controller's)
    ref, referenced = _references(task, scenario, ss, o, Rall[: steps + 1], seen_refs, Xa)
    Q, R = o.cost.Q[:nx, :nx], o.cost.R[:nu, :nu]
    run = ClosedLoop(solver=ctrl.settings.solver, t=dt * np.arange(steps + 1), X=Xa, U=np.array(U),
                      solve_ms=np.array(T), iterations=np.array(It), reference=ref, u_min=o.constraints.u_lo[:nu],
                      u_max=o.constraints.u_hi[:nu], Q=Q, R=R, statuses=tuple(St), successes=tuple(Ok), state_names=ss.state_names,
                      input_names=ss.input_names, tolerance=scenario.tolerance, referenced=referenced, sea=sea, wind=wind,
                      estimator=est.kind, X_hat=est.X_hat(), rejected=est.rejected(), path=task.figures(dt),
                      path_points=task.points)  # fmt: skip
    return run if alloc is None else alloc.attach(run)


def _references(task: Any, scenario: Scenario, ss: StateSpace, o: Any, R: np.ndarray,
                seen: list[np.ndarray], X: np.ndarray) -> tuple[np.ndarray, tuple[str, ...]]:  # fmt: skip
    """The reference of each step the run reports, and the states it references.

    The scenario's (``R``), or on a path the references the controller was given (an LOS
    law's), step by step; the heading's taken nearest the heading, as the controller saw it.
    """
    nx = ss.nx
    referenced = task.referenced()
    if referenced is None:
        ref = R.copy()
        referenced = scenario.referenced(ss, o.cost.Q[:nx, :nx], o.cost.P[:nx, :nx])
    else:
        ref = np.array([*seen, seen[-1]])
    if o.model.heading is not None:
        h = o.model.heading
        ref[:, h] = X[:, h] + ssa(ref[:, h] - X[:, h])
    return ref, referenced


def _diverged(k: int, steps: int, solver: Solver, status: str) -> NumericalError:
    """The error of a plant state gone non-finite at step ``k``."""
    return NumericalError(
        f"the closed loop diverged at step {k + 1} of {steps}: the plant state is not finite "
        f"({solver} status {status!r}); the scenario's bounds and weights do not suit this vessel"
    )


def run_closed_loop(
    craft: MarineCraft | None = None,
    solver: Solver = "rti",
    steps: int = BENCHMARK["steps"],
    settings: NMPCSettings | None = None,
    progress: TextIO | None = None,
) -> ClosedLoop:
    """The benchmark closed loop with ``solver`` for ``steps`` steps (on ``craft`` if given)."""
    vessel = load_vessel("nmpc_benchmark")
    if craft is not None:
        from dataclasses import replace

        vessel = replace(vessel, craft=craft, body=craft.body)
    scenario = load_scenario("nmpc_benchmark")
    s = settings or scenario.settings(scenario.state_space(vessel), solver)
    return run_scenario(vessel, scenario, s.solver, steps, progress, settings=s)
