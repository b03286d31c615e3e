"""The ``[[rigid_body.components]]`` of a vessel file: the body as a sum of parts (Theorem 3.1).

A loading condition as a naval architect writes it: hull, payload, ballast, equipment, each a
solid shape or given mass properties, combined by :func:`rbk_sym.rigid.composite.combine`::

    [rigid_body]                        # no mass, r_bg or inertia here: they follow
    [[rigid_body.components]]
    name = "hull"                       # unique
    shape = "given"                     # point | box | cylinder | sphere | ellipsoid | given
    mass = 55.0                         # kg
    position = [0.2, 0.0, -0.2]         # its CG in {b} from the CO, m
    radii_of_gyration = [0.432, 0.5, 0.5]   # given: about its CG (or inertia_cg, 3x3)
    [[rigid_body.components]]
    name = "battery"
    shape = "box"
    mass = 20.0
    position = [0.0, 0.0, -0.1]
    size = [0.4, 0.3, 0.2]              # box: side lengths along its x, y, z (m)
    orientation_deg = [0.0, 0.0, 30.0]  # optional: roll, pitch, yaw of its axes in {b}
    # cylinder: radius, length (axis along its x); sphere: radius; ellipsoid: semi_axes

Solids are homogeneous. Each part is checked (mass > 0, dimensions > 0, a given inertia
symmetric and positive definite), then the combined body like any other.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from rbk_sym.io.schema import SCHEMA
from rbk_sym.marine.kinematics import Rzyx
from rbk_sym.rigid.body import RigidBody
from rbk_sym.rigid.composite import SHAPES, Component, combine, shape_inertia
from rbk_sym.validation import (
    check_inertia,
    check_mass,
    check_positive_vector,
    check_table,
    check_text,
    check_vector,
)

__all__ = ["Component", "body_from_components", "budget_text", "mass_budget", "parse_components"]

_GIVEN = ("radii_of_gyration", "inertia_cg")


def _dims(c: dict[str, Any], shape: str, where: str) -> dict[str, Any]:
    dims: dict[str, Any] = {}
    for key in SHAPES[shape]:
        if key not in c:
            raise ValueError(f"{where}.{key}: missing ({shape} takes {', '.join(SHAPES[shape])})")
        n = {"size": 3, "semi_axes": 3}.get(key, 1)
        v = check_positive_vector(c[key] if n > 1 else [c[key]], n, f"{where}.{key}")
        dims[key] = v if n > 1 else float(v[0])
    return dims


def _component(c: Any, k: int, names: set[str]) -> Component:
    where = f"rigid_body.components[{k}]"
    check_table(c, where, header="[[rigid_body.components]]")
    name = check_text(c.get("name"), f"{where}.name")
    if name in names:
        raise ValueError(f"{where}.name: {name!r} is given twice")
    shape = c.get("shape")
    if shape not in (*SHAPES, "given"):
        kinds = ", ".join((*SHAPES, "given"))
        raise ValueError(
            f"rigid_body.components.{name}.shape: must be one of {kinds} (got {shape!r})"
        )
    where = f"rigid_body.components.{name}"
    allowed = SCHEMA["rigid_body.components"].allowed(shape)
    check_table(c, where, allowed, required=("mass", "position"), kind=f"a {shape}")
    m = check_mass(c["mass"], f"{where}.mass")
    r = check_vector(c["position"], 3, f"{where}.position")
    if shape == "given":
        given = [g for g in _GIVEN if g in c]
        if len(given) != 1:
            raise ValueError(f"{where}: give exactly one of radii_of_gyration and inertia_cg")
        if given[0] == "inertia_cg":
            local = check_inertia(c["inertia_cg"], f"{where}.inertia_cg")
        else:
            R = check_positive_vector(c["radii_of_gyration"], 3, f"{where}.radii_of_gyration")
            local = m * np.diag(R**2)
    else:
        local = shape_inertia(shape, m, _dims(c, shape, where))
    att = np.radians(
        check_vector(c.get("orientation_deg", [0.0, 0.0, 0.0]), 3, f"{where}.orientation_deg")
    )
    Rot = np.asarray(Rzyx(*att), dtype=float)  # its axes in {b}
    return Component(name, shape, m, r, Rot @ local @ Rot.T)


def parse_components(items: Any) -> tuple[Component, ...]:
    """The checked parts of ``rigid_body.components`` (``ValueError`` naming the part and field)."""
    if not isinstance(items, list) or not items:
        raise ValueError("rigid_body.components: must be one or more [[rigid_body.components]]")
    names: set[str] = set()
    out = []
    for k, c in enumerate(items):
        comp = _component(c, k, names)
        names.add(comp.name)
        out.append(comp)
    return tuple(out)


def body_from_components(parts: tuple[Component, ...], triangle: bool = True) -> RigidBody:
    """The body the parts make, validated like a body given directly."""
    m, r_bg, I_g = combine(
        [p.mass for p in parts], [p.position for p in parts], [p.inertia for p in parts]
    )
    r = np.asarray(r_bg, dtype=float).ravel().tolist()
    prefix = "rigid_body (from its components): "
    return RigidBody.from_inertia(
        float(m), r, np.asarray(I_g, dtype=float).tolist(), triangle=triangle, prefix=prefix
    )


def mass_budget(parts: tuple[Component, ...] | None, body: RigidBody) -> dict[str, Any]:
    """Each part's mass, share, CG, first moments and inertia about the combined CG; the total.

    ``inertia_at_cg`` is the part's contribution ``I_i - m_i S^2(r_i - r_bg)`` to ``I_g``; the
    contributions add up to the body's ``I_g``. Without parts, the body is the one row.
    """
    r_bg = np.asarray(body.r_bg, dtype=float).ravel()
    rows = parts or (
        Component("body", "given", float(body.m), r_bg, np.asarray(body.I_g, dtype=float)),
    )
    total = float(body.m)
    out = []
    for p in rows:
        d = p.position - r_bg
        contrib = p.inertia + p.mass * (float(d @ d) * np.eye(3) - np.outer(d, d))
        out.append({
            "name": p.name, "shape": p.shape, "mass": p.mass, "share": p.mass / total,
            "position": (p.position + 0.0).tolist(), "moment": (p.mass * p.position + 0.0).tolist(),
            "inertia_cg_own": (p.inertia + 0.0).tolist(), "inertia_at_cg": (contrib + 0.0).tolist(),
        })  # fmt: skip
    return {
        "components": out,
        "total": {"mass": total, "r_bg": (r_bg + 0.0).tolist(),
                  "inertia_cg": (np.asarray(body.I_g, dtype=float) + 0.0).tolist()},
    }  # fmt: skip


def _row(label: str, shape: str, mass: float, share: float, r: Any, inertia: Any) -> str:
    x, y, z = r
    d = np.diag(np.asarray(inertia, dtype=float))
    return (f"{label[:14]:14} {shape:10} {mass:10.4g} {100 * share:6.1f}% {x:8.4g} {y:8.4g} "
            f"{z:8.4g} {d[0]:10.4g} {d[1]:10.4g} {d[2]:10.4g}")  # fmt: skip


def budget_text(vessel_name: str, budget: dict[str, Any], given: bool) -> str:
    """The budget as a table: one line a part, then the total."""
    note = " (the rigid body is given directly, not as components)" if given else ""
    head = (f"{'component':14} {'shape':10} {'mass kg':>10} {'share':>7} {'x m':>8} {'y m':>8} "
            f"{'z m':>8} {'Ixx at CG':>10} {'Iyy at CG':>10} {'Izz at CG':>10}")  # fmt: skip
    lines = [f"vessel: {vessel_name}: mass budget{note}", head]
    for c in budget["components"]:
        lines.append(
            _row(c["name"], c["shape"], c["mass"], c["share"], c["position"], c["inertia_at_cg"])
        )
    t = budget["total"]
    lines.append(_row("total", "", t["mass"], 1.0, t["r_bg"], t["inertia_cg"]))
    I_g = np.asarray(t["inertia_cg"], dtype=float)
    lines.append(
        "Ixx, Iyy, Izz at CG (kg m^2): each part's moment of inertia about the combined "
        "CG (its own plus the parallel-axis term); they add up to the total's"
    )
    lines.append(f"I_g about the CG (kg m^2): {np.array2string(I_g, precision=6, separator=', ')}")
    return "\n".join(lines)
