"""Names and orderings of the documented contract, kept once for every consumer.

Frames and units (Fossen 2021, Chapter 3): ``eta = [x, y, z, phi, theta, psi]`` in {n} (NED;
m, rad, zyx Euler angles), ``nu = [u, v, w, p, q, r]`` in {b} (m/s, rad/s),
``tau = [X, Y, Z, K, M, N]`` in {b} (N, N m); the state is ``x = [eta; nu]``.
``p = [m, xg, yg, zg, Ix, Iy, Iz, Ixy, Ixz, Iyz]``: mass (kg), ``r_bg`` = CG relative to the
CO (m), inertia about the **CG** (kg m^2) with the book's sign convention.
"""

from __future__ import annotations

from typing import Literal

__all__ = [
    "CHAPTER_NU",
    "CHAPTER_U",
    "DESCRIPTIONS",
    "DOF_SETS",
    "ETA_BOUNDS",
    "ETA_NAMES",
    "ETA_UNITS",
    "NU_BOUNDS",
    "NU_DOT_BOUNDS",
    "NU_NAMES",
    "NU_UNITS",
    "P_NAMES",
    "P_SYMBOLS",
    "P_UNITS",
    "QUAT_NAMES",
    "TAU_BOUNDS",
    "TAU_NAMES",
    "TAU_UNITS",
    "T_BOUND",
    "Attitude",
    "Dofs",
    "Real",
    "SymbolicKind",
]

#: Pose in {n}: position (m) and zyx Euler angles (rad).
ETA_NAMES: tuple[str, ...] = ("x", "y", "z", "phi", "theta", "psi")
ETA_UNITS: tuple[str, ...] = ("m", "m", "m", "rad", "rad", "rad")
#: Generalized velocity in {b}: linear (m/s), then angular (rad/s).
NU_NAMES: tuple[str, ...] = ("u", "v", "w", "p", "q", "r")
NU_UNITS: tuple[str, ...] = ("m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s")
#: Generalized force in {b}: forces (N), then moments (N m).
TAU_NAMES: tuple[str, ...] = ("X", "Y", "Z", "K", "M", "N")
TAU_UNITS: tuple[str, ...] = ("N", "N", "N", "N m", "N m", "N m")
#: |value| bounds of eta, nu and tau, of time ``t`` (s) and of the accelerations ``nu_dot``:
#: far beyond any craft (a ship's thrust is ~1e7 N), near enough to stay within double
#: precision. The logs a fit reads and the emitted C's arguments are checked against them.
ETA_BOUNDS: tuple[float, ...] = (1e7, 1e7, 1e7, 1e6, 1e6, 1e6)
NU_BOUNDS: tuple[float, ...] = (1e3,) * 6
TAU_BOUNDS: tuple[float, ...] = (1e12, 1e12, 1e12, 1e14, 1e14, 1e14)
NU_DOT_BOUNDS: tuple[float, ...] = (1e4,) * 6
#: A time within 30 years
T_BOUND = 1e9
#: Pose with a unit quaternion ``q = [eta_q, eps1, eps2, eps3]`` (Section 2.2.2).
QUAT_NAMES: tuple[str, ...] = ("x", "y", "z", "eta_q", "eps1", "eps2", "eps3")

#: What each entry of eta, nu and tau is (for exported models: FMU variables, help texts).
DESCRIPTIONS: dict[str, str] = {
    "x": "North position of the CO in {n}", "y": "East position", "z": "Down position (depth)",
    "phi": "roll angle (zyx Euler)", "theta": "pitch angle", "psi": "yaw angle (heading)",
    "u": "surge velocity in {b}", "v": "sway velocity", "w": "heave velocity",
    "p": "roll rate", "q": "pitch rate", "r": "yaw rate",
    "X": "surge force in {b}", "Y": "sway force", "Z": "heave force",
    "K": "roll moment", "M": "pitch moment", "N": "yaw moment",
}  # fmt: skip

#: Names of the entries of ``p``, in order.
P_NAMES: tuple[str, ...] = ("m", "xg", "yg", "zg", "Ix", "Iy", "Iz", "Ixy", "Ixz", "Iyz")
#: The book's symbols for the entries of ``p`` (SymPy and LaTeX names).
P_SYMBOLS: tuple[str, ...] = (
    "m", "x_g", "y_g", "z_g", "I_x", "I_y", "I_z", "I_xy", "I_xz", "I_yz",
)  # fmt: skip
P_UNITS: tuple[str, ...] = ("kg", "m", "m", "m", *(("kg m^2",) * 6))

#: The model's degrees of freedom: all six, surge-sway-roll-yaw, or the horizontal plane
Dofs = Literal["6dof", "4dof", "3dof"]
#: How the state holds the attitude: zyx Euler angles, or a unit quaternion
Attitude = Literal["euler", "quaternion"]
#: The CasADi symbol class a model is built in
SymbolicKind = Literal["SX", "MX"]
#: The arithmetic of emitted C
Real = Literal["double", "float"]

#: Reduced models: (eta indices in ``ETA_NAMES``, nu indices in ``NU_NAMES``).
DOF_SETS: dict[Dofs, tuple[tuple[int, ...], tuple[int, ...]]] = {
    "6dof": ((0, 1, 2, 3, 4, 5), (0, 1, 2, 3, 4, 5)),
    "4dof": ((0, 1, 3, 5), (0, 1, 3, 5)),
    "3dof": ((0, 1, 5), (0, 1, 5)),
}

#: The chapter's MATLAB example velocity ``nu`` and forward speed ``U`` (m/s).
CHAPTER_NU: tuple[float, ...] = (8.0, 0.5, 0.1, 0.2, -0.3, 0.2)
CHAPTER_U = 1.0
