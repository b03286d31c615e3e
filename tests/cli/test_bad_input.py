"""Every bad input is refused with a message that names the field and the rule."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from rbk_sym import RigidBody, parse_vessel

GOOD = """name = "t"
[rigid_body]
mass = 100.0
r_bg = [1.0, 0.0, 0.5]
inertia_cg = [[10.0, 0.0, 0.0], [0.0, 12.0, 0.0], [0.0, 0.0, 15.0]]
"""


def _with(old: str, new: str) -> str:
    assert old in GOOD
    return GOOD.replace(old, new)


BAD_FILES = [
    (_with("mass = 100.0", "mass = -1.0"), "rigid_body.mass: must be a number in [1e-6, 1e10] kg (got -1.0)"),
    (_with("mass = 100.0", "mass = 0.0"), "rigid_body.mass: must be a number in [1e-6, 1e10] kg (got 0.0)"),
    (_with("mass = 100.0", "mass = nan"), "rigid_body.mass: must be a number in [1e-6, 1e10] kg (got nan)"),
    (_with("mass = 100.0", "mass = inf"), "rigid_body.mass: must be a number in [1e-6, 1e10] kg (got inf)"),
    (_with("mass = 100.0", 'mass = "heavy"'), "rigid_body.mass: must be a number"),
    (_with("mass = 100.0", "mass = true"), "rigid_body.mass: must be a number"),
    (_with("r_bg = [1.0, 0.0, 0.5]", "r_bg = [1.0, 0.0]"), "rigid_body.r_bg: must have 3 entries"),
    (_with("r_bg = [1.0, 0.0, 0.5]", "r_bg = [1.0, nan, 0.0]"), "rigid_body.r_bg[1]: must be a number in [-1e4, 1e4] m (got nan)"),
    (_with("r_bg = [1.0, 0.0, 0.5]", "r_bg = 3.0"), "rigid_body.r_bg: must be a list of 3"),
    (_with("[0.0, 12.0, 0.0]", "[1.0, 12.0, 0.0]"), "rigid_body.inertia_cg: must be symmetric"),
    (_with("[0.0, 0.0, 15.0]]", "[0.0, 0.0, -15.0]]"), "rigid_body.inertia_cg: must be positive definite"),
    (_with("[0.0, 0.0, 15.0]]", "[0.0, 0.0, 30.0]]"), "break the triangle inequality"),
    (_with("[0.0, 0.0, 15.0]]", "[0.0, 0.0]]"), "rigid_body.inertia_cg[2]: must have 3 entries"),
    (_with("inertia_cg", "radii_of_gyration = [1.0, 1.0, 1.0]\ninertia_cg"), "exactly one of"),
    (GOOD.replace("inertia_cg = [[10.0, 0.0, 0.0], [0.0, 12.0, 0.0], [0.0, 0.0, 15.0]]\n", ""), "exactly one of"),
    (GOOD.replace("mass = 100.0\n", ""), "rigid_body.mass: missing required key"),
    (GOOD.replace('name = "t"\n', ""), "name: missing required key"),
    (GOOD + "colour = 3\n", "rigid_body.colour: unknown key"),
    ('wake = 1\n' + GOOD, "wake: unknown key"),
    (GOOD.replace("[rigid_body]", "[rigid_body"), "not valid TOML"),
    (_with("inertia_cg", "radii_of_gyration = [1.0, -2.0, 1.0]\n#"), "radii_of_gyration[1]: must be a number in (0, 1e4] m (got -2.0)"),
    (_with("inertia_cg", "radii_of_gyration = [1.0, 3.0, 1.0]\n#"), "triangle inequality"),
    (_with('name = "t"', "name = 5"), "name: must be a non-empty string"),
    (_with("inertia_cg", "enforce_triangle_inequality = 1\ninertia_cg"), "must be true or false"),
]  # fmt: skip


@pytest.mark.parametrize(("text", "message"), BAD_FILES)
def test_library_refuses_bad_vessel(text: str, message: str) -> None:
    with pytest.raises(ValueError, match=r"^bad\.toml: ") as e:
        parse_vessel(text, "bad.toml")
    assert message in str(e.value)


def test_good_vessel_and_triangle_opt_out() -> None:
    v = parse_vessel(GOOD, "good.toml")
    assert v.body.m == 100.0
    bad = _with("inertia_cg", "radii_of_gyration = [1.0, 3.0, 1.0]\n#")
    ok = parse_vessel(
        bad.replace("[rigid_body]", "[rigid_body]\nenforce_triangle_inequality = false")
    )
    np.testing.assert_allclose(ok.body.I_g, np.diag([100.0, 900.0, 100.0]))


def test_library_constructors_validate() -> None:
    with pytest.raises(ValueError, match="mass: must be finite"):
        RigidBody.from_radii(float("nan"), [0, 0, 0], [1, 1, 1])
    with pytest.raises(ValueError, match=r"p\.inertia_cg: must be positive definite"):
        RigidBody.from_p(np.array([1, 0, 0, 0, 1, 1, -1, 0, 0, 0.0]))
    with pytest.raises(ValueError, match="expected a vector of length 10"):
        RigidBody.from_p(np.ones(9))
    with pytest.raises(ValueError, match="kind: must be"):
        RigidBody.symbolic("numpy")


@pytest.mark.parametrize(("text", "message"), BAD_FILES[::4])
def test_cli_one_line_and_exit_2(tmp_path: Path, text: str, message: str) -> None:
    f = tmp_path / "bad.toml"
    f.write_text(text)
    r = subprocess.run(
        [sys.executable, "-m", "rbk_sym", "show", "--vessel", str(f)],
        capture_output=True, text=True, check=False,
    )  # fmt: skip
    assert r.returncode == 2
    assert r.stdout == ""
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert lines[0].startswith(f"rbk-sym show: error: {f}: ") and message in lines[0]


@pytest.mark.parametrize(
    "argv",
    [
        ["show", "--vessel", "/nonexistent/v.toml"],
        ["show", "--nu", "1", "2"],
        ["show", "--U", "nan"],
        ["show", "--nu", "1", "2", "3", "4", "5", "x"],
        ["frobnicate"],
    ],
)
def test_cli_bad_options(argv: list[str]) -> None:
    r = subprocess.run(
        [sys.executable, "-m", "rbk_sym", *argv], capture_output=True, text=True, check=False
    )
    assert r.returncode == 2
    assert "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1, r.stderr
