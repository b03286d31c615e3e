"""Drag-coefficient curves of the cross-flow principle, and linear interpolation in any backend.

- :data:`HOERNER`: the 2-D cross-flow drag coefficient of a ship section against ``B / 2T``
  (Hoerner 1965, *Fluid-Dynamic Drag*; Fossen 2021, Figure 6.6);
- :data:`CYLINDER_CD`: the drag coefficient of a circular cylinder in cross flow against the
  Reynolds number ``Re = U L / nu`` (``nu = 1e-6 m^2/s``), and :data:`KAPPA_SUBCRITICAL`,
  :data:`KAPPA_SUPERCRITICAL`: the factor of a cylinder of finite ``L / D`` (Hoerner 1965),
  sub- and supercritical (``Re`` below and above ``2e5``).

The points are the ones MSS digitized (``HYDRO/Hoerner.m``, ``HYDRO/cylinderDrag.m``,
github.com/cybergalactic/MSS; MIT License, Copyright (c) 2004 Thor I. Fossen), so the curves
here are MSS's to the last digit. Beyond a table's ends the end value holds, as in MSS.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from rbk_sym.backend import Backend, Expr

__all__ = [
    "CYLINDER_CD",
    "HOERNER",
    "KAPPA_SUBCRITICAL",
    "KAPPA_SUPERCRITICAL",
    "RE_CRITICAL",
    "cylinder_cd",
    "hoerner",
    "interp1",
    "kappa",
]

#: ``(B / 2T, C_d)``
HOERNER = (
    (0.0108623, 1.96608), (0.176606, 1.96573), (0.353025, 1.89756), (0.451863, 1.78718),
    (0.472838, 1.58374), (0.492877, 1.27862), (0.493252, 1.21082), (0.558473, 1.08356),
    (0.646401, 0.998631), (0.833589, 0.87959), (0.988002, 0.828415), (1.30807, 0.759941),
    (1.63918, 0.691442), (1.85998, 0.657076), (2.31288, 0.630693), (2.59998, 0.596186),
    (3.00877, 0.586846), (3.45075, 0.585909), (3.7379, 0.559877), (4.00309, 0.559315),
)  # fmt: skip

#: ``(Re, C_d)`` of an infinite circular cylinder
CYLINDER_CD = (
    (10211.0405297256, 1.20769), (15543.5423211490, 1.20369), (24434.8681540938, 1.20823),
    (35719.8807222993, 1.21060), (60880.7508493947, 1.21093), (86174.7436190610, 1.20901),
    (118086.431856986, 1.21134), (149262.255516420, 1.21148), (214708.876786124, 1.21171),
    (230940.445891927, 1.20109), (271581.385758833, 1.16918), (297098.185911873, 1.11163),
    (325252.018159382, 1.00926), (361942.848517458, 0.89411), (409798.156149477, 0.70855),
    (475302.392082697, 0.53155), (524734.960427919, 0.40785), (578921.928291835, 0.32683),
    (638292.879987135, 0.28422), (744046.366191920, 0.29711), (853237.628592033, 0.32280),
    (1068685.70450627, 0.38909), (1393381.37138896, 0.47033), (1831850.38455424, 0.53878),
    (2258395.50114555, 0.58372), (2899011.91287642, 0.62868), (3663279.03082383, 0.64803),
    (4937305.49552761, 0.67808),
)  # fmt: skip

#: ``(L / D, kappa)`` for ``Re < 2e5``
KAPPA_SUBCRITICAL = ((2, 0.58), (5, 0.62), (10, 0.68), (20, 0.74), (40, 0.82), (50, 0.87),
                     (100, 0.98))  # fmt: skip
#: ``(L / D, kappa)`` for ``Re >= 2e5``
KAPPA_SUPERCRITICAL = ((2, 0.80), (5, 0.80), (10, 0.82), (20, 0.90), (40, 0.98), (50, 0.99),
                       (100, 1.00))  # fmt: skip
#: The Reynolds number where the finite-length factor switches
RE_CRITICAL = 2e5
#: Kinematic viscosity of water (m^2/s) in ``Re = U L / nu``, as MSS takes it
NU_WATER = 1e-6


def _table(points: Sequence[tuple[float, float]]) -> tuple[np.ndarray, np.ndarray]:
    a = np.asarray(points, dtype=float)
    return a[:, 0], a[:, 1]


def interp1(b: Backend, x: Expr, points: Sequence[tuple[float, float]]) -> Expr:
    """Piecewise-linear ``y(x)`` through ``points`` (increasing ``x``), constant beyond the ends.

    Written as ``y_0 + sum_i s_i (clip(x, x_i, x_i+1) - x_i)``, with the slopes ``s_i``: one
    expression in every backend, whose derivative is the slope of the segment ``x`` is in.
    """
    xs, ys = _table(points)
    out: Expr = float(ys[0])
    for i in range(len(xs) - 1):
        s = (ys[i + 1] - ys[i]) / (xs[i + 1] - xs[i])
        if s != 0:
            out = out + float(s) * (b.fmin(b.fmax(x, float(xs[i])), float(xs[i + 1])) - xs[i])
    return out


def hoerner(B: float, T: float) -> float:
    """Hoerner's 2-D cross-flow drag coefficient of a section of beam ``B`` and draft ``T`` (m)."""
    xs, ys = _table(HOERNER)
    return float(np.interp(B / (2 * T), xs, ys))


def kappa(length_over_diameter: float) -> tuple[float, float]:
    """The finite-length factors of a cylinder ``(subcritical, supercritical)`` at ``L / D``."""
    out = []
    for table in (KAPPA_SUBCRITICAL, KAPPA_SUPERCRITICAL):
        xs, ys = _table(table)
        out.append(float(np.interp(length_over_diameter, xs, ys)))
    return out[0], out[1]


def cylinder_cd(b: Backend, U_cf: Expr, length: float, diameter: float) -> Expr:
    """The 2-D drag coefficient of a cylinder hull at the cross-flow speed ``U_cf`` (m/s).

    ``C_d(Re) kappa(L / D, Re)`` with ``Re = U_cf L / nu``, MSS ``cylinderDrag.m``'s model
    (its Reynolds number is the hull's length, not its diameter). ``kappa`` jumps at
    ``Re = 2e5``: the coefficient is discontinuous there, as MSS's.
    """
    Re = U_cf * (length / NU_WATER)
    k_sub, k_sup = kappa(length / diameter)
    return interp1(b, Re, CYLINDER_CD) * b.if_positive(RE_CRITICAL - Re, k_sub, k_sup)
