"""Linearized rigid-body model about ``nu_0 = [U, 0, 0, 0, 0, 0]`` (Section 3.3, (3.67)).

``M_RB nu_dot + C*_RB nu = tau_RB`` with ``C*_RB = M_RB L U``; state ``nu`` and input ``tau``
in the orders ``[u, v, w, p, q, r]`` and ``[X, Y, Z, K, M, N]``; ``U`` in m/s.
"""

from __future__ import annotations

import numpy as np

from rbk_sym.backend import Backend, Expr, backend_for
from rbk_sym.rigid.mass import M_RB, M_RB_inv

__all__ = ["C_RB_lin", "L_matrix", "expm", "linss", "zoh"]


def L_matrix(b: Backend) -> Expr:
    """The selection matrix ``L`` of (3.67): ``L[1, 5] = 1``, ``L[2, 4] = -1``, else 0."""
    rows = [[0] * 6 for _ in range(6)]
    rows[1][5] = 1
    rows[2][4] = -1
    return b.matrix(rows)


def C_RB_lin(m: Expr, r_bg: Expr, I_g: Expr, U: Expr) -> Expr:
    """``C*_RB = M_RB L U`` (3.67). Not skew-symmetric: linearization destroys Property 3.2."""
    b = backend_for(m, r_bg, I_g, U)
    return M_RB(m, r_bg, I_g) @ L_matrix(b) * U


def linss(m: Expr, r_bg: Expr, I_g: Expr, U: Expr) -> tuple[Expr, Expr]:
    """Continuous linear model ``nu_dot = A nu + B tau`` about ``nu_0 = [U, 0, 0, 0, 0, 0]``.

    ``A = -M_RB^-1 C*_RB`` and ``B = M_RB^-1`` (which makes ``A = -L U`` for the bare rigid body).
    """
    Minv = M_RB_inv(m, r_bg, I_g)
    return -Minv @ C_RB_lin(m, r_bg, I_g, U), Minv


def expm(Z: np.ndarray) -> np.ndarray:
    """Matrix exponential by scaling and squaring of a Taylor series (numpy, float64)."""
    Z = np.asarray(Z, dtype=float)
    norm = float(np.abs(Z).sum(axis=1).max()) if Z.size else 0.0
    s = max(0, int(np.ceil(np.log2(norm))) + 1) if norm > 0 else 0
    X = Z / 2.0**s
    E, term = np.eye(len(Z)), np.eye(len(Z))
    for k in range(1, 30):
        term = term @ X / k
        E = E + term
        if np.abs(term).max() <= 1e-18 * np.abs(E).max():
            break
    for _ in range(s):
        E = E @ E
    return E


def zoh(A: np.ndarray, B: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact zero-order hold: ``expm([[A, B], [0, 0]] dt) = [[A_d, B_d], [0, I]]``.

    ``ValueError`` naming ``dt`` when the discretized model does not fit in double precision.
    """
    n, m = B.shape
    Z = np.zeros((n + m, n + m))
    with np.errstate(all="ignore"):
        Z[:n, :n], Z[:n, n:] = A * dt, B * dt
    norm = float(np.abs(Z).sum(axis=1).max()) if Z.size else 0.0
    if not np.isfinite(norm) or norm > 2.0**1000:  # scaling by 2^-s itself would overflow
        raise ValueError(
            f"dt: {dt!r} s is too long for this model (|[A, B] dt| = {norm:.3g}; the "
            "zero-order hold would overflow)"
        )
    with np.errstate(all="ignore"):
        E = expm(Z)
    if not np.all(np.isfinite(E)):
        raise ValueError(f"dt: {dt!r} s is too long for this model (A_d, B_d overflow)")
    return E[:n, :n], E[:n, n:]
