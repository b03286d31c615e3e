"""Names that would inject (control and format characters, non-identifiers, colliding or
reserved prefixes) are refused in one line; a name that is only unusual goes through every
writer intact."""

from __future__ import annotations

import json
import tomllib
from importlib import resources
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from support import one_line_error, refused, run_cli

from rbk_sym.cli import main
from rbk_sym.codegen.mpc.controller import check_controller_prefix
from rbk_sym.io.vessel import load_vessel, parse_vessel
from rbk_sym.io.writer import vessel_toml
from rbk_sym.mpc.scenario import parse_scenario
from rbk_sym.validation import check_text

ROOT = Path(__file__).resolve().parents[2]


def test_toml_with_a_bom_and_overlong_names(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    v = tmp_path / "bom.toml"
    v.write_bytes(b"\xef\xbb\xbf" + (ROOT / "rbk_sym" / "vessels" / "otter.toml").read_bytes())
    assert run_cli(capsys, "show", "--vessel", str(v))[0] == 0
    code, _, err = run_cli(capsys, "verify", "--samples", "2", "--out", str(tmp_path / ("x" * 300)))
    assert code == 2 and "longer than" in one_line_error(err)


OTTER = resources.files("rbk_sym").joinpath("vessels", "otter.toml").read_text()


SCENARIO = resources.files("rbk_sym").joinpath("scenarios", "otter.toml").read_text()


#: A carriage return ends a comment line in MATLAB; ESC, BS break XML; U+202E reorders text.
UNSAFE = ["\r", "\n", "\x1b[2J", "\x08", "\x00", "\u202e", "\u2028", "\x7f", "\u200b"]


@pytest.mark.parametrize("bad", UNSAFE)
@pytest.mark.parametrize(
    ("old", "field"),
    [('name = "otter"', "name"), ('name = "payload"', "rigid_body.components[1].name"),
     ('description = "Otter USV', "description")],
)  # fmt: skip
def test_a_control_or_format_character_in_a_vessel_name_is_refused(
    bad: str, old: str, field: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    new = (
        old[:-1] + json.dumps(bad)[1:-1] + old[-1]
        if old.endswith('"')
        else old + json.dumps(bad)[1:-1]
    )
    text = OTTER.replace(old, new, 1)
    assert text != OTTER
    f = tmp_path / "v.toml"
    f.write_text(text)
    refused(["show", "--vessel", str(f)], f"{field}: must not hold control or format", capsys)
    out = tmp_path / "mex"
    refused(["mex", "--vessel", str(f), "--out", str(out)], "must not hold control", capsys)
    assert not out.exists() and f.read_text() == text


def test_a_scenario_name_and_description_are_checked_too() -> None:
    for key in ("name", "description"):
        text = SCENARIO.replace(f'{key} = "', f'{key} = "\\r', 1)
        with pytest.raises(ValueError, match=f"{key}: must not hold control or format"):
            parse_scenario(text)


@pytest.mark.parametrize("name", ["é", "ß", "propeller-1", "1st"])
def test_actuator_names_are_ascii_identifiers(name: str) -> None:
    with pytest.raises(ValueError, match=r"actuators.*name: must be a name of ASCII letters"):
        parse_vessel(OTTER.replace('name = "port"', f'name = "{name}"', 1))


@given(st.text(min_size=1, max_size=40).filter(lambda s: s.strip()))
@settings(max_examples=150, deadline=None)
def test_any_safe_name_round_trips_through_the_vessel_writer(name: str) -> None:
    """Quotes, backslashes, comment openers, astral characters: written as TOML that reads back."""
    try:
        check_text(name, "name")
    except ValueError:
        return  # unsafe: refused before any writer (the tests above)
    v = load_vessel("example")
    text = vessel_toml(name, v.model, description=name + ' */ %} --> # "', triangle=False)
    assert tomllib.loads(text)["name"] == name
    assert parse_vessel(text).name == name


def test_identify_checks_its_name_before_the_fit(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    log = tmp_path / "log.csv"
    log.write_text("t,u,v,w,p,q,r,X,Y,Z,K,M,N\n")  # not even read: the name is refused first
    refused(["identify", "--data", str(log), "--name", "a\rb", "--out", str(tmp_path / "f.toml")],
             "--name: must not hold control or format characters (U+000D at position 2)", capsys)  # fmt: skip


@pytest.mark.parametrize("prefix", ["closed_loop", "x"])
def test_an_mpc_c_prefix_that_collides_with_the_example_is_refused(
    prefix: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "m"
    refused(["mpc-c", "--prefix", prefix, "--out", str(out)], "a name of the example", capsys)
    assert not out.exists()
    assert check_controller_prefix("rbk_mpc") == "rbk_mpc"


@pytest.mark.parametrize("cmd", ["generate", "mex", "mpc-c"])
@pytest.mark.parametrize("prefix", ["a__b", "ab_"])
def test_a_prefix_with_a_double_or_trailing_underscore_is_refused(
    cmd: str, prefix: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``<prefix>_<name>`` would hold ``__``: reserved in C++, refused by CasADi (was a crash)."""
    out = tmp_path / "o"
    refused(
        [cmd, "--prefix", prefix, "--out", str(out)], "prefix: must not hold __ or end in _", capsys
    )
    assert not out.exists()


def test_a_default_prefix_is_always_valid() -> None:
    from rbk_sym.codegen.project import default_prefix, validate_prefix

    for name in ["../escape_fmu", "Ωmega", "a  b__c_", "___", "x" * 300]:
        assert validate_prefix(default_prefix(name))


@pytest.mark.parametrize("length", [48, 60, 64])
def test_a_mex_prefix_beyond_namelengthmax_is_refused(
    length: int, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    refused(["mex", "--out", str(tmp_path / "m"), "--prefix", "a" * length],
             "beyond MATLAB's namelengthmax 63; give a prefix of at most 47", capsys)  # fmt: skip
    assert not (tmp_path / "m").exists()


def test_the_longest_mex_prefix_fits_namelengthmax(tmp_path: Path) -> None:
    assert main(["mex", "--out", str(tmp_path / "m"), "--prefix", "a" * 47]) == 0
    names = [p.stem for p in (tmp_path / "m").rglob("*.m") if p.stem != "build"]
    assert max(map(len, names)) == 63
