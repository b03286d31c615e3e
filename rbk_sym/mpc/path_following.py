"""Model predictive path following: the path's parameter a state of the controller's model.

The craft's model ``x_dot = f(x, u, theta)`` is augmented with the distance ``s`` along a
:class:`~rbk_sym.guidance.paths.WaypointPath` (m) and its rate ``v_s`` as an input::

    [x; s]_dot = [f(x, u, theta); v_s],     0 <= v_s <= v_max

and the stage cost gets the path's residual (Faulwasser's model predictive path following;
contouring and lag in one Euclidean error, so ``s`` tracks the craft's projection)::

    e = [sqrt(w_path) (p(x) - p_path(s));  sqrt(w_speed) (v_s - U)]

``p_path`` the legs as a piecewise-linear function of ``s`` (CasADi ``pw_lin``), ``p`` the
craft's position (x, y, and z on a 3-D path), ``U`` the speed along the path (m/s). The NMPC,
its RTI and HPIPM and the C controller are the setpoint controller's, on this model.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import casadi as ca
import numpy as np

from rbk_sym.guidance.paths import WaypointPath
from rbk_sym.marine.state_space import StateSpace
from rbk_sym.mpc.settings import NMPCSettings

__all__ = ["PathCost", "augmented_state_space", "path_settings", "path_xy"]


@dataclass(frozen=True)
class PathCost:
    """The path's speed and weights.

    ``U`` (m/s) the speed along the path, ``w_path`` (1/m^2) the weight of the position error,
    ``w_speed`` (s^2/m^2) of ``v_s - U``, ``v_max`` (m/s) the bound of ``v_s`` (0: 2 U).
    """

    U: float
    w_path: float = 1.0
    w_speed: float = 10.0
    v_max: float = 0.0  # 0: 2 U

    def validate(self) -> None:
        """``ValueError`` naming the first bad field."""
        for name in ("U", "w_path", "w_speed"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v > 0):
                raise ValueError(f"path.{name}: must be a finite number > 0 (got {v!r})")


def path_xy(path: WaypointPath, s: Any) -> Any:
    """The point at distance ``s`` (m) along ``path``: a CasADi column (x, y[, z]).

    Before the start and past the end the first and last legs continue (``pw_lin``).
    """
    S = np.r_[0.0, np.cumsum(path.lengths)]
    return ca.vertcat(*[ca.pw_lin(s, ca.DM(S), ca.DM(path.points[:, i]))
                        for i in range(path.dim)])  # fmt: skip


def _positions(ss: StateSpace, dim: int) -> list[int]:
    names = ss.state_names
    need = ("x", "y", "z")[:dim]
    missing = [n for n in need if n not in names]
    if missing:
        raise ValueError(
            f"path: a {dim}-D path needs the states {', '.join(need)} (the model has "
            f"{', '.join(names)})"
        )
    return [names.index(n) for n in need]


def augmented_state_space(ss: StateSpace) -> StateSpace:
    """``ss`` with the path's distance ``s`` appended to the state and ``v_s`` to the inputs."""
    x, u = ca.SX.sym("x", ss.nx + 1), ca.SX.sym("u", ss.n_u + 1)
    th = ca.SX.sym("theta", ss.n_p)
    args = (x[: ss.nx], u[: ss.n_u], *([th] if ss.n_p else []))
    f = ca.vertcat(ss.f(*args), u[ss.n_u])
    ins, names = [x, u, *([th] if ss.n_p else [])], ["x", "tau", *(["theta"] if ss.n_p else [])]
    F = ca.Function("xdot", ins, [f], names, ["xdot"])
    J = ca.Function("xdot_jac", ins, [ca.jacobian(f, x), ca.jacobian(f, u)], names, ["A", "B"])
    return replace(ss, f=F, jac=J, state_names=(*ss.state_names, "s"),
                   input_names=(*ss.input_names, "v_s"))  # fmt: skip


def _append(v: Any, n: int, extra: float) -> Any:
    """A per-entry setting of ``n`` entries with one more; None stays None."""
    if v is None:
        return None
    a = np.asarray(v, dtype=float)
    if a.ndim == 2:  # a full weight matrix
        out = np.zeros((n + 1, n + 1))
        out[:n, :n] = a
        out[n, n] = extra
        return out
    return np.r_[np.broadcast_to(a, (n,)), extra]


def path_settings(
    ss: StateSpace, base: NMPCSettings, path: WaypointPath, cost: PathCost
) -> NMPCSettings:
    """The setpoint settings ``base`` of ``ss`` for the augmented model, with the path's cost.

    ``s`` gets no weight of its own and is free; ``v_s`` the input weight of the others' scale,
    the bounds ``[0, v_max]`` and no rate bound.
    """
    cost.validate()
    pos = _positions(ss, path.dim)
    nx, nu = ss.nx, ss.n_u
    wp, ws, U = np.sqrt(cost.w_path), np.sqrt(cost.w_speed), float(cost.U)
    vmax = cost.v_max if cost.v_max > 0 else 2.0 * U
    user = base.stage_cost

    def e(x: ca.SX, u: ca.SX) -> ca.SX:
        p = ca.vertcat(*[x[i] for i in pos])
        rows = [wp * (p - path_xy(path, x[nx])), ws * (u[nu] - U)]
        if user is not None:
            rows.append(user(x[:nx], u[:nu]))
        return ca.vertcat(*rows)

    r_s = float(np.max(np.abs(np.asarray(base.R, dtype=float)))) if base.R is not None else 0.0
    return replace(
        base, Q=_append(base.Q, nx, 0.0), P=_append(base.P, nx, 0.0), R=_append(base.R, nu, r_s),
        S=_append(base.S, nu, 0.0), u_min=_append(base.u_min, nu, 0.0),
        u_max=_append(base.u_max, nu, vmax),
        du_max=_append(base.du_max, nu, np.inf) if base.du_max is not None else None,
        x_min=_append(base.x_min, nx, -np.inf), x_max=_append(base.x_max, nx, np.inf),
        xs_min=_append(base.xs_min, nx, -np.inf), xs_max=_append(base.xs_max, nx, np.inf),
        stage_cost=e,
    )  # fmt: skip
