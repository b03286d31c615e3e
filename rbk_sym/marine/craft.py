"""The marine-craft model around the rigid body (Fossen 2021, Chapter 6 and Section 10.3).

In {b}, with the current in the relative velocity:

    M_RB nu_dot + C_RB(nu) nu + M_A nu_r_dot + C_A(nu_r) nu_r + D(nu_r) nu_r + g(eta) = tau

with ``nu_r = nu - nu_c``, ``nu_c = [R^T v_c^n; 0]`` for a current constant and irrotational in
{n}. Since ``M_RB nu_dot + C_RB(nu) nu = M_RB nu_r_dot + C_RB(nu_r) nu_r`` (the
linear-velocity-independent form, checked by ``rbk-sym verify``), the model is solved as
``M nu_r_dot = tau - C_RB(nu_r) nu_r - C_A(nu_r) nu_r - D(nu_r) nu_r - g`` with
``M = M_RB + M_A``, and ``nu_dot = nu_r_dot + [-S(nu2) R^T v_c^n; 0]``.

States: Euler ``x = [eta(6); nu(6)]``, quaternion ``x = [p(3); q(4); nu(6)]``, 3-DOF
``x = [x, y, psi, u, v, r]``, 4-DOF ``x = [x, y, phi, psi, u, v, p, r]``; input ``tau``
(6, or the matching 3 or 4 entries). SI units, {b} and {n} (NED) as in the chapter.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import casadi as ca
import numpy as np

from rbk_sym.backend import Backend, Expr, backend_for
from rbk_sym.marine.hydrodynamics import C_A, damping
from rbk_sym.marine.kinematics import J_euler, J_quat, Rquat, Rzyx, euler_from_R
from rbk_sym.marine.restoring import Submerged, Surface, g_submerged, potential_submerged
from rbk_sym.names import DOF_SETS, ETA_NAMES, NU_NAMES, QUAT_NAMES
from rbk_sym.rigid.body import RigidBody
from rbk_sym.rigid.coriolis import coriolis
from rbk_sym.rigid.mass import M_RB_inv_apply
from rbk_sym.rigid.skew import S

__all__ = ["DOF_SETS", "MarineCraft", "StateSpace", "embed_reduced", "nu_c_dot"]

Attitude = Literal["euler", "quaternion"]


def _zeros6() -> np.ndarray:
    return np.zeros((6, 6))


@dataclass(frozen=True, eq=False)
class MarineCraft:
    """A rigid body with added mass, damping, restoring forces and a current (numeric data)."""

    body: RigidBody
    M_A: np.ndarray = field(default_factory=_zeros6)
    D: np.ndarray = field(default_factory=_zeros6)
    d_quad: np.ndarray = field(default_factory=lambda: np.zeros(6))
    restoring: Submerged | Surface | None = None
    v_c_ned: np.ndarray = field(default_factory=lambda: np.zeros(3))

    # --- constant matrices ------------------------------------------------------------
    def M(self) -> np.ndarray:
        """System inertia matrix ``M = M_RB + M_A`` (symmetric positive definite)."""
        return np.asarray(self.body.M_RB(), dtype=float) + self.M_A

    @property
    def has_added_mass(self) -> bool:
        """True when ``M_A`` has a nonzero entry."""
        return bool(np.any(self.M_A != 0))

    # --- the terms of the model, in any backend --------------------------------------
    def nu_c(self, b: Backend, R: Expr) -> Expr:
        """Current velocity in {b}: ``[R^T v_c^n; 0, 0, 0]``."""
        vc = R.T @ b.as_vector(b.const(self.v_c_ned), 3)
        return b.vcat([vc, b.vector([0, 0, 0])])

    def restoring_force(self, b: Backend, pos: Expr, R: Expr) -> Expr:
        """``g(eta)`` (N, N m); zero when the vessel file has no [restoring] section."""
        rs = self.restoring
        if isinstance(rs, Submerged):
            return g_submerged(rs.weight, rs.buoyancy, b.const(self.body.r_bg), b.const(rs.r_bb), R)
        if isinstance(rs, Surface):
            return b.const(rs.G) @ self._eta_small(b, pos, R)
        return b.vector([0] * 6)

    def _eta_small(self, b: Backend, pos: Expr, R: Expr) -> Expr:
        """``[x, y, z, phi, theta, psi]`` from position and R, for the linear spring G."""
        phi, theta, psi = euler_from_R(R)
        p = b.as_vector(pos, 3)
        return b.vector([p[0], p[1], p[2], phi, theta, psi])

    def forces(self, b: Backend, pos: Expr, R: Expr, nu: Expr, tau: Expr) -> tuple[Expr, Expr]:
        """``(rhs, nu_c)``: ``rhs = tau - C_RB(nu_r) nu_r - C_A(nu_r) nu_r - D(nu_r) nu_r - g``."""
        body = self.body
        m, r, I_g = b.const(body.m), b.const(body.r_bg), b.const(body.I_g)
        nu_c = self.nu_c(b, R)
        nu_r = b.as_vector(nu, 6) - nu_c
        rhs = b.as_vector(tau, 6) - coriolis(m, r, I_g, nu_r)
        if self.has_added_mass:
            rhs = rhs - C_A(b.const(self.M_A), nu_r) @ nu_r
        if np.any(self.D != 0) or np.any(self.d_quad != 0):
            rhs = rhs - damping(b.const(self.D), b.const(self.d_quad), nu_r)
        if self.restoring is not None:
            rhs = rhs - self.restoring_force(b, pos, R)
        return rhs, nu_c

    def M_inv_apply(self, b: Backend, x: Expr) -> Expr:
        """``M^-1 x``: the structured rigid-body inverse, or the numeric inverse of M_RB + M_A."""
        if not self.has_added_mass:
            body = self.body
            return M_RB_inv_apply(b.const(body.m), b.const(body.r_bg), b.const(body.I_g), x)
        return b.const(np.linalg.inv(self.M())) @ x

    def nudot(self, b: Backend, pos: Expr, R: Expr, nu: Expr, tau: Expr) -> Expr:
        """``nu_dot`` from the full model, at position ``pos`` and attitude ``R``."""
        rhs, nu_c = self.forces(b, pos, R, nu, tau)
        return self.M_inv_apply(b, rhs) + nu_c_dot(b, nu, nu_c)

    # --- state-space models -----------------------------------------------------------
    def xdot(self, x: Expr, tau: Expr, attitude: Attitude = "euler") -> Expr:
        """``x_dot = f(x, tau)`` for the 6-DOF model, Euler (12 states) or quaternion (13)."""
        b = backend_for(x, tau)
        if attitude == "euler":
            x = b.as_vector(x, 12)
            eta, nu = b.segment(x, 0, 6), b.segment(x, 6, 12)
            R = Rzyx(x[3], x[4], x[5])
            J = J_euler(eta, R)
        elif attitude == "quaternion":
            x = b.as_vector(x, 13)
            eta, nu = b.segment(x, 0, 7), b.segment(x, 7, 13)
            R = Rquat(b.segment(x, 3, 7))
            J = J_quat(eta, R)
        else:
            raise ValueError(f"attitude: must be 'euler' or 'quaternion' (got {attitude!r})")
        return b.vcat([J @ nu, self.nudot(b, b.segment(x, 0, 3), R, nu, tau)])

    def xdot_reduced(self, x: Expr, tau: Expr, dofs: str) -> Expr:
        """3-DOF or 4-DOF model derived from the 6-DOF one (Euler angles).

        The removed states are held at zero by constraint forces: ``eta`` and ``nu`` are
        embedded, the rows and columns of the kept DOFs of ``M`` are used, and ``eta_dot`` is
        the kept rows of ``J(eta) nu``.
        """
        if dofs not in DOF_SETS:
            raise ValueError(f"dofs: must be one of {', '.join(DOF_SETS)} (got {dofs!r})")
        ie, iv = DOF_SETS[dofs]
        b = backend_for(x, tau)
        n = len(iv)
        x = b.as_vector(x, 2 * n)
        tau = b.as_vector(tau, n)
        eta6 = [x[ie.index(k)] if k in ie else 0 for k in range(6)]
        nu6 = b.vector([x[n + iv.index(k)] if k in iv else 0 for k in range(6)])
        tau6 = b.vector([tau[iv.index(k)] if k in iv else 0 for k in range(6)])
        R = Rzyx(eta6[3], eta6[4], eta6[5])
        pos = b.vector(eta6[0:3])
        rhs, nu_c = self.forces(b, pos, R, nu6, tau6)
        M_red = self.M()[np.ix_(iv, iv)]
        ncd = nu_c_dot(b, nu6, nu_c)
        nud_r = b.const(np.linalg.inv(M_red)) @ b.vector([rhs[k] for k in iv])
        nud = b.vector([nud_r[j] + ncd[k] for j, k in enumerate(iv)])
        J_nu = J_euler(b.vector(eta6), R) @ nu6
        return b.vcat([b.vector([J_nu[k] for k in ie]), nud])

    def state_space(
        self, kind: str = "SX", attitude: Attitude = "euler", dofs: str = "6dof"
    ) -> StateSpace:
        """``x_dot = f(x, tau)`` and its Jacobians as CasADi Functions (``kind`` SX or MX)."""
        sym = getattr(ca, kind).sym
        if dofs == "6dof":
            nx = 12 if attitude == "euler" else 13
            x, tau = sym("x", nx), sym("tau", 6)
            f = self.xdot(x, tau, attitude)
        else:
            n = len(DOF_SETS[dofs][1])
            x, tau = sym("x", 2 * n), sym("tau", n)
            f = self.xdot_reduced(x, tau, dofs)
        F = ca.Function("xdot", [x, tau], [f], ["x", "tau"], ["xdot"])
        Jf = ca.Function(
            "xdot_jac", [x, tau], [ca.jacobian(f, x), ca.jacobian(f, tau)], ["x", "tau"], ["A", "B"]
        )
        # the reduced models are in Euler angles whatever was asked (no quaternion there)
        att = attitude if dofs == "6dof" else "euler"
        return StateSpace(F, Jf, att, dofs, state_names(att, dofs))

    # --- energy -----------------------------------------------------------------------
    def kinetic_energy(self, nu: np.ndarray) -> float:
        """``T = 1/2 nu^T M nu`` (J), rigid body plus added mass."""
        nu = np.asarray(nu, dtype=float)
        return float(0.5 * nu @ self.M() @ nu)

    def potential_energy(self, pos: np.ndarray, R: np.ndarray) -> float:
        """Potential of the restoring forces (J).

        Potential of the restoring forces (J): exact for a submerged body,
        ``1/2 eta^T G eta`` for the linear spring of a surface vessel, 0 without restoring.
        """
        rs = self.restoring
        b = backend_for(pos)
        if isinstance(rs, Submerged):
            return float(
                potential_submerged(rs.weight, rs.buoyancy, self.body.r_bg, rs.r_bb, pos, R)
            )
        if isinstance(rs, Surface):
            e = self._eta_small(b, pos, R)
            return float(0.5 * e @ rs.G @ e)
        return 0.0


def nu_c_dot(b: Backend, nu: Expr, nu_c: Expr) -> Expr:
    """``d/dt [R^T v_c^n; 0] = [-S(nu2) R^T v_c^n; 0]`` for a current constant in {n}."""
    w = b.segment(b.as_vector(nu, 6), 3, 6)
    return b.vcat([-S(w) @ b.segment(nu_c, 0, 3), b.vector([0, 0, 0])])


def embed_reduced(X: np.ndarray, dofs: str) -> tuple[np.ndarray, np.ndarray]:
    """6-DOF ``eta`` and ``nu`` (rows, or one vector) of states of a reduced model; others 0."""
    ie, iv = DOF_SETS[dofs]
    X = np.asarray(X, dtype=float)
    n = len(iv)
    eta = np.zeros((*X.shape[:-1], 6))
    nu = np.zeros((*X.shape[:-1], 6))
    eta[..., list(ie)], nu[..., list(iv)] = X[..., :n], X[..., n:]
    return eta, nu


def state_names(attitude: Attitude = "euler", dofs: str = "6dof") -> tuple[str, ...]:
    if dofs != "6dof":
        ie, iv = DOF_SETS[dofs]
        return tuple(ETA_NAMES[i] for i in ie) + tuple(NU_NAMES[i] for i in iv)
    if attitude == "quaternion":
        return QUAT_NAMES + NU_NAMES
    return ETA_NAMES + NU_NAMES


@dataclass(frozen=True)
class StateSpace:
    """``f(x, tau) -> xdot`` and ``jac(x, tau) -> (df/dx, df/dtau)`` as CasADi Functions."""

    f: ca.Function
    jac: ca.Function
    attitude: str
    dofs: str
    state_names: tuple[str, ...]

    @property
    def nx(self) -> int:
        """Number of states."""
        return int(self.f.size1_in(0))

    @property
    def n_u(self) -> int:
        """Number of inputs (entries of ``tau`` in the model's DOF)."""
        return int(self.f.size1_in(1))
