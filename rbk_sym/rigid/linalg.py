"""Small linear-algebra helpers written once for every backend."""

from __future__ import annotations

from rbk_sym.backend import Expr, backend_for

__all__ = ["inv3", "symmetrize"]


def symmetrize(M: Expr) -> Expr:
    """``(M + M^T) / 2``: the part of ``M`` that enters the kinetic energy ``nu^T M nu / 2``."""
    return (M + M.T) / 2


def inv3(A: Expr) -> Expr:
    """Inverse of a 3x3 matrix by the adjugate: ``adj(A) / det(A)``.

    Used for ``I_g^-1``: nine cofactors and one division, so generated code stays short and
    SymPy results stay rational functions of the entries.
    """
    b = backend_for(A)
    A = b.as_matrix(A, 3, 3)
    c00 = A[1, 1] * A[2, 2] - A[1, 2] * A[2, 1]
    c01 = A[1, 2] * A[2, 0] - A[1, 0] * A[2, 2]
    c02 = A[1, 0] * A[2, 1] - A[1, 1] * A[2, 0]
    det = A[0, 0] * c00 + A[0, 1] * c01 + A[0, 2] * c02
    adj = b.matrix(
        [
            [c00, A[0, 2] * A[2, 1] - A[0, 1] * A[2, 2], A[0, 1] * A[1, 2] - A[0, 2] * A[1, 1]],
            [c01, A[0, 0] * A[2, 2] - A[0, 2] * A[2, 0], A[0, 2] * A[1, 0] - A[0, 0] * A[1, 2]],
            [c02, A[0, 1] * A[2, 0] - A[0, 0] * A[2, 1], A[0, 0] * A[1, 1] - A[0, 1] * A[1, 0]],
        ]
    )
    return adj / det
