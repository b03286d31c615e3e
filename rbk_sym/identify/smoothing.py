"""Smoothing and differentiation of logged signals: Savitzky-Golay on any time grid."""

from __future__ import annotations

import numpy as np

__all__ = ["centre_gain", "derivative_gain", "savitzky_golay"]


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
    h = np.diff(t)
    if np.ptp(h) <= 1e-9 * float(np.median(h)):  # a uniform grid: one filter for all inside
        s, d = _uniform(y2, float(np.median(h)), half_width, order)
        return s.reshape(y.shape), d.reshape(y.shape)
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


def _weights(offsets: np.ndarray, order: int) -> tuple[np.ndarray, np.ndarray]:
    """Value and derivative weights of the least-squares polynomial.

    ``offsets`` are the window's local times (the sample itself at 0) in sample steps.
    """
    scale = float(np.abs(offsets).max())
    P = np.linalg.pinv((offsets / scale)[:, None] ** np.arange(order + 1))
    return P[0], P[1] / scale


def _uniform(y: np.ndarray, h: float, k: int, order: int) -> tuple[np.ndarray, np.ndarray]:
    """:func:`savitzky_golay` on a grid of step ``h``.

    A sliding window inside; the shifted windows of the first and last ``k`` samples one by one.
    """
    n, w = len(y), 2 * k + 1
    c0, c1 = _weights(np.arange(-k, k + 1, dtype=float), order)
    win = np.lib.stride_tricks.sliding_window_view(y, w, axis=0)  # (n - w + 1, cols, w), a view
    smooth, deriv = np.empty_like(y), np.empty_like(y)
    smooth[k : n - k], deriv[k : n - k] = win @ c0, win @ c1 / h
    j = np.arange(w, dtype=float)
    for i in (*range(k), *range(n - k, n)):
        start = 0 if i < k else n - w
        a, b = _weights(j - (i - start), order)
        smooth[i], deriv[i] = a @ y[start : start + w], b @ y[start : start + w] / h
    return smooth, deriv


def derivative_gain(wh: np.ndarray, half_width: int, order: int = 4) -> np.ndarray:
    """The derivative filter's response over the exact derivative's, ``H(w) / (i w)``.

    Inside a uniform grid of step ``h``, at ``wh = w h`` (rad per sample, in ``[0, pi]``): real
    (the window is symmetric), 1 at 0, below 1 where the window smooths the motion.
    """
    j = np.arange(-half_width, half_width + 1, dtype=float)
    _, c1 = _weights(j, order)
    wh = np.asarray(wh, dtype=float)
    safe = np.where(wh > 0, wh, 1.0)
    return np.where(wh > 0, np.sin(np.outer(safe, j)) @ c1 / safe, 1.0)
