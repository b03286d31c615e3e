"""Checks of the matrices a vessel file's numbers make (after each field's own checks)."""

from __future__ import annotations

import numpy as np

from rbk_sym.marine.craft import MarineCraft
from rbk_sym.marine.restoring import Surface

__all__ = ["check_derived"]


def check_derived(craft: MarineCraft) -> None:
    """The matrices the model is built from fit in double precision (``ValueError`` if not)."""
    with np.errstate(all="ignore"):
        M_RB = np.asarray(craft.body.M_RB(), dtype=float)
        M = np.asarray(craft.M(), dtype=float)
        mats = {"damping": craft.D, "damping.quadratic_diagonal": craft.d_quad}
        if isinstance(craft.restoring, Surface):
            mats["restoring"] = craft.restoring.G
    if not np.all(np.isfinite(M_RB)):
        raise ValueError(
            "rigid_body: M_RB overflows double precision (mass, r_bg or the inertia is too "
            "large; use SI units)"
        )
    if not np.all(np.isfinite(M)):
        raise ValueError("added_mass: M = M_RB + M_A overflows double precision")
    cond = float(np.linalg.cond(M))
    if not np.isfinite(cond) or cond > 1e14:
        raise ValueError(
            f"rigid_body: M = M_RB + M_A is singular to double precision (condition number "
            f"{cond:.3g}); mass and inertia must be of physical size, in SI units"
        )
    for field, a in mats.items():
        if not np.all(np.isfinite(np.asarray(a, dtype=float))):
            raise ValueError(f"{field}: overflows double precision")
    with np.errstate(all="ignore"):  # the model's own inverse (adjugates) and one evaluation
        M_inv = np.asarray(craft.body.M_RB_inv(), dtype=float)
        xdot = np.asarray(craft.xdot(np.r_[np.zeros(6), np.ones(6)], np.ones(6)), dtype=float)
    if not (np.all(np.isfinite(M_inv)) and np.all(np.isfinite(xdot))):
        raise ValueError(
            "rigid_body: M_RB^-1 or the model is not finite in double precision (mass or "
            "inertia too small or too large; use SI units)"
        )
