"""The exact least residual of a thrust allocation, independent of rbk_sym's solver.

The forces a vessel's thrusters can give (in the allocation's DOFs) form, for each choice of
a convex lobe per azimuth (one sign of thrust over at most 180 deg of its allowed angles), a
polytope: the Minkowski sum of each fixed thruster's segment and each azimuth's sector, the
sector's arc replaced by the circumscribed polygon of ``SIDES`` sides a turn (so that the
bound below holds for the true disc as well). The least weighted residual
``min |W (tau - x)|`` over a polytope is found by Wolfe's minimum-norm-point algorithm
(finite for a polytope) whose linear step, ``max d' W x`` over the polytope, is a linear
program: solved by HiGHS through ``scipy.optimize.linprog`` (:func:`support_lp`), or (the
same LP, for speed) by its vertices (:func:`support`); a test holds the two equal.

Each Wolfe iterate ``y`` (the residual of a point of the polytope) gives the separating
bound ``dist >= y' v / |y|`` (``v`` the linear step's answer): :func:`least_residual`
returns the largest, a lower bound within ``1e-9`` relative of the exact least residual.
"""

from __future__ import annotations

import itertools

import numpy as np

from rbk_sym.marine.allocation_layout import AllocationLayout

SIDES = 256


def lobes(L: AllocationLayout, dead: np.ndarray) -> list[list[tuple[float, float, float] | None]]:
    """Per azimuth its convex lobes ``(a0, a1, R)``: force directions a0..a1, reach R (fraction)."""
    out = []
    for j, i in enumerate(L.azimuth):
        if dead[i]:
            out.append([None])
            continue
        mine: list[tuple[float, float, float] | None] = []
        for x, y in L.allowed[j]:
            k = max(1, int(np.ceil((y - x) / np.pi - 1e-12)))
            cuts = np.linspace(x, y, k + 1)
            for a0, a1 in itertools.pairwise(cuts):
                if L.u_max[i] > 0:
                    mine.append((a0, a1, L.u_max[i]))
                if L.u_min[i] < 0:
                    mine.append((a0 + np.pi, a1 + np.pi, -L.u_min[i]))
        out.append(mine)
    return out


def _vertices(a0: float, a1: float, R: float) -> np.ndarray:
    """The circumscribed polygon of the sector: its apex and its outer vertices (2 x k)."""
    n = max(1, int(np.ceil((a1 - a0) / (2 * np.pi / SIDES))))
    step = (a1 - a0) / n
    a = a0 + step * np.arange(n + 1)
    rho = R / np.cos(step / 2)
    return np.c_[np.zeros(2), rho * np.stack([np.cos(a), np.sin(a)])]


class Polytope:
    """The forces ``W x`` of one choice of lobes (rows: the allocation's DOFs)."""

    def __init__(self, L: AllocationLayout, dead: np.ndarray, combo: tuple) -> None:
        az = list(L.azimuth)
        B, dB = L.columns(np.zeros(len(az)))
        W = L.weight[:, None]
        self.segments = []  # (column, lo, hi) of each fixed thruster
        for i in range(L.n):
            if i not in az:
                lo, hi = (0.0, 0.0) if dead[i] else (L.u_min[i], L.u_max[i])
                self.segments.append((W[:, 0] * B[:, i], lo, hi))
        self.polygons = []  # (m x k) vertices of each azimuth's lobe in W-weighted force
        for j, i in enumerate(az):
            T = W * np.c_[B[:, i], dB[:, i]]  # the force of [x, y] fractions
            self.polygons.append(
                T @ (np.zeros((2, 1)) if combo[j] is None else _vertices(*combo[j]))
            )

    def support(self, d: np.ndarray) -> tuple[float, np.ndarray]:
        """``max d' y`` over the polytope and a point that attains it (by its vertices)."""
        y = np.zeros(d.size)
        for col, lo, hi in self.segments:
            y += col * (hi if d @ col > 0 else lo)
        for V in self.polygons:
            y += V[:, int(np.argmax(d @ V))]
        return float(d @ y), y

    def support_lp(self, d: np.ndarray) -> float:
        """The same maximum as a linear program in the thrust fractions and the polygons'
        convex weights, solved by HiGHS (``scipy.optimize.linprog``)."""
        from scipy.optimize import linprog

        cols = [col for col, _, _ in self.segments] + [V for V in self.polygons]
        A = np.hstack([c.reshape(d.size, -1) for c in cols])
        bounds = [(lo, hi) for _, lo, hi in self.segments]
        rows, k = [], len(self.segments)
        for V in self.polygons:
            r = np.zeros(A.shape[1])
            r[k : k + V.shape[1]] = 1.0
            rows.append(r)
            bounds += [(0.0, None)] * V.shape[1]
            k += V.shape[1]
        res = linprog(-(d @ A), A_eq=np.array(rows) if rows else None,
                      b_eq=np.ones(len(rows)) if rows else None, bounds=bounds, method="highs")  # fmt: skip
        assert res.status == 0, res.message
        return float(-res.fun)


def _affine_min(S: np.ndarray) -> np.ndarray:
    """The weights (sum 1) of the least-norm point of the affine hull of ``S``'s columns."""
    k = S.shape[1]
    S = S / max(float(np.max(np.abs(S))), 1e-300)  # the weights do not change with scale
    K = np.zeros((k + 1, k + 1))
    K[:k, :k] = S.T @ S
    K[:k, k] = K[k, :k] = 1.0
    return np.linalg.lstsq(K, np.r_[np.zeros(k), 1.0], rcond=None)[0][:k]


def distance(P: Polytope, target: np.ndarray, iterations: int = 500) -> float:
    """A lower bound on ``min |target - y|`` over ``P``, within 1e-9 relative of it (Wolfe)."""
    _, y0 = P.support(target)
    S = (target - y0)[:, None]  # points of Q = target - P
    lam = np.ones(1)
    x = S[:, 0]
    best = 0.0
    for _ in range(iterations):
        nx = float(np.linalg.norm(x))
        if nx == 0.0:
            return 0.0
        _, y = P.support(x)  # min over Q of x' q = x' target - max over P of x' y
        v = target - y
        best = max(best, float(x @ v) / nx)
        if nx - best <= 1e-9 * max(nx, 1.0):
            return best
        S, lam = np.c_[S, v], np.r_[lam, 0.0]
        while True:
            mu = _affine_min(S)
            if np.all(mu > 1e-14):
                lam = mu
                break
            neg = mu <= 1e-14
            t = np.min(lam[neg] / (lam[neg] - mu[neg]))
            lam = (1 - t) * lam + t * mu
            keep = lam > 1e-14
            S, lam = S[:, keep], lam[keep] / lam[keep].sum()
        x = S @ lam
    return best


def least_residual(L: AllocationLayout, tau: np.ndarray, dead: np.ndarray) -> float:
    """A lower bound on the least ``|W (tau - x)|`` over every choice of lobes."""
    target = L.weight * tau
    return min(distance(Polytope(L, dead, combo), target)
               for combo in itertools.product(*lobes(L, dead)))  # fmt: skip
