"""First-order wave loads from force RAOs, and mean drift (Fossen 2021, Ch. 10.2.4-10.2.5).

:func:`waveForceRAO` is MSS's ``waveForceRAO.m`` (its arguments, then ``state``; its outputs,
then the new ``state``): the real and imaginary parts of the zero-speed force RAOs are
interpolated (linearly, extrapolated) in frequency at the sea's ``Omega`` once, and in the
relative heading at each call; the loads are the superposition over frequencies and directions

    tau_i(t) = sum_jk |H_i(w_j, beta_k)| A_jk cos(w_e,jk t + arg H_i(w_j, beta_k) + eps_jk)

with the encounter frequency ``w_e = |w - w^2 U cos(beta) / g|`` and random phases ``eps``
drawn once (Eq. 10.96); the wave elevation at the CO is ``sum A_jk cos(w_e,jk t + eps_jk)``
(Eq. 10.83). :func:`mean_drift` is the second-order mean drift from ``driftfrc``.
Frames: loads in {b} (N, N m), headings relative to the bow (rad, 0 following sea).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from rbk_sym.marine.hydro import HydroData

__all__ = [
    "WaveForceState",
    "drift_by_heading",
    "initial_state",
    "mean_drift",
    "mss_phases",
    "waveForceRAO",
]


@dataclass(frozen=True)
class WaveForceState:
    """What ``waveForceRAO.m`` keeps in persistent variables.

    The RAOs at the sea's frequencies (``re``, ``im``: [DOF, frequency, RAO heading]) and the
    random phases [frequency, direction].
    """

    re: np.ndarray
    im: np.ndarray
    randomPhases: np.ndarray


def _interp1(x: np.ndarray, y: np.ndarray, xi: np.ndarray) -> np.ndarray:
    """MATLAB's ``interp1(x, y, xi, 'linear', 'extrap')`` along the first axis of ``y``."""
    x = np.asarray(x, dtype=float)
    k = np.clip(np.searchsorted(x, xi, side="right") - 1, 0, x.size - 2)
    s = (xi - x[k]) / (x[k + 1] - x[k])
    y0, y1 = y[k], y[k + 1]
    return y0 + (y1 - y0) * (s.reshape(s.shape + (1,) * (y.ndim - 1)))


def mss_phases(numFreqIntervals: int, numDirections: int) -> np.ndarray:
    """``2 pi rand(nf, nd)`` after ``rng(12345, 'twister')``, as ``waveForceRAO.m`` draws them.

    The Mersenne twister seeded 12345, filled column by column as MATLAB fills a matrix.
    GNU Octave seeds its twister otherwise, so its phases differ: pass them as ``phases``.
    """
    draws = np.random.RandomState(12345).random_sample(numFreqIntervals * numDirections)
    return 2 * math.pi * draws.reshape(numDirections, numFreqIntervals).T


def initial_state(
    vessel: HydroData, Omega: np.ndarray, nf: int, nd: int, phases: Any = None
) -> WaveForceState:
    """``waveForceRAO.m``'s persistent tables at the sea's frequencies ``Omega``.

    The zero-speed force RAOs' Re and Im (interpolated linearly, extrapolated) and the phases
    (``phases``, or :func:`mss_phases`).
    """
    rao = vessel.forceRAO
    if rao.phase is None:
        raise ValueError("vessel.forceRAO.phase: missing (a force RAO needs its phases)")
    amp, ph = rao.amp[:, :, :, 0], rao.phase[:, :, :, 0]  # zero speed, as MSS
    re, im = amp * np.cos(ph), amp * np.sin(ph)  # [DOF, w, heading]
    re_i = np.stack([_interp1(rao.w, re[d], Omega) for d in range(6)])
    im_i = np.stack([_interp1(rao.w, im[d], Omega) for d in range(6)])
    P = mss_phases(nf, nd) if phases is None else np.asarray(phases, dtype=float).reshape(nf, nd)
    if not np.all(np.isfinite(P)):
        raise ValueError("phases: must be finite (rad)")
    return WaveForceState(re_i, im_i, P)


def waveForceRAO(
    t: float,
    S_M: np.ndarray,
    Amp: np.ndarray,
    Omega: np.ndarray,
    mu: np.ndarray,
    vessel: HydroData,
    U: float,
    psi: float,
    beta_wave: float,
    numFreqIntervals: int,
    state: WaveForceState | None = None,
    *,
    phases: Any = None,
) -> tuple[np.ndarray, float, WaveForceState]:
    """MSS ``waveForceRAO``: ``tau_wave1`` (6, N and N m in {b}) and the wave elevation (m).

    ``S_M``, ``Amp``, ``Omega``, ``mu``: :func:`~rbk_sym.marine.waves.waveDirectionalSpectrum`'s;
    ``U`` (m/s), ``psi`` (rad), ``beta_wave`` (rad, the waves' direction in {n}, 0 following
    sea). ``state=None`` is MSS's ``clear waveForceRAO``: the RAOs are interpolated at
    ``Omega`` and the phases drawn (:func:`mss_phases`, or ``phases`` given), then returned.
    """
    Omega = np.asarray(Omega, dtype=float).ravel()
    mu = np.atleast_1d(np.asarray(mu, dtype=float)).ravel()
    nf, nd = numFreqIntervals, mu.size
    Amp = np.asarray(Amp, dtype=float).reshape(nf, nd)
    for name, v in (("t", t), ("U", U), ("psi", psi), ("beta_wave", beta_wave)):
        if not math.isfinite(v):
            raise ValueError(f"{name}: must be finite (got {v!r})")
    if state is None:
        state = initial_state(vessel, Omega, nf, nd, phases)
    g = vessel.g
    beta_RAO = np.mod(beta_wave - psi + mu, 2 * math.pi)
    w_e = np.abs(Omega[:, None] - (Omega[:, None] ** 2 / g) * U * np.cos(beta_RAO[None, :]))
    arg = w_e * t + state.randomPhases
    zeta = float(np.sum(Amp * np.cos(arg)))
    headings = vessel.headings
    tau = np.empty(6)
    for d in range(6):
        re = _interp1(headings, state.re[d].T, beta_RAO).T  # [frequency, direction]
        im = _interp1(headings, state.im[d].T, beta_RAO).T
        H = re + 1j * im
        tau[d] = float(np.sum(np.abs(H) * Amp * np.cos(arg + np.angle(H))))
    return tau, zeta, state


def drift_by_heading(
    vessel: HydroData, S: np.ndarray, Omega: np.ndarray, dOmega: float
) -> np.ndarray:
    """``2 sum_j S(w_j) dw D_i(w_j, beta_h)`` at each of the vessel's headings: [heading, DOF].

    The drift force per unit amplitude squared ``D`` (``vessel.driftfrc``, zero speed,
    interpolated in frequency as the RAOs are) times ``A_j^2 = 2 S(w_j) dw`` (Fossen 2021,
    Eq. 10.101); zeros for a vessel without ``driftfrc``.
    """
    h = np.asarray(vessel.headings, dtype=float)
    if vessel.driftfrc is None:
        return np.zeros((h.size, 6))
    d = vessel.driftfrc
    Omega = np.asarray(Omega, dtype=float).ravel()
    A2 = 2 * np.asarray(S, dtype=float).ravel() * dOmega
    return np.stack([A2 @ _interp1(d.w, d.amp[k, :, :, 0], Omega) for k in range(6)], axis=1)


def mean_drift(
    vessel: HydroData, S: np.ndarray, Omega: np.ndarray, dOmega: float, beta: float, U: float = 0.0
) -> np.ndarray:
    """The mean 2nd-order drift loads (6, N and N m) in a sea of spectrum ``S(Omega)``.

    :func:`drift_by_heading` interpolated linearly in the relative heading ``beta`` (rad).
    Zero for a vessel without ``driftfrc``. ``U`` is not used: the tables are at zero speed.
    """
    table = drift_by_heading(vessel, S, Omega, dOmega)
    return _interp1(vessel.headings, table, np.array([beta % (2 * math.pi)]))[0]
