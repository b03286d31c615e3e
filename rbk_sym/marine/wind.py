"""Wind loads on merchant ships (Fossen 2021, Ch. 10.1), as MSS computes them.

MSS's names, arguments and return values (``LIBRARY/environment/``): :func:`isherwood72`
(Isherwood 1972) and :func:`blendermann94` (Blendermann 1994). The relative wind angle
``gamma_r`` (rad) is measured from the bow, ``V_r`` (m/s) is the relative wind speed; the loads
``tau_w = [X, Y, N]`` (N, N m) act in {b}. Air density 1.224 kg/m^3 (20 C), as MSS.
"""

from __future__ import annotations

import math
from typing import Any, Literal, get_args

import numpy as np

from rbk_sym.backend import Backend, Expr, backend_for

__all__ = [
    "BLENDERMANN_VESSELS",
    "GUST_SPECTRA",
    "RHO_AIR",
    "blendermann94",
    "blendermann_coefficients",
    "gust_components",
    "harris_spectrum",
    "isherwood72",
    "norsok_spectrum",
]

RHO_AIR = 1.224  # kg/m^3, air at 20 C (MSS)

#: Isherwood's (1972) tables: relative angle (deg) and the coefficients A0..A6, B0..B6, C0..C5.
_CX = np.array(
    [
        (0.0, 2.152, -5.0, 0.243, -0.164, 0.0, 0.0, 0.0),
        (10.0, 1.714, -3.33, 0.145, -0.121, 0.0, 0.0, 0.0),
        (20.0, 1.818, -3.97, 0.211, -0.143, 0.0, 0.0, 0.033),
        (30.0, 1.965, -4.81, 0.243, -0.154, 0.0, 0.0, 0.041),
        (40.0, 2.333, -5.99, 0.247, -0.19, 0.0, 0.0, 0.042),
        (50.0, 1.726, -6.54, 0.189, -0.173, 0.348, 0.0, 0.048),
        (60.0, 0.913, -4.68, 0.0, -0.104, 0.482, 0.0, 0.052),
        (70.0, 0.457, -2.88, 0.0, -0.068, 0.346, 0.0, 0.043),
        (80.0, 0.341, -0.91, 0.0, -0.031, 0.0, 0.0, 0.032),
        (90.0, 0.355, 0.0, 0.0, 0.0, -0.247, 0.0, 0.018),
        (100.0, 0.601, 0.0, 0.0, 0.0, -0.372, 0.0, -0.02),
        (110.0, 0.651, 1.29, 0.0, 0.0, -0.582, 0.0, -0.031),
        (120.0, 0.564, 2.54, 0.0, 0.0, -0.748, 0.0, -0.024),
        (130.0, -0.142, 3.58, 0.0, 0.047, -0.7, 0.0, -0.028),
        (140.0, -0.677, 3.64, 0.0, 0.069, -0.529, 0.0, -0.032),
        (150.0, -0.723, 3.14, 0.0, 0.064, -0.475, 0.0, -0.032),
        (160.0, -2.148, 2.56, 0.0, 0.081, 0.0, 1.27, -0.027),
        (170.0, -2.707, 3.97, -0.175, 0.126, 0.0, 1.81, 0.0),
        (180.0, -2.529, 3.76, -0.174, 0.128, 0.0, 1.55, 0.0),
    ]
)
_CY = np.array(
    [
        (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        (10.0, 0.096, 0.22, 0.0, 0.0, 0.0, 0.0, 0.0),
        (20.0, 0.176, 0.71, 0.0, 0.0, 0.0, 0.0, 0.0),
        (30.0, 0.225, 1.38, 0.0, 0.023, 0.0, -0.29, 0.0),
        (40.0, 0.329, 1.82, 0.0, 0.043, 0.0, -0.59, 0.0),
        (50.0, 1.164, 1.26, 0.121, 0.0, -0.242, -0.95, 0.0),
        (60.0, 1.163, 0.96, 0.101, 0.0, -0.177, -0.88, 0.0),
        (70.0, 0.916, 0.53, 0.069, 0.0, 0.0, -0.65, 0.0),
        (80.0, 0.844, 0.55, 0.082, 0.0, 0.0, -0.54, 0.0),
        (90.0, 0.889, 0.0, 0.138, 0.0, 0.0, -0.66, 0.0),
        (100.0, 0.799, 0.0, 0.155, 0.0, 0.0, -0.55, 0.0),
        (110.0, 0.797, 0.0, 0.151, 0.0, 0.0, -0.55, 0.0),
        (120.0, 0.996, 0.0, 0.184, 0.0, -0.212, -0.66, 0.34),
        (130.0, 1.014, 0.0, 0.191, 0.0, -0.28, -0.69, 0.44),
        (140.0, 0.784, 0.0, 0.166, 0.0, -0.209, -0.53, 0.38),
        (150.0, 0.536, 0.0, 0.176, -0.029, -0.163, 0.0, 0.27),
        (160.0, 0.251, 0.0, 0.106, -0.022, 0.0, 0.0, 0.0),
        (170.0, 0.125, 0.0, 0.046, -0.012, 0.0, 0.0, 0.0),
        (180.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    ]
)
_CN = np.array(
    [
        (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        (10.0, 0.0596, 0.061, 0.0, 0.0, 0.0, -0.074),
        (20.0, 0.1106, 0.204, 0.0, 0.0, 0.0, -0.17),
        (30.0, 0.2258, 0.245, 0.0, 0.0, 0.0, -0.38),
        (40.0, 0.2017, 0.457, 0.0, 0.0067, 0.0, -0.472),
        (50.0, 0.1759, 0.573, 0.0, 0.0118, 0.0, -0.523),
        (60.0, 0.1925, 0.48, 0.0, 0.0115, 0.0, -0.546),
        (70.0, 0.2133, 0.315, 0.0, 0.0081, 0.0, -0.526),
        (80.0, 0.1827, 0.254, 0.0, 0.0053, 0.0, -0.443),
        (90.0, 0.2627, 0.0, 0.0, 0.0, 0.0, -0.508),
        (100.0, 0.2102, 0.0, -0.0195, 0.0, 0.0335, -0.492),
        (110.0, 0.1567, 0.0, -0.0258, 0.0, 0.0497, -0.457),
        (120.0, 0.0801, 0.0, -0.0311, 0.0, 0.074, -0.396),
        (130.0, -0.0189, 0.0, -0.0488, 0.0101, 0.1128, -0.42),
        (140.0, 0.0256, 0.0, -0.0422, 0.01, 0.0889, -0.463),
        (150.0, 0.0552, 0.0, -0.0381, 0.0109, 0.0689, -0.476),
        (160.0, 0.0881, 0.0, -0.0306, 0.0091, 0.0366, -0.415),
        (170.0, 0.0851, 0.0, -0.0122, 0.0025, 0.0, -0.22),
        (180.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    ]
)


def _num(x: Any, name: str) -> float:
    v = float(x)
    if not math.isfinite(v):
        raise ValueError(f"{name}: must be a finite number (got {x!r})")
    return v


def isherwood72(
    gamma_r: float,
    V_r: float,
    Loa: float,
    B: float,
    ALw: float,
    AFw: float,
    A_SS: float,
    S: float,
    C: float,
    M: float,
) -> tuple[np.ndarray, float, float, float]:
    """MSS ``isherwood72``: ``[tau_w, CX, CY, CN]`` of a merchant ship (Isherwood 1972).

    ``Loa``, ``B`` (m), ``ALw``, ``AFw``, ``A_SS`` (m^2: lateral, frontal, superstructure's
    lateral projected areas), ``S`` (m, the lateral projection's perimeter), ``C`` (m, bow to
    the centroid of ALw), ``M`` (groups of masts). The tables are interpolated at ``gamma_r``
    folded to [0, 180] deg; Y and N take the sign of ``gamma_r`` itself, as MSS does.
    """
    args = {"gamma_r": gamma_r, "V_r": V_r, "Loa": Loa, "B": B, "ALw": ALw, "AFw": AFw,
            "A_SS": A_SS, "S": S, "C": C, "M": M}  # fmt: skip
    v = {k: _num(x, k) for k, x in args.items()}
    for k in ("Loa", "B", "ALw", "AFw"):
        if v[k] <= 0:
            raise ValueError(f"{k}: must be > 0 (got {args[k]!r})")
    deg = math.degrees(v["gamma_r"]) % 360
    if deg > 180:
        deg = 360 - deg
    A = [float(np.interp(deg, _CX[:, 0], _CX[:, j])) for j in range(1, 8)]
    Bc = [float(np.interp(deg, _CY[:, 0], _CY[:, j])) for j in range(1, 8)]
    Cc = [float(np.interp(deg, _CN[:, 0], _CN[:, j])) for j in range(1, 7)]
    L, b, AL, AF = v["Loa"], v["B"], v["ALw"], v["AFw"]
    CX = -(A[0] + A[1] * 2 * AL / L**2 + A[2] * 2 * AF / b**2 + A[3] * (L / b)
           + A[4] * (v["S"] / L) + A[5] * (v["C"] / L) + A[6] * v["M"])  # fmt: skip
    CY = (Bc[0] + Bc[1] * 2 * AL / L**2 + Bc[2] * 2 * AF / b**2 + Bc[3] * (L / b)
          + Bc[4] * (v["S"] / L) + Bc[5] * (v["C"] / L) + Bc[6] * v["A_SS"] / AL)  # fmt: skip
    CN = (Cc[0] + Cc[1] * 2 * AL / L**2 + Cc[2] * 2 * AF / b**2 + Cc[3] * (L / b)
          + Cc[4] * (v["S"] / L) + Cc[5] * (v["C"] / L))  # fmt: skip
    q = 0.5 * RHO_AIR * v["V_r"] ** 2
    sign = float(np.sign(v["gamma_r"]))
    tau = np.array([q * CX * AF, q * CY * AL * sign, q * CN * AL * L * sign])
    return tau, CX, CY, CN


#: Blendermann's (1994) vessel types (``vessel_no`` 1..17): name, CD_t, CD_l_AF at the bow
#: (gamma_r = 0) and at the stern (pi), delta, kappa (Fossen 2021, Table 10.2).
BLENDERMANN_VESSELS: tuple[tuple[str, float, float, float, float, float], ...] = (
    ("Car carrier", 0.95, 0.55, 0.60, 0.80, 1.2),
    ("Cargo vessel, loaded", 0.85, 0.65, 0.55, 0.40, 1.7),
    ("Cargo vessel, container on deck", 0.85, 0.55, 0.50, 0.40, 1.4),
    ("Container ship, loaded", 0.90, 0.55, 0.55, 0.40, 1.4),
    ("Destroyer", 0.85, 0.60, 0.65, 0.65, 1.1),
    ("Diving support vessel", 0.90, 0.60, 0.80, 0.55, 1.7),
    ("Drilling vessel", 1.00, 0.5 * (0.70 + 1.00), 0.5 * (0.75 + 1.10), 0.10, 1.7),
    ("Ferry", 0.90, 0.45, 0.50, 0.80, 1.1),
    ("Fishing vessel", 0.95, 0.70, 0.70, 0.40, 1.1),
    ("Liquified natural gas tanker", 0.70, 0.60, 0.65, 0.50, 1.1),
    ("Offshore supply vessel", 0.90, 0.55, 0.80, 0.55, 1.2),
    ("Passenger liner", 0.90, 0.40, 0.40, 0.80, 1.2),
    ("Research vessel", 0.85, 0.55, 0.65, 0.60, 1.4),
    ("Speed boat", 0.90, 0.55, 0.60, 0.60, 1.1),
    ("Tanker, loaded", 0.70, 0.90, 0.55, 0.40, 3.1),
    ("Tanker, in ballast", 0.70, 0.75, 0.55, 0.40, 2.2),
    ("Tender", 0.85, 0.55, 0.55, 0.65, 1.1),
)


def blendermann_coefficients(
    b: Backend, g: Expr, vessel_no: int, AFw: float, ALw: float, sH: float, sL: float, Loa: float
) -> tuple[Expr, Expr, Expr, Expr]:
    """Blendermann's ``(CX, CY, CK, CN)`` at the relative wind angle ``g`` (Eq. 10.29-10.32).

    ``g`` (rad, bow 0) is a scalar of any backend ``b``; ``vessel_no`` picks the coefficients
    of :data:`BLENDERMANN_VESSELS`. The one formula of :func:`blendermann94`, of the model's
    wind (:class:`rbk_sym.marine.sea.Wind`) and of its C.
    """
    _, CDt, bow, stern, delta, kappa = BLENDERMANN_VESSELS[vessel_no - 1]
    CDlAF = b.if_positive(b.fabs(g) - math.pi / 2, stern, bow)  # the bow's for |g| <= pi/2
    CDl = CDlAF * AFw / ALw
    den = 1 - 0.5 * delta * (1 - CDl / CDt) * b.sin(2 * g) ** 2
    CX = -CDlAF * b.cos(g) / den
    CY = CDt * b.sin(g) / den
    CK = kappa * (sH / (ALw / Loa)) * CY
    CN = (sL / Loa - 0.18 * (g - math.pi / 2)) * CY
    return CX, CY, CK, CN


def blendermann94(
    gamma_r: Any,
    V_r: float,
    AFw: float,
    ALw: float,
    sH: float,
    sL: float,
    Loa: float,
    vessel_no: int,
) -> tuple[np.ndarray, Any, Any, Any, Any]:
    """MSS ``blendermann94``: ``[tau_w, CX, CY, CK, CN]`` (Blendermann 1994, Eq. 10.29-10.32).

    ``AFw``, ``ALw`` (m^2, frontal and lateral projected areas), ``sH`` (m, horizontal distance
    of ALw's centroid from the main section), ``sL`` (m, its height above the waterline),
    ``Loa`` (m), ``vessel_no`` one of :data:`BLENDERMANN_VESSELS` (1-based). ``gamma_r`` may be
    an array (the coefficients are then arrays; ``tau_w`` is 3 x n).
    """
    if (
        isinstance(vessel_no, bool)
        or not isinstance(vessel_no, (int, np.integer))
        or not (1 <= vessel_no <= len(BLENDERMANN_VESSELS))
    ):
        raise ValueError(f"vessel_no: must be an integer from 1 to {len(BLENDERMANN_VESSELS)}")
    vals = {"V_r": V_r, "AFw": AFw, "ALw": ALw, "sH": sH, "sL": sL, "Loa": Loa}
    v = {k: _num(x, k) for k, x in vals.items()}
    for k in ("AFw", "ALw", "Loa"):
        if v[k] <= 0:
            raise ValueError(f"{k}: must be > 0 (got {vals[k]!r})")
    g = np.asarray(gamma_r, dtype=float)
    if not np.all(np.isfinite(g)):
        raise ValueError("gamma_r: must be finite (rad)")
    b = backend_for(0.0)
    coef = [blendermann_coefficients(b, float(x), int(vessel_no), v["AFw"], v["ALw"], v["sH"],
                                     v["sL"], v["Loa"]) for x in g.ravel()]  # fmt: skip
    CX, CY, CK, CN = (np.array([c[i] for c in coef]).reshape(g.shape) for i in range(4))
    q = 0.5 * RHO_AIR * v["V_r"] ** 2
    tau = np.array([q * CX * v["AFw"], q * CY * v["ALw"], q * CN * v["ALw"] * v["Loa"]])
    return tau, CX, CY, CK, CN


#: Harris's (1971) surface drag coefficient and length scale (m), as in Fossen (2021, Ch. 10.1).
KAPPA_HARRIS, L_HARRIS = 0.0026, 1800.0


def harris_spectrum(f: Any, V10: float, kappa: float = KAPPA_HARRIS, L: float = L_HARRIS) -> Any:
    """Harris's (1971) gust spectrum ``S(f) = 4 kappa L V10 / (2 + (L f / V10)^2)^(5/6)``.

    ``f`` (Hz, an array or any backend's scalar), ``V10`` (m/s) the mean wind 10 m above the
    sea; ``S`` in (m/s)^2 / Hz, its integral over f the gusts' variance (Fossen 2021, Ch. 10.1).
    """
    return 4 * kappa * L * V10 / (2 + (L * f / V10) ** 2) ** (5 / 6)


def norsok_spectrum(f: Any, U0: float, z: float = 10.0) -> Any:
    """The NORSOK N-003 (Froya) gust spectrum at height ``z`` (m) of the 1-hour mean ``U0`` (m/s).

    ``S(f) = 320 (U0/10)^2 (z/10)^0.45 / (1 + f~^n)^(5/(3n))``, ``f~ = 172 f (z/10)^(2/3)
    (U0/10)^(-0.75)``, ``n = 0.468``; ``f`` in Hz, ``S`` in (m/s)^2 / Hz (Fossen 2021, Ch. 10.1).
    """
    n = 0.468
    ft = 172 * f * (z / 10) ** (2 / 3) * (U0 / 10) ** -0.75
    return 320 * (U0 / 10) ** 2 * (z / 10) ** 0.45 / (1 + ft**n) ** (5 / (3 * n))


#: The gust spectra of a ``[wind]`` section by name.
#: The gust spectra (Harris; NORSOK N-003)
GustSpectrum = Literal["Harris", "NORSOK"]
GUST_SPECTRA: tuple[GustSpectrum, ...] = get_args(GustSpectrum)


def gust_components(
    spectrum: GustSpectrum, V: float, *, frequencies: int = 100, f_min: float = 1e-3,
    f_max: float = 1.0, z: float = 10.0, seed: int = 1,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # fmt: skip
    """``(f, A, phase)``: the gusts ``V_g(t) = sum_k A_k cos(2 pi f_k t + phase_k)`` (m/s).

    ``spectrum`` one of :data:`GUST_SPECTRA` at the mean wind ``V`` (m/s; NORSOK at height
    ``z``). The band ``[f_min, f_max]`` (Hz) is cut in ``frequencies`` bins of equal ratio (so
    the sum does not repeat after ``1 / df``, as equal bins would), ``f_k`` each bin's
    geometric centre, ``A_k = sqrt(2 S(f_k) df_k)`` so the gusts' variance is ``sum S df``;
    the phases are uniform in [0, 2 pi), drawn by ``numpy.random.default_rng(seed)``.
    """
    if spectrum not in GUST_SPECTRA:
        raise ValueError(f"gusts: must be one of {', '.join(GUST_SPECTRA)} (got {spectrum!r})")
    if not (V > 0 and math.isfinite(V)):
        raise ValueError(f"speed: gusts need a mean wind > 0 m/s (got {V!r})")
    if not (0 < f_min < f_max and math.isfinite(f_max)) or frequencies < 1:
        raise ValueError("gust_frequencies: at least one frequency in 0 < f_min < f_max")
    edges = np.geomspace(f_min, f_max, frequencies + 1)
    f = np.sqrt(edges[:-1] * edges[1:])
    S = harris_spectrum(f, V) if spectrum == "Harris" else norsok_spectrum(f, V, z)
    A = np.sqrt(2 * S * np.diff(edges))
    phase = np.random.default_rng(seed).uniform(0, 2 * math.pi, frequencies)
    return f, A, phase
