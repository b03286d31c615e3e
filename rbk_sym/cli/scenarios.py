"""``rbk-sym scenarios``: list the shipped scenarios (names for --scenario) and where their files are.

List the scenarios shipped with rbk-sym (nmpc's and mpc-c's closed loops: a vessel's reference,
horizon, weights, bounds, sea, sensors, path) and the path of each file; --scenario NAME takes
them, and a file path of the same name wins over a shipped one. --copy NAME FILE writes a copy to
edit, named after FILE (--name to choose).
"""

from __future__ import annotations

import argparse
from importlib import resources
from pathlib import Path
from typing import Any

from rbk_sym.cli.common import copy_destination, renamed
from rbk_sym.io.jsonout import dumps as json_dumps


def add_arguments(s: argparse.ArgumentParser) -> None:
    """The options of ``rbk-sym scenarios``."""
    s.add_argument("--copy", nargs=2, metavar=("NAME", "FILE"),
                   help="write shipped scenario NAME's file to FILE, to edit (never overwrites)")  # fmt: skip
    s.add_argument("--name", metavar="NAME", help="with --copy: the copy's name (default: "
                   "FILE's stem)")  # fmt: skip
    s.add_argument("--json", action="store_true", help="print one JSON object")


def shipped_scenario_file(name: str) -> Path:
    """The installed file of shipped scenario ``name`` (``rbk_sym/scenarios/<name>.toml``)."""
    return Path(str(resources.files("rbk_sym").joinpath("scenarios", f"{name}.toml")))


def run(args: argparse.Namespace) -> int:
    """Print each shipped scenario's name, description and file; or write a copy."""
    from rbk_sym.mpc.scenario import SHIPPED_SCENARIOS, load_scenario

    if args.copy:
        name, dest = args.copy
        return _copy(name, dest, args.name, args.json)
    if args.name:
        raise ValueError("--name: with --copy only")
    rows: list[dict[str, Any]] = []
    for name in SHIPPED_SCENARIOS:
        sc = load_scenario(name)
        rows.append({"name": name, "description": sc.description, "dofs": sc.dofs,
                     "steps": sc.steps, "file": str(shipped_scenario_file(name))})  # fmt: skip
    if args.json:
        print(json_dumps({"scenarios": rows}))
        return 0
    width = max(len(r["name"]) for r in rows)
    for r in rows:
        print(f"{r['name']:{width}}  {r['dofs']:4}  {r['description']}")
        print(f"{'':{width}}  file: {r['file']}")
    print("rbk-sym scenarios --copy NAME FILE writes one to edit; --scenario FILE then takes it")
    return 0


def _copy(name: str, dest: str, new: str | None, as_json: bool) -> int:
    """Write shipped scenario ``name``'s file, byte for byte but its name, to the new ``dest``."""
    from rbk_sym.io.atomic import write_files_atomically
    from rbk_sym.mpc.scenario import SHIPPED_SCENARIOS

    if name not in SHIPPED_SCENARIOS:
        raise ValueError(
            f"copy: {name!r} is not a shipped scenario (one of {', '.join(SHIPPED_SCENARIOS)})"
        )
    path, new = copy_destination(dest, new, SHIPPED_SCENARIOS, name)
    text = renamed(shipped_scenario_file(name).read_text("utf-8"), name, new)
    write_files_atomically(path.parent, {path.name: text})
    if as_json:
        print(json_dumps({"scenario": name, "name": new, "wrote": str(path)}))
    else:
        print(f"wrote {dest} (shipped scenario {name}, named {new}); use it with --scenario {dest}")
    return 0
