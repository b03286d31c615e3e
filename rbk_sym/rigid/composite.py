"""A rigid body from its components: Theorem 3.1 (the parallel-axis theorem) applied to a sum.

Component ``i`` has mass ``m_i``, its CG at ``r_i`` (m, in {b}, from the CO) and its inertia
``I_i`` about its own CG (kg m^2, {b} axes). The body they make has

    m = sum m_i,   r_bg = sum m_i r_i / m,   I_g = sum (I_i - m_i S^2(r_i - r_bg))

(each component's inertia moved to the common CG by (3.36)); equivalently its inertia about
the CO, and so its M_RB about the CO, is the sum of the components'. Written once against the
backend layer (SymPy, CasADi, numpy). The solid shapes' inertias about their own CG, in their
own axes, are the textbook ones (e.g. Meriam and Kraige, Engineering Mechanics: Dynamics,
Appendix D).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from rbk_sym.backend import Expr, backend_for
from rbk_sym.rigid.skew import S

__all__ = ["SHAPES", "Component", "combine", "shape_inertia"]


@dataclass(frozen=True)
class Component:
    """One part: its mass (kg), CG in {b} (m) and inertia about that CG in {b} axes (kg m^2)."""

    name: str
    shape: str
    mass: float
    position: np.ndarray
    inertia: np.ndarray


def combine(
    masses: Sequence[Expr], positions: Sequence[Expr], inertias: Sequence[Expr]
) -> tuple[Expr, Expr, Expr]:
    """``(m, r_bg, I_g)`` of the body the components make (Theorem 3.1, (3.36) per component).

    ``positions[i]`` is component ``i``'s CG in {b} (m), ``inertias[i]`` its inertia about that
    CG in {b} axes (kg m^2). The total mass must not be zero.
    """
    if not (len(masses) == len(positions) == len(inertias)) or not masses:
        raise ValueError("components: one or more, each with a mass, a position and an inertia")
    b = backend_for(*masses, *positions, *inertias)
    rs = [b.as_vector(r, 3) for r in positions]
    m = masses[0]
    for mi in masses[1:]:
        m = m + mi
    first = masses[0] * rs[0]
    for mi, ri in zip(masses[1:], rs[1:], strict=True):
        first = first + mi * ri
    r_bg = first / m
    I_g = b.zeros(3, 3)
    for mi, ri, Ii in zip(masses, rs, inertias, strict=True):
        Sd = S(ri - r_bg)
        I_g = I_g + b.as_matrix(Ii, 3, 3) - mi * (Sd @ Sd)
    return m, r_bg, I_g


#: The solid shapes and the dimensions each takes (m).
SHAPES: dict[str, tuple[str, ...]] = {
    "point": (),
    "box": ("size",),  # side lengths along its x, y, z
    "cylinder": ("radius", "length"),  # axis along its x
    "sphere": ("radius",),
    "ellipsoid": ("semi_axes",),  # along its x, y, z
}


def shape_inertia(shape: str, m: float, dims: dict[str, np.ndarray | float]) -> np.ndarray:
    """Inertia of a homogeneous solid of mass ``m`` about its CG, in its own axes (kg m^2)."""
    if shape == "point":
        return np.zeros((3, 3))
    if shape == "box":
        a, b, c = np.asarray(dims["size"], dtype=float)
        return m / 12 * np.diag([b**2 + c**2, a**2 + c**2, a**2 + b**2])
    if shape == "cylinder":
        R, L = float(dims["radius"]), float(dims["length"])
        return np.diag([m * R**2 / 2, m * (3 * R**2 + L**2) / 12, m * (3 * R**2 + L**2) / 12])
    if shape == "sphere":
        R = float(dims["radius"])
        return 2 / 5 * m * R**2 * np.eye(3)
    if shape == "ellipsoid":
        a, b, c = np.asarray(dims["semi_axes"], dtype=float)
        return m / 5 * np.diag([b**2 + c**2, a**2 + c**2, a**2 + b**2])
    raise ValueError(f"shape: must be one of {', '.join(SHAPES)} or given (got {shape!r})")
