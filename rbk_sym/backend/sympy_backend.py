"""SymPy: exact algebra and proofs; vectors are ``(n, 1)`` matrices."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import ClassVar

import numpy as np
import sympy as sp

from rbk_sym.backend.base import Backend, Expr, elementary_of

__all__ = ["SympyBackend"]


class SympyBackend(Backend):
    """SymPy matrices and expressions, exact."""

    name = "sympy"
    elementary: ClassVar[dict[str, Callable[..., Expr]]] = elementary_of(
        sp, fabs=sp.Abs, fmin=sp.Min, fmax=sp.Max
    )

    def if_positive(self, x: Expr, a: Expr, c: Expr) -> Expr:
        return sp.Piecewise((a, x > 0), (c, True))

    def matrix(self, rows: Sequence[Sequence[Expr]]) -> Expr:
        return sp.Matrix([list(r) for r in rows])

    def vector(self, items: Sequence[Expr]) -> Expr:
        return sp.Matrix(list(items))

    def as_vector(self, x: Expr, n: int) -> Expr:
        v = sp.Matrix(x) if not isinstance(x, sp.MatrixBase) else x
        if v.shape == (1, n):
            v = v.T
        if v.shape != (n, 1):
            raise ValueError(f"expected a vector of length {n}, got shape {v.shape}")
        return sp.Matrix(v)

    def as_matrix(self, x: Expr, n: int, m: int) -> Expr:
        a = sp.Matrix(x)
        if a.shape != (n, m):
            raise ValueError(f"expected a {n}x{m} matrix, got shape {a.shape}")
        return a

    def segment(self, x: Expr, start: int, stop: int) -> Expr:
        return x[start:stop, 0]

    def zeros(self, n: int, m: int) -> Expr:
        return sp.zeros(n, m)

    def eye(self, n: int) -> Expr:
        return sp.eye(n)

    def block(self, blocks: Sequence[Sequence[Expr]]) -> Expr:
        return sp.Matrix.vstack(*[sp.Matrix.hstack(*r) for r in blocks])

    def vcat(self, parts: Sequence[Expr]) -> Expr:
        return sp.Matrix.vstack(*parts)

    def hcat(self, columns: Sequence[Expr]) -> Expr:
        return sp.Matrix.hstack(*columns)

    def solve(self, A: Expr, b: Expr) -> Expr:
        return A.LUsolve(b)

    def dot(self, a: Expr, b: Expr) -> Expr:
        return (a.T @ b)[0, 0]

    def cross(self, a: Expr, b: Expr) -> Expr:
        return a.cross(b)

    def to_numpy(self, x: Expr) -> np.ndarray:
        a = np.array(sp.Matrix(x).evalf(), dtype=float)
        return a.reshape(-1) if a.shape[1] == 1 else a

    def symbols(self, name: str, n: int) -> Expr:
        return sp.Matrix(sp.symbols(f"{name}_0:{n}", real=True))

    def jacobian(self, f: Expr, x: Expr) -> Expr:
        return sp.Matrix(f).jacobian(x)

    @property
    def symbolic(self) -> bool:
        return True

    def substitute(self, f: Expr, x: Expr, value: Expr) -> Expr:
        return f.subs(dict(zip(list(x), list(value), strict=True)))

    def const(self, a: Expr) -> Expr:
        return sp.Matrix(np.asarray(a, dtype=float)) if np.ndim(a) else sp.Float(float(a))
