"""DNV-ST-0111 (December 2021) level 1's static balance, solved exactly as a mixed-integer LP.

The thrusters hold the weather when their forces, each in its own set
(:func:`~rbk_sym.marine.dnv_thrusters.pieces`, less the ventilation loss of 3.9.4), sum to the
negative of the environment's load times the dynamic allowance (3.2.2: [X, Y, N], forces and
moment), and no redundancy group draws more than 90 % of the power its generators give (3.12.3:
a tenth kept for the ship; a thruster draws ``P_B (T / T_max)^1.5``). Each set is a union of
pieces ``conv({0} u V)``: with a weight per corner and a binary per piece (one piece at most
a thruster), the least weighted residual (moments per half length, ``2 / Lpp``) is a MILP
that HiGHS (``scipy.optimize.milp``) solves to optimality: no local minimum, no starting
point. Its LP relaxation (the sets' convex hulls) comes first: when it cannot hold the force
nothing can; when it holds it with whole pieces, that is the answer.
"""

from __future__ import annotations

import math
import os
import sys
from collections.abc import Collection, Iterable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from rbk_sym.marine.dnv_loads import Hull, level1_loads
from rbk_sym.marine.dnv_thrusters import DnvThruster, pieces, ventilation
from rbk_sym.marine.dp_weather import DYNAMIC_ALLOWANCE, Weather

__all__ = ["HELD", "POWER_MARGIN", "Level1", "redundancy_groups"]

#: Held: the least weighted residual at most this fraction of the demand
HELD = 1e-6
#: The share of a group's generated power the thrusters may draw (3.12.3)
POWER_MARGIN = 0.9
#: Tangents of u^1.5 on [0, 1]: the power a thruster draws at use u, from below
_TANGENTS = np.linspace(0.05, 1.0, 20)


def redundancy_groups(members: Iterable[tuple[str, str]]) -> dict[str, tuple[str, ...]]:
    """The names of each group, in order, of ``(name, group)`` pairs; group "": its own name."""
    out: dict[str, list[str]] = {}
    for name, group in members:
        out.setdefault(group or name, []).append(name)
    return {g: tuple(n) for g, n in out.items()}


@dataclass(frozen=True, kw_only=True)
class Level1:
    """A vessel as level 1 sees it: its hull, its thrusters and its generators' power."""

    hull: Hull
    thrusters: tuple[DnvThruster, ...]
    #: kW each redundancy group generates (a group not named: no limit)
    generated_kw: Mapping[str, float] = field(default_factory=dict)
    dynamic_allowance: float = DYNAMIC_ALLOWANCE
    #: What the source left out and the default taken, one line each (for the user to see)
    notes: tuple[str, ...] = ()

    @property
    def name(self) -> str:
        """The vessel's name."""
        return self.hull.name

    def groups(self) -> dict[str, tuple[str, ...]]:
        """The thrusters of each redundancy group (a thruster without one: its own)."""
        return redundancy_groups((t.name, t.group) for t in self.thrusters)

    def parts(self, weather: Weather, from_rad: float) -> dict[str, np.ndarray]:
        """The wind's, the current's and the waves' loads [X, Y, N] (3.5-3.7), no allowance."""
        return level1_loads(self.hull, weather, from_rad)

    def tau(self, weather: Weather, from_rad: float) -> np.ndarray:
        """The environment's load [X, Y, N] (N, N m about Lpp/2) times the dynamic allowance."""
        return self.dynamic_allowance * np.sum(list(self.parts(weather, from_rad).values()), axis=0)

    def holds(self, weather: Weather, from_rad: float, failed: Collection[str] = ()) -> bool:
        """Whether the working thrusters balance the weather from ``from_rad``."""
        demand = -self.tau(weather, from_rad)
        return self.residual(demand, weather, from_rad, failed, exact=False) <= HELD * max(
            float(np.abs(self._weights() * demand).sum()), 1.0
        )

    def _weights(self) -> np.ndarray:
        return np.array([1.0, 1.0, 2.0 / self.hull.lpp])

    def residual(
        self, demand: np.ndarray, weather: Weather, from_rad: float,
        failed: Collection[str] = (), *, exact: bool = True,
    ) -> float:  # fmt: skip
        """The least weighted residual ``sum w |demand - B f|`` (N) over the thrusters' sets.

        The sets in this sea from this direction (ventilation) with ``failed`` dead.
        ``exact=False``: where the sets' convex hulls leave a residual, that lower bound (it
        is enough to say the demand is not held).
        """
        names = {t.name for t in self.thrusters}
        for f in failed:
            if f not in names:
                raise ValueError(f"failed: no thruster {f!r} (the vessel's: {', '.join(names)})")
        working = [t for t in self.thrusters if t.name not in failed]
        alive = {t.name for t in working}
        sets = []
        for t in working:
            beta = ventilation(self.hull, t, weather, from_rad)
            ps = pieces(t, list(self.thrusters), alive, self.hull.skegs)
            sets.append((t, [beta * V for V in ps]))
        return _least_residual(sets, np.asarray(demand, float), self._weights(),
                               self._power_rows(working), exact)  # fmt: skip

    def _power_rows(self, working: list[DnvThruster]) -> list[tuple[list[int], float]]:
        """Per limited group: the indices in ``working`` of its thrusters, and its kW for them."""
        rows = []
        for g, kw in self.generated_kw.items():
            idx = [i for i, t in enumerate(working) if (t.group or t.name) == g]
            if idx:
                rows.append((idx, POWER_MARGIN * kw))
        return rows


def _row(rows: list[np.ndarray], lo: list[float], hi: list[float], r: np.ndarray, a: float,
         b: float) -> None:  # fmt: skip
    """One more row ``a <= r x <= b``."""
    rows.append(r)
    lo.append(a)
    hi.append(b)


def _power(
    rows: list[np.ndarray], lo: list[float], hi: list[float], at: tuple[int, int, int],
    thrusters: list[DnvThruster], use: list[tuple[int, int, float]],
    power: list[tuple[list[int], float]],
) -> None:  # fmt: skip
    """3.12.3's rows: each thruster's use, its power above u^1.5's tangents, each group's sum.

    ``at``: the number of variables, and where the uses and the powers start.
    """
    n, u0, p0 = at
    for i in range(len(thrusters)):  # use_i = sum |V| / cap lambda
        r = np.zeros(n)
        r[u0 + i] = -1.0
        for j, k, c in use:
            if j == i:
                r[k] = c
        _row(rows, lo, hi, r, 0.0, 0.0)
        for a in _TANGENTS:
            r = np.zeros(n)
            r[p0 + i], r[u0 + i] = 1.0, -1.5 * math.sqrt(a)
            _row(rows, lo, hi, r, -0.5 * a**1.5, np.inf)
    for idx, kw in power:
        r = np.zeros(n)
        for i in idx:
            r[p0 + i] = thrusters[i].power_kw or 1.0
        _row(rows, lo, hi, r, -np.inf, kw)


@contextmanager
def _quiet_fd1() -> Iterator[None]:
    """File descriptor 1 to the null device: HiGHS's MIP solver prints to it, not through Python."""
    sys.stdout.flush()
    saved, null = os.dup(1), os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(null, 1)
        yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)
        os.close(null)


def _least_residual(
    sets: list[tuple[DnvThruster, list[np.ndarray]]],
    demand: np.ndarray,
    w: np.ndarray,
    power: list[tuple[list[int], float]],
    exact: bool = True,
) -> float:
    """The MILP's optimum (N): see the module's text. Forces scaled to the thrusters' sum."""
    from scipy.optimize import LinearConstraint  # scipy: an optional package

    scale = max(sum(float(np.abs(np.vstack(p)).max()) for _, p in sets if p), 1.0)
    cols: list[np.ndarray] = []  # each variable's column of the balance (3 rows)
    use: list[tuple[int, int, float]] = []  # (thruster, variable, |V| / capacity)
    piece_rows: list[tuple[list[int], int | None]] = []  # corners' variables, the binary
    binaries: list[int] = []
    per_thruster: list[list[int]] = []
    for i, (t, ps) in enumerate(sets):
        zs = []
        for V in ps:
            cap = float(np.hypot(V[:, 0], V[:, 1]).max()) or 1.0
            idx = []
            for vx, vy in V:
                idx.append(len(cols))
                use.append((i, len(cols), math.hypot(vx, vy) / cap))
                cols.append(np.array([vx, vy, t.x * vy - t.y * vx]) / scale)
            z = None
            if len(ps) > 1:
                z = len(cols)
                cols.append(np.zeros(3))
                binaries.append(z)
                zs.append(z)
            piece_rows.append((idx, z))
        per_thruster.append(zs)
    n_f = len(cols)
    n_use = len(sets) if power else 0
    n = n_f + 6 + 2 * n_use  # corners and binaries, residual +-, use and power per thruster
    A_eq = np.zeros((3, n))
    A_eq[:, :n_f] = np.array(cols).T if cols else np.zeros((3, 0))
    A_eq[:, n_f : n_f + 3] = np.eye(3)
    A_eq[:, n_f + 3 : n_f + 6] = -np.eye(3)
    rows: list[np.ndarray] = []
    lo: list[float] = []
    hi: list[float] = []
    for idx, z in piece_rows:
        r = np.zeros(n)
        r[idx] = 1.0
        if z is not None:
            r[z] = -1.0
        _row(rows, lo, hi, r, -np.inf, 0.0 if z is not None else 1.0)
    for zs in per_thruster:
        if zs:
            r = np.zeros(n)
            r[zs] = 1.0
            _row(rows, lo, hi, r, -np.inf, 1.0)
    if power:
        _power(rows, lo, hi, (n, n_f + 6, n_f + 6 + n_use), [t for t, _ in sets], use, power)
    cons = [LinearConstraint(A_eq, demand / scale * np.array([1, 1, 1]), demand / scale)]
    if rows:
        cons.append(LinearConstraint(np.array(rows), np.array(lo), np.array(hi)))
    cost = np.zeros(n)
    cost[n_f : n_f + 3] = cost[n_f + 3 : n_f + 6] = w
    tol = HELD * max(float(np.abs(w * demand).sum()), 1.0)
    return _solve(cost, cons, n, binaries, tol / scale, exact) * scale


def _solve(
    cost: np.ndarray, cons: list[Any], n: int, binaries: list[int], tol: float, exact: bool
) -> float:
    """The optimum: the LP relaxation's where it takes whole pieces, else the MILP's.

    Not ``exact``: the relaxation's also where it leaves more than ``tol`` (a lower bound).
    """
    from scipy.optimize import Bounds, milp

    ub = np.full(n, np.inf)
    ub[binaries] = 1.0
    best = math.inf
    for integral in (False, True):
        kind = np.zeros(n)
        if integral:
            kind[binaries] = 1
        with _quiet_fd1():
            r = milp(cost, constraints=cons, bounds=Bounds(np.zeros(n), ub), integrality=kind,
                     options={"presolve": False})  # fmt: skip
        if r.status != 0 or r.x is None:
            raise RuntimeError(f"level 1 balance: HiGHS did not solve it ({r.message})")
        best = float(r.fun)
        whole = all(min(r.x[b], 1 - r.x[b]) < 1e-7 for b in binaries)
        if not binaries or whole or (best > tol and not exact):
            break
    return best
