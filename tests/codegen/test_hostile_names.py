"""Names that try to leave their comment or string, in every target that writes a name.

A vessel, component or scenario name may hold any printable character (control and format
characters are refused: tests/io/test_names.py). Hypothesis draws such names, with
each language's comment openers and closers, quotes and escapes, and renders every target
with them: the C library (``generate``), the MEX sources and m-files, the FMU's C and
``modelDescription.xml``, the CMake file, the controller's C (``mpc-c``), ``--json`` and the
terminal tables. Each is compared with the same target rendered for a plain name: with the
comments removed (C ``/* */`` and ``//``, MATLAB ``%``, CMake ``#``) the code is the same, so
the name reaches no code; the XML parses to the same elements and attributes, and carries
the name whole; JSON round-trips it; a table has the same rows.
"""

from __future__ import annotations

import json
import re
import xml.etree.ElementTree as ET
from dataclasses import replace
from importlib import resources
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rbk_sym.cli import main
from rbk_sym.codegen.fmu import fmu_files
from rbk_sym.codegen.mex import mex_files
from rbk_sym.codegen.mpc.scenario_c import scenario_controller
from rbk_sym.codegen.project import generate_files
from rbk_sym.io.vessel import load_vessel
from rbk_sym.mpc.scenario import load_scenario, parse_scenario
from rbk_sym.validation import MAX_TEXT, check_text

#: What each target's syntax would take as the end of a comment or string, or an escape.
TOKENS = ["*/", "/*", "//", "\\", "??/", '"', "'", "%", "%{", "%}", "...", "#", "#[[", "]]",
          "${", "$(", "<!--", "-->", "]]>", "&amp;", "<", ">", "&", "`", ";", "\\n", "end"]  # fmt: skip
SAFE_CHARS = st.characters(exclude_categories=("Cc", "Cf", "Cs", "Co", "Cn", "Zl", "Zp"))
_PIECES = st.sampled_from(TOKENS) | st.text(SAFE_CHARS, min_size=1, max_size=8)
NAMES = (
    st.lists(_PIECES, min_size=1, max_size=12)
    .map("".join)
    .filter(lambda s: bool(s.strip()) and len(s) <= MAX_TEXT)
)
PLAIN = "plain"
PREFIX = "rbk_x"


def _strip_c(text: str) -> str:
    return re.sub(r"//[^\n]*", "", re.sub(r"/\*.*?\*/", "", text, flags=re.S))


def _strip_line_comments(text: str, marker: str) -> str:
    return "\n".join(ln.split(marker, 1)[0] for ln in text.splitlines())


def _code(path: str, text: str) -> str:
    """The file's code without its comments (per its language), for comparison."""
    if path.endswith((".c", ".h")):
        return _strip_c(text)
    if path.endswith(".m"):
        return _strip_line_comments(text, "%")
    if path.endswith(".txt") or path.endswith(".cmake"):
        return _strip_line_comments(text, "#")
    return text


def _same_code(hostile: dict[str, str], plain: dict[str, str], name: str) -> None:
    assert set(hostile) == set(plain)
    for path in sorted(plain):
        if path.endswith(".xml"):
            a, b = ET.fromstring(hostile[path]), ET.fromstring(plain[path])  # well-formed
            assert [(e.tag, sorted(e.attrib)) for e in a.iter()] == [
                (e.tag, sorted(e.attrib)) for e in b.iter()
            ], path
            if path.endswith("modelDescription.xml"):  # the name whole, as an attribute
                assert name in a.attrib["description"], path
        elif path.endswith((".c", ".h", ".m", ".txt", ".cmake")):
            assert _code(path, hostile[path]) == _code(path, plain[path]), path


@pytest.fixture(scope="module")
def example():  # type: ignore[no-untyped-def]
    return load_vessel("example")


@pytest.mark.slow
@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])  # fmt: skip
@given(name=NAMES)
def test_a_vessel_name_reaches_no_code_in_any_target(name: str, example) -> None:  # type: ignore[no-untyped-def]
    check_text(name, "name")  # a name the reader takes
    hostile = replace(example, name=name, description=name)
    plain = replace(example, name=PLAIN, description=PLAIN)
    renders = [
        lambda v: generate_files(v, PREFIX, 1.0, 0.1)[0],  # C library and CMakeLists.txt
        lambda v: mex_files(v, PREFIX, "cmd"),
        lambda v: fmu_files(v, PREFIX, "cmd", "2"),
        lambda v: fmu_files(v, PREFIX, "cmd", "3"),
    ]
    for render in renders:
        _same_code(render(hostile), render(plain), name)


@settings(max_examples=5, deadline=None)
@given(name=NAMES)
def test_a_scenario_name_reaches_no_code_in_the_controller(name: str) -> None:
    vessel = load_vessel("nmpc_benchmark")
    base = load_scenario("nmpc_benchmark")
    text = resources.files("rbk_sym").joinpath("scenarios", "nmpc_benchmark.toml").read_text()
    named = re.sub(r'(?m)^name = ".*"$', lambda _: f"name = {_toml(name)}", text, count=1)
    hostile = parse_scenario(named)
    assert hostile.name == name
    _same_code(scenario_controller(vessel, hostile, PREFIX, "cmd")[1],
               scenario_controller(vessel, base, PREFIX, "cmd")[1], name)  # fmt: skip


def _toml(s: str) -> str:
    return json.dumps(s, ensure_ascii=False)  # a TOML basic string of printable characters


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])  # fmt: skip
@given(name=NAMES)
def test_json_and_tables_print_a_name_as_it_is(name: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    otter = resources.files("rbk_sym").joinpath("vessels", "otter.toml").read_text()
    f = tmp_path / "v.toml"
    rows = {}
    for n in (name, PLAIN):
        text = otter.replace('name = "otter"', f"name = {_toml(n)}", 1)
        f.write_text(text.replace('name = "payload"', f"name = {_toml(n + ' part')}", 1))
        assert main(["show", "--vessel", str(f), "--json"]) == 0
        assert json.loads(capsys.readouterr().out)["vessel"] == n
        assert main(["show", "--vessel", str(f), "--mass-budget"]) == 0
        rows[n] = capsys.readouterr().out.splitlines()
    assert len(rows[name]) == len(rows[PLAIN])
    assert any(r.startswith((name + " part")[:12]) for r in rows[name])  # the column may cut it
