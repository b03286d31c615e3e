"""Hostile inputs, round 3 (issue 30): names that would inject, values that would be written raw.

Every case is refused in one line naming the field and the rule, with exit 2 and nothing
written; a name that is only unusual (not unsafe) goes through every writer intact.
"""

from __future__ import annotations

import json
import re
import tomllib
from importlib import resources
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rbk_sym.cli import main
from rbk_sym.codegen.mpc.controller import check_controller_prefix
from rbk_sym.io.vessel import load_vessel, parse_vessel
from rbk_sym.io.writer import vessel_toml
from rbk_sym.mpc.scenario import parse_scenario
from rbk_sym.validation import check_text

OTTER = resources.files("rbk_sym").joinpath("vessels", "otter.toml").read_text()
SCENARIO = resources.files("rbk_sym").joinpath("scenarios", "otter.toml").read_text()
#: A carriage return ends a comment line in MATLAB; ESC, BS break XML; U+202E reorders text.
UNSAFE = ["\r", "\n", "\x1b[2J", "\x08", "\x00", "\u202e", "\u2028", "\x7f", "\u200b"]


def _refused(argv: list[str], says: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert says in err and "\n" not in err and "Traceback" not in err, err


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
    _refused(["show", "--vessel", str(f)], f"{field}: must not hold control or format", capsys)
    out = tmp_path / "mex"
    _refused(["mex", "--vessel", str(f), "--out", str(out)], "must not hold control", capsys)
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
    _refused(["identify", "--data", str(log), "--name", "a\rb", "--out", str(tmp_path / "f.toml")],
             "--name: must not hold control or format characters (U+000D at position 2)", capsys)  # fmt: skip


@pytest.mark.parametrize("prefix", ["closed_loop", "x"])
def test_an_mpc_c_prefix_that_collides_with_the_example_is_refused(
    prefix: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "m"
    _refused(["mpc-c", "--prefix", prefix, "--out", str(out)], "a name of the example", capsys)
    assert not out.exists()
    assert check_controller_prefix("rbk_mpc") == "rbk_mpc"


@pytest.mark.parametrize(
    ("old", "new", "says"),
    [("[tolerance]", "[current]\nspeed = 0.3\ndirection_deg = nan\n\n[tolerance]",
      "current.direction_deg: must be a number in [-360, 360] deg (got nan)"),
     ("heading_deg = 3.0", "heading_deg = inf", "tolerance.heading_deg: must be a number in (0, 180] deg (got inf)"),
     ("psi = 20.0", "psi = nan", "weights.Q.psi: must be a number in [0, 1e12] (got nan)")],
)  # fmt: skip
def test_scenario_values_are_finite(old: str, new: str, says: str) -> None:
    text = SCENARIO.replace(old, new, 1)
    assert text != SCENARIO
    with pytest.raises(ValueError, match=re.escape(says)):
        sc = parse_scenario(text)
        ss = sc.state_space(load_vessel("otter"))
        sc.settings(ss, "rti")


@pytest.mark.parametrize("which", ["scenario", "vessel"])
def test_a_plot_never_overwrites_an_input(which: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    f = tmp_path / "in.toml"
    f.write_text(SCENARIO if which == "scenario" else OTTER)
    other = ["--vessel", "otter"] if which == "scenario" else ["--scenario", "otter"]
    _refused(
        ["nmpc", f"--{which}", str(f), *other, "--plot", str(f)], "refusing to overwrite", capsys
    )
    assert f.read_text() == (SCENARIO if which == "scenario" else OTTER)


def test_a_plot_is_a_png_by_name(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    for argv in (["simulate", "--T", "1"], ["nmpc", "--steps", "1"]):
        _refused([*argv, "--plot", str(tmp_path / "out.xyz")], "must end in .png", capsys)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    "name", ["../escape_fmu", "/tmp/abs", "sub/dir", 'a"/><ScalarVariable', "..", "x\\y"]
)
def test_the_fmu_default_output_is_a_plain_file_here(name: str) -> None:
    from rbk_sym.cli.fmu import default_out

    out = default_out(name)
    assert out.parent == Path(".") and out.suffix == ".fmu" and "/" not in out.name
    assert out.name.removesuffix(".fmu").replace("_", "").replace("-", "").isalnum() or set(
        out.name.removesuffix(".fmu")
    ) <= {"_", "-"}


@pytest.mark.needs_fmpy
@pytest.mark.needs_cc
def test_a_vessel_name_does_not_choose_where_the_fmu_goes(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    work = tmp_path / "work"
    work.mkdir()
    f = work / "v.toml"
    f.write_text(OTTER.replace('name = "otter"', 'name = "../escape_fmu"', 1))
    monkeypatch.chdir(work)
    assert main(["fmu", "--vessel", str(f)]) == 0
    capsys.readouterr()
    assert sorted(p.name for p in work.iterdir()) == ["___escape_fmu.fmu", "v.toml"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["work"]


@pytest.mark.parametrize("cmd", ["generate", "mex", "mpc-c"])
@pytest.mark.parametrize("prefix", ["a__b", "ab_"])
def test_a_prefix_with_a_double_or_trailing_underscore_is_refused(
    cmd: str, prefix: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``<prefix>_<name>`` would hold ``__``: reserved in C++, refused by CasADi (was a crash)."""
    out = tmp_path / "o"
    _refused(
        [cmd, "--prefix", prefix, "--out", str(out)], "prefix: must not hold __ or end in _", capsys
    )
    assert not out.exists()


def test_a_default_prefix_is_always_valid() -> None:
    from rbk_sym.codegen.project import default_prefix, validate_prefix

    for name in ["../escape_fmu", "Ωmega", "a  b__c_", "___", "x" * 300]:
        assert validate_prefix(default_prefix(name))


@pytest.mark.parametrize(
    ("argv", "says"),
    [(["--dofs", "4dof", "--eta0", "0", "0", "0", "0", "1.5708", "0"], "--eta0: the 4dof model has no theta (got 1.5708)"),
     (["--dofs", "3dof", "--tau", "1", "0", "5", "0", "0", "0"], "--tau: the 3dof model has no Z (got 5.0)"),
     (["--dofs", "3dof", "--nu0", "1", "0", "0", "0.2", "0", "0"], "--nu0: the 3dof model has no p (got 0.2)")],
)  # fmt: skip
def test_a_value_the_reduced_model_cannot_take_is_refused(
    argv: list[str], says: str, capsys: pytest.CaptureFixture[str]
) -> None:
    _refused(["simulate", "--T", "1", *argv], says, capsys)


def test_the_default_nu0_serves_a_reduced_model(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["simulate", "--dofs", "3dof", "--T", "1", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["t_final"] == 1.0


@pytest.mark.parametrize(
    ("argv", "says"),
    [
        (["fmu", "--out", "/proc/x.fmu"], "--out: cannot create files in /proc"),
        (["simulate", "--csv", "/proc/x.csv"], "--csv: cannot create files in /proc"),
        (["generate", "--out", "/proc/gen"], "--out: cannot create files in /proc"),
        (["simulate", "--csv", "newdir/"], "--csv: newdir/ names a directory (it ends in /)"),
        (["simulate", "--plot", "newdir/"], "--plot: newdir/ names a directory (it ends in /)"),
        (
            ["simulate", "--csv", "a\rb.csv"],
            "--csv: must not contain the control or format character U+000D",
        ),
        (
            ["simulate", "--csv", "a\u202eb.csv"],
            "--csv: must not contain the control or format character U+202E",
        ),
        (
            ["generate", "--out", "g\nen"],
            "--out: must not contain the control or format character U+000A",
        ),
    ],
)
def test_an_output_location_is_checked_before_the_work(
    argv: list[str], says: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:  # fmt: skip
    monkeypatch.chdir(tmp_path)
    _refused(argv, says, capsys)
    assert list(tmp_path.iterdir()) == []


def test_an_fmu_out_ending_in_a_slash_is_a_directory(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:  # fmt: skip
    monkeypatch.chdir(tmp_path)
    assert main(["fmu", "--vessel", "example", "--out", "newdir/"]) == 0
    assert [p.name for p in tmp_path.iterdir()] == ["newdir"]
    assert [p.name for p in (tmp_path / "newdir").iterdir()] == ["example.fmu"]


@pytest.mark.parametrize("command", ["mex", "mpc-c"])
def test_an_input_generated_in_the_output_tree_is_refused(
    command: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "out"
    assert main([command, "--out", str(out)]) == 0
    capsys.readouterr()
    listed = (out / ".rbk-sym-manifest").read_text().split("\n")[1]
    before = (out / listed).read_bytes()
    _refused([command, "--out", str(out), "--vessel", str(out / listed)],
             f"--vessel: {out / listed} is a file generated in", capsys)  # fmt: skip
    assert (out / listed).read_bytes() == before


@pytest.mark.parametrize("length", [48, 60, 64])
def test_a_mex_prefix_beyond_namelengthmax_is_refused(
    length: int, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    _refused(["mex", "--out", str(tmp_path / "m"), "--prefix", "a" * length],
             "beyond MATLAB's namelengthmax 63; give a prefix of at most 47", capsys)  # fmt: skip
    assert not (tmp_path / "m").exists()


def test_the_longest_mex_prefix_fits_namelengthmax(tmp_path: Path) -> None:
    assert main(["mex", "--out", str(tmp_path / "m"), "--prefix", "a" * 47]) == 0
    names = [p.stem for p in (tmp_path / "m").rglob("*.m") if p.stem != "build"]
    assert max(map(len, names)) == 63


def _log_variant(tmp_path: Path, name: str, change: object) -> Path:
    """The example's own excited log with ``change(header, rows)`` applied."""
    base = tmp_path / "base.csv"
    if not base.exists():
        assert main(["simulate", "--excite", "--log", str(base), "--T", "20"]) == 0
    lines = base.read_text().splitlines()
    header, rows = lines[0].split(","), [r.split(",") for r in lines[1:]]
    text = change(header, rows)  # type: ignore[operator]
    out = tmp_path / name
    if isinstance(text, bytes):
        out.write_bytes(text)
    else:
        out.write_text("\n".join(",".join(r) for r in [header, *rows]) + "\n")
    return out


def _gap(h: list[str], rows: list[list[str]]) -> None:
    for r in rows[200:]:
        r[0] = repr(float(r[0]) + 100.0)


def _jump(h: list[str], rows: list[list[str]]) -> None:
    for r in rows[200:]:
        r[0] = repr(float(r[0]) + 1e6)


def _zero_forces(h: list[str], rows: list[list[str]]) -> None:
    for r in rows:
        r[h.index("X") : h.index("N") + 1] = ["0"] * 6


def _huge_force(h: list[str], rows: list[list[str]]) -> None:
    rows[5][h.index("X")] = "1e300"


def _long_header(h: list[str], rows: list[list[str]]) -> None:
    h[0] = "t" + "x" * 200_000


@pytest.mark.parametrize(
    ("change", "says"),
    [
        (_gap, "column t: a step of 100 s after t = 9.95 s, more than 10 times the median"),
        (_jump, "row 202, column t: a step of 1e+06 s after t = 9.95 s, longer than 10000 s"),
        (_zero_forces, "columns X Y Z K M N: zero over the whole log"),
        (_huge_force, "row 7, column X: 1e+300 is beyond 1e+12 N in magnitude"),
        (_long_header, "the header row: field larger than field limit (131072)"),
        (lambda h, rows: b"\0" * 200_000, "the first line holds NUL bytes"),
        (lambda h, rows: b"t,u\0v\n1,2\n", "the first line holds NUL bytes"),
    ],
    ids=["gap", "jump", "zero forces", "1e300 N", "long header", "NUL, no newline", "NUL"],
)
def test_a_log_that_cannot_identify_says_why(
    change: object, says: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    log = _log_variant(tmp_path, "log.csv", change)
    capsys.readouterr()
    _refused(["identify", "--data", str(log), "--out", str(tmp_path / "fit.toml")],
             f"{log}: {says}", capsys)  # fmt: skip
    assert not (tmp_path / "fit.toml").exists()


def test_a_half_width_that_smooths_nothing_is_refused(capsys: pytest.CaptureFixture[str]) -> None:
    _refused(["identify", "--data", "any.csv", "--half-width", "2"],
             "--half-width: must be >= 3 (got 2): a narrower window of degree 4 fits every "
             "sample exactly", capsys)  # fmt: skip


TRAJECTORY = 'name = "t"\n[reference]\nkind = "trajectory"\nt = [0.0, 10.0]\nu = [0.0, 1.0]\n'
WAYPOINTS = 'name = "w"\n[reference]\nkind = "waypoints"\npoints = [[0, 0], [10, 0]]\nspeed = 1.0\n'


@pytest.mark.parametrize(
    ("text", "says"),
    [
        (TRAJECTORY.replace("t = [0.0, 10.0]", 't = ["0", "10"]'),
         "reference.t[0]: must be a number in [0, 1e7] s (got the string '0')"),
        (TRAJECTORY.replace("u = [0.0, 1.0]", 'u = ["0", "1"]'),
         "reference.u: must hold finite numbers (got '0')"),
        (TRAJECTORY.replace("u = [0.0, 1.0]", "u = 1.0"),
         "reference.u: must be a list of numbers, one per time in reference.t"),
        (TRAJECTORY.replace("u = [0.0, 1.0]", "u = [0.0, 1.0, 2.0]"),
         "reference.u: must have one value per time in reference.t (2); got 3"),
        (WAYPOINTS.replace("[10, 0]]", '["10", 0]]'),
         "reference.points[1][0]: must be a number in [-1e7, 1e7] m (got the string '10')"),
        (SCENARIO.replace("psi_deg = 90.0", "x_deg = 90.0"),
         "reference.x_deg: x is not an angle; give it as x (no _deg)"),
        (SCENARIO.replace("psi_deg = 90.0", "psi_deg = 90.0\npsi = 2.6"),
         "reference.psi_deg: psi is given too; give one of psi, psi_deg"),
        (SCENARIO.replace("psi_deg = 90.0", 'psi_deg = "90"'),
         "reference.psi_deg: must hold finite numbers (got '90')"),
    ],
    ids=["t strings", "values strings", "values not a list", "too many values", "point string", "x_deg", "psi twice",
         "string setpoint"],
)  # fmt: skip
def test_a_scenario_s_reference_is_numbers_by_name_once(text: str, says: str) -> None:
    with pytest.raises(ValueError, match=re.escape(says)):
        sc = parse_scenario(text, "s.toml")
        sc.reference_at(load_vessel("otter").model.state_space("SX"), np.array([0.0]))


@pytest.mark.parametrize(
    ("old", "new", "says"),
    [
        ("payload_mass = 25.0", "payload_mass = 1e300",
         "restoring.payload_mass: must be a number in (0, 1e10] kg (got 1e+300)"),
        ("payload_mass = 25.0", "payload_mass = 1e4",
         "restoring.payload_mass: 10000 kg is more than 10 times the vessel's mass (80 kg)"),
        ("payload_position = [0.05, 0.0, -0.35]", "payload_position = [100.0, 100.0, 0.0]",
         "restoring.payload_position: 141 m from the CO is more than 10 times the vessel's size"),
    ],
    ids=["1e300 kg", "10 t on 80 kg", "141 m off"],
)  # fmt: skip
def test_a_payload_the_vessel_cannot_carry_is_refused(old: str, new: str, says: str) -> None:
    assert old in OTTER
    with pytest.raises(ValueError, match=re.escape(says)):
        parse_vessel(OTTER.replace(old, new), "otter.toml")


@pytest.mark.parametrize(
    ("key", "value", "rule"),
    [("oswald", "1e-300", "[0.05, 1]"), ("delta_max_deg", "720", "(0, 90]"),
     ("delta_max_deg", "1e308", "(0, 90]"), ("area", "1e-300", "[1e-8, 1e8] m^2")],
)  # fmt: skip
def test_remus_values_beyond_physics_are_refused(key: str, value: str, rule: str) -> None:
    text = resources.files("rbk_sym").joinpath("vessels", "remus100.toml").read_text()
    new = re.sub(rf"(?m)^{key} = [^#\n]*", f"{key} = {value}", text, count=1)
    assert new != text
    with pytest.raises(ValueError, match=re.escape(f"{key}: must be a number in {rule}")):
        parse_vessel(new, "remus100.toml")


def test_a_planar_current_with_a_vertical_component_is_refused() -> None:
    example = resources.files("rbk_sym").joinpath("vessels", "example.toml").read_text()
    text = example + '\n[current]\nvelocity_ned = [0.3, 0.1, 0.05]\nform = "planar"\n'
    with pytest.raises(
        ValueError,
        match=re.escape('current.velocity_ned[2]: form = "planar" has no vertical current'),
    ):
        parse_vessel(text, "example.toml")
    parse_vessel(text.replace("0.05]", "0.0]"), "example.toml")


@pytest.mark.parametrize(
    ("argv", "column"),
    [(["show", "--vessel", "remus100", "--u", "0", "0", "1e6"], "propeller.n"),
     (["simulate", "--vessel", "otter", "--T", "1", "--u", "1e6", "0"], "port.thrust")],
)  # fmt: skip
def test_inputs_beyond_the_actuators_limits_are_saturated_and_said(
    argv: list[str], column: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """As the FMU and the controllers take them: at the limits of ``Actuators.bounds``."""
    assert main([*argv, "--json"]) == 0
    out, err = capsys.readouterr()
    assert f"warning: --u: {column} is beyond its limits" in err and "saturated there" in err
    vessel = load_vessel(argv[2])
    u = [float(x) for x in argv[argv.index("--u") + 1 :]]
    lo, hi, _ = vessel.actuators.bounds()
    assert main([*argv[: argv.index("--u")], "--u", *map(str, np.clip(u, lo, hi)), "--json"]) == 0
    same, err2 = capsys.readouterr()
    assert json.loads(same) == json.loads(out) and "warning" not in err2
