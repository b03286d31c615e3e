"""Vessel-file sections of the force models: ``[crossflow_drag]``, ``[model]``, a payload.

``[crossflow_drag]`` (:mod:`rbk_sym.marine.crossflow`)::

    [crossflow_drag]
    length = 2.0          # m, the hull's length
    draft = 0.195         # m
    cd = 1.2              # 2-D cross-flow drag coefficient (e.g. Hoerner's curve at B / 2T)
    strips = 20           # optional (default 20): strips, evaluated at strips + 1 stations
    rho = 1025.0          # optional, kg/m^3
    heave_pitch = true    # optional (default true): also heave and pitch from w - x q

``[model]``::

    coriolis = false      # optional (default true): no C_RB(nu) nu and C_A(nu_r) nu_r, as the
                          # linear DP model of Fossen, Sagatun and Sorensen (1996) (MSS supply.m)

and in ``[restoring]`` (``surface`` or ``linear``): ``payload_mass``, ``payload_position``, a
payload's weight on the springs as MSS ``otter.m`` applies it
(:class:`~rbk_sym.marine.restoring.Surface`).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from rbk_sym.marine.crossflow import CrossFlow
from rbk_sym.validation import check_mass, check_vector

__all__ = ["PAYLOAD_KEYS", "parse_crossflow", "parse_model", "parse_payload"]

_KEYS = {"length", "draft", "cd", "strips", "rho", "heave_pitch"}


def parse_crossflow(t: Any) -> CrossFlow:
    """The checked section (``ValueError`` naming the field)."""
    if not isinstance(t, dict):
        raise ValueError("crossflow_drag: must be a table ([crossflow_drag])")
    unknown = sorted(set(t) - _KEYS)
    if unknown:
        raise ValueError(
            f"crossflow_drag.{unknown[0]}: unknown key (allowed: {', '.join(sorted(_KEYS))})"
        )
    vals = {}
    for key in ("length", "draft", "cd"):
        if key not in t:
            raise ValueError(f"crossflow_drag.{key}: missing required key")
        vals[key] = check_mass(t[key], f"crossflow_drag.{key}")  # finite and > 0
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
        vals["length"],
        vals["draft"],
        vals["cd"],
        rho,
        strips,
        hp,
    )


def parse_model(t: Any) -> dict[str, Any]:
    """The ``[model]`` options as :class:`~rbk_sym.marine.craft.MarineCraft` keywords."""
    if not isinstance(t, dict):
        raise ValueError("model: must be a table ([model])")
    unknown = sorted(set(t) - {"coriolis"})
    if unknown:
        raise ValueError(f"model.{unknown[0]}: unknown key (allowed: coriolis)")
    c = t.get("coriolis", True)
    if not isinstance(c, bool):
        raise ValueError("model.coriolis: must be true or false")
    return {"coriolis": c}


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
