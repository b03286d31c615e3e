"""What is generated: each C function as a :class:`Routine` of SymPy matrices from ``rbk_sym``.

Two families: parametric in ``p`` (``rbk_*``) and specialized to one vessel (``<prefix>_*``,
numbers folded in as exact rationals, then expanded). Matrices are column-major in C.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import sympy as sp

from rbk_sym.body import RigidBody
from rbk_sym.craft import MarineCraft
from rbk_sym.regressor import PI_NAMES, Structure, regressor, regressor_full

__all__ = ["Arg", "Routine", "craft_routines", "parametric_routines", "vessel_routines"]


@dataclass(frozen=True)
class Arg:
    """One input or output array: ``rows x cols`` (stored column-major), with its doc line."""

    name: str
    rows: int
    cols: int
    doc: str

    @property
    def size(self) -> int:
        return self.rows * self.cols


@dataclass(frozen=True)
class Routine:
    """A C function: its arrays, the SymPy symbols of each input, the SymPy outputs."""

    name: str
    doc: str
    inputs: tuple[Arg, ...]
    outputs: tuple[Arg, ...]
    in_syms: tuple[sp.Matrix, ...]
    exprs: tuple[sp.Matrix, ...]


def _vec(name: str, doc: str, n: int = 6) -> Arg:
    return Arg(name, n, 1, doc)


def _mat(name: str, doc: str) -> Arg:
    return Arg(name, 6, 6, doc + " (6x6, column-major)")


P = _vec("p", "[m, xg, yg, zg, Ix, Iy, Iz, Ixy, Ixz, Iyz]: kg, m, kg m^2, inertia about the CG", 10)
NU = _vec("nu", "[u, v, w, p, q, r] in {b}: m/s, rad/s")
NU_DOT = _vec("nu_dot", "d nu/dt in {b}: m/s^2, rad/s^2")
TAU = _vec("tau", "[X, Y, Z, K, M, N] in {b}: N, N m")
U = _vec("U", "forward speed of nu_0 = [U, 0, 0, 0, 0, 0]: m/s", 1)

SYMBOLS: dict[str, sp.Matrix] = {
    "nu": sp.Matrix(sp.symbols("nu_0:6", real=True)),
    "nu_dot": sp.Matrix(sp.symbols("nud_0:6", real=True)),
    "tau": sp.Matrix(sp.symbols("tau_0:6", real=True)),
    "U": sp.Matrix([sp.Symbol("U0", real=True)]),
    "x": sp.Matrix(sp.symbols("x_0:12", real=True)),
    "eta": sp.Matrix(sp.symbols("eta_0:6", real=True)),
}
ETA = _vec("eta", "[x, y, z, phi, theta, psi] in {n}: m, rad (zyx Euler)")
X_STATE = Arg(
    "x",
    12,
    1,
    "x = [x, y, z, phi, theta, psi, u, v, w, p, q, r]: m, rad (zyx Euler), m/s, rad/s; singular at theta = +-90 deg",
)

_Build = Callable[[RigidBody, dict[str, sp.Expr]], tuple[sp.Matrix, ...]]


@dataclass(frozen=True)
class _Spec:
    name: str
    doc: str
    inputs: tuple[Arg, ...]
    outputs: tuple[Arg, ...]
    build: _Build
    parametric_only: bool = False


def _nudot(b: RigidBody, s: dict[str, sp.Expr]) -> sp.Matrix:
    return b.nudot(s["nu"], s["tau"])


def _jac(b: RigidBody, s: dict[str, sp.Expr]) -> tuple[sp.Matrix, ...]:
    nd = _nudot(b, s)
    return nd.jacobian(s["nu"]), nd.jacobian(s["tau"])


def _linss(b: RigidBody, s: dict[str, sp.Expr]) -> tuple[sp.Matrix, ...]:
    A, B = b.linss(s["U"])
    return A.applyfunc(sp.cancel), B


C_DOC = "C_RB: kg/s, kg m/s, kg m^2/s"
SPECS: tuple[_Spec, ...] = (
    _Spec("M_RB", "Rigid-body inertia matrix about the CO, M_RB = H^T M_RB^CG H (Property 3.1).",
          (), (_mat("M_RB", "M_RB: kg, kg m, kg m^2"),), lambda b, s: (b.M_RB(),)),
    _Spec("C_RB_rbody", "C_RB = H^T C_RB^CG H, as MSS rbody returns it.",
          (NU,), (_mat("C_RB", C_DOC),), lambda b, s: (b.C_RB_rbody(s["nu"]),), True),
    _Spec("C_RB_lagrangian", "C_RB from Theorem 3.2 with M_RB, as MSS m2c returns it.",
          (NU,), (_mat("C_RB", C_DOC),), lambda b, s: (b.C_RB_lagrangian(s["nu"]),), True),
    _Spec("C_RB_co", "C_RB, linear-velocity-independent parametrization (3.63) with I_b.",
          (NU,), (_mat("C_RB", C_DOC),), lambda b, s: (b.C_RB_co(s["nu"]),), True),
    _Spec("coriolis", "C_RB(nu) nu, the same for every parametrization.",
          (NU,), (_vec("C_RB_nu", "[X, Y, Z, K, M, N]: N, N m"),), lambda b, s: (b.coriolis(s["nu"]),)),
    _Spec("tau_RB", "Inverse dynamics tau_RB = M_RB nu_dot + C_RB(nu) nu.",
          (NU, NU_DOT), (_vec("tau", "tau_RB: N, N m"),),
          lambda b, s: (b.tau_RB(s["nu"], s["nu_dot"]),), True),
    _Spec("nudot", "Forward dynamics nu_dot = M_RB^-1 (tau - C_RB(nu) nu), no 6x6 inverse.",
          (NU, TAU), (_vec("nu_dot", "m/s^2, rad/s^2"),), lambda b, s: (_nudot(b, s),)),
    _Spec("nudot_jac", "Jacobians of the forward dynamics, d nu_dot/d nu and d nu_dot/d tau.",
          (NU, TAU), (_mat("dnudot_dnu", "1/s"), _mat("dnudot_dtau", "M_RB^-1")), _jac),
    _Spec("C_RB_lin", "Linearized C*_RB = M_RB L U (3.67).",
          (U,), (_mat("C_RB_lin", "C*_RB: kg/s, kg m/s"),), lambda b, s: (b.C_RB_lin(s["U"]),), True),
    _Spec("linss", "Linear model about nu_0 = [U, 0, 0, 0, 0, 0]: A = -M_RB^-1 C*_RB, B = M_RB^-1.",
          (U,), (_mat("A", "1/s"), _mat("B", "M_RB^-1")), _linss),
)  # fmt: skip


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
        Routine(f"rbk_{sp_.name}", sp_.doc, (P, *sp_.inputs), sp_.outputs,
                (p, *(SYMBOLS[a.name] for a in sp_.inputs)), sp_.build(body, s))
        for sp_ in SPECS
    ] + [_regressor_routine()]  # fmt: skip


def craft_routines(prefix: str, craft: MarineCraft) -> list[Routine]:
    """``<prefix>_xdot(x, tau)``, ``<prefix>_xdot_jac(x, tau)`` and
    ``<prefix>_regressor_full(nu, nu_dot, eta)``: the vessel's full model."""
    x, tau = SYMBOLS["x"], SYMBOLS["tau"]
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
    f = craft.xdot(x, tau, "euler")
    xdoc = "x_dot = [J(eta) nu; nu_dot]"
    return [
        Routine(f"{prefix}_xdot", "State-space model x_dot = f(x, tau) with x = [eta; nu] (Euler angles).",
                (X_STATE, TAU), (Arg("xdot", 12, 1, xdoc),), (x, tau), (f,)),
        Routine(f"{prefix}_xdot_jac", "Jacobians of the state-space model, df/dx (12x12) and df/dtau (12x6).",
                (X_STATE, TAU), (Arg("A", 12, 12, "df/dx (12x12, column-major)"), Arg("B", 12, 6, "df/dtau (12x6, column-major)")),
                (x, tau), (f.jacobian(x), f.jacobian(tau))),
        Routine(f"{prefix}_regressor_full", ydoc, (NU, NU_DOT, ETA),
                (Arg("Y_full", 6, n, f"rows [X, Y, Z, K, M, N], columns in the order of theta (6x{n}, column-major)"),),
                (nu, nud, eta), (Yf,)),
    ]  # fmt: skip


def vessel_routines(prefix: str, body: RigidBody, U_value: float) -> list[Routine]:
    """``<prefix>_*``: specialized to a numeric body at speed ``U_value`` (linss)."""
    exact = RigidBody.from_p(sp.Matrix([sp.Rational(repr(float(x))) for x in body.to_p()]))
    s = {k: (v[0] if k == "U" else v) for k, v in SYMBOLS.items()}
    s["U"] = sp.Rational(repr(float(U_value)))
    out = []
    for sp_ in SPECS:
        if sp_.parametric_only:
            continue
        ins = tuple(a for a in sp_.inputs if a.name != "U")
        exprs = tuple(_fold(e) for e in sp_.build(exact, s))
        out.append(
            Routine(f"{prefix}_{sp_.name}", sp_.doc, ins, sp_.outputs,
                    tuple(SYMBOLS[a.name] for a in ins), exprs)
        )  # fmt: skip
    return out
