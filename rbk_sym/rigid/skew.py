"""Cross-product operator S(a) and system transformation matrix H(r) (Section 3.2, App. C)."""

from __future__ import annotations

from rbk_sym.backend import Expr, backend_for

__all__ = ["H", "H_inv", "S", "cross"]


def S(a: Expr) -> Expr:
    """Skew-symmetric cross-product matrix, ``S(a) b = a x b`` and ``S(a) = -S(a)^T``.

    Parameters
    ----------
    a : 3-vector, any backend.

    Returns
    -------
    3x3 matrix ``[[0, -a3, a2], [a3, 0, -a1], [-a2, a1, 0]]``.
    """
    b = backend_for(a)
    a = b.as_vector(a, 3)
    return b.matrix([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])


def cross(a: Expr, c: Expr) -> Expr:
    """``a x c`` as ``S(a) c`` (both 3-vectors of one backend)."""
    b = backend_for(a, c)
    return S(a) @ b.as_vector(c, 3)


def H(r: Expr) -> Expr:
    """System transformation matrix ``H(r) = [[I3, S(r)^T], [0, I3]]`` (Section 3.2, App. C).

    ``[v_g; w] = H(r_bg) [v_b; w]``: it maps the generalized velocity about the CO to the one
    about the point ``r`` (the CG for ``r = r_bg``), both in {b}. Its inverse is ``H(-r)``.
    """
    b = backend_for(r)
    return b.block([[b.eye(3), S(r).T], [b.zeros(3, 3), b.eye(3)]])


def H_inv(r: Expr) -> Expr:
    """``H(r)^-1 = H(-r)``, no inversion needed."""
    b = backend_for(r)
    return H(-b.as_vector(r, 3))
