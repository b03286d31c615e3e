"""Wave spectra and the directional spectrum (Fossen 2021, Ch. 10.2), as MSS computes them.

MSS's names, argument orders and return values (``LIBRARY/environment/``): :func:`waveSpectrum`
(eight spectra by number), :func:`torsetSpectrum`, :func:`waveDirectionalSpectrum`. Units: SI,
frequencies ``w`` in rad/s, spectra ``S(w)`` in m^2 s, angles in rad. MSS replaces a first
frequency of 0 by 1e-4 (the spectra are singular there); so do these.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, Protocol

import numpy as np

__all__ = [
    "SPECTRA",
    "spectrum_at",
    "torsetSpectrum",
    "waveDirectionalSpectrum",
    "waveSpectrum",
]

G = 9.81  # m/s^2, as MSS
_EPS = 1e-4  # rad/s: MSS's replacement of w = 0

#: ``waveSpectrum``'s numbers: the spectrum and its parameters, in order.
SPECTRA: dict[int, tuple[str, tuple[str, ...]]] = {
    1: ("Bretschneider", ("A", "B")),
    2: ("Pierson-Moskowitz", ("Vwind20",)),
    3: ("ITTC-Modified Pierson-Moskowitz (Hs, T0)", ("Hs", "T0")),
    4: ("ITTC-Modified Pierson-Moskowitz (Hs, T1)", ("Hs", "T1")),
    5: ("ITTC-Modified Pierson-Moskowitz (Hs, Tz)", ("Hs", "Tz")),
    6: ("JONSWAP (Vwind10, fetch)", ("Vwind10", "fetch")),
    7: ("JONSWAP (Hs, w0, gamma)", ("Hs", "w0", "gamma")),
    8: ("Torsethaugen (Hs, w0)", ("Hs", "w0")),
}
#: The ITTC forms' ``A = a Hs^2 / T^4`` and ``B = b / T^4`` (types 3, 4, 5).
_ITTC = {3: (487.0, 1949.0), 4: (173.0, 691.0), 5: (123.0, 495.0)}


def _frequencies(W: Any) -> np.ndarray:
    w = np.array(W, dtype=float).ravel()
    if w.size == 0 or not np.all(np.isfinite(w)) or np.any(w < 0):
        raise ValueError("W: must be finite frequencies >= 0 (rad/s)")
    if w[0] == 0:
        w[0] = _EPS
    return w


def _pm_form(w: np.ndarray, A: float, B: float) -> np.ndarray:
    """``A w^-5 exp(-B / w^4)`` (Bretschneider's form, Eq. 10.51)."""
    return A * w**-5 * np.exp(-B / w**4)


def _jonswap(w: np.ndarray, alpha: float, w0: float, gamma: float) -> np.ndarray:
    sigma = np.where(w < w0, 0.07, 0.09)
    S1 = alpha * G**2 * w**-5 * np.exp(-(5 / 4) * (w0 / w) ** 4)
    return S1 * gamma ** np.exp(-((w - w0) ** 2) / (2 * (sigma * w0) ** 2))


def waveSpectrum(
    spectrumType: int, Parameter: Sequence[float], W: Any, PlotFlag: int = 0
) -> np.ndarray:
    """MSS ``waveSpectrum``: the wave elevation spectrum ``S(w)`` (m^2 s) at ``W`` (rad/s).

    ``spectrumType`` and ``Parameter`` as :data:`SPECTRA` lists them: 1 Bretschneider [A, B];
    2 Pierson-Moskowitz [V20]; 3, 4, 5 ITTC-modified PM [Hs, T0 | T1 | Tz]; 6 JONSWAP [V10,
    fetch]; 7 JONSWAP [Hs, w0, gamma] (gamma outside [1, 7]: DNV's from Hs and w0); 8
    Torsethaugen [Hs, w0]. A column vector, as MSS returns. ``PlotFlag`` is MSS's and ignored.
    """
    if spectrumType not in SPECTRA:
        raise ValueError(f"spectrumType: must be one of 1..8 (got {spectrumType!r})")
    names = SPECTRA[spectrumType][1]
    p = np.asarray(Parameter, dtype=float).ravel()
    if p.size < len(names) or not np.all(np.isfinite(p[: len(names)])):
        raise ValueError(f"Parameter: spectrum {spectrumType} takes finite [{', '.join(names)}]")
    w = _frequencies(W)
    if spectrumType == 1:
        S = _pm_form(w, p[0], p[1])
    elif spectrumType == 2:
        S = _pm_form(w, 8.1e-3 * G**2, 0.74 * (G / p[0]) ** 4)
    elif spectrumType in _ITTC:
        a, b = _ITTC[spectrumType]
        S = _pm_form(w, a * p[0] ** 2 / p[1] ** 4, b / p[1] ** 4)
    elif spectrumType == 6:
        V10, fetch = p[0], p[1]
        xtilde = G * fetch / V10**2
        w0 = 2 * math.pi * 3.5 * (G / V10) * xtilde**-0.33
        S = _jonswap(w, 0.076 * xtilde**-0.22, w0, 3.3)
    elif spectrumType == 7:
        Hs, w0, gamma = p[0], p[1], p[2]
        if gamma < 1 or gamma > 7:  # DNV's gamma from the steepness
            k = 2 * math.pi / (w0 * math.sqrt(Hs))
            gamma = 5.0 if k <= 3.6 else (math.exp(5.75 - 1.15 * k) if k <= 5 else 1.0)
        alpha = (5 / 16) * Hs**2 * w0**4 / G**2
        S = (1 - 0.287 * math.log(gamma)) * _jonswap(w, alpha, w0, gamma)
    else:
        S = _torsethaugen(p[0], p[1], w)
    return np.asarray(S, dtype=float).reshape(-1, 1)


def _pow(a: complex, b: float) -> complex:
    """MATLAB's ``a^b`` on scalars: the principal value, complex for a < 0."""
    return complex(a) ** b


def _log(a: float) -> complex:
    return complex(math.log(a)) if a > 0 else complex(math.log(-a), math.pi)


def _shape_norm(n: float, m: float) -> complex:
    """Torsethaugen's ``G0`` of the spectral shape ``f^-n exp(-(n/m) f^-m)``."""
    arg = (n - 1) / m
    return (
        1 / ((1 / m) * math.gamma(arg) * _pow(n / m, -arg))
        if arg < 0
        else 1 / ((1 / m) * math.gamma(arg) / _pow(n / m, arg))
    )


def _gamma_norm(n: float, m: float, gamma: float) -> complex:
    """Torsethaugen's ``A_gamma`` of the peak enhancement ``gamma`` (shape ``n``, ``m``)."""
    a1m, b1m, c1m = 4.1, 2.0 * m**0.28 - 5.3, -1.45 * m**0.1 + 0.96
    a2m, b2m, c2m = 2.2 / m**3.3 + 0.57, -0.58 * m**0.37 + 0.53, -1.04 / m**1.9 + 0.94
    f1 = a1m / _pow(n - b1m, -c1m) if c1m < 0 else a1m * _pow(n - b1m, c1m)
    f2 = a2m / _pow(n, -b2m) + c2m if b2m < 0 else a2m * _pow(n, b2m) + c2m
    return (1 + f1 * _log(gamma) ** f2) / gamma


def _peaked(f_n: np.ndarray, gamma: float, n: float, m: float) -> np.ndarray:
    """``gamma^exp(-(f_n - 1)^2 / 2 sigma^2) f_n^-n exp(-(n/m) f_n^-m)``, sigma 0.07 | 0.09."""
    below = np.flatnonzero(f_n < 1)
    last = int(below[-1]) + 1 if below.size else 0  # as MSS: sigma_a up to the last f_n < 1
    two_sigma2 = np.where(np.arange(f_n.size) < last, 2 * 0.07**2, 2 * 0.09**2)
    return gamma ** np.exp(-((f_n - 1) ** 2) / two_sigma2) * f_n**-n * np.exp(-(n / m) * f_n**-m)


def torsetSpectrum(Hs: float, wo: float, W: Any) -> np.ndarray:
    """MSS ``torsetSpectrum``: the two-peaked Torsethaugen spectrum (m^2 s) for ``Hs``, ``w0``.

    A wind sea and a swell, each a JONSWAP-like peak (Torsethaugen and Haver 2004). Zero for
    ``Hs <= 0``, and zero (as MSS: "outside validity range") where MSS's formulas go complex.
    """
    return _torsethaugen(Hs, wo, _frequencies(W)).reshape(-1, 1)


def _torsethaugen(Hs: float, wo: float, w: np.ndarray) -> np.ndarray:
    if not (math.isfinite(Hs) and math.isfinite(wo) and wo > 0):
        raise ValueError("Hs, w0: must be finite, w0 > 0")
    if Hs <= 0:
        return np.zeros(w.size)
    Tp = 2 * math.pi / wo
    af, ae, au, a10, a1 = 6.6, 2.0, 25.0, 0.7, 0.5
    kg, kg0, kg1, r, k0, k00, m0, b1 = 35.0, 3.5, 1.0, 0.857, 0.5, 3.2, 4.0, 2.0
    a20, a2, a3, s0, s1, b2, b3 = 0.6, 0.3, 6.0, 0.08, 3.0, 0.7, 3.0
    tf = af * Hs ** (1 / 3)
    if Tp < tf:  # wind dominated
        tl = ae * Hs**0.5
        eps1 = (tf - Tp) / (tf - tl)
        rpw = (1 - a10) * math.exp(-((eps1 / a1) ** 2)) + a10
        hsw, hss = rpw * Hs, math.sqrt(1 - rpw**2) * Hs
        tpw: complex = complex(Tp)
        tps = tf + b1
        sp = (2 * math.pi / 9.81) * hsw / Tp**2
        gammaw, gammas = kg * (1 + kg0 * math.exp(-Hs / kg1)) * sp**r, 1.0
        nw = k0 * math.sqrt(Hs) + k00
        mw = m0
        ns, ms = nw, max(mw, 1.0)
        g0s, g0w = _shape_norm(ns, ms), _shape_norm(nw, mw)
    else:  # swell dominated
        epsu = (Tp - tf) / (au - tf)
        rps = (1 - a20) * math.exp(-((epsu / a2) ** 2)) + a20
        hss, hsw = rps * Hs, math.sqrt(1 - rps**2) * Hs
        tps = Tp
        ns = k0 * math.sqrt(Hs) + k00
        ms, nw = m0, ns
        mw = m0 * (1 - b2 * math.exp(-Hs / b3))
        s4 = s0 * (1 - math.exp(-Hs / s1))
        g0s, g0w = _shape_norm(ns, ms), _shape_norm(nw, mw)
        tpw = _pow((g0w * hsw**2) / (16 * s4 * 0.4**nw), 1 / (nw - 1))
        sf = (2 * math.pi / 9.81) * Hs / tf**2
        gammaw = 1.0
        gammas = kg * (1 + kg0 * math.exp(-Hs / kg1)) * sf**r * (1 + a3 * epsu)
    agammaw, agammas = _gamma_norm(nw, mw, gammaw), _gamma_norm(ns, ms, gammas)
    f = w / (2 * math.pi)
    parts = []
    for tp, hs, g0, ag, gam, n, m in ((tpw, hsw, g0w, agammaw, gammaw, nw, mw),
                                      (tps, hss, g0s, agammas, gammas, ns, ms)):  # fmt: skip
        if (isinstance(tp, complex) and tp.imag != 0) or any(
            isinstance(v, complex) and v.imag != 0 for v in (g0, ag)
        ):
            return np.zeros(w.size)  # MSS: complex output set to zero
        tp_r = tp.real if isinstance(tp, complex) else tp
        shape = _peaked(f * tp_r, gam, n, m)
        parts.append((g0.real * ag.real) * shape * (tp_r * hs**2 / 16) / (2 * math.pi))
    return parts[0] + parts[1]


class _Uniform(Protocol):
    def random(self) -> float: ...  # one uniform draw in [0, 1), as MATLAB's rand()


_DIRECTIONAL = {"Modified PM": 5, "JONSWAP": 7, "Torsethaugen": 8}


def spectrum_at(spectrumType: str, Parameters: Sequence[float], Omega: np.ndarray) -> np.ndarray:
    """``S(Omega)`` of :func:`waveDirectionalSpectrum`'s spectrum names, at given frequencies.

    'Modified PM' is ITTC's in ``Tz = 0.710 T0`` with ``T0 = 2 pi / w0``.
    """
    if spectrumType not in _DIRECTIONAL:
        raise ValueError(
            f"spectrumType: must be one of {', '.join(_DIRECTIONAL)} (got {spectrumType!r})"
        )
    Hs, w0 = float(Parameters[0]), float(Parameters[1])
    if spectrumType == "Modified PM":
        return waveSpectrum(5, [Hs, 0.710 * 2 * math.pi / w0], Omega).ravel()
    if spectrumType == "JONSWAP":
        if w0 * math.sqrt(Hs) < 0 or w0 * math.sqrt(Hs) > 1.75:
            raise ValueError("Parameters: JONSWAP needs w0 sqrt(Hs) in [0, 1.75] (MSS's rule)")
        return waveSpectrum(7, [Hs, w0, float(Parameters[2])], Omega).ravel()
    return waveSpectrum(8, [Hs, w0], Omega).ravel()


def waveDirectionalSpectrum(
    spectrumType: str,
    Parameters: Sequence[float],
    numFreqIntervals: int,
    omegaMax: float,
    spreadingFlag: bool = False,
    numDirections: int = 16,
    rng: _Uniform | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """MSS ``waveDirectionalSpectrum``: ``[S_M, Omega, Amp, S, M, mu]``.

    ``S_M(Omega, mu) = S(Omega) M(mu)`` on ``numFreqIntervals`` frequencies, each drawn
    uniformly in its interval of ``omegaMax / numFreqIntervals``, and with ``spreadingFlag``
    on ``numDirections`` directions in [-pi/2, pi/2] (drawn the same way) with the spreading
    ``M = (2/pi) cos^2(mu)`` normalized by its trapezoidal integral (Eq. 10.72). ``Amp =
    sqrt(2 S_M dOmega dmu)``, the components' amplitudes (m). MSS draws with ``rand()``; here
    ``rng`` (default: a fresh ``numpy.random.default_rng()``), directions first as MSS does.
    """
    if not isinstance(numFreqIntervals, int) or numFreqIntervals < 1:
        raise ValueError("numFreqIntervals: must be an integer >= 1")
    if not (math.isfinite(omegaMax) and omegaMax > 0):
        raise ValueError("omegaMax: must be a finite number > 0 (rad/s)")
    draw = rng if rng is not None else np.random.default_rng()
    if spreadingFlag:
        if not isinstance(numDirections, int) or numDirections < 2:
            raise ValueError("numDirections: must be an integer >= 2")
        dmu = math.pi / (numDirections - 1)
        mu = np.array([-math.pi / 2 + i * dmu + (draw.random() - 0.5) * dmu
                       for i in range(numDirections)])  # fmt: skip
        mu = np.clip(mu, -math.pi / 2, math.pi / 2)
        M = (2 / math.pi) * np.cos(mu) ** 2
        M = M / np.trapezoid(M, mu)
    else:
        mu, M, dmu = np.zeros(1), np.ones(1), 1.0
    dw = omegaMax / numFreqIntervals
    Omega = np.array(
        [i * dw + dw / 2 + (draw.random() - 0.5) * dw for i in range(numFreqIntervals)]
    )
    S = spectrum_at(spectrumType, Parameters, Omega)
    S_M = np.outer(S, M)
    Amp = np.sqrt(2 * S_M * dw * dmu)
    return S_M, Omega.reshape(-1, 1), Amp, S.reshape(-1, 1), M.reshape(-1, 1), mu.reshape(-1, 1)
