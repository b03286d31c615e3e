"""The vessel file's ``[dp_level1]``: what DNV-ST-0111 level 1 needs beyond the model.

The main dimensions and areas (Table A-2) and, per actuator of ``[[actuators]]`` that level 1
counts, its type, power and diameter (Table A-3); its position, redundancy group, angle limits
and forbidden sectors are the actuator's::

    [dp_level1]
    lpp = 83.0                    # m
    breadth = 18.0
    draught = 5.0
    x_midships = 0.0              # Lpp/2 in {b} from the CO
    wind_area_front = 230.0       # m^2
    wind_area_side = 660.0

    [[dp_level1.thrusters]]
    name = "bow_tunnel_1"         # an actuator's name
    type = "tunnel"               # tunnel, azimuth_open, azimuth_ducted or propeller
    power_kw = 1500.0             # with diameter: 3.9.2's thrust; without: the actuator's

    [[dp_level1.generators]]
    group = "port"
    power_kw = 6000.0
"""

from __future__ import annotations

import math
from typing import Any

from rbk_sym.io.schema import SCHEMA
from rbk_sym.marine.actuators import Actuator, Actuators
from rbk_sym.marine.dnv_balance import Level1
from rbk_sym.marine.dnv_loads import BOW_ANGLE_DEG, Hull
from rbk_sym.marine.dnv_thrusters import DnvThruster
from rbk_sym.validation import check_table, check_text, check_vector

__all__ = ["parse_dp_level1"]

_HULL_KEYS = ("lpp", "breadth", "draught", "wind_area_front", "wind_area_side", "x_wind",
              "current_area_side", "x_current", "l_os", "x_los")  # fmt: skip
_KIND = {"tunnel": ("tunnel",), "propeller": ("propeller",),
         "azimuth": ("azimuth_open", "azimuth_ducted")}  # fmt: skip
_INLETS = ("sharp", "rounded", "broken")


def _float(t: dict[str, Any], key: str, where: str, default: float) -> float:
    v = t.get(key, default)
    if isinstance(v, bool) or not isinstance(v, int | float):
        raise ValueError(f"{where}.{key}: must be a number (got {v!r})")
    return float(v)


def _bool(t: dict[str, Any], key: str, where: str) -> bool:
    v = t.get(key, False)
    if not isinstance(v, bool):
        raise ValueError(f"{where}.{key}: must be true or false (got {v!r})")
    return v


def _forbidden(a: Actuator) -> tuple[tuple[float, float], ...]:
    """The thrust directions (deg) the azimuth ``a`` cannot give.

    Outside its angle limits (turned by 180 deg too when it reverses its thrust), and its
    forbidden sectors.
    """
    out = [(math.degrees(x), math.degrees(y)) for x, y in a.forbidden]
    lo, hi = math.degrees(a.alpha_min), math.degrees(a.alpha_max)
    if hi - lo >= 360.0 - 1e-9:
        return tuple(out)
    spans = [(lo % 360.0, hi - lo)]
    if a.thrust_min < 0:
        if hi - lo >= 180.0 - 1e-9:
            return tuple(out)
        spans.append(((lo + 180.0) % 360.0, hi - lo))
    spans.sort()
    for k, (start, span) in enumerate(spans):  # the gap after each allowed span
        nxt = spans[(k + 1) % len(spans)][0] + (360.0 if k + 1 == len(spans) else 0.0)
        out.append((start + span, nxt))
    return tuple(out)


def _thruster(t: Any, k: int, by_name: dict[str, Actuator], x_mid: float) -> DnvThruster:
    sec = SCHEMA["dp_level1.thrusters"]
    where = f"dp_level1.thrusters[{k}]"
    check_table(t, where, sec.allowed(), required=sec.required(), header="[[dp_level1.thrusters]]")
    name = check_text(t["name"], f"{where}.name")
    where = f"dp_level1.thrusters.{name}"
    if name not in by_name:
        raise ValueError(f"{where}: no actuator {name!r} in [[actuators]] "
                         f"(the vessel's: {', '.join(by_name) or 'none'})")  # fmt: skip
    a = by_name[name]
    kind = t["type"]
    if a.kind not in _KIND:
        raise ValueError(f"{where}: actuator {name!r} is a {a.kind}; level 1 counts thrusters")
    if kind not in _KIND[a.kind]:
        raise ValueError(f"{where}.type: actuator {name!r} is a {a.kind}: must be "
                         f"{' or '.join(_KIND[a.kind])} (got {kind!r})")  # fmt: skip
    inlet = t.get("inlet", "sharp")
    if inlet not in _INLETS:
        raise ValueError(f"{where}.inlet: must be one of {', '.join(_INLETS)} (got {inlet!r})")
    power = _float(t, "power_kw", where, 0.0)
    thrust = _float(t, "thrust", where, 0.0 if power > 0 else max(-a.thrust_min, a.thrust_max))
    if thrust <= 0 and power <= 0:
        raise ValueError(f"{where}: needs power_kw or thrust > 0 (the actuator gives none)")
    rudder_area = _float(t, "rudder_area", where, 0.0)
    return DnvThruster(
        name=name, type=kind, x=float(a.position[0]) - x_mid, y=float(a.position[1]),
        power_kw=power, diameter=_float(t, "diameter", where, 0.0), z=_float(t, "z", where, 0.0),
        thrust=thrust, group=a.group or a.name,
        forbidden=_forbidden(a) if a.kind == "azimuth" else (),
        rudder=rudder_area > 0, cpp=_bool(t, "cpp", where), ducted=_bool(t, "ducted", where),
        inlet=inlet, pod=_bool(t, "pod", where), contra=_bool(t, "contra", where),
        rudder_area=rudder_area, k1=_float(t, "k1", where, 1.1),
    )  # fmt: skip


def parse_dp_level1(t: Any, actuators: Actuators | None, name: str) -> Level1:
    """The level-1 vessel of a ``[dp_level1]`` table (``ValueError`` naming the field)."""
    sec = SCHEMA["dp_level1"]
    check_table(t, "dp_level1", sec.allowed(), required=sec.required())
    raw = t["thrusters"]
    if not isinstance(raw, list) or not raw:
        raise ValueError("dp_level1.thrusters: must be one or more [[dp_level1.thrusters]]")
    by_name = {a.name: a for a in actuators.items} if actuators is not None else {}
    x_mid = _float(t, "x_midships", "dp_level1", 0.0)
    thrusters = tuple(_thruster(x, k, by_name, x_mid) for k, x in enumerate(raw))
    if len({x.name for x in thrusters}) < len(thrusters):
        raise ValueError("dp_level1.thrusters: an actuator is named twice")
    gen: dict[str, float] = {}
    groups = {x.group for x in thrusters}
    for k, g in enumerate(t.get("generators", [])):
        gs = SCHEMA["dp_level1.generators"]
        check_table(g, f"dp_level1.generators[{k}]", gs.allowed(), required=gs.required(),
                    header="[[dp_level1.generators]]")  # fmt: skip
        group = check_text(g["group"], f"dp_level1.generators[{k}].group")
        if group not in groups:
            raise ValueError(f"dp_level1.generators.{group}: no thruster of that group (the "
                             f"groups: {', '.join(sorted(groups))})")  # fmt: skip
        gen[group] = _float(g, "power_kw", f"dp_level1.generators.{group}", 0.0)
    L, B = _float(t, "lpp", "dp_level1", 0.0), _float(t, "breadth", "dp_level1", 0.0)
    awl = _float(t, "waterplane_area_aft", "dp_level1", 0.0)
    raw_skegs = t.get("skegs", [])
    if not isinstance(raw_skegs, list):
        raise ValueError("dp_level1.skegs: must be an array of [x, y] pairs (m)")
    skegs: list[tuple[float, float]] = []
    for k, pair in enumerate(raw_skegs):
        x, y = check_vector(pair, 2, f"dp_level1.skegs[{k}]")
        skegs.append((float(x), float(y)))
    hull = Hull(
        skegs=tuple(skegs),
        name=name, **{k: _float(t, k, "dp_level1", 0.0) for k in _HULL_KEYS},
        bow_angle=math.radians(_float(t, "bow_angle_deg", "dp_level1", BOW_ANGLE_DEG)),
        cwl_aft=awl / (L / 2 * B) if awl > 0 else 1.0,
    )  # fmt: skip
    notes = [f"{x.name}: no diameter: D taken from a disc loading of 300 kW/m^2"
             for x in thrusters if x.thrust <= 0 and x.diameter <= 0]  # fmt: skip
    return Level1(hull=hull, thrusters=thrusters, generated_kw=gen, notes=tuple(notes))
