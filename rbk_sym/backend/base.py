"""The interface every backend implements: construction, concatenation, solves, calculus."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any, ClassVar

import numpy as np

#: An expression or array of any backend (SymPy, CasADi, numpy).
Expr = Any

__all__ = ["ELEMENTARY", "Backend", "Expr", "elementary_of"]

#: The elementary functions of a scalar the library uses (kinematics, damping), by C's names.
ELEMENTARY = ("sin", "cos", "fabs", "atan2", "asin", "sqrt", "exp", "tanh", "fmin", "fmax")


def elementary_of(module: Any, **named: Callable[..., Expr]) -> dict[str, Callable[..., Expr]]:
    """:data:`ELEMENTARY` from ``module`` by the same names, except those ``named`` otherwise."""
    return {f: named[f] if f in named else getattr(module, f) for f in ELEMENTARY}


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
        """An ``n x m`` matrix of zeros."""
        raise NotImplementedError

    def eye(self, n: int) -> Expr:
        """The ``n x n`` identity."""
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

    #: The backend's :data:`ELEMENTARY` functions, by name.
    elementary: ClassVar[dict[str, Callable[..., Expr]]] = {}

    def sin(self, x: Expr) -> Expr:
        """``sin(x)`` of a scalar."""
        return self.elementary["sin"](x)

    def cos(self, x: Expr) -> Expr:
        """``cos(x)`` of a scalar."""
        return self.elementary["cos"](x)

    def fabs(self, x: Expr) -> Expr:
        """``|x|`` of a scalar."""
        return self.elementary["fabs"](x)

    def atan2(self, y: Expr, x: Expr) -> Expr:
        """``atan2(y, x)`` of two scalars (rad)."""
        return self.elementary["atan2"](y, x)

    def asin(self, x: Expr) -> Expr:
        """``asin(x)`` of a scalar (rad)."""
        return self.elementary["asin"](x)

    def sqrt(self, x: Expr) -> Expr:
        """``sqrt(x)`` of a scalar ``x >= 0``."""
        return self.elementary["sqrt"](x)

    def exp(self, x: Expr) -> Expr:
        """``exp(x)`` of a scalar."""
        return self.elementary["exp"](x)

    def tanh(self, x: Expr) -> Expr:
        """``tanh(x)`` of a scalar."""
        return self.elementary["tanh"](x)

    def fmin(self, x: Expr, y: Expr) -> Expr:
        """``min(x, y)`` of two scalars."""
        return self.elementary["fmin"](x, y)

    def fmax(self, x: Expr, y: Expr) -> Expr:
        """``max(x, y)`` of two scalars."""
        return self.elementary["fmax"](x, y)

    def if_positive(self, x: Expr, a: Expr, c: Expr) -> Expr:
        """``a`` where ``x > 0``, else ``c`` (scalars).

        A derivative is taken of the branch that is chosen only, so ``a`` may be singular where
        ``x <= 0`` (``sqrt(s)`` at ``s = 0``, say) without a NaN in a Jacobian.
        """
        raise NotImplementedError

    def norm(self, sq: Expr) -> Expr:
        """``sqrt(sq)`` of a sum of squares, with the zero slope at ``sq = 0`` (a subgradient)."""
        return self.if_positive(sq, self.sqrt(sq), 0)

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
