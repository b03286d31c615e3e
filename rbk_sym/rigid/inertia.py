"""Inertia dyadics about the CG and the CO: Section 3.1 and Theorem 3.1 (Huygens-Steiner).

All tensors are expressed in {b}, in kg m^2; lengths in m, mass in kg.
"""

from __future__ import annotations

from rbk_sym.backend import Expr, backend_for
from rbk_sym.rigid.skew import S

__all__ = ["I_b", "I_b_expanded", "I_b_outer", "I_g_from_components", "I_g_from_radii"]


def I_g_from_components(
    Ix: Expr, Iy: Expr, Iz: Expr, Ixy: Expr = 0, Ixz: Expr = 0, Iyz: Expr = 0
) -> Expr:
    """Inertia dyadic about the CG with the book's sign convention (Section 3.1).

    ``I_g = [[Ix, -Ixy, -Ixz], [-Ixy, Iy, -Iyz], [-Ixz, -Iyz, Iz]]`` where ``Ixy = int xy dm``
    etc. are the products of inertia.
    """
    b = backend_for(Ix, Iy, Iz, Ixy, Ixz, Iyz)
    return b.matrix([[Ix, -Ixy, -Ixz], [-Ixy, Iy, -Iyz], [-Ixz, -Iyz, Iz]])


def I_g_from_radii(m: Expr, R44: Expr, R55: Expr, R66: Expr) -> Expr:
    """``I_g = m diag(R44^2, R55^2, R66^2)`` from radii of gyration about the CG (MSS ``rbody``)."""
    return I_g_from_components(m * R44**2, m * R55**2, m * R66**2)


def I_b(m: Expr, r_bg: Expr, I_g: Expr) -> Expr:
    """Inertia dyadic about the CO, ``I_b = I_g - m S^2(r_bg)`` (3.36), first line."""
    Sr = S(r_bg)
    return I_g - m * (Sr @ Sr)


def I_b_outer(m: Expr, r_bg: Expr, I_g: Expr) -> Expr:
    """``I_b = I_g + m (r^T r I3 - r r^T)`` (3.36), second line."""
    b = backend_for(m, r_bg, I_g)
    r = b.as_vector(r_bg, 3)
    return I_g + m * (b.dot(r, r) * b.eye(3) - b.outer(r, r))


def I_b_expanded(m: Expr, r_bg: Expr, I_g: Expr) -> Expr:
    """The component form of the parallel-axis theorem (3.37), with ``r_bg = [x, y, z]``."""
    b = backend_for(m, r_bg, I_g)
    x, y, z = (b.as_vector(r_bg, 3)[i] for i in range(3))
    return I_g + m * b.matrix(
        [
            [y**2 + z**2, -x * y, -x * z],
            [-y * x, x**2 + z**2, -y * z],
            [-z * x, -z * y, x**2 + y**2],
        ]
    )
