"""What is generated: a :class:`Routine` per catalogue entry a target selects.

A routine is one function's arrays (:class:`~rbk_sym.functions.Arg`: names, shapes, units),
the symbols of its inputs and its outputs as expressions: SymPy matrices, printed by
:mod:`rbk_sym.codegen.printer` with CSE, or CasADi SX, printed by
:mod:`rbk_sym.codegen.sx_kernel`. :meth:`Routine.kernel` picks the printer; every file frame
(the CasADi-ABI library, the plain kernels of the MEX core, the FMU and the C controller)
takes routines, so arguments are handled once.

The C library's two families: parametric in ``p`` (``rbk_*``) and specialized to one vessel
(``<prefix>_*``: its numbers and ``--U`` folded in as exact rationals, then expanded).
Matrices are column-major in C.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field, replace
from typing import Any

import casadi as ca
import numpy as np
import sympy as sp

from rbk_sym.codegen.printer import CType, Kernel, make_kernel
from rbk_sym.codegen.sx_kernel import sx_kernel
from rbk_sym.functions import ARGS, Arg, Model, Quantity, select
from rbk_sym.functions.quantity import Target
from rbk_sym.rigid.body import RigidBody

__all__ = [
    "Arg",
    "Routine",
    "jacobian_routine",
    "library_routines",
    "parametric_routines",
    "sx_routines",
    "vessel_routines",
]


@dataclass(kw_only=True, frozen=True, eq=False)
class Routine:
    """A C function: its arrays, the symbols of each input, its outputs (SymPy or CasADi SX).

    ``optional``: trailing inputs a caller may leave out (zeros); ``sparse``: outputs written
    as their nonzeros (in CasADi's order) by the SX printer.
    """

    name: str
    doc: str
    inputs: tuple[Arg, ...]
    outputs: tuple[Arg, ...]
    in_syms: tuple[Any, ...]
    exprs: tuple[Any, ...]
    optional: int = 0
    sparse: tuple[str, ...] = ()
    _kernels: dict[tuple[str, bool, str], Kernel] = field(default_factory=dict, repr=False)

    @property
    def is_sx(self) -> bool:
        """True when the expressions are CasADi SX (else SymPy)."""
        return any(isinstance(e, ca.SX) for e in self.exprs)

    def function(self) -> ca.Function:
        """The routine as a CasADi SX Function (inputs and outputs named as its arrays)."""
        return ca.Function(self.name, list(self.in_syms), [ca.SX(e) for e in self.exprs],
                           [a.name for a in self.inputs], [a.name for a in self.outputs])  # fmt: skip

    def kernel(self, out_prefix: str = "", dense: bool = False, real: CType = "double") -> Kernel:
        """C statements: inputs read from ``<input>[i]``, outputs written to ``<out_prefix><output>[i]``.

        ``dense``: every output in full, also those the routine would write sparse; ``real``:
        the C type of the locals.
        """
        key = (out_prefix, dense, real)
        if key not in self._kernels:  # SymPy's CSE takes seconds: print a routine once
            self._kernels[key] = self._print(out_prefix, dense, real)
        return self._kernels[key]

    def _print(self, out_prefix: str, dense: bool, real: CType) -> Kernel:
        outs = [f"{out_prefix}{a.name}" for a in self.outputs]
        if self.is_sx:
            sparse = [] if dense else [f"{out_prefix}{n}" for n in self.sparse]
            return sx_kernel(self.function(), [a.name for a in self.inputs], outs, sparse, real)
        return make_kernel(
            [(n, sp.Matrix(e)) for n, e in zip(outs, self.exprs, strict=True)],
            [(a.name, s) for a, s in zip(self.inputs, self.in_syms, strict=True)],
            real,
        )


#: The SymPy symbols of each fixed-size input array.
SYMBOLS: dict[str, sp.Matrix] = {
    "nu": sp.Matrix(sp.symbols("nu_0:6", real=True)),
    "nu_dot": sp.Matrix(sp.symbols("nud_0:6", real=True)),
    "tau": sp.Matrix(sp.symbols("tau_0:6", real=True)),
    "U": sp.Matrix([sp.Symbol("U0", real=True)]),
    "x": sp.Matrix(sp.symbols("x_0:12", real=True)),
    "eta": sp.Matrix(sp.symbols("eta_0:6", real=True)),
}
P = ARGS["p"]


def _sympy_inputs() -> dict[str, Any]:
    return {k: (v[0] if k == "U" else v) for k, v in SYMBOLS.items()}


def _fold(M: sp.Matrix) -> sp.Matrix:
    """Expand (numbers folded in, collecting wins) and turn rationals into double literals."""

    def one(e: sp.Expr) -> sp.Expr:
        e = sp.expand(e)
        return e.xreplace({r: sp.Float(r, 17) for r in e.atoms(sp.Rational) if not r.is_Integer})

    return M.applyfunc(one)


def _outputs(q: Quantity, model: Model, s: dict[str, Any]) -> tuple[sp.Matrix, ...]:
    out = tuple(sp.Matrix(e) for e in q.build(model, s))
    if q.rational:
        return tuple(e.applyfunc(sp.cancel) for e in out)
    if q.polynomial:  # expanded, terms collected
        return tuple(e.applyfunc(sp.expand) for e in out)
    return out


@functools.cache
def parametric_routines() -> tuple[Routine, ...]:
    """``rbk_*(p, ...)``: the catalogue's rigid-body entries for any body (target ``c``).

    The same for every vessel, so built (and printed) once per process.
    """
    body, p = RigidBody.symbolic("sympy")
    model, s = Model(body=body), _sympy_inputs()
    out = []
    for q in select("c"):
        ins, syms = q.input_args(), tuple(SYMBOLS[a] for a in q.inputs)
        if q.parametric:
            ins, syms = (P, *ins), (p, *syms)
        out.append(
            Routine(
                name=f"rbk_{q.name}",
                doc=q.doc,
                inputs=ins,
                outputs=q.output_args(),
                in_syms=syms,
                exprs=_outputs(q, model, s),
            )
        )
    return tuple(out)


def _constants(a: np.ndarray) -> sp.Matrix:
    """A numeric matrix as SymPy Floats that print back exactly (17 digits)."""
    a = np.atleast_2d(np.asarray(a, dtype=float))
    return sp.Matrix(a.shape[0], a.shape[1], [sp.Float(repr(float(v)), 17) for v in a.ravel()])


def _at_U(q: Quantity, model: Model, U: float) -> tuple[sp.Matrix, ...]:
    """A craft entry whose only input is ``U``, evaluated (CasADi) at ``U``: constants."""
    Us = ca.SX.sym("U")
    f = ca.Function(q.name, [Us], list(q.build(model, {"U": Us})))
    return tuple(_constants(np.array(v).reshape(a.rows, a.cols)) for v, a in
                 zip(f(U) if f.n_out() > 1 else [f(U)], q.output_args(model), strict=True))  # fmt: skip


def vessel_routines(prefix: str, model: Model, U_value: float) -> list[Routine]:
    """``<prefix>_*`` (target ``c_vessel``): the vessel's numbers and ``U`` folded in.

    The rigid-body entries are built on the exact body (its numbers as rationals) and folded,
    then printed with SymPy's CSE; the craft's are CasADi SX on its model (hydrodynamic tables
    and branches stay exact, and CasADi's graph beats expanding floats); an entry of ``U``
    alone is evaluated at ``U`` (constants).
    """
    assert model.body is not None
    exact = RigidBody.from_p(sp.Matrix([sp.Rational(repr(float(x))) for x in model.body.to_p()]))
    s = _sympy_inputs()
    s["U"] = sp.Rational(repr(float(U_value)))
    out = []
    for q in select("c_vessel", model):
        if q.scope == "environment":  # the sea's and the wind's: codegen/sea_c, <prefix>_sea.c
            continue
        ins = tuple(a for a in q.input_args(model) if a.name != "U")
        syms: tuple[Any, ...] = ()
        if q.scope == "body":
            syms = tuple(SYMBOLS[a.name] for a in ins)
            exprs = tuple(_fold(e) for e in _outputs(q, Model(body=exact), s))
        elif q.inputs == ("U",):
            exprs = _at_U(q, model, U_value)
        else:
            syms, built = _sx_build(q, model)
            exprs = tuple(ca.cse(list(built)))
        folded = "U" in q.inputs and q.scope != "body"
        doc = q.doc_for(model) + (f" U = {U_value:g} m/s, folded in." if folded else "")
        out.append(
            Routine(
                name=f"{prefix}_{q.name}",
                doc=doc,
                inputs=ins,
                outputs=q.output_args(model),
                in_syms=syms,
                exprs=exprs,
            )
        )
    return out


def _vec(M: sp.Matrix) -> sp.Matrix:
    """``M``'s entries as a column, column-major (CasADi's order)."""
    return M.T.reshape(M.rows * M.cols, 1)


def jacobian_routine(r: Routine) -> Routine:
    """``jac_<name>``: CasADi's derivative of an external function ``<name>``.

    Inputs: ``r``'s inputs, then its outputs (``out_<name>``, nominal values, not read);
    outputs: ``jac_<out>_<in>`` = d vec(out) / d vec(in) for every output and input, in
    CasADi's order, so ``casadi.external(name, lib)`` is differentiable.
    """
    outs_in = tuple(
        Arg(f"out_{o.name}", o.rows, o.cols, f"nominal {o.name} (not read)") for o in r.outputs
    )
    out_syms: tuple[Any, ...] = tuple(
        ca.SX.sym(f"out_{o.name}", o.rows, o.cols) if r.is_sx
        else sp.Matrix(o.rows, o.cols, sp.symbols(f"out_{o.name}_0:{o.size}", real=True))
        for o in r.outputs
    )  # fmt: skip
    args, exprs = [], []
    for o, e in zip(r.outputs, r.exprs, strict=True):
        for a, x in zip(r.inputs, r.in_syms, strict=True):
            args.append(Arg(f"jac_{o.name}_{a.name}", o.size, a.size,
                            f"d {o.name}/d {a.name} ({o.size}x{a.size}, column-major)"))  # fmt: skip
            if r.is_sx:
                exprs.append(ca.cse(ca.jacobian(ca.vec(e), ca.vec(x))))
            else:
                exprs.append(_vec(sp.Matrix(e)).jacobian(_vec(sp.Matrix(x))))
    doc = f"Jacobian of {r.name} for casadi.external: d outputs / d inputs."
    return Routine(name=f"jac_{r.name}", doc=doc, inputs=r.inputs + outs_in, outputs=tuple(args),
                   in_syms=r.in_syms + out_syms, exprs=tuple(exprs))  # fmt: skip


def library_routines(prefix: str, model: Model, U_value: float) -> list[Routine]:
    """The vessel's family of the C library: its routines, then ``jac_`` of the differentiable."""
    ves = vessel_routines(prefix, model, U_value)
    diff = {f"{prefix}_{q.name}" for q in select("c_vessel", model) if q.differentiable}
    return ves + [jacobian_routine(r) for r in ves if r.name in diff]


def _sx_build(q: Quantity, model: Model) -> tuple[tuple[ca.SX, ...], tuple[ca.SX, ...]]:
    """``q``'s input symbols (sized by ``model``) and its outputs, built in CasADi SX."""
    syms = {a: ca.SX.sym(a, model.arg(a).rows, model.arg(a).cols) for a in q.inputs}
    return tuple(syms.values()), tuple(ca.SX(e) for e in q.build(model, syms))


def sx_routines(target: Target, model: Model, name: Any) -> list[Routine]:
    """The entries ``target`` selects as CasADi SX routines, named ``name(quantity)``.

    Rigid-body entries are parametric in ``p`` (the first input); the craft's and the state
    space's have the model's numbers folded in. A family (:attr:`Quantity.each`) gives a
    routine per member, ``name(quantity)`` then ``_<k>``.
    """
    out = []
    for q in select(target, model):
        if q.scope == "environment":  # the sea's and the wind's: codegen/sea_c, <prefix>_sea.c
            continue
        for member, m in q.members(model):
            ins = q.input_args(m)
            if q.scope == "body":
                p = ca.SX.sym("p", 10)
                in_syms, exprs = _sx_build(q, replace(m, body=RigidBody.from_p(p)))
                ins, in_syms = (P, *ins), (p, *in_syms)
            else:
                in_syms, exprs = _sx_build(q, m)
            out.append(Routine(name=name(q) + member[len(q.name):], doc=q.doc, inputs=ins,
                               outputs=q.output_args(m), in_syms=in_syms, exprs=exprs,
                               optional=q.optional, sparse=q.sparse))  # fmt: skip
    return out
