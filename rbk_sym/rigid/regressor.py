"""Regressor form: ``M_RB nu_dot + C_RB(nu) nu = Y(nu, nu_dot) pi``.

The rigid-body equations about the CO are linear in ten inertial parameters (kg, kg m, kg m^2)

    pi = [m, m x_g, m y_g, m z_g, I_xx, I_yy, I_zz, I_xy, I_xz, I_yz]

where the ``I_..`` are the entries of ``I_b``, the inertia about the **CO** (3.36), with the
book's sign convention ``I_b = [[I_xx, -I_xy, -I_xz], [-I_xy, I_yy, -I_yz], [-I_xz, -I_yz, I_zz]]``.
(Not linear about the CG: ``I_g = I_b + m S^2(r_bg)`` is not linear in ``m`` and ``r_bg``.)

``Y`` (6x10, rows ``[X, Y, Z, K, M, N]``, columns in the order of ``pi``) is derived, not typed
in: ``M_RB`` is Property 3.1 in ``(m, m r_bg, I_b)``
(:func:`rbk_sym.rigid.mass.M_RB_moments`), ``C_RB`` is Theorem 3.2 applied to it (linear in
``M_RB``), and ``Y = d tau / d pi`` by the backend's own differentiation (SymPy, CasADi);
numerically, by superposition over unit vectors.

The marine-craft extension (added mass, damping, restoring) is :mod:`rbk_sym.marine.regressor`.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from rbk_sym.backend import Backend, Expr, backend_for
from rbk_sym.rigid.body import RigidBody
from rbk_sym.rigid.coriolis import C_lagrangian
from rbk_sym.rigid.inertia import I_b, I_g_from_components
from rbk_sym.rigid.mass import M_RB_moments
from rbk_sym.rigid.skew import S

__all__ = [
    "PI_NAMES",
    "body_from_pi",
    "linear_jacobian",
    "moments_from_pi",
    "pi_from_body",
    "pi_from_moments",
    "regressor",
    "tau_RB_pi",
]

#: The inertial parameters about the CO, in the order of the columns of ``Y``.
PI_NAMES: tuple[str, ...] = (
    "m",
    "mx_g",
    "my_g",
    "mz_g",
    "I_xx",
    "I_yy",
    "I_zz",
    "I_xy",
    "I_xz",
    "I_yz",
)


# --- the rigid body in its inertial parameters ----------------------------------------------
def pi_from_moments(m: Expr, h: Expr, I_o: Expr) -> Expr:
    """``pi`` from the mass, the first moment ``h = m r_bg`` and the tensor ``I_o = I_b``."""
    b = backend_for(m, h, I_o)
    hv = b.as_vector(h, 3)
    return b.vector(
        [
            m,
            hv[0],
            hv[1],
            hv[2],
            I_o[0, 0],
            I_o[1, 1],
            I_o[2, 2],
            -I_o[0, 1],
            -I_o[0, 2],
            -I_o[1, 2],
        ]
    )


def pi_from_body(m: Expr, r_bg: Expr, I_g: Expr) -> Expr:
    """``pi`` of a body given by ``m``, ``r_bg`` (CG from CO, m) and ``I_g`` (about the CG)."""
    b = backend_for(m, r_bg, I_g)
    r = b.as_vector(r_bg, 3)
    return pi_from_moments(m, m * r, I_b(m, r, I_g))


def moments_from_pi(pi: Expr) -> tuple[Expr, Expr, Expr]:
    """``(m, h, I_o)``: mass, first moment ``h = m r_bg`` and the tensor ``I_b`` from ``pi``."""
    b = backend_for(pi)
    pv = b.as_vector(pi, 10)
    return pv[0], b.segment(pv, 1, 4), I_g_from_components(*(pv[i] for i in range(4, 10)))


def body_from_pi(pi: Any, *, triangle: bool = True) -> RigidBody:
    """The validated numeric body of ``pi``: ``r_bg = h / m``, ``I_g = I_b + S(h) S(h) / m``."""
    m, h, I_o = (np.asarray(x, dtype=float) for x in moments_from_pi(np.asarray(pi, dtype=float)))
    Sh = np.asarray(S(h), dtype=float)
    I_g = I_o + Sh @ Sh / float(m)
    return RigidBody.from_inertia(float(m), (h / m).tolist(), I_g.tolist(), triangle=triangle)


def tau_RB_pi(pi: Expr, nu: Expr, nu_dot: Expr) -> Expr:
    """``M_RB(pi) nu_dot + C_RB(nu) nu`` with ``C_RB`` from Theorem 3.2: linear in ``pi``."""
    b = backend_for(pi, nu, nu_dot)
    M = M_RB_moments(*moments_from_pi(pi))
    nu = b.as_vector(nu, 6)
    return M @ b.as_vector(nu_dot, 6) + C_lagrangian(M, nu) @ nu


def linear_jacobian(f: Callable[[Expr], Expr], n: int, b: Backend) -> Expr:
    """``d f / d theta`` of a map ``f`` linear in ``theta`` (n entries), in backend ``b``."""
    if b.symbolic:
        th = b.symbols("theta", n)
        return b.jacobian(f(th), th)
    E = b.eye(n)
    return b.hcat([b.as_vector(f(E[:, j]), 6) for j in range(n)])


def regressor(nu: Expr, nu_dot: Expr) -> Expr:
    """``Y(nu, nu_dot)`` (6x10), ``Y pi = M_RB nu_dot + C_RB(nu) nu``; ``nu``, ``nu_dot`` in {b}."""
    b = backend_for(nu, nu_dot)
    return linear_jacobian(lambda th: tau_RB_pi(th, nu, nu_dot), 10, b)
