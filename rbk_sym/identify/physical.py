"""Physically consistent inertial parameters, and parametrizations consistent by construction.

Two notions, for ``pi = [m, h, I_xx, I_yy, I_zz, I_xy, I_xz, I_yz]`` about the CO (see
:mod:`rbk_sym.rigid.regressor`):

- ``"triangle"`` (full physical consistency): the pseudo-inertia
  ``J = [[Sigma, h], [h^T, m]]`` with ``Sigma = 1/2 tr(I_b) I3 - I_b`` (the second moment of the
  mass distribution) is positive definite. This is the LMI of Wensing, Kim and Slotine (2017):
  ``m > 0``, ``I_g > 0`` and the strict triangle inequalities ``I_x + I_y > I_z`` (and cyclic).
  Parametrized by the log-Cholesky factor of ``J`` (Rucker and Wensing 2022).
- ``"positive"``: only ``m > 0`` and ``I_g > 0`` (the book's own example breaks the triangle
  inequality). Parametrized by ``log m``, ``h`` and the log-Cholesky factor of ``I_g``.

Both maps ``phi -> pi`` are smooth and onto their sets; ``phi`` is scaled by a reference mass
``m0`` (kg) and length ``L0`` (m) so that its entries are of order one.
"""

from __future__ import annotations

from typing import Any

import casadi as ca
import numpy as np

from rbk_sym.rigid.inertia import I_g_from_components
from rbk_sym.rigid.regressor import moments_from_pi, pi_from_moments
from rbk_sym.rigid.skew import S

#: A CasADi SX expression or a numpy array (the maps below take either).
Arr = Any

__all__ = [
    "CONSTRAINTS",
    "is_consistent",
    "phi_from_pi",
    "pi_from_phi",
    "project",
    "pseudo_inertia",
]

CONSTRAINTS = ("triangle", "positive")


def _pi_vector(m: Arr, h: Arr, I_o: Arr) -> Arr:
    out = pi_from_moments(m, h, I_o)
    return out if isinstance(out, ca.SX) else np.asarray(out, dtype=float)


def pseudo_inertia(pi: np.ndarray) -> np.ndarray:
    """``J = [[1/2 tr(I_b) I3 - I_b, h], [h^T, m]]`` (4x4, kg, kg m, kg m^2)."""
    m, h, I_o = (np.asarray(x, dtype=float) for x in moments_from_pi(np.asarray(pi, dtype=float)))
    J = np.zeros((4, 4))
    J[:3, :3] = 0.5 * np.trace(I_o) * np.eye(3) - I_o
    J[:3, 3] = J[3, :3] = h
    J[3, 3] = m
    return J


def _pi_from_J(J: np.ndarray) -> np.ndarray:
    Sig = J[:3, :3]
    return _pi_vector(J[3, 3], J[:3, 3], np.trace(Sig) * np.eye(3) - Sig)


def _I_g(pi: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    m, h, I_o = (np.asarray(x, dtype=float) for x in moments_from_pi(np.asarray(pi, dtype=float)))
    Sh = np.asarray(S(h), dtype=float)
    return float(m), h, I_o + Sh @ Sh / float(m) if m > 0 else I_o


def is_consistent(pi: np.ndarray, constraint: str = "triangle", rtol: float = 1e-12) -> bool:
    """Whether ``pi`` is strictly inside the set (eigenvalues above ``rtol`` times the largest)."""
    if constraint == "triangle":
        ev = np.linalg.eigvalsh(pseudo_inertia(pi))
        return bool(ev[0] > rtol * abs(ev[-1]))
    m, _, I_g = _I_g(pi)
    ev = np.linalg.eigvalsh(0.5 * (I_g + I_g.T))
    return bool(m > 0 and ev[0] > rtol * abs(ev[-1]))


def _upper_chol(A: np.ndarray) -> np.ndarray:
    """Upper-triangular ``U`` with ``A = U U^T`` (the Cholesky factor of the flipped matrix)."""
    F = np.eye(len(A))[::-1]
    return F @ np.linalg.cholesky(F @ A @ F) @ F


def _from_factor(U: Arr) -> Arr:
    return U @ U.T


def _factor(phi: Arr, n: int, k: int) -> tuple[Arr, int]:
    """Upper-triangular ``n x n`` factor from ``phi[k:]``: log diagonal, then the upper entries."""
    sx = isinstance(phi, ca.SX)
    exp = ca.exp if sx else np.exp
    rows = [[0 * phi[0]] * n for _ in range(n)]
    for i in range(n):
        rows[i][i] = exp(phi[k + i])
    k += n
    for i in range(n):
        for j in range(i + 1, n):
            rows[i][j] = phi[k]
            k += 1
    U = ca.vertcat(*[ca.horzcat(*r) for r in rows]) if sx else np.array(rows, dtype=float)
    return U, k


def _unfactor(U: np.ndarray) -> list[float]:
    n = len(U)
    return [float(np.log(U[i, i])) for i in range(n)] + [
        float(U[i, j]) for i in range(n) for j in range(i + 1, n)
    ]


def pi_from_phi(phi: Arr, constraint: str, m0: float, L0: float) -> Arr:
    """``pi`` of the scaled parameters ``phi`` (10): consistent for every ``phi``."""
    sx = isinstance(phi, ca.SX)
    if constraint == "triangle":
        U, _ = _factor(phi, 4, 0)
        Jh = _from_factor(U)
        d = np.diag([L0, L0, L0, 1.0])
        J = m0 * (ca.DM(d) @ Jh @ ca.DM(d) if sx else d @ Jh @ d)
        Sig = J[0:3, 0:3]
        tr = Sig[0, 0] + Sig[1, 1] + Sig[2, 2]
        eye = ca.DM.eye(3) if sx else np.eye(3)
        return _pi_vector(J[3, 3], J[0:3, 3], tr * eye - Sig)
    if constraint != "positive":
        raise ValueError(
            f"constraint: must be one of {', '.join(CONSTRAINTS)} (got {constraint!r})"
        )
    m = m0 * (ca.exp(phi[0]) if sx else np.exp(phi[0]))
    h = m0 * L0 * (phi[1:4] if sx else np.asarray(phi[1:4], dtype=float))
    U, _ = _factor(phi, 3, 4)
    I_g = m0 * L0**2 * _from_factor(U)
    Sh = S(h)
    return _pi_vector(m, h, I_g - Sh @ Sh / m)


def phi_from_pi(pi: np.ndarray, constraint: str, m0: float, L0: float) -> np.ndarray:
    """The inverse of :func:`pi_from_phi` for a consistent ``pi``."""
    if constraint == "triangle":
        d = np.diag([1 / L0, 1 / L0, 1 / L0, 1.0])
        return np.array(_unfactor(_upper_chol(d @ pseudo_inertia(pi) @ d / m0)))
    m, h, I_g = _I_g(pi)
    return np.array([np.log(m / m0), *(h / (m0 * L0)), *_unfactor(_upper_chol(I_g / (m0 * L0**2)))])


def project(pi: np.ndarray, constraint: str, floor: float = 1e-3) -> np.ndarray:
    """A consistent ``pi`` near ``pi``: eigenvalues clipped to ``floor`` times the largest."""
    if constraint == "triangle":
        w, V = np.linalg.eigh(pseudo_inertia(pi))
        w = np.maximum(w, floor * max(w[-1], 1e-300))
        return _pi_from_J(V @ np.diag(w) @ V.T)
    m, h, I_g = _I_g(pi)
    m = m if m > 0 else max(abs(m), 1e-300)
    w, V = np.linalg.eigh(0.5 * (I_g + I_g.T))
    w = np.maximum(w, floor * max(w[-1], 1e-300))
    I_g = V @ np.diag(w) @ V.T
    Sh = np.asarray(S(h), dtype=float)
    comps = [I_g[0, 0], I_g[1, 1], I_g[2, 2], -I_g[0, 1], -I_g[0, 2], -I_g[1, 2]]
    return _pi_vector(m, h, np.asarray(I_g_from_components(*comps), dtype=float) - Sh @ Sh / m)
