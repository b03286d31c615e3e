"""The environment's mean forces on a vessel keeping station: DNV-ST-0111 level 2.

Level 2 balances the vessel's thrusters against the mean loads of its own models, each
evaluated with the vessel at rest at heading 0 and the weather (:mod:`.dp_weather`) from the
direction ``from`` (rad, 0 from ahead, pi/2 from starboard: where wind, waves and current
come from, relative to the bow):

- wind: Blendermann's loads of the vessel's wind model (:class:`~rbk_sym.marine.sea.Wind`,
  its mean speed only: the gusts are level 3's);
- current: the loads of the vessel's own hydrodynamic model in the current (its damping and
  cross-flow drag at the relative velocity), ``M nu_dot`` at ``nu = 0`` with no thrust;
- waves: the mean drift of the vessel's hydrodynamic data (``driftfrc``) in a JONSWAP sea of
  the weather's Hs and Tp (:func:`~rbk_sym.marine.wave_loads.mean_drift`); none without data.

``tau(weather, from)`` is ``[X, Y, N]`` in {b} (N, N m): the sum the thrusters must oppose,
times the dynamic allowance (the standard's 1.25, which covers the dynamic loads a static
balance leaves out).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cached_property
from typing import Any

import casadi as ca
import numpy as np

from rbk_sym.marine.dp_weather import DYNAMIC_ALLOWANCE, Weather
from rbk_sym.marine.hydro import HydroData
from rbk_sym.marine.sea import Sea, Wind, omega_max_of
from rbk_sym.marine.vessel import Vessel
from rbk_sym.marine.wave_loads import mean_drift
from rbk_sym.marine.waves import waveSpectrum

__all__ = ["Environment", "mean_wind_load", "rest_load"]

#: JONSWAP's peak enhancement when no sea gives one (the North Sea's)
GAMMA = 3.3
_X_Y_N = [0, 1, 5]


def mean_wind_load(wind: Wind) -> ca.Function:
    """``(speed, from) -> [X, Y, N]``: ``wind``'s mean loads on the vessel at rest at psi = 0."""
    mean = replace(wind, gust_f=(), gust_A=(), gust_phase=(), gusts="")
    V, d = ca.SX.sym("V"), ca.SX.sym("from")
    return ca.Function("wind", [V, d], [mean.loads(0.0, 0.0, 0.0, 0.0, V, d)[_X_Y_N]])


def rest_load(ss: Any, x: Any, p: Any) -> tuple[ca.SX, ca.SX]:
    """``(M^-1, h)`` of the 3-DOF model's ``nu_dot = M^-1 (h + tau)`` at the state ``x``.

    ``ss`` its state space (SX, the current its parameters ``p``); ``h`` the loads there with
    no thrust (N, N m), ``M^-1`` constant.
    """
    u = ca.SX.sym("tau", ss.n_u)
    zero = ca.DM.zeros(ss.n_u)
    nu_dot = ss.f(x, u, p)[3:6]
    Minv = ca.substitute(ca.jacobian(nu_dot, u), u, zero)
    return Minv, ca.solve(Minv, ca.substitute(nu_dot, u, zero))


@dataclass(frozen=True)
class Environment:
    """The mean loads of ``vessel``'s wind model, current model and drift data."""

    vessel: Vessel
    wind: Wind
    hydro: HydroData | None = None
    gamma: float = GAMMA
    dynamic_allowance: float = DYNAMIC_ALLOWANCE

    @classmethod
    def of(cls, vessel: Vessel, sea: Sea | None, wind: Wind | None, **kw: float) -> Environment:
        """From the sea's hydrodynamic data and JONSWAP gamma, and the wind's model.

        ``ValueError`` without a wind model (level 2 takes the vessel's own).
        """
        if wind is None:
            raise ValueError("wind: levels 2 and 3 need the vessel's wind model (a [wind] "
                             "section in the vessel file or the --scenario)")  # fmt: skip
        gamma = GAMMA
        if sea is not None and sea.spectrum == "JONSWAP" and len(sea.parameters) > 2:
            gamma = sea.parameters[2]
        return cls(vessel=vessel, wind=wind, hydro=sea.hydro if sea is not None else None,
                   gamma=gamma, **kw)  # fmt: skip

    @property
    def has_drift(self) -> bool:
        """Whether the waves' mean drift is in the loads (the data's ``driftfrc``)."""
        return self.hydro is not None and self.hydro.driftfrc is not None

    @cached_property
    def _wind(self) -> ca.Function:
        """``(speed, from) -> [X, Y, N]`` of the mean wind on the vessel at rest at psi = 0."""
        return mean_wind_load(self.wind)

    @cached_property
    def _current(self) -> ca.Function:
        """``(V_c, beta_c) -> [X, Y, N]``: ``M nu_dot`` of the model at rest, no thrust."""
        ss = self.vessel.model.state_space("SX", dofs="3dof", params=("current",))
        p = ca.SX.sym("current", 2)
        return ca.Function("current", [p], [rest_load(ss, ca.DM.zeros(ss.nx), p)[1]])

    def drift(self, weather: Weather, going: float) -> np.ndarray:
        """The mean wave drift [X, Y, N] of the waves going ``going`` (rad in {n}), psi = 0."""
        if not self.has_drift or weather.Hs <= 0:
            return np.zeros(3)
        assert self.hydro is not None
        w_max = omega_max_of(self.hydro)
        n = 200
        Omega = w_max / n * np.arange(1, n + 1)
        S = waveSpectrum(7, [weather.Hs, 2 * math.pi / weather.Tp, self.gamma], Omega).ravel()
        return mean_drift(self.hydro, S, Omega, w_max / n, going)[_X_Y_N]

    def parts(self, weather: Weather, from_rad: float) -> dict[str, np.ndarray]:
        """The wind's, the current's and the waves' mean loads [X, Y, N], no allowance."""
        going = from_rad + math.pi  # the current and the waves go where the wind blows to
        return {
            "wind": np.asarray(self._wind(weather.wind, from_rad), dtype=float).ravel(),
            "current": np.asarray(self._current([weather.current, going]), dtype=float).ravel(),
            "waves": self.drift(weather, going),
        }

    def tau(self, weather: Weather, from_rad: float) -> np.ndarray:
        """The environment's load [X, Y, N] (N, N m, {b}) times the dynamic allowance."""
        parts = self.parts(weather, from_rad)
        return self.dynamic_allowance * (parts["wind"] + parts["current"] + parts["waves"])
