"""Kinematics ``eta_dot = J(eta) nu`` (Fossen 2021, Chapter 2): Euler angles and unit quaternions.

Euler angles (zyx convention): ``eta = [x, y, z, phi, theta, psi]`` (m, rad) in {n} (NED),
``J(eta) = blkdiag(Rzyx(phi, theta, psi), Tzyx(phi, theta))``; ``Tzyx`` is singular at
``theta = +-90 deg``. Unit quaternion: ``eta = [x, y, z, eta_q, eps1, eps2, eps3]``,
``p_dot = R(q) nu1`` and ``q_dot = T(q) nu2`` with ``T(q) = 1/2 [-eps^T; eta_q I3 + S(eps)]``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from rbk_sym.backend import Backend, Expr, backend_for
from rbk_sym.rigid.skew import S

__all__ = [
    "J_euler",
    "J_quat",
    "Rquat",
    "Rzyx",
    "Tquat",
    "Tzyx",
    "Tzyx_inv",
    "check_euler_regular",
    "euler_from_R",
    "euler_to_quat",
    "ssa",
]

#: |cos(theta)| below this is treated as the Euler-angle singularity.
SINGULAR_COS = 1e-9


def Rzyx(phi: Expr, theta: Expr, psi: Expr) -> Expr:
    """Rotation matrix from {b} to {n}, ``R = Rz(psi) Ry(theta) Rx(phi)`` (2.18)."""
    b = backend_for(phi, theta, psi)
    cf, sf_ = b.cos(phi), b.sin(phi)
    ct, st = b.cos(theta), b.sin(theta)
    cp, sp_ = b.cos(psi), b.sin(psi)
    return b.matrix(
        [
            [cp * ct, -sp_ * cf + cp * st * sf_, sp_ * sf_ + cp * cf * st],
            [sp_ * ct, cp * cf + sf_ * st * sp_, -cp * sf_ + st * sp_ * cf],
            [-st, ct * sf_, ct * cf],
        ]
    )


def check_euler_regular(theta: Expr) -> None:
    """Raise ``ValueError`` when a numeric ``theta`` is at the +-90 deg singularity of ``Tzyx``."""
    b = backend_for(theta)
    if b.numeric and abs(float(b.cos(theta))) < SINGULAR_COS:
        raise ValueError(
            f"Tzyx: singular at theta = {float(theta):.6g} rad (+-90 deg, cos(theta) = 0); "
            "use the quaternion model (attitude = 'quaternion') for all-attitude motion"
        )


def Tzyx(phi: Expr, theta: Expr) -> Expr:
    """Euler-angle rates ``[phi, theta, psi]_dot = T(phi, theta) [p, q, r]`` (2.41)."""
    check_euler_regular(theta)
    b = backend_for(phi, theta)
    cf, sf_ = b.cos(phi), b.sin(phi)
    ct, st = b.cos(theta), b.sin(theta)
    return b.matrix([[1, sf_ * st / ct, cf * st / ct], [0, cf, -sf_], [0, sf_ / ct, cf / ct]])


def J_euler(eta: Expr, R: Expr | None = None) -> Expr:
    """``J(eta) = blkdiag(Rzyx, Tzyx)`` (Fossen 2021, Ch. 2), ``eta = [x, y, z, phi, theta, psi]``.

    ``R``: ``Rzyx`` of these angles when the caller has it already (it is not formed twice).
    """
    b = backend_for(eta)
    e = b.as_vector(eta, 6)
    Z = b.zeros(3, 3)
    R = Rzyx(e[3], e[4], e[5]) if R is None else R
    return b.block([[R, Z], [Z, Tzyx(e[3], e[4])]])


def Rquat(q: Expr) -> Expr:
    """``R(q) = I3 + 2 eta S(eps) + 2 S(eps)^2`` for a unit quaternion ``q = [eta, eps]`` (2.72)."""
    b = backend_for(q)
    q = b.as_vector(q, 4)
    Se = S(b.segment(q, 1, 4))
    return b.eye(3) + 2 * q[0] * Se + 2 * Se @ Se


def Tzyx_inv(phi: Expr, theta: Expr) -> Expr:
    """``[p, q, r] = T^-1(phi, theta) [phi, theta, psi]_dot``, the inverse of (2.41).

    Regular at every attitude (only ``Tzyx`` itself is singular at ``theta = +-90 deg``).
    """
    b = backend_for(phi, theta)
    cf, sf_ = b.cos(phi), b.sin(phi)
    ct, st = b.cos(theta), b.sin(theta)
    return b.matrix([[1, 0, -st], [0, cf, ct * sf_], [0, -sf_, ct * cf]])


def Tquat(q: Expr) -> Expr:
    """``q_dot = T(q) nu2``, ``T(q) = 1/2 [-eps^T; eta I3 + S(eps)]`` (2.78), 4x3."""
    b = backend_for(q)
    q = b.as_vector(q, 4)
    eps = b.segment(q, 1, 4)
    lower = q[0] * b.eye(3) + S(eps)
    return b.block([[-b.row(eps)], [lower]]) / 2


def J_quat(eta7: Expr, R: Expr | None = None) -> Expr:
    """``J(q) = blkdiag(R(q), T(q))`` (7x6, Ch. 2) for ``eta = [x, y, z, eta_q, eps1, eps2, eps3]``.

    ``R``: ``Rquat`` of this quaternion when the caller has it already.
    """
    b = backend_for(eta7)
    e = b.as_vector(eta7, 7)
    q = b.segment(e, 3, 7)
    R = Rquat(q) if R is None else R
    return b.block([[R, b.zeros(3, 3)], [b.zeros(4, 3), Tquat(q)]])


def euler_from_R(R: Expr) -> tuple[Expr, Expr, Expr]:
    """Zyx Euler angles ``(phi, theta, psi)`` of a rotation matrix (inverse of :func:`Rzyx`)."""
    b = backend_for(R)
    return b.atan2(R[2, 1], R[2, 2]), -b.asin(R[2, 0]), b.atan2(R[1, 0], R[0, 0])


def euler_to_quat(b: Backend, phi: Expr, theta: Expr, psi: Expr) -> Expr:
    """Unit quaternion of the zyx Euler angles."""
    c1, s1 = b.cos(phi / 2), b.sin(phi / 2)
    c2, s2 = b.cos(theta / 2), b.sin(theta / 2)
    c3, s3 = b.cos(psi / 2), b.sin(psi / 2)
    return b.vector(
        [
            c1 * c2 * c3 + s1 * s2 * s3,
            s1 * c2 * c3 - c1 * s2 * s3,
            c1 * s2 * c3 + s1 * c2 * s3,
            c1 * c2 * s3 - s1 * s2 * c3,
        ]
    )


def ssa(angle: Any) -> Any:
    """MSS ``ssa``: the smallest signed angle equal to ``angle`` (mod 2 pi), in [-pi, pi) rad.

    Numbers or numpy arrays (element-wise).
    """
    return np.mod(np.asarray(angle, dtype=float) + np.pi, 2 * np.pi) - np.pi
