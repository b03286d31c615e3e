"""Thin backend layer: the few array operations the chapter's formulas need.

Every formula in :mod:`rbk_sym` is written once against this layer and runs unchanged on
SymPy (exact algebra), CasADi SX/MX/DM (derivatives, code generation, optimization) and numpy
(quick numbers). Arithmetic (``+``, ``-``, scalar ``*``, ``@``, ``.T``, indexing) is native to
all three; only construction, concatenation and linear solves differ, and those live here.

Vectors are columns: ``(n, 1)`` in SymPy and CasADi, 1-D arrays of length ``n`` in numpy.
The backend is picked from the arguments: any CasADi object selects CasADi, else any SymPy
object selects SymPy, else numpy.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import casadi as ca
import numpy as np
import sympy as sp

#: An expression or array of any backend (SymPy, CasADi, numpy).
Expr = Any

__all__ = [
    "NUMPY",
    "Backend",
    "CasadiBackend",
    "Expr",
    "NumpyBackend",
    "SympyBackend",
    "backend_for",
]


class Backend:
    """Construction, concatenation and solves for one array library."""

    name: str = "abstract"

    def matrix(self, rows: Sequence[Sequence[Expr]]) -> Expr:
        """Matrix from a list of rows of scalar expressions."""
        raise NotImplementedError

    def vector(self, items: Sequence[Expr]) -> Expr:
        """Column vector from scalar expressions."""
        raise NotImplementedError

    def as_vector(self, x: Expr, n: int) -> Expr:
        """Convert ``x`` to this backend's column vector of length ``n``."""
        raise NotImplementedError

    def as_matrix(self, x: Expr, n: int, m: int) -> Expr:
        """Convert ``x`` to this backend's ``n x m`` matrix."""
        raise NotImplementedError

    def segment(self, x: Expr, start: int, stop: int) -> Expr:
        """Entries ``start:stop`` of a column vector, as a column vector."""
        return x[start:stop]

    def zeros(self, n: int, m: int) -> Expr:
        raise NotImplementedError

    def eye(self, n: int) -> Expr:
        raise NotImplementedError

    def block(self, blocks: Sequence[Sequence[Expr]]) -> Expr:
        """Block matrix from a list of rows of matrix blocks."""
        raise NotImplementedError

    def vcat(self, parts: Sequence[Expr]) -> Expr:
        """Stack column vectors."""
        raise NotImplementedError

    def hcat(self, columns: Sequence[Expr]) -> Expr:
        """Matrix from column vectors."""
        raise NotImplementedError

    def solve(self, A: Expr, b: Expr) -> Expr:
        """Solve ``A x = b`` without forming ``A^-1``."""
        raise NotImplementedError

    def dot(self, a: Expr, b: Expr) -> Expr:
        """Scalar ``a^T b`` of two column vectors."""
        raise NotImplementedError

    def outer(self, a: Expr, b: Expr) -> Expr:
        """Matrix ``a b^T`` of two column vectors."""
        return a @ b.T

    def row(self, v: Expr) -> Expr:
        """A column vector as a 1 x n matrix."""
        return v.T

    def cross(self, a: Expr, b: Expr) -> Expr:
        """The library's own cross product (an independent reference for ``S(a) b``)."""
        raise NotImplementedError

    def to_numpy(self, x: Expr) -> np.ndarray:
        """Numeric value as a float array (vectors 1-D, matrices 2-D)."""
        raise NotImplementedError

    # Elementary functions of a scalar (kinematics, quadratic damping).
    def sin(self, x: Expr) -> Expr:
        raise NotImplementedError

    def cos(self, x: Expr) -> Expr:
        raise NotImplementedError

    def fabs(self, x: Expr) -> Expr:
        raise NotImplementedError

    def atan2(self, y: Expr, x: Expr) -> Expr:
        raise NotImplementedError

    def asin(self, x: Expr) -> Expr:
        raise NotImplementedError

    def symbols(self, name: str, n: int) -> Expr:
        """A column of ``n`` fresh symbols (symbolic backends only)."""
        raise TypeError(f"{self.name}: no symbols in a numeric backend")

    def jacobian(self, f: Expr, x: Expr) -> Expr:
        """``d f / d x`` of a column ``f`` with respect to a column of symbols ``x``."""
        raise TypeError(f"{self.name}: no differentiation in a numeric backend")

    def substitute(self, f: Expr, x: Expr, value: Expr) -> Expr:
        """``f`` with the column of symbols ``x`` replaced by the column ``value``."""
        raise TypeError(f"{self.name}: no symbols to substitute in a numeric backend")

    def const(self, a: Expr) -> Expr:
        """A numeric constant (scalar or array) as this backend's number or matrix."""
        raise NotImplementedError

    def elementwise(self, fn: str, v: Expr) -> Expr:
        """``fn`` (``"sin"``, ``"cos"``, ``"fabs"``) of each entry of a column vector."""
        f = getattr(self, fn)
        return self.vector([f(v[i]) for i in range(int(np.prod(np.shape(v))))])

    @property
    def numeric(self) -> bool:
        """True when values are plain numbers (numpy): numeric checks can run."""
        return False

    @property
    def symbolic(self) -> bool:
        """True when the backend has symbols to differentiate (SymPy, CasADi SX and MX)."""
        return False


class NumpyBackend(Backend):
    name = "numpy"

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

    def sin(self, x: Expr) -> Expr:
        return np.sin(x)

    def cos(self, x: Expr) -> Expr:
        return np.cos(x)

    def fabs(self, x: Expr) -> Expr:
        return np.abs(x)

    def atan2(self, y: Expr, x: Expr) -> Expr:
        return np.arctan2(y, x)

    def asin(self, x: Expr) -> Expr:
        return np.arcsin(np.clip(x, -1.0, 1.0))

    @property
    def numeric(self) -> bool:
        return True


class SympyBackend(Backend):
    name = "sympy"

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

    def sin(self, x: Expr) -> Expr:
        return sp.sin(x)

    def cos(self, x: Expr) -> Expr:
        return sp.cos(x)

    def fabs(self, x: Expr) -> Expr:
        return sp.Abs(x)

    def atan2(self, y: Expr, x: Expr) -> Expr:
        return sp.atan2(y, x)

    def asin(self, x: Expr) -> Expr:
        return sp.asin(x)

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


class CasadiBackend(Backend):
    """CasADi SX, MX or DM, whichever the arguments carry (``kind``)."""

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

    def sin(self, x: Expr) -> Expr:
        return ca.sin(x)

    def cos(self, x: Expr) -> Expr:
        return ca.cos(x)

    def fabs(self, x: Expr) -> Expr:
        return ca.fabs(x)

    def atan2(self, y: Expr, x: Expr) -> Expr:
        return ca.atan2(y, x)

    def asin(self, x: Expr) -> Expr:
        return ca.asin(x)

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


#: The numpy backend (one instance: backends hold no state).
NUMPY = NumpyBackend()
_SYMPY = SympyBackend()
_CASADI = {k: CasadiBackend(k) for k in (ca.SX, ca.MX, ca.DM)}


def _leaves(x: Expr) -> list[Expr]:
    if isinstance(x, (list, tuple)):
        return [leaf for item in x for leaf in _leaves(item)]
    if isinstance(x, np.ndarray) and x.dtype == object:
        return list(x.reshape(-1))
    return [x]


def backend_for(*args: Expr) -> Backend:
    """The backend that can hold every argument (CasADi > SymPy > numpy).

    Raises ``TypeError`` when SX and MX are mixed, which CasADi cannot combine.
    """
    kinds: set[type] = set()
    symbolic = False
    for leaf in (leaf for a in args for leaf in _leaves(a)):
        if isinstance(leaf, ca.SX):
            kinds.add(ca.SX)
        elif isinstance(leaf, ca.MX):
            kinds.add(ca.MX)
        elif isinstance(leaf, ca.DM):
            kinds.add(ca.DM)
        elif isinstance(leaf, (sp.Basic, sp.MatrixBase)):
            symbolic = True
    if ca.SX in kinds and ca.MX in kinds:
        raise TypeError("cannot mix CasADi SX and MX in one expression")
    for k in (ca.SX, ca.MX, ca.DM):
        if k in kinds:
            return _CASADI[k]
    return _SYMPY if symbolic else NUMPY
