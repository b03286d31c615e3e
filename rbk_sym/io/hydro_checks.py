"""The one validator of a vessel's hydrodynamic data, whatever file it was read from.

``import-hydro`` (MSS's MAT files) and every reader of rbk-sym's NPZ files (``load_hydro``,
``[waves] hydro``) run :func:`check_hydro` on what they read, so a table that would make the sea
NaN, a CasADi assertion or a silently wrong load is refused in one line naming the file and the
field:

- ``headings`` (rad): at least one, finite, strictly increasing, within [0, 2 pi];
- ``velocities`` (m/s): at least one, finite, at least 0;
- each table's ``w`` (rad/s): at least two, finite, above 0 and strictly increasing; ``amp``
  ``[6, w, headings, speeds]`` with as many headings as ``headings`` and at least as many
  speeds as ``velocities`` (MSS keeps room for 10), real, finite and at most
  :data:`MAX_AMPLITUDE` in size; ``phase`` (rad) of the same shape, finite;
- ``main``: every entry a finite number (or numbers); ``g`` (if given) within
  :data:`G_RANGE`; ``Lpp``, ``B``, ``T``, ``m`` and ``rho`` (if given) above 0.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from rbk_sym.marine.hydro import RAO, HydroData

__all__ = ["G_RANGE", "MAX_AMPLITUDE", "check_axes", "check_hydro", "check_table_arrays"]

#: The largest size of a table entry: a 1e9 kg ship's force RAOs are below 1e10 N/m
MAX_AMPLITUDE = 1e13
#: Gravity (m/s^2) on Earth, with room for rounding (MSS takes 9.81, or its latitude's)
G_RANGE = (9.7, 9.9)
_POSITIVE = ("Lpp", "B", "T", "m", "rho")


def _vector(src: str, field: str, a: Any, least: int) -> np.ndarray:
    v = np.asarray(a)
    if np.iscomplexobj(v):
        raise ValueError(f"{src}: {field}: must be real (got complex numbers)")
    try:
        v = v.astype(float).ravel()
    except (TypeError, ValueError):
        raise ValueError(f"{src}: {field}: must be numbers") from None
    if v.size < least:
        raise ValueError(f"{src}: {field}: needs at least {least} entries (got {v.size})")
    if not np.all(np.isfinite(v)):
        raise ValueError(f"{src}: {field}: holds non-finite values")
    return v


def _increasing(src: str, field: str, v: np.ndarray) -> None:
    if np.any(np.diff(v) <= 0):
        k = int(np.flatnonzero(np.diff(v) <= 0)[0]) + 1
        raise ValueError(f"{src}: {field}[{k}]: must increase ({v[k]!r} after {v[k - 1]!r})")


def check_table_arrays(src: str, name: str, w: Any, amp: Any, phase: Any,
                       n_headings: int, n_speeds: int) -> RAO:  # fmt: skip
    """One table ``name`` (``forceRAO``, ``motionRAO``, ``driftfrc``) checked, as an :class:`RAO`.

    ``name`` as the message names it (``vessel.forceRAO`` for MSS's structure).
    """
    wv = _vector(src, f"{name}.w", w, 2)
    if np.any(wv <= 0):
        raise ValueError(f"{src}: {name}.w: frequencies must be above 0 rad/s")
    _increasing(src, f"{name}.w", wv)
    tables: list[np.ndarray | None] = []
    for part, a in (("amp", amp), ("phase", phase)):
        if a is None:
            tables.append(None)
            continue
        arr = np.asarray(a)
        if np.iscomplexobj(arr):
            raise ValueError(f"{src}: {name}.{part}: must be real (got complex numbers)")
        try:
            arr = arr.astype(float)
        except (TypeError, ValueError):
            raise ValueError(f"{src}: {name}.{part}: must be numbers") from None
        want = f"[6, {wv.size} frequencies, {n_headings} headings, {n_speeds} or more speeds]"
        if (arr.ndim != 4 or arr.shape[:3] != (6, wv.size, n_headings)
                or arr.shape[3] < n_speeds):  # fmt: skip
            raise ValueError(f"{src}: {name}.{part}: must be {want} (got {list(arr.shape)})")
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"{src}: {name}.{part}: holds non-finite values")
        if part == "amp" and np.abs(arr).max(initial=0.0) > MAX_AMPLITUDE:
            raise ValueError(f"{src}: {name}.amp: an entry of {np.abs(arr).max():.3g} is beyond "
                             f"{MAX_AMPLITUDE:g} (N/m, N m/m, or per m^2 for drift)")  # fmt: skip
        first = tables[0] if tables else None
        if part == "phase" and first is not None and arr.shape != first.shape:
            raise ValueError(f"{src}: {name}.phase: must have amp's shape {list(first.shape)} "
                             f"(got {list(arr.shape)})")  # fmt: skip
        tables.append(arr)
    assert tables[0] is not None  # amp is given
    return RAO(wv, tables[0], tables[1])


def check_axes(
    src: str, headings: Any, velocities: Any, root: str = ""
) -> tuple[np.ndarray, np.ndarray]:
    """The tables' headings (rad) and speeds (m/s), checked (see the module)."""
    h = _vector(src, f"{root}headings", headings, 1)
    _increasing(src, f"{root}headings", h)
    if h[0] < 0 or h[-1] > 2 * math.pi + 1e-9:
        raise ValueError(f"{src}: {root}headings: must be within [0, 2 pi] rad (MSS's 0 to 350 "
                         "deg)")  # fmt: skip
    speeds = _vector(src, f"{root}velocities", velocities, 1)
    if np.any(speeds < 0):
        raise ValueError(f"{src}: {root}velocities: must be at least 0 m/s")
    return h, speeds


def check_hydro(h: HydroData, src: str, root: str = "") -> HydroData:
    """``h`` if every rule of the module holds (``ValueError`` naming ``src`` and the field).

    ``root`` is put before the fields' names (``"vessel."`` for MSS's structure).
    """
    headings, speeds = check_axes(src, h.headings, h.velocities, root)
    for k, v in h.main.items():
        vals = v if isinstance(v, list) else [v]
        if not vals or not all(isinstance(x, int | float) and not isinstance(x, bool)
                               and math.isfinite(x) for x in vals):  # fmt: skip
            if isinstance(v, str):
                continue  # a name
            raise ValueError(f"{src}: {root}main.{k}: must be a finite number (got {v!r})")
        if k == "g" and not G_RANGE[0] <= float(vals[0]) <= G_RANGE[1]:
            raise ValueError(f"{src}: {root}main.g: must be within {G_RANGE[0]} to {G_RANGE[1]} "
                             f"m/s^2 (got {vals[0]!r})")  # fmt: skip
        if k in _POSITIVE and not float(vals[0]) > 0:
            raise ValueError(f"{src}: {root}main.{k}: must be above 0 (got {vals[0]!r})")
    for name in ("forceRAO", "motionRAO", "driftfrc"):
        t = getattr(h, name)
        if t is not None:
            check_table_arrays(src, f"{root}{name}", t.w, t.amp, t.phase, headings.size,
                               speeds.size)  # fmt: skip
    return h
