"""``rbk-sym vessels``: list the shipped vessels (names for --vessel).

List the vessels shipped with rbk-sym; --vessel NAME takes them, and a file path of the same
name wins over a shipped one.
"""

from __future__ import annotations

import argparse
from typing import Any

from rbk_sym.io.jsonout import dumps as json_dumps
from rbk_sym.io.vessel import DEFAULT_VESSEL, SHIPPED_VESSELS, load_vessel


def add_arguments(v: argparse.ArgumentParser) -> None:
    """The options of ``rbk-sym vessels``."""
    v.add_argument("--json", action="store_true", help="print one JSON object")


def run(args: argparse.Namespace) -> int:
    """Print each shipped vessel's name, mass and description."""
    default = DEFAULT_VESSEL.removesuffix(".toml")
    rows: list[dict[str, Any]] = []
    for name in SHIPPED_VESSELS:
        v = load_vessel(name)
        rows.append({"name": name, "mass": float(v.body.m), "description": v.description,
                     "default": name == default})  # fmt: skip
    if args.json:
        print(json_dumps({"vessels": rows}))
        return 0
    width = max(len(r["name"]) for r in rows)
    for r in rows:
        mark = " (default)" if r["default"] else ""
        print(f"{r['name']:{width}}  {r['mass']:10.4g} kg  {r['description']}{mark}")
    return 0
