"""Vessel files (TOML) and the built-in default vessel.

Format::

    name = "example"
    [rigid_body]
    mass = 1000.0                          # kg
    r_bg = [10.0, 0.0, 1.0]                # m, CG relative to the CO, in {b}
    radii_of_gyration = [10.0, 20.0, 5.0]  # R44, R55, R66 about the CG, m
    # or: inertia_cg = [[Ix, -Ixy, -Ixz], [-Ixy, Iy, -Iyz], [-Ixz, -Iyz, Iz]]  # kg m^2
    # optional: enforce_triangle_inequality = true (default)
    # or instead of mass, r_bg and the inertia: [[rigid_body.components]] (hull, payload,
    # ballast ...: solids or given mass properties; see rbk_sym.io.components_section)

Optional sections (absent means zero), validated like the rigid body::

    [added_mass]          # one of: matrix (6x6 M_A), diagonal (6), derivatives (6x6,
                          # M_A = -it), derivatives_diagonal (X_udot, ..., N_rdot)
    [damping]             # linear (6x6 D) or linear_diagonal (6); quadratic_diagonal (6, >= 0)
    [restoring]           # kind = "submerged": weight, buoyancy (N), r_bb (m)
                          # kind = "surface": displaced_volume (m^3), waterplane_area (m^2),
                          #   GM_T, GM_L (m), r_bf (m, centre of flotation [x, y]), rho (kg/m^3)
                          # kind = "linear": G (6x6, symmetric; g = G eta about the CO)
                          # surface, linear: payload_mass, payload_position (its weight on
                          #   the springs as MSS otter.m applies it; rbk_sym.marine.restoring)
    [crossflow_drag]      # strip theory; see rbk_sym.io.model_sections
    [model]               # coriolis = false: the linear DP model (rbk_sym.io.model_sections)
    [hull_lift_drag]      # a slender hull's lift and drag (rbk_sym.io.model_sections)
    [coefficients]        # a derivative model (rbk_sym.marine.coefficients); its inputs
                          # replace [[actuators]]
    [current]             # velocity_ned = [vx, vy, vz] (m/s, constant in {n}); form = "exact"
                          # (R^T v_c, default), "planar" or "planar_yaw" (model_sections)
    [[actuators]]         # thrusters and propellers, one table each; see
                          # rbk_sym.io.actuator_section

``M_RB + M_A`` must be symmetric positive definite, ``D + D^T`` positive semidefinite (damping
never injects energy) and the quadratic coefficients >= 0.

Every key is checked: a missing, unknown or ill-typed key is a ``ValueError`` that names the
file and the field.
"""

from __future__ import annotations

import tomllib
import warnings
from dataclasses import replace
from importlib import resources
from importlib.resources.abc import Traversable
from pathlib import Path
from typing import Any

import numpy as np

from rbk_sym.errors import InputWarning
from rbk_sym.io import model_sections as ms
from rbk_sym.io.actuator_section import parse_actuators
from rbk_sym.io.components_section import body_from_components, parse_components
from rbk_sym.io.derived import check_derived
from rbk_sym.io.dp_level1_section import parse_dp_level1
from rbk_sym.io.environment_sections import parse_waves, parse_wind
from rbk_sym.io.paths import read_input_text
from rbk_sym.io.ranges import check_ranges
from rbk_sym.io.schema import SCHEMA
from rbk_sym.io.sensor_section import parse_sensors
from rbk_sym.io.vessel_checks import balance, environment_fit
from rbk_sym.marine.coefficients import parse_coefficients
from rbk_sym.marine.craft import MarineCraft
from rbk_sym.marine.fluid_memory import FluidMemory
from rbk_sym.marine.restoring import GRAVITY, G_surface, Submerged, Surface
from rbk_sym.marine.trim import check_kinematics
from rbk_sym.marine.vessel import Vessel
from rbk_sym.rigid.body import RigidBody
from rbk_sym.rigid.composite import Component
from rbk_sym.validation import (
    check_mass,
    check_matrix,
    check_psd,
    check_symmetric,
    check_table,
    check_text,
    check_vector,
)

__all__ = [
    "DEFAULT_VESSEL",
    "SHIPPED_VESSELS",
    "Vessel",
    "load_vessel",
    "parse_vessel",
    "shipped_file",
    "vessel_files",
]

#: Package-data name of the built-in default vessel (the chapter's example).
DEFAULT_VESSEL = "example.toml"

#: The shipped vessels by name: the ``vessels/*.toml`` of the package.
SHIPPED_VESSELS: tuple[str, ...] = tuple(
    sorted(
        f.name.removesuffix(".toml")
        for f in resources.files("rbk_sym").joinpath("vessels").iterdir()
        if f.name.endswith(".toml")
    )
)
_TOP, _RB = SCHEMA[""], SCHEMA["rigid_body"]


def _parse_rigid_body(rb: Any) -> tuple[RigidBody, tuple[Component, ...] | None]:
    rb = check_table(rb, "rigid_body", _RB.allowed())
    if "components" in rb:
        direct = sorted(set(rb) & {"mass", "r_bg", "radii_of_gyration", "inertia_cg"})
        if direct:
            raise ValueError(
                f"rigid_body.{direct[0]}: not with components (the body follows from them)"
            )
        triangle = rb.get("enforce_triangle_inequality", True)
        if not isinstance(triangle, bool):
            raise ValueError("rigid_body.enforce_triangle_inequality: must be true or false")
        parts = parse_components(rb["components"])
        return body_from_components(parts, triangle), parts
    return _direct_body(rb), None


def _direct_body(rb: dict[str, Any]) -> RigidBody:
    check_table(rb, "rigid_body", _RB.allowed(), required=_RB.required())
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


def _one_of(table: dict[str, Any], keys: tuple[str, ...], where: str) -> str | None:
    given = [k for k in keys if k in table]
    if len(given) > 1:
        raise ValueError(f"{where}: give at most one of {', '.join(keys)} (got {', '.join(given)})")
    return given[0] if given else None


def _table(data: dict[str, Any], name: str) -> dict[str, Any] | None:
    t = data.get(name)
    if t is not None and not isinstance(t, dict):
        raise ValueError(f"{name}: must be a table ([{name}])")
    return t


#: The fluid memories shipped (``hydro/NAMEABC.json``, by ``rbk-sym fluid-memory NAME``)
SHIPPED_FLUID_MEMORY = ("semisub",)


def _fluid_memory(t: dict[str, Any], source: str) -> FluidMemory:
    """``added_mass.fluid_memory``: a shipped one's name, or the file beside the vessel file."""
    from rbk_sym.io.fluid_memory_files import load_fluid_memory

    name = check_text(t["fluid_memory"], "added_mass.fluid_memory")
    here = Path(source).parent if not source.startswith("<") else Path.cwd()
    path: Path | Traversable = here / name
    if name in SHIPPED_FLUID_MEMORY and not (here / name).exists():
        path = resources.files("rbk_sym").joinpath("hydro", f"{name}ABC.json")
    try:
        return load_fluid_memory(str(path))
    except ValueError as e:
        raise ValueError(f"added_mass.fluid_memory: {e}") from None


def _parse_added_mass(
    t: dict[str, Any], body: RigidBody, source: str
) -> tuple[np.ndarray, FluidMemory | None]:
    keys = ("matrix", "diagonal", "derivatives", "derivatives_diagonal", "fluid_memory")
    check_table(t, "added_mass", SCHEMA["added_mass"].allowed())
    k = _one_of(t, keys, "added_mass")
    if k is None:
        raise ValueError(f"added_mass: give one of {', '.join(keys)}")
    f = f"added_mass.{k}"
    memory = _fluid_memory(t, source) if k == "fluid_memory" else None
    if memory is not None:
        A = memory.MA
    elif k in ("matrix", "derivatives"):
        A = check_symmetric(check_matrix(t[k], 6, f), f)
    else:
        A = np.diag(check_vector(t[k], 6, f))
    M_A = -A if k.startswith("derivatives") else A
    check_psd(
        np.asarray(body.M_RB(), dtype=float) + M_A, f,
        "M = M_RB + M_A must be symmetric positive definite", strict=True,
    )  # fmt: skip
    return M_A, memory


def _parse_damping(t: dict[str, Any]) -> tuple[np.ndarray, np.ndarray]:
    check_table(t, "damping", SCHEMA["damping"].allowed())
    k = _one_of(t, ("linear", "linear_diagonal"), "damping")
    D = np.zeros((6, 6))
    if k == "linear":
        D = check_matrix(t[k], 6, "damping.linear")
    elif k == "linear_diagonal":
        D = np.diag(check_vector(t[k], 6, "damping.linear_diagonal"))
    if k is not None:
        check_psd(
            D + D.T,
            f"damping.{k}",
            "D + D^T must be positive semidefinite (damping must not inject energy)",
        )
    dq = np.zeros(6)
    if "quadratic_diagonal" in t:
        dq = check_vector(t["quadratic_diagonal"], 6, "damping.quadratic_diagonal")
        bad = [i for i in range(6) if dq[i] < 0]
        if bad:
            raise ValueError(
                f"damping.quadratic_diagonal[{bad[0]}]: must be >= 0 (got {dq[bad[0]]!r})"
            )
    return D, dq


def _positive(t: dict[str, Any], key: str, where: str) -> float:
    return check_mass(t[key], f"{where}.{key}") if key in t else _missing(f"{where}.{key}")


def _missing(field: str) -> float:
    raise ValueError(f"{field}: missing required key")


def _parse_restoring(t: dict[str, Any]) -> Submerged | Surface:
    kind = t.get("kind")
    rs = SCHEMA["restoring"]
    if isinstance(kind, str) and kind in ("submerged", "surface", "linear"):
        check_table(t, "restoring", rs.allowed(kind), required=rs.required(kind))
    if kind == "submerged":
        W = _positive(t, "weight", "restoring")
        B = _positive(t, "buoyancy", "restoring")
        return Submerged(W, B, check_vector(t["r_bb"], 3, "restoring.r_bb"))
    if kind == "surface":
        vals = {
            k: _positive(t, k, "restoring")
            for k in ("displaced_volume", "waterplane_area", "GM_T", "GM_L")
        }
        rho = _positive(t, "rho", "restoring") if "rho" in t else 1025.0
        g = _positive(t, "g", "restoring") if "g" in t else GRAVITY
        r_bf = t["r_bf"]
        r = check_vector(
            r_bf,
            len(r_bf) if isinstance(r_bf, list) and len(r_bf) in (2, 3) else 2,
            "restoring.r_bf",
        )
        G = G_surface(
            rho, g, vals["displaced_volume"], vals["waterplane_area"], vals["GM_T"], vals["GM_L"], r
        )
        return Surface(G, ms.parse_payload(t), g)
    if kind == "linear":
        G = check_symmetric(check_matrix(t["G"], 6, "restoring.G"), "restoring.G")
        return Surface(G, ms.parse_payload(t))
    raise ValueError(f'restoring.kind: must be "submerged", "surface" or "linear" (got {kind!r})')


def _parse_craft(data: dict[str, Any], body: RigidBody, source: str) -> MarineCraft | None:
    if not any(
        k in data
        for k in ("added_mass", "damping", "restoring", "current", "crossflow_drag", "model",
                  "hull_lift_drag", "coefficients")
    ):  # fmt: skip
        return None
    kw: dict[str, Any] = {}
    if (t := _table(data, "added_mass")) is not None:
        kw["M_A"], kw["fluid_memory"] = _parse_added_mass(t, body, source)
        kw.update(ms.parse_c_a(t))
    if (t := _table(data, "damping")) is not None:
        kw["D"], kw["d_quad"] = _parse_damping(t)
        kw["damping_fade"] = ms.parse_fade(t)
        kw["surge_blend"] = ms.parse_surge_blend(t, kw["D"])
    if (t := _table(data, "restoring")) is not None:
        kw["restoring"] = _parse_restoring(t)
    if (t := _table(data, "current")) is not None:
        kw.update(ms.parse_current(t))
    if "crossflow_drag" in data:
        kw["crossflow"] = ms.parse_crossflow(data["crossflow_drag"])
    if "hull_lift_drag" in data:
        kw["lift_drag"] = ms.parse_lift_drag(data["hull_lift_drag"])
    if "coefficients" in data:  # its *dot derivatives give M_A, its derivatives the Munk terms
        if "added_mass" in data:
            raise ValueError("added_mass: not with [coefficients] (its *dot derivatives give M_A)")
        co = kw["coefficients"] = parse_coefficients(data["coefficients"])
        kw["M_A"], kw["added_mass_coriolis"] = co.added_mass(), False
        kw["coriolis"] = co.rigid_body == "chapter"  # npsauv.m's own C_RB terms otherwise
    if "model" in data:
        kw.update(ms.parse_model(data["model"]))
        check_kinematics(kw["kinematics"], kw.get("restoring"))
    return MarineCraft(body=body, **kw)


def parse_vessel(text: str, source: str = "<string>") -> Vessel:
    """Parse and validate a vessel from TOML text; errors are prefixed with ``source``."""
    try:
        try:
            data = tomllib.loads(text)
        except RecursionError:
            raise ValueError("tables or arrays are nested too deeply") from None
        check_table(data, "", _TOP.allowed(), required=_TOP.required())
        check_ranges(data, SCHEMA)
        name = check_text(data["name"], "name")
        description = check_text(data.get("description", ""), "description", empty=True)
        body, parts = _parse_rigid_body(data["rigid_body"])
        craft = _parse_craft(data, body, source)
        check_derived(craft if craft is not None else MarineCraft(body=body))
        actuators = parse_actuators(data["actuators"]) if "actuators" in data else None
        if craft is not None and craft.coefficients is not None:
            actuators = ms.coefficient_inputs(craft.coefficients, actuators)
        sea = parse_waves(data["waves"], source) if "waves" in data else None
        wind = parse_wind(data["wind"]) if "wind" in data else None
        sensors = parse_sensors(data["sensors"]) if "sensors" in data else ()
        dp = parse_dp_level1(data["dp_level1"], actuators, name) if "dp_level1" in data else None
    except tomllib.TOMLDecodeError as e:
        raise ValueError(f"{source}: not valid TOML ({e})") from None
    except ValueError as e:
        raise ValueError(f"{source}: {e}") from None
    try:
        fit = environment_fit(float(body.m), sea, wind)
    except ValueError as e:
        raise ValueError(f"{source}: {e}") from None
    for w in [*balance(data, body), *fit]:
        warnings.warn(InputWarning(f"{source}: {w}"), stacklevel=2)
    rb = data["rigid_body"]
    triangle = bool(rb.get("enforce_triangle_inequality", True))
    return Vessel(
        name=name,
        body=body,
        source=source,
        description=description,
        craft=craft,
        triangle=triangle,
        actuators=actuators,
        components=parts,
        data=data,
        sea=sea,
        wind=wind,
        sensors=sensors,
        dp_level1=dp,
    )


def load_vessel(path: str | Path | None = None) -> Vessel:
    """Load a vessel file, a shipped vessel by name (:data:`SHIPPED_VESSELS`), or the default.

    A path that exists wins over a shipped vessel of the same name.
    """
    if path is None:
        return _shipped(DEFAULT_VESSEL.removesuffix(".toml"))
    name = str(path)
    if not name:
        raise ValueError(f"vessel: must not be empty ({_SHIPPED_HINT})")
    p = Path(name)
    if not p.exists() and not p.is_symlink():
        if name in SHIPPED_VESSELS:
            return _shipped(name)
        raise ValueError(
            f"vessel: {name}: no such file, and not a shipped vessel ({_SHIPPED_HINT})"
        )
    return parse_vessel(read_input_text(p, "vessel", MAX_VESSEL_BYTES), str(p))


MAX_VESSEL_BYTES = 1 << 20  # the largest vessel file read (one is a few kB)
_SHIPPED_HINT = f"shipped: {', '.join(SHIPPED_VESSELS)}; `rbk-sym vessels` lists them"


def vessel_files(vessel: Vessel) -> dict[str, str]:
    """The files ``vessel`` was read from, by what they are: its file and its hydro data.

    Shipped vessels and shipped hydro data are left out (no user file can be either).
    """
    out = {}
    if vessel.source and Path(vessel.source).is_file():
        out["vessel"] = vessel.source
    if vessel.sea is not None and vessel.sea.hydro.path:
        out["waves.hydro"] = vessel.sea.hydro.path
    return out


def shipped_file(name: str) -> Path:
    """The installed file of shipped vessel ``name`` (``rbk_sym/vessels/<name>.toml``)."""
    if name not in SHIPPED_VESSELS:
        raise ValueError(f"vessel: {name!r} is not a shipped vessel ({_SHIPPED_HINT})")
    return Path(str(resources.files("rbk_sym").joinpath("vessels", f"{name}.toml")))


def _shipped(name: str) -> Vessel:
    text = shipped_file(name).read_text("utf-8")
    v = parse_vessel(text, f"<built-in {name}.toml>")
    return replace(v, shipped=name)
