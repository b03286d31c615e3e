"""Hydrodynamic data files: MSS's MAT files read, and this project's own NPZ format.

``rbk-sym import-hydro FILE.mat --out DIR`` converts MSS's ``vessel`` structure (MAT v5, as
MSS ships them in ``HYDRO/vessels_shipx`` and ``HYDRO/vessels_wamit``; read by scipy's
``loadmat``) into ``DIR/<name>.npz``, which needs neither MATLAB nor scipy to read:

- ``format``: ``"rbk-sym hydro 2"`` (the version of this layout; format 1 held MSS's yaw drift
  of ShipX data in heave, and is refused with a word to import the MAT file again);
- ``meta``: JSON text: ``name``, ``source``, ``main`` (MSS ``vessel.main``, SI units);
- ``headings`` (rad), ``velocities`` (m/s);
- ``forceRAO_w``, ``forceRAO_amp``, ``forceRAO_phase``; ``motionRAO_*``; ``driftfrc_w``,
  ``driftfrc_amp``: tables ``[DOF, frequency, heading, speed]`` (see :mod:`rbk_sym.marine.hydro`);
- ``array_<name>``: the structure's other arrays as MSS stores them (``MRB``, ``A``, ``B``, ...).

Shipped, converted from MSS (MIT licence, commit 736a3d1): ``supply`` and ``s175`` (ShipX),
``tanker`` (WAMIT): ``load_hydro("supply")``.
"""

from __future__ import annotations

import json
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from rbk_sym.io.atomic import atomic_file
from rbk_sym.io.paths import check_input_file
from rbk_sym.marine.hydro import RAO, HydroData

__all__ = ["FORMAT", "SHIPPED_HYDRO", "load_hydro", "read_mss_mat", "write_hydro"]

FORMAT = "rbk-sym hydro 2"
SHIPPED_HYDRO = ("supply", "s175", "tanker")
_TABLES = ("forceRAO", "motionRAO", "driftfrc")


def _plain(x: Any) -> Any:
    """A MAT value as JSON-able Python: numbers, lists, strings."""
    a = np.asarray(x)
    if a.dtype.kind in "US":
        return str(a.ravel()[0]) if a.size else ""
    v = a.astype(float).ravel()
    return float(v[0]) if v.size == 1 else v.tolist()


def _drift_dofs(src: str, cells: np.ndarray) -> np.ndarray:
    """MSS's mean-drift cells ``amp{1..3}`` (surge, sway, yaw) as a ``[DOF, ...]`` table of 6.

    Both of MSS's readers keep X, Y, N in the first three cells: ``read_veres_WD.m`` ("dof =
    1,2,6", six cells of which the last three stay zero) and ``wamit2vessel.m`` (``amp{3} = Mz``);
    ``plotWD.m`` plots ``amp{3}`` as yaw. Heave, roll and pitch drift are zero.
    """
    if cells.shape[0] == 6 and np.any(cells[3:] != 0):
        raise ValueError(
            f"{src}: vessel.driftfrc.amp{{4..6}}: must be zero (MSS keeps surge, sway, yaw drift "
            "in amp{1..3})"
        )
    full = np.zeros((6, *cells.shape[1:]))
    full[[0, 1, 5]] = cells[:3]
    return full


def _table(src: str, s: Any, name: str) -> RAO | None:
    if s is None:
        return None
    fields = s._fieldnames
    w = np.asarray(s.w, dtype=float).ravel()
    amp_cells = np.asarray(s.amp).ravel()
    drift = name == "driftfrc"
    if amp_cells.size != 6 and not (drift and amp_cells.size == 3):
        raise ValueError(f"{src}: vessel.{name}.amp: must be 6 tables, one a DOF")

    def stack(cells: np.ndarray) -> np.ndarray:
        out = []
        for c in cells:
            a = np.asarray(c, dtype=float)
            a = a.reshape(*a.shape, *([1] * (3 - a.ndim)))  # [w, heading, speed]
            out.append(a)
        return np.stack(out)

    amp = stack(amp_cells)
    if drift:
        amp = _drift_dofs(src, amp)
    phase = stack(np.asarray(s.phase).ravel()) if "phase" in fields else None
    if not (np.all(np.isfinite(amp)) and (phase is None or np.all(np.isfinite(phase)))):
        raise ValueError(f"{src}: vessel.{name}: holds non-finite values")
    return RAO(w, amp, phase)


def read_mss_mat(path: str | Path) -> HydroData:
    """MSS's ``vessel`` structure from a MAT file (``ValueError`` naming what is missing)."""
    try:
        import scipy.io as sio
    except ImportError:  # an optional dependency: say how to get it
        raise ValueError("import-hydro: needs scipy (pip install 'rbk-sym[hydro]')") from None
    p = check_input_file(path, "mat")
    src = str(path)
    try:
        d = sio.loadmat(str(p), squeeze_me=False, struct_as_record=False)
    except (ValueError, NotImplementedError, OSError, sio.matlab.MatReadError) as e:  # not MAT v5
        raise ValueError(f"{src}: not a MAT v5 file scipy can read ({e})") from None
    if "vessel" not in d:
        raise ValueError(f"{src}: holds no variable 'vessel' (MSS's structure)")
    v = d["vessel"][0, 0]
    names = set(getattr(v, "_fieldnames", ()))
    for need in ("main", "headings", "velocities", "forceRAO"):
        if need not in names:
            raise ValueError(f"{src}: vessel.{need}: missing")
    main_s = v.main[0, 0]
    main = {f: _plain(getattr(main_s, f)) for f in main_s._fieldnames}
    tables = {t: _table(src, getattr(v, t)[0, 0], t) if t in names else None for t in _TABLES}
    assert tables["forceRAO"] is not None
    arrays = {
        f: np.asarray(getattr(v, f), dtype=float)
        for f in sorted(names - {"main", "headings", "velocities", "roll", *_TABLES})
        if np.asarray(getattr(v, f)).dtype.kind in "fiu"
    }
    name = Path(src).stem
    return HydroData(
        name=name,
        main=main,
        headings=np.asarray(v.headings, dtype=float).ravel(),
        velocities=np.asarray(v.velocities, dtype=float).ravel(),
        forceRAO=tables["forceRAO"],
        motionRAO=tables["motionRAO"],
        driftfrc=tables["driftfrc"],
        source=f"MSS {Path(src).name}",
        arrays=arrays,
    )


def write_hydro(h: HydroData, path: str | Path) -> Path:
    """``h`` as this project's NPZ (atomically); the path written."""
    out: dict[str, np.ndarray] = {
        "format": np.array(FORMAT),
        "meta": np.array(json.dumps({"name": h.name, "source": h.source, "main": h.main})),
        "headings": h.headings,
        "velocities": h.velocities,
    }
    for t in _TABLES:
        r: RAO | None = getattr(h, t)
        if r is None:
            continue
        out[f"{t}_w"], out[f"{t}_amp"] = r.w, r.amp
        if r.phase is not None:
            out[f"{t}_phase"] = r.phase
    out |= {f"array_{k}": a for k, a in h.arrays.items()}
    p = Path(path)
    with atomic_file(p) as tmp, open(tmp, "wb") as fh:
        np.savez_compressed(fh, **out)  # type: ignore[arg-type]  # numpy stubs: allow_pickle
    return p


def load_hydro(path: str | Path) -> HydroData:
    """A hydro NPZ file, or a shipped one by name (:data:`SHIPPED_HYDRO`)."""
    name = str(path)
    if name in SHIPPED_HYDRO and not Path(name).exists():
        p = Path(str(resources.files("rbk_sym").joinpath("hydro", f"{name}.npz")))
    else:
        p = check_input_file(path, "hydro")
    try:
        with np.load(p, allow_pickle=False) as z:
            d = {k: z[k] for k in z.files}
    except (ValueError, OSError) as e:
        raise ValueError(f"{name}: not an rbk-sym hydro file ({e})") from None
    if str(d.get("format", "")) == "rbk-sym hydro 1":
        raise ValueError(
            f"{name}: format: 'rbk-sym hydro 1' put ShipX's yaw drift in heave; import the MAT "
            "file again (rbk-sym import-hydro)"
        )
    if str(d.get("format", "")) != FORMAT:
        raise ValueError(f"{name}: format: must be {FORMAT!r} (rbk-sym import-hydro writes it)")
    meta = json.loads(str(d["meta"]))
    tables = {
        t: RAO(d[f"{t}_w"], d[f"{t}_amp"], d.get(f"{t}_phase")) if f"{t}_amp" in d else None
        for t in _TABLES
    }
    if tables["forceRAO"] is None:
        raise ValueError(f"{name}: forceRAO_amp: missing")
    return HydroData(
        name=meta["name"],
        main=meta["main"],
        headings=d["headings"],
        velocities=d["velocities"],
        forceRAO=tables["forceRAO"],
        motionRAO=tables["motionRAO"],
        driftfrc=tables["driftfrc"],
        source=meta.get("source", ""),
        arrays={k.removeprefix("array_"): a for k, a in d.items() if k.startswith("array_")},
    )
