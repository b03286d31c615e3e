"""DNV-ST-0111 level 3: the compiled closed loop keeps station against a steady load, each case
is its own seed's, and a sweep on a local Dask cluster of 2 workers, killed halfway and
resumed, ends with every case once and the results of an uninterrupted sweep."""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from support import refused, run_cli

from rbk_sym.cli.dp_sweep import CSV_COLUMNS
from rbk_sym.codegen.dp3_c import Dp3Library, dp3_sources, run_case
from rbk_sym.io.vessel import load_vessel
from rbk_sym.marine.allocation import Allocator
from rbk_sym.marine.dp_level3 import Level3Case, Level3Setup, case_seed
from rbk_sym.mpc.scenario import load_scenario

pytest.importorskip("distributed")
pytestmark = pytest.mark.needs_cc()

#: The reduced sweep of the issue: 4 headings x 3 winds, intact and one failure, 20 min each
REDUCED = (
    "--vessel osv --scenario dp_osv --level 3 --headings-deg 90 --winds 6,10,14 "
    "--failures stern_azimuth_1 --duration 1200 --workers 2"
).split()


def _setup(duration: float) -> Level3Setup:
    v = load_vessel("osv")
    sea, wind = load_scenario("dp_osv").weather(v)
    A = Allocator(v.actuators)  # type: ignore[arg-type]
    return Level3Setup(vessel=v, wind=wind, hydro=sea.hydro, allocator=A, duration=duration)


@pytest.fixture(scope="module")
def osv() -> tuple[Level3Setup, Dp3Library]:
    setup = _setup(1200.0)
    return setup, Dp3Library(
        dp3_sources(setup, "test"), Path(os.environ.get("TMPDIR", "/tmp")) / "rbk-test-dp3"
    )


def test_a_steady_load_is_held_at_the_set_point(osv: tuple[Level3Setup, Dp3Library]) -> None:
    """No gusts and no slowly varying drift: the loop starts at the balance of the mean wind and
    current (its integrator at the load, the thrusters at its allocation) and stays there. Beam
    and quartering weather: the allocation, the thrusters' signs and the moment all count."""
    setup, lib = osv
    for heading in (90.0, 225.0):
        inp = setup.inputs(Level3Case(heading, 8.0))
        no_drift = inp.tau_mean - inp.drift_sign * (inp.drift[2:] ** 2).sum(axis=1)  # its mean
        steady = replace(
            inp,
            gust=inp.gust * np.array([[1.0], [0.0], [1.0]]),
            drift=inp.drift * np.array([[1.0], [1.0], [0.0], [0.0], [0.0]]),
            tau_mean=no_drift,
        )
        held, pos, psi, t = lib.run(steady, 1200.0, 5.0, 3.0)
        assert held and t == pytest.approx(1200.0)
        assert pos < 0.05 and np.degrees(psi) < 0.05, (heading, pos, psi)
        held, pos, _, _ = lib.run(inp, 1200.0, 5.0, 3.0)  # the gusts and the drift move her
        assert held and pos > 0.05


def test_each_case_is_its_seeds_and_reruns_bit_for_bit(osv: tuple[Level3Setup, Dp3Library]) -> None:
    setup, lib = osv
    c = Level3Case(90.0, 10.0, ("bow_tunnel_1",))
    assert c.seed == case_seed(90.0, 10.0, ["bow_tunnel_1"]) != Level3Case(90.0, 10.0).seed
    a = setup.inputs(c)
    assert np.array_equal(a.gust, setup.inputs(c).gust) and np.array_equal(
        a.drift, setup.inputs(c).drift
    )
    assert a.failed.tolist() == [1.0, 0.0, 0.0, 0.0]
    assert lib.run(a, 1200.0, 5.0, 3.0) == lib.run(setup.inputs(c), 1200.0, 5.0, 3.0)


def _csv(path: Path) -> list[dict[str, str]]:
    with path.open() as f:
        return list(csv.DictReader(f))


def test_a_reduced_sweep_killed_halfway_and_resumed_is_an_uninterrupted_one(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    whole, cut = tmp_path / "whole", tmp_path / "cut"
    code, out, err = run_cli(capsys, "dp-capability", *REDUCED, "--out", str(whole), "--json")
    assert code == 0, err
    rows = _csv(whole / "cases.csv")
    assert list(rows[0]) == list(CSV_COLUMNS) and len(rows) == 4 * 3 * 2
    assert len({(r["heading_deg"], r["wind_m_s"], r["failed"]) for r in rows}) == 24
    assert {r["failed"] for r in rows} == {"none", "stern_azimuth_1"}
    d = json.loads(out)
    assert d["level"] == 3 and d["cases_run"] == 24 and len(d["cases"]) == 2
    # the same sweep, killed (SIGKILL, the cluster too) once some cases are kept, then resumed
    cmd = [
        sys.executable,
        "-m",
        "rbk_sym",
        "dp-capability",
        *REDUCED,
        "--duration",
        "3600",
        "--out",
        str(cut),
    ]
    p = subprocess.Popen(
        cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True
    )
    t0 = time.monotonic()
    while len(list((cut / "cases").glob("*.json"))) < 6 and time.monotonic() - t0 < 120:
        time.sleep(0.02)
    os.killpg(p.pid, signal.SIGKILL)
    p.wait()
    kept = len(list((cut / "cases").glob("*.json")))
    assert 6 <= kept < 24, kept
    refused(
        ["dp-capability", *REDUCED, "--duration", "3600", "--out", str(cut)],
        "--resume goes on with it",
        capsys,
    )
    refused(
        ["dp-capability", *REDUCED, "--out", str(cut), "--resume"],
        "has other settings (duration)",
        capsys,
    )
    code, _, err = run_cli(
        capsys, "dp-capability", *REDUCED, "--duration", "3600", "--out", str(cut), "--resume"
    )
    assert code == 0, err
    code, _, err = run_cli(
        capsys, "dp-capability", *REDUCED, "--duration", "3600", "--out", str(whole / "u")
    )
    assert code == 0, err
    assert (cut / "cases.csv").read_text() == (whole / "u" / "cases.csv").read_text()
    assert len(list((cut / "cases").glob("*.json"))) == 24 and not list((cut / "cases").glob(".*"))
    # any one case alone gives the same footprint, bit for bit
    setup_row = _csv(cut / "cases.csv")[5]
    setup = _setup(3600.0)
    failed = () if setup_row["failed"] == "none" else (setup_row["failed"],)
    case = Level3Case(float(setup_row["heading_deg"]), float(setup_row["wind_m_s"]), failed)
    r = run_case(
        dp3_sources(setup, "test"), str(tmp_path / "b"), setup.inputs(case), case, 3600.0, 5.0, 3.0
    )
    assert (
        f"{r.max_position_m:.6f}" == setup_row["max_position_m"]
        and str(r.seed) == setup_row["seed"]
    )
    assert int(r.held) == int(setup_row["held"])


def test_bisection_finds_a_limit_between_a_held_and_a_lost_wind(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    argv = (
        "dp-capability --vessel osv --scenario dp_osv --level 3 --headings-deg 90 --failures none "
        "--duration 600 --workers 1 --wind-tolerance 0.5 --json"
    ).split()
    code, out, err = run_cli(capsys, *argv, "--out", str(tmp_path / "b"))
    assert code == 0, err
    rows = _csv(tmp_path / "b" / "cases.csv")
    for h in json.loads(out)["cases"][0]["headings"]:
        tried = [
            (float(r["wind_m_s"]), r["held"] == "1")
            for r in rows
            if float(r["heading_deg"]) == h["from_deg"]
        ]
        lim = h["limiting_wind"]
        assert lim == 0.0 or (lim, True) in tried
        lost = [w for w, held in tried if not held and w > lim]
        assert lim == 32.6 or min(lost) - lim <= 0.5 + 1e-9, (h, tried)  # within the tolerance


@pytest.mark.parametrize(
    ("argv", "says"),
    [
        (["--level", "3"], "--out: level 3 needs a DIR"),
        (["--level", "3", "--winds", "5,abc", "--out", "o"], "--winds: must be speeds in m/s"),
        (
            ["--level", "3", "--winds", "-5", "--out", "o"],
            "--winds: each must be a speed in (0, 60]",
        ),
        (
            ["--level", "3", "--workers", "2", "--scheduler", "tcp://127.0.0.1:1", "--out", "o"],
            "--workers: not with --scheduler",
        ),
        (
            ["--level", "3", "--wind-tolerance", "0.001", "--out", "o"],
            "--wind-tolerance: must be from 0.01 to 5 m/s",
        ),
        (["--resume"], "--resume: level 3 only"),
        (["--winds", "5"], "--winds: level 3 only"),
    ],
)
def test_bad_level_3_input_is_one_line_and_exit_2(
    argv: list[str],
    says: str,
    tmp_path: Path,
    capsys: pytest.CaptureFixture,
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.chdir(tmp_path)
    refused(["dp-capability", "--vessel", "osv", "--scenario", "dp_osv", *argv], says, capsys)
    assert not (tmp_path / "o" / "cases").exists()


def test_an_existing_cluster_runs_the_same_cases(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    """--scheduler: a cluster started elsewhere (here a local one of 1 worker) gives the cases
    of the command's own local cluster, byte for byte."""
    import logging

    from dask.distributed import LocalCluster

    argv = [a for a in REDUCED if a not in ("--workers", "2")]
    code, _, err = run_cli(
        capsys, "dp-capability", *argv, "--workers", "1", "--out", str(tmp_path / "own")
    )
    assert code == 0, err
    with LocalCluster(
        n_workers=1, threads_per_worker=1, dashboard_address=":0", silence_logs=logging.ERROR
    ) as c:
        code, _, err = run_cli(capsys, "dp-capability", *argv, "--scheduler", c.scheduler_address,
                               "--out", str(tmp_path / "there"))  # fmt: skip
    assert code == 0, err
    assert (tmp_path / "there" / "cases.csv").read_text() == (
        tmp_path / "own" / "cases.csv"
    ).read_text()


def test_a_fluid_memory_is_carried_from_its_steady_state(tmp_path: Path) -> None:
    """The semisub's Cummins memory (18 states in 3 DOF) is in the loop: they start at their
    steady state in the beam current (z_dot = 0 there), which holds her at the set point under
    the steady load; started at zero instead, the memory's transient moves her."""
    fixtures = Path(__file__).parents[1] / "fixtures"
    v = load_vessel(fixtures / "vessels" / "semisub.toml")
    sea, _ = load_scenario(str(fixtures / "scenarios" / "dp_semisub.toml")).weather(v)
    wind = _setup(600.0).wind  # dp_semisub has no wind model: dp_osv's
    setup = Level3Setup(
        vessel=v, wind=wind, hydro=sea.hydro, allocator=Allocator(v.actuators), duration=600.0
    )  # type: ignore[arg-type]
    lib = Dp3Library(dp3_sources(setup, "test"), tmp_path)
    inp = setup.inputs(Level3Case(60.0, 10.0))
    ss = v.model.state_space("SX", dofs="3dof", params=("current",))
    assert inp.x0.shape == (24,) and np.abs(inp.x0[6:]).max() > 0
    z_dot = np.asarray(ss.f(inp.x0, np.zeros(3), list(inp.current)), float).ravel()[6:]
    assert np.abs(z_dot).max() < 1e-9 * max(np.abs(inp.x0).max(), 1.0)
    no_drift = inp.tau_mean - inp.drift_sign * (inp.drift[2:] ** 2).sum(axis=1)
    steady = replace(inp, gust=inp.gust * np.array([[1.0], [0.0], [1.0]]),
                     drift=inp.drift * 0.0 + inp.drift * np.array([[1.0], [1.0], [0.0], [0.0], [0.0]]), tau_mean=no_drift)  # fmt: skip
    held, pos, _, _ = lib.run(steady, 600.0, 5.0, 3.0)
    assert held and pos < 1e-6
    _, cold, _, _ = lib.run(replace(steady, x0=np.zeros(24)), 600.0, 5.0, 3.0)
    assert cold > 100 * max(pos, 1e-9)
