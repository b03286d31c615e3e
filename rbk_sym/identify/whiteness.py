"""The output-error fit's own adequacy: whether its residuals are white, as sensor noise is.

A model that is the log's leaves residuals that are the sensors' white noise; a model too small
for the log (3 DOF fitted to a 6-DOF vessel's log, a force left out) leaves correlated ones,
and its Cramer-Rao standard deviations, which assume white residuals of the sensors' size, then
understate the error. For each output column, on its own samples in time order (residuals in
units of the sensor's standard deviation):

- the Ljung-Box statistic ``Q = n (n + 2) sum_{k=1..L} rho_k^2 / (n - k)`` over
  :data:`LAGS` lags (Ljung and Box 1978), against the chi-square quantile of
  :data:`ALPHA` with ``L`` degrees of freedom (Wilson-Hilferty's form, within 0.3 % of it);
- the variance factor ``v tau``: ``v`` the residuals' mean square (1 for white noise of the
  stated size), ``tau = 1 + 2 sum_{k=1..L} (1 - k / (L + 1)) rho_k`` their long-run variance
  over their variance (Bartlett's window; 1 for white noise). The largest over the columns
  scales the covariance (:func:`variance_factor`): a first-order correction for correlated
  residuals, which does not cover a model error's bias in general.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["ALPHA", "LAGS", "chi2_quantile", "ljung_box", "variance_factor", "whiteness"]

#: Lags of the test, in each column's own samples
LAGS = 20
#: The test's level: correlated residuals are reported when Q is beyond this quantile
ALPHA = 1e-3
_Z = {1e-3: 3.090232306167813}


def chi2_quantile(dof: int, alpha: float = ALPHA) -> float:
    """The upper ``alpha`` quantile of chi-square with ``dof`` degrees of freedom.

    Wilson and Hilferty (1931): ``dof (1 - 2/(9 dof) + z sqrt(2/(9 dof)))^3``.
    """
    z = _Z[alpha]
    a = 2.0 / (9.0 * dof)
    return dof * (1.0 - a + z * math.sqrt(a)) ** 3


def _autocorrelation(e: np.ndarray, lags: int) -> np.ndarray:
    """``rho_1..rho_lags`` of the series ``e`` (its mean taken off)."""
    d = e - e.mean()
    c0 = float(d @ d)
    if c0 <= 0:
        return np.zeros(lags)
    return np.array([float(d[:-k] @ d[k:]) / c0 for k in range(1, lags + 1)])


def ljung_box(e: np.ndarray, lags: int = LAGS) -> float:
    """Ljung-Box's ``Q`` of the series ``e`` over ``lags`` lags."""
    n = e.size
    rho = _autocorrelation(e, lags)
    return float(n * (n + 2) * np.sum(rho**2 / (n - np.arange(1, lags + 1))))


def whiteness(residuals: np.ndarray, columns: tuple[str, ...]) -> dict[str, dict[str, Any]]:
    """The whiteness of each output column's residuals.

    Per column: ``Q``, its ``critical`` value, ``white``, ``lag1`` (rho_1), ``rms`` (in the
    sensor's std) and ``factor`` (``v tau``). ``residuals`` (rows x columns, NaN where no
    sample) are in units of each sensor's std. Columns with fewer than ``4 LAGS`` samples are
    left out.
    """
    out: dict[str, dict[str, Any]] = {}
    crit = chi2_quantile(LAGS)
    for j, c in enumerate(columns):
        e = residuals[:, j]
        e = e[np.isfinite(e)]
        if e.size < 4 * LAGS:
            continue
        rho = _autocorrelation(e, LAGS)
        q = ljung_box(e, LAGS)
        tau = 1.0 + 2.0 * float(np.sum((1 - np.arange(1, LAGS + 1) / (LAGS + 1)) * rho))
        v = float(np.mean(e**2))
        out[c] = {"Q": q, "critical": crit, "white": bool(q <= crit), "lag1": float(rho[0]),
                  "rms": math.sqrt(v), "factor": max(v * tau, 0.0)}  # fmt: skip
    return out


def variance_factor(report: dict[str, dict[str, Any]]) -> float:
    """The largest ``v tau`` of :func:`whiteness`'s columns, at least 1."""
    return max([1.0, *(r["factor"] for r in report.values())])
