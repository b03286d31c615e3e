"""The builders of the catalogue's craft, state-space and regressor entries (any backend)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from rbk_sym.backend import Expr, backend_for
from rbk_sym.functions.quantity import Arg, Model, mat_arg, vec_arg
from rbk_sym.marine.craft import MarineCraft
from rbk_sym.marine.kinematics import Rzyx
from rbk_sym.marine.regressor import Structure, regressor_full
from rbk_sym.marine.state_space import actuated_tau
from rbk_sym.rigid.body import RigidBody

__all__ = [
    "body_of",
    "craft_of",
    "f_jac_of",
    "f_of",
    "has_regressor",
    "no_memory",
    "nu_r_of",
    "nudot_RB_jac_of",
    "pose",
    "regressor_detail",
    "regressor_full_of",
    "regressor_outputs",
    "ss_outputs",
    "x_outputs",
    "xdot_jac_of",
    "xdot_u_of",
    "zeros_or",
]


def _R(eta: Expr) -> Expr:
    return Rzyx(eta[3], eta[4], eta[5])


def pose(eta: Expr, *more: Expr) -> tuple[Any, Expr, Expr]:
    """``(backend, position, R)`` of ``eta`` (and the backend of ``more`` too)."""
    b = backend_for(eta, *more)
    return b, b.segment(b.as_vector(eta, 6), 0, 3), _R(eta)


def body_of(m: Model) -> RigidBody:
    """The model's rigid body (``ValueError`` without one)."""
    if m.body is None:
        raise ValueError("a rigid-body quantity needs the body")
    return m.body


def craft_of(m: Model) -> MarineCraft:
    """The model's craft (``ValueError`` without one)."""
    if m.craft is None:
        raise ValueError("a craft quantity needs the vessel's model")
    return m.craft


def no_memory(m: Model) -> bool:
    """Whether the craft has no fluid memory (an entry of ``eta`` and ``nu`` alone needs none)."""
    return m.craft is None or m.craft.fluid_memory is None


def x_outputs(names: tuple[str, ...]) -> Callable[[Model], tuple[Arg, ...]]:
    """The outputs ``names``, sized n = 12 + the fluid memory's states.

    ``xdot`` (n), ``A = df/dx`` (n x n), ``B = df/dtau`` (n x 6) (``_trim``: at the trim), ``u0``.
    """

    def outputs(m: Model) -> tuple[Arg, ...]:
        n = 12 + (m.craft.n_memory if m.craft is not None else 0)
        all_ = {
            "xdot": vec_arg(
                "xdot", "x_dot = [J(eta) nu; nu_dot" + ("; z_dot]" if n > 12 else "]"), n
            ),
            "A": mat_arg("A", "df/dx", n, n),
            "B": mat_arg("B", "df/dtau", n, 6),
            "A_trim": mat_arg("A", "df/dx at the trim", n, n),
            "B_trim": mat_arg("B", "df/dtau at the trim", n, 6),
            "u0": vec_arg("u0", "the trim force: N, N m"),
        }
        return tuple(all_[k] for k in names)

    return outputs


def nu_r_of(m: Model, s: dict[str, Expr]) -> Expr:
    """``nu_r = nu - nu_c``: the velocity relative to the current, at the pose ``eta``."""
    b = backend_for(s["nu"], s["eta"])
    return b.as_vector(s["nu"], 6) - craft_of(m).nu_c(b, _R(s["eta"]))


def nudot_RB_jac_of(m: Model, s: dict[str, Expr]) -> tuple[Expr, ...]:
    """The rigid body's ``d nu_dot/d nu`` and ``d nu_dot/d tau``."""
    nd = body_of(m).nudot(s["nu"], s["tau"])
    be = backend_for(nd)
    return be.jacobian(nd, s["nu"]), be.jacobian(nd, s["tau"])


def xdot_jac_of(m: Model, s: dict[str, Expr]) -> tuple[Expr, ...]:
    """The craft's ``df/dx`` and ``df/dtau`` (Euler angles)."""
    f = craft_of(m).xdot(s["x"], s["tau"], "euler")
    b = backend_for(f)
    return b.jacobian(f, s["x"]), b.jacobian(f, s["tau"])


def xdot_u_of(m: Model, s: dict[str, Expr]) -> tuple[Expr, ...]:
    """The craft's ``x_dot`` with the actuators' inputs ``u``."""
    assert m.actuators is not None
    tau = actuated_tau(m.actuators, s["u"], backend_for(s["x"], s["u"]))
    return (craft_of(m).xdot(s["x"], tau, "euler"),)


def f_of(m: Model, s: dict[str, Expr]) -> Expr:
    """The model's state-space ``f(x, u, theta)`` (``f(x, u)`` without parameters)."""
    assert m.ss is not None
    return m.ss.f(s["xs"], s["u"], s["theta"]) if m.ss.n_p else m.ss.f(s["xs"], s["u"])


def f_jac_of(m: Model, s: dict[str, Expr]) -> tuple[Expr, ...]:
    """``f`` and its Jacobians ``df/dx``, ``df/du``."""
    f = f_of(m, s)
    b = backend_for(f)
    return f, b.jacobian(f, s["xs"]), b.jacobian(f, s["u"])


def ss_outputs(names: tuple[str, ...]) -> Callable[[Model], tuple[Arg, ...]]:
    """The outputs ``names`` (of ``f``, ``jx``, ``ju``), sized by the model's state space."""

    def outputs(m: Model) -> tuple[Arg, ...]:
        assert m.ss is not None
        nx, nu = m.ss.nx, m.ss.n_u
        all_ = {
            "f": vec_arg("f", "x_dot = f(x, u, theta)", nx),
            "jx": mat_arg("jx", "d f/d x", nx, nx),
            "ju": mat_arg("ju", "d f/d u", nx, nu),
        }
        return tuple(all_[n] for n in names)

    return outputs


def regressor_outputs(m: Model) -> tuple[Arg, ...]:
    """``Y_full``, 6 x (the craft's parameter count)."""
    n = Structure.of_craft(craft_of(m)).n_params
    return (mat_arg("Y_full", "rows [X, Y, Z, K, M, N], columns in the order of theta", 6, n),)


def has_regressor(m: Model) -> bool:
    """Whether the craft is linear in its parameters (a regressor holds all its terms)."""
    try:
        Structure.of_craft(craft_of(m))
    except ValueError:  # a term the regressor does not hold
        return False
    return True


def regressor_detail(m: Model) -> str:
    """The regressor's structure and parameter order, for its doc line."""
    st = Structure.of_craft(craft_of(m))
    return (
        f"structure (added mass {st.added_mass}, linear damping {st.linear_damping}, quadratic "
        f"{'yes' if st.quadratic_damping else 'no'}, restoring {st.restoring}), theta = "
        f"[{', '.join(st.names())}]; eta is "
        f"{'used' if st.needs_eta else 'not used (no restoring forces)'}."
    )


def regressor_full_of(m: Model, s: dict[str, Expr]) -> tuple[Expr, ...]:
    """``Y_full(nu, nu_dot, eta)`` of the craft."""
    st = Structure.of_craft(craft_of(m))
    return (regressor_full(st, s["nu"], s["nu_dot"], s["eta"] if st.needs_eta else None),)


def zeros_or(force: Any, b: Any, nu_r: Expr) -> Expr:
    """The force model's force at ``nu_r``, or zeros without one."""
    return force.force(b, nu_r) if force is not None else b.vector([0] * 6)


def stage_cost_of(m: Model, s: dict[str, Expr]) -> tuple[Expr, ...]:
    """The controller's QP stage at ``(z, v, r, u_ref)`` (the model's ``stage_cost``)."""
    assert m.stage_cost is not None
    return tuple(m.stage_cost(s["z"], s["v"], s["r"], s["u_ref"]))


def cost_outputs(m: Model) -> tuple[Arg, ...]:
    """The stage cost's outputs, named and sized as its Function's."""
    f = m.stage_cost
    assert f is not None
    return tuple(Arg(f.name_out(i), f.size1_out(i), f.size2_out(i), _COST_DOCS[f.name_out(i)])
                 for i in range(f.n_out()))  # fmt: skip


_COST_DOCS = {
    "Hzz": "Gauss-Newton Hessian block d2/dz2, 2 Jz' W Jz (column-major)",
    "Hvz": "Hessian block d2/dv dz, 2 Jv' W Jz (column-major)",
    "Hvv": "Hessian block d2/dv2, 2 Jv' W Jv (column-major)",
    "gz": "gradient in z, 2 Jz' W y",
    "gv": "gradient in v, 2 Jv' W y + l1",
    "h": "the constraint rows' values",
    "C": "d h/d z (column-major)",
    "D": "d h/d v (column-major)",
}


def est_step_of(m: Model, s: dict[str, Expr]) -> tuple[Expr, ...]:
    """The estimator's step ``(z_next, Phi)`` over ``h`` seconds."""
    assert m.estimator is not None
    return tuple(m.estimator.step(s["z_est"], s["u"], s["theta"], s["h"]))


def est_step_outputs(m: Model) -> tuple[Arg, ...]:
    """``z_next`` (n) and ``Phi`` (n x n)."""
    assert m.estimator is not None
    n = m.estimator.n
    return (vec_arg("z_next", "the state after the step", n),
            mat_arg("Phi", "d z_next/d z", n, n))  # fmt: skip


def est_h_of(m: Model, s: dict[str, Expr]) -> tuple[Expr, ...]:
    """The sample of the model's ``sensor`` without noise, ``(y, H)``."""
    assert m.estimator is not None
    return tuple(m.estimator.h[m.sensor](s["z_est"], s["u"], s["theta"]))


def est_h_outputs(m: Model) -> tuple[Arg, ...]:
    """``y`` (the sensor's size) and ``H = d y/d z``."""
    assert m.estimator is not None
    h = m.estimator.h[m.sensor]
    rows, n = h.size1_out(0), m.estimator.n
    return (vec_arg("y", f"{m.sensor}'s sample without noise", rows),
            mat_arg("H", "d y/d z", rows, n))  # fmt: skip
