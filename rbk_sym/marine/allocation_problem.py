"""One allocation call as QPs: the variables, the cost and the constraints of each lobe.

The variables ``x`` of :func:`rbk_sym.marine.allocation_qp.active_set`: each healthy fixed
thruster's fraction, then each healthy azimuth's force fractions ``[x_j, y_j]`` (a failed
thruster's are none: its thrust is zero). ``tau = T x`` exactly; the cost is MSS's
(:mod:`rbk_sym.marine.allocation`), its changes' terms at the last solution in the force
components: ``du = d' f - u_prev`` and ``dalpha = e' f / u_prev`` with ``d`` the last
direction and ``e`` across it (``|u_prev|`` at least ``U_FLOOR``, where the angle weighs
little).
"""

from __future__ import annotations

import numpy as np

from rbk_sym.marine.allocation_layout import SIDES, AllocationLayout, Lobe
from rbk_sym.marine.allocation_qp import active_set

__all__ = ["U_FLOOR", "Problem"]

#: The least thrust fraction a change of angle is weighed over
U_FLOOR = 0.01


class Problem:
    """The QPs of one call: ``lobes[j]``, the lobes azimuth ``j`` may take; :meth:`solve`."""

    def __init__(
        self,
        L: AllocationLayout,
        w: np.ndarray,
        tau: np.ndarray,
        dead: np.ndarray,
        prev: np.ndarray | None,
        dt: float | None,
    ) -> None:
        self.L, self.w, self.tau, self.prev = L, w, tau, prev
        n, az = L.n, list(L.azimuth)
        self.fixed = [i for i in range(n) if i not in az and not dead[i]]
        self.live = [j for j, i in enumerate(az) if not dead[i]]
        B, dB = L.columns(np.zeros(len(az)))  # at alpha = 0: e_x, and its turn e_y
        cols = [B[:, i] for i in self.fixed]
        for j in self.live:
            cols += [B[:, az[j]], dB[:, az[j]]]
        self.T = np.array(cols).T if cols else np.zeros((tau.size, 0))
        self.sigma = 2.0 * w[1] * L.weight**2
        nx = len(cols)
        self.H, self.g = np.eye(nx) * 2.0 * w[0], np.zeros(nx)
        step = np.inf if dt is None else dt
        self.lo, self.hi = [], []
        for k, i in enumerate(self.fixed):
            lo, hi = L.u_min[i], L.u_max[i]
            if prev is not None:
                self.H[k, k] += 2.0 * w[3]
                self.g[k] -= 2.0 * w[3] * prev[i]
                reach = L.u_rate[i] * step
                up = min(max(prev[i], lo), hi)
                lo, hi = max(lo, up - reach), min(hi, up + reach)
            self.lo.append(lo)
            self.hi.append(hi)
        self.lobes: list[list[Lobe | None]] = [[None] for _ in az]
        for j in self.live:
            self.lobes[j] = self._azimuth(j, step)

    def _azimuth(self, j: int, step: float) -> list[Lobe | None]:
        """Azimuth ``j``'s lobes, and its changes' cost at the last solution."""
        L, w, prev = self.L, self.w, self.prev
        i = L.azimuth[j]
        lo, hi = float(L.u_min[i]), float(L.u_max[i])
        if prev is None:
            return list(L.lobes(j, lo, hi))
        up = min(max(float(prev[i]), lo), hi)
        x, y, a = L.nearest_allowed(j, float(prev[L.n + j]))
        k = len(self.fixed) + 2 * self.live.index(j)
        d, e = np.array([np.cos(a), np.sin(a)]), np.array([-np.sin(a), np.cos(a)])
        turn = w[2] / max(up * up, U_FLOOR**2)
        self.H[k : k + 2, k : k + 2] += 2.0 * (w[3] * np.outer(d, d) + turn * np.outer(e, e))
        self.g[k : k + 2] -= 2.0 * w[3] * up * d
        if not np.isfinite(step):
            return list(L.lobes(j, lo, hi))
        r = L.alpha_rate[j] * step
        reach = L.u_rate[i] * step
        out: list[Lobe | None] = []
        for lb in L.lobes(j, lo, hi, within=(max(x, a - r), min(y, a + r))):
            s_up = lb.sign * up  # the last thrust, in this lobe's sign
            radius = min(lb.radius, s_up + reach)
            if radius <= 0:
                continue  # out of reach within the rate
            near = lb.a0 <= a <= lb.a1 and s_up - reach > 0  # the bound is along the last angle
            inner = s_up - reach if near else -np.inf
            inner = min(inner, radius * np.cos(np.pi / SIDES) * (1 - 1e-9))  # a point between
            out.append(Lobe(sign=lb.sign, a0=lb.a0, a1=lb.a1, radius=radius, full=lb.full, ref=a,
                            inner=inner))  # fmt: skip
        return out or [Lobe(sign=1.0, a0=a, a1=a, radius=0.0)]

    def solve(self, combo: tuple[Lobe | None, ...]) -> tuple[np.ndarray, int]:
        """``(z, iterations)``: the QP of one lobe per azimuth, as ``[u fractions, alpha]``."""
        C, d, x0 = self.constraints(combo)
        x, its = active_set(self.H, self.g, self.T, self.tau, self.sigma, C, d, x0)
        return self._z(x, combo), its

    def constraints(
        self, combo: tuple[Lobe | None, ...]
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(C, d, x0)``: one lobe per azimuth's constraints ``C x <= d``, a point keeping them."""
        nf, nx = len(self.fixed), self.T.shape[1]
        rows, rhs = [], []
        for k in range(nf):
            for sgn, bound in ((1.0, self.hi[k]), (-1.0, -self.lo[k])):
                r = np.zeros(nx)
                r[k] = sgn
                rows.append(r)
                rhs.append(bound)
        x0 = np.r_[np.clip(0.0, self.lo, self.hi), np.zeros(nx - nf)]
        for q, j in enumerate(self.live):
            lb = combo[j]
            assert lb is not None
            C, d = lb.constraints()
            k = nf + 2 * q
            block = np.zeros((C.shape[0], nx))
            block[:, k : k + 2] = C
            rows += list(block)
            rhs += list(d)
            if np.isfinite(lb.inner):  # start on the last direction, between the bounds
                shift = 0.0 if lb.sign > 0 else np.pi
                rho = 0.5 * (lb.inner + lb.radius * np.cos(np.pi / SIDES))
                x0[k : k + 2] = rho * np.array([np.cos(lb.ref + shift), np.sin(lb.ref + shift)])
        return (np.array(rows) if rows else np.zeros((0, nx))), np.array(rhs), x0

    def _z(self, x: np.ndarray, combo: tuple[Lobe | None, ...]) -> np.ndarray:
        L, nf = self.L, len(self.fixed)
        z = np.zeros(L.n_z)
        for k, i in enumerate(self.fixed):
            z[i] = x[k]
        for j, i in enumerate(L.azimuth):
            last = float(self.prev[L.n + j]) if self.prev is not None else 0.0
            lb = combo[j]
            if lb is None:  # failed: no thrust, the angle where it was (or may be)
                z[L.n + j] = L.nearest_allowed(j, last)[2]
                continue
            q = nf + 2 * self.live.index(j)
            z[i], z[L.n + j] = lb.inputs(float(x[q]), float(x[q + 1]), last)
        return z

    def merit(self, z: np.ndarray) -> float:
        """MSS's cost ``w1 |u|^2 + w2 |W s|^2 + w3 |da|^2 + w4 |du|^2`` of ``z``."""
        L, w, n = self.L, self.w, self.L.n
        B, _ = L.columns(z[n:])
        s = L.weight * (self.tau - B @ z[:n])
        J = w[0] * z[:n] @ z[:n] + w[1] * s @ s
        if self.prev is not None:
            du, da = z[:n] - self.prev[:n], z[n:] - self.prev[n:]
            J += w[2] * da @ da + w[3] * du @ du
        return float(J)
