"""The vessel-file values an output-error fit sets free, by key: ``damping.linear_diagonal[1]``.

A key is ``<section>.<field>`` with ``[i]`` (and ``[j]``) for an entry of an array, indices
0-based as in the file's arrays (``damping.linear_diagonal[1]`` is ``-Y_v``). What a key does to
the model is found by the vessel parser itself, the one reader of vessel files: the vessel is
written (:func:`rbk_sym.io.writer.vessel_file`), the key's value moved, the text read back, and
the models compared. A key may change ``M_A``, ``D``, the quadratic damping (affinely: every
key of ``[added_mass]`` and ``[damping]``) and the cross-flow ``C_d`` (``crossflow_drag.cd``, or
``crossflow_drag.beam`` through Hoerner's curve); one that changes anything else (the rigid
body, the restoring forces, ...) is refused, naming what it changes.
"""

from __future__ import annotations

import copy
import re
import warnings
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from rbk_sym.backend import Backend, Expr
from rbk_sym.errors import InputWarning
from rbk_sym.marine.curves import HOERNER, interp1
from rbk_sym.marine.vessel import Vessel

__all__ = ["FreeKey", "free_keys", "with_values"]

_SEGMENT = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)((?:\[\d+\])*)$")
#: The model's terms a free key may move
TERMS = ("M_A", "D", "d_quad", "cd")
#: Moves of a value that find its effect (relative, and absolute for a zero value)
_STEP = 0.25


@dataclass(frozen=True)
class FreeKey:
    """A free value: its key, path in the file's tables, value there, and effect on the model.

    ``slopes[term]``: d term / d value (the key moves ``term`` affinely), or ``hoerner``: the
    value is the cross-flow beam and ``C_d = hoerner(value / (2 draft))``.
    """

    key: str
    path: tuple[str | int, ...]
    value: float
    slopes: dict[str, np.ndarray]
    hoerner_draft: float | None = None
    #: The DOFs (0-based, of u..r) whose rows or columns the key moves
    dofs: tuple[int, ...] = ()

    def move(self, b: Backend, theta: Expr, terms: dict[str, Expr]) -> None:
        """Move ``terms`` (expressions of :data:`TERMS`) from the file's value to ``theta``."""
        if self.hoerner_draft is not None:
            terms["cd"] = interp1(b, theta / (2 * self.hoerner_draft), HOERNER)
        for name, s in self.slopes.items():
            terms[name] = terms[name] + b.const(s if s.size > 1 else float(s[0])) * (
                theta - self.value
            )


def _path(key: str) -> tuple[str | int, ...]:
    segments = key.split(".")
    if len(segments) < 2 or not all(_SEGMENT.match(x) for x in segments):
        raise ValueError(
            f"free: {key!r} is not a vessel-file key (<section>.<field>[i], e.g. "
            "damping.linear_diagonal[1], added_mass.diagonal[5], crossflow_drag.beam)"
        )
    out: list[str | int] = []
    for x in segments:
        m = _SEGMENT.match(x)
        assert m is not None
        out += [m.group(1), *(int(i) for i in re.findall(r"\[(\d+)\]", m.group(2)))]
    return tuple(out)


def _get(data: dict[str, Any], path: tuple[str | int, ...], key: str) -> float:
    v: Any = data
    for i, p in enumerate(path):
        where = key if i == len(path) - 1 else ".".join(str(x) for x in path[: i + 1])
        if isinstance(p, str):
            if not isinstance(v, dict) or p not in v:
                raise ValueError(f"free: {key}: the vessel file has no {where}")
        elif not isinstance(v, list) or p >= len(v):
            n = len(v) if isinstance(v, list) else 0
            raise ValueError(f"free: {key}: index {p} is out of range (the array has {n})")
        v = v[p]
    if isinstance(v, bool) or not isinstance(v, int | float):
        raise ValueError(f"free: {key}: names {type(v).__name__}, not a number")
    return float(v)


def _set(data: dict[str, Any], path: tuple[str | int, ...], value: float) -> None:
    v: Any = data
    for p in path[:-1]:
        v = v[p]
    v[path[-1]] = value


def with_values(vessel: Vessel, values: dict[tuple[str | int, ...], float]) -> Vessel:
    """``vessel`` with the values at ``values``' paths, written and read back (one parser)."""
    from rbk_sym.io.vessel import parse_vessel
    from rbk_sym.io.writer import vessel_file

    if vessel.data is None:
        raise ValueError(f"vessel {vessel.name!r}: not read from a file; nothing to set free")
    data = copy.deepcopy(vessel.data)
    for path, v in values.items():
        _set(data, path, float(v))
    return parse_vessel(vessel_file(replace(vessel, data=data)), vessel.source)


def _terms(v: Vessel) -> dict[str, np.ndarray]:
    c = v.model
    cd = np.array([c.crossflow.cd]) if c.crossflow is not None else np.zeros(1)
    return {"M_A": c.M_A, "D": c.D, "d_quad": c.d_quad, "cd": cd}


def _without_cd(c: Any) -> Any:
    return None if c is None else replace(c, cd=0.0)


def _others(a: Vessel, b: Vessel) -> list[str]:
    """What differs between two vessels' models besides :data:`TERMS`."""
    ca_, cb = a.model, b.model
    out = []
    if not np.array_equal(np.asarray(a.body.to_p(), float), np.asarray(b.body.to_p(), float)):
        out.append("the rigid body")
    if repr(ca_.restoring) != repr(cb.restoring):
        out.append("the restoring forces")
    if repr(a.actuators) != repr(b.actuators):
        out.append("the actuators")
    if repr(_without_cd(ca_.crossflow)) != repr(_without_cd(cb.crossflow)):
        out.append("the cross-flow drag's form")
    for f in ("lift_drag", "damping_fade", "surge_blend", "coefficients", "v_c_ned"):
        if repr(getattr(ca_, f)) != repr(getattr(cb, f)):
            out.append(f)
    return out


def _one(vessel: Vessel, key: str) -> FreeKey:
    path = _path(key)
    assert vessel.data is not None
    v0 = _get(vessel.data, path, key)
    h = _STEP * (abs(v0) if v0 != 0 else 1.0)
    try:
        with warnings.catch_warnings():  # probes of what the key moves, not vessels of the user's
            warnings.simplefilter("ignore", InputWarning)
            v1, v2 = with_values(vessel, {path: v0 + h}), with_values(vessel, {path: v0 + 2 * h})
    except ValueError as e:
        raise ValueError(f"free: {key}: cannot be moved from {v0!r} ({e})") from None
    other = _others(vessel, v1)
    if other:
        raise ValueError(
            f"free: {key}: moves {', '.join(other)}; free keys move the added mass, the damping "
            "or the cross-flow drag (added_mass.*, damping.*, crossflow_drag.cd|beam)"
        )
    t0, t1, t2 = _terms(vessel), _terms(v1), _terms(v2)
    slopes = {n: (t1[n] - t0[n]) / h for n in TERMS if not np.array_equal(t0[n], t1[n])}
    if not slopes:
        raise ValueError(f"free: {key}: does not change the model")
    draft = None
    if key == "crossflow_drag.beam" and set(slopes) == {"cd"}:
        draft = float(vessel.data["crossflow_drag"]["draft"])
        slopes = {}
    else:
        for n, s in slopes.items():
            if not np.allclose(t2[n] - t1[n], s * h, rtol=1e-9, atol=1e-12 * np.abs(t0[n]).max()):
                raise ValueError(f"free: {key}: moves {n} non-linearly; it cannot be fitted here")
    dofs = sorted({int(i) for s in slopes.values() if s.ndim for i in np.argwhere(s != 0).ravel()})
    if draft is not None or "cd" in slopes:
        dofs = [1, 2, 4, 5]  # the cross-flow drag acts in sway, heave, pitch and yaw
    return FreeKey(key, path, v0, slopes, draft, tuple(dofs))


def free_keys(vessel: Vessel, keys: list[str]) -> tuple[FreeKey, ...]:
    """The keys checked against ``vessel``'s file (``ValueError`` naming a bad one)."""
    if not keys:
        raise ValueError("free: give at least one key (e.g. damping.linear_diagonal[1])")
    dup = next((k for k in keys if keys.count(k) > 1), None)
    if dup is not None:
        raise ValueError(f"free: {dup} is given twice")
    return tuple(_one(vessel, k) for k in keys)
