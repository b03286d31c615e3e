"""The catalogue's types: an argument, the model a builder reads, a quantity, the targets."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal, get_args

from rbk_sym.backend import Expr
from rbk_sym.marine.actuators import Actuators
from rbk_sym.marine.craft import MarineCraft
from rbk_sym.marine.state_space import StateSpace
from rbk_sym.rigid.body import RigidBody

__all__ = ["ARGS", "TARGETS", "Arg", "Build", "Model", "Quantity", "Target", "mat_arg", "vec_arg"]

#: The targets, each selecting its entries of the catalogue.
Target = Literal["c", "c_vessel", "mex", "fmu", "mpc_c", "show", "casadi"]
TARGETS: tuple[Target, ...] = get_args(Target)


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


def vec_arg(name: str, doc: str, n: int = 6) -> Arg:
    """A column of ``n`` entries."""
    return Arg(name, n, 1, doc)


def mat_arg(name: str, doc: str, n: int = 6, m: int = 6) -> Arg:
    """An ``n x m`` matrix, column-major in C."""
    return Arg(name, n, m, f"{doc} ({n}x{m}, column-major)")


_X = "x = [x, y, z, phi, theta, psi, u, v, w, p, q, r]: m, rad (zyx Euler), m/s, rad/s; singular at theta = +-90 deg"
#: The inputs of fixed size, by name (``u``, ``theta`` and a state-space ``x`` take their
#: size from the model: :meth:`Model.arg`).
ARGS: dict[str, Arg] = {
    "p": vec_arg("p", "[m, xg, yg, zg, Ix, Iy, Iz, Ixy, Ixz, Iyz]: kg, m, kg m^2, inertia about the CG", 10),
    "nu": vec_arg("nu", "[u, v, w, p, q, r] in {b}: m/s, rad/s"),
    "nu_dot": vec_arg("nu_dot", "d nu/dt in {b}: m/s^2, rad/s^2"),
    "tau": vec_arg("tau", "[X, Y, Z, K, M, N] in {b}: N, N m"),
    "U": vec_arg("U", "forward speed of nu_0 = [U, 0, 0, 0, 0, 0]: m/s", 1),
    "eta": vec_arg("eta", "[x, y, z, phi, theta, psi] in {n}: m, rad (zyx Euler)"),
    "x": vec_arg("x", _X, 12),
    "M": mat_arg("M", "a 6x6 inertia matrix (MSS m2c)"),
    "M3": mat_arg("M", "a 3x3 inertia matrix of surge, sway, yaw (MSS m2c)", 3, 3),
    "nu3": vec_arg("nu", "[u, v, r]: m/s, rad/s", 3),
    "m": vec_arg("m", "mass: kg", 1),
    "R44": vec_arg("R44", "radius of gyration about x at the CG: m", 1),
    "R55": vec_arg("R55", "radius of gyration about y at the CG: m", 1),
    "R66": vec_arg("R66", "radius of gyration about z at the CG: m", 1),
    "nu2": vec_arg("nu2", "[p, q, r]: rad/s", 3),
    "r_bg": vec_arg("r_bg", "CG relative to the CO in {b}: m", 3),
}  # fmt: skip


@dataclass(frozen=True, eq=False)
class Model:
    """What a builder reads: the rigid body, and the craft, its actuators or a state space."""

    body: RigidBody | None = None
    craft: MarineCraft | None = None
    actuators: Actuators | None = None
    ss: StateSpace | None = None

    def arg(self, name: str) -> Arg:
        """The input ``name`` with its size for this model."""
        if name in ARGS:
            return ARGS[name]
        ss = self.ss
        if name == "u" and ss is not None:
            return vec_arg("u", f"[{', '.join(ss.input_names)}]", ss.n_u)
        if name == "u" and self.actuators is not None:
            return vec_arg("u", f"[{', '.join(self.actuators.input_names)}]", self.actuators.n_u)
        if name == "theta" and ss is not None:
            return vec_arg("theta", f"[{', '.join(ss.param_names) or 'none'}]", ss.n_p)
        if name == "xs" and ss is not None:
            return vec_arg("x", f"[{', '.join(ss.state_names)}]", ss.nx)
        raise KeyError(f"{name!r}: no such input for this model")


#: ``build(model, inputs)``: the outputs, from the model and the inputs by name (any backend).
Build = Callable[[Model, dict[str, Expr]], tuple[Expr, ...]]


@dataclass(frozen=True)
class Quantity:
    """One exported quantity.

    ``title`` is the line ``rbk-sym show`` prints above it. ``outputs`` is a tuple, or a
    function of the model for sizes that depend on it. ``when``: whether a model has it (a
    regressor only for a model linear in its parameters). ``parametric``: the C library's
    ``rbk_<name>`` takes ``p`` first. ``derivative``: needs a symbolic backend.
    ``rational``: entries are rational functions of ``p`` (cancelled before emitting). ``differentiable``: the C library also emits its CasADi
    derivative ``jac_<prefix>_<name>``. ``optional``: trailing inputs that may be left out
    (zeros; MEX). ``sparse``: outputs printed as their nonzeros (the C controller).
    """

    name: str
    doc: str
    scope: str
    targets: frozenset[str]
    inputs: tuple[str, ...]
    outputs: tuple[Arg, ...] | Callable[[Model], tuple[Arg, ...]]
    build: Build
    title: str = ""
    when: Callable[[Model], bool] | None = None
    parametric: bool = True
    derivative: bool = False
    rational: bool = False
    #: entries are polynomials in the inputs (expanded before emitting)
    polynomial: bool = False
    differentiable: bool = False
    optional: int = 0
    sparse: tuple[str, ...] = ()
    #: what the doc adds for a model (the regressor's structure)
    detail: Callable[[Model], str] | None = None

    def doc_for(self, model: Model | None) -> str:
        """The doc line, with what it says of ``model``."""
        if self.detail is None or model is None:
            return self.doc
        return f"{self.doc.rstrip('.')}, {self.detail(model)}"

    def input_args(self, model: Model | None = None) -> tuple[Arg, ...]:
        """The inputs (besides ``p``), as :class:`Arg` sized for ``model``."""
        if model is None:
            return tuple(ARGS[a] for a in self.inputs)
        return tuple(model.arg(a) for a in self.inputs)

    def output_args(self, model: Model | None = None) -> tuple[Arg, ...]:
        """The outputs, sized for ``model``."""
        if callable(self.outputs):
            if model is None:
                raise ValueError(f"{self.name}: its outputs' sizes depend on the model")
            return self.outputs(model)
        return self.outputs

    def available(self, model: Model | None) -> bool:
        """Whether ``model`` has this quantity."""
        return self.when is None or (model is not None and self.when(model))
