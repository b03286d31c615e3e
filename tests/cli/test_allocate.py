"""``rbk-sym allocate``: one demand, many (JSON lines, from the last step), the envelope."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest
from support import one_line_error, refused, run_cli, strict_json

from rbk_sym.io.vessel import load_vessel
from rbk_sym.marine.allocation import Allocator


def test_json_gives_the_inputs_by_name_and_the_force_they_give(
    capsys: pytest.CaptureFixture,
) -> None:
    code, out, _ = run_cli(capsys, "allocate", "--vessel", "osv", "--tau", "2e5", "1e5", "3e6",
                           "--failed", "bow_tunnel_1", "--json")  # fmt: skip
    assert code == 0
    d = strict_json(out)
    acts = load_vessel("osv").actuators
    assert list(d["u"]) == list(acts.input_names) and d["u"]["bow_tunnel_1.thrust"] == 0.0
    assert d["held"] is True and d["failed"] == ["bow_tunnel_1"]
    assert list(d["tau"]) == ["X", "Y", "N"]
    for k in "XYN":
        assert d["tau"][k] + d["residual"][k] == pytest.approx(d["demand"][k], abs=1e-6)
    r = Allocator(acts).allocate([2e5, 1e5, 3e6], failed=("bow_tunnel_1",))
    assert list(d["u"].values()) == pytest.approx(list(r.u), rel=1e-12, abs=1e-9)
    # the shaft speeds (rad/s, as osv.toml's k) give the thrusts back: k n|n|
    for a in acts.items:
        n = d["shaft_speed"][a.name]
        f = (a.k_pos if n >= 0 else a.k_neg) * n * abs(n)
        assert f == pytest.approx(d["u"][f"{a.name}.thrust"], rel=1e-12, abs=1e-6)


def test_a_demand_out_of_reach_says_so(capsys: pytest.CaptureFixture) -> None:
    code, out, _ = run_cli(capsys, "allocate", "--vessel", "supply", "--tau", "1e7", "0", "0")
    assert code == 0 and "held: no" in out and "main_port.thrust" in out


def test_a_tau_file_is_one_json_line_a_demand(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    f = tmp_path / "d.csv"
    f.write_text("X,Y,N\n1e5,0,0\n1.1e5,1e4,1e5\n1.2e5,2e4,2e5\n")
    code, out, _ = run_cli(capsys, "allocate", "--vessel", "osv", "--tau-file", str(f), "--dt",
                           "0.5", "--json")  # fmt: skip
    assert code == 0
    rows = [strict_json(line) for line in out.strip().split("\n")]
    assert len(rows) == 3 and all(r["held"] for r in rows)
    # from the last step: within 0.3 rad/s of the azimuths' rate over 0.5 s
    a = [r["u"]["stern_azimuth_1.alpha"] for r in rows]
    assert max(abs(np.diff(a))) <= 0.3 * 0.5 * (1 + 1e-9)


def test_the_envelope_csv_agrees_with_the_allocation(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    c = tmp_path / "env.csv"
    code, out, err = run_cli(capsys, "allocate", "--vessel", "supply", "--envelope",
                             "--directions", "8", "--failed", "main_port", "--csv", str(c), "--json")  # fmt: skip
    assert code == 0 and "directions" in err
    d = strict_json(out)
    assert [e["failed"] for e in d["envelopes"]] == [[], ["main_port"]]
    rows = list(csv.reader(c.open()))
    assert rows[0] == ["direction_deg", "force_N_intact", "force_N_failed"] and len(rows) == 9
    intact, failed = (np.array(e["force_N"]) for e in d["envelopes"])
    assert np.all(failed <= intact * (1 + 1e-9)) and failed.min() > 0
    assert float(rows[1][1]) == pytest.approx(intact[0], rel=1e-5)


@pytest.mark.parametrize(("argv", "says"), [
    (["--vessel", "osv", "--tau", "1", "2"], "--tau: must be 3 numbers for 3dof (X Y N)"),
    (["--vessel", "osv", "--tau", "1", "2", "3", "--failed", "nope"], "--failed: no thruster 'nope'"),
    (["--vessel", "example", "--tau", "1", "2", "3"], "--vessel: example has no [[actuators]]"),
    (["--vessel", "osv"], "--tau: give a demand"),
    (["--vessel", "osv", "--tau", "1", "2", "3", "--dt", "1"], "--dt: only with --tau-file"),
    (["--vessel", "osv", "--tau", "1", "2", "3", "--plot", "x.png"], "--plot: only with --envelope"),
    (["--vessel", "osv", "--envelope", "--directions", "2"], "--directions: must be at least 4"),
    (["--vessel", "osv", "--envelope", "--dofs", "6dof"], "--dofs: the envelope is 3dof"),
])  # fmt: skip
def test_bad_input_is_one_line_and_exit_2(
    argv: list[str], says: str, capsys: pytest.CaptureFixture
) -> None:
    refused(["allocate", *argv], says, capsys)


def test_a_bad_tau_file_names_the_line(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    f = tmp_path / "d.csv"
    for text, says in (("X,Y\n1,2\n", "the header must be X,Y,N"),
                       ("X,Y,N\n1,2,nan\n", "line 2: N must be finite"),
                       ("X,Y,N\n1,2\n", "line 2: 2 columns"),
                       ("X,Y,N\n", "has a header and no rows")):  # fmt: skip
        f.write_text(text)
        code, _, err = run_cli(capsys, "allocate", "--vessel", "osv", "--tau-file", str(f))
        assert code == 2 and says in one_line_error(err), err


def test_alloc_c_json_lists_the_files(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    code, out, _ = run_cli(capsys, "alloc-c", "--vessel", "supply", "--out", str(tmp_path / "a"),
                           "--json")  # fmt: skip
    assert code == 0
    d = json.loads(out)
    assert d["prefix"] == "supply" and d["thrusters"] == 6
    assert set(d["files"]) == {"CMakeLists.txt", "examples/bench.c", "include/supply_alloc.h",
                               "src/supply_alloc.c"}  # fmt: skip
    refused(["alloc-c", "--vessel", "supply", "--out", str(tmp_path / "b"), "--prefix", "rbk"],
            "--prefix: 'rbk' is reserved", capsys)  # fmt: skip
