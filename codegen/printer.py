"""Expression printing: SymPy CSE, then C99 with small integer powers as products.

Separate from file assembly (:mod:`rbk_sym.codegen.c_file`), as SymPy keeps its printers apart from
``sympy.utilities.codegen``.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
import sympy as sp
from sympy.printing.c import C99CodePrinter

__all__ = [
    "EXACT_INT",
    "CType",
    "Kernel",
    "RbkPrinter",
    "c_doubles",
    "count_flops",
    "float_literal",
    "make_kernel",
    "single_precision",
]

#: The C type of a kernel's numbers: the arithmetic, or the C library's ``casadi_real`` typedef
CType = Literal["double", "float", "casadi_real"]


#: Integers up to this magnitude are exact as C ``int``/``long`` literals and as doubles.
EXACT_INT = 2**53


def float_literal(x: float) -> str:
    """The shortest C double literal that reads back as ``x`` exactly (``repr``).

    It always has a decimal point or an exponent, so C never takes it for an integer.
    """
    if not math.isfinite(x):
        raise ValueError(f"{x!r}: not a finite number, cannot be a C constant")
    s = repr(float(x))
    return s if ("." in s or "e" in s) else s + ".0"


class RbkPrinter(C99CodePrinter):
    """C99 printer: ``x**2 -> x*x``, ``x**-1 -> 1.0/x``; doubles printed with 17 digits.

    Integers beyond ``2^53`` are printed as double literals: as C integer literals they would
    be truncated (at ``2^63``) or rounded differently.
    """

    def __init__(self) -> None:
        super().__init__({"precision": 17})
        self._factors: frozenset[sp.Basic] = frozenset()

    def _print_Integer(self, expr: sp.Integer) -> str:
        n = int(expr)
        if abs(n) <= EXACT_INT:
            return str(super()._print_Integer(expr))
        return float_literal(float(n))

    def _print_BooleanTrue(self, expr: sp.logic.boolalg.BooleanTrue) -> str:
        return "1"  # a Piecewise's last condition: C99 has no true without <stdbool.h>

    def _print_BooleanFalse(self, expr: sp.logic.boolalg.BooleanFalse) -> str:
        return "0"

    def _print_Mul(self, expr: sp.Mul) -> str:
        outer, self._factors = self._factors, frozenset(expr.args)
        try:
            return str(super()._print_Mul(expr))
        finally:
            self._factors = outer

    def parenthesize(self, item: sp.Basic, level: int, strict: bool = False) -> str:
        """``item`` printed for an operator of precedence ``level``.

        SymPy's ``_print_Mul`` divides by ``Pow(b, n)`` that it builds from the factors
        ``Pow(b, -n)``: printed as the product ``b*b``, such a divisor needs parentheses
        (``a/(b*b)``, not ``a/b*b``).
        """
        if (
            isinstance(item, sp.Pow) and item.exp.is_Integer and 1 < int(item.exp) <= 4
            and item not in self._factors
        ):  # fmt: skip
            return f"({self._print(item)})"
        return str(super().parenthesize(item, level, strict))

    def _print_Pow(self, expr: sp.Pow) -> str:
        base, e = expr.base, expr.exp
        if e.is_Integer and 1 < int(e) <= 4:
            b = self.parenthesize(base, 60)
            return "*".join([b] * int(e))
        if e.is_Integer and int(e) == -1:
            return f"1.0/{self.parenthesize(base, 60)}"
        if e.is_Integer and -4 <= int(e) < -1:
            b = self.parenthesize(base, 60)
            return "1.0/(" + "*".join([b] * -int(e)) + ")"
        return str(super()._print_Pow(expr))


@dataclass(frozen=True)
class Kernel:
    """C statements computing the outputs: temporaries, then ``out_k[i] = ...`` (column-major)."""

    lines: tuple[str, ...]
    flops: int


_UNARY_MINUS_LITERAL = re.compile(r"(^|[=(,*/+-])\s*-\s*(?=\d)")
_LITERAL = re.compile(r"\b\d+\.?\d*(?:[eE][-+]?\d+)?")


def count_flops(c_lines: Sequence[str]) -> int:
    """Adds, subtracts, multiplies, divides and negations in C statements, as printed.

    Counted on the C text (right of each ``=``), so ``x*x`` is one multiply and a unary minus
    one negation; the signs inside numeric literals are not operations.
    """
    n = 0
    for line in c_lines:
        rhs = _UNARY_MINUS_LITERAL.sub(r"\1", line.split("=", 1)[1])  # -2.5 is a constant
        rhs = _LITERAL.sub("0", rhs)
        n += sum(rhs.count(op) for op in "+-*/")
    return n


def make_kernel(
    outputs: Sequence[tuple[str, sp.Matrix]],
    inputs: Sequence[tuple[str, sp.Matrix]],
    real: CType = "double",
) -> Kernel:
    """CSE over all outputs; inputs are read into ``const <real>`` locals named after the symbols."""
    printer = RbkPrinter()
    flat = [e for _, M in outputs for e in (M.T.reshape(M.rows * M.cols, 1))]  # column-major
    tmps = sp.numbered_symbols("t")
    # SymPy's "basic" pre-pass (factor_terms) takes minutes on the branches of a non-smooth
    # model (a drag table, a lift curve), where it finds little to factor
    smooth = not any(e.has(sp.Piecewise, sp.Min, sp.Max) for e in flat)
    opt = "basic" if smooth else None
    repl, reduced = sp.cse(flat, symbols=tmps, optimizations=opt, order="canonical")
    lines = []
    used = set().union(*(e.free_symbols for e in flat)) if flat else set()
    for name, vec in inputs:
        if not any(s in used for s in vec):
            lines.append(f"(void){name};")  # an input the outputs do not depend on
        for i, s in enumerate(vec):
            if s in used:
                lines.append(f"const {real} {printer.doprint(s)} = {name}[{i}];")
    for t, e in repl:
        lines.append(f"const {real} {t} = {printer.doprint(e)};")
    k = 0
    for name, M in outputs:
        for i in range(M.rows * M.cols):
            lines.append(f"{name}[{i}] = {printer.doprint(reduced[k])};")
            k += 1
    flops = count_flops([ln for ln in lines if "=" in ln and not _is_load(ln, inputs)])
    return Kernel(tuple(lines), flops)


def _is_load(line: str, inputs: Sequence[tuple[str, sp.Matrix]]) -> bool:
    rhs = line.split("=", 1)[1].strip().rstrip(";")
    return any(rhs.startswith(f"{name}[") and rhs.endswith("]") for name, _ in inputs)


def c_doubles(a: Sequence[float] | np.ndarray) -> str:
    """The entries of ``a`` (flattened column-major) as a C initializer list.

    +-inf as ``+-HUGE_VAL``; ``0.0`` for none (a C array has at least one element).
    """
    vals = [float(v) for v in np.asarray(a, dtype=float).ravel(order="F")]
    if not vals:
        return "0.0"
    return ", ".join(
        float_literal(v) if math.isfinite(v) else ("HUGE_VAL" if v > 0 else "-HUGE_VAL")
        for v in vals
    )


#: libm's double functions that have a float twin (``sinf``)
_LIBM = (
    "sqrt",
    "sin",
    "cos",
    "tan",
    "exp",
    "log",
    "fabs",
    "tanh",
    "atan",
    "asin",
    "acos",
    "floor",
    "ceil",
    "pow",
    "atan2",
    "fmin",
    "fmax",
    "copysign",
    "hypot",
    "fmod",
)
#: A C token: a string or character literal, a comment, a number (groups 1, 2), a libm call (3)
_TOKEN = re.compile(
    r'"(?:[^"\\\n]|\\.)*"|\'(?:[^\'\\\n]|\\.)*\'|/\*.*?\*/|//[^\n]*'
    r"|(?<![\w.])((?:\d+\.\d*|\.\d+)(?:[eE][-+]?\d+)?|\d+[eE][-+]?\d+)([fFlL]?)(?![\w.])"
    r"|\b(" + "|".join(_LIBM) + r")(?=\s*\()",
    re.S,
)
_FLT_MAX = 3.4028234663852886e38
_FLT_TRUE_MIN = 1.401298464324817e-45  # the least float above 0


def single_precision(c_text: str) -> str:
    """``c_text`` in float: its double literals and libm calls made float ones.

    ``0.5`` -> ``0.5f``, ``sin`` -> ``sinf``: so that float arithmetic stays in float on a single-precision FPU (C promotes ``x * 0.5``
    and ``sin(x)`` to double). Strings, character literals and comments are left as they
    are; a literal beyond float's range raises ``ValueError`` naming it, one below its least
    number becomes ``0.0f`` (as C would round it, without the warning).
    """

    def one(m: re.Match[str]) -> str:
        if m.group(3):
            return m.group(3) + "f"
        if m.group(1) is None or m.group(2):
            return m.group(0)
        v = abs(float(m.group(1)))
        if v > _FLT_MAX:
            raise ValueError(f"{m.group(1)}: beyond the range of float (--real float)")
        return "0.0f" if 0 < v < _FLT_TRUE_MIN / 2 else m.group(1) + "f"  # float's 0, said so

    return _TOKEN.sub(one, c_text)
