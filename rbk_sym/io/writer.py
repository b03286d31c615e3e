"""Vessel files out, as TOML that reads back.

:func:`vessel_file` writes a vessel that was read from a file (every shipped vessel, and every
valid file) back from its validated tables, in the schema's order (:mod:`rbk_sym.io.schema`)
with each key's unit: load, write, load gives the same model. :func:`vessel_toml` writes a
:class:`~rbk_sym.marine.craft.MarineCraft` that no file holds (a fitted model), its surface
spring as ``kind = "linear"`` with its 6x6 ``G``.

Numbers are written as Python's shortest round-trip form (they read back bit for bit).
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np

from rbk_sym.io.schema import SCHEMA, Section
from rbk_sym.marine.craft import MarineCraft
from rbk_sym.marine.restoring import Submerged, Surface
from rbk_sym.marine.vessel import Vessel
from rbk_sym.validation import check_text

__all__ = ["vessel_file", "vessel_toml"]


def _toml(v: Any) -> str:
    """A TOML value: a string, a bool, a number or an array of them (inline)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return (
            repr(v) if np.isfinite(v) else ("nan" if np.isnan(v) else ("inf" if v > 0 else "-inf"))
        )
    if isinstance(v, str):
        # a JSON string is a TOML basic string, but for DEL, which TOML wants escaped
        return json.dumps(v, ensure_ascii=False).replace("\x7f", "\\u007f")
    if isinstance(v, list):
        return "[" + ", ".join(_toml(x) for x in v) + "]"
    raise ValueError(f"{v!r}: no TOML form here")


def _table(section: Section, table: dict[str, Any], header: str) -> list[str]:
    """``header`` and the table's keys in the schema's order, each with its unit."""
    out = [header] if header else []
    for key in section.keys:
        if key.name not in table or isinstance(table[key.name], dict):
            continue
        value = table[key.name]
        if isinstance(value, list) and value and all(isinstance(x, dict) for x in value):
            continue  # an array of tables: written after the table
        unit = f"  # {key.unit}" if key.unit else ""
        out.append(f"{key.name} = {_toml(value)}{unit}")
    return out


#: The arrays of tables within a section, written after it
_NESTED = {"rigid_body": ("components",), "dp_level1": ("thrusters", "generators")}


def vessel_file(vessel: Vessel) -> str:
    """The vessel file of a vessel read from one: its tables as read, in the schema's order.

    ``ValueError`` for a vessel built in code (it has no tables: :func:`vessel_toml` writes its
    model).
    """
    data = vessel.data
    if data is None:
        raise ValueError(f"vessel {vessel.name!r}: not read from a file (write its model instead)")
    out = _table(SCHEMA[""], data, "")
    for key in SCHEMA[""].keys:
        value = data.get(key.name)
        if isinstance(value, dict):
            out += ["", *_table(SCHEMA[key.name], value, f"[{key.name}]")]
            for sub in _NESTED.get(key.name, ()):
                for part in value.get(sub, []):
                    name = f"{key.name}.{sub}"
                    out += ["", *_table(SCHEMA[name], part, f"[[{name}]]")]
        elif isinstance(value, list) and key.name in ("actuators", "sensors"):
            for item in value:
                out += ["", *_table(SCHEMA[key.name], item, f"[[{key.name}]]")]
    return "\n".join(out) + "\n"


def _num(x: float) -> str:
    return f"{float(x) + 0.0:.17g}"


def _vec(v: np.ndarray) -> str:
    return "[" + ", ".join(_num(x) for x in np.asarray(v, dtype=float).ravel()) + "]"


def _mat(A: np.ndarray) -> str:
    rows = [_vec(r) for r in np.asarray(A, dtype=float)]
    return "[" + (",\n" + " " * 4).join(rows) + "]"


def _diag_only(A: np.ndarray) -> bool:
    return not np.any(A - np.diag(np.diag(A)))


def vessel_toml(
    name: str,
    craft: MarineCraft,
    *,
    description: str = "",
    triangle: bool = True,
    comments: tuple[str, ...] = (),
) -> str:
    """The TOML text of a vessel file for ``craft`` (with ``#`` comment lines first)."""
    b = craft.body
    out = [f"# {' '.join(c.splitlines())}" for c in comments]  # a line break must not end a comment
    out += [f"name = {_toml(check_text(name, 'name'))}"]
    if description:
        out.append(f"description = {_toml(check_text(description, 'description'))}")
    out += [
        "",
        "[rigid_body]",
        f"mass = {_num(b.m)}                  # kg",
        f"r_bg = {_vec(b.r_bg)}   # m",
        f"inertia_cg = {_mat(b.I_g)}   # kg m^2, about the CG",
    ]
    if not triangle:
        out.append("enforce_triangle_inequality = false")
    if np.any(craft.M_A):
        key, val = (
            ("diagonal", _vec(np.diag(craft.M_A)))
            if _diag_only(craft.M_A)
            else ("matrix", _mat(craft.M_A))
        )
        out += ["", "[added_mass]", f"{key} = {val}"]
    if np.any(craft.D) or np.any(craft.d_quad):
        out += ["", "[damping]"]
        if np.any(craft.D):
            key, val = (
                ("linear_diagonal", _vec(np.diag(craft.D)))
                if _diag_only(craft.D)
                else ("linear", _mat(craft.D))
            )
            out.append(f"{key} = {val}")
        if np.any(craft.d_quad):
            out.append(f"quadratic_diagonal = {_vec(craft.d_quad)}")
    rs = craft.restoring
    if isinstance(rs, Submerged):
        out += [
            "",
            "[restoring]",
            'kind = "submerged"',
            f"weight = {_num(rs.weight)}",
            f"buoyancy = {_num(rs.buoyancy)}",
            f"r_bb = {_vec(rs.r_bb)}",
        ]
    elif isinstance(rs, Surface):
        out += ["", "[restoring]", 'kind = "linear"', f"G = {_mat(rs.G)}"]
        if rs.payload is not None:
            out += [
                f"payload_mass = {_num(rs.payload[0])}",
                f"payload_position = {_vec(rs.payload[1])}",
            ]
    if np.any(craft.v_c_ned) or craft.current_form != "exact":
        out += ["", "[current]", f"velocity_ned = {_vec(craft.v_c_ned)}"]
        out += [f'form = "{craft.current_form}"'] if craft.current_form != "exact" else []
    if not craft.coriolis or craft.kinematics != "exact":
        out += ["", "[model]"] + (["coriolis = false"] if not craft.coriolis else [])
        out += [f'kinematics = "{craft.kinematics}"'] if craft.kinematics != "exact" else []
    cf = craft.crossflow
    if cf is not None:
        out += ["", "[crossflow_drag]", f"length = {_num(cf.length)}", f"draft = {_num(cf.draft)}",
                f"cd = {_num(cf.cd)}", f"strips = {cf.strips}", f"rho = {_num(cf.rho)}",
                f"heave_pitch = {'true' if cf.heave_pitch else 'false'}"]  # fmt: skip
        out += [f"diameter = {_num(cf.diameter)}"] if cf.diameter is not None else []
        out += [f'integral = "{cf.integral}"'] if cf.integral != "strips" else []
    return "\n".join(out) + "\n"
