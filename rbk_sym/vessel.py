"""Vessel files (TOML) and the built-in default vessel.

Format::

    name = "example"
    [rigid_body]
    mass = 1000.0                          # kg
    r_bg = [10.0, 0.0, 1.0]                # m, CG relative to the CO, in {b}
    radii_of_gyration = [10.0, 20.0, 5.0]  # R44, R55, R66 about the CG, m
    # or: inertia_cg = [[Ix, -Ixy, -Ixz], [-Ixy, Iy, -Iyz], [-Ixz, -Iyz, Iz]]  # kg m^2
    # optional: enforce_triangle_inequality = true (default)

Every key is checked: a missing, unknown or ill-typed key is a ``ValueError`` that names the
file and the field.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

from rbk_sym.body import RigidBody

__all__ = ["DEFAULT_VESSEL", "Vessel", "load_vessel", "parse_vessel"]

#: Package-data name of the built-in default vessel (the chapter's example).
DEFAULT_VESSEL = "example.toml"

_TOP_KEYS = {"name": True, "description": False, "rigid_body": True}
_RB_KEYS = {"mass", "r_bg", "radii_of_gyration", "inertia_cg", "enforce_triangle_inequality"}


@dataclass(frozen=True, eq=False)
class Vessel:
    """A named vessel: its rigid body and where it was read from."""

    name: str
    body: RigidBody
    source: str
    description: str = ""


def _require_keys(table: dict[str, Any], allowed: set[str], required: set[str], where: str) -> None:
    unknown = sorted(set(table) - allowed)
    if unknown:
        raise ValueError(
            f"{where}{unknown[0]}: unknown key (allowed: {', '.join(sorted(allowed))})"
        )
    missing = sorted(required - set(table))
    if missing:
        raise ValueError(f"{where}{missing[0]}: missing required key")


def _parse_rigid_body(rb: Any) -> RigidBody:
    if not isinstance(rb, dict):
        raise ValueError("rigid_body: must be a table ([rigid_body])")
    _require_keys(rb, _RB_KEYS, {"mass", "r_bg"}, "rigid_body.")
    has_r, has_i = "radii_of_gyration" in rb, "inertia_cg" in rb
    if has_r == has_i:
        raise ValueError(
            "rigid_body: give exactly one of radii_of_gyration and inertia_cg "
            f"(got {'both' if has_r else 'neither'})"
        )
    triangle = rb.get("enforce_triangle_inequality", True)
    if not isinstance(triangle, bool):
        raise ValueError("rigid_body.enforce_triangle_inequality: must be true or false")
    if has_r:
        return RigidBody.from_radii(
            rb["mass"], rb["r_bg"], rb["radii_of_gyration"], triangle=triangle, prefix="rigid_body."
        )
    return RigidBody.from_inertia(
        rb["mass"], rb["r_bg"], rb["inertia_cg"], triangle=triangle, prefix="rigid_body."
    )


def parse_vessel(text: str, source: str = "<string>") -> Vessel:
    """Parse and validate a vessel from TOML text; errors are prefixed with ``source``."""
    try:
        data = tomllib.loads(text)
        _require_keys(data, set(_TOP_KEYS), {k for k, req in _TOP_KEYS.items() if req}, "")
        name = data["name"]
        if not isinstance(name, str) or not name.strip():
            raise ValueError("name: must be a non-empty string")
        description = data.get("description", "")
        if not isinstance(description, str):
            raise ValueError("description: must be a string")
        body = _parse_rigid_body(data["rigid_body"])
    except tomllib.TOMLDecodeError as e:
        raise ValueError(f"{source}: not valid TOML ({e})") from None
    except ValueError as e:
        raise ValueError(f"{source}: {e}") from None
    return Vessel(name=name, body=body, source=source, description=description)


def load_vessel(path: str | Path | None = None) -> Vessel:
    """Load a vessel file, or the built-in default vessel when ``path`` is None."""
    if path is None:
        text = (
            resources.files("rbk_sym")
            .joinpath("vessels")
            .joinpath(DEFAULT_VESSEL)
            .read_text("utf-8")
        )
        return parse_vessel(text, f"<built-in {DEFAULT_VESSEL}>")
    p = Path(path)
    try:
        text = p.read_text("utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise ValueError(f"{p}: cannot read vessel file ({e.__class__.__name__}: {e})") from None
    return parse_vessel(text, str(p))
