"""The ``[crossflow_drag]`` section of a vessel file (:mod:`rbk_sym.marine.crossflow`).

Format::

    [crossflow_drag]
    length = 2.0          # m, the hull's length
    draft = 0.195         # m
    cd = 1.2              # 2-D cross-flow drag coefficient (e.g. Hoerner's curve at B / 2T)
    strips = 20           # optional (default 20): strips, evaluated at strips + 1 stations
    rho = 1025.0          # optional, kg/m^3
    heave_pitch = true    # optional (default true): also heave and pitch from w - x q
"""

from __future__ import annotations

from typing import Any

from rbk_sym.marine.crossflow import CrossFlow
from rbk_sym.validation import check_mass

__all__ = ["parse_crossflow"]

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
