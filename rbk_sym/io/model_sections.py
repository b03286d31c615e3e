"""Vessel-file sections of the force models: ``[crossflow_drag]``, ``[model]``, a payload.

``[crossflow_drag]`` (:mod:`rbk_sym.marine.crossflow`)::

    [crossflow_drag]
    length = 2.0          # m, the hull's length
    draft = 0.195         # m
    cd = 1.2              # 2-D cross-flow drag coefficient; or instead beam = 0.25 (m): C_d
                          # from Hoerner's curve at B / 2T (rbk_sym.marine.curves.hoerner)
    strips = 20           # optional (default 20): strips, evaluated at strips + 1 stations
    rho = 1025.0          # optional, kg/m^3
    heave_pitch = true    # optional (default true): also heave and pitch from w - x q
    diameter = 0.19       # optional, m: a cylinder hull, C_d from its curve at the cross-flow
                          # speed (MSS's 'cylinder' model); cd is then a factor (default 1)
    integral = "strips"   # optional: "strips" (MSS's sum) or "exact" (the integrals)

``[hull_lift_drag]`` (:class:`~rbk_sym.marine.hull.LiftDrag`)::

    span = 0.19           # m, the hull's diameter
    area = 0.2128         # m^2, planform area
    cd0 = 0.0559          # parasitic drag coefficient
    oswald = 0.3          # optional (default 0.3): Oswald's efficiency
    rho = 1026.0          # optional, kg/m^3

In ``[damping]``: ``surge_blend`` (``[Xu, Xuu]``, MSS forceSurgeDamping.m) and
``surge_crossover`` (m/s), :class:`~rbk_sym.marine.hull.SurgeBlend`; ``fade_surge_rate``
(s/m) and ``fade_speed`` (``"horizontal"``, default, or ``"mss_remus100"``),
:class:`~rbk_sym.marine.hull.DampingFade`. In ``[added_mass]``:
``coriolis_zero = [[5, 3], [3, 5]]``, entries (1-based, as the book's ``C_A`` entries) of
``C_A(nu_r)`` taken as zero (MSS ``remus100.m``'s Munk moments).

``[current]``: ``velocity_ned = [vx, vy, vz]`` (m/s, constant in {n}); ``form`` ``"exact"``
(``R^T v_c``, default), ``"planar"`` (the heading only, MSS ``otter.m``; ``vz`` must be 0) or
``"planar_yaw"`` (also its derivative from the yaw rate only, and ``vz`` MSS's ``w_c`` along body
z, unrotated: ``nu_c = [u_c, v_c, w_c, 0, 0, 0]``, MSS ``remus100.m`` and ``npsauv.m``).

``[model]``::

    coriolis = false      # optional (default true): no C_RB(nu) nu and C_A(nu_r) nu_r, as the
                          # linear DP model of Fossen, Sagatun and Sorensen (1996) (MSS supply.m)
    kinematics = "trim_shifted"   # optional (default "exact", J(eta) nu): MSS otter.m's
                          # J(eta - eta_0) nu, roll and pitch less the payload's trim
                          # (rbk_sym.marine.trim; needs a surface payload)

and in ``[restoring]`` (``surface`` or ``linear``): ``payload_mass``, ``payload_position``, a
payload's weight on the springs as MSS ``otter.m`` applies it
(:class:`~rbk_sym.marine.restoring.Surface`).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from rbk_sym.io.schema import CURRENT_FORMS, SCHEMA
from rbk_sym.marine.actuators import Actuator, Actuators
from rbk_sym.marine.coefficients import INPUTS, Coefficients
from rbk_sym.marine.crossflow import CrossFlow
from rbk_sym.marine.curves import hoerner
from rbk_sym.marine.hull import FADE_SPEEDS, DampingFade, LiftDrag, SurgeBlend
from rbk_sym.marine.trim import KINEMATICS
from rbk_sym.validation import check_mass, check_table, check_vector

__all__ = [
    "CURRENT_FORMS",
    "PAYLOAD_KEYS",
    "coefficient_inputs",
    "parse_c_a",
    "parse_c_a_zero",
    "parse_crossflow",
    "parse_current",
    "parse_fade",
    "parse_lift_drag",
    "parse_model",
    "parse_payload",
    "parse_surge_blend",
]


def parse_crossflow(t: Any) -> CrossFlow:
    """The checked section (``ValueError`` naming the field)."""
    check_table(t, "crossflow_drag", SCHEMA["crossflow_drag"].allowed())
    vals = {}
    diameter = check_mass(t["diameter"], "crossflow_drag.diameter") if "diameter" in t else None
    if diameter is not None:
        vals["cd"] = check_mass(t.get("cd", 1.0), "crossflow_drag.cd")
    if "beam" in t and ("cd" in t or diameter is not None):
        raise ValueError("crossflow_drag.beam: not with cd or diameter (it gives C_d)")
    integral = t.get("integral", "strips")
    if integral not in ("strips", "exact"):
        raise ValueError(f'crossflow_drag.integral: must be "strips" or "exact" (got {integral!r})')
    for key in ("length", "draft", "cd"):
        if key in vals or (key == "cd" and "beam" in t):
            continue
        if key not in t:
            raise ValueError(f"crossflow_drag.{key}: missing required key")
        vals[key] = check_mass(t[key], f"crossflow_drag.{key}")  # finite and > 0
    if "beam" in t:
        vals["cd"] = hoerner(check_mass(t["beam"], "crossflow_drag.beam"), vals["draft"])
    strips = t.get("strips", 20)
    if isinstance(strips, bool) or not isinstance(strips, int) or not 1 <= strips <= 1000:
        raise ValueError(
            f"crossflow_drag.strips: must be an integer from 1 to 1000 (got {strips!r})"
        )
    rho = check_mass(t.get("rho", 1025.0), "crossflow_drag.rho")
    hp = t.get("heave_pitch", True)
    if not isinstance(hp, bool):
        raise ValueError("crossflow_drag.heave_pitch: must be true or false")
    return CrossFlow(
        length=vals["length"],
        draft=vals["draft"],
        cd=vals["cd"],
        rho=rho,
        strips=strips,
        heave_pitch=hp,
        diameter=diameter,
        integral=integral,
    )


def parse_lift_drag(t: Any) -> LiftDrag:
    """The ``[hull_lift_drag]`` section, checked."""
    s = SCHEMA["hull_lift_drag"]
    check_table(t, "hull_lift_drag", s.allowed(), required=s.required())
    vals = {key: check_mass(t[key], f"hull_lift_drag.{key}") for key in ("span", "area", "cd0")}
    e = check_mass(t.get("oswald", 0.3), "hull_lift_drag.oswald")
    if e > 1:
        raise ValueError(f"hull_lift_drag.oswald: must be in (0, 1] (got {e!r})")
    rho = check_mass(t.get("rho", 1026.0), "hull_lift_drag.rho")
    return LiftDrag(vals["span"], vals["area"], vals["cd0"], e, rho)


def parse_fade(t: dict[str, Any]) -> DampingFade | None:
    """``fade_surge_rate`` and ``fade_speed`` of ``[damping]``, or None."""
    if "fade_surge_rate" not in t:
        if "fade_speed" in t:
            raise ValueError("damping.fade_speed: only with fade_surge_rate")
        return None
    rate = check_mass(t["fade_surge_rate"], "damping.fade_surge_rate")
    speed = t.get("fade_speed", "horizontal")
    if speed not in FADE_SPEEDS:
        raise ValueError(f"damping.fade_speed: must be one of {', '.join(FADE_SPEEDS)}")
    return DampingFade(rate, speed)


def parse_surge_blend(t: dict[str, Any], D: np.ndarray) -> SurgeBlend | None:
    """``surge_blend`` and ``surge_crossover`` of ``[damping]``, or None (``D_11`` must be 0)."""
    if "surge_blend" not in t:
        if "surge_crossover" in t:
            raise ValueError("damping.surge_crossover: only with surge_blend")
        return None
    Xu, Xuu = check_vector(t["surge_blend"], 2, "damping.surge_blend")  # <= 0: the schema's range
    if D[0, 0] != 0:
        raise ValueError(
            "damping.surge_blend: the blend is the surge damping; linear[0][0] must be 0"
        )
    u_cross = check_mass(t.get("surge_crossover", 2.0), "damping.surge_crossover")
    return SurgeBlend(float(Xu), float(Xuu), float(u_cross))


def parse_c_a(t: dict[str, Any]) -> dict[str, Any]:
    """``coriolis_zero`` and ``coriolis`` (false: no ``C_A(nu_r) nu_r``) of ``[added_mass]``."""
    c = t.get("coriolis", True)
    if not isinstance(c, bool):
        raise ValueError("added_mass.coriolis: must be true or false")
    return {"c_a_zero": parse_c_a_zero(t), "added_mass_coriolis": c}


def coefficient_inputs(co: Coefficients, given: Actuators | None) -> Actuators:
    """The inputs of a ``[coefficients]`` model as actuators whose forces are its own."""
    if given is not None:
        raise ValueError("actuators: not with [coefficients] (its form defines the inputs)")
    d, n = float(np.radians(co.delta_max_deg)), co.n_max
    items = tuple(
        Actuator(
            name=name.split(".")[0],
            kind="screw" if name.endswith(".n") else "fin",
            position=np.zeros(3),
            angle=0.0,
            thrust_min=-n if name.endswith(".n") else -d,
            thrust_max=n if name.endswith(".n") else d,
        )
        for name in INPUTS
    )
    return Actuators(items, joint=co)


def parse_c_a_zero(t: dict[str, Any]) -> tuple[tuple[int, int], ...]:
    """``coriolis_zero`` of ``[added_mass]``: 1-based pairs, returned 0-based."""
    z = t.get("coriolis_zero", [])
    ok = isinstance(z, list) and all(
        isinstance(e, list) and len(e) == 2
        and all(isinstance(i, int) and not isinstance(i, bool) and 1 <= i <= 6 for i in e)
        for e in z
    )  # fmt: skip
    if not ok:
        raise ValueError(
            "added_mass.coriolis_zero: must be a list of [i, j] pairs of integers 1 to 6"
        )
    return tuple((i - 1, j - 1) for i, j in z)


def parse_current(t: dict[str, Any]) -> dict[str, Any]:
    """The ``[current]`` section as :class:`~rbk_sym.marine.craft.MarineCraft` keywords."""
    s = SCHEMA["current"]
    check_table(t, "current", s.allowed(), required=s.required())
    form = t.get("form", "exact")
    if form not in CURRENT_FORMS:
        raise ValueError(f"current.form: must be one of {', '.join(CURRENT_FORMS)} (got {form!r})")
    v_c = check_vector(t["velocity_ned"], 3, "current.velocity_ned")
    if form == "planar" and v_c[2] != 0.0:
        raise ValueError(
            f'current.velocity_ned[2]: form = "planar" has no vertical current (got {v_c[2]!r} '
            'm/s); give 0, or form = "exact"'
        )
    return {"v_c_ned": v_c, "current_form": form}


def parse_model(t: Any) -> dict[str, Any]:
    """The ``[model]`` options as :class:`~rbk_sym.marine.craft.MarineCraft` keywords."""
    check_table(t, "model", SCHEMA["model"].allowed())
    c = t.get("coriolis", True)
    if not isinstance(c, bool):
        raise ValueError("model.coriolis: must be true or false")
    k = t.get("kinematics", "exact")
    if k not in KINEMATICS:
        raise ValueError(f'model.kinematics: must be "exact" or "trim_shifted" (got {k!r})')
    return {"coriolis": c, "kinematics": k}


PAYLOAD_KEYS = ("payload_mass", "payload_position")


def parse_payload(t: dict[str, Any]) -> tuple[float, np.ndarray] | None:
    """A payload's weight on the springs (``[restoring]``), or None."""
    given = [k for k in PAYLOAD_KEYS if k in t]
    if not given:
        return None
    if len(given) == 1:
        raise ValueError(f"restoring.{given[0]}: give payload_mass and payload_position together")
    m = check_mass(t["payload_mass"], "restoring.payload_mass")
    return m, check_vector(t["payload_position"], 3, "restoring.payload_position")
