"""What is generated: each C function as a :class:`Routine` of SymPy matrices from ``rbk_sym``.

Two families: parametric in ``p`` (``rbk_*``) and specialized to one vessel
(``<prefix>_*``, numbers folded in, expanded). All matrices are 6x6 and column-major in C.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from rbk_sym.body import RigidBody

__all__ = ["Arg", "Routine", "parametric_routines", "vessel_routines"]


@dataclass(frozen=True)
class Arg:
    name: str
    rows: int
    cols: int
    doc: str

    @property
    def size(self) -> int:
        return self.rows * self.cols


@dataclass(frozen=True)
class Routine:
    name: str
    doc: str
    inputs: tuple[Arg, ...]
    outputs: tuple[Arg, ...]
    in_syms: tuple[sp.Matrix, ...]
    exprs: tuple[sp.Matrix, ...]


_P = Arg("p", 10, 1, "p = [m, xg, yg, zg, Ix, Iy, Iz, Ixy, Ixz, Iyz]: kg, m, kg m^2 (inertia about the CG)")
_NU = Arg("nu", 6, 1, "nu = [u, v, w, p, q, r] in {b}: m/s, rad/s")
_NUD = Arg("nu_dot", 6, 1, "nu_dot = d nu/dt in {b}: m/s^2, rad/s^2")
_TAU = Arg("tau", 6, 1, "tau = [X, Y, Z, K, M, N] in {b}: N, N m")
_U = Arg("U", 1, 1, "forward speed of nu_0 = [U, 0, 0, 0, 0, 0]: m/s")


def _m6(name: str, doc: str) -> Arg:
    return Arg(name, 6, 6, doc + " (6x6, column-major)")


def _v6(name: str, doc: str) -> Arg:
    return Arg(name, 6, 1, doc)


_SYMS = {
    "nu": sp.Matrix(sp.symbols("nu_0:6", real=True)),
    "nu_dot": sp.Matrix(sp.symbols("nud_0:6", real=True)),
    "tau": sp.Matrix(sp.symbols("tau_0:6", real=True)),
    "U": sp.Matrix([sp.Symbol("U0", real=True)]),
}


def _routines(
    prefix: str, body: RigidBody, p: sp.Matrix | None, U_fixed: sp.Expr = sp.Integer(0)
) -> list[Routine]:
    """Routines for ``body``: with ``p`` they take it as first input, else numbers are folded."""
    fold = p is None
    nu, nud, tau, U = _SYMS["nu"], _SYMS["nu_dot"], _SYMS["tau"], _SYMS["U"][0]
    pin: tuple[Arg, ...] = (_P,) if p is not None else ()
    ps: tuple[sp.Matrix, ...] = (p,) if p is not None else ()
    nd = body.nudot(nu, tau)
    A, B = body.linss(U if p is not None else U_fixed)

    def R(name: str, doc: str, ins: tuple[Arg, ...], outs: tuple[Arg, ...], ex: tuple[sp.Matrix, ...]) -> Routine:
        syms = ps + tuple(_SYMS[a.name] for a in ins)
        if fold:
            ex = tuple(_fold(e) for e in ex)
        return Routine(f"{prefix}_{name}", doc, pin + ins, outs, syms, ex)

    mats = _m6
    out = [
        R("M_RB", "Rigid-body system inertia matrix about the CO, M_RB = H^T M_RB^CG H (Property 3.1).",
          (), (mats("M_RB", "M_RB: kg, kg m, kg m^2"),), (body.M_RB(),)),
        R("coriolis", "C_RB(nu) nu, the Coriolis-centripetal forces (same for every parametrization).",
          (_NU,), (_v6("C_RB_nu", "C_RB(nu) nu = [X, Y, Z, K, M, N]: N, N m"),), (body.coriolis(nu),)),
        R("nudot", "Forward dynamics nu_dot = M_RB^-1 (tau - C_RB(nu) nu).",
          (_NU, _TAU), (_v6("nu_dot", "nu_dot: m/s^2, rad/s^2"),), (nd,)),
        R("nudot_jac", "Jacobians of the forward dynamics: d nu_dot/d nu and d nu_dot/d tau.",
          (_NU, _TAU), (mats("dnudot_dnu", "d nu_dot / d nu: 1/s"), mats("dnudot_dtau", "d nu_dot / d tau = M_RB^-1")),
          (nd.jacobian(nu), nd.jacobian(tau))),
    ]  # fmt: skip
    if p is None:
        out.append(
            R("linss", "Continuous linear model about nu_0 = [U, 0, 0, 0, 0, 0]: A = -M_RB^-1 C*_RB, B = M_RB^-1.",
              (), (mats("A", "A: 1/s"), mats("B", "B = M_RB^-1")), (A.applyfunc(sp.cancel), B))
        )  # fmt: skip
        return out
    out += [
        R("C_RB_rbody", "C_RB = H^T C_RB^CG H, as MSS rbody returns it.", (_NU,),
          (mats("C_RB", "C_RB: kg/s, kg m/s, kg m^2/s"),), (body.C_RB_rbody(nu),)),
        R("C_RB_lagrangian", "C_RB from Theorem 3.2 with M_RB, as MSS m2c returns it.", (_NU,),
          (mats("C_RB", "C_RB"),), (body.C_RB_lagrangian(nu),)),
        R("C_RB_co", "C_RB, linear-velocity-independent parametrization (3.63) with I_b.", (_NU,),
          (mats("C_RB", "C_RB"),), (body.C_RB_co(nu),)),
        R("tau_RB", "Inverse dynamics tau_RB = M_RB nu_dot + C_RB(nu) nu.", (_NU, _NUD),
          (_v6("tau", "tau: N, N m"),), (body.tau_RB(nu, nud),)),
        R("C_RB_lin", "Linearized C*_RB = M_RB L U (3.67).", (_U,),
          (mats("C_RB_lin", "C*_RB: kg/s, kg m/s"),), (body.C_RB_lin(U),)),
        R("linss", "Continuous linear model: A = -M_RB^-1 C*_RB, B = M_RB^-1.", (_U,),
          (mats("A", "A: 1/s"), mats("B", "B = M_RB^-1")), (A.applyfunc(sp.cancel), B)),
    ]  # fmt: skip
    order = ["M_RB", "C_RB_rbody", "C_RB_lagrangian", "C_RB_co", "coriolis", "tau_RB", "nudot",
             "nudot_jac", "C_RB_lin", "linss"]  # fmt: skip
    return sorted(out, key=lambda r: order.index(r.name.removeprefix(prefix + "_")))


def _fold(M: sp.Matrix) -> sp.Matrix:
    """Expand (numbers folded in, collecting wins) and print rationals as double literals."""

    def one(e: sp.Expr) -> sp.Expr:
        e = sp.expand(e)
        return e.xreplace({r: sp.Float(r, 17) for r in e.atoms(sp.Rational) if not r.is_Integer})

    return M.applyfunc(one)


def parametric_routines() -> list[Routine]:
    """``rbk_*(p, ...)``: the model for any body."""
    body, p = RigidBody.symbolic("sympy")
    return _routines("rbk", body, p)


def vessel_routines(prefix: str, body: RigidBody, U: float) -> list[Routine]:
    """``<prefix>_*``: specialized to a numeric body (exact rationals, then folded)."""
    exact = sp.Matrix([sp.Rational(repr(float(x))) for x in body.to_p()])
    sb = RigidBody.from_p(exact)
    return _routines(prefix, sb, None, sp.Rational(repr(float(U))))
