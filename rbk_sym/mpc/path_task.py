"""A scenario's ``[path]``: what the closed loop follows, how, and how well it did.

::

    [path]
    points = [[0, 0], [0, 200], [150, 200]]   # [x, y] or [x, y, z] in {n} (m); or lawn_mower
    lawn_mower = {origin = [0, 0], heading_deg = 0, length = 100, spacing = 20, lanes = 4,
                  turn_points = 8}          # half-circle turns; depth, depth_step: 3-D
    intermediate = 2        # MSS's addIntermediateWaypoints(wpt, 2) (2-D)
    R_switch = 5.0          # m: the waypoint switch (the LOS laws), under the shortest leg
    speed = 1.4             # m/s along the path
    follow = "nmpc"         # nmpc (path-following NMPC) | los | ilos | alos (LOS outer loop)
    w_path = 1.0            # the path-following NMPC's weights (1/m^2, s^2/m^2)
    w_speed = 10.0
    Delta_h = 10.0          # the LOS laws' parameters (MSS's names)

:class:`PathTask` builds the controller's model (augmented for the path-following NMPC,
:mod:`rbk_sym.mpc.path_following`) and, for an LOS law, sets each step's heading (and pitch)
and speed references from :class:`~rbk_sym.guidance.los.LOSGuidance`; it records the craft's
errors against the legs: ``"path": {cross_track_rms_m, cross_track_max_m,
along_track_speed_rms, completed}`` (the errors after the first leg, where the start's
transient is over; completed: within ``R_switch`` of the last waypoint, or past it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from rbk_sym.guidance.los import LAWS, LOSGuidance, LOSSettings
from rbk_sym.guidance.mss import addIntermediateWaypoints
from rbk_sym.guidance.paths import WaypointPath, lawn_mower
from rbk_sym.io.schema import LAWN_MOWER_KEYS
from rbk_sym.marine.state_space import StateSpace
from rbk_sym.mpc.path_following import PathCost, augmented_state_space, path_settings
from rbk_sym.mpc.settings import NMPCSettings
from rbk_sym.validation import check_table

__all__ = ["FOLLOW", "PathSpec", "PathTask", "SetpointTask", "controller_task", "parse_path"]

#: How a path is followed
FOLLOW = ("nmpc", *LAWS)
_LOS_KEYS = ("Delta_h", "Delta_v", "gamma_h", "gamma_v", "kappa", "M_theta_deg")
_KEYS = ("points", "lawn_mower", "intermediate", "R_switch", "speed", "follow", "w_path",
         "w_speed", *_LOS_KEYS)  # fmt: skip


@dataclass(frozen=True, eq=False)
class PathSpec:
    """A parsed ``[path]``: the path, the NMPC's cost, the LOS settings and how to follow."""

    path: WaypointPath
    cost: PathCost
    los: LOSSettings
    follow: str


def _num(t: dict[str, Any], k: str, default: float) -> float:
    v = t.get(k, default)
    if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
        raise ValueError(f"path.{k}: must be a finite number (got {v!r})")
    return float(v)


def _points(t: dict[str, Any]) -> np.ndarray:
    if ("points" in t) == ("lawn_mower" in t):
        raise ValueError("path: give points or lawn_mower (one of them)")
    if "lawn_mower" in t:
        m = check_table(t["lawn_mower"], "path.lawn_mower", LAWN_MOWER_KEYS)
        lanes = m.get("lanes", 2)
        if isinstance(lanes, bool) or not isinstance(lanes, int) or not 1 <= lanes <= 1000:
            raise ValueError(
                f"path.lawn_mower.lanes: must be an integer from 1 to 1000 (got {lanes!r})"
            )
        o = m.get("origin", [0.0, 0.0])
        if not (isinstance(o, list) and len(o) == 2 and all(isinstance(v, int | float) for v in o)):
            raise ValueError("path.lawn_mower.origin: must be [x, y] (m)")
        nums = {k: _num(m, k, d) for k, d in (("heading_deg", 0.0), ("length", 100.0),
                                             ("spacing", 20.0), ("depth_step", 0.0))}  # fmt: skip
        depth = _num(m, "depth", 0.0) if "depth" in m else None
        turns = m.get("turn_points", 0)
        if isinstance(turns, bool) or not isinstance(turns, int):
            raise ValueError(f"path.lawn_mower.turn_points: must be an integer (got {turns!r})")
        try:
            return lawn_mower(o, nums["heading_deg"], nums["length"], nums["spacing"], lanes,
                              depth, nums["depth_step"], turns)  # fmt: skip
        except ValueError as e:
            raise ValueError(f"path.lawn_mower.{e}") from None
    p = t["points"]
    ok = isinstance(p, list) and p and all(
        isinstance(q, list) and len(q) == len(p[0]) and len(q) in (2, 3)
        and all(isinstance(v, int | float) and not isinstance(v, bool) for v in q) for q in p
    )  # fmt: skip
    if not ok:
        raise ValueError("path.points: must be a list of [x, y] or [x, y, z] (m), all alike")
    return np.array(p, dtype=float)


def parse_path(t: Any) -> PathSpec:
    """``[path]`` as a :class:`PathSpec`; ``ValueError`` naming the key (``path.<key>: ...``)."""
    t = check_table(t, "path", _KEYS)
    P = _points(t)
    mult = t.get("intermediate", 1)
    if isinstance(mult, bool) or not isinstance(mult, int) or not 1 <= mult <= 100:
        raise ValueError(f"path.intermediate: must be an integer from 1 to 100 (got {mult!r})")
    if P.shape[0] < 2:
        raise ValueError("path.points: must be 2 or more waypoints of [x, y] or [x, y, z] (m)")
    try:
        if mult > 1:
            if P.shape[1] != 2:
                raise ValueError("intermediate: MSS's addIntermediateWaypoints is 2-D")
            d = addIntermediateWaypoints({"pos": {"x": P[:, 0], "y": P[:, 1]}}, mult)
            P = np.c_[d["pos"]["x"], d["pos"]["y"]]
        path = WaypointPath(P, _num(t, "R_switch", 5.0))
        cost = PathCost(_num(t, "speed", 1.0), _num(t, "w_path", 1.0), _num(t, "w_speed", 10.0))
        cost.validate()
        los = LOSSettings(law=t.get("follow", "alos") if t.get("follow") in LAWS else "alos",
                          **{k: _num(t, k, getattr(LOSSettings, k)) for k in _LOS_KEYS})  # fmt: skip
        los.validate()
    except ValueError as e:
        msg = str(e).removeprefix("path.")
        raise ValueError(f"path.{msg}") from None
    follow = t.get("follow", "nmpc")
    if follow not in FOLLOW:
        raise ValueError(f"path.follow: must be one of {', '.join(FOLLOW)} (got {follow!r})")
    return PathSpec(path, cost, los, follow)


#: The states the path (or an LOS law) sets: the path-following NMPC weights them by the path
_GUIDED = ("x", "y", "z", "psi", "theta", "u")


def _without(W: Any, idx: list[int]) -> Any:
    """A weight (vector or matrix) with the rows and columns ``idx`` zero."""
    if W is None:
        return None
    a = np.array(W, dtype=float)
    if a.ndim == 2:
        a[idx, :] = 0.0
        a[:, idx] = 0.0
    else:
        a[idx] = 0.0
    return a


class PathTask:
    """The closed loop's side of following ``spec`` with the model ``ss`` (see the module).

    ``follow`` overrides the spec's (``--guidance``).
    """

    def __init__(self, spec: PathSpec, ss: StateSpace, dt: float, follow: str | None = None):
        self.spec, self.ss = spec, ss
        self.follow = follow or spec.follow
        if self.follow not in FOLLOW:
            raise ValueError(
                f"--guidance: must be one of {', '.join(FOLLOW)} (got {self.follow!r})"
            )
        names = ss.state_names
        need = ("x", "y", "z")[: spec.path.dim] + (("psi", "u") if self.follow != "nmpc" else ())
        missing = [n for n in need if n not in names]
        if missing:
            raise ValueError(f"path: following it needs the states {', '.join(need)} (the "
                             f"model has {', '.join(names)})")  # fmt: skip
        self._pos = [names.index(n) for n in ("x", "y", "z")[: spec.path.dim]]
        self.guidance = None
        if self.follow != "nmpc":
            los = replace(spec.los, law=self.follow)
            self.guidance = LOSGuidance(spec.path, los, dt)
        self.leg, self.s = 0, 0.0
        self.cross: list[float] = []
        self.legs: list[int] = []
        self.progress: list[float] = []

    @property
    def points(self) -> np.ndarray:
        """The path's waypoints (rows of x, y[, z], m)."""
        return self.spec.path.points

    # --- the controller --------------------------------------------------------------------
    def controller_model(self) -> StateSpace:
        """The controller's model: the craft's, with ``s`` and ``v_s`` for the NMPC."""
        return augmented_state_space(self.ss) if self.follow == "nmpc" else self.ss

    def controller_settings(self, base: NMPCSettings) -> NMPCSettings:
        """The settings of :meth:`controller_model` from the scenario's ``base``."""
        # the path-following NMPC: positions, heading, pitch and speed are the path's, not Q's;
        # an LOS law: the positions (it steers them by the heading, pitch and speed it sets)
        names = _GUIDED if self.follow == "nmpc" else ("x", "y", "z")
        guided = [i for i, n in enumerate(self.ss.state_names) if n in names]
        base = replace(base, Q=_without(base.Q, guided), P=_without(base.P, guided))
        if self.follow == "nmpc":
            return path_settings(self.ss, base, self.spec.path, self.spec.cost)
        return base

    def seen(self, x: np.ndarray) -> np.ndarray:
        """The controller's state for the craft's (seen) ``x``.

        ``[x; s]`` for the path-following NMPC, ``s`` the craft's progress along the legs.
        """
        e = self.spec.path.errors(x[self._pos], self.leg)
        self.leg, self.s = e.leg, e.progress
        return np.r_[x, self.s] if self.follow == "nmpc" else x

    def referenced(self) -> tuple[str, ...] | None:
        """The states whose references the run reports and plots.

        The LOS law's heading and speed (and pitch on a 3-D path); none for the path-following
        NMPC, whose reference is the path itself (its measures: :meth:`figures`).
        """
        if self.guidance is None:
            return ()
        sets = ("psi", "u", "theta") if self.spec.path.dim == 3 else ("psi", "u")
        return tuple(n for n in self.ss.state_names if n in sets)

    def references(self, x: np.ndarray, R: np.ndarray) -> np.ndarray:
        """The horizon's references ``R`` (rows), the LOS law's heading, pitch and speed set."""
        if self.guidance is None:
            return np.zeros((R.shape[0], R.shape[1] + 1))
        names = self.ss.state_names
        g = self.guidance.step(*[float(x[i]) for i in self._pos])
        R = R.copy()
        R[:, names.index("psi")] = g.psi
        R[:, names.index("u")] = self.spec.cost.U
        if "theta" in names and self.spec.path.dim == 3:
            R[:, names.index("theta")] = g.theta
        return R

    def plant_input(self, u: np.ndarray) -> np.ndarray:
        """The craft's inputs of the controller's (``v_s`` dropped)."""
        return u[: self.ss.n_u]

    # --- the record ------------------------------------------------------------------------
    def record(self, x: np.ndarray) -> None:
        """The craft's errors against the legs after a step."""
        e = self.spec.path.errors(x[self._pos], self.leg)
        self.cross.append(math.hypot(e.cross, e.vertical))
        self.legs.append(e.leg)
        self.progress.append(e.progress)

    def figures(self, dt: float) -> dict[str, Any]:
        """How well the path was followed (the keys of ``"path"`` in ``nmpc --json``).

        ``cross_track_rms_m``, ``cross_track_max_m`` (after the first leg),
        ``along_track_speed_rms`` (m/s about the path's speed), ``completed``, ``follow``.
        """
        p = self.spec.path
        c, legs = np.asarray(self.cross), np.asarray(self.legs)
        on = legs >= 1 if np.any(legs >= 1) else np.ones(c.size, dtype=bool)
        v = np.diff(np.r_[0.0, self.progress]) / dt
        last = self.progress[-1] if self.progress else 0.0
        return {
            "cross_track_rms_m": float(np.sqrt(np.mean(c[on] ** 2))) if c.size else None,
            "cross_track_max_m": float(np.abs(c[on]).max()) if c.size else None,
            "along_track_speed_rms": float(np.sqrt(np.mean((v - self.spec.cost.U) ** 2)))
            if v.size else None,
            "completed": bool(last >= p.length - p.R_switch),
            "follow": self.follow,
        }  # fmt: skip


class SetpointTask:
    """:class:`PathTask`'s interface without a path: the scenario's references, as they are."""

    #: No path
    points = None

    def __init__(self, ss: StateSpace) -> None:
        self.ss = ss

    def controller_model(self) -> StateSpace:
        """The craft's model."""
        return self.ss

    def controller_settings(self, base: NMPCSettings) -> NMPCSettings:
        """``base`` itself."""
        return base

    def seen(self, x: np.ndarray) -> np.ndarray:
        """``x`` itself."""
        return x

    def referenced(self) -> tuple[str, ...] | None:
        """None: the scenario's own (:meth:`Scenario.referenced`)."""
        return None

    def references(self, x: np.ndarray, R: np.ndarray) -> np.ndarray:
        """The scenario's references ``R``."""
        return R

    def plant_input(self, u: np.ndarray) -> np.ndarray:
        """``u`` itself."""
        return u

    def record(self, x: np.ndarray) -> None:
        """Nothing to record."""

    def figures(self, dt: float) -> None:
        """No path: no figures."""
        return None


def controller_task(
    scenario: Any, ss: StateSpace, dt: float, guidance: str | None = None
) -> PathTask | SetpointTask:
    """The closed loop's task of ``scenario``: following its ``[path]``, or its references."""
    if scenario.path is not None:
        return PathTask(scenario.path, ss, dt, guidance)
    if guidance is not None:
        raise ValueError(f"--guidance: scenario {scenario.name!r} has no [path] to follow")
    return SetpointTask(ss)
