"""DNV-ST-0111 (December 2021) level 3: DP capability by time-domain simulation, case by case.

A case is one weather heading (``from``, deg from the bow, clockwise), one mean wind (m/s, its
Hs, Tp and current from Table 2-1) and one failure (the thrusters lost). Its closed loop
(:mod:`rbk_sym.codegen.dp3_c`, compiled C) runs the vessel's 3-DOF model at sea for the
duration (a fluid memory's states too, when the vessel file has one, starting at their steady
state in the current): the mean wind with gusts (the wind model's spectrum, NORSOK by default),
the current, and the waves' mean and slowly varying drift, against a DP controller (PID on the
position and heading error in {b}, tuned from the mass matrix) whose demand the vessel's
constrained allocation (:mod:`rbk_sym.codegen.alloc_c`) spreads over the working thrusters,
each following its command with a first-order lag within its rate limits. The case is held when
the position stays within the footprint's radius of the set point and the heading within its
angle, over the whole duration.

The slowly varying drift is Newman's approximation, per DOF ``j`` of [X, Y, N]::

    F_j(t) = 2 sign(D_j) (sum_i A_i sqrt|D_j(w_i)| cos(w_i t + eps_i))^2

with ``A_i = sqrt(2 S(w_i) dw)`` of JONSWAP (Hs, Tp of the weather), ``D_j`` the hydrodynamic
data's drift coefficients at the waves' relative direction and ``sign(D_j)`` the mean's: its
time mean is the mean drift where ``D_j`` keeps its sign over the frequencies.

Each case draws its gusts' and waves' phases and frequencies from its own seed, a hash of
(heading, wind, failure): its result never depends on where or when it ran.
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import casadi as ca
import numpy as np

from rbk_sym.marine.allocation import Allocator
from rbk_sym.marine.dp_environment import mean_wind_load, rest_load
from rbk_sym.marine.hydro import HydroData
from rbk_sym.marine.sea import Wind, omega_max_of
from rbk_sym.marine.vessel import Vessel
from rbk_sym.marine.wave_loads import _interp1
from rbk_sym.marine.waves import waveSpectrum
from rbk_sym.marine.wind import gust_components

__all__ = ["Level3Case", "Level3Inputs", "Level3Result", "Level3Setup", "case_seed"]

#: Components of the gusts and of the waves' slowly varying drift
GUST_COMPONENTS, WAVE_COMPONENTS = 64, 64


@dataclass(frozen=True)
class Level3Case:
    """One case: weather from ``heading_deg`` at ``wind`` (m/s), the thrusters ``failed``."""

    heading_deg: float
    wind: float
    failed: tuple[str, ...] = ()

    @property
    def key(self) -> str:
        """Its file name's stem: heading, wind (mm/s) and the failure, unique for a sweep."""
        lost = "+".join(self.failed) or "intact"
        return f"h{self.heading_deg:07.3f}_w{round(self.wind * 1000):06d}_{lost}"

    @property
    def seed(self) -> int:
        """:func:`case_seed` of this case."""
        return case_seed(self.heading_deg, self.wind, self.failed)


def case_seed(heading_deg: float, wind: float, failed: Sequence[str]) -> int:
    """A seed in [0, 2^31) from the case alone: SHA-256 of its heading, wind and failure."""
    text = f"{heading_deg:.6f}|{wind:.6f}|{'+'.join(failed)}"
    return int.from_bytes(hashlib.sha256(text.encode()).digest()[:4], "big") >> 1


@dataclass(frozen=True, kw_only=True)
class Level3Result:
    """What a case's run gives: held, and the largest excursions (m, deg) over it."""

    case: Level3Case
    held: bool
    max_position_m: float
    max_heading_deg: float
    seed: int


@dataclass(frozen=True, kw_only=True)
class Level3Inputs:
    """A case's numbers for the compiled loop (SI, rad; directions in {n} at psi = 0)."""

    wind_mean: float
    wind_from: float
    gust: np.ndarray  # (3, n): frequency (Hz), amplitude (m/s), phase
    current: tuple[float, float]  # speed (m/s), direction it goes (rad)
    drift: np.ndarray  # (5, n): w (rad/s), phase, and A sqrt|D| for X, Y, N
    drift_sign: np.ndarray  # (3,)
    tau_mean: np.ndarray  # (3,): the mean environmental load, for the controller's start
    failed: np.ndarray  # (n_thrusters,) 0/1
    #: The state the run starts from: at the set point at rest, a fluid memory's states at
    #: their steady state in the current (nx: 6, or 6 and the memory's)
    x0: np.ndarray


@dataclass(frozen=True, kw_only=True)
class Level3Setup:
    """The vessel, its wind model and hydrodynamic data, and the loop's settings (SI)."""

    vessel: Vessel
    wind: Wind
    hydro: HydroData | None
    allocator: Allocator
    gamma: float = 3.3
    duration: float = 3 * 3600.0
    footprint_m: float = 5.0
    footprint_deg: float = 3.0

    @cached_property
    def _wind_load(self) -> ca.Function:
        """``(V, from) -> [X, Y, N]``: the mean wind's loads on the vessel at rest at psi = 0."""
        return mean_wind_load(self.wind)

    @cached_property
    def _at_rest(self) -> ca.Function:
        """``current -> (x0, [X, Y, N])``: the vessel at rest at the set point in the current.

        A fluid memory's states ``z`` at their steady state (``z_dot = J z + c = 0``; none
        without one), and the model's loads there with no thrust, ``M nu_dot``.
        """
        ss = self.vessel.model.state_space("SX", dofs="3dof", params=("current",))
        p = ca.SX.sym("current", 2)
        x0: ca.SX = ca.SX.zeros(ss.nx)
        if ss.nx > 6:
            z = ca.SX.sym("z", ss.nx - 6)
            z_dot = ss.f(ca.vertcat(ca.DM.zeros(6), z), ca.DM.zeros(ss.n_u), p)[6:]
            J = ca.jacobian(z_dot, z)
            x0 = ca.vertcat(
                ca.DM.zeros(6), ca.solve(J, -ca.substitute(z_dot, z, ca.DM.zeros(ss.nx - 6)))
            )
        return ca.Function("at_rest", [p], [x0, rest_load(ss, x0, p)[1]])

    def _drift(
        self, Hs: float, Tp: float, going: float, rng: np.random.Generator
    ) -> tuple[np.ndarray, np.ndarray]:
        n = WAVE_COMPONENTS
        if self.hydro is None or self.hydro.driftfrc is None or Hs <= 0:
            return np.zeros((5, n)), np.zeros(3)
        w_max = omega_max_of(self.hydro)
        edges = np.linspace(0.2, w_max, n + 1)
        w = rng.uniform(edges[:-1], edges[1:])  # one frequency a bin: the sum never repeats
        S = waveSpectrum(7, [Hs, 2 * math.pi / Tp, self.gamma], w).ravel()
        A = np.sqrt(2 * S * np.diff(edges))
        d = self.hydro.driftfrc
        beta = np.array([going % (2 * math.pi)])
        D = np.stack(
            [
                _interp1(self.hydro.headings, _interp1(d.w, d.amp[k, :, :, 0], w).T, beta)[0]
                for k in (0, 1, 5)
            ]
        )
        mean = (A**2 * D).sum(axis=1)
        sign = np.sign(mean)
        return np.vstack([w, rng.uniform(0, 2 * math.pi, n), A * np.sqrt(np.abs(D))]), sign

    def inputs(self, case: Level3Case) -> Level3Inputs:
        """The case's environment, drawn from its seed, and its failure mask."""
        from rbk_sym.marine.dp_weather import weather_at

        rng = np.random.default_rng(case.seed)
        weather = weather_at(case.wind)
        frm = math.radians(case.heading_deg)
        going = frm + math.pi
        spectrum = self.wind.gusts or "NORSOK"
        if case.wind > 0:
            f, A, ph = gust_components(
                spectrum, case.wind, frequencies=GUST_COMPONENTS, seed=int(rng.integers(2**31))
            )
        else:
            f = A = ph = np.zeros(GUST_COMPONENTS)
        drift, sign = self._drift(weather.Hs, weather.Tp, going, rng)
        tau = np.asarray(self._wind_load(case.wind, frm), float).ravel()
        x0, current = self._at_rest([weather.current, going])
        tau += np.asarray(current, float).ravel()
        tau += sign * (drift[2:] ** 2).sum(axis=1)
        mask = self.allocator.failed_mask(case.failed).astype(float)
        return Level3Inputs(
            wind_mean=case.wind,
            wind_from=frm,
            gust=np.vstack([f, A, ph]),
            current=(weather.current, going),
            drift=drift,
            drift_sign=sign,
            tau_mean=tau,
            failed=mask,
            x0=np.asarray(x0, float).ravel(),
        )
