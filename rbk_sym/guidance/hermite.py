"""MSS's cubic Hermite spline paths and their adaptive LOS law, under MSS's names.

``GNC/hermiteSpline.m`` and ``GNC/ALOSpsiHermite.m``. The path through MSS's ``wpt`` is a
modified-Akima (``makima``) spline of each coordinate in a parameter ``w`` from 0 to ``N_interval``
(the waypoints evenly in ``w``), sampled at the integers: about one sample a time step ``h`` at
speed ``Umax``. ``pp_x``, ``pp_y`` are SciPy's ``Akima1DInterpolator(method="makima")`` (MATLAB's
``makima``, the same slopes), called where MSS calls ``ppval``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from rbk_sym.guidance.mss import _waypoints

if TYPE_CHECKING:
    from scipy.interpolate import Akima1DInterpolator

__all__ = ["ALOSpsiHermite", "ALOSpsiHermiteState", "hermiteSpline"]


@dataclass(frozen=True)
class ALOSpsiHermiteState:
    """``ALOSpsiHermite``'s persistent variable: the crab-angle estimate ``beta_hat`` (rad)."""

    beta_hat: float = 0.0


def hermiteSpline(
    wpt: Mapping[str, Any], Umax: float, h: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray,
           Akima1DInterpolator, Akima1DInterpolator, int, np.ndarray]:  # fmt: skip
    """A cubic Hermite (makima) path through ``wpt``, sampled (MSS ``hermiteSpline``).

    ``[w_path, x_path, y_path, dx_path, dy_path, pi_h, pp_x, pp_y, N_forward, kappa] =
    hermiteSpline(wpt, Umax, h)``: ``w_path = 0..N_interval`` with ``N_interval = floor(L / Umax /
    h) + 1`` (``L`` the polyline's length, m); the samples' positions (m), derivatives in ``w``,
    tangent angles ``pi_h`` (rad) and curvature ``kappa`` (1/m, signed); ``N_forward = round(Umax /
    (L / N_interval))``, the samples a look-ahead second spans.
    """
    try:
        from scipy.interpolate import Akima1DInterpolator
    except ImportError:  # an optional dependency
        raise ImportError("hermiteSpline: needs SciPy (pip install 'rbk-sym[hydro]')") from None
    X, Y = _waypoints(wpt, "xy")
    if not (Umax > 0 and h > 0 and math.isfinite(Umax) and math.isfinite(h)):
        raise ValueError("Umax and h must be positive numbers")
    length = float(np.sum(np.sqrt(np.diff(X) ** 2 + np.diff(Y) ** 2)))
    N_interval = math.floor(length / Umax / h) + 1
    delta = length / N_interval
    N_forward = round(Umax / delta)
    w_path = np.linspace(0.0, N_interval, N_interval + 1)
    idx = np.linspace(0.0, N_interval, X.size)
    if np.any(np.diff(idx) <= 0):
        raise ValueError("wpt: too many waypoints for the path's samples (raise Umax or h)")
    pp_x = Akima1DInterpolator(idx, X, method="makima")
    pp_y = Akima1DInterpolator(idx, Y, method="makima")
    pp_x.extrapolate = pp_y.extrapolate = True  # as ppval: ALOSpsiHermite looks one past the end
    dx, dy = pp_x(w_path, 1), pp_y(w_path, 1)
    ddx, ddy = pp_x(w_path, 2), pp_y(w_path, 2)
    with np.errstate(divide="ignore", invalid="ignore"):  # a standstill of the spline: inf
        kappa = (dx * ddy - dy * ddx) / (dx**2 + dy**2) ** 1.5
    return (w_path, pp_x(w_path), pp_y(w_path), dx, dy, np.arctan2(dy, dx), pp_x, pp_y,
            int(N_forward), kappa)  # fmt: skip


def ALOSpsiHermite(
    w_path: np.ndarray, x_path: np.ndarray, y_path: np.ndarray, dx_path: np.ndarray,
    dy_path: np.ndarray, pi_h: np.ndarray, x: float, y: float, h: float, Delta_h: float,
    pp_x: Akima1DInterpolator, pp_y: Akima1DInterpolator, idx_start: int, N_horizon: int,
    gamma_h: float | None = None, state: ALOSpsiHermiteState | None = None,
) -> tuple[float, int, float, ALOSpsiHermiteState]:  # fmt: skip
    """LOS (or adaptive LOS) guidance on a Hermite path (MSS ``ALOSpsiHermite``).

    ``[LOSangle, idx_start, y_e] = ALOSpsiHermite(w_path, x_path, y_path, dx_path, dy_path, pi_h, x,
    y, h, Delta_h, pp_x, pp_y, idx_start, N_horizon[, gamma_h])``. The nearest of the next
    ``N_horizon`` samples from ``idx_start`` (1-based; MSS evaluates the spline at those indices as
    parameter values, and so does this), the signed cross-track error to it, and ``pi_h - atan(y_e /
    Delta_h)`` (the course, without ``gamma_h``) or ``pi_h - beta_hat - atan(y_e / Delta_h)`` with
    ``beta_hat`` adapted (the heading, MSS's ALOS).
    """
    s = state or ALOSpsiHermiteState()
    idx_end = min(idx_start + N_horizon, len(w_path))
    w = np.arange(idx_start, idx_end + 1, dtype=float)
    dist = np.sqrt((pp_x(w) - x) ** 2 + (pp_y(w) - y) ** 2)
    j = int(np.argmin(dist))
    idx_start = idx_start + j
    i = idx_start - 1
    cross = dx_path[i] * (y - y_path[i]) - dy_path[i] * (x - x_path[i])
    y_e = float(np.sign(cross) * dist[j])
    if gamma_h is None:
        return float(pi_h[i] - math.atan(y_e / Delta_h)), idx_start, y_e, s
    b = s.beta_hat
    angle = float(pi_h[i] - b - math.atan(y_e / Delta_h))
    b = b + h * gamma_h * Delta_h * y_e / math.sqrt(Delta_h**2 + y_e**2)
    return angle, idx_start, y_e, ALOSpsiHermiteState(b)
