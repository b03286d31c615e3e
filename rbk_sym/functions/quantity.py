"""The catalogue's types: an argument, the model a builder reads, a quantity, the targets."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any, Literal, Protocol, get_args

import casadi as ca

from rbk_sym.backend import Expr
from rbk_sym.marine.actuators import Actuators
from rbk_sym.marine.craft import MarineCraft
from rbk_sym.marine.state_space import StateSpace
from rbk_sym.names import (
    ETA_BOUNDS,
    ETA_UNITS,
    NU_BOUNDS,
    NU_DOT_BOUNDS,
    NU_UNITS,
    T_BOUND,
    TAU_BOUNDS,
    TAU_UNITS,
)
from rbk_sym.rigid.body import RigidBody

if TYPE_CHECKING:
    from rbk_sym.functions.environment import EnvironmentLoad
    from rbk_sym.marine.sea import Sea, Wind

__all__ = [
    "ARGS",
    "TARGETS",
    "Arg",
    "Build",
    "EstimatorModel",
    "Model",
    "Quantity",
    "Scope",
    "Target",
    "mat_arg",
    "vec_arg",
    "x_arg",
]

#: The targets, each selecting its entries of the catalogue.
Target = Literal["c", "c_vessel", "mex", "fmu", "mpc_c", "est_c", "acados", "show", "casadi"]
#: The targets' names, in the catalogue's order.
TARGETS: tuple[Target, ...] = get_args(Target)


@dataclass(frozen=True)
class Arg:
    """One input or output array: ``rows x cols`` (column-major in C), with its doc line.

    ``units`` and ``bounds``, when given, are each entry's unit and ``|value|`` bound (the
    contract's, :mod:`rbk_sym.names`): the loads' C (``<prefix>_sea.c``) refuses an argument
    beyond them, as the logs' reader refuses such a sample.
    """

    name: str
    rows: int
    cols: int
    doc: str
    units: tuple[str, ...] = ()
    bounds: tuple[float, ...] = ()

    @property
    def size(self) -> int:
        """Number of entries."""
        return self.rows * self.cols


def vec_arg(
    name: str, doc: str, n: int = 6, units: tuple[str, ...] = (), bounds: tuple[float, ...] = ()
) -> Arg:
    """A column of ``n`` entries (with each one's unit and ``|value|`` bound, if given)."""
    return Arg(name, n, 1, doc, units, bounds)


def mat_arg(name: str, doc: str, n: int = 6, m: int = 6) -> Arg:
    """An ``n x m`` matrix, column-major in C."""
    return Arg(name, n, m, f"{doc} ({n}x{m}, column-major)")


_X = "x = [x, y, z, phi, theta, psi, u, v, w, p, q, r]: m, rad (zyx Euler), m/s, rad/s; singular at theta = +-90 deg"


def x_arg(n_memory: int) -> Arg:
    """The craft's state ``x``: ``[eta; nu]``, then a fluid memory's ``n_memory`` states."""
    if not n_memory:
        return vec_arg("x", _X, 12)
    doc = _X.replace("r]:", f"r, z_1..z_{n_memory}]:").replace(
        "rad/s;", "rad/s, then the fluid memory's states (Cummins' radiation, 0 at rest);"
    )
    return vec_arg("x", doc, 12 + n_memory)


#: The inputs of fixed size, by name (``u``, ``theta`` and a state-space ``x`` take their
#: size from the model: :meth:`Model.arg`).
ARGS: dict[str, Arg] = {
    "p": vec_arg("p", "[m, xg, yg, zg, Ix, Iy, Iz, Ixy, Ixz, Iyz]: kg, m, kg m^2, inertia about the CG", 10),
    "nu": vec_arg("nu", "[u, v, w, p, q, r] in {b}: m/s, rad/s", 6, NU_UNITS, NU_BOUNDS),
    "nu_dot": vec_arg("nu_dot", "d nu/dt in {b}: m/s^2, rad/s^2", 6,
                      tuple(u.replace("/s", "/s^2") for u in NU_UNITS), NU_DOT_BOUNDS),
    "tau": vec_arg("tau", "[X, Y, Z, K, M, N] in {b}: N, N m", 6, TAU_UNITS, TAU_BOUNDS),
    "U": vec_arg("U", "forward speed of nu_0 = [U, 0, 0, 0, 0, 0]: m/s", 1),
    "eta": vec_arg("eta", "[x, y, z, phi, theta, psi] in {n}: m, rad (zyx Euler)", 6, ETA_UNITS,
                   ETA_BOUNDS),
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
    "t": vec_arg("t", "time: s", 1, ("s",), (T_BOUND,)),
}  # fmt: skip


class EstimatorModel(Protocol):
    """The estimator's model a catalogue entry reads (:class:`rbk_sym.estimation.ekf.ModelEKF`).

    ``z`` (``n`` states, :attr:`state_names`) is the model's state, then the sensors' biases
    and the wave states; ``step`` is ``(z, u, theta, h) -> (z_next, Phi)`` over ``h`` seconds
    with ``Phi = d z_next / d z``; ``h[name]`` is ``(z, u, theta) -> (y, H)`` of each sensor.
    """

    @property
    def ss(self) -> StateSpace:
        """The model's state space (its inputs ``u`` and parameters ``theta``)."""
        ...

    @property
    def n(self) -> int:
        """The estimator's states."""
        ...

    @property
    def state_names(self) -> tuple[str, ...]:
        """``z``'s names, in order."""
        ...

    @property
    def step(self) -> ca.Function:
        """``(z, u, theta, h) -> (z_next, Phi)``."""
        ...

    @property
    def h(self) -> Mapping[str, ca.Function]:
        """``(z, u, theta) -> (y, H)`` of each sensor, by its name."""
        ...


@dataclass(frozen=True, eq=False, kw_only=True)
class Model:
    """What a builder reads: the rigid body, and the craft, its actuators or a state space.

    ``stage_cost``: the controller's QP stage, ``(z, v, r, u_ref) -> COST_OUT``
    (:func:`rbk_sym.mpc.rti_qp.stage_cost`); ``estimator``: the estimator's model, and
    ``sensor`` the one of its sensors an entry of each sensor is built for.
    """

    body: RigidBody | None = None
    craft: MarineCraft | None = None
    actuators: Actuators | None = None
    ss: StateSpace | None = None
    stage_cost: ca.Function | None = None
    estimator: EstimatorModel | None = None
    sensor: str = ""
    #: the vessel file's sea and wind (``[waves]``, ``[wind]``)
    sea: Sea | None = None
    wind: Wind | None = None

    @classmethod
    def of(cls, vessel: Any, ss: StateSpace | None = None) -> Model:
        """A vessel's (``rbk_sym.io.vessel.Vessel``): its body, craft, actuators, sea and wind."""
        return cls(body=vessel.body, craft=vessel.model, actuators=vessel.actuators, ss=ss,
                   sea=vessel.sea, wind=vessel.wind)  # fmt: skip

    def arg(self, name: str) -> Arg:
        """The input ``name`` with its size for this model."""
        if name == "x" and self.craft is not None and self.craft.fluid_memory is not None:
            return x_arg(self.craft.n_memory)
        if name in ARGS:
            return ARGS[name]
        if self.stage_cost is not None and name in self.stage_cost.name_in():
            i = self.stage_cost.index_in(name)
            return vec_arg(name, _COST_INPUTS[name], self.stage_cost.size1_in(i))
        est = self.estimator
        if est is not None and name == "z_est":
            return vec_arg("z", f"[{', '.join(est.state_names)}]", est.n)
        if est is not None and name in ("u", "theta"):
            return Model(ss=est.ss).arg(name)
        if est is not None and name == "h":
            return vec_arg("h", "the step: s", 1)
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


#: What the stage cost's inputs are (:func:`rbk_sym.mpc.rti_qp.stage_cost`).
_COST_INPUTS = {
    "z": "a stage's state with the previous input (the QP's linearization point)",
    "v": "a stage's input increment variables",
    "r": "the stage's reference of the model's state",
    "u_ref": "the input reference",
}


#: ``body``: the rigid body, parametric in ``p``; ``craft``: the whole vessel; ``environment``:
#: the loads of the vessel file's sea and wind (:mod:`rbk_sym.functions.environment`); ``state_space``:
#: a target's ``f(x, u, theta)``; ``ocp``: the controller's QP; ``estimator``: the estimator's
#: model; ``mss``: MSS's own signatures.
Scope = Literal["body", "craft", "environment", "state_space", "ocp", "estimator", "mss"]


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
    scope: Scope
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
    #: a family: one routine ``<name>_<k>`` per entry ``k`` of ``each(model)``, built on the
    #: model with ``sensor`` set to that entry's name (the estimator's sensors)
    each: Callable[[Model], tuple[str, ...]] | None = None
    #: how the C is printed: ``expr`` from the outputs' expressions (SymPy or SX),
    #: ``tables`` a kernel over constant tables (:mod:`rbk_sym.codegen.sea_c`)
    body: Literal["expr", "tables"] = "expr"
    #: an environment load's C names, state entries and rule (scope ``environment``)
    load: EnvironmentLoad | None = None

    def members(self, model: Model) -> tuple[tuple[str, Model], ...]:
        """``(name, model)`` of each routine this entry makes: itself, or one per member."""
        if self.each is None:
            return ((self.name, model),)
        return tuple((f"{self.name}_{k}", replace(model, sensor=m))
                     for k, m in enumerate(self.each(model)))  # fmt: skip

    def doc_for(self, model: Model | None) -> str:
        """The doc line, with what it says of ``model``."""
        if self.detail is None or model is None:
            return self.doc
        return f"{self.doc.rstrip('.')}, {self.detail(model)}"

    def input_args(self, model: Model | None = None) -> tuple[Arg, ...]:
        """The inputs (besides ``p``), as :class:`Arg` sized for ``model``."""
        if self.load is not None:  # an environment load's state argument is its own
            state = vec_arg(self.load.part, self.load.state_doc, 2)
            return tuple(state if a == self.load.part else ARGS[a] for a in self.inputs)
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
