"""What differentiating ``nu`` by Savitzky-Golay does to the inertia: the smoothing bias.

A window wide against the motion lowers ``nu_dot`` where the motion is fast; the least-squares
fit of ``tau = M nu_dot + ...`` then makes ``M`` larger. In one DOF, with ``G(w)`` the
filter's gain on the derivative (:func:`~rbk_sym.identify.smoothing.derivative_gain`) and
``W(w) = w^2 S(w)`` the spectrum of the true ``nu_dot``, the estimate is ``M`` times
``sum G W / sum G^2 W``. ``S`` is the periodogram of the logged ``nu`` less its white-noise
floor (the noise the residual of the smoothing measures), so the bias comes from the log's
own motion; :func:`choose_half_width` picks the widest window whose bias stays small, and
:func:`prepare` gives the fit its samples: smoothed ``nu`` and its derivative, and the noise.
"""

from __future__ import annotations

import numpy as np

from rbk_sym.identify.smoothing import centre_gain, derivative_gain, savitzky_golay
from rbk_sym.io.logs import LogData

__all__ = [
    "MAX_HALF_WIDTH",
    "MIN_HALF_WIDTH",
    "SG_ORDER",
    "TARGET",
    "choose_half_width",
    "default_half_width",
    "prepare",
    "smoothing_bias",
]

#: The degree of the Savitzky-Golay polynomial
SG_ORDER = 4

#: The default window is the widest whose smoothing bias is at most this (relative)
TARGET = 0.005
#: The periodogram is averaged over len / BAND bins to find the motion's band
BAND = 200
#: A band is motion where its average is this many times the noise floor
CLEAR = 4.0
#: Widest window the default considers (2 x 25 + 1 samples)
MAX_HALF_WIDTH = 25
#: Narrowest window the default takes: 7 samples (at 5 a quartic interpolates, and the
#: smoothing residual no longer measures the noise)
MIN_HALF_WIDTH = 3


def _spectra(t: np.ndarray, nu: np.ndarray, noise: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(w h, W)``: frequencies (rad per sample) and each channel's ``nu_dot`` power (columns)."""
    # mirrored, so the periodic extension has no jump at the ends (a jump leaks power into
    # every frequency, which the w^2 of a derivative would make the largest)
    x = np.concatenate([nu, nu[::-1]]) - nu.mean(axis=0)
    n = len(x)
    s2 = np.asarray(noise, dtype=float) ** 2
    P = np.abs(np.fft.rfft(x, axis=0)) ** 2 / n  # white noise of variance s^2: s^2 a bin
    # the motion's band: where the periodogram, averaged over BAND bins, stands clear of the
    # noise floor; outside it the bins are noise (weighted by w^2 they would swamp the sums)
    m = max(1, len(P) // BAND)
    c = np.cumsum(np.vstack([np.zeros((1, P.shape[1])), P]), axis=0)  # a running mean, O(n)
    lo = np.clip(np.arange(len(P)) - m // 2, 0, len(P))
    hi = np.clip(lo + m, 0, len(P))
    S = (c[hi] - c[lo]) / (hi - lo)[:, None]
    W = np.where(S > CLEAR * s2, P - s2, 0.0)  # less the floor: each bin's noise averages s^2
    wh = 2 * np.pi * np.fft.rfftfreq(n)
    keep = np.any(W != 0, axis=1)  # the band only: the filter's response is costly on 10^6 bins
    return wh[keep], wh[keep, None] ** 2 * W[keep]


def _bias(wh: np.ndarray, W: np.ndarray, half_width: int, order: int) -> np.ndarray:
    """``sum G W / sum G^2 W - 1`` per channel (0 where there is no motion)."""
    G = derivative_gain(wh, half_width, order)[:, None]
    den = (G**2 * W).sum(axis=0)
    num = (G * W).sum(axis=0)
    return np.where(den > 0, num / np.where(den > 0, den, 1.0) - 1.0, 0.0)


def smoothing_bias(t: np.ndarray, nu: np.ndarray, noise: np.ndarray, half_width: int,
                   order: int = 4) -> np.ndarray:  # fmt: skip
    """Relative bias of the inertia each DOF's ``nu_dot`` drives (6,): ``sum G W / sum G^2 W - 1``.

    On the log's mean step; 0 for a channel without motion above its noise.
    """
    wh, W = _spectra(t, nu, noise)
    return _bias(wh, W, half_width, order)


def choose_half_width(t: np.ndarray, nu: np.ndarray, noise: np.ndarray, order: int = 4) -> int:
    """The widest half-width (3 to 25) whose smoothing bias is at most :data:`TARGET` in every DOF.

    Wide windows let less noise through, so the widest that keeps the motion is taken; the
    narrowest when none does (its bias is then reported and warned of).
    """
    wh, W = _spectra(t, nu, noise)  # once: the spectrum does not depend on the window
    best = MIN_HALF_WIDTH
    for k in range(MIN_HALF_WIDTH, MAX_HALF_WIDTH + 1):
        if 2 * k + 1 + 10 > len(t) or np.max(np.abs(_bias(wh, W, k, order))) > TARGET:
            break
        best = k
    return best


def prepare(log: LogData, half_width: int) -> tuple[np.ndarray, ...]:
    """``(nu, nu_dot, eta, tau, noise)``: the samples used and the noise of each nu channel."""
    nu_s, nud_f = savitzky_golay(log.t, log.nu, half_width, SG_ORDER)
    res = log.nu - nu_s
    gain = centre_gain(half_width, SG_ORDER)
    noise = np.sqrt(np.mean(res[half_width:-half_width] ** 2, axis=0) / (1 - gain))
    if log.nu_dot is not None:
        nu, nud, sl = log.nu, log.nu_dot, slice(0, len(log.t))
    else:
        nu, nud, sl = nu_s, nud_f, slice(half_width, len(log.t) - half_width)
    eta = log.eta if log.eta is not None else np.zeros_like(log.nu)
    return nu[sl], nud[sl], eta[sl], log.tau[sl], noise


def default_half_width(log: LogData) -> int:
    """The widest window that keeps the log's motion (its noise measured at the narrowest)."""
    if log.nu_dot is not None:
        return MIN_HALF_WIDTH  # not used to differentiate
    k = min(MIN_HALF_WIDTH, max(1, (len(log.t) - 11) // 2))
    *_, noise = prepare(log, k)
    return choose_half_width(log.t, log.nu, noise, SG_ORDER)
