"""Weights and bounds of the OCP, checked once: symmetric PSD weights, lower <= upper.

HPIPM (as the casadi wheel ships it) needs finite bounds on every bounded entry: an open side
of a one-sided bound is put :data:`OPEN` times the bound's scale away (:func:`closed`), far
enough never to be active and near enough for the interior-point method's conditioning.
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["OPEN", "bound_vectors", "closed", "weight_matrix"]

#: How far (relative to ``max(1, |bound|)``) the open side of a one-sided bound is put.
OPEN = 1e4


def weight_matrix(W: Any, n: int, name: str, default: np.ndarray) -> np.ndarray:
    """A weight as a symmetric positive semidefinite ``n x n`` matrix (a vector is its diagonal)."""
    if W is None:
        return default
    A = np.asarray(W, dtype=float)
    if A.ndim == 1:
        if A.shape != (n,):
            raise ValueError(
                f"{name}: must have {n} diagonal entries or be {n}x{n} (got {A.shape})"
            )
        A = np.diag(A)
    if A.shape != (n, n) or not np.all(np.isfinite(A)):
        raise ValueError(f"{name}: must be a finite {n}x{n} matrix (got shape {A.shape})")
    if np.abs(A - A.T).max(initial=0.0) > 1e-12 * max(1.0, np.abs(A).max(initial=0.0)):
        raise ValueError(f"{name}: must be symmetric")
    if n and np.linalg.eigvalsh(A)[0] < -1e-12 * max(1.0, np.abs(A).max()):
        raise ValueError(f"{name}: must be positive semidefinite (no negative weights)")
    return A


def bound_vectors(lo: Any, hi: Any, n: int, name: str) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper bounds of length ``n`` (None is unbounded); lower <= upper."""
    lo_a = -np.inf * np.ones(n) if lo is None else np.asarray(lo, dtype=float).reshape(-1)
    hi_a = np.inf * np.ones(n) if hi is None else np.asarray(hi, dtype=float).reshape(-1)
    for a, nm in ((lo_a, f"{name}_min"), (hi_a, f"{name}_max")):
        if a.shape != (n,) or np.any(np.isnan(a)):
            raise ValueError(f"{nm}: must have {n} entries (got {a.size})")
    bad = np.flatnonzero(lo_a > hi_a)
    if bad.size:
        i = int(bad[0])
        raise ValueError(
            f"{name}_min[{i}] = {lo_a[i]} > {name}_max[{i}] = {hi_a[i]}: lower bound above upper"
        )
    for a, nm, sign in ((lo_a, f"{name}_min", 1), (hi_a, f"{name}_max", -1)):
        wrong = np.flatnonzero(a * sign == np.inf)
        if wrong.size:
            raise ValueError(f"{nm}[{int(wrong[0])}]: an infinite bound must open that side")
    return lo_a, hi_a


def closed(lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Bounds with an open side of a one-sided bound made finite (:data:`OPEN` away).

    Entries open on both sides stay infinite (they are not handed to HPIPM as bounds).
    """
    lo, hi = np.array(lo, dtype=float), np.array(hi, dtype=float)
    one_lo = np.isfinite(hi) & ~np.isfinite(lo)
    one_hi = np.isfinite(lo) & ~np.isfinite(hi)
    lo[one_lo] = hi[one_lo] - OPEN * np.maximum(1.0, np.abs(hi[one_lo]))
    hi[one_hi] = lo[one_hi] + OPEN * np.maximum(1.0, np.abs(lo[one_hi]))
    return lo, hi
