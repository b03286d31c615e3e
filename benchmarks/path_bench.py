"""Path following on SIMotter's path: the path-following NMPC against MSS's ALOS, and its C step.

    python benchmarks/path_bench.py [--mss DIR] [--T 1000] [--steps 600]

1. The shipped ``path_following`` scenario (the Otter on MSS SIMotter.m's waypoints in its
   0.3 m/s current) by the path-following NMPC (Python, RTI on HPIPM), and, with ``--mss`` (an
   MSS checkout or export) and GNU Octave, MSS's own SIMotter.m closed loop with ALOS
   (``benchmarks/octave/simotter_alos.m``: SIMotter's Otter with its payload, propeller
   dynamics, PID heading autopilot and LOS observer) for ``--T`` seconds. Both tracks'
   *steady* cross-track error: over the legs after the first, from 40 m into each leg (the
   turn's transient over) to its end; the goal: the NMPC's at most half of ALOS's.
2. The C controllers of ``rbk-sym mpc-c`` (gcc -O2) on the Otter with the scenario's horizon,
   interval and RK4 substeps: the path-following NMPC, and the setpoint NMPC of the same
   scenario without its path (heading 90 deg, 1.4 m/s), ``--steps`` closed-loop steps each,
   the medians of their step times and the ratio; the goal: at most 1.2. Also the setpoint
   NMPC of the path-following NMPC's own model and sizes (``s`` and ``v_s`` in it, without the
   path's cost): what the path's cost itself adds.

Prints one JSON object.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import casadi as ca
import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from rbk_sym.cli import main as rbk  # noqa: E402
from rbk_sym.guidance.paths import WaypointPath  # noqa: E402
from rbk_sym.io.vessel import load_vessel  # noqa: E402
from rbk_sym.mpc.closed_loop import run_scenario  # noqa: E402
from rbk_sym.mpc.scenario import load_scenario  # noqa: E402

SCENARIO = ROOT / "rbk_sym" / "scenarios" / "path_following.toml"


def steady_cross_track(path: WaypointPath, XY: np.ndarray) -> dict[str, float]:
    """The rms and max of the cross-track error over legs >= 1, 40 m into each leg on."""
    leg, rows = 0, []
    for p in XY:
        e = path.errors(p, leg)
        leg = e.leg
        rows.append((e.leg, e.along, e.cross))
    r = np.array(rows)
    on = (r[:, 0] >= 1) & (r[:, 1] > 40.0) & (r[:, 1] < path.lengths[r[:, 0].astype(int)])
    return {"rms_m": float(np.sqrt(np.mean(r[on, 2] ** 2))),
            "max_m": float(np.abs(r[on, 2]).max()), "samples": int(on.sum())}  # fmt: skip


def mss_alos(mss: Path, T: float) -> np.ndarray:
    """SIMotter.m's ALOS closed loop in GNU Octave: the positions (rows of x, y)."""
    import scipy.io as sio

    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "alos.mat"
        code = (f"addpath('{ROOT / 'benchmarks' / 'octave'}'); "
                f"simotter_alos('{mss}', '{out}', {T}, 2)")  # fmt: skip
        subprocess.run(["octave", "--no-gui", "--quiet", "--norc", "--eval", code],
                       capture_output=True, text=True, check=False)  # fmt: skip
        if not out.exists():
            raise SystemExit("path_bench: Octave did not run simotter_alos.m (is --mss MSS?)")
        return np.asarray(sio.loadmat(out)["X"])[:, 6:8]


def c_step_us(tmp: Path, scenario: Path, steps: int) -> dict[str, float]:
    """The medians of the step and its parts (us), and QP iterations, of ``mpc-c``'s
    closed_loop of ``scenario`` on the Otter."""
    out = tmp / scenario.stem
    with contextlib.redirect_stdout(sys.stderr):  # stdout: the one JSON object
        rc = rbk(["mpc-c", "--vessel", "otter", "--scenario", str(scenario), "--out", str(out)])
    if rc != 0:
        raise SystemExit(f"path_bench: mpc-c failed on {scenario}")
    return _run_c(out, steps)


def same_size_setpoint(tmp: Path, steps: int) -> dict[str, float]:
    """The setpoint NMPC of the path-following NMPC's own model and sizes (``s`` and ``v_s``
    in it, the path's cost left out: heading 90 deg, 1.4 m/s, ``v_s`` pulled to 1.4 m/s)."""
    from dataclasses import replace

    from rbk_sym.codegen.mpc.controller import ClosedLoopSetup, controller_files
    from rbk_sym.mpc.ocp import Ocp
    from rbk_sym.mpc.path_task import PathTask

    sc = load_scenario("path_following")
    ss = sc.state_space(load_vessel("otter"))
    task = PathTask(sc.path, ss, sc.dt)  # type: ignore[arg-type]
    st = task.controller_settings(sc.settings(ss, "rti"))
    Q = np.zeros(ss.nx + 1)
    Q[[ss.state_names.index(n) for n in ("psi", "u", "v", "r")]] = (20.0, 10.0, 1.0, 1.0)
    o = Ocp.build(task.controller_model(), replace(st, Q=Q, P=10 * Q, stage_cost=None))
    ref = np.zeros(ss.nx + 1)
    ref[ss.state_names.index("psi")], ref[ss.state_names.index("u")] = np.pi / 2, 1.4
    setup = ClosedLoopSetup(name="same_size", steps=steps, plant_substeps=sc.plant_substeps, x0=np.r_[sc.initial_state(ss), 0.0],
                            references=np.tile(ref, (steps + o.dims.N + 1, 1)), theta=sc.params())  # fmt: skip
    out = tmp / "same_size"
    out.mkdir()
    for name, text in controller_files(o, "rbk_mpc", "path_bench", setup).items():
        (out / name).write_text(text)
    return _run_c(out, steps)


def _run_c(out: Path, steps: int) -> dict[str, float]:
    """Build ``out``'s controller and closed_loop (gcc -O2), run ``steps``: the medians."""
    cas = Path(ca.__file__).parent
    subprocess.run(["gcc", "-O2", f"-I{out}", f"-I{cas / 'include'}", *map(str, out.glob("*.c")),
                    "-o", str(out / "cl"), f"-L{cas}", "-lhpipm", "-lblasfeo",
                    f"-Wl,-rpath,{cas}", "-lm"], check=True)  # fmt: skip
    r = subprocess.run([str(out / "cl"), str(steps)], capture_output=True, text=True, check=True)
    d = json.loads(r.stdout)
    return {"step_us": float(d["step_us"]["median"]), **d["split_us"],
            "qp_iterations": d["qp_iterations"]["median"]}  # fmt: skip


def main() -> int:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--mss", type=Path, help="MSS (a checkout or export) for SIMotter's ALOS")
    ap.add_argument("--T", type=float, default=1000.0, help="SIMotter's run (s)")
    ap.add_argument("--steps", type=int, default=600, help="C closed-loop steps")
    a = ap.parse_args()
    sc = load_scenario("path_following")
    assert sc.path is not None
    print("path_bench: the path-following NMPC on SIMotter's path (Python)", file=sys.stderr)
    loop = run_scenario(load_vessel("otter"), sc)
    out: dict = {"nmpc": {**steady_cross_track(sc.path.path, loop.X[:, :2]),  # type: ignore[type-arg]
                          "completed": bool(loop.path and loop.path["completed"])}}  # fmt: skip
    if a.mss and shutil.which("octave"):
        print(f"path_bench: MSS SIMotter.m with ALOS in Octave, {a.T:g} s", file=sys.stderr)
        out["mss_alos"] = steady_cross_track(sc.path.path, mss_alos(a.mss.resolve(), a.T))
        out["ratio_nmpc_over_alos"] = out["nmpc"]["rms_m"] / out["mss_alos"]["rms_m"]
        out["goal_ratio"] = 0.5
    with tempfile.TemporaryDirectory() as tmp:
        t = Path(tmp)
        text = SCENARIO.read_text()
        setpoint = (
            text[: text.index("[path]")]
            + '[reference]\nkind = "setpoint"\npsi_deg = 90.0\nu = 1.4\n'
        )
        (t / "setpoint.toml").write_text(
            setpoint.replace('name = "path_following"', 'name = "setpoint"')
        )
        print("path_bench: the C controllers", file=sys.stderr)
        pf, sp = c_step_us(t, SCENARIO, a.steps), c_step_us(t, t / "setpoint.toml", a.steps)
        same = same_size_setpoint(t, a.steps)
    out["c_step_us"] = {"path_following": pf, "setpoint": sp, "setpoint_same_size": same,
                        "ratio": pf["step_us"] / sp["step_us"],
                        "ratio_same_size": pf["step_us"] / same["step_us"], "goal_ratio": 1.2}  # fmt: skip
    print(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
