"""The thrusters of DNV-ST-0111 (December 2021) level 1: their thrust and the forces they give.

- 3.9.2: the nominal thrust from the power, ``T = eta1 eta2 (D P)^(2/3)`` (N; D in m, P in kW),
  ``P = P_B eta_M``: eta1 by type (Table 3-1: tunnel 900, open 800, contra-rotating 950,
  ducted 1200), eta2 the tunnel's inlet (Table 3-2: sharp 0.93, rounded 1.07, broken 1.0),
  eta_M the mechanical efficiency (Table 3-4: shaft line 0.97, pod 0.98, others 0.93);
  a nominal thrust the file gives replaces the formula.
- 3.9.3: beta_misc = 0.9 on every thruster's thrust; astern (Table 3-3) a propeller gives
  0.9 (FPP open), 0.7 (FPP ducted), 0.65 (CPP open) or 0.5 (CPP ducted) of it, a tunnel all.
- 3.9.4: ventilation, beta_vent, from the propeller's depth, the sea and its direction and
  the propeller's load (:func:`ventilation`).
- 3.10: a rudder behind a propeller giving thrust ahead: ``F_x = T (1 - C_x a^2)``,
  ``F_y = T C_y a`` for rudder angles ``|a| <= 30`` deg, ``C_y = 0.0126 k1 k2 A_R / D^2`` (per
  deg; k1 the profile's, Table 3-5; k2 1.15 behind a ducted propeller), ``C_x = 0.02 C_y``;
  nothing sideways astern.
- 3.11.2: forbidden zones from the file; 3.11.3: an azimuth may not wash a working thruster
  (not a tunnel) nearer than 15 D: a forbidden sector of half-width ``arctan(0.1 + D/s)``;
  3.11.4: washing a dead one (not a tunnel) nearer than 8 D (4 D ducted) costs thrust, down to
  ``1 - 1 / (0.02 (s/D)^2 + 0.25 s/D + 1.2)`` at the line between them and none at the
  half-width ``arctan(k D / s)`` (k 0.6 open, 0.35 ducted), linear in between; 3.11.5:
  washing a skeg nearer than 15 D (8 D ducted) costs thrust too, over a sector of angles
  from the skeg's side and its lever, linear in the angle (Tables 3-7 and 3-8; as DPCAP47
  reads them).

Each thruster's forces form a union of convex pieces, each ``conv({0} u V)`` of its corners
``V`` (N, [x, y] in {b}, x forward, y to starboard): a tunnel's segment, a propeller's
segment (or its rudder's fan ahead and its segment astern), an azimuth's disc less its
forbidden sectors, cut at notches and into spans of at most 120 deg, its arcs inscribed
polygons with corners every :data:`ARC_STEP_DEG`.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from rbk_sym.marine.dnv_loads import TP_PER_TZ, Hull
from rbk_sym.marine.dp_weather import Weather

__all__ = ["DNV_TYPES", "DnvThruster", "pieces", "ventilation"]

DnvType = Literal["tunnel", "azimuth_open", "azimuth_ducted", "propeller"]
DNV_TYPES: tuple[DnvType, ...] = ("tunnel", "azimuth_open", "azimuth_ducted", "propeller")
#: beta_misc of 3.9.3
BETA_MISC = 0.9
#: The inscribed polygons' corners on an arc (deg): at most 1 - cos(1 deg) = 0.015 % short
ARC_STEP_DEG = 2.0
#: A piece of an azimuth spans at most this (deg), so that it is convex
PIECE_DEG = 120.0
#: The disc loading (kW/m^2) a diameter is assumed from when the file gives none
DISC_LOADING_KW_M2 = 300.0
#: eta2 of a tunnel's inlet (Table 3-2)
_INLET = {"sharp": 0.93, "rounded": 1.07, "broken": 1.0}


@dataclass(frozen=True, kw_only=True)
class DnvThruster:
    """One thruster of Table A-3 (x, y from Lpp/2 in m, y to starboard; z above the base line)."""

    name: str
    type: DnvType
    x: float
    y: float
    #: MCR brake power available in DP (kW), and the propeller's diameter (m; 0: not given)
    power_kw: float = 0.0
    diameter: float = 0.0
    z: float = 0.0
    #: The nominal thrust (N) when known: it replaces 3.9.2's formula
    thrust: float = 0.0
    group: str = ""
    #: Thrust directions it may not use: (from, to) deg clockwise from ahead, from -> to
    forbidden: tuple[tuple[float, float], ...] = ()
    rudder: bool = False
    cpp: bool = False
    ducted: bool = False
    inlet: Literal["sharp", "rounded", "broken"] = "sharp"
    pod: bool = False
    contra: bool = False
    #: The rudder's area behind the propeller (m^2) and its profile coefficient k1 (Table 3-5)
    rudder_area: float = 0.0
    k1: float = 1.1

    @property
    def is_azimuth(self) -> bool:
        """An azimuth or pod: it turns its thrust."""
        return self.type.startswith("azimuth")

    @property
    def is_ducted(self) -> bool:
        """A ducted azimuth, or a propeller in a nozzle."""
        return self.type == "azimuth_ducted" or (self.type == "propeller" and self.ducted)

    @property
    def d(self) -> float:
        """The diameter (m): the given one, or one of :data:`DISC_LOADING_KW_M2`."""
        if self.diameter > 0:
            return self.diameter
        return math.sqrt(4 * self.power_kw / (math.pi * DISC_LOADING_KW_M2))

    @property
    def nominal(self) -> float:
        """The nominal thrust (N) of 3.9.2, or the given one."""
        if self.thrust > 0:
            return self.thrust
        eta_m = 0.93 if self.type == "tunnel" else 0.97 if self.type == "propeller" else (
            0.98 if self.pod else 0.93)  # fmt: skip
        eta1 = 900.0 if self.type == "tunnel" else 1200.0 if self.is_ducted else (
            950.0 if self.contra else 800.0)  # fmt: skip
        eta2 = _INLET[self.inlet] if self.type == "tunnel" else 1.0
        return eta1 * eta2 * (self.d * self.power_kw * eta_m) ** (2 / 3)

    @property
    def ahead(self) -> float:
        """The thrust available (N) with beta_misc: ahead, or either way for a tunnel."""
        return BETA_MISC * self.nominal

    @property
    def astern(self) -> float:
        """The thrust available astern (N): a propeller's share of Table 3-3, a tunnel's all."""
        if self.type == "tunnel":
            return self.ahead
        if self.type != "propeller":
            return 0.0
        share = (0.5 if self.ducted else 0.65) if self.cpp else (0.7 if self.ducted else 0.9)
        return share * self.ahead

    @property
    def c_y(self) -> float:
        """3.10's rudder side-force coefficient C_y (per deg); 0 without a rudder's area."""
        if not (self.rudder and self.rudder_area > 0 and self.type == "propeller"):
            return 0.0
        return 0.0126 * self.k1 * (1.15 if self.ducted else 1.0) * self.rudder_area / self.d**2


def ventilation(hull: Hull, t: DnvThruster, weather: Weather, from_rad: float) -> float:
    """3.9.4's beta_vent: the share of thrust left when the propeller ventilates in this sea.

    The normal distribution's value at ``2 (2 h / D) - 1.5 sigma``, ``h = T - z`` the
    propeller's depth and ``sigma = 0.25 (A Hs t0 + max(PLF - 1, 0))`` the sea's and the load's
    (PLF = sqrt(T_nom / D^3) / 15.2), ``A`` larger for seas off the beam and propellers aft.
    1 (no loss counted) for a thruster of no known diameter.
    """
    if weather.Hs <= 0 or weather.Tp <= 0 or t.d <= 0:
        return 1.0
    tz = weather.Tp / TP_PER_TZ
    t0 = min(1.0, 0.64 * math.sqrt(hull.lpp) / tz)
    b = abs((from_rad + math.pi) % (2 * math.pi) - math.pi)
    bf = 1 + 0.38 * b / math.pi if b <= math.pi / 2 else 1.38 - 0.38 * b / math.pi
    cf = 1.0 if t.x >= 0 else 1 + 0.4 * t.x / hull.lpp
    plf = math.sqrt(t.nominal / t.d**3) / 15.2
    sigma = 0.25 * (0.85 * bf * cf * weather.Hs * t0 + max(plf - 1, 0.0))
    arg = 2 * (2 * (hull.draught - t.z) / t.d) - 1.5 * sigma
    return 0.5 * math.erfc(-arg / math.sqrt(2))


def _wrap(a: float) -> float:
    return a % 360.0


@dataclass(frozen=True)
class _Notch:
    """3.11.4's loss: full thrust at ``centre +- half`` (deg), ``tip`` of it at the centre."""

    centre: float
    half: float
    tip: float

    @property
    def edges(self) -> tuple[float, float]:
        """Where the loss begins on either side (deg)."""
        return (self.centre - self.half, self.centre + self.half)

    def factor(self, th: float) -> float:
        """The share of thrust left in direction ``th`` (deg): the chord edge -> tip."""
        dlt = (th - self.centre + 180.0) % 360.0 - 180.0
        if abs(dlt) >= self.half:
            return 1.0
        e = math.radians(self.centre + math.copysign(self.half, dlt))
        c = math.radians(self.centre)
        p1, pc = (
            np.array([math.cos(e), math.sin(e)]),
            self.tip * np.array([math.cos(c), math.sin(c)]),
        )
        u = np.array([math.cos(math.radians(th)), math.sin(math.radians(th))])
        dd = pc - p1
        den = u[0] * dd[1] - u[1] * dd[0]
        return float(np.clip((p1[0] * dd[1] - p1[1] * dd[0]) / den, 0.0, 1.0)) if den else self.tip


def _interactions(t: DnvThruster, others: list[DnvThruster], working: set[str]
                  ) -> tuple[list[tuple[float, float]], list[_Notch]]:  # fmt: skip
    """3.11.3's forbidden sectors (start, span deg) and 3.11.4's notches of azimuth ``t``."""
    zones, notches = [], []
    for o in others:
        if o.name == t.name or o.type == "tunnel":
            continue
        dx, dy = t.x - o.x, t.y - o.y
        s = math.hypot(dx, dy)
        if s < 1e-3:
            continue
        c = math.degrees(math.atan2(dy, dx))  # thrust this way sends the jet onto the other
        if o.name in working:
            if s < 15 * t.d:
                h = math.degrees(math.atan(0.1 + t.d / s))
                zones.append((_wrap(c - h), 2 * h))
        elif s < (4 if t.is_ducted else 8) * t.d:
            r = s / t.d
            h = math.degrees(math.atan((0.35 if t.is_ducted else 0.6) * t.d / s))
            notches.append(_Notch(_wrap(c), h, 1 - 1 / (0.02 * r * r + 0.25 * r + 1.2)))
    return zones, notches


@dataclass(frozen=True)
class _SkegNotch:
    """3.11.5's loss washing a skeg (Tables 3-7 and 3-8).

    Full thrust at ``lo`` and ``hi`` (deg), ``tip`` of it at ``centre``, linear in the angle.
    """

    lo: float
    centre: float
    hi: float
    tip: float

    @property
    def edges(self) -> tuple[float, float]:
        """Where the loss begins on either side (deg)."""
        return (self.lo, self.hi)

    def factor(self, th: float) -> float:
        """The share of thrust left in direction ``th`` (deg)."""
        d, one, two = (
            _wrap(th - self.lo),
            _wrap(self.centre - self.lo),
            _wrap(self.hi - self.centre),
        )
        if d >= one + two:
            return 1.0
        if d <= one:
            return 1 + (self.tip - 1) * d / max(one, 1e-6)
        return self.tip + (1 - self.tip) * (d - one) / max(two, 1e-6)


def _skeg(t: DnvThruster, xs: float, ys: float) -> _SkegNotch | None:
    """3.11.5: the loss of azimuth ``t`` washing the skeg whose aft-most point is (xs, ys).

    Worked in the standard's axes (y to port, angles anticlockwise), then turned into {b}'s
    (``th = 360 - a``). None when the skeg is out of reach (15 D, 8 D ducted) or right ahead.
    """
    xt, yt, ys = t.x, -t.y, -ys
    D = t.d
    if xs <= xt and abs(ys - yt) < D / 2:
        return None
    s = math.hypot(xs - xt, ys - yt) if xs > xt else abs(ys - yt)
    if s >= (8 if t.is_ducted else 15) * D or abs(ys - yt) < 1e-6:
        return None
    aj, at = math.atan(0.6 * D / s), math.atan((xs - xt) / (ys - yt))
    if yt >= ys:  # a thruster to port of the skeg
        af = math.pi / 2 - at
        am = min(max(af + aj, math.pi / 2), math.pi)
        a1, a2, tip = max(af - aj, 0.0), min(am + 4 * aj, math.pi), 2 * am / math.pi - 1
    else:
        af = 3 * math.pi / 2 - at
        am = max(min(af - aj, 3 * math.pi / 2), math.pi)
        a1, a2, tip = max(am - 4 * aj, math.pi), min(af + aj, 2 * math.pi), 3 - 2 * am / math.pi
    deg = math.degrees
    return _SkegNotch(lo=_wrap(360 - deg(a2)), centre=_wrap(360 - deg(am)),
                      hi=_wrap(360 - deg(a1)), tip=min(max(tip, 0.0), 1.0))  # fmt: skip


def _arcs(zones: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """The allowed arcs (start, span deg) of the circle less the sectors (start, span)."""
    if not zones:
        return [(0.0, 360.0)]
    edges = sorted({_wrap(a) for a, _ in zones} | {_wrap(a + s) for a, s in zones})
    out = []
    for k, a0 in enumerate(edges):
        a1 = edges[k + 1] if k + 1 < len(edges) else edges[0] + 360.0
        mid = _wrap(0.5 * (a0 + a1))
        if a1 - a0 > 1e-9 and not any(_wrap(mid - a) < s for a, s in zones):
            out.append((a0, a1 - a0))
    return out


def _azimuth(
    R: float, zones: list[tuple[float, float]], notches: list[_Notch | _SkegNotch]
) -> list[np.ndarray]:
    """The convex pieces of an azimuth of thrust ``R`` (N).

    Its allowed arcs, cut at each notch's tip and into spans of at most :data:`PIECE_DEG`.
    """
    out = []
    for a0, span in _arcs(zones):
        if span >= 360.0 - 1e-9 and not notches:  # the whole disc: one piece, 0 inside
            th = np.radians(np.arange(0.0, 360.0, ARC_STEP_DEG))
            out.append(R * np.c_[np.cos(th), np.sin(th)])
            continue
        cuts = {0.0, span} | {
            off for n in notches if 1e-6 < (off := _wrap(n.centre - a0)) < span - 1e-6
        }
        kinks = [_wrap(e - a0) for n in notches for e in n.edges]
        cs = sorted(cuts)
        for p, q in itertools.pairwise(cs):
            parts = max(1, math.ceil((q - p) / PIECE_DEG - 1e-9))
            for j in range(parts):
                lo, hi = p + (q - p) * j / parts, p + (q - p) * (j + 1) / parts
                n = max(1, math.ceil((hi - lo) / ARC_STEP_DEG))
                th = sorted(
                    {lo + (hi - lo) * i / n for i in range(n + 1)}
                    | {k for k in kinks if lo < k < hi}
                )
                g = np.array(
                    [min([1.0, *(nt.factor(_wrap(a0 + x)) for nt in notches)]) for x in th]
                )
                rad = np.radians(np.asarray(th) + a0)
                out.append(R * np.c_[g * np.cos(rad), g * np.sin(rad)])
    return out


def pieces(
    t: DnvThruster, others: list[DnvThruster], working: set[str],
    skegs: tuple[tuple[float, float], ...] = (),
) -> list[np.ndarray]:  # fmt: skip
    """The convex pieces of the forces ``t`` gives: each the corners V of ``conv({0} u V)`` (N).

    ``others``: every thruster of the vessel; ``working``: the names of those that work
    (3.11.3 and 3.11.4 by it); ``skegs``: the aft-most points (x, y m from Lpp/2, y to
    starboard) of the skegs or gondolas an azimuth may wash (3.11.5).
    """
    if t.type == "tunnel":
        return [np.array([[0.0, t.ahead], [0.0, -t.astern]])]
    if t.type == "propeller":
        back = np.array([[-t.astern, 0.0]])
        if t.c_y <= 0:
            return [np.r_[np.array([[t.ahead, 0.0]]), back]]
        rudder = np.arange(-30.0, 30.0 + 1e-9, 2.5)  # deg
        fan = t.ahead * np.c_[1 - 0.02 * t.c_y * rudder**2, t.c_y * rudder]
        return [fan, back] if t.astern > 0 else [fan]
    zones, wash = _interactions(t, others, working)
    notches: list[_Notch | _SkegNotch] = [*wash]
    if t.d > 0:
        notches += [n for xs, ys in skegs if (n := _skeg(t, xs, ys)) is not None]
    for a, b in t.forbidden:
        zones.append((_wrap(a), _wrap(b - a)))
    return _azimuth(t.ahead, [z for z in zones if z[1] > 0], notches)
