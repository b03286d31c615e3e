"""Every number of the vessel and scenario files has a range; each key fed NaN, inf, 1e308,
-1e308, 0 and a string is refused naming the key, the rule and the unit (0 where it is in
range is the sections' to judge)."""

from __future__ import annotations

import copy
import json
import math
import re
import tomllib
from importlib import resources
from typing import Any

import pytest

from rbk_sym.io.ranges import check_ranges
from rbk_sym.io.schema import SCENARIO, SCHEMA, Key, Section
from rbk_sym.io.vessel import SHIPPED_VESSELS, parse_vessel
from rbk_sym.mpc.scenario import SHIPPED_SCENARIOS, parse_scenario

BAD: list[Any] = [math.nan, math.inf, 1e308, -1e308, 0, "1"]


def _numeric(k: Key) -> bool:
    return (
        any(w in k.type for w in ("number", "integer", "array")) and "tables" not in k.type
    ) or (k.type == "table" and bool(k.range))


def _keys(schema: dict[str, Section]) -> list[tuple[str, Key]]:
    return [(s.name, k) for s in schema.values() for k in s.keys if _numeric(k)]


@pytest.mark.parametrize("schema", [SCHEMA, SCENARIO], ids=["vessel", "scenario"])
def test_every_number_has_a_range(schema: dict[str, Section]) -> None:
    missing = [f"{s}.{k.name}" for s, k in _keys(schema) if not k.range]
    assert not missing
    for _, k in _keys(schema):
        lo, hi, _, _ = k.bounds()
        assert math.isfinite(lo) and math.isfinite(hi) and lo < hi and hi <= 1e18, k


def _place(section: str, key: Key, value: Any) -> tuple[dict[str, Any], str]:
    """A file holding only ``section.key``, its first number ``value``; the path named."""
    shaped: Any = value
    path = key.name
    if ("x" in key.type and "array" in key.type) or key.type.startswith("array of ["):
        shaped, path = [[value]], f"{key.name}[0][0]"
    elif "array" in key.type:
        shaped, path = [value], f"{key.name}[0]"
    elif key.type == "table":
        shaped, path = {"psi": value}, f"{key.name}.psi"
    table: dict[str, Any] = {key.name: shaped}
    data: dict[str, Any] = table
    parts = section.split(".") if section else []
    for i, part in reversed(list(enumerate(parts))):
        listed = ".".join(parts[: i + 1]) in ("rigid_body.components", "actuators")
        data = {part: [data] if listed else data}
        path = f"{part}[0].{path}" if listed else f"{part}.{path}"
    return data, path


@pytest.mark.parametrize("bad", BAD, ids=repr)
@pytest.mark.parametrize("schema", [SCHEMA, SCENARIO], ids=["vessel", "scenario"])
def test_each_key_refuses_what_is_outside_its_range(schema: dict[str, Section], bad: Any) -> None:
    for section, k in _keys(schema):
        data, path = _place(section, k, bad)
        lo, hi, lo_open, hi_open = k.bounds()
        inside = (not isinstance(bad, str) and (lo < bad if lo_open else lo <= bad)
                  and (bad < hi if hi_open else bad <= hi))  # fmt: skip
        if inside:
            check_ranges(data, schema)
            continue
        with pytest.raises(ValueError) as e:
            check_ranges(data, schema)
        assert str(e.value).startswith(f"{path}: must be a number in {k.range}"), str(e.value)


def _val(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(map(_val, v)) + "]"
    if v != v:
        return "nan"
    return {math.inf: "inf", -math.inf: "-inf"}.get(v, repr(v))


def _dump(d: dict[str, Any], prefix: str = "") -> str:
    """``d`` as TOML (what tomllib reads back), inf and nan included."""
    plain = {k: v for k, v in d.items() if not isinstance(v, dict)
             and not (isinstance(v, list) and v and isinstance(v[0], dict))}  # fmt: skip
    key = lambda k: k if re.fullmatch(r"[A-Za-z0-9_-]+", k) else json.dumps(k)  # noqa: E731
    out = [f"{key(k)} = {_val(v)}" for k, v in plain.items()]
    for k, v in d.items():
        if isinstance(v, dict):
            out += [f"[{prefix}{key(k)}]", _dump(v, f"{prefix}{key(k)}.")]
        elif isinstance(v, list) and v and isinstance(v[0], dict):
            for t in v:
                out += [f"[[{prefix}{key(k)}]]", _dump(t, f"{prefix}{key(k)}.")]
    return "\n".join(out)


def _present(data: dict[str, Any], schema: dict[str, Section]) -> list[tuple[list[Any], Key, str]]:
    """(route to the value, its key, the path a message names) for each ranged key in ``data``."""
    found = []
    for section, k in _keys(schema):
        routes: list[tuple[list[Any], str]] = [([], "")]
        for part in section.split(".") if section else []:
            nxt = []
            for r, p in routes:
                t = _at(data, r)
                if isinstance(t, dict) and part in t:
                    v = t[part]
                    if isinstance(v, list):
                        nxt += [([*r, part, i], f"{p}{part}.{x['name']}." if "name" in x
                                 else f"{p}{part}[{i}].") for i, x in enumerate(v)]  # fmt: skip
                    else:
                        nxt.append(([*r, part], f"{p}{part}."))
            routes = nxt
        for r, p in routes:
            t = _at(data, r)
            if isinstance(t, dict) and k.name in t:
                found.append(([*r, k.name], k, f"{p}{k.name}"))
    return found


def _at(d: Any, route: list[Any]) -> Any:
    for r in route:
        d = d[r]
    return d


def _first_number(v: Any, path: str) -> tuple[list[Any], str]:
    route: list[Any] = []
    while isinstance(v, (list, dict)):
        key = next(iter(v)) if isinstance(v, dict) else 0
        route.append(key)
        path += f".{key}" if isinstance(v, dict) else f"[{key}]"
        v = v[key]
    return route, path


def _files() -> list[tuple[str, str]]:
    root = resources.files("rbk_sym")
    return [
        ("vessel", root.joinpath("vessels", f"{n}.toml").read_text()) for n in SHIPPED_VESSELS
    ] + [
        ("scenario", root.joinpath("scenarios", f"{n}.toml").read_text()) for n in SHIPPED_SCENARIOS
    ]


@pytest.mark.parametrize(
    ("kind", "text"), _files(), ids=[f"{k}:{i}" for i, (k, _) in enumerate(_files())]
)
def test_the_readers_check_every_key_a_shipped_file_has(kind: str, text: str) -> None:
    """The real readers, on every shipped file, with each of its numbers made bad in turn."""
    schema, parse = (SCHEMA, parse_vessel) if kind == "vessel" else (SCENARIO, parse_scenario)
    data = tomllib.loads(text)
    assert tomllib.loads(_dump(data)) == data
    present = _present(data, schema)
    assert present
    for route, k, path in present:
        inner, where = _first_number(_at(data, route), path)
        for bad in (math.nan, 1e308, "1"):
            d = copy.deepcopy(data)
            holder = _at(d, route[:-1]) if not inner else _at(d, [*route, *inner[:-1]])
            holder[route[-1] if not inner else inner[-1]] = bad
            with pytest.raises(ValueError) as e:
                parse(_dump(d), "f.toml")
            assert str(e.value).startswith(f"f.toml: {where}: must be a number in {k.range}"), str(
                e.value
            )
