"""The vessel file's ``[dp_level1]``: DNV-ST-0111 level 1's data (its Tables A-2 and A-3).

Declared here and joined to :data:`rbk_sym.io.schema.SCHEMA`; read by
:mod:`rbk_sym.io.dp_level1_section`.
"""

from __future__ import annotations

from rbk_sym.io.schema_types import REQUIRED, Key, Section
from rbk_sym.marine.dnv_thrusters import DNV_TYPES

__all__ = ["DP_LEVEL1_RANGES", "DP_LEVEL1_SECTIONS"]

K = Key
DP_LEVEL1_SECTIONS = (
    Section("dp_level1", "DNV-ST-0111 level 1's main dimensions (lengths along x from Lpp/2)", (
        K("lpp", "number", "m", REQUIRED, "length between perpendiculars"),
        K("breadth", "number", "m", REQUIRED, "breadth at the water line"),
        K("draught", "number", "m", REQUIRED, "summer load line draught"),
        K("x_midships", "number", "m", "0", "Lpp/2 in {b} from the CO (the actuators' x less it is from Lpp/2)"),
        K("wind_area_front", "number", "m^2", REQUIRED, "A_F,wind: frontal projected area"),
        K("wind_area_side", "number", "m^2", REQUIRED, "A_L,wind: lateral projected area"),
        K("x_wind", "number", "m", "0", "X_L,air: its centre, forward of Lpp/2"),
        K("current_area_side", "number", "m^2", "Lpp draught", "A_L,current: underwater lateral area"),
        K("x_current", "number", "m", "0", "X_L,current: its centre"),
        K("l_os", "number", "m", "lpp", "L_OS: the length under water"),
        K("x_los", "number", "m", "0", "X_LOS: the middle of L_OS"),
        K("bow_angle_deg", "number", "deg", "35", "the bow angle (Figure 3-2)"),
        K("waterplane_area_aft", "number", "m^2", "Lpp B / 2", "A_WLaft: the water plane aft of Lpp/2"),
        K("skegs", "array of [x, y]", "m", "[]", "the aft-most point of each skeg or gondola (3.11.5; y to starboard)"),
        K("thrusters", "array of tables", "", REQUIRED, "the actuators level 1 counts"),
        K("generators", "array of tables", "", "none", "the power each redundancy group generates"),
    )),
    Section("dp_level1.thrusters", "one actuator of [[actuators]] as level 1 counts it (Table A-3)", (
        K("name", "string", "", REQUIRED, "an actuator's name: its position, group and angles"),
        K("type", "string", "", REQUIRED, f"one of {', '.join(DNV_TYPES)}"),
        K("power_kw", "number", "kW", "", "MCR brake power in DP (or thrust)"),
        K("diameter", "number", "m", "", "propeller diameter (else from 300 kW/m^2)"),
        K("thrust", "number", "N", "the actuator's largest", "nominal thrust: replaces 3.9.2's formula"),
        K("z", "number", "m", "0", "the propeller above the base line (ventilation)"),
        K("inlet", "string", "", '"sharp"', "a tunnel's: sharp, rounded or broken"),
        K("rudder_area", "number", "m^2", "0", "a propeller's rudder behind it (0: none)"),
        K("k1", "number", "", "1.1", "the rudder profile's coefficient (Table 3-5)"),
        K("cpp", "bool", "", "false", "a controllable-pitch propeller"),
        K("ducted", "bool", "", "false", "a propeller in a nozzle"),
        K("pod", "bool", "", "false", "an azimuth that is a pod"),
        K("contra", "bool", "", "false", "contra-rotating propellers"),
    )),
    Section("dp_level1.generators", "the power of one redundancy group (3.12.3)", (
        K("group", "string", "", REQUIRED, "the actuators' group"),
        K("power_kw", "number", "kW", REQUIRED, "what its generators give (a tenth is kept for the ship)"),
    )),
)  # fmt: skip
_L, _A = "[-1e4, 1e4]", "[0, 1e8]"
DP_LEVEL1_RANGES: dict[str, dict[str, str]] = {
    "dp_level1": {"lpp": "(0, 1e4]", "breadth": "(0, 1e4]", "draught": "(0, 1e4]",
                  "x_midships": _L, "wind_area_front": _A, "wind_area_side": _A, "x_wind": _L,
                  "current_area_side": _A, "x_current": _L, "l_os": "[0, 1e4]", "x_los": _L,
                  "bow_angle_deg": "(0, 90)", "waterplane_area_aft": _A, "skegs": _L},
    "dp_level1.thrusters": {"power_kw": "[0, 1e6]", "diameter": "[0, 100]", "thrust": "[0, 1e9]",
                            "z": _L, "rudder_area": "[0, 1e3]", "k1": "(0, 10]"},
    "dp_level1.generators": {"power_kw": "(0, 1e7]"},
}  # fmt: skip
