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
    "_R",
    "_body",
    "_craft",
    "_f",
    "_f_jac",
    "_has_regressor",
    "_nu_r",
    "_nudot_RB_jac",
    "_pose",
    "_regressor_detail",
    "_regressor_full",
    "_regressor_outputs",
    "_ss_outputs",
    "_xdot_jac",
    "_xdot_u",
    "_zeros_or",
]


def _R(eta: Expr) -> Expr:
    return Rzyx(eta[3], eta[4], eta[5])


def _pose(eta: Expr, *more: Expr) -> tuple[Any, Expr, Expr]:
    """``(backend, position, R)`` of ``eta`` (and the backend of ``more`` too)."""
    b = backend_for(eta, *more)
    return b, b.segment(b.as_vector(eta, 6), 0, 3), _R(eta)


def _body(m: Model) -> RigidBody:
    if m.body is None:
        raise ValueError("a rigid-body quantity needs the body")
    return m.body


def _craft(m: Model) -> MarineCraft:
    if m.craft is None:
        raise ValueError("a craft quantity needs the vessel's model")
    return m.craft


def _nu_r(m: Model, s: dict[str, Expr]) -> Expr:
    b = backend_for(s["nu"], s["eta"])
    return b.as_vector(s["nu"], 6) - _craft(m).nu_c(b, _R(s["eta"]))


def _nudot_RB_jac(m: Model, s: dict[str, Expr]) -> tuple[Expr, ...]:
    nd = _body(m).nudot(s["nu"], s["tau"])
    be = backend_for(nd)
    return be.jacobian(nd, s["nu"]), be.jacobian(nd, s["tau"])


def _xdot_jac(m: Model, s: dict[str, Expr]) -> tuple[Expr, ...]:
    f = _craft(m).xdot(s["x"], s["tau"], "euler")
    b = backend_for(f)
    return b.jacobian(f, s["x"]), b.jacobian(f, s["tau"])


def _xdot_u(m: Model, s: dict[str, Expr]) -> tuple[Expr, ...]:
    assert m.actuators is not None
    tau = actuated_tau(m.actuators, s["u"], backend_for(s["x"], s["u"]))
    return (_craft(m).xdot(s["x"], tau, "euler"),)


def _f(m: Model, s: dict[str, Expr]) -> Expr:
    assert m.ss is not None
    return m.ss.f(s["xs"], s["u"], s["theta"]) if m.ss.n_p else m.ss.f(s["xs"], s["u"])


def _f_jac(m: Model, s: dict[str, Expr]) -> tuple[Expr, ...]:
    f = _f(m, s)
    b = backend_for(f)
    return f, b.jacobian(f, s["xs"]), b.jacobian(f, s["u"])


def _ss_outputs(names: tuple[str, ...]) -> Callable[[Model], tuple[Arg, ...]]:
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


def _regressor_outputs(m: Model) -> tuple[Arg, ...]:
    n = Structure.of_craft(_craft(m)).n_params
    return (mat_arg("Y_full", "rows [X, Y, Z, K, M, N], columns in the order of theta", 6, n),)


def _has_regressor(m: Model) -> bool:
    try:
        Structure.of_craft(_craft(m))
    except ValueError:  # a term the regressor does not hold
        return False
    return True


def _regressor_detail(m: Model) -> str:
    st = Structure.of_craft(_craft(m))
    return (
        f"structure (added mass {st.added_mass}, linear damping {st.linear_damping}, quadratic "
        f"{'yes' if st.quadratic_damping else 'no'}, restoring {st.restoring}), theta = "
        f"[{', '.join(st.names())}]; eta is "
        f"{'used' if st.needs_eta else 'not used (no restoring forces)'}."
    )


def _regressor_full(m: Model, s: dict[str, Expr]) -> tuple[Expr, ...]:
    st = Structure.of_craft(_craft(m))
    return (regressor_full(st, s["nu"], s["nu_dot"], s["eta"] if st.needs_eta else None),)


def _zeros_or(force: Any, b: Any, nu_r: Expr) -> Expr:
    return force.force(b, nu_r) if force is not None else b.vector([0] * 6)
