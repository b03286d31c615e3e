"""Every number of a vessel or scenario file checked against its schema range, in one pass.

Run before a file's sections are parsed, so NaN, inf, 1e308, a string where a number goes
or a value no craft has is refused with the key's path, the rule and the unit
(``actuators.rudder.delta_max_deg: must be a number in (0, 90] deg (got 720)``), whatever the
section's own parser would do with it. Cross-key rules (a payload against its vessel, limits
against each other) stay with the sections.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from typing import Any

from rbk_sym.io.schema import Key, Section
from rbk_sym.validation import shown

__all__ = ["check_ranges", "check_value"]


def _tables(data: Any, path: str) -> Iterator[tuple[str, dict[str, Any]]]:
    """The tables of section ``path`` ("" the top, "a.b" nested, arrays of tables indexed)."""
    found: list[tuple[str, Any]] = [("", data)]
    for part in path.split(".") if path else ():
        nxt: list[tuple[str, Any]] = []
        for where, t in found:
            if not isinstance(t, dict) or part not in t:
                continue
            v = t[part]
            if isinstance(v, list):  # by name, as the sections' own messages say
                nxt += [(f"{where}{part}{_which(i, x)}.", x) for i, x in enumerate(v)]
            else:
                nxt.append((f"{where}{part}.", v))
        found = nxt
    for where, t in found:
        if isinstance(t, dict):  # else the section's parser says what it must be
            yield where, t


def _which(i: int, t: Any) -> str:
    name = t.get("name") if isinstance(t, dict) else None
    if isinstance(name, str) and name.strip() and shown(name) == name and len(name) <= 40:
        return f".{name}"
    return f"[{i}]"


def _rule(k: Key) -> str:
    return f"a number in {k.range}" + (f" {k.unit}" if k.unit else "")


def _check(v: Any, where: str, k: Key) -> None:
    if isinstance(v, dict):  # a table by name: each of its values
        for name, x in v.items():
            _check(x, f"{where}.{name}", k)
        return
    if isinstance(v, list):
        for i, x in enumerate(v):
            _check(x, f"{where}[{i}]", k)
        return
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        got = f"the string {v!r}" if isinstance(v, str) else f"a {type(v).__name__}"
        raise ValueError(f"{where}: must be {_rule(k)} (got {got})")
    try:
        x = float(v)
    except OverflowError:  # an integer beyond double precision
        x = math.inf if v > 0 else -math.inf
    if not k.holds(x):
        raise ValueError(f"{where}: must be {_rule(k)} (got {v!r})")


def check_ranges(data: dict[str, Any], schema: dict[str, Section]) -> None:
    """``ValueError`` for the first number of ``data`` (a parsed file) outside its key's range."""
    for sec in schema.values():
        ranged = [k for k in sec.keys if k.range]
        if not ranged:
            continue
        for where, table in _tables(data, sec.name):
            for k in ranged:
                if k.name in table:
                    _check(table[k.name], f"{where}{k.name}", k)


def check_value(section: Section, key: str, value: Any, where: str) -> None:
    """``value`` of a command-line option checked by the rule of ``section``'s ``key``.

    One rule for a value wherever it is read: ``simulate --current`` takes the scenario
    file's ``[current]`` ranges. ``where`` names the option in the message.
    """
    _check(value, where, section.key(key))
