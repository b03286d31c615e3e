"""CasADi SX, MX and DM: derivatives, code generation, optimization; vectors are columns."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any, ClassVar

import casadi as ca
import numpy as np

from rbk_sym.backend.base import Backend, Expr, elementary_of

__all__ = ["CasadiBackend"]


class CasadiBackend(Backend):
    """CasADi SX, MX or DM, whichever the arguments carry (``kind``)."""

    elementary: ClassVar[dict[str, Callable[..., Expr]]] = elementary_of(ca)

    def if_positive(self, x: Expr, a: Expr, c: Expr) -> Expr:
        return ca.if_else(x > 0, a, c)

    def __init__(self, kind: Any = ca.SX) -> None:
        self.kind: Any = kind
        self.name = f"casadi-{kind.__name__}"

    def matrix(self, rows: Sequence[Sequence[Expr]]) -> Expr:
        return ca.vertcat(*[ca.horzcat(*r) for r in rows])

    def vector(self, items: Sequence[Expr]) -> Expr:
        return ca.vertcat(*items)

    def as_vector(self, x: Expr, n: int) -> Expr:
        if not isinstance(x, (ca.SX, ca.MX, ca.DM)):
            x = ca.vertcat(*[v for v in np.reshape(np.asarray(x, dtype=object), -1)])
        if x.shape == (1, n):
            x = x.T
        if x.shape != (n, 1):
            raise ValueError(f"expected a vector of length {n}, got shape {x.shape}")
        return x

    def as_matrix(self, x: Expr, n: int, m: int) -> Expr:
        if not isinstance(x, (ca.SX, ca.MX, ca.DM)):
            x = ca.vertcat(*[ca.horzcat(*r) for r in x])
        if x.shape != (n, m):
            raise ValueError(f"expected a {n}x{m} matrix, got shape {x.shape}")
        return x

    def zeros(self, n: int, m: int) -> Expr:
        return self.kind.zeros(n, m)

    def eye(self, n: int) -> Expr:
        return self.kind.eye(n)

    def block(self, blocks: Sequence[Sequence[Expr]]) -> Expr:
        return ca.blockcat([list(r) for r in blocks])

    def vcat(self, parts: Sequence[Expr]) -> Expr:
        return ca.vertcat(*parts)

    def hcat(self, columns: Sequence[Expr]) -> Expr:
        return ca.horzcat(*columns)

    def solve(self, A: Expr, b: Expr) -> Expr:
        return ca.solve(A, b)

    def dot(self, a: Expr, b: Expr) -> Expr:
        return ca.dot(a, b)

    def cross(self, a: Expr, b: Expr) -> Expr:
        return ca.cross(a, b)

    def to_numpy(self, x: Expr) -> np.ndarray:
        a = np.array(ca.DM(x), dtype=float)
        return a.reshape(-1) if a.shape[1] == 1 else a

    def symbols(self, name: str, n: int) -> Expr:
        if self.kind is ca.DM:
            raise TypeError(f"{self.name}: no symbols in a numeric backend")
        return self.kind.sym(name, n)

    def jacobian(self, f: Expr, x: Expr) -> Expr:
        return ca.jacobian(f, x)

    @property
    def symbolic(self) -> bool:
        return self.kind is not ca.DM

    def substitute(self, f: Expr, x: Expr, value: Expr) -> Expr:
        return ca.substitute(f, x, value)

    def const(self, a: Expr) -> Expr:
        return ca.DM(np.asarray(a, dtype=float)) if np.ndim(a) else float(a)
