"""The output-error fit: constrained Gauss-Newton by multiple shooting on the whole log.

Unknowns: each interval's start node ``s_j`` (:mod:`rbk_sym.identify.output_error.shooting`)
and the free entries of ``q`` (:mod:`rbk_sym.identify.output_error.model`). The cost is half
the sum of squares of
every sample's residual over its sensor's noise (a compass's wrapped to [-pi, pi)), plus a
prior ``w (q_k - q0_k)`` on each free key (``w``: the user's weight; a key's ``q`` is relative)
and a weak one on each log's first node; the nodes are joined by ``x_end(s_j, q) = s_{j+1}``
within each log. Each iteration solves the Gauss-Newton KKT system (sparse LU) and backtracks
by a filter (:func:`_acceptable`). The free entries' covariance is the KKT inverse's block at
the solution (the Cramer-Rao bound of the linearized problem).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu

from rbk_sym.errors import NumericalError
from rbk_sym.identify.output_error.shooting import Intervals

__all__ = ["Fit", "Problem", "solve"]

#: The weight of the prior on each log's first node, per unit of each state
NODE_PRIOR = 1e-3
MAX_ITERATIONS = 60


@dataclass(kw_only=True)
class Problem:
    """What one fit sees: intervals, their samples, links, the free ``q`` and the priors."""

    iv: Intervals
    #: Measured outputs and where there is a sample (n x K x ny); the rows' weights 1/std
    Ym: np.ndarray
    mask: np.ndarray
    w: np.ndarray
    angle: np.ndarray
    #: ``(j, j + 1)`` pairs joined by continuity; each log's first interval
    links: np.ndarray
    firsts: np.ndarray
    #: The unknown parameters ``Q``: which are free, their start, the prior's weight (0: none)
    free: np.ndarray
    q0: np.ndarray
    prior: np.ndarray
    #: ``qidx[j, i]``: the entry of ``Q`` that is entry ``i`` of interval ``j``'s ``q``
    qidx: np.ndarray

    def local(self, Q: np.ndarray) -> np.ndarray:
        """Each interval's ``q`` (n x nq) of the parameters ``Q``."""
        return Q[self.qidx]


@dataclass(kw_only=True, frozen=True)
class Fit:
    """The solution: nodes, ``q``, the free entries' covariance, cost and iterations."""

    s: np.ndarray
    q: np.ndarray
    cov: np.ndarray
    cost: float
    iterations: int
    #: Each output row's residual rms (its unit), over its samples
    residual_rms: np.ndarray
    #: The residuals in each output's std (rows in time order x outputs), NaN where no sample
    residuals: np.ndarray


def _residuals(p: Problem) -> np.ndarray:
    e = p.iv.Y - p.Ym
    e[..., p.angle] = np.mod(e[..., p.angle] + math.pi, 2 * math.pi) - math.pi
    return np.where(p.mask, e, 0.0)


def _cost(p: Problem, s: np.ndarray, q: np.ndarray, s_init: np.ndarray) -> tuple[float, float]:
    """``(cost, |c|_1)`` at ``(s, q)`` (evaluates every interval)."""
    p.iv.evaluate(s, p.local(q))
    r = _residuals(p) * p.w
    c = p.iv.x_end[p.links[:, 0]] - s[p.links[:, 1]]
    prior = np.sum((p.prior * (q - p.q0)) ** 2) + np.sum(
        (NODE_PRIOR * (s[p.firsts] - s_init[p.firsts])) ** 2
    )
    return 0.5 * (float(np.sum(r * r)) + float(prior)), float(np.abs(c).sum())


def _kkt(p: Problem, s: np.ndarray, q: np.ndarray, s_init: np.ndarray,
         with_prior: bool = True) -> tuple[sp.csc_matrix, np.ndarray, int, int]:  # fmt: skip
    """The Gauss-Newton KKT matrix (CSC), its right-hand side, and the sizes."""
    iv, nx = p.iv, p.iv.model.nx
    n, K, nz, ny = iv.dY.shape[0], iv.K, iv.dY.shape[2], iv.dY.shape[3]
    wm = p.w * p.mask  # (n, K, ny)
    r = _residuals(p) * p.w
    A = (iv.dY * wm[:, :, None, :]).transpose(0, 2, 1, 3).reshape(n, nz, K * ny)
    H = A @ A.transpose(0, 2, 1)
    g = np.einsum("nak,nk->na", A, r.reshape(n, K * ny))
    fpos = np.cumsum(p.free) - 1  # each free entry of Q's place among the free ones
    nf, ns = int(p.free.sum()), n * nx
    lf = np.where(p.free[p.qidx], fpos[p.qidx], -1)  # (n, nq): interval j's q in the free ones
    rows, cols, vals = [], [], []

    def put(r0: np.ndarray, c0: np.ndarray, block: np.ndarray) -> None:
        rr, cc = np.broadcast_arrays(r0[:, :, None], c0[:, None, :])
        keep = (rr >= 0) & (cc >= 0)
        rows.append(rr[keep])
        cols.append(cc[keep])
        vals.append(block[keep])

    sidx = np.arange(ns).reshape(n, nx)
    qcol = np.where(lf >= 0, ns + lf, -1)
    put(sidx, sidx, H[:, :nx, :nx])
    put(sidx, qcol, H[:, :nx, nx:])
    put(qcol, sidx, H[:, nx:, :nx])
    put(qcol, qcol, H[:, nx:, nx:])
    prior = p.prior[p.free] ** 2 if with_prior else np.zeros(nf)
    qidx = ns + np.arange(nf)
    put(qidx[None], qidx[None], np.diag(prior)[None])
    f = p.firsts
    node = np.full((len(f), nx), NODE_PRIOR**2)
    put(sidx[f], sidx[f], np.einsum("ij,jk->ijk", node, np.eye(nx)))
    nc = len(p.links)
    crow = ns + nf + np.arange(nc * nx).reshape(nc, nx)
    j0, j1 = p.links[:, 0], p.links[:, 1]
    Phis = iv.S_end[j0][:, :nx, :].transpose(0, 2, 1)
    Phiq = iv.S_end[j0][:, nx:, :].transpose(0, 2, 1)
    eye = np.broadcast_to(-np.eye(nx), (nc, nx, nx))
    for rr, cc, blk in ((crow, sidx[j0], Phis), (crow, qcol[j0], Phiq), (crow, sidx[j1], eye)):
        put(rr, cc, blk)
        put(cc, rr, blk.transpose(0, 2, 1))
    size = ns + nf + nc * nx
    M = sp.csc_matrix(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(size, size)
    )
    rhs = np.zeros(size)
    rhs[:ns] = -g[:, :nx].ravel()
    rhs[sidx[f].ravel()] -= (NODE_PRIOR**2 * (s[f] - s_init[f])).ravel()
    gq = np.zeros(nf)
    np.add.at(gq, lf[lf >= 0], g[:, nx:][lf >= 0])
    rhs[qidx] = -gq - prior * (q - p.q0)[p.free]
    rhs[ns + nf :] = -(iv.x_end[j0] - s[j1]).ravel()
    return M, rhs, ns, nf


def _factor(M: sp.csc_matrix):  # type: ignore[no-untyped-def]
    try:
        return splu(M)
    except RuntimeError:  # exactly singular: a direction no sample sees
        d = np.abs(M.diagonal()).max()
        return splu(M + sp.identity(M.shape[0], format="csc") * (1e-12 * d))


def covariance(p: Problem, s: np.ndarray, q: np.ndarray, s_init: np.ndarray,
               with_prior: bool = True) -> np.ndarray:  # fmt: skip
    """The free entries' covariance at ``(s, q)`` (evaluates there): the KKT inverse's block."""
    p.iv.evaluate(s, p.local(q))
    M, _, ns, nf = _kkt(p, s, q, s_init, with_prior)
    lu = _factor(M)
    E = np.zeros((M.shape[0], nf))
    E[ns + np.arange(nf), np.arange(nf)] = 1.0
    C = lu.solve(E)[ns : ns + nf]
    return 0.5 * (C + C.T)


#: The filter's margin
_GAMMA = 1e-5


def _acceptable(cost: float, viol: float, cost0: float, viol0: float,
                kept: list[tuple[float, float]], feasible: float) -> bool:  # fmt: skip
    """A filter line search's test (Fletcher and Leyffer's, simplified).

    The trial point lowers the cost or the continuity violation against the current point and
    every point in the filter; at a feasible point, the cost alone must not rise.
    """
    if viol0 <= feasible and viol <= feasible:
        return cost <= cost0 + 1e-8 * abs(cost0)
    return all(viol <= (1 - _GAMMA) * v or cost <= c - _GAMMA * v
               for c, v in [(cost0, viol0), *kept])  # fmt: skip


def _size(dq: np.ndarray, ds: np.ndarray, s: np.ndarray) -> float:
    """A step's size: its largest move of ``q`` or of a node (relative to the nodes' size)."""
    return max(float(np.abs(dq).max(initial=0.0)),
               float(np.abs(ds).max(initial=0.0)) / (1 + float(np.abs(s).max())))  # fmt: skip


def solve(p: Problem, s: np.ndarray, q: np.ndarray,
          progress: Callable[[str], None] | None = None, tol: float = 1e-10,
          strict: bool = True) -> Fit:  # fmt: skip
    """Gauss-Newton from ``(s, q)`` to the fit (``NumericalError`` if it does not converge).

    ``strict`` False: where the filter takes no step, the best point so far is the answer.
    """
    s_init, s, q = s.copy(), s.copy(), q.copy()
    cost, viol = _cost(p, s, q, s_init)
    nx = p.iv.model.nx
    stalls = 0  # iterations in a row that changed the cost by rounding only
    kept: list[tuple[float, float]] = []  # the filter: (cost, violation) pairs to stay off
    feasible = 1e-10 * (1 + float(np.abs(s).sum()))  # a violation that is rounding
    last_change = math.inf
    for it in range(1, MAX_ITERATIONS + 1):
        M, rhs, ns, nf = _kkt(p, s, q, s_init)
        step = _factor(M).solve(rhs)
        if not np.all(np.isfinite(step)):
            raise NumericalError("identify: the Gauss-Newton step is not finite")
        ds, dq = step[:ns].reshape(-1, nx), step[ns : ns + nf]
        alpha = 1.0
        while True:
            qn = q.copy()
            qn[p.free] += alpha * dq
            new_cost, new_viol = _cost(p, s + alpha * ds, qn, s_init)
            tiny = _size(alpha * dq, alpha * ds, s) < tol  # rounding decides
            ok = _acceptable(new_cost, new_viol, cost, viol, kept, feasible)
            if math.isfinite(new_cost) and (ok or tiny):
                break
            alpha /= 2
            converged = last_change < 1e-8 and viol <= feasible  # rounding decides the rest
            if converged or (alpha < 1e-4 and not strict):
                alpha, new_cost, new_viol = 0.0, cost, viol  # converged to rounding: keep it
                break
            if alpha < 1e-4:
                raise NumericalError(
                    f"identify: the fit stalls at iteration {it} (cost {cost:.6g}): no step "
                    "lowers it; start from a vessel nearer the data, or free fewer keys"
                )
        if alpha == 0.0:
            break
        last_change = abs(cost - new_cost) / max(cost, 1.0)
        if viol > feasible:
            kept.append((cost, viol))
        s, q = s + alpha * ds, qn
        small = _size(alpha * dq, alpha * ds, s)
        flat = abs(cost - new_cost) <= 1e-11 * max(cost, 1.0) and new_viol < 1e-9 * (
            1 + float(np.abs(s).max())
        )
        done = (small < tol and new_viol <= 100 * feasible) or (flat and stalls >= 1)
        stalls = stalls + 1 if flat else 0
        cost, viol = new_cost, new_viol
        if progress is not None:
            progress(f"identify: iteration {it}: cost {cost:.9g}, step {small:.3g} (x{alpha:g}), "
                     f"continuity {viol:.3g}")  # fmt: skip
        if done:
            break
    else:
        raise NumericalError(
            f"identify: no convergence in {MAX_ITERATIONS} Gauss-Newton iterations"
        )
    cov = covariance(p, s, q, s_init)
    e = _residuals(p)
    n = np.maximum(p.mask.sum(axis=(0, 1)), 1)
    rms = np.sqrt((e * e).sum(axis=(0, 1)) / n)
    scaled = np.where(p.mask, e * p.w, np.nan).reshape(-1, e.shape[-1])
    return Fit(s=s, q=q, cov=cov, cost=cost, iterations=it, residual_rms=rms, residuals=scaled)
