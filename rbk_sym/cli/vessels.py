"""``rbk-sym vessels``: list the shipped vessels (names for --vessel) and where their files are.

List the vessels shipped with rbk-sym and the path of each file; --vessel NAME takes them, and
a file path of the same name wins over a shipped one. --copy NAME FILE writes a copy to edit,
named after FILE (--name to choose), so its C prefix and FMU identifier are its own; --scale
KEY=FACTOR moves a hydrodynamic value in the copy (the keys of identify --free), to make a
"true" vessel for a sea-trial fit, for example.
"""

from __future__ import annotations

import argparse
import math
from typing import Any

from rbk_sym.cli.common import copy_destination, renamed
from rbk_sym.io.jsonout import dumps as json_dumps
from rbk_sym.io.vessel import DEFAULT_VESSEL, SHIPPED_VESSELS, load_vessel, shipped_file


def add_arguments(v: argparse.ArgumentParser) -> None:
    """The options of ``rbk-sym vessels``."""
    v.add_argument("--copy", nargs=2, metavar=("NAME", "FILE"),
                   help="write shipped vessel NAME's file to FILE, to edit (never overwrites)")  # fmt: skip
    v.add_argument("--name", metavar="NAME", help="with --copy: the copy's name (default: FILE's "
                   "stem; it gives the C prefix rbk_<name> and the FMU identifier)")  # fmt: skip
    v.add_argument("--scale", action="append", metavar="KEY=FACTOR[,KEY=FACTOR...]",
                   help="with --copy: multiply vessel-file values by FACTOR, keys as identify "
                   "--free names them, e.g. 'damping.linear_diagonal[1]=1.2' (the copy is "
                   "then written by the one writer, without the shipped file's comments)")  # fmt: skip
    v.add_argument("--json", action="store_true", help="print one JSON object")


def run(args: argparse.Namespace) -> int:
    """Print each shipped vessel's name, mass, description and file; or write a copy."""
    if args.copy:
        name, dest = args.copy
        return _copy(name, dest, args.name, _scales(args.scale), args.json)
    for flag, v in (("--name", args.name), ("--scale", args.scale)):
        if v:
            raise ValueError(f"{flag}: with --copy only")
    default = DEFAULT_VESSEL.removesuffix(".toml")
    rows: list[dict[str, Any]] = []
    for name in SHIPPED_VESSELS:
        v = load_vessel(name)
        rows.append({"name": name, "mass": float(v.body.m), "description": v.description,
                     "default": name == default, "file": str(shipped_file(name))})  # fmt: skip
    if args.json:
        print(json_dumps({"vessels": rows}))
        return 0
    width = max(len(r["name"]) for r in rows)
    for r in rows:
        mark = " (default)" if r["default"] else ""
        print(f"{r['name']:{width}}  {r['mass']:10.4g} kg  {r['description']}{mark}")
        print(f"{'':{width}}  file: {r['file']}")
    print("rbk-sym vessels --copy NAME FILE writes one to edit; --vessel FILE then takes it")
    return 0


def _scales(given: list[str] | None) -> dict[str, float]:
    """``--scale KEY=FACTOR`` by key (``ValueError`` naming a bad one)."""
    out: dict[str, float] = {}
    for part in (p.strip() for g in given or [] for p in g.split(",")):
        key, eq, factor = part.partition("=")
        try:
            f = float(factor) if eq else math.nan
        except ValueError:
            f = math.nan
        if not key.strip() or not (math.isfinite(f) and f > 0):
            raise ValueError(f"--scale: {part!r}: must be KEY=FACTOR with a factor > 0")
        if key.strip() in out:
            raise ValueError(f"--scale: {key.strip()} is given twice")
        out[key.strip()] = f
    return out


def _copy(name: str, dest: str, new: str | None, scales: dict[str, float], as_json: bool) -> int:
    """Write shipped vessel ``name``'s file to the new file ``dest``, named ``new``.

    ``new`` defaults to ``dest``'s stem. Byte for byte but the name, or through the writer with
    ``scales``.
    """
    from rbk_sym.io.atomic import write_files_atomically

    if name not in SHIPPED_VESSELS:
        raise ValueError(
            f"copy: {name!r} is not a shipped vessel (one of {', '.join(SHIPPED_VESSELS)})"
        )
    path, new = copy_destination(dest, new, SHIPPED_VESSELS, name)
    text = renamed(shipped_file(name).read_text("utf-8"), name, new)
    if scales:
        text = _scaled(name, new, scales)
    write_files_atomically(path.parent, {path.name: text})
    if as_json:
        print(json_dumps({"vessel": name, "name": new, "scaled": scales, "wrote": str(path)}))
    else:
        print(f"wrote {dest} (shipped vessel {name}, named {new}); use it with --vessel {dest}")
    return 0


def _scaled(name: str, new: str, scales: dict[str, float]) -> str:
    """The shipped vessel with ``scales`` applied, named ``new``, by the one writer."""
    from dataclasses import replace

    from rbk_sym.identify.free_keys import free_keys, with_values
    from rbk_sym.io.writer import vessel_file

    v = load_vessel(name)
    try:
        keys = free_keys(v, list(scales))
    except ValueError as e:
        raise ValueError(f"--scale: {str(e).removeprefix('free: ')}") from None
    moved = with_values(v, {k.path: k.value * scales[k.key] for k in keys})
    assert moved.data is not None
    text = vessel_file(replace(moved, data={**moved.data, "name": new}))
    said = ", ".join(f"{k} x {f:g}" for k, f in scales.items())
    return f"# rbk-sym vessels --copy {name}: the shipped {name} with {said}\n{text}"
