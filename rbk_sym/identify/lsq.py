"""Least squares on a tall regressor without holding it: QR factors accumulated in chunks.

The stacked system ``A theta = y`` (rows ``6 k + i``: DOF ``i`` of sample ``k``) is never
formed. For each DOF ``i`` the factor ``R_i`` of ``[A_i | y_i] = Q_i R_i`` is accumulated over
chunks of samples (TSQR: ``R = qr([R_prev; chunk])``). Everything the fit needs is exact in
the factors, since ``Q_i`` is orthonormal: the weighted system's SVD, residual norms per DOF,
column norms, and the Gram matrix of the constrained fit. Memory and time are linear in the
chunk, not in the log.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import cast

import numpy as np

__all__ = ["CHUNK", "Factors", "WeightedSystem", "accumulate", "chunked"]

#: Samples per chunk: large enough for numpy to be fast, small enough to stay in cache.
CHUNK = 20_000


def _qr_r(M: np.ndarray, ncol: int) -> np.ndarray:
    """The ``ncol x ncol`` upper-triangular factor of ``M`` (zero rows added when short)."""
    R = cast(np.ndarray, np.linalg.qr(M, mode="r"))  # mode "r" returns the factor alone
    if R.shape[0] < ncol:
        R = np.vstack([R, np.zeros((ncol - R.shape[0], ncol))])
    return R


@dataclass(frozen=True)
class Factors:
    """``R[i]``: the factor of ``[A_i | y_i]`` ((p + 1) square) for each DOF ``i``; ``n`` rows."""

    R: np.ndarray  # (6, p + 1, p + 1)
    n: int

    @property
    def n_params(self) -> int:
        """Columns of ``A``."""
        return self.R.shape[2] - 1

    def residual_rms(self, theta: np.ndarray) -> np.ndarray:
        """RMS of ``y_i - A_i theta`` for each DOF (the units of ``y``)."""
        v = np.r_[theta, -1.0]
        return np.sqrt(np.array([float(np.sum((Ri @ v) ** 2)) for Ri in self.R]) / self.n)

    def column_norms(self) -> np.ndarray:
        """``|A[:, j]|`` of the unweighted stacked regressor."""
        return np.sqrt(np.sum(self.R[:, :, :-1] ** 2, axis=(0, 1)))

    def weighted(self, w: np.ndarray) -> WeightedSystem:
        """The system with DOF ``i``'s rows times ``w[i]``, as one factor."""
        ncol = self.R.shape[2]
        return WeightedSystem(
            _qr_r(np.vstack([wi * Ri for wi, Ri in zip(w, self.R, strict=True)]), ncol), 6 * self.n
        )


@dataclass(frozen=True)
class WeightedSystem:
    """The factor ``[[R_A, r_y], [0, rho]]`` of ``[A_w | y_w]`` (``rows`` rows of the system)."""

    R: np.ndarray
    rows: int

    @property
    def R_A(self) -> np.ndarray:
        """The factor of ``A_w``."""
        return self.R[:-1, :-1]

    @property
    def r_y(self) -> np.ndarray:
        """``Q^T y_w`` (its first ``p`` entries)."""
        return self.R[:-1, -1]

    def residual_ss(self, theta: np.ndarray) -> float:
        """``|y_w - A_w theta|^2``."""
        return float(np.sum((self.R @ np.r_[theta, -1.0]) ** 2))

    def column_norms(self) -> np.ndarray:
        """``|A_w[:, j]|``."""
        return np.linalg.norm(self.R_A, axis=0)

    def gram(self) -> tuple[np.ndarray, np.ndarray, float]:
        """``A_w^T A_w``, ``A_w^T y_w`` and ``y_w^T y_w``."""
        return self.R_A.T @ self.R_A, self.R_A.T @ self.r_y, float(np.sum(self.R[:, -1] ** 2))


def accumulate(chunks: Iterator[tuple[np.ndarray, np.ndarray]], n_params: int) -> Factors:
    """:class:`Factors` of the blocks ``(Y, y)``: ``Y`` (k, 6, p) regressor rows, ``y`` (k, 6)."""
    ncol = n_params + 1
    R = np.zeros((6, ncol, ncol))
    n = 0
    for Y, y in chunks:
        for i in range(6):
            R[i] = _qr_r(np.vstack([R[i], np.column_stack([Y[:, i, :], y[:, i]])]), ncol)
        n += len(y)
    return Factors(R, n)


def chunked(
    n: int, make: Callable[[slice], tuple[np.ndarray, np.ndarray]]
) -> Iterator[tuple[np.ndarray, np.ndarray]]:
    """``make(rows)`` for consecutive slices of ``CHUNK`` samples."""
    for start in range(0, n, CHUNK):
        yield make(slice(start, min(n, start + CHUNK)))
