"""MSS's estimators under MSS's names, arguments and return values (``GNC/``).

Where MSS keeps persistent variables, the function takes MSS's arguments, then ``state=None``
(MSS's ``clear``), and returns MSS's outputs followed by the new ``state``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from rbk_sym.marine.kinematics import Rquat, ssa
from rbk_sym.rigid.skew import S

__all__ = ["EKF5State", "EKF_5states", "INSNoise", "expm_taylor", "gravity", "ins_mekf", "ssa"]

#: WGS-84: semi-major axis (m) and flattening
WGS84_A, WGS84_F = 6378137.0, 1 / 298.257223563


@dataclass(frozen=True)
class EKF5State:
    """What ``EKF_5states.m`` keeps persistent.

    The prediction, its covariance and the count of steps to the next position measurement.
    """

    x_prd: np.ndarray
    P_prd: np.ndarray
    count: int


def EKF_5states(
    position1: float,
    position2: float,
    h: float,
    Z: int,
    frame: str,
    Qd: ArrayLike,
    Rd: ArrayLike,
    alpha_1: float | None = None,
    alpha_2: float | None = None,
    x_prd_init: ArrayLike | None = None,
    state: EKF5State | None = None,
) -> tuple[np.ndarray, EKF5State]:
    """MSS ``EKF_5states``: SOG, COG and course rate from GNSS positions (Fossen and Fossen 2021).

    ``x = [x^n, y^n, U, chi, omega_chi]`` (``frame = "NED"``: m, m, m/s, rad, rad/s) or
    ``[mu, l, U, chi, omega_chi]`` (``"LL"``: latitude and longitude in rad, WGS-84); the
    discrete model ``x[k+1] = x[k] + h f(x[k])`` with Singer constants ``alpha_1`` (speed,
    default 0.01) and ``alpha_2`` (course rate, default 0.1), a position measurement every
    ``Z`` steps of ``h`` (s), ``Qd`` (2 x 2) the speed and course-rate process covariance, ``Rd``
    (2 x 2) the position measurement covariance. Returns MSS's ``x_hat`` (the corrected state at
    this step) and the state for the next call; ``state=None`` starts anew (MSS's ``clear``),
    from ``x_prd_init`` or ``[position1, position2, 0, 0, 0]``, with ``P = I``.
    """
    if frame not in ("NED", "LL"):
        raise ValueError(f"frame: must be 'NED' or 'LL' (got {frame!r})")
    if isinstance(Z, bool) or int(Z) != Z or Z < 1:
        raise ValueError(f"Z: must be a positive integer (got {Z!r})")
    if not (h > 0 and math.isfinite(h)):
        raise ValueError(f"h: must be a finite sampling time > 0 s (got {h!r})")
    Qd_a, Rd_a = np.asarray(Qd, dtype=float), np.asarray(Rd, dtype=float)
    if Qd_a.shape != (2, 2) or Rd_a.shape != (2, 2):
        raise ValueError("Qd, Rd: must be 2 x 2 covariance matrices")
    if (alpha_1 is None) != (alpha_2 is None):
        raise ValueError("alpha_1, alpha_2: give both or neither (MSS's defaults 0.01, 0.1)")
    a1 = 0.01 if alpha_1 is None else float(alpha_1)
    a2 = 0.1 if alpha_2 is None else float(alpha_2)
    I5 = np.eye(5)
    if state is None:
        x0 = (np.array([position1, position2, 0.0, 0.0, 0.0]) if x_prd_init is None
              else np.asarray(x_prd_init, dtype=float).ravel())  # fmt: skip
        if x0.shape != (5,):
            raise ValueError("x_prd_init: must have 5 elements")
        state = EKF5State(x0, I5, 1)
    x_prd, P_prd, count = state.x_prd, state.P_prd, state.count
    Cd = np.array([[1.0, 0, 0, 0, 0], [0, 1.0, 0, 0, 0]])
    Ed = h * np.array([[0.0, 0], [0, 0], [1, 0], [0, 0], [0, 1]])
    if count == 1:  # a position measurement: correct
        y = np.array([position1, position2], dtype=float)
        K = np.linalg.solve((Cd @ P_prd @ Cd.T + Rd_a).T, (P_prd @ Cd.T).T).T
        IKC = I5 - K @ Cd
        P_hat = IKC @ P_prd @ IKC.T + K @ Rd_a @ K.T
        eps = y - Cd @ x_prd
        if frame == "LL":
            eps = ssa(eps)
        x_hat = x_prd + K @ eps
        count = int(Z)
    else:
        x_hat, P_hat = x_prd, P_prd
        count -= 1
    U, chi, w = x_hat[2], x_hat[3], x_hat[4]
    c, s = math.cos(chi), math.sin(chi)
    if frame == "NED":
        f = np.array([U * c, U * s, -a1 * U, w, -a2 * w])
        A = np.array([[0, 0, c, -U * s, 0], [0, 0, s, U * c, 0], [0, 0, -a1, 0, 0],
                      [0, 0, 0, 0, 1], [0, 0, 0, 0, -a2]], dtype=float)  # fmt: skip
    else:
        e2 = 2 * WGS84_F - WGS84_F**2
        mu = x_hat[0]
        Rn = WGS84_A / math.sqrt(1 - e2 * math.sin(mu) ** 2)
        Rm = Rn * ((1 - e2) / (1 - e2 * math.sin(mu) ** 2))
        cm = math.cos(mu)
        f = np.array([U * c / Rm, U * s / (Rn * cm), -a1 * U, w, -a2 * w])
        A = np.array([[0, 0, c / Rm, -U * s / Rm, 0],
                      [math.tan(mu) / (Rn * cm) * U * s, 0, s / (Rn * cm), U * c / (Rn * cm), 0],
                      [0, 0, -a1, 0, 0], [0, 0, 0, 0, 1], [0, 0, 0, 0, -a2]],
                     dtype=float)  # fmt: skip
    Ad = I5 + h * A
    return x_hat, EKF5State(x_hat + h * f, Ad @ P_hat @ Ad.T + Ed @ Qd_a @ Ed.T, count)


def gravity(mu: float) -> float:
    """MSS ``gravity``: the WGS-84 gravity (m/s^2) at latitude ``mu`` (rad)."""
    s2 = math.sin(mu) ** 2
    return 9.7803253359 * (1 + 0.001931850400 * s2) / math.sqrt(1 - 0.006694384442 * s2)


def _quatprod(q1: np.ndarray, q2: np.ndarray) -> np.ndarray:
    e1, v1, e2, v2 = q1[0], q1[1:4], q2[0], q2[1:4]
    return np.r_[e1 * e2 - v1 @ v2, e2 * v1 + e1 * v2 + np.cross(v1, v2)]


def expm_taylor(A: ArrayLike) -> np.ndarray:
    """MSS ``expm_taylor``: ``I + A + A^2/2! + ...`` until a term's inf-norm is at most 1e-6."""
    A = np.asarray(A, dtype=float)
    E, term, k = np.eye(A.shape[0]), np.eye(A.shape[0]), 1
    while np.abs(term).sum(axis=1).max() > 1e-6:
        term = np.linalg.matrix_power(A, k) / math.factorial(k)
        E = E + term
        k += 1
    return E


@dataclass(kw_only=True, frozen=True)
class INSNoise:
    """MSS ``ins_mekf``'s ``Rd`` structure: the aiding measurements' covariances and flags.

    ``position``, ``velocity``, ``magnetometer``, ``gravityRefVector`` (3 x 3 each),
    ``pseduoMeasSeaLevel`` (MSS's spelling: the sea-level pseudo-measurement's variance),
    ``applicationFlag`` (gravity aiding, small roll and pitch only), ``pseudoFlag`` (the 17th
    state, the integral of the depth, measured as 0).
    """

    position: np.ndarray
    velocity: np.ndarray
    magnetometer: np.ndarray
    gravityRefVector: np.ndarray
    pseduoMeasSeaLevel: float = 0.0
    applicationFlag: bool = False
    pseudoFlag: bool = False


def ins_mekf(
    x_ins: ArrayLike,
    P_prd: ArrayLike,
    mu: float,
    h: float,
    Qd: ArrayLike,
    Rd: INSNoise,
    imu_meas: ArrayLike,
    m_ref: ArrayLike,
    y_pos: ArrayLike | None = None,
    y_vel: ArrayLike | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """MSS ``ins_mekf``: one step of the aided INS's error-state Kalman filter (MEKF).

    ``x_ins = [p (3, m, NED), v (3, m/s), b_acc (3), q (4, unit quaternion {b} to {n}),
    b_ars (3)]`` (and the integral of the depth with ``Rd.pseudoFlag``), ``P_prd`` (15 x 15,
    16 x 16) the predicted error covariance, ``mu`` the latitude (rad), ``h`` the IMU's
    sampling time (s), ``Qd`` (12 x 12, 13 x 13) the process noise, ``imu_meas = [f, w, m]``
    (specific force m/s^2, angular rate rad/s, magnetic field; 6 entries: no magnetometer),
    ``m_ref`` the magnetic field in {n}; ``y_pos`` (m) and ``y_vel`` (m/s) the aiding when it
    comes. Returns MSS's ``[x_ins, P_prd]`` at the next step (Fossen 2021, Ch. 14). No
    persistent state: the caller carries both, as in MSS.
    """
    x = np.asarray(x_ins, dtype=float).ravel()
    P_prd = np.asarray(P_prd, dtype=float)
    Qd = np.asarray(Qd, dtype=float)
    imu = np.asarray(imu_meas, dtype=float).ravel()
    m_ref = np.asarray(m_ref, dtype=float).ravel()
    ps = bool(Rd.pseudoFlag)
    n_x, n_e = (17, 16) if ps else (16, 15)
    if x.size != n_x or P_prd.shape != (n_e, n_e) or Qd.shape != (n_e - 3, n_e - 3):
        raise ValueError(f"x_ins, P_prd, Qd: must be {n_x}, {n_e} x {n_e} and "
                         f"{n_e - 3} x {n_e - 3} (pseudoFlag {ps})")  # fmt: skip
    if imu.size not in (6, 9):
        raise ValueError("imu_meas: must be [f, w] (6) or [f, w, m] (9)")
    if y_vel is not None and y_pos is None:
        raise ValueError("y_vel: needs y_pos (MSS's argument order)")
    T_acc = T_ars = 500.0
    p, v, b_acc, q, b_ars = x[0:3], x[3:6], x[6:9], x[9:13], x[13:16]
    zn_int = x[16] if ps else 0.0
    g_n = np.array([0.0, 0.0, gravity(mu)])
    Rq = Rquat(q)
    f_imu, w_imu = imu[0:3], imu[3:6]
    f_ins, w_ins = f_imu - b_acc, w_imu - b_ars
    O3, I3 = np.zeros((3, 3)), np.eye(3)
    A = np.block([[O3, I3, O3, O3, O3], [O3, O3, -Rq, -Rq @ S(f_ins), O3],
                  [O3, O3, -I3 / T_acc, O3, O3], [O3, O3, O3, -S(w_ins), -I3],
                  [O3, O3, O3, O3, -I3 / T_ars]])  # fmt: skip
    if ps:
        A = np.block([[A, np.zeros((15, 1))], [np.zeros((1, 16))]])
    Ad = expm_taylor(A * h)
    Cd, delta_y, R = _ins_aiding(Rd, Rq, p, v, zn_int, imu, m_ref, y_pos, y_vel)
    Ed = h * np.block([[O3, O3, O3, O3], [-Rq, O3, O3, O3], [O3, I3, O3, O3],
                       [O3, O3, -I3, O3], [O3, O3, O3, I3]])  # fmt: skip
    if ps:
        Ed = np.block([[Ed, np.zeros((15, 1))], [np.zeros((1, 12)), np.ones((1, 1))]])
    if y_pos is None:  # no aiding: MSS's nargin == 8
        P_hat = P_prd
    else:
        K = P_prd @ Cd.T @ np.linalg.inv(Cd @ P_prd @ Cd.T + R)
        IKC = np.eye(n_e) - K @ Cd
        dx = K @ delta_y
        P_hat = IKC @ P_prd @ IKC.T + K @ R @ K.T
        da = dx[9:12]
        dq = np.r_[2.0, da] / math.sqrt(4 + da @ da)
        p, v = p + dx[0:3], v + dx[3:6]
        b_acc, b_ars = b_acc + dx[6:9], b_ars + dx[12:15]
        if ps:
            zn_int = zn_int + dx[15]
        q = _quatprod(q, dq)
        q = q / np.linalg.norm(q)
    P_next = Ad @ P_hat @ Ad.T + Ed @ Qd @ Ed.T
    p, v, q = _ins_propagate(p, v, q, Rq @ f_ins + g_n, w_ins, h)
    out = np.r_[p, v, b_acc, q, b_ars]
    return (np.r_[out, zn_int] if ps else out), P_next


def _ins_propagate(
    p: np.ndarray, v: np.ndarray, q: np.ndarray, a_ins: np.ndarray, w_ins: np.ndarray, h: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``ins_mekf``'s INS propagation over ``h``.

    Exact for ``p``, ``v`` at the acceleration ``a_ins`` (in {n}), the exponential map for
    ``q`` at the rate ``w_ins``.
    """
    p = p + h * v + h**2 / 2 * a_ins
    v = v + h * a_ins
    # expm(Tw h), Tw = Tquat(w) = 0.5 [[0, -w^T], [w, -S(w)]]: Tw^2 = -(|w|/2)^2 I, so the
    # exponential is cos(a) I + sin(a) / (|w| / 2) Tw with a = |w| h / 2 (MSS takes expm)
    Tw = 0.5 * np.block([[np.zeros((1, 1)), -w_ins[None, :]], [w_ins[:, None], -S(w_ins)]])
    half = 0.5 * float(np.linalg.norm(w_ins))
    a = half * h
    E = math.cos(a) * np.eye(4) + (math.sin(a) / half if half > 0 else h) * Tw
    q = E @ q
    q = q / np.linalg.norm(q)
    return p, v, q


def _ins_aiding(
    Rd: INSNoise, Rq: np.ndarray, p: np.ndarray, v: np.ndarray, zn_int: float, imu: np.ndarray,
    m_ref: np.ndarray, y_pos: ArrayLike | None, y_vel: ArrayLike | None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # fmt: skip
    """``ins_mekf``'s ``(Cd, delta_y, Rd.mtrx)``: the aiding that applies.

    Position, velocity, magnetometer, gravity and sea level, in MSS's order.
    """
    O3, I3 = np.zeros((3, 3)), np.eye(3)
    f_imu = imu[0:3]
    ps = bool(Rd.pseudoFlag)
    rows: list[np.ndarray] = []
    dy: list[np.ndarray] = []
    Rs: list[np.ndarray] = []
    if y_pos is not None:
        rows.append(np.hstack([I3, O3, O3, O3, O3]))
        dy.append(np.asarray(y_pos, dtype=float).ravel() - p)
        Rs.append(np.asarray(Rd.position, dtype=float))
    if y_vel is not None:
        rows.append(np.hstack([O3, I3, O3, O3, O3]))
        dy.append(np.asarray(y_vel, dtype=float).ravel() - v)
        Rs.append(np.asarray(Rd.velocity, dtype=float))
    if imu.size == 9:
        m_imu = imu[6:9]
        v02 = m_ref / np.linalg.norm(m_ref)
        rows.append(np.hstack([O3, O3, O3, S(Rq.T @ v02), O3]))
        dy.append(m_imu / np.linalg.norm(m_imu) - Rq.T @ v02)
        Rs.append(np.asarray(Rd.magnetometer, dtype=float))
    if Rd.applicationFlag:
        v01 = np.array([0.0, 0.0, -1.0])
        nf = np.linalg.norm(f_imu)
        v1 = v01 if nf < 1e-6 else f_imu / nf
        rows.append(np.hstack([O3, O3, O3, S(Rq.T @ v01), O3]))
        dy.append(v1 - Rq.T @ v01)
        Rs.append(np.asarray(Rd.gravityRefVector, dtype=float))
    Cd = np.vstack(rows) if rows else np.zeros((0, 15))
    if ps:
        Cd = np.block([[Cd, np.zeros((Cd.shape[0], 1))], [np.zeros((1, 15)), np.ones((1, 1))]])
        dy.append(np.array([-zn_int]))
        Rs.append(np.array([[float(Rd.pseduoMeasSeaLevel)]]))
    R = _blkdiag(Rs)
    delta_y = np.concatenate(dy) if dy else np.zeros(0)
    return Cd, delta_y, R


def _blkdiag(blocks: list[np.ndarray]) -> np.ndarray:
    n = sum(b.shape[0] for b in blocks)
    out = np.zeros((n, n))
    i = 0
    for b in blocks:
        k = b.shape[0]
        out[i : i + k, i : i + k] = b
        i += k
    return out
