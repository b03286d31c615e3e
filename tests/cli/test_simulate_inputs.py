"""``simulate --current``, ``--u-kind shaft`` and ``--u-file``: MSS's exOtter.m from the README."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from support import MSS_FIXTURES

from rbk_sym.cli import main
from rbk_sym.io.vessel import load_vessel

EX_OTTER = ["simulate", "--vessel", "otter", "--u", "80", "60", "--u-kind", "shaft",
            "--current", "0.3", "30", "--nu0", *["0"] * 6, "--T", "60", "--integrator", "rk",
            "--dt", "0.02", "--attitude", "euler"]  # fmt: skip


def _run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> dict[str, list[float]]:
    assert main([*argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_the_readme_command_is_ex_otter_m(capsys: pytest.CaptureFixture[str]) -> None:
    """From rest, shaft speeds 80 and 60 rad/s, 0.3 m/s going 30 deg: MSS's run (Octave)."""
    ref = json.loads((MSS_FIXTURES / "otter_xdot.json").read_text())
    assert ref["n_60s"] == [80, 60] and ref["V_c_60s"] == 0.3
    assert ref["beta_c_60s"] == pytest.approx(np.radians(30), abs=1e-15)
    d = _run(EX_OTTER, capsys)
    x = np.asarray(ref["x_60s"])
    np.testing.assert_allclose(d["eta"], x[6:], rtol=0, atol=1e-9)
    np.testing.assert_allclose(d["nu"], x[:6], rtol=0, atol=1e-9)


def test_shaft_speeds_are_the_thrusts_of_k_n_abs_n(capsys: pytest.CaptureFixture[str]) -> None:
    acts = load_vessel("otter").actuators
    assert acts is not None
    thrust = [acts.items[0].thrust(80.0), acts.items[1].thrust(60.0)]
    assert thrust == pytest.approx([70.912, 39.888], rel=1e-14)  # the README's figures
    as_thrust = [*EX_OTTER[:4], repr(thrust[0]), repr(thrust[1]), *EX_OTTER[8:]]
    assert "--u-kind" not in as_thrust
    assert _run(as_thrust, capsys) == _run(EX_OTTER, capsys)


def _write(path: Path, header: str, rows: list[list[float]]) -> Path:
    path.write_text(header + "\n" + "\n".join(",".join(repr(v) for v in r) for r in rows) + "\n")
    return path


def test_a_file_of_inputs_is_held_from_each_row_to_the_next(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    base = ["simulate", "--vessel", "otter", "--integrator", "rk", "--dt", "0.05",
            "--attitude", "euler"]  # fmt: skip
    f = _write(
        tmp_path / "u.csv", "t,port.thrust,starboard.thrust", [[0.0, 50.0, 20.0], [5.0, 10.0, 40.0]]
    )
    both = _run([*base, "--T", "10", "--u-file", str(f)], capsys)
    first = _run([*base, "--T", "5", "--u", "50", "20"], capsys)
    second = _run([*base, "--T", "5", "--u", "10", "40", "--eta0", *map(repr, first["eta"]),
                   "--nu0", *map(repr, first["nu"])], capsys)  # fmt: skip
    np.testing.assert_allclose(both["eta"], second["eta"], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(both["nu"], second["nu"], rtol=1e-12, atol=1e-12)
    # forces by name, and shaft speeds through the same file
    g = _write(tmp_path / "tau.csv", "t,X,Y,Z,K,M,N", [[0.0, 50.0, 0, 0, 0, 0, 5.0]])
    forced = _run([*base, "--T", "2", "--u-file", str(g)], capsys)
    assert forced == _run([*base, "--T", "2", "--tau", "50", "0", "0", "0", "0", "5"], capsys)
    h = _write(tmp_path / "n.csv", "t,port.thrust,starboard.thrust", [[0.0, 80.0, 60.0]])
    shaft = _run([*base, "--T", "2", "--u-file", str(h), "--u-kind", "shaft"], capsys)
    assert shaft == _run([*base, "--T", "2", "--u", "80", "60", "--u-kind", "shaft"], capsys)


@pytest.mark.parametrize(
    ("text", "extra", "message"),
    [
        ("t,a,b\n0,1,2\n", [], "--u-file: the header must be t,X,Y,Z,K,M,N or t,port.thrust,starboard.thrust"),
        ("t,port.thrust,starboard.thrust\n1,1,2\n", [], "--u-file: line 2: the first time must be 0"),
        ("t,port.thrust,starboard.thrust\n0,1,2\n0,1,2\n", [], "--u-file: line 3: times must increase"),
        ("t,port.thrust,starboard.thrust\n0,1,x\n", [], "--u-file: line 2: every entry must be a number"),
        ("t,port.thrust,starboard.thrust\n0,1,nan\n", [], "--u-file: line 2: every entry must be finite"),
        ("t,port.thrust,starboard.thrust\n0,1\n", [], "--u-file: line 2: 2 columns, the header has 3"),
        ("t,port.thrust,starboard.thrust\n", [], "--u-file: "),
        ("t,X,Y,Z,K,M,N\n0,1,0,0,0,0,0\n", ["--u-kind", "shaft"], "--u-kind shaft: a file of forces"),
        ("t,port.thrust,starboard.thrust\n0,1,2\n", ["--u", "1", "2"], "--u, --u-file: give"),
        ("t,port.thrust,starboard.thrust\n0,1,2\n", ["--tau", "1", *["0"] * 5], "--u-file, --tau: give"),
        ("t,port.thrust,starboard.thrust\n0,1,2\n", ["--current", "-1", "0"], "--current: SPEED: must be a number in [0, 10] m/s"),
    ],
)  # fmt: skip
def test_bad_inputs_are_one_line_and_exit_2(
    text: str, extra: list[str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    f = tmp_path / "u.csv"
    f.write_text(text)
    argv = ["simulate", "--vessel", "otter", "--T", "1", "--u-file", str(f), *extra]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err and "Traceback" not in err, err
    assert f.read_text() == text  # the input is never touched


def test_a_stepped_u_file_restarts_the_integrator_at_each_step(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:  # fmt: skip
    """Rows at 0, 10 and 20 s (each held until the next): CVODES starts again at each step, and
    ends where classic RK4 at 5 ms does."""
    p = tmp_path / "steps.csv"
    p.write_text("t,port.thrust,starboard.thrust\n0,50,50\n10,100,20\n20,20,100\n")
    base = ["simulate", "--vessel", "otter", "--u-file", str(p), "--T", "30"]
    cvodes = _run(base, capsys)
    rk = _run([*base, "--integrator", "rk", "--dt", "0.005"], capsys)
    np.testing.assert_allclose(cvodes["eta"], rk["eta"], rtol=0, atol=1e-6)
    np.testing.assert_allclose(cvodes["nu"], rk["nu"], rtol=0, atol=1e-7)
    assert abs(cvodes["eta"][5]) > 1  # it turned
