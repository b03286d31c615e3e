"""The C printer: what it prints computes what the SymPy expression does.

Small integer powers are printed as products (``b*b``), so a divisor ``b**2`` must be printed
``/(b*b)``; C's ``a/b*b`` would be ``a``. The printed C of these expressions is also valid
Python, which evaluates it here.
"""

from __future__ import annotations

import math

import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from rbk_sym.codegen.printer import RbkPrinter, single_precision

a, b, c = sp.symbols("a b c")
VALUES = {"a": 1.3, "b": 0.7, "c": -1.9}
FACTORS = (a, b, c, sp.sin(a), sp.cos(b), a + c)


def _c_value(text: str) -> float:
    return float(eval(text, {"sin": math.sin, "cos": math.cos}, dict(VALUES)))


def test_a_squared_divisor_is_parenthesized() -> None:
    p = RbkPrinter()
    assert p.doprint(a**2 / b**2) == "a*a/(b*b)"
    assert p.doprint(sp.sin(a) ** 2 / sp.cos(b) ** 2 * c) == "c*sin(a)*sin(a)/(cos(b)*cos(b))"
    assert p.doprint(a / (b**2 + c)) == "a/(b*b + c)"


@settings(max_examples=200, deadline=None)
@given(
    st.lists(st.integers(-4, 4), min_size=len(FACTORS), max_size=len(FACTORS)),
    st.sampled_from([1, -1, 2, sp.Rational(1, 3), sp.Float(2.5)]),
)
def test_products_of_powers_print_to_their_value(exponents: list[int], k: sp.Expr) -> None:
    expr = k * sp.Mul(*[f**e for f, e in zip(FACTORS, exponents, strict=True)])
    want = float(expr.subs({sp.Symbol(n): v for n, v in VALUES.items()}))
    got = _c_value(RbkPrinter().doprint(expr))
    assert math.isclose(got, want, rel_tol=1e-13, abs_tol=1e-300), (expr, got, want)


def test_single_precision_makes_literals_and_libm_float_and_leaves_text() -> None:
    src = 'y = 0.5 * sin(x) + fmax(1e-9, fabs (x)) + sinh(2) + 3 + 0x5e1; /* sin(1.5) */ "%.17g";'
    assert single_precision(src) == (
        'y = 0.5f * sinf(x) + fmaxf(1e-9f, fabsf (x)) + sinh(2) + 3 + 0x5e1; /* sin(1.5) */ "%.17g";'
    )
    assert single_precision("a = 2.0f + 1.5L;") == "a = 2.0f + 1.5L;"  # suffixed: as written


def test_single_precision_refuses_a_literal_beyond_float() -> None:
    import pytest

    with pytest.raises(ValueError, match="1e39: beyond the range of float"):
        single_precision("x = 1e39;")


@settings(max_examples=200, deadline=None)
@given(st.floats(min_value=-3e38, max_value=3e38, allow_nan=False))
def test_single_precision_keeps_every_value(v: float) -> None:
    from rbk_sym.codegen.printer import float_literal

    out = single_precision(f"x = {float_literal(v)};")
    kept = float(out[4:-2])
    assert out.endswith("f;") and (kept == v or (kept == 0 and abs(v) < 1e-45))
