"""Smoothing and differentiation of logged signals: Savitzky-Golay on any time grid."""

from __future__ import annotations

import numpy as np

__all__ = ["centre_gain", "savitzky_golay"]


def savitzky_golay(
    t: np.ndarray, y: np.ndarray, half_width: int, order: int = 4
) -> tuple[np.ndarray, np.ndarray]:
    """Smoothed ``y`` and ``dy/dt`` by a local polynomial least-squares fit (Savitzky-Golay).

    Each sample gets the polynomial of degree ``order`` fitted to the ``2 half_width + 1``
    samples around it (in its own time, so the grid need not be uniform); near the ends the
    window is shifted inwards. Exact for polynomials up to ``order``; zero phase lag inside.
    For ``y = sin(w t)`` on a grid of step ``h`` the derivative's relative error is
    ``O((w h half_width)^order)`` (order 4 by default: 3e-6 at ``w h half_width = 0.2``); white
    noise is amplified by ``1 / (h sqrt(sum j^2))`` or more. ``y`` is (n,) or (n, k).
    """
    n = len(t)
    w = 2 * half_width + 1
    if order < 2 or half_width < 1 or w > n or w <= order:
        raise ValueError(
            f"half_width: need 2 half_width + 1 > order = {order} and <= {n} samples "
            f"(got {half_width})"
        )
    y2 = y.reshape(n, -1)
    start = np.clip(np.arange(n) - half_width, 0, n - w)
    idx = start[:, None] + np.arange(w)[None, :]  # (n, w) window indices
    dt = t[idx] - t[:, None]  # local time, centred on the sample
    scale = np.abs(dt).max(axis=1, keepdims=True)
    V = (dt / scale)[:, :, None] ** np.arange(order + 1)[None, None, :]  # (n, w, order + 1)
    coef = np.linalg.solve(np.einsum("nwi,nwj->nij", V, V), np.einsum("nwi,nwk->nik", V, y2[idx]))
    return coef[:, 0, :].reshape(y.shape), (coef[:, 1, :] / scale).reshape(y.shape)


def centre_gain(k: int, order: int) -> float:
    """Weight of a sample in its own smoothed value (uniform grid).

    The weight of the sample itself in its smoothed value (uniform grid): noise left in the
    residual ``y - smooth`` has variance ``(1 - gain) s^2``.
    """
    j = np.arange(-k, k + 1, dtype=float)
    V = j[:, None] ** np.arange(order + 1)
    return float(np.linalg.pinv(V)[0, k])
