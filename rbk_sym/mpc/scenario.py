"""NMPC scenarios (TOML): a vessel's model, a reference, horizon, weights, bounds, current.

Format (every key but ``name`` and ``[reference]`` optional; states and inputs by name, an
angle as ``<name>_deg``; a name left out of a table is 0)::

    name = "otter_turn"
    dofs = "3dof"                     # 3dof | 4dof | 6dof (Euler)
    inputs = "actuators"              # the vessel's [[actuators]] (thrusts, azimuth angles),
                                      # or "tau" (generalized forces in the model's DOFs)
    N = 20                            # horizon (intervals)
    dt = 0.1                          # s
    steps = 150                       # closed-loop steps
    plant_substeps = 10               # RK4 substeps of the simulated plant per step
    solver_options = {}               # passed to the solver

    [x0]                              # initial state (default: rest at the origin)
    psi_deg = 0.0
    [reference]
    kind = "setpoint"                 # setpoint: one state (its values below)
    u = 1.5                           #   by name, e.g. psi_deg = 90.0
    # kind = "trajectory": t = [0, 10, 20] and a list per state, linear in between
    # kind = "waypoints": points = [[x, y], ...] (m, {n}), speed = 1.0 (m/s): the path at
    #   that speed, heading along each leg
    [weights]
    Q = {psi = 10.0, u = 1.0}         # per state (default 0); P = terminal (default 10 Q)
    R = 1e-4                          # a number for every input, or a table by input name
    S = 1e-3                          # input-change weight (optional)
    [bounds]                          # default: the actuators' limits and rates
    u_min = {X = -100.0}  u_max = {X = 100.0}  du_max = {X = 50.0}   # per second
    xs_min = {z = -0.2}   xs_max = {z = 0.2}   # soft state bounds
    [current]                         # an online parameter: the controller is told it
    speed = 0.5                       # m/s
    direction_deg = 45.0              # where the current goes, in {n}
    [tolerance]                       # "reached" at the end: every one given holds
    position = 0.5                    # m, over the position states of the model
    heading_deg = 3.0
    speed = 0.05                      # m/s, |u - u_ref|
    depth = 0.2                       # m, |z - z_ref| (6dof)
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any, Literal

import numpy as np

from rbk_sym.io.environment_sections import parse_waves, parse_wind
from rbk_sym.io.paths import read_input_text
from rbk_sym.io.ranges import check_ranges
from rbk_sym.io.schema import SCENARIO
from rbk_sym.io.sensor_section import ESTIMATORS, EstimatorTuning, parse_estimation
from rbk_sym.marine.craft import StateSpace
from rbk_sym.marine.sea import Sea, Wind
from rbk_sym.marine.sensors import Sensor
from rbk_sym.marine.vessel import Vessel
from rbk_sym.mpc.allocation_loop import AllocationSpec, parse_allocation
from rbk_sym.mpc.path_task import PathSpec, parse_path
from rbk_sym.mpc.scenario_tables import by_name, reference_rows
from rbk_sym.mpc.settings import DEFAULTS, NMPCSettings, Solver
from rbk_sym.names import Dofs
from rbk_sym.validation import check_text

__all__ = ["ESTIMATORS", "SHIPPED_SCENARIOS", "Scenario", "default_scenario", "load_scenario",
           "parse_scenario"]  # fmt: skip

SHIPPED_SCENARIOS: tuple[str, ...] = tuple(
    sorted(
        f.name.removesuffix(".toml")
        for f in resources.files("rbk_sym").joinpath("scenarios").iterdir()
        if f.name.endswith(".toml")
    )
)
_TOP = SCENARIO[""].allowed()
_TOL = tuple(k.name for k in SCENARIO["tolerance"].keys)


@dataclass(kw_only=True, frozen=True, eq=False)
class Scenario:
    """A parsed scenario (see the module's format); tables keep their raw, checked values."""

    name: str
    description: str
    dofs: Dofs
    inputs: str
    N: int
    dt: float
    steps: int
    plant_substeps: int
    x0: dict[str, float]
    reference: dict[str, Any]
    weights: dict[str, Any]
    bounds: dict[str, Any]
    current: tuple[float, float] | None
    tolerance: dict[str, float]
    solver_options: dict[str, Any] = field(default_factory=dict)
    #: A sea and a wind the plant sees (the controller does not): disturbances (None: calm).
    sea: Sea | None = field(default=None, repr=False)
    wind: Wind | None = field(default=None, repr=False)
    #: The plant's sensors and the estimator the controller sees them through ("" none)
    sensors: tuple[Sensor, ...] = ()
    estimator: Literal["", "ekf", "mhe"] = ""
    #: Relative noise on the plant's inputs (a standard deviation, drawn each step) and the
    #: seed of it and of the sensors
    input_noise: float = 0.0
    seed: int = 1
    #: The controller takes the wind's loads at the state it sees as a known parameter
    wind_feedforward: bool = False
    #: The estimator's ``[estimation]``
    estimation: EstimatorTuning = field(default_factory=EstimatorTuning)
    #: A path to follow (``[path]``), and how
    path: PathSpec | None = None
    #: The controller's RK4 steps per interval (a long dt on a fast craft needs more than 1)
    substeps: int = 1
    #: ``[allocation]``: the controller's tau allocated over the vessel's thrusters
    allocation: AllocationSpec | None = None

    # --- the model and the controller ---------------------------------------------------
    def state_space(self, vessel: Vessel, environment: bool = False) -> StateSpace:
        """The controller's (and the plant's) model of ``vessel`` for this scenario.

        ``environment``: the plant's, with the sea's and wind's loads as the last parameters.
        """
        if self.inputs == "actuators" and vessel.actuators is None:
            raise ValueError(
                f"inputs: scenario {self.name!r} commands actuators, and vessel "
                f"{vessel.name!r} has no [[actuators]] section"
            )
        acts = vessel.actuators if self.inputs == "actuators" else None
        params: tuple[str, ...] = ("current",) if self.current is not None else ()
        params += ("environment",) if environment else ()
        return vessel.model.state_space("SX", dofs=self.dofs, params=params, actuators=acts)

    def weather(self, vessel: Vessel) -> tuple[Sea | None, Wind | None]:
        """The sea and the wind the plant meets: the scenario's, else the vessel file's."""
        sea = self.sea if self.sea is not None else vessel.sea
        return sea, self.wind if self.wind is not None else vessel.wind

    def params(self, current: tuple[float, float] | None = None) -> np.ndarray:
        """The online parameters: ``[V_c, beta_c]`` (m/s, rad), or none."""
        c = current if current is not None else self.current
        return np.zeros(0) if c is None else np.array([c[0], c[1]], dtype=float)

    def settings(self, ss: StateSpace, solver: Solver) -> NMPCSettings:
        """The NMPC settings: weights and bounds by name, defaults from the actuators."""
        nx_names, u_names = ss.state_names, ss.input_names
        w, b = self.weights, self.bounds
        Q = by_name(w.get("Q", {}), nx_names, "weights.Q", 0.0)
        P = by_name(w["P"], nx_names, "weights.P", 0.0) if "P" in w else DEFAULTS.P(Q)
        R = by_name(w.get("R", DEFAULTS.R_scale), u_names, "weights.R", 0.0)
        S = by_name(w["S"], u_names, "weights.S", 0.0) if "S" in w else None
        lo, hi, rate = (None, None, None)
        if ss.actuators is not None:
            lo, hi, rate = ss.actuators.bounds()
        u_lo = by_name(b["u_min"], u_names, "bounds.u_min", -np.inf) if "u_min" in b else lo
        u_hi = by_name(b["u_max"], u_names, "bounds.u_max", np.inf) if "u_max" in b else hi
        du = by_name(b["du_max"], u_names, "bounds.du_max", np.inf) if "du_max" in b else rate
        if du is not None and not np.any(np.isfinite(du)):
            du = None
        if u_lo is None or u_hi is None:
            raise ValueError('bounds: u_min and u_max are needed with inputs = "tau"')
        xs = {k: by_name(b[k], nx_names, f"bounds.{k}", np.inf if k == "xs_max" else -np.inf)
              for k in ("xs_min", "xs_max") if k in b}  # fmt: skip
        return NMPCSettings(N=self.N, dt=self.dt, Q=Q, R=R, P=P, S=S, u_min=u_lo, u_max=u_hi,
                            du_max=du, xs_min=xs.get("xs_min"), xs_max=xs.get("xs_max"),
                            solver=solver, solver_options=dict(self.solver_options),
                            substeps=self.substeps)  # fmt: skip

    # --- states ---------------------------------------------------------------------------
    def initial_state(self, ss: StateSpace) -> np.ndarray:
        """``x0`` from the ``[x0]`` table (rest at the origin by default)."""
        return by_name(self.x0, ss.state_names, "x0", 0.0)

    def reference_at(self, ss: StateSpace, t: np.ndarray) -> np.ndarray:
        """The reference state at the times ``t`` (rows), from ``[reference]``."""
        return reference_rows(self.reference, ss.state_names, np.atleast_1d(t))

    def referenced(self, ss: StateSpace, Q: np.ndarray, P: np.ndarray) -> tuple[str, ...]:
        """The states the scenario steers: named by its reference, or weighted in ``Q`` or ``P``.

        A state neither named nor weighted is free (an AUV's x and y on its way to a depth):
        its error is not the controller's, so it is not reported or plotted.
        """
        ref = self.reference
        if ref["kind"] == "waypoints":
            named = {"x", "y", "psi", "u"}
        else:
            named = {k.removesuffix("_deg") for k in ref if k not in ("kind", "t")}
        weighted = {n for i, n in enumerate(ss.state_names) if Q[i, i] > 0 or P[i, i] > 0}
        return tuple(n for n in ss.state_names if n in named | weighted)

    def step_references(self, ss: StateSpace, dt: float, N: int, steps: int) -> np.ndarray:
        """The reference at each step's time ``k dt``: ``steps + N + 1`` rows.

        Step ``k``'s horizon is rows ``k .. k + N``.
        """
        return self.reference_at(ss, dt * np.arange(steps + 1 + N))


def _int(d: dict[str, Any], key: str, default: int, lo: int, hi: int) -> int:
    v = d.get(key, default)
    if isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= hi:
        raise ValueError(f"{key}: must be an integer from {lo} to {hi} (got {v!r})")
    return v


def _flag(d: dict[str, Any], key: str, allowed: bool) -> bool:
    v = d.get(key, False)
    if not isinstance(v, bool):
        raise ValueError(f"{key}: must be true or false (got {v!r})")
    if v and not allowed:
        raise ValueError(f"{key}: needs the scenario's [wind]")
    return v


def _table(d: dict[str, Any], key: str) -> dict[str, Any]:
    v = d.get(key, {})
    if not isinstance(v, dict):
        raise ValueError(f"{key}: must be a table ([{key}])")
    return v


def _checkreference_rows(ref: dict[str, Any]) -> None:
    kind = ref.get("kind")
    if kind not in ("setpoint", "trajectory", "waypoints"):
        raise ValueError(
            f"reference.kind: must be setpoint, trajectory or waypoints (got {kind!r})"
        )
    by_name = {k: v for k, v in ref.items() if k not in ("kind", "t", "points", "speed")}
    for k, v in by_name.items():  # the states by name: numbers, or lists of them in time
        vals = v if kind == "trajectory" and isinstance(v, list) else [v]
        if kind == "trajectory" and not isinstance(v, list):
            raise ValueError(
                f"reference.{k}: must be a list of numbers, one per time in reference.t"
            )
        for x in vals:
            if isinstance(x, bool) or not isinstance(x, int | float) or not math.isfinite(x):
                raise ValueError(f"reference.{k}: must hold finite numbers (got {x!r})")
        if kind == "trajectory" and isinstance(ref.get("t"), list) and len(v) != len(ref["t"]):
            raise ValueError(
                f"reference.{k}: must have one value per time in reference.t ({len(ref['t'])}); "
                f"got {len(v)}"
            )
    if kind == "trajectory":
        ts = ref.get("t")
        if not isinstance(ts, list) or len(ts) < 2 or np.any(np.diff(np.asarray(ts, float)) <= 0):
            raise ValueError("reference.t: must be two or more increasing times (s)")
    if kind == "waypoints":
        pts = ref.get("points")
        ok = (
            isinstance(pts, list)
            and len(pts) >= 2
            and all(isinstance(p, list) and len(p) == 2 for p in pts)
        )
        if not ok:
            raise ValueError("reference.points: must be two or more [x, y] points (m)")
        if np.any(np.linalg.norm(np.diff(np.asarray(pts, float), axis=0), axis=1) <= 0):
            raise ValueError("reference.points: consecutive points must differ")
        sp = ref.get("speed")
        if isinstance(sp, bool) or not isinstance(sp, int | float) or not sp > 0:
            raise ValueError(f"reference.speed: must be a number > 0 (m/s) (got {sp!r})")
        extra = sorted(set(ref) - SCENARIO["reference"].allowed("waypoints"))
        if extra:
            raise ValueError(f'reference.{extra[0]}: not used with kind = "waypoints"')


def parse_scenario(text: str, source: str = "<string>") -> Scenario:
    """Parse and check a scenario; errors name ``source`` and the field."""
    try:
        try:
            d = tomllib.loads(text)
        except tomllib.TOMLDecodeError as e:
            raise ValueError(f"not valid TOML ({e})") from None
        unknown = sorted(set(d) - _TOP)
        if unknown:
            raise ValueError(f"{unknown[0]}: unknown key (allowed: {', '.join(sorted(_TOP))})")
        check_ranges(d, SCENARIO)
        name = check_text(d.get("name"), "name")
        check_text(d.get("description", ""), "description", empty=True)
        dofs, inputs = d.get("dofs", "6dof"), d.get("inputs", "tau")
        if dofs not in ("3dof", "4dof", "6dof"):
            raise ValueError(f"dofs: must be 3dof, 4dof or 6dof (got {dofs!r})")
        if inputs not in ("tau", "actuators"):
            raise ValueError(f'inputs: must be "tau" or "actuators" (got {inputs!r})')
        dt = d.get("dt", DEFAULTS.dt)
        if isinstance(dt, bool) or not isinstance(dt, int | float) or not 0 < dt <= 60:
            raise ValueError(f"dt: must be a number in (0, 60] s (got {dt!r})")
        if "reference" not in d and "path" not in d:
            raise ValueError("reference: required (or a [path] to follow)")
        ref = _table(d, "reference") if "reference" in d else {"kind": "setpoint"}
        _checkreference_rows(ref)
        path = parse_path(d["path"]) if "path" in d else None
        cur = _table(d, "current")
        current = None
        if cur:
            keys = [k.name for k in SCENARIO["current"].keys]
            extra = sorted(set(cur) - set(keys))
            if extra:
                raise ValueError(f"current.{extra[0]}: unknown key ({', '.join(keys)})")
            sp, di = cur.get("speed", 0.0), cur.get("direction_deg", 0.0)
            if not all(isinstance(v, int | float) and not isinstance(v, bool) for v in (sp, di)):
                raise ValueError("current: speed (m/s) and direction_deg must be numbers")
            if not np.isfinite(di):
                raise ValueError(f"current.direction_deg: must be finite (got {di!r})")
            if not 0 <= sp <= 10:
                raise ValueError(f"current.speed: must be from 0 to 10 m/s (got {sp})")
            current = (float(sp), float(np.radians(di)))
        tol = _table(d, "tolerance")
        for k, v in tol.items():
            if k not in _TOL:
                raise ValueError(f"tolerance.{k}: unknown key (allowed: {', '.join(_TOL)})")
            if isinstance(v, bool) or not isinstance(v, int | float) or not 0 < v < np.inf:
                raise ValueError(f"tolerance.{k}: must be a finite number > 0 (got {v!r})")
        opts = d.get("solver_options", {})
        if not isinstance(opts, dict):
            raise ValueError("solver_options: must be a table")
        for t in ("weights", "bounds", "x0"):
            _table(d, t)
        for t in ("weights", "bounds"):
            keys = [k.name for k in SCENARIO[t].keys]
            bad = sorted(set(_table(d, t)) - set(keys))
            if bad:
                raise ValueError(f"{t}.{bad[0]}: unknown key ({', '.join(keys)})")
        sea = parse_waves(d["waves"], source) if "waves" in d else None
        wind = parse_wind(d["wind"]) if "wind" in d else None
        sensors, estimator, tuning = parse_estimation(d)
        allocation = parse_allocation(d["allocation"]) if "allocation" in d else None
        if allocation is not None and (inputs, dofs) != ("tau", "3dof"):
            raise ValueError('allocation: needs inputs = "tau" and dofs = "3dof" (X, Y, N)')
        return Scenario(
            name=name, description=str(d.get("description", "")), dofs=dofs, inputs=inputs, N=_int(d, "N", DEFAULTS.N, 1, 500),
            dt=float(dt), steps=_int(d, "steps", 100, 1, 100_000), plant_substeps=_int(d, "plant_substeps", 10, 1, 1000),
            x0=_table(d, "x0"), reference=ref, weights=_table(d, "weights"), bounds=_table(d, "bounds"), current=current,
            tolerance={k: float(v) for k, v in tol.items()}, solver_options=opts, sea=sea, wind=wind, sensors=sensors, estimator=estimator,
            input_noise=float(d.get("input_noise", 0.0)), seed=_int(d, "seed", 1, 0, 10**9),
            wind_feedforward=_flag(d, "wind_feedforward", "wind" in d), estimation=tuning, path=path,
            substeps=_int(d, "substeps", 1, 1, 100), allocation=allocation,
        )  # fmt: skip
    except ValueError as e:
        raise ValueError(f"{source}: {e}") from None


def load_scenario(path: str | Path) -> Scenario:
    """A scenario file, or a shipped scenario by name (:data:`SHIPPED_SCENARIOS`)."""
    p = Path(path)
    if not p.exists() and str(path) in SHIPPED_SCENARIOS:
        return _shipped(str(path))
    return parse_scenario(read_input_text(p, "scenario", 1 << 20), str(p))


def _shipped(name: str) -> Scenario:
    text = resources.files("rbk_sym").joinpath("scenarios", f"{name}.toml").read_text("utf-8")
    return parse_scenario(text, f"<built-in scenario {name}.toml>")


def default_scenario(vessel: Vessel) -> Scenario:
    """The shipped scenario sized to a shipped vessel (``ValueError`` for other vessels)."""
    if vessel.shipped and vessel.shipped in SHIPPED_SCENARIOS:
        return _shipped(vessel.shipped)
    raise ValueError(
        f"scenario: none given, and only shipped vessels have a default (vessel {vessel.name!r} "
        f"is not one); give a scenario file or a shipped scenario's name "
        f"({', '.join(SHIPPED_SCENARIOS)})"
    )
