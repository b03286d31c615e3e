"""The allocation's QP: a primal active set on linear constraints, stiff least squares inside.

Each lobe combination of :mod:`rbk_sym.marine.allocation` is the convex QP, in ``x`` (the
fixed thrusters' fractions and each azimuth's force components)::

    min 1/2 x' H x + g' x + 1/2 (tau - T x)' Sigma (tau - T x)   s.t.  C x <= d

``H`` positive definite (``L L'``), ``Sigma`` diagonal and ``T`` linear in ``x`` (the force
of each thruster). MSS weighs a N of slack 100 times a whole thrust, so the slack's rows
outweigh the others by 1e12 and more: each working set's step is found by the null-space
method (Householder QR of the active constraints) and a stiff least-squares problem, its heavy
rows first, solved by Householder QR with column pivoting, accurate where the normal equations
or the KKT system would lose the light rows to rounding (Bjorck, Numerical Methods for Least
Squares Problems, 1996, 4.4). The emitted C (``alloc.c.in``) is this module line by line.
"""

from __future__ import annotations

import numpy as np

__all__ = ["QP_ITERATIONS", "active_set", "householder_lstsq", "null_space"]

#: Largest number of working-set changes of a QP (a few times its constraints' count suffices)
QP_ITERATIONS = 200
#: A step no longer than this (relative to the point's size) is none
STEP_TOL = 1e-13


def _reflector(x: np.ndarray) -> tuple[np.ndarray, float] | None:
    """``(v, beta)``: the Householder reflection ``I - beta v v'`` zeroing ``x`` below its top.

    Its sign avoids cancellation; None for ``x = 0``.
    """
    v = x.copy()
    nv = float(np.sqrt(v @ v))
    if nv == 0.0:
        return None
    v[0] += nv if v[0] >= 0 else -nv
    return v, 2.0 / float(v @ v)


def householder_lstsq(A: np.ndarray, y: np.ndarray) -> np.ndarray:
    """``argmin |A x - y|`` for ``A`` of full column rank: Householder QR, column pivoting."""
    A, y = A.copy(), y.copy()
    cols = A.shape[1]
    perm = np.arange(cols)
    for k in range(cols):
        norms = np.einsum("ij,ij->j", A[k:, k:], A[k:, k:])
        j = k + int(np.argmax(norms))
        if j != k:
            A[:, [k, j]] = A[:, [j, k]]
            perm[[k, j]] = perm[[j, k]]
        h = _reflector(A[k:, k])
        if h is None:
            continue
        v, beta = h
        A[k:, k:] -= np.outer(beta * v, v @ A[k:, k:])
        y[k:] -= beta * v * float(v @ y[k:])
    x = np.zeros(cols)
    for i in range(cols - 1, -1, -1):
        x[i] = (y[i] - A[i, i + 1 :] @ x[i + 1 :]) / A[i, i]
    out = np.empty(cols)
    out[perm] = x
    return out


def null_space(Aw: np.ndarray) -> np.ndarray:
    """An orthonormal basis (n x (n - k)) of the vectors orthogonal to ``Aw``'s k columns.

    The last columns of ``Q`` in the Householder QR ``Aw = Q R`` (full column rank).
    """
    n, k = Aw.shape
    A = Aw.copy()
    Q = np.eye(n)
    for j in range(k):
        h = _reflector(A[j:, j])
        if h is None:
            continue
        v, beta = h
        A[j:, j:] -= np.outer(beta * v, v @ A[j:, j:])
        Q[:, j:] -= np.outer(Q[:, j:] @ v, beta * v)
    return Q[:, k:]


def _step(
    L: np.ndarray,
    g: np.ndarray,
    T: np.ndarray,
    tau: np.ndarray,
    rs: np.ndarray,
    x: np.ndarray,
    Z: np.ndarray,
) -> np.ndarray:
    """The step ``Z y`` from ``x`` to the least cost on ``x + span Z``.

    A stiff least squares: ``min |[Sigma^1/2 T Z; L' Z] y - [Sigma^1/2 (tau - T x);
    -(L' x + L^-1 g)]|``.
    """
    if Z.shape[1] == 0:
        return np.zeros(x.size)
    A = np.vstack([rs[:, None] * (T @ Z), L.T @ Z])
    y = np.r_[rs * (tau - T @ x), -(L.T @ x + np.linalg.solve(L, g))]
    return Z @ householder_lstsq(A, y)


def active_set(
    H: np.ndarray,
    g: np.ndarray,
    T: np.ndarray,
    tau: np.ndarray,
    sigma: np.ndarray,
    C: np.ndarray,
    d: np.ndarray,
    x0: np.ndarray,
) -> tuple[np.ndarray, int]:
    """The QP's minimizer from the feasible ``x0``, and the working-set changes it took.

    Each iteration moves to the least cost on the working set's constraints, stopped by the
    first constraint in the way (which joins the set). At that least cost, the constraint
    whose release gives the largest fall of the cost with a step into the feasible side
    leaves; none: the minimizer. (The multipliers would be read off the gradient, whose slack
    term cancels to rounding at a demand in reach: the steps, from the stiff least squares,
    do not.) ``C x <= d`` must hold at ``x0``.
    """
    L = np.linalg.cholesky(H)
    rs = np.sqrt(sigma)
    x = x0.astype(float).copy()
    work: list[int] = []
    n = x.size

    def step(w: list[int]) -> np.ndarray:
        return _step(L, g, T, tau, rs, x, null_space(C[w].T if w else np.zeros((n, 0))))

    def none(p: np.ndarray) -> bool:
        return float(np.max(np.abs(p), initial=0.0)) <= STEP_TOL * (
            1.0 + float(np.max(np.abs(x), initial=0.0))
        )

    for it in range(1, QP_ITERATIONS + 1):
        p = step(work)
        if none(p):
            best, drop = 0.0, -1
            for k, j in enumerate(work):
                q = step(work[:k] + work[k + 1 :])
                if none(q) or C[j] @ q >= -1e-12 * float(np.max(np.abs(C[j]))) * float(
                    np.max(np.abs(q))
                ):
                    continue
                fall = float(np.sum((L.T @ q) ** 2) + np.sum((rs * (T @ q)) ** 2))
                if fall > best:
                    best, drop = fall, k
            if drop < 0:
                return x, it
            work.pop(drop)
            continue
        t, block = 1.0, -1
        Cp = C @ p
        for j in range(C.shape[0]):
            if j in work or Cp[j] <= 1e-14 * np.max(np.abs(C[j])) * np.max(np.abs(p)):
                continue
            tj = max(0.0, (d[j] - C[j] @ x) / Cp[j])
            if tj < t:
                t, block = tj, j
        x = x + t * p
        if block >= 0:
            work.append(block)
    return x, QP_ITERATIONS
