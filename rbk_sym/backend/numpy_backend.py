"""numpy: quick numbers; vectors are 1-D arrays."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import ClassVar

import numpy as np

from rbk_sym.backend.base import Backend, Expr, elementary_of

__all__ = ["NumpyBackend"]


class NumpyBackend(Backend):
    """numpy arrays and floats."""

    name = "numpy"
    elementary: ClassVar[dict[str, Callable[..., Expr]]] = elementary_of(
        np,
        fabs=np.abs,
        atan2=np.arctan2,
        asin=lambda x: np.arcsin(np.clip(x, -1.0, 1.0)),  # round-off past +-1 is not NaN
    )

    def if_positive(self, x: Expr, a: Expr, c: Expr) -> Expr:
        return a if float(x) > 0 else c

    def norm(self, sq: Expr) -> Expr:
        return float(np.sqrt(sq)) if float(sq) > 0 else 0.0  # no sqrt of a negative

    def matrix(self, rows: Sequence[Sequence[Expr]]) -> Expr:
        return np.array(rows, dtype=float)

    def vector(self, items: Sequence[Expr]) -> Expr:
        return np.array(items, dtype=float).reshape(-1)

    def as_vector(self, x: Expr, n: int) -> Expr:
        v = np.asarray(x, dtype=float).reshape(-1)
        if v.shape != (n,):
            raise ValueError(f"expected a vector of length {n}, got {v.size} entries")
        return v

    def as_matrix(self, x: Expr, n: int, m: int) -> Expr:
        a = np.asarray(x, dtype=float)
        if a.shape != (n, m):
            raise ValueError(f"expected a {n}x{m} matrix, got shape {a.shape}")
        return a

    def zeros(self, n: int, m: int) -> Expr:
        return np.zeros((n, m))

    def eye(self, n: int) -> Expr:
        return np.eye(n)

    def block(self, blocks: Sequence[Sequence[Expr]]) -> Expr:
        return np.block([list(r) for r in blocks])

    def vcat(self, parts: Sequence[Expr]) -> Expr:
        return np.concatenate([np.reshape(p, -1) for p in parts])

    def hcat(self, columns: Sequence[Expr]) -> Expr:
        return np.column_stack(columns)

    def solve(self, A: Expr, b: Expr) -> Expr:
        return np.linalg.solve(A, b)

    def dot(self, a: Expr, b: Expr) -> Expr:
        return float(np.dot(a, b))

    def outer(self, a: Expr, b: Expr) -> Expr:
        return np.outer(a, b)

    def row(self, v: Expr) -> Expr:
        return np.reshape(v, (1, -1))

    def cross(self, a: Expr, b: Expr) -> Expr:
        return np.cross(a, b)

    def to_numpy(self, x: Expr) -> np.ndarray:
        return np.asarray(x, dtype=float)

    def const(self, a: Expr) -> Expr:
        return np.asarray(a, dtype=float) if np.ndim(a) else float(a)

    @property
    def numeric(self) -> bool:
        return True
