"""What is generated: each C function as a :class:`Routine` of SymPy matrices from ``rbk_sym``.

The rigid-body functions are the catalogue's (:mod:`rbk_sym.functions`); the vessel's
state-space model and regressor are added here.

Two families: parametric in ``p`` (``rbk_*``) and specialized to one vessel (``<prefix>_*``,
numbers folded in as exact rationals, then expanded). Matrices are column-major in C.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from rbk_sym.functions import ARGS, QUANTITIES, Arg, Quantity
from rbk_sym.marine.craft import MarineCraft
from rbk_sym.marine.linearize import CraftLinearModel
from rbk_sym.marine.regressor import Structure, regressor_full
from rbk_sym.rigid.body import RigidBody
from rbk_sym.rigid.regressor import PI_NAMES, regressor

__all__ = ["Arg", "Routine", "craft_routines", "parametric_routines", "vessel_routines"]


@dataclass(frozen=True)
class Routine:
    """A C function: its arrays, the SymPy symbols of each input, the SymPy outputs."""

    name: str
    doc: str
    inputs: tuple[Arg, ...]
    outputs: tuple[Arg, ...]
    in_syms: tuple[sp.Matrix, ...]
    exprs: tuple[sp.Matrix, ...]


#: The SymPy symbols of each input array.
SYMBOLS: dict[str, sp.Matrix] = {
    "nu": sp.Matrix(sp.symbols("nu_0:6", real=True)),
    "nu_dot": sp.Matrix(sp.symbols("nud_0:6", real=True)),
    "tau": sp.Matrix(sp.symbols("tau_0:6", real=True)),
    "U": sp.Matrix([sp.Symbol("U0", real=True)]),
    "x": sp.Matrix(sp.symbols("x_0:12", real=True)),
    "eta": sp.Matrix(sp.symbols("eta_0:6", real=True)),
}
P, NU, NU_DOT, TAU = ARGS["p"], ARGS["nu"], ARGS["nu_dot"], ARGS["tau"]
ETA = Arg("eta", 6, 1, "[x, y, z, phi, theta, psi] in {n}: m, rad (zyx Euler)")
X_STATE = Arg(
    "x",
    12,
    1,
    "x = [x, y, z, phi, theta, psi, u, v, w, p, q, r]: m, rad (zyx Euler), m/s, rad/s; singular at theta = +-90 deg",
)


def _emitted() -> tuple[Quantity, ...]:
    return tuple(q for q in QUANTITIES if q.emit_c)


def _outputs(q: Quantity, body: RigidBody, s: dict[str, sp.Expr]) -> tuple[sp.Matrix, ...]:
    out = tuple(sp.Matrix(e) for e in q.build(body, s))
    return tuple(e.applyfunc(sp.cancel) for e in out) if q.rational else out


def _fold(M: sp.Matrix) -> sp.Matrix:
    """Expand (numbers folded in, collecting wins) and turn rationals into double literals."""

    def one(e: sp.Expr) -> sp.Expr:
        e = sp.expand(e)
        return e.xreplace({r: sp.Float(r, 17) for r in e.atoms(sp.Rational) if not r.is_Integer})

    return M.applyfunc(one)


def _regressor_routine() -> Routine:
    nu, nud = SYMBOLS["nu"], SYMBOLS["nu_dot"]
    cols = ", ".join(PI_NAMES)
    return Routine(
        "rbk_regressor",
        "Regressor Y(nu, nu_dot) with M_RB nu_dot + C_RB(nu) nu = Y pi, pi = [" + cols + "] about the CO "
        "(kg, kg m, kg m^2; I_b with the book's sign convention).",
        (NU, NU_DOT), (Arg("Y", 6, 10, "rows [X, Y, Z, K, M, N], columns in the order of pi (6x10, column-major)"),),
        (nu, nud), (regressor(nu, nud).applyfunc(sp.expand),),
    )  # fmt: skip


def parametric_routines() -> list[Routine]:
    """``rbk_*(p, ...)``: the model for any body, every function of the ABI; ``rbk_regressor``."""
    body, p = RigidBody.symbolic("sympy")
    s = {k: (v[0] if k == "U" else v) for k, v in SYMBOLS.items()}
    return [
        Routine(f"rbk_{q.name}", q.doc, (P, *q.input_args), q.outputs,
                (p, *(SYMBOLS[a] for a in q.inputs)), _outputs(q, body, s))
        for q in _emitted()
    ] + [_regressor_routine()]  # fmt: skip


def craft_routines(prefix: str, craft: MarineCraft, lin: CraftLinearModel) -> list[Routine]:
    """The vessel's full model as C routines.

    ``<prefix>_xdot(x, tau)``, ``<prefix>_xdot_jac(x, tau)``, ``<prefix>_craft_linss()`` (the
    full model ``lin`` linearized about ``nu = (U, 0, ...)``, :mod:`rbk_sym.marine.linearize`) and
    ``<prefix>_regressor_full(nu, nu_dot, eta)`` when the vessel's terms are linear in its
    parameters (not with hull lift and drag, a damping fade or zeroed C_A entries).
    """
    x, tau = SYMBOLS["x"], SYMBOLS["tau"]
    f = craft.xdot(x, tau, "euler")
    xdoc = "x_dot = [J(eta) nu; nu_dot]"
    if craft.kinematics != "exact":  # MSS otter.m's, rbk_sym.marine.trim
        xdoc = "x_dot = [J(eta - eta_0) nu; nu_dot], eta_0 the payload's trim (MSS otter.m)"
    try:
        regressor = [_regressor_full_routine(prefix, craft)]
    except ValueError:  # a term the regressor does not hold: no regressor for this vessel
        regressor = []
    return [
        Routine(f"{prefix}_xdot", "State-space model x_dot = f(x, tau) with x = [eta; nu] (Euler angles).",
                (X_STATE, TAU), (Arg("xdot", 12, 1, xdoc),), (x, tau), (f,)),
        Routine(f"{prefix}_xdot_jac", "Jacobians of the state-space model, df/dx (12x12) and df/dtau (12x6).",
                (X_STATE, TAU), (Arg("A", 12, 12, "df/dx (12x12, column-major)"), Arg("B", 12, 6, "df/dtau (12x6, column-major)")),
                (x, tau), (f.jacobian(x), f.jacobian(tau))),
        Routine(f"{prefix}_craft_linss", f"The full model linearized about eta = 0, nu = (U, 0, 0, 0, 0, 0), U = {lin.U:g} m/s, with the trim force u0: x_dot = A (x - x0) + B (tau - u0).",
                (), (Arg("A", 12, 12, "df/dx at the trim (12x12, column-major)"), Arg("B", 12, 6, "df/dtau at the trim (12x6, column-major)")),
                (), tuple(_constants(M) for M in (lin.A, lin.B))),
        *regressor,
    ]  # fmt: skip


def _regressor_full_routine(prefix: str, craft: MarineCraft) -> Routine:
    """``<prefix>_regressor_full``; ``ValueError`` if the craft has a term it does not hold."""
    nu, nud, eta = SYMBOLS["nu"], SYMBOLS["nu_dot"], SYMBOLS["eta"]
    st = Structure.of_craft(craft)
    Yf = regressor_full(st, nu, nud, eta if st.needs_eta else None).applyfunc(sp.expand)
    n = st.n_params
    ydoc = (
        f"Extended regressor: tau = Y_full theta for the model M nu_dot + C(nu) nu + D(nu) nu + g(eta), "
        f"structure (added mass {st.added_mass}, linear damping {st.linear_damping}, quadratic "
        f"{'yes' if st.quadratic_damping else 'no'}, restoring {st.restoring}), theta = [{', '.join(st.names())}]; "
        f"eta is {'used' if st.needs_eta else 'not used (no restoring forces)'}."
    )
    return Routine(f"{prefix}_regressor_full", ydoc, (NU, NU_DOT, ETA),
                   (Arg("Y_full", 6, n, f"rows [X, Y, Z, K, M, N], columns in the order of theta (6x{n}, column-major)"),),
                   (nu, nud, eta), (Yf,))  # fmt: skip


def _constants(a: np.ndarray) -> sp.Matrix:
    """A numeric matrix as SymPy Floats that print back exactly (17 digits)."""
    return sp.Matrix(a.shape[0], a.shape[1], [sp.Float(repr(float(v)), 17) for v in a.ravel()])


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
    out_syms = tuple(
        sp.Matrix(o.rows, o.cols, sp.symbols(f"out_{o.name}_0:{o.size}", real=True))
        for o in r.outputs
    )
    args, exprs = [], []
    for o, e in zip(r.outputs, r.exprs, strict=True):
        for a, x in zip(r.inputs, r.in_syms, strict=True):
            args.append(Arg(f"jac_{o.name}_{a.name}", o.size, a.size,
                            f"d {o.name}/d {a.name} ({o.size}x{a.size}, column-major)"))  # fmt: skip
            exprs.append(_vec(sp.Matrix(e)).jacobian(_vec(sp.Matrix(x))))
    doc = f"Jacobian of {r.name} for casadi.external: d outputs / d inputs."
    return Routine(f"jac_{r.name}", doc, r.inputs + outs_in, tuple(args),
                   r.in_syms + out_syms, tuple(exprs))  # fmt: skip


#: The vessel functions that are differentiable through ``casadi.external`` (``jac_<name>``).
DIFFERENTIABLE = ("nudot", "xdot")


def vessel_routines(prefix: str, body: RigidBody, U_value: float) -> list[Routine]:
    """``<prefix>_*``: specialized to a numeric body at speed ``U_value`` (linss)."""
    exact = RigidBody.from_p(sp.Matrix([sp.Rational(repr(float(x))) for x in body.to_p()]))
    s = {k: (v[0] if k == "U" else v) for k, v in SYMBOLS.items()}
    s["U"] = sp.Rational(repr(float(U_value)))
    out = []
    for q in _emitted():
        if q.parametric_only:
            continue
        ins = tuple(a for a in q.input_args if a.name != "U")
        exprs = tuple(_fold(e) for e in _outputs(q, exact, s))
        out.append(
            Routine(f"{prefix}_{q.name}", q.doc, ins, q.outputs,
                    tuple(SYMBOLS[a.name] for a in ins), exprs)
        )  # fmt: skip
    return out
