"""Building an :class:`~rbk_sym.mpc.ocp.Ocp`: every setting checked, then its parts.

The dims, model, cost, constraints and NLP (:mod:`rbk_sym.mpc.ocp_parts`) of the problem
stated in :mod:`rbk_sym.mpc.ocp`, by keyword.
"""

from __future__ import annotations

from typing import Any

import casadi as ca
import numpy as np

from rbk_sym.marine.simulate import rk4_step
from rbk_sym.marine.state_space import StateSpace
from rbk_sym.mpc.bounds import OPEN, bound_vectors, closed, weight_matrix
from rbk_sym.mpc.ocp_parts import OcpConstraints, OcpCost, OcpDims, OcpModel, OcpNlp
from rbk_sym.mpc.settings import DEFAULTS, NMPCSettings, PathConstraint

__all__ = ["build", "rk4_stage"]


def rk4_stage(ss: StateSpace, dt: float, substeps: int = 1) -> ca.Function:
    """``x_next = F(x, u, theta)``: ``substeps`` RK4 steps of ``ss.f`` over ``dt``, one SX Function."""
    x, u, th = ca.SX.sym("x", ss.nx), ca.SX.sym("u", ss.n_u), ca.SX.sym("theta", ss.n_p)
    f = (lambda a, b: ss.f(a, b, th)) if ss.n_p else ss.f
    h = dt / substeps
    xk = x
    for _ in range(substeps):
        xk = rk4_step(lambda a, _t: f(a, u), xk, h)
    return ca.Function("F", [x, u, th], [xk], ["x", "u", "theta"], ["x_next"]).expand()


def _rate(s: NMPCSettings, nu: int) -> np.ndarray | None:
    if s.du_max is None:
        return None
    d = np.asarray(s.du_max, dtype=float).reshape(-1)
    if d.shape != (nu,) or np.any(np.isnan(d)) or np.any(d < 0):
        raise ValueError(f"du_max: must be {nu} numbers >= 0 (inf: no rate bound)")
    return d * s.dt


def _path_rows(path: tuple[PathConstraint, ...], x: ca.SX, u: ca.SX) -> tuple[ca.SX, np.ndarray]:
    rows, upper = [], []
    for c in path:
        try:
            e = ca.SX(c.h(x, u))
        except Exception as err:  # the user's function: say which one failed
            raise ValueError(f"path[{c.name}]: h(x, u) failed on CasADi symbols ({err})") from None
        if e.size2() != 1 or e.size1() == 0:
            raise ValueError(f"path[{c.name}]: h(x, u) must be a column (got {e.shape})")
        ub = np.broadcast_to(np.asarray(c.upper, dtype=float), (e.size1(),)).copy()
        if not np.all(np.isfinite(ub)):
            raise ValueError(f"path[{c.name}]: upper must be finite")
        rows.append(e)
        upper.append(ub)
    return (ca.vertcat(*rows) if rows else ca.SX(0, 1)), np.concatenate(upper or [np.zeros(0)])


def _residual(s: NMPCSettings, x: ca.SX, u: ca.SX) -> ca.SX:
    if s.stage_cost is None:
        return ca.SX(0, 1)
    try:
        e = ca.SX(s.stage_cost(x, u))
    except Exception as err:
        raise ValueError(f"stage_cost: e(x, u) failed on CasADi symbols ({err})") from None
    if e.size2() != 1:
        raise ValueError(f"stage_cost: must give a residual column (got {e.shape})")
    return e


def build(ss: StateSpace, s: NMPCSettings) -> dict[str, Any]:
    """The fields of :class:`~rbk_sym.mpc.ocp.Ocp`, by name."""
    s.validate()
    nx, nu, n_p = ss.nx, ss.n_u, ss.n_p
    Q = weight_matrix(s.Q, nx, "Q", np.eye(nx))
    R = weight_matrix(s.R, nu, "R", DEFAULTS.R(nu))
    P = weight_matrix(s.P, nx, "P", DEFAULTS.P(Q))
    S = None if s.S is None else weight_matrix(s.S, nu, "S", np.zeros((nu, nu)))
    u_lo, u_hi = bound_vectors(s.u_min, s.u_max, nu, "u")
    x_lo, x_hi = bound_vectors(s.x_min, s.x_max, nx, "x")
    xs_lo, xs_hi = bound_vectors(s.xs_min, s.xs_max, nx, "xs")
    du = _rate(s, nu)
    rate_rows = np.flatnonzero(np.isfinite(du)) if du is not None else np.zeros(0, dtype=int)
    nz = nx + (nu if rate_rows.size or S is not None else 0)
    soft = np.flatnonzero(np.isfinite(xs_lo) | np.isfinite(xs_hi))

    x, u = ca.SX.sym("x", nx), ca.SX.sym("u", nu)
    hp, path_ub = _path_rows(s.path, x, u)
    e = _residual(s, x, u)
    n_s = soft.size + hp.size1()
    z, v = ca.SX.sym("z", nz), ca.SX.sym("v", nu + n_s)
    r, ur, th = ca.SX.sym("r", nx), ca.SX.sym("u_ref", nu), ca.SX.sym("theta", n_p)
    xz, uv, sl = z[:nx], v[:nu], v[nu:]

    y = [xz - r, uv - ur]
    Ws = [Q, R]
    if S is not None:
        y.append(uv - z[nx:])
        Ws.append(S)
    if n_s:
        y.append(sl)
        Ws.append(s.soft_l2 * np.eye(n_s))
    if e.size1():
        y.append(ca.substitute(e, ca.vertcat(x, u), ca.vertcat(xz, uv)))
        Ws.append(np.eye(e.size1()))
    W = np.asarray(ca.DM(ca.diagcat(*[ca.DM(w) for w in Ws])))
    res = ca.Function("res", [z, v, r, ur], [ca.vertcat(*y)], ["z", "v", "r", "u_ref"], ["y"])

    xs = (soft, xs_lo, xs_hi)
    h, h_lo, h_hi = _constraint_rows(z, v, nx, nu, du, rate_rows, xs, (x, u, hp, path_ub))

    F = rk4_stage(ss, s.dt, s.substeps)
    nxt = F(xz, uv, th)
    Fz = ca.Function("Fz", [z, v, th], [ca.vertcat(nxt, uv) if nz > nx else nxt],
                     ["z", "v", "theta"], ["z_next"])  # fmt: skip
    l1 = np.r_[np.zeros(nu), s.soft_l1 * np.ones(n_s)]
    s_hi = OPEN * max(1.0, float(np.abs(np.r_[h_lo, h_hi]).max(initial=1.0)))
    v_lo, v_hi = np.r_[u_lo, np.zeros(n_s)], np.r_[u_hi, s_hi * np.ones(n_s)]
    lbz, ubz = np.r_[x_lo, -np.inf * np.ones(nz - nx)], np.r_[x_hi, np.inf * np.ones(nz - nx)]
    lbw = np.concatenate([np.r_[lbz, v_lo]] * s.N + [lbz])
    ubw = np.concatenate([np.r_[ubz, v_hi]] * s.N + [ubz])
    idxbz = np.flatnonzero(np.isfinite(lbz) | np.isfinite(ubz))
    idxbv = np.flatnonzero(np.isfinite(v_lo) | np.isfinite(v_hi))
    dims = OcpDims(N=s.N, nx=nx, n_u=nu, n_s=n_s, nz=nz, n_p=n_p, n_rate=int(rate_rows.size), ng=int(h_lo.size),
                   idxbz=tuple(int(i) for i in idxbz), idxbv=tuple(int(i) for i in idxbv))  # fmt: skip
    nlp = _nlp(dims, Fz, res, h, W, l1, P, h_lo, h_hi)
    theta0 = np.asarray(ss.param_values, dtype=float).reshape(-1)
    return {
        "settings": s,
        "dims": dims,
        "model": OcpModel(ss, F, Fz, theta0),
        "cost": OcpCost(Q, R, P, W, l1, res),
        "constraints": OcpConstraints(
            u_lo=u_lo,
            u_hi=u_hi,
            x_lo=x_lo,
            x_hi=x_hi,
            du=du,
            rate_rows=rate_rows,
            h_lo=h_lo,
            h_hi=h_hi,
            h=h,
            lbw=lbw,
            ubw=ubw,
        ),
        "nlp": nlp,
    }


def _constraint_rows(
    z: ca.SX, v: ca.SX, nx: int, nu: int, du: np.ndarray | None, rate_rows: np.ndarray,
    xs: tuple[np.ndarray, np.ndarray, np.ndarray], path: tuple[ca.SX, ca.SX, ca.SX, np.ndarray],
) -> tuple[ca.Function, np.ndarray, np.ndarray]:  # fmt: skip
    """``h(z, v)`` and its bounds: the rate rows, the soft state bounds, the path rows.

    ``xs`` is ``(soft, xs_lo, xs_hi)`` (the softly bounded states and their bounds), ``path``
    is ``(x, u, hp, upper)`` (the path rows ``hp`` in the symbols ``x``, ``u``).
    """
    xz, uv, sl = z[:nx], v[:nu], v[nu:]
    soft, xs_lo, xs_hi = xs
    x, u, hp, path_ub = path
    rows, lo, hi = [], [], []
    if rate_rows.size:
        assert du is not None
        rows.append(uv[rate_rows.tolist()] - z[(nx + rate_rows).tolist()])
        lo.append(-du[rate_rows])
        hi.append(du[rate_rows])
    for j, i in enumerate(soft):  # one slack per softly bounded state
        for bound, sign in ((xs_lo[i], 1.0), (xs_hi[i], -1.0)):
            if np.isfinite(bound):  # x_i + s >= lo, x_i - s <= hi
                rows.append(xz[int(i)] + sign * sl[j])
                lo.append(np.array([bound] if sign > 0 else [-np.inf]))
                hi.append(np.array([np.inf] if sign > 0 else [bound]))
    if hp.size1():
        hz = ca.substitute(hp, ca.vertcat(x, u), ca.vertcat(xz, uv))
        rows.append(hz - sl[soft.size :])
        lo.append(-np.inf * np.ones(hp.size1()))
        hi.append(path_ub)
    h_lo, h_hi = closed(np.concatenate(lo or [np.zeros(0)]), np.concatenate(hi or [np.zeros(0)]))
    h = ca.Function("h", [z, v], [ca.vertcat(*rows) if rows else ca.SX(0, 1)], ["z", "v"], ["h"])
    return h, h_lo, h_hi


def _nlp(
    d: OcpDims, Fz: ca.Function, res: ca.Function, h: ca.Function, W: np.ndarray,
    l1: np.ndarray, P: np.ndarray, h_lo: np.ndarray, h_hi: np.ndarray,
) -> OcpNlp:  # fmt: skip
    """The NLP, the bounds of ``g`` and which rows of ``g`` are equalities (stage order)."""
    N, nx, nu, nz, nv, n_p = d.N, d.nx, d.n_u, d.nz, d.nv, d.n_p
    Z = [ca.MX.sym(f"z{k}", nz) for k in range(N + 1)]
    V = [ca.MX.sym(f"v{k}", nv) for k in range(N)]
    Rr, ur, th = ca.MX.sym("r", nx, N + 1), ca.MX.sym("u_ref", nu), ca.MX.sym("theta", n_p)
    w, g, lbg, ubg, eq = [], [], [], [], []
    J: Any = 0
    Wd, l1d = ca.DM(W), ca.DM(l1)
    for k in range(N):
        w += [Z[k], V[k]]
        J += ca.bilin(Wd, res(Z[k], V[k], Rr[:, k], ur)) + ca.dot(l1d, V[k])
        g.append(Z[k + 1] - Fz(Z[k], V[k], th))  # fatrop's gap x_{k+1} - F(x_k, u_k)
        lbg.append(np.zeros(nz))
        ubg.append(np.zeros(nz))
        eq += [True] * nz
        m = d.rows(k)  # x_0 is measured: its soft rows are not imposed
        if m:
            g.append(h(Z[k], V[k])[:m])
            lbg.append(h_lo[:m])
            ubg.append(h_hi[:m])
            eq += [False] * m
    w.append(Z[N])
    J += ca.bilin(ca.DM(P), Z[N][:nx] - Rr[:, N])
    p = ca.vertcat(ca.vec(Rr), ur, th)
    nlp = {"x": ca.vertcat(*w), "p": p, "f": J, "g": ca.vertcat(*g)}
    return OcpNlp(nlp, np.concatenate(lbg), np.concatenate(ubg), eq)
