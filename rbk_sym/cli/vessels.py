"""``rbk-sym vessels``: list the shipped vessels (names for --vessel) and where their files are.

List the vessels shipped with rbk-sym and the path of each file; --vessel NAME takes them, and
a file path of the same name wins over a shipped one. --copy NAME FILE writes a copy to edit.
"""

from __future__ import annotations

import argparse
from typing import Any

from rbk_sym.io.jsonout import dumps as json_dumps
from rbk_sym.io.vessel import DEFAULT_VESSEL, SHIPPED_VESSELS, load_vessel, shipped_file


def add_arguments(v: argparse.ArgumentParser) -> None:
    """The options of ``rbk-sym vessels``."""
    v.add_argument("--copy", nargs=2, metavar=("NAME", "FILE"),
                   help="write shipped vessel NAME's file to FILE, to edit (never overwrites)")  # fmt: skip
    v.add_argument("--json", action="store_true", help="print one JSON object")


def run(args: argparse.Namespace) -> int:
    """Print each shipped vessel's name, mass, description and file; or write a copy."""
    if args.copy:
        name, dest = args.copy
        return _copy(name, dest, args.json)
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


def _copy(name: str, dest: str, as_json: bool) -> int:
    """Write shipped vessel ``name``'s file, byte for byte, to the new file ``dest``."""
    from pathlib import Path

    from rbk_sym.io.atomic import write_files_atomically

    if name not in SHIPPED_VESSELS:
        raise ValueError(
            f"copy: {name!r} is not a shipped vessel (one of {', '.join(SHIPPED_VESSELS)})"
        )
    path = Path(dest)
    if path.exists() or path.is_symlink():
        raise ValueError(f"copy: {dest} exists; refusing to overwrite it")
    if not path.parent.is_dir():
        raise ValueError(f"copy: {path.parent} is not a directory")
    write_files_atomically(path.parent, {path.name: shipped_file(name).read_text("utf-8")})
    if as_json:
        print(json_dumps({"vessel": name, "wrote": str(path)}))
    else:
        print(f"wrote {dest} (shipped vessel {name}); use it with --vessel {dest}")
    return 0
