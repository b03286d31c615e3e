"""The vessel's linearized model about a trim: the full craft, not only the rigid body.

About ``x0 = [eta = 0, nu = (U, 0, 0, 0, 0, 0)]`` with the force ``tau0`` that holds it
(``nu_dot = 0``), the Euler-angle model ``x_dot = f(x, tau)`` of :mod:`rbk_sym.marine.craft`
(12 states, or the 3-DOF / 4-DOF reductions) gives, by exact (symbolic) derivatives,

    x_dot = A (x - x0) + B (tau - tau0),   A = df/dx,   B = df/dtau

and the structured form of Fossen's linear maneuvering and DP models (Fossen 2021, Ch. 6
and 7), in the deviations of ``eta`` and ``nu``:

    eta_dot = K eta + J0 nu,     M nu_dot + N(U) nu + G eta = tau

with ``M = M_RB + M_A``, ``N(U) = C*_RB + C*_A + D`` (the derivative of all velocity
terms, current included) and ``G`` (of the restoring forces and of the current's dependence
on the attitude). ``K`` is the kinematics' own derivative (``y_dot = U psi``, ``z_dot = -U
theta``). ``N`` and ``G`` are derived from the force terms, independently of ``A``: that they
reassemble ``A`` and ``B`` is a check (tests/marine/test_linearize.py).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

from rbk_sym.backend import NUMPY, Expr, backend_for
from rbk_sym.marine.craft import MarineCraft, kinematic_J, nu_c_dot
from rbk_sym.marine.kinematics import Rzyx
from rbk_sym.names import DOF_SETS, TAU_NAMES, Dofs
from rbk_sym.rigid.linear import zoh

__all__ = ["CraftLinearModel", "linearize", "trim_linear_model", "trim_state"]


@dataclass(kw_only=True, frozen=True, eq=False)
class CraftLinearModel:
    """The linearized craft about its trim: ``x_dot = A dx + B du`` and ``M, N, G, K, J0``.

    ``states`` and ``inputs`` name the entries of ``x`` and ``tau`` (3, 4 or 6 DOF); ``x0`` and
    ``u0`` are the trim (m, rad, m/s, rad/s; N, N m). Matrices are numpy arrays, row-major.
    """

    U: float
    dofs: Dofs
    states: tuple[str, ...]
    inputs: tuple[str, ...]
    x0: np.ndarray
    u0: np.ndarray
    A: np.ndarray
    B: np.ndarray
    M: np.ndarray
    N: np.ndarray
    G: np.ndarray
    K: np.ndarray
    J0: np.ndarray
    #: a fluid memory's ``(Ar, Br, Cr)``: ``z_dot = Ar z + Br nu``, ``mu = Cr z`` added to
    #: ``M nu_dot + N nu + G eta`` (its states after ``nu`` in ``states``)
    memory: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None

    def discretize(self, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """``A_d, B_d``: the exact zero-order hold at step ``dt`` (s)."""
        return zoh(self.A, self.B, dt)

    def to_json(self, dt: float) -> dict[str, Any]:
        """The ``"craft"`` entry of ``linear_model.json`` (matrices as lists of rows)."""
        Ad, Bd = self.discretize(dt)
        rows = lambda a: (np.asarray(a, dtype=float) + 0.0).tolist()  # noqa: E731
        return {
            "U": self.U, "dofs": self.dofs, "dt": dt, "states": list(self.states),
            "inputs": list(self.inputs), "x0": rows(self.x0), "u0": rows(self.u0),
            "A": rows(self.A), "B": rows(self.B), "A_d": rows(Ad), "B_d": rows(Bd),
            "M": rows(self.M), "N": rows(self.N), "G": rows(self.G),
            "model": "x_dot = A (x - x0) + B (tau - u0); eta_dot = K eta + J0 nu, "
                     "M nu_dot + N nu + G eta = tau (deviations from the trim)"
                     + ("; with the fluid memory z_dot = Ar z + Br nu, M nu_dot + N nu + Cr z "
                        "+ G eta = tau" if self.memory is not None else ""),
            **({"Ar": rows(self.memory[0]), "Br": rows(self.memory[1]), "Cr": rows(self.memory[2])}
               if self.memory is not None else {}),
        }  # fmt: skip

    def to_control(self) -> Any:
        """A python-control ``StateSpace``; ``ImportError`` naming the package without it."""
        try:
            import control
        except ImportError as e:  # optional: say how to get it
            raise ImportError(
                "to_control: needs python-control (pip install control)", name="control"
            ) from e
        return control.ss(self.A, self.B, np.eye(len(self.A)), np.zeros(self.B.shape))


def trim_linear_model(craft: MarineCraft, U: Expr) -> tuple[Expr, Expr, Expr]:
    """``(A, B, u0)``: the 6-DOF Euler model about ``eta = 0``, ``nu = (U, 0, 0, 0, 0, 0)``.

    ``x_dot = A (x - x0) + B (tau - u0)``, ``A = df/dx`` (n x n, n = 12 + a fluid memory's
    states), ``B = df/dtau`` (n x 6) at the trim, and ``u0`` (N, N m) the force that holds it
    (``nu_dot = 0``; ``nu_dot`` is affine in ``tau`` with the gain ``M^-1``, so
    ``u0 = -M nu_dot(x0, 0)``). A memory's trim is its steady state (:func:`trim_state`).
    ``U`` (m/s) is a symbol or a number of a symbolic backend (SymPy, CasADi): the one trim
    linearization of the tool.
    """
    b = backend_for(U)
    n = 12 + craft.n_memory
    x, tau = b.symbols("x_trim", n), b.symbols("tau_trim", 6)
    x0 = trim_state(craft, U)
    f = craft.xdot(x, tau, "euler")
    nd0 = b.substitute(b.substitute(b.segment(f, 6, 12), x, x0), tau, b.vector([0] * 6))
    u0 = -(b.const(craft.M()) @ nd0)
    at = lambda e: b.substitute(b.substitute(e, x, x0), tau, u0)  # noqa: E731
    return at(b.jacobian(f, x)), at(b.jacobian(f, tau)), u0


def trim_state(craft: MarineCraft, U: Expr) -> Expr:
    """``x0 = [0; (U, 0, 0, 0, 0, 0); z0]``: a fluid memory's ``z0 = S nu_r0`` holds still.

    ``nu_r0 = nu0 - nu_c`` at ``eta = 0`` (:meth:`FluidMemory.steady_gain`); any backend of ``U``.
    """
    b = backend_for(U)
    nu0 = b.vector([U, 0, 0, 0, 0, 0])
    x0 = b.vcat([b.vector([0] * 6), nu0])
    fm = craft.fluid_memory
    if fm is None:
        return x0
    nu_c0 = np.asarray(craft.nu_c(NUMPY, np.eye(3)), dtype=float).reshape(6)
    return b.vcat([x0, b.const(fm.steady_gain()) @ (nu0 - b.const(nu_c0))])


def _structured(craft: MarineCraft, x0: np.ndarray) -> dict[str, np.ndarray]:
    """The derivatives at the trim, 6-DOF (CasADi SX); the trim force is trim_linear_model's.

    Of the force terms ``rhs``, of the current's ``nu_c_dot`` and of the kinematics.
    """
    eta, nu, tau = ca.SX.sym("eta", 6), ca.SX.sym("nu", 6), ca.SX.sym("tau", 6)
    b = backend_for(eta)
    R = Rzyx(eta[3], eta[4], eta[5])
    rhs, nu_c = craft.forces(b, eta[:3], R, nu, tau)
    ncd = nu_c_dot(b, nu, nu_c, craft.current_form)
    M = craft.M()
    kin = kinematic_J(craft, b, eta, R) @ nu
    f = ca.Function("f", [eta, nu, tau], [
        ca.jacobian(rhs, nu), ca.jacobian(rhs, eta), ca.jacobian(ncd, nu),
        ca.jacobian(ncd, eta), ca.jacobian(kin, eta), ca.jacobian(kin, nu),
    ])  # fmt: skip
    d_nu, d_eta, c_nu, c_eta, K, J0 = (np.array(v) for v in f(x0[:6], x0[6:], np.zeros(6)))
    return {
        "M": M, "d_nu": d_nu, "d_eta": d_eta, "c_nu": c_nu, "c_eta": c_eta, "K": K, "J0": J0,
    }  # fmt: skip


def linearize(craft: MarineCraft, U: float, dofs: Dofs = "6dof") -> CraftLinearModel:
    """The craft's linear model about ``eta = 0``, ``nu = (U, 0, 0, 0, 0, 0)`` (m/s).

    ``dofs``: ``"6dof"`` (12 states), ``"4dof"`` (surge, sway, roll, yaw) or ``"3dof"``
    (surge, sway, yaw), then a fluid memory's states (its couplings among those DOFs, at their
    steady state); the current is the vessel's. ``A`` and ``B`` are CasADi's exact Jacobians
    of the state-space model at the trim.
    """
    if not np.isfinite(U):
        raise ValueError(f"U: must be finite (got {U!r})")
    if dofs not in DOF_SETS:
        raise ValueError(f"dofs: must be one of {', '.join(DOF_SETS)} (got {dofs!r})")
    ie, iv = (list(i) for i in DOF_SETS[dofs])
    x06 = np.asarray(trim_state(craft, float(U)), dtype=float).ravel()  # [eta; nu; z], 6 DOF
    s = _structured(craft, x06[:12])
    Us = ca.SX.sym("U")
    lin = ca.Function("lin", [Us], [*trim_linear_model(craft, Us)])
    A6, B6, u06 = (np.array(v) for v in lin(U))
    ss = craft.state_space("SX", dofs=dofs)
    # each coupling's states are its own: the kept couplings' trim is the 6-DOF one's
    fm = craft.fluid_memory
    z6 = dict(zip(fm.state_names() if fm is not None else (), x06[12:], strict=True))
    z0 = [z6[n] for n in ss.state_names[2 * len(iv) :]]
    x0, u0 = np.r_[x06[:6][ie], x06[6:12][iv], z0], u06.ravel()[iv]
    # 6 DOF: the trim linearization; reduced: the reduced model's own Jacobians at its trim
    A, B = (A6, B6) if dofs == "6dof" else (np.array(v) for v in ss.jac(x0, u0))
    xdot0 = np.array(ss.f(x0, u0)).ravel()
    if not (np.all(np.isfinite(A)) and np.all(np.isfinite(B))):
        raise ValueError(f"U: {U!r} m/s: the linearized model is not finite")
    if np.abs(xdot0[len(ie) :]).max(initial=0.0) > 1e-9 * max(1.0, abs(U)):
        raise ValueError(f"U: {U!r} m/s: no trim holds nu = (U, 0, ...) in this reduced model")
    sub = lambda a, r, c: a[np.ix_(r, c)]  # noqa: E731
    # the kept rows of M nu_dot = rhs + M nu_c_dot, as the reduced model has them
    M = sub(s["M"], iv, iv)
    N = -sub(s["d_nu"], iv, iv) - M @ sub(s["c_nu"], iv, iv)
    G = -sub(s["d_eta"], iv, ie) - M @ sub(s["c_eta"], iv, ie)
    return CraftLinearModel(
        U=float(U),
        dofs=dofs,
        states=ss.state_names,
        inputs=tuple(TAU_NAMES[i] for i in iv),
        x0=x0,
        u0=u0,
        A=A,
        B=B,
        M=M,
        N=N,
        G=G,
        K=sub(s["K"], ie, ie),
        J0=sub(s["J0"], ie, iv),
        memory=_kept_memory(craft, iv),
    )


def _kept_memory(
    craft: MarineCraft, iv: list[int]
) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """``(Ar, Br, Cr)`` of the memory among the DOFs ``iv``; None without a memory.

    ``Br``'s columns and ``Cr``'s rows are those DOFs'.
    """
    fm = craft.fluid_memory
    if fm is None:
        return None
    if len(iv) < 6:
        fm = fm.restricted(tuple(iv))
    ar, br, cr = fm.state_space()
    return ar, br[:, iv], cr[iv, :]
