"""Values no run can use (beyond double precision, absurd sizes and counts, values beyond
physics) are refused up front in one line naming the field and the rule, exit 2."""

from __future__ import annotations

import re
from importlib import resources
from pathlib import Path

import pytest
from support import one_line_error, run_cli

from rbk_sym.io.vessel import parse_vessel

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize(
    ("rigid_body", "field"),
    [
        (
            "mass = 1e308\nr_bg = [1e200, 0, 0]\nradii_of_gyration = [1, 1, 1]",
            "rigid_body.mass: must be a number in [1e-6, 1e10] kg (got 1e+308)",
        ),
        (
            "mass = 5e-324\nr_bg = [0, 0, 0]\nradii_of_gyration = [1, 1, 1]",
            "rigid_body.mass: must be a number in [1e-6, 1e10] kg (got 5e-324)",
        ),
        (
            "mass = 1.0\nr_bg = [1e308, 0, 0]\nradii_of_gyration = [1, 1, 1]",
            "rigid_body.r_bg[0]: must be a number in [-1e4, 1e4] m (got 1e+308)",
        ),
        (
            f"mass = {'9' * 400}\nr_bg = [0, 0, 0]\nradii_of_gyration = [1, 1, 1]",
            "rigid_body.mass: must be a number in [1e-6, 1e10] kg (got 999",
        ),
    ],
)
def test_values_beyond_double_precision_are_refused(
    rigid_body: str, field: str, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    v = tmp_path / "v.toml"
    v.write_text(f'name = "x"\n[rigid_body]\n{rigid_body}\n')
    for cmd in ("show", "generate"):
        extra = ["--out", str(tmp_path / "g")] if cmd == "generate" else []
        code, _, err = run_cli(capsys, cmd, "--vessel", str(v), *extra)
        assert code == 2 and field in one_line_error(err)
    assert not (tmp_path / "g").exists()


def test_huge_restoring_is_refused(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    text = (ROOT / "rbk_sym" / "vessels" / "otter.toml").read_text()
    text = re.sub(r"(?m)^(GM_T|waterplane_area) = .*$", r"\1 = 1e306", text)
    v = tmp_path / "v.toml"
    v.write_text(text)
    code, _, err = run_cli(capsys, "show", "--vessel", str(v))
    assert (
        code == 2
        and "restoring.waterplane_area: must be a number in [1e-8, 1e8] m^2" in one_line_error(err)
    )


def test_absurd_sample_counts_are_refused_up_front(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run_cli(capsys, "simulate", "--T", "1e9", "--dt", "0.001")
    assert code == 2 and "--dt: T / dt = 1e+12 output samples" in one_line_error(err)


@pytest.mark.parametrize(
    ("argv", "says"),
    [
        (["simulate", "--excite", "--log", "s.csv", "--seed", "-1"], "--seed: must be >= 0"),
        (["generate", "--U", "1e308", "--out", "g"], "--U: 1e+308 m/s: the linearized model"),
        (["generate", "--dt", "1e308", "--out", "g"], "--dt: 1e+308 s is too long"),
        (["show", "--U", "1e308", "--json"], "C_RB_lin is not finite"),
        (["verify", "--samples", "100000000", "--out", "v"], "--samples: must be from 1 to"),
        (["nmpc", "--steps", "100000000"], "--steps: must be from 1 to"),
        (["nmpc", "--steps", "0"], "--steps: must be from 1 to 100000 (got 0)"),
    ],
)
def test_absurd_values_are_refused_up_front(argv: list[str], says: str, capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:  # fmt: skip
    monkeypatch.chdir(tmp_path)
    code, out, err = run_cli(capsys, *argv)
    assert code == 2 and says in one_line_error(err) and out == ""
    assert "verifying" not in err and "building" not in err and list(tmp_path.iterdir()) == []


OTTER = resources.files("rbk_sym").joinpath("vessels", "otter.toml").read_text()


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
