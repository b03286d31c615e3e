"""The rigid-body parameter type and the parameter vector ``p`` (the project's documented contract).

``p = [m, xg, yg, zg, Ix, Iy, Iz, Ixy, Ixz, Iyz]``: mass (kg), ``r_bg`` = CG relative to the CO
in {b} (m), and the inertia about the **CG** (kg m^2) with the book's sign convention
``I_g = [[Ix, -Ixy, -Ixz], [-Ixy, Iy, -Iyz], [-Ixz, -Iyz, Iz]]``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal

import casadi as ca
import numpy as np
import sympy as sp

from rbk_sym.backend import Backend, Expr, backend_for
from rbk_sym.names import P_SYMBOLS
from rbk_sym.rigid.coriolis import C_RB_co, C_RB_lagrangian, C_RB_rbody, coriolis
from rbk_sym.rigid.dynamics import nudot, tau_RB
from rbk_sym.rigid.inertia import I_b, I_g_from_components, I_g_from_radii
from rbk_sym.rigid.linear import C_RB_lin, linss
from rbk_sym.rigid.mass import M_RB, M_RB_CG, M_RB_inv
from rbk_sym.validation import check_inertia, check_mass, check_positive_vector, check_vector

__all__ = ["RigidBody"]


@dataclass(frozen=True, eq=False)
class RigidBody:
    """Mass ``m``, CG position ``r_bg`` and inertia ``I_g`` about the CG, of any backend.

    Numeric bodies are built with :meth:`from_inertia`, :meth:`from_radii` or :meth:`from_p`,
    which validate; symbolic ones with :meth:`symbolic` or :meth:`from_p`. Every method
    evaluates the chapter's formulas with the body's backend.
    """

    m: Expr
    r_bg: Expr
    I_g: Expr

    # --- construction -------------------------------------------------------------------
    @classmethod
    def from_inertia(
        cls,
        mass: Any,
        r_bg: Sequence[Any],
        inertia_cg: Sequence[Sequence[Any]],
        *,
        triangle: bool = True,
        prefix: str = "",
    ) -> RigidBody:
        """Validated numeric body from a full 3x3 inertia tensor about the CG (kg m^2).

        ``triangle=False`` skips the triangle-inequality check (the book's own example
        breaks it); ``prefix`` is prepended to field names in error messages.
        """
        m = check_mass(mass, prefix + "mass")
        r = check_vector(r_bg, 3, prefix + "r_bg")
        I_g = check_inertia(inertia_cg, prefix + "inertia_cg", triangle=triangle)
        return cls(m, r, I_g)

    @classmethod
    def from_radii(
        cls,
        mass: Any,
        r_bg: Sequence[Any],
        radii_of_gyration: Sequence[Any],
        *,
        triangle: bool = True,
        prefix: str = "",
    ) -> RigidBody:
        """Validated numeric body with ``I_g = m diag(R44^2, R55^2, R66^2)`` (radii in m)."""
        m = check_mass(mass, prefix + "mass")
        R = check_positive_vector(radii_of_gyration, 3, prefix + "radii_of_gyration")
        I_g = np.asarray(I_g_from_radii(m, *R), dtype=float)
        try:
            check_inertia(I_g.tolist(), prefix + "radii_of_gyration", triangle=triangle)
        except ValueError as e:
            raise ValueError(str(e).replace("principal moments", "moments m R^2")) from None
        return cls(m, check_vector(r_bg, 3, prefix + "r_bg"), I_g)

    @classmethod
    def from_p(cls, p: Expr, *, validate: bool = True, triangle: bool = True) -> RigidBody:
        """Body from ``p = [m, xg, yg, zg, Ix, Iy, Iz, Ixy, Ixz, Iyz]`` of any backend.

        A numeric ``p`` is validated (unless ``validate=False``); a symbolic one never is.
        """
        b = backend_for(p)
        pv = b.as_vector(p, 10)
        if b.numeric and validate:
            m, xg, yg, zg, Ix, Iy, Iz, Ixy, Ixz, Iyz = (float(x) for x in pv)
            I_g = [[Ix, -Ixy, -Ixz], [-Ixy, Iy, -Iyz], [-Ixz, -Iyz, Iz]]
            return cls.from_inertia(m, [xg, yg, zg], I_g, triangle=triangle, prefix="p.")
        return cls(pv[0], b.segment(pv, 1, 4), I_g_from_components(*(pv[i] for i in range(4, 10))))

    @classmethod
    def symbolic(cls, kind: Literal["sympy", "SX", "MX"] = "sympy") -> tuple[RigidBody, Expr]:
        """A fully symbolic body and its ``p``: ``kind`` is ``"sympy"``, ``"SX"`` or ``"MX"``.

        SymPy symbols carry the book's names (``m, x_g, ..., I_yz``), real, with ``m, I_x, I_y,
        I_z`` positive. CasADi gets one 10-vector symbol ``p``.
        """
        if kind == "sympy":
            positive = {"m", "I_x", "I_y", "I_z"}
            p = sp.Matrix(
                [sp.Symbol(n, real=True, positive=(n in positive) or None) for n in P_SYMBOLS]
            )
        elif kind in ("SX", "MX"):
            p = getattr(ca, kind).sym("p", 10)
        else:
            raise ValueError(f"kind: must be 'sympy', 'SX' or 'MX' (got {kind!r})")
        return cls.from_p(p), p

    # --- conversion ---------------------------------------------------------------------
    @property
    def backend(self) -> Backend:
        """The backend of the body's entries."""
        return backend_for(self.m, self.r_bg, self.I_g)

    def to_p(self) -> Expr:
        """The parameter vector ``p`` in this body's backend."""
        b = self.backend
        r = b.as_vector(self.r_bg, 3)
        G = self.I_g
        return b.vector(
            [self.m, r[0], r[1], r[2], G[0, 0], G[1, 1], G[2, 2], -G[0, 1], -G[0, 2], -G[1, 2]]
        )

    # --- the chapter's quantities -------------------------------------------------------
    def I_b(self) -> Expr:
        """Inertia about the CO, (3.36)."""
        return I_b(self.m, self.r_bg, self.I_g)

    def M_RB_CG(self) -> Expr:
        """Inertia matrix about the CG, ``diag(m I3, I_g)``."""
        return M_RB_CG(self.m, self.I_g)

    def M_RB(self) -> Expr:
        """``M_RB = H^T M_RB^CG H`` about the CO (Property 3.1)."""
        return M_RB(self.m, self.r_bg, self.I_g)

    def M_RB_inv(self) -> Expr:
        """``M_RB^-1`` by ``H(-r_bg)`` and ``I_g^-1``, no 6x6 inverse."""
        return M_RB_inv(self.m, self.r_bg, self.I_g)

    def C_RB_rbody(self, nu: Expr) -> Expr:
        """``H^T C_RB^CG H`` (MSS ``rbody``)."""
        return C_RB_rbody(self.m, self.r_bg, self.I_g, nu)

    def C_RB_co(self, nu: Expr) -> Expr:
        """Linear-velocity-independent form (3.63) with ``I_b``."""
        return C_RB_co(self.m, self.r_bg, self.I_g, nu)

    def C_RB_lagrangian(self, nu: Expr) -> Expr:
        """Theorem 3.2 with ``M_RB`` (MSS ``m2c``)."""
        return C_RB_lagrangian(self.m, self.r_bg, self.I_g, nu)

    def coriolis(self, nu: Expr) -> Expr:
        """``C_RB(nu) nu``, shared by every parametrization."""
        return coriolis(self.m, self.r_bg, self.I_g, nu)

    def tau_RB(self, nu: Expr, nu_dot: Expr) -> Expr:
        """Inverse dynamics ``tau_RB = M_RB nu_dot + C_RB(nu) nu`` (N, N m)."""
        return tau_RB(self.m, self.r_bg, self.I_g, nu, nu_dot)

    def nudot(self, nu: Expr, tau: Expr) -> Expr:
        """Forward dynamics ``nu_dot = M_RB^-1 (tau - C_RB(nu) nu)`` in {b}."""
        return nudot(self.m, self.r_bg, self.I_g, nu, tau)

    def C_RB_lin(self, U: Expr) -> Expr:
        """``C*_RB = M_RB L U`` (3.67)."""
        return C_RB_lin(self.m, self.r_bg, self.I_g, U)

    def linss(self, U: Expr) -> tuple[Expr, Expr]:
        """``(A, B)`` of the linear model about ``[U, 0, 0, 0, 0, 0]``."""
        return linss(self.m, self.r_bg, self.I_g, U)
