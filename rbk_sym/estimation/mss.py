"""MSS's estimators under MSS's names, arguments and return values (``GNC/``).

Where MSS keeps persistent variables, the function takes MSS's arguments, then ``state=None``
(MSS's ``clear``), and returns MSS's outputs followed by the new ``state``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["EKF5State", "EKF_5states", "ssa"]

#: WGS-84: semi-major axis (m) and flattening
WGS84_A, WGS84_F = 6378137.0, 1 / 298.257223563


def ssa(angle: ArrayLike) -> np.ndarray:
    """MSS ``ssa``: the smallest signed angle, in [-pi, pi) (rad)."""
    a = np.asarray(angle, dtype=float)
    return np.mod(a + math.pi, 2 * math.pi) - math.pi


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
