"""DPCAP47's ``.DPV`` vessel file: DNV-ST-0111 level 1's data (its Tables A-2 and A-3).

Plain text, one ``key=value`` a line, ``#`` starting a comment; lengths in m (x forward of
Lpp/2, y to starboard, z above the base line), areas in m^2, power in kW, thrust in kN::

    name=EXAMPLE DSV
    lpp=110   b=22   t=7          (one key a line)
    afw=420   alw=1500   xlw=5    wind: frontal and lateral area, the lateral's centre
    alc=770   xlc=0               current: underwater lateral area (Lpp t), its centre (0)
    los=114   xlos=1              waves: L_OS (Lpp) and X_LOS (0)
    bowdeg=34   awlaft=1150       the bow angle (35 deg), the water plane aft of Lpp/2
    gen=1,6000                    kW a redundancy group generates
    thr=NAME,TYPE,x,y,kW,kN,group,fzFrom,fzTo,OPTS,D,z,Ar,k1

``TYPE``: TUN, AZI (open azimuth or pod), AZD (ducted), PROP (shaft line); ``kN`` not 0 replaces
the thrust formula; ``fzFrom..fzTo`` a forbidden zone of thrust directions (deg clockwise from
ahead; equal: none); ``OPTS`` letters: R rudder, C CPP, D ducted, I rounded tunnel inlet, B
broken inlet, P pod, X contra-rotating; ``Ar``, ``k1``: the rudder's area and profile
coefficient (1.1). ``skeg=x,y``: the aft-most point of a skeg or gondola (3.11.5).
DPCAP47's level-2 and site lines (``cw cc cd site sitecur``) are read past, and named in the
notes.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Literal

from rbk_sym.io.paths import read_input_text
from rbk_sym.marine.dnv_balance import Level1
from rbk_sym.marine.dnv_loads import BOW_ANGLE_DEG, Hull
from rbk_sym.marine.dnv_thrusters import DnvThruster, DnvType

__all__ = ["load_dpv", "parse_dpv"]

_TYPES: dict[str, DnvType] = {"TUN": "tunnel", "AZI": "azimuth_open", "AZD": "azimuth_ducted",
                              "PROP": "propeller"}  # fmt: skip
_HULL = {"lpp": "lpp", "b": "breadth", "t": "draught", "afw": "wind_area_front",
         "alw": "wind_area_side", "xlw": "x_wind", "alc": "current_area_side",
         "xlc": "x_current", "los": "l_os", "xlos": "x_los"}  # fmt: skip
_PASSED = ("cw", "cc", "cd", "site", "sitecur")
_OPTS = "RCDIBPX"
#: Largest .DPV file read (DPCAP47's are under 3 kB)
MAX_DPV_BYTES = 1 << 18


def _number(text: str, where: str) -> float:
    try:
        x = float(text)
    except ValueError:
        raise ValueError(f"{where}: must be a number (got {text!r})") from None
    if not math.isfinite(x):
        raise ValueError(f"{where}: must be finite (got {text!r})")
    return x


def _thruster(fields: list[str], where: str, notes: list[str]) -> DnvThruster:
    if len(fields) < 7:
        raise ValueError(f"{where}: thr= needs at least NAME,TYPE,x,y,kW,kN,group")
    name, kind = fields[0], fields[1].upper()
    if not name:
        raise ValueError(f"{where}: the thruster's NAME is empty")
    if kind not in _TYPES:
        raise ValueError(f"{where}: TYPE must be one of {', '.join(_TYPES)} (got {fields[1]!r})")
    num = [_number(f, f"{where} ({name}, field {k + 3})") if f else 0.0
           for k, f in enumerate(fields[2:9])]  # fmt: skip
    num += [0.0] * (7 - len(num))
    x, y, kw, kn, group, fz_a, fz_b = num
    opts = fields[9].upper() if len(fields) > 9 else ""
    if bad := sorted(set(opts) - set(_OPTS)):
        raise ValueError(f"{where} ({name}): OPTS letters are {_OPTS} (got {''.join(bad)!r})")
    tail = [_number(f, f"{where} ({name}, field {k + 11})") if f else 0.0
            for k, f in enumerate(fields[10:14])]  # fmt: skip
    d, z, ar, k1 = [*tail, 0.0, 0.0, 0.0, 0.0][:4]
    if kw < 0 or kn < 0 or d < 0 or ar < 0 or k1 < 0 or (kw <= 0 and kn <= 0):
        raise ValueError(f"{where} ({name}): kW or kN must be > 0, and none of kW, kN, D, "
                         "Ar, k1 negative")  # fmt: skip
    if kn <= 0 and d <= 0:
        notes.append(f"{name}: no diameter: D taken from a disc loading of 300 kW/m^2")
    elif d <= 0:
        notes.append(f"{name}: no diameter: no ventilation loss counted")
    if "R" in opts and ar <= 0:
        notes.append(f"{name}: a rudder with no area (Ar): no side force")
    if group != int(group) or group < 1:
        raise ValueError(f"{where} ({name}): group must be a whole number >= 1 (got {group:g})")
    fz = ((fz_a % 360.0, fz_b % 360.0),) if (fz_b - fz_a) % 360.0 > 0 else ()
    inlet: Literal["sharp", "rounded", "broken"] = (
        "rounded" if "I" in opts else "broken" if "B" in opts else "sharp"
    )
    return DnvThruster(
        name=name, type=_TYPES[kind], x=x, y=y, power_kw=kw, thrust=1e3 * kn, diameter=d, z=z,
        group=str(int(group)), forbidden=fz, rudder="R" in opts, cpp="C" in opts,
        ducted="D" in opts, inlet=inlet, pod="P" in opts, contra="X" in opts, rudder_area=ar,
        k1=k1 or 1.1,
    )  # fmt: skip


def parse_dpv(text: str, source: str = "<string>") -> Level1:
    """The level-1 vessel of a ``.DPV`` text; ``ValueError`` naming the line and the rule."""
    hull: dict[str, float] = {}
    thrusters: list[DnvThruster] = []
    gen: dict[str, float] = {}
    notes: list[str] = []
    skegs: list[tuple[float, float]] = []
    name, bow, awl = "vessel", BOW_ANGLE_DEG, 0.0
    for n, raw in enumerate(text.splitlines(), 1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        where = f"{source}:{n}"
        key, eq, value = (s.strip() for s in line.partition("="))
        key = key.lower()
        if not eq:
            raise ValueError(f"{where}: must be key=value (got {line!r})")
        if key == "name":
            name = value or name
        elif key in _HULL:
            hull[_HULL[key]] = _number(value, f"{where} ({key})")
        elif key == "bowdeg":
            bow = _number(value, f"{where} (bowdeg)")
        elif key == "awlaft":
            awl = _number(value, f"{where} (awlaft)")
        elif key == "gen":
            g, _, kw = value.partition(",")
            gen[str(int(_number(g, f"{where} (gen's group)")))] = _number(kw, f"{where} (gen's kW)")
        elif key == "thr":
            t = _thruster([f.strip() for f in value.split(",")], where, notes)
            if any(o.name == t.name for o in thrusters):
                raise ValueError(f"{where}: a second thruster called {t.name!r}")
            thrusters.append(t)
        elif key == "skeg":
            x, _, y = value.partition(",")
            skegs.append((_number(x, f"{where} (skeg's x)"), _number(y, f"{where} (skeg's y)")))
        elif key in _PASSED:
            if not any(x.startswith(f"{key}=") for x in notes):
                notes.append(f"{key}=: DPCAP47's own level-2 and site data, not read here")
        else:
            raise ValueError(f"{where}: unknown key {key!r} (see rbk_sym.io.dpv)")
    for k in ("lpp", "breadth", "draught", "wind_area_front", "wind_area_side"):
        if k not in hull:
            key = next(a for a, b in _HULL.items() if b == k)
            raise ValueError(f"{source}: {key}= is required")
    if not thrusters:
        raise ValueError(f"{source}: no thr= line: a vessel needs thrusters")
    for k, say in (("l_os", "los: Lpp"), ("x_los", "xlos: 0")):
        if k not in hull:
            notes.append(f"{say} (not given)")
    if bow == BOW_ANGLE_DEG:
        notes.append(f"bowdeg: {BOW_ANGLE_DEG:g} deg unless given")
    cwl = awl / (hull["lpp"] / 2 * hull["breadth"]) if awl > 0 else 1.0
    try:
        h = Hull(name=name, bow_angle=math.radians(bow), cwl_aft=cwl, skegs=tuple(skegs), **hull)
    except ValueError as e:
        raise ValueError(f"{source}: {e}") from None
    return Level1(hull=h, thrusters=tuple(thrusters), generated_kw=gen, notes=tuple(notes))


def load_dpv(path: str | Path) -> Level1:
    """Read a ``.DPV`` file (:func:`parse_dpv`)."""
    p = Path(path)
    return parse_dpv(read_input_text(p, "vessel", MAX_DPV_BYTES), str(p))
