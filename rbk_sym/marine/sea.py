"""A sea state and a wind as loads in the model: ``tau_env(t, eta, nu)`` for the simulation.

:class:`Sea`: the 1st-order wave loads of :func:`~rbk_sym.marine.wave_loads.waveForceRAO` (the
same superposition, RAOs interpolated in frequency once and linearly, extrapolated, in the
relative heading with CasADi's ``interpolant``) and the mean drift of ``driftfrc``, written as
CasADi expressions of ``t`` and ``psi`` (the encounter frequency at the sea's fixed speed
``U``, as waveForceRAO.m takes it) so an integrator sees them continuously in time.
:class:`Wind`: Blendermann's (1994) loads of the wind relative to the vessel
(:func:`~rbk_sym.marine.wind.blendermann94`'s formulas), the mean wind plus gusts drawn from
Harris's or NORSOK's spectrum. Loads in {b}, N and N m.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Any, Literal

import casadi as ca
import numpy as np

from rbk_sym.backend import backend_for
from rbk_sym.marine.hydro import HydroData
from rbk_sym.marine.kinematics import Rquat, euler_from_R
from rbk_sym.marine.wave_loads import WaveForceState, drift_by_heading, initial_state, mss_phases
from rbk_sym.marine.waves import waveDirectionalSpectrum
from rbk_sym.marine.wind import RHO_AIR, GustSpectrum, blendermann_coefficients

__all__ = [
    "LOAD_COLUMNS",
    "SEA_OUTPUTS",
    "WIND_OUTPUTS",
    "Sea",
    "WaveSpectrum",
    "Wind",
    "encounter_doppler",
    "environment_loads",
    "loads_along",
    "loads_function",
    "omega_max_of",
    "wave_component",
]


#: What :meth:`Sea.loads` and :meth:`Wind.loads` return, in order (the catalogue's outputs:
#: :mod:`rbk_sym.functions.environment`)
SEA_OUTPUTS: tuple[str, str, str] = ("tau_wave1", "tau_drift", "zeta")
WIND_OUTPUTS: tuple[str] = ("tau_wind",)


def _wrap(a: Any) -> Any:
    """``mod(a, 2 pi)`` in [0, 2 pi), as MATLAB's ``mod``, for any heading."""
    return a - 2 * math.pi * ca.floor(a / (2 * math.pi))


def encounter_doppler(beta: Any, U: Any, g: float) -> Any:
    """``U cos(beta) / g`` (s/m): the encounter frequency is ``w_e = |w - w^2 U cos(beta) / g|``.

    ``beta`` (rad) the waves' heading relative to the vessel, ``U`` (m/s) its speed
    (waveForceRAO.m's). Computed once a direction: :func:`wave_component` takes it.
    """
    return U * ca.cos(beta) / g


def wave_component(t: Any, w: Any, A: Any, phase: Any, doppler: Any) -> Any:
    """``[A cos(x); A sin(x)]`` with ``x = |w - w^2 doppler| t + phase``: a component at encounter.

    ``w`` (rad/s), ``A`` (m) and ``phase`` (rad) of each component (vectors, or scalars),
    ``doppler`` of :func:`encounter_doppler`, ``t`` in s. The 1st-order load of a DOF is
    ``sum A (Re H cos(x) - Im H sin(x))``, which is waveForceRAO.m's ``|H| A cos(x + arg H)``
    without its square root and arctangent. :meth:`Sea.loads` and the generated C
    (``<prefix>_wave_loads``, printed from this SX) evaluate this one formula.
    """
    x = ca.fabs(w - w**2 * doppler) * t + phase
    return ca.vertcat(A * ca.cos(x), A * ca.sin(x))


#: The wave spectra a sea is drawn from (MSS waveDirectionalSpectrum's names)
WaveSpectrum = Literal["Modified PM", "JONSWAP", "Torsethaugen"]


def omega_max_of(hydro: HydroData) -> float:
    """A sea's highest frequency (rad/s): the RAOs' last, at most 3 rad/s (MSS's example)."""
    return min(3.0, float(hydro.forceRAO.w[-1]))


@dataclass(kw_only=True, frozen=True)
class Sea:
    """Waves from ``beta_wave`` (rad in {n}, MSS's: 0 following sea at psi = 0) on a vessel.

    ``Omega`` (nf), ``mu`` (nd), ``Amp`` (nf x nd), ``phases`` (nf x nd): the sea's components,
    as :func:`~rbk_sym.marine.waves.waveDirectionalSpectrum` and ``waveForceRAO`` make them;
    ``S`` and ``dOmega`` the spectrum for the drift.
    """

    hydro: HydroData
    Omega: np.ndarray
    mu: np.ndarray
    Amp: np.ndarray
    phases: np.ndarray
    beta_wave: float
    S: np.ndarray
    dOmega: float
    drift: bool = True
    #: The speed (m/s) of the encounter frequency ``w_e = |w - w^2 U cos(beta) / g|``: fixed, as
    #: waveForceRAO.m takes it. With the state's ``u`` in its place ``w_e t`` would feed the
    #: speed back into the phase, growing with t (the phase should be ``int w_e dt``).
    U: float = 0.0
    #: The significant wave height (m) of the spectrum the components were drawn from; a
    #: generated simulator's ``Hs`` scales them by ``Hs / Hs`` (the drift by its square).
    Hs: float = 1.0
    #: The spectrum's name and parameters (``[Hs, w0]``, JONSWAP's ``[Hs, w0, gamma]``)
    spectrum: WaveSpectrum | Literal[""] = ""
    parameters: tuple[float, ...] = ()

    def record(self, t: float) -> dict[str, Any]:
        """What the sea is, for ``show``; ``Hs_components`` is ``4 sqrt(sum A^2 / 2)``."""
        del t  # the sea's record does not change in time
        return {
            "hydro": self.hydro.name, "spectrum": self.spectrum,
            "parameters": list(self.parameters),
            "direction_deg": math.degrees(self.beta_wave), "frequencies": int(self.Omega.size),
            "directions": int(self.mu.size), "speed": self.U,
            "Hs_components": 4 * math.sqrt(float(np.sum(self.Amp**2)) / 2),
        }  # fmt: skip

    @staticmethod
    def record_text(r: dict[str, Any]) -> str:
        """:meth:`record`'s line."""
        par = ", ".join(f"{x:g}" for x in r["parameters"])
        return (f"waves: {r['spectrum']} [{par}] on {r['hydro']}'s RAOs, going "
                f"{r['direction_deg']:g} deg, {r['frequencies']} x {r['directions']} components "
                f"(their Hs {r['Hs_components']:.3g} m), "
                f"encounter speed {r['speed']:g} m/s")  # fmt: skip

    @classmethod
    def from_spectrum(
        cls, hydro: HydroData, spectrum: WaveSpectrum, parameters: list[float], beta_wave: float, *,
        frequencies: int = 100, directions: int = 1, omega_max: float | None = None,
        seed: int = 1, drift: bool = True, U: float = 0.0,
    ) -> Sea:  # fmt: skip
        """The sea of ``spectrum`` ('Modified PM', 'JONSWAP', 'Torsethaugen'), drawn with ``seed``.

        ``directions`` > 1 spreads it (cos^2); ``omega_max`` defaults to the RAOs' last
        frequency, at most 3 rad/s (MSS's example); the phases are ``waveForceRAO.m``'s.
        """
        w_max = omega_max if omega_max is not None else omega_max_of(hydro)
        rng = np.random.default_rng(seed)
        _, Omega, Amp, S, _, mu = waveDirectionalSpectrum(
            spectrum, parameters, frequencies, w_max, directions > 1, max(directions, 2), rng
        )
        return cls(
            hydro=hydro, Omega=Omega.ravel(), mu=mu.ravel(), Amp=Amp,
            phases=mss_phases(frequencies, mu.size), beta_wave=float(beta_wave), S=S.ravel(),
            dOmega=w_max / frequencies, drift=drift, U=float(U), Hs=float(parameters[0]),
            spectrum=spectrum, parameters=tuple(map(float, parameters)),
        )  # fmt: skip

    @cached_property
    def rao_state(self) -> WaveForceState:
        """The force RAOs at the sea's frequencies and its phases (``waveForceRAO``'s tables)."""
        return initial_state(self.hydro, self.Omega, self.Omega.size, self.mu.size, self.phases)

    @cached_property
    def drift_table(self) -> np.ndarray | None:
        """The mean drift at each of the vessel's headings [heading, DOF]; None without it."""
        if not self.drift or self.hydro.driftfrc is None:
            return None
        return drift_by_heading(self.hydro, self.S, self.Omega, self.dOmega)

    @cached_property
    def _tables(self) -> tuple[ca.Function, ca.Function | None]:
        """Heading interpolants of :attr:`rao_state` (Re, Im) and :attr:`drift_table`."""
        st = self.rao_state
        h = np.asarray(self.hydro.headings, dtype=float)
        vals = np.concatenate([st.re.transpose(2, 0, 1).reshape(h.size, -1),
                               st.im.transpose(2, 0, 1).reshape(h.size, -1)], axis=1)  # fmt: skip
        rao = ca.interpolant("rao", "linear", [h], vals.T.ravel(order="F"))
        mean = self.drift_table
        drift = (
            None
            if mean is None
            else ca.interpolant("drift", "linear", [h], mean.T.ravel(order="F"))
        )
        return rao, drift

    def loads(
        self, t: Any, psi: Any, U: Any, Hs: Any = None, beta_wave: Any = None
    ) -> tuple[Any, Any, Any]:
        """``(tau_wave1, tau_drift, zeta)`` as CasADi SX of time, heading and encounter speed.

        :func:`environment_loads` passes the sea's own fixed ``U``; any expression may be
        given (``waveForceRAO``'s ``U`` argument). ``Hs`` (m) and ``beta_wave`` (rad), when
        given, replace the sea's: the components scale by ``Hs / self.Hs`` and the drift by
        its square, which is the spectrum at that ``Hs`` for the Modified PM and JONSWAP forms
        at a fixed peak frequency (Torsethaugen's shape changes with Hs: it is the file's, scaled).
        """
        gain = 1.0 if Hs is None else Hs / self.Hs
        beta_wave = self.beta_wave if beta_wave is None else beta_wave
        rao, drift = self._tables
        nf, nd = self.Omega.size, self.mu.size
        tau = ca.SX.zeros(6)
        zeta = ca.SX(0)
        W = ca.DM(self.Omega)
        for k in range(nd):
            beta = _wrap(beta_wave - psi + self.mu[k])
            cs = wave_component(t, W, gain * ca.DM(self.Amp[:, k]), ca.DM(self.phases[:, k]),
                                encounter_doppler(beta, U, self.hydro.g))  # fmt: skip
            c, s = cs[:nf], cs[nf:]
            zeta += ca.sum1(c)
            H = ca.reshape(rao(beta), nf, 12)  # frequency x (6 Re, 6 Im)
            for d in range(6):
                tau[d] += ca.dot(c, H[:, d]) - ca.dot(s, H[:, 6 + d])
        tau_drift = ca.SX.zeros(6)
        if drift is not None:
            tau_drift = gain**2 * drift(_wrap(beta_wave - psi))
        return tau, tau_drift, zeta


@dataclass(kw_only=True, frozen=True)
class Wind:
    """A mean wind of ``speed`` (m/s) from ``direction`` (rad in {n}, where it comes from).

    Blendermann's coefficients of ``vessel_no`` (:data:`BLENDERMANN_VESSELS`), the frontal and
    lateral projected areas ``AFw``, ``ALw`` (m^2), ``sH``, ``sL`` (m) and ``Loa`` (m).
    """

    speed: float
    direction: float
    vessel_no: int
    AFw: float
    ALw: float
    sH: float
    sL: float
    Loa: float
    #: Gusts along the mean direction, ``sum A cos(2 pi f t + phase)`` (m/s): the components
    #: of :func:`~rbk_sym.marine.wind.gust_components`; empty: the mean wind alone.
    gust_f: tuple[float, ...] = ()
    gust_A: tuple[float, ...] = ()
    gust_phase: tuple[float, ...] = ()
    #: The gusts' spectrum (``Harris`` or ``NORSOK``), for the record; "" without gusts.
    gusts: GustSpectrum | Literal[""] = ""

    def record(self, t: float) -> dict[str, Any]:
        """What the wind is, for ``show``: its gusts' deviation and its speed at ``t`` (s)."""
        gusts = np.asarray(self.gust_A, dtype=float)
        return {
            "speed": self.speed, "direction_deg": math.degrees(self.direction),
            "vessel_type": self.vessel_no, "gusts": self.gusts or None,
            "gust_std": math.sqrt(float(np.sum(gusts**2)) / 2),
            "speed_now": self.speed + float(self.gust(np.array([float(t)]))[0]),
        }  # fmt: skip

    @staticmethod
    def record_text(r: dict[str, Any]) -> str:
        """:meth:`record`'s line."""
        gust = f", {r['gusts']} gusts (std {r['gust_std']:.3g} m/s)" if r["gusts"] else ""
        return (f"wind: {r['speed']:g} m/s from {r['direction_deg']:g} deg{gust}, now "
                f"{r['speed_now']:.4g} m/s; Blendermann type {r['vessel_type']}")  # fmt: skip

    def gust(self, t: Any) -> Any:
        """The gust speed ``V_g(t)`` (m/s, SX or float) added to the mean wind."""
        if not self.gust_f:
            return 0.0 * t
        f, A, ph = (np.asarray(a, dtype=float) for a in (self.gust_f, self.gust_A, self.gust_phase))
        if isinstance(t, (ca.SX, ca.MX)):
            return ca.dot(ca.DM(A), ca.cos(2 * math.pi * ca.DM(f) * t + ca.DM(ph)))
        return np.cos(2 * math.pi * np.multiply.outer(np.asarray(t, dtype=float), f) + ph) @ A

    def loads(
        self, t: Any, psi: Any, u: Any, v: Any, speed: Any = None, direction: Any = None
    ) -> Any:
        """``tau_wind = [X, Y, 0, K, 0, N]`` (SX) at time ``t``, heading and body velocity.

        Fossen (2021), Ch. 10.1. ``speed`` and ``direction``, when given, replace the mean
        wind's (a generated simulator's parameters); the gusts, drawn at ``self.speed``, scale
        by ``speed / self.speed`` (a constant turbulence intensity: an approximation of their
        spectrum at the new speed, exact at ``self.speed``).

        X, Y and N as :func:`~rbk_sym.marine.wind.blendermann94`; K = q CK A_Lw H_m with the
        mean height ``H_m = A_Lw / Loa`` (Blendermann's heeling moment, which MSS computes as
        ``CK`` but does not return). The relative wind is ``u_rw = u - V cos(beta - psi)``,
        ``v_rw = v - V sin(beta - psi)`` with ``beta = direction + pi`` (where the wind goes),
        and ``gamma_rw = -atan2(v_rw, u_rw)``.
        """
        gust = self.gust(t)
        if speed is None:
            V = self.speed + gust
        else:  # the gusts' standard deviation in proportion (a constant turbulence intensity)
            V = speed + (speed / self.speed if self.speed > 0 else 0.0) * gust
        going = (self.direction if direction is None else direction) + math.pi
        u_rw = u - V * ca.cos(going - psi)
        v_rw = v - V * ca.sin(going - psi)
        g = -ca.atan2(v_rw, u_rw)
        V2 = u_rw**2 + v_rw**2
        CX, CY, CK, CN = blendermann_coefficients(
            backend_for(g), g, self.vessel_no, self.AFw, self.ALw, self.sH, self.sL, self.Loa
        )
        q = 0.5 * RHO_AIR * V2
        Hm = self.ALw / self.Loa
        return ca.vertcat(q * CX * self.AFw, q * CY * self.ALw, 0, q * CK * self.ALw * Hm, 0,
                          q * CN * self.ALw * self.Loa)  # fmt: skip


def environment_loads(
    state_names: tuple[str, ...], t: Any, x: Any, sea: Sea | None, wind: Wind | None
) -> list[Any]:
    """``[tau_wave1, tau_drift, tau_wind, zeta]`` (SX) at time ``t`` and state ``x``.

    The heading and velocities are read from ``x`` by ``state_names`` (Euler, quaternion or
    a reduced model); the encounter frequency takes the sea's fixed speed ``Sea.U``.
    """
    at = {n: x[i] for i, n in enumerate(state_names)}
    if "psi" in at:
        psi = at["psi"]
    else:  # unit quaternion [eta_q, eps1, eps2, eps3]: the zyx yaw of its rotation
        q = ca.vertcat(*(at[n] for n in ("eta_q", "eps1", "eps2", "eps3")))
        psi = euler_from_R(Rquat(q))[2]
    u, v = at["u"], at.get("v", 0)
    zero = ca.SX.zeros(6)
    w1, drift, zeta = sea.loads(t, psi, sea.U) if sea is not None else (zero, zero, ca.SX(0))
    return [w1, drift, wind.loads(t, psi, u, v) if wind is not None else zero, zeta]


#: The loads (6 entries in {b}) by key and their CSV prefix: the 6-entry outputs of
#: :meth:`Sea.loads` and :meth:`Wind.loads`, in :func:`environment_loads`' order
LOAD_COLUMNS = tuple((n, n.removeprefix("tau_")) for n in (*SEA_OUTPUTS[:2], *WIND_OUTPUTS))


def loads_function(state_names: tuple[str, ...], sea: Sea | None, wind: Wind | None) -> ca.Function:
    """``(t, x) -> [tau_wave1, tau_drift, tau_wind, zeta]``: :func:`environment_loads`.

    Of a state named ``state_names``; built once for a run's model and for its record.
    """
    t, x = ca.SX.sym("t"), ca.SX.sym("x", len(state_names))
    return ca.Function("loads", [t, x], environment_loads(state_names, t, x, sea, wind))


def loads_along(F: ca.Function, t: np.ndarray, X: np.ndarray) -> dict[str, np.ndarray]:
    """The loads (``tau_wave1``, ``tau_drift``, ``tau_wind``: n x 6) and ``zeta`` (n) along a run.

    ``F`` is :func:`loads_function`'s, evaluated at each time ``t[k]`` and state ``X[k]``.
    """
    out = F.map(len(t))(np.asarray(t, dtype=float).reshape(1, -1), np.asarray(X, dtype=float).T)
    loads = {k: np.asarray(o).T for (k, _), o in zip(LOAD_COLUMNS, out[:3], strict=True)}
    loads["zeta"] = np.asarray(out[3]).ravel()
    return loads
