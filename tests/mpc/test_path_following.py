"""Path following: the path-following NMPC, MSS's LOS laws as its outer loop, ``[path]``.

The shipped ``path_following`` (the Otter on SIMotter's waypoints in its 0.3 m/s current)
reaches the last waypoint both ways, the path-following NMPC with under half the cross-track
error of MSS's ALOS feeding the NMPC's heading; ``path_3d`` (REMUS 100, a 3-D lawn-mower)
completes under 1 m rms; the C controller of the path-following NMPC equals Python's at every
step; bad paths are one line naming the key.
"""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from support import ROOT

from rbk_sym.cli import main
from rbk_sym.io.vessel import load_vessel
from rbk_sym.marine.simulate import rk4_step
from rbk_sym.mpc.nmpc import NMPC
from rbk_sym.mpc.path_task import PathTask
from rbk_sym.mpc.scenario import load_scenario

PATH_FOLLOWING = (ROOT / "rbk_sym" / "scenarios" / "path_following.toml").read_text()


def _json(capsys: pytest.CaptureFixture[str], *argv: str) -> dict:  # type: ignore[type-arg]
    assert main(["nmpc", *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


@pytest.mark.slow
def test_remus100_completes_the_3d_lawn_mower_on_alos3d(capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    """In 6 DOF, MSS's ALOS3D feeding the NMPC's heading, pitch and speed (the positions'
    weights dropped: the law steers them). The path-following NMPC's runs, the Otter's and this
    one's, are the README's commands: tests/readme_claims.py checks them on the README's run."""
    d = _json(capsys, "--vessel", "remus100", "--scenario", "path_3d", "--guidance", "alos")
    assert d["reached"] and d["path"]["completed"] and d["path"]["follow"] == "alos"
    assert d["path"]["cross_track_rms_m"] < 1.0 and d["path"]["cross_track_max_m"] < 3.0


@pytest.mark.parametrize(
    ("old", "new", "says"),
    [("[0, 200], [150, 200]", "[0, 200], [0, 200], [150, 200]", "are the same (repeated point)"),
     ("points = [[0, 0], [0, 200], [150, 200], [150, -50], [-100, -50], [-100, 250], [200, 250]]",
      "points = [[0, 0]]", "path.points: must be 2 or more waypoints"),
     ("R_switch = 5.0", "R_switch = 500.0", "path.R_switch: 500 m must be shorter than the shortest"),
     ("[0, 200], [150, 200]", "[0, nan], [150, 200]", "path.points[1][1]: must be a number in"),
     ("speed = 1.4", "speed = 0.0", "path.speed: must be a number in (0, 100]"),
     ('follow = "nmpc"', 'follow = "pid"', "path.follow: must be one of nmpc, los, ilos, alos"),
     ("kappa = 0.001", "kappa = 0.001\ncolour = 1", "path.colour: unknown key"),
     ("intermediate = 2", "intermediate = 2\nlawn_mower = {lanes = 2}", "path: give points or lawn_mower")],
)  # fmt: skip
def test_bad_paths_are_one_line(old: str, new: str, says: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    assert old in PATH_FOLLOWING
    f = tmp_path / "s.toml"
    f.write_text(PATH_FOLLOWING.replace(old, new, 1))
    assert main(["nmpc", "--vessel", "otter", "--scenario", str(f), "--steps", "2"]) == 2
    err = capsys.readouterr().err.strip()
    assert says in err and "\n" not in err, err


def test_guidance_needs_a_path(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["nmpc", "--vessel", "otter", "--guidance", "alos", "--steps", "2"]) == 2
    assert "--guidance: scenario 'otter' has no [path]" in capsys.readouterr().err


@pytest.mark.slow
@pytest.mark.needs_cc
def test_the_c_path_following_controller_equals_python(tmp_path: Path) -> None:
    """``mpc-c`` of ``path_following``: closed_loop.c's plant is the controller's model (s
    integrated); Python's NMPC on the same loop, state and input to 1e-9 of their scale."""
    out, steps = tmp_path / "c", 300
    assert (
        main(["mpc-c", "--vessel", "otter", "--scenario", "path_following", "--out", str(out)]) == 0
    )
    cas = Path(ca.__file__).parent
    cmd = ["gcc", "-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-O2", f"-I{out}",
           f"-I{cas / 'include'}", *sorted(map(str, out.glob("*.c"))), "-o", str(out / "cl"),
           f"-L{cas}", "-lhpipm", "-lblasfeo", f"-Wl,-rpath,{cas}", "-lm"]  # fmt: skip
    r = subprocess.run(cmd, capture_output=True, text=True, check=False)
    assert r.returncode == 0, r.stderr
    c = json.loads(subprocess.run([str(out / "cl"), str(steps), "--trajectory"], capture_output=True,
                                  text=True, check=True).stdout)  # fmt: skip
    sc, otter = load_scenario("path_following"), load_vessel("otter")
    ss = sc.state_space(otter)
    task = PathTask(sc.path, ss, sc.dt)  # type: ignore[arg-type]
    ssa = task.controller_model()
    ctrl = NMPC(ssa, task.controller_settings(sc.settings(ss, "rti")))
    x, th, u_prev, X, U = np.r_[sc.initial_state(ss), 0.0], sc.params(), np.zeros(ssa.n_u), [], []
    X.append(x)
    for _ in range(steps):
        u, _info = ctrl.solve(x, np.zeros(ssa.nx), u_prev=u_prev, params=th)

        def f(z: np.ndarray, _t: float, u: np.ndarray = u) -> np.ndarray:
            return np.asarray(ssa.f(z, u, th)).ravel()

        for _i in range(sc.plant_substeps):
            x = np.asarray(rk4_step(f, x, sc.dt / sc.plant_substeps)).ravel()
        X.append(x)
        U.append(u)
        u_prev = u
    X, U = np.array(X), np.array(U)
    assert np.abs((np.array(c["X"]) - X) / np.maximum(1.0, np.abs(X).max(axis=0))).max() < 1e-9
    assert np.abs((np.array(c["U"]) - U) / np.maximum(1.0, np.abs(U).max(axis=0))).max() < 1e-9
    assert c["status_counts"] == {"SUCCESS": steps} and X[-1, -1] > 200.0  # s: 150 s on


def test_simulate_draws_a_scenarios_path(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    png = tmp_path / "track.png"
    argv = ["simulate", "--vessel", "otter", "--dofs", "3dof", "--T", "5"]
    assert main([*argv, "--path", "path_following", "--plot", str(png)]) == 0
    assert png.stat().st_size > 10_000
    capsys.readouterr()
    assert main([*argv, "--path", "path_following"]) == 2
    assert "--path: draws a scenario's path on --plot's figure" in capsys.readouterr().err
    assert main([*argv, "--path", "otter", "--plot", str(png)]) == 2
    assert "--path: scenario 'otter' has no [path]" in capsys.readouterr().err
