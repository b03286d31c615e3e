"""The catalogue: every quantity the tool exports, listed once.

Each :class:`Quantity` has a name, the equation it implements, its arguments (with shapes and
units) and a builder written against the backend layer. The catalogue is read by
:func:`rbk_sym.casadi_model.functions` (CasADi Functions), by ``codegen`` (the C functions
``rbk_<name>(p, ...)`` and ``<prefix>_<name>(...)``), by ``rbk-sym show`` and by the tests,
which run every entry on every backend.

Arguments: ``p`` (10) as in :mod:`rbk_sym.names`, ``nu`` and ``nu_dot`` (6, in {b}), ``tau``
(6, in {b}), ``U`` (1, forward speed, m/s). Matrices are stored column-major in C.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from rbk_sym.backend import Expr, backend_for
from rbk_sym.rigid.body import RigidBody

__all__ = ["ARGS", "QUANTITIES", "Arg", "Quantity", "quantity"]


@dataclass(frozen=True)
class Arg:
    """One input or output array: ``rows x cols`` (column-major in C), with its doc line."""

    name: str
    rows: int
    cols: int
    doc: str

    @property
    def size(self) -> int:
        """Number of entries."""
        return self.rows * self.cols


def _vec(name: str, doc: str, n: int = 6) -> Arg:
    return Arg(name, n, 1, doc)


def _mat(name: str, doc: str) -> Arg:
    return Arg(name, 6, 6, doc + " (6x6, column-major)")


#: The inputs, by name.
ARGS: dict[str, Arg] = {
    "p": _vec("p", "[m, xg, yg, zg, Ix, Iy, Iz, Ixy, Ixz, Iyz]: kg, m, kg m^2, inertia about the CG", 10),
    "nu": _vec("nu", "[u, v, w, p, q, r] in {b}: m/s, rad/s"),
    "nu_dot": _vec("nu_dot", "d nu/dt in {b}: m/s^2, rad/s^2"),
    "tau": _vec("tau", "[X, Y, Z, K, M, N] in {b}: N, N m"),
    "U": _vec("U", "forward speed of nu_0 = [U, 0, 0, 0, 0, 0]: m/s", 1),
}  # fmt: skip

#: ``build(body, inputs)``: the outputs, from a body and the inputs by name (any backend).
Build = Callable[[RigidBody, dict[str, Expr]], tuple[Expr, ...]]


@dataclass(frozen=True)
class Quantity:
    """One exported quantity of the rigid body, parametric in ``p``.

    ``title`` is the line ``rbk-sym show`` prints above it (empty: not shown). ``emit_c``:
    emitted as C. ``parametric_only``: emitted as ``rbk_<name>(p, ...)`` only, not for a
    specialized vessel (which gets what a simulator needs: ``M_RB``, ``coriolis``, ``nudot``,
    its Jacobian and ``linss``). ``derivative``: needs a symbolic backend. ``rational``:
    entries are rational functions of ``p`` (cancelled before emitting).
    """

    name: str
    doc: str
    inputs: tuple[str, ...]
    outputs: tuple[Arg, ...]
    build: Build
    title: str = ""
    emit_c: bool = True
    parametric_only: bool = False
    derivative: bool = False
    rational: bool = False

    @property
    def input_args(self) -> tuple[Arg, ...]:
        """The inputs besides ``p``, as :class:`Arg`."""
        return tuple(ARGS[a] for a in self.inputs)


def _nudot_jac(b: RigidBody, s: dict[str, Expr]) -> tuple[Expr, ...]:
    nd = b.nudot(s["nu"], s["tau"])
    be = backend_for(nd)
    return be.jacobian(nd, s["nu"]), be.jacobian(nd, s["tau"])


C_UNITS = "C_RB: kg/s, kg m/s, kg m^2/s"
QUANTITIES: tuple[Quantity, ...] = (
    Quantity("M_RB", "Rigid-body inertia matrix about the CO, M_RB = H^T M_RB^CG H (Property 3.1).",
             (), (_mat("M_RB", "M_RB: kg, kg m, kg m^2"),), lambda b, s: (b.M_RB(),),
             title="rigid-body system inertia matrix about the CO, H^T M_RB^CG H (Property 3.1)"),
    Quantity("I_b", "Inertia dyadic about the CO, I_b = I_g - m S^2(r_bg) (3.36).",
             (), (Arg("I_b", 3, 3, "I_b: kg m^2 (3x3, column-major)"),), lambda b, s: (b.I_b(),),
             title="inertia dyadic about the CO, I_g - m S^2(r_bg) (3.36)", emit_c=False),
    Quantity("C_RB_rbody", "C_RB = H^T C_RB^CG H, as MSS rbody returns it.",
             ("nu",), (_mat("C_RB", C_UNITS),), lambda b, s: (b.C_RB_rbody(s["nu"]),),
             title="C_RB = H^T C_RB^CG H, as MSS rbody returns it", parametric_only=True),
    Quantity("C_RB_co", "C_RB, linear-velocity-independent parametrization (3.63) with I_b.",
             ("nu",), (_mat("C_RB", C_UNITS),), lambda b, s: (b.C_RB_co(s["nu"]),),
             title="C_RB, linear-velocity-independent parametrization with I_b (3.63)",
             parametric_only=True),
    Quantity("C_RB_lagrangian", "C_RB from Theorem 3.2 with M_RB, as MSS m2c returns it.",
             ("nu",), (_mat("C_RB", C_UNITS),), lambda b, s: (b.C_RB_lagrangian(s["nu"]),),
             title="C_RB, Lagrangian parametrization (Theorem 3.2), as MSS m2c", parametric_only=True),
    Quantity("coriolis", "C_RB(nu) nu, the same for every parametrization.",
             ("nu",), (_vec("C_RB_nu", "[X, Y, Z, K, M, N]: N, N m"),), lambda b, s: (b.coriolis(s["nu"]),),
             title="C_RB(nu) nu, the same from every parametrization [X Y Z K M N]"),
    Quantity("tau_RB", "Inverse dynamics tau_RB = M_RB nu_dot + C_RB(nu) nu.",
             ("nu", "nu_dot"), (_vec("tau", "tau_RB: N, N m"),),
             lambda b, s: (b.tau_RB(s["nu"], s["nu_dot"]),), parametric_only=True),
    Quantity("nudot", "Forward dynamics nu_dot = M_RB^-1 (tau - C_RB(nu) nu), no 6x6 inverse.",
             ("nu", "tau"), (_vec("nu_dot", "m/s^2, rad/s^2"),), lambda b, s: (b.nudot(s["nu"], s["tau"]),)),
    Quantity("nudot_jac", "Jacobians of the forward dynamics, d nu_dot/d nu and d nu_dot/d tau.",
             ("nu", "tau"), (_mat("dnudot_dnu", "1/s"), _mat("dnudot_dtau", "M_RB^-1")), _nudot_jac,
             derivative=True),
    Quantity("C_RB_lin", "Linearized C*_RB = M_RB L U (3.67).",
             ("U",), (_mat("C_RB_lin", "C*_RB: kg/s, kg m/s"),), lambda b, s: (b.C_RB_lin(s["U"]),),
             title="linearized C*_RB = M_RB L U about nu_0 = [U 0 0 0 0 0] (3.67)",
             parametric_only=True),
    Quantity("linss", "Linear model about nu_0 = [U, 0, 0, 0, 0, 0]: A = -M_RB^-1 C*_RB, B = M_RB^-1.",
             ("U",), (_mat("A", "1/s"), _mat("B", "M_RB^-1")), lambda b, s: tuple(b.linss(s["U"])),
             rational=True),
)  # fmt: skip


def quantity(name: str) -> Quantity:
    """The catalogue entry called ``name`` (``KeyError`` naming the known ones)."""
    for q in QUANTITIES:
        if q.name == name:
            return q
    raise KeyError(f"{name!r}: not in the catalogue ({', '.join(q.name for q in QUANTITIES)})")
