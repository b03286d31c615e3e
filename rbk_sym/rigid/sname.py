"""The SNAME (1950) component form: six scalar equations for X, Y, Z, K, M, N (Section 3.3).

Two sources that must agree:

- :data:`BOOK_SNAME`: the equations as the chapter prints them, transcribed once as data;
- :func:`derive_sname`: SymPy expands the matrix form ``M_RB nu_dot + C_RB(nu) nu`` and groups
  the terms the way the chapter prints them.

In the component form ``I_x, ..., I_yz`` are the moments and products of inertia about the
**CO** (the entries of ``I_b``, same sign convention as ``I_g``); ``x_g, y_g, z_g`` is
``r_bg``. The rest of the package parametrizes the inertia about the CG; the two are related
one-to-one by the parallel-axis theorem (3.36), ``I_g = I_b + m S^2(r_bg)``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cache
from typing import Any

import sympy as sp

from rbk_sym.names import TAU_NAMES
from rbk_sym.rigid.body import RigidBody
from rbk_sym.rigid.inertia import I_g_from_components
from rbk_sym.rigid.skew import S

__all__ = [
    "BOOK_SNAME",
    "SNAME_SYMBOLS",
    "SnameForm",
    "book_sname",
    "book_sname_function",
    "derive_sname",
]

#: The chapter's printed component form, left-hand sides, in SymPy syntax (I_zx = I_xz etc.).
BOOK_SNAME: dict[str, str] = {
    "X": "m*(udot - v*r + w*q - x_g*(q**2 + r**2) + y_g*(p*q - rdot) + z_g*(p*r + qdot))",
    "Y": "m*(vdot - w*p + u*r - y_g*(r**2 + p**2) + z_g*(q*r - pdot) + x_g*(q*p + rdot))",
    "Z": "m*(wdot - u*q + v*p - z_g*(p**2 + q**2) + x_g*(r*p - qdot) + y_g*(r*q + pdot))",
    "K": "I_x*pdot + (I_z - I_y)*q*r - (rdot + p*q)*I_xz + (r**2 - q**2)*I_yz + (p*r - qdot)*I_xy"
    " + m*(y_g*(wdot - u*q + v*p) - z_g*(vdot - w*p + u*r))",
    "M": "I_y*qdot + (I_x - I_z)*r*p - (pdot + q*r)*I_xy + (p**2 - r**2)*I_xz + (q*p - rdot)*I_yz"
    " + m*(z_g*(udot - v*r + w*q) - x_g*(wdot - u*q + v*p))",
    "N": "I_z*rdot + (I_y - I_x)*p*q - (qdot + r*p)*I_yz + (q**2 - p**2)*I_xy + (r*q - pdot)*I_xz"
    " + m*(x_g*(vdot - w*p + u*r) - y_g*(udot - v*r + w*q))",
}

_NAMES = (
    "m x_g y_g z_g I_x I_y I_z I_xy I_xz I_yz u v w p q r udot vdot wdot pdot qdot rdot"
).split()
#: The symbols of the component form, in the order the generated functions take them.
SNAME_SYMBOLS: tuple[sp.Symbol, ...] = tuple(
    sp.Symbol(n, real=True, positive=(n in {"m", "I_x", "I_y", "I_z"}) or None) for n in _NAMES
)
_SYM = dict(zip(_NAMES, SNAME_SYMBOLS, strict=True))


@dataclass(frozen=True)
class SnameForm:
    """Six grouped left-hand sides, keyed ``X, Y, Z, K, M, N``."""

    lhs: dict[str, sp.Expr]

    def as_matrix(self) -> sp.Matrix:
        """The left-hand sides as a column, rows ``[X, Y, Z, K, M, N]``."""
        return sp.Matrix([self.lhs[k] for k in TAU_NAMES])

    def latex(self) -> str:
        """An ``aligned`` LaTeX block, one equation a row."""
        rows = [f"{sp.latex(self.lhs[k])} &= {k}" for k in TAU_NAMES]
        return "\\begin{aligned}\n" + " \\\\\n".join(rows) + "\n\\end{aligned}"

    def text(self) -> str:
        """Plain text, one equation a line."""
        return "\n".join(f"{sp.sstr(self.lhs[k])} = {k}" for k in TAU_NAMES)


def book_sname(equations: dict[str, str] | None = None) -> SnameForm:
    """The book's form parsed into SymPy (``equations`` overrides the data, for tests)."""
    src = BOOK_SNAME if equations is None else equations
    return SnameForm({k: sp.sympify(src[k], locals=_SYM) for k in TAU_NAMES})


def book_sname_function(equations: dict[str, str] | None = None) -> Callable[..., Any]:
    """The book's six left-hand sides as a plain Python function of :data:`SNAME_SYMBOLS`.

    Only ``+ - * **`` appear, so it evaluates on floats, SymPy or CasADi SX/MX scalars alike.
    """
    form = book_sname(equations)
    return sp.lambdify(SNAME_SYMBOLS, [form.lhs[k] for k in TAU_NAMES], "math")


def _group(expr: sp.Expr, m: sp.Symbol, rg: list[sp.Symbol], inertia: list[sp.Symbol]) -> sp.Expr:
    """Group as the chapter: inertia terms collected, then ``m [...]`` collected in r_bg."""
    e = sp.expand(expr)
    terms = sp.Add.make_args(e)
    with_i = sp.Add(*[t for t in terms if t.free_symbols & set(inertia)])
    rest = sp.expand((e - with_i) / m)
    grouped_m = m * sp.collect(rest, rg)
    return sp.collect(with_i, inertia) + grouped_m if with_i != 0 else grouped_m


@cache
def derive_sname() -> SnameForm:
    """Expand ``M_RB nu_dot + C_RB(nu) nu`` and group it the way the chapter prints it.

    The body is parametrized by ``I_b`` (inertia about the CO, symbols ``I_x ... I_yz``):
    ``I_g = I_b + m S^2(r_bg)`` is substituted into the CG-based model.
    """
    s = _SYM
    m = s["m"]
    r = sp.Matrix([s["x_g"], s["y_g"], s["z_g"]])
    inertia = [s[n] for n in ("I_x", "I_y", "I_z", "I_xy", "I_xz", "I_yz")]
    I_b = I_g_from_components(*inertia)
    body = RigidBody(m, r, I_b + m * S(r) @ S(r))
    nu = sp.Matrix([s[n] for n in "u v w p q r".split()])
    nud = sp.Matrix([s[n] for n in "udot vdot wdot pdot qdot rdot".split()])
    tau = body.tau_RB(nu, nud)
    rg = [s["x_g"], s["y_g"], s["z_g"]]
    return SnameForm({k: _group(tau[i], m, rg, inertia) for i, k in enumerate(TAU_NAMES)})
