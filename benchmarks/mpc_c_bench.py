"""The C controller of ``rbk-sym mpc-c`` on the 6-DOF benchmark, side by side with acados.

    python benchmarks/mpc_c_bench.py [--steps 50] [--repeats 7] [--acados-venv DIR] [--all-vessels]
                                     [--vessel NAME]

Builds the controller (gcc -O3, as the generated CMakeLists' Release build): against the
casadi wheel's HPIPM (generic BLASFEO, the default), on its own Riccati interior point
(``--qp riccati``) in double and in float (with a budget of 3 iterations a step too), and,
with ``--acados-venv`` (a venv with ``comma-deps-acados``, see
``benchmarks/acados_bench.py``), against the HPIPM and AVX2 BLASFEO that acados itself uses.
The closed loops (50 steps from rest, plant RK4 with 10 substeps) are interleaved with acados'
(``acados_bench.py --serve``: SQP_RTI, Gauss-Newton, ERK, partial-condensing HPIPM, SPEED_ABS)
and with rbk-sym's Python RTI, ``--repeats`` times; each figure is the median over the
repeats of the per-run figure. acados' own C time is its ``time_tot``. Also prints the C
closed loop against the Python one (states, statuses), the C size and the static memory.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import casadi as ca
import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from rbk_sym.codegen.mpc.controller import CBuild  # noqa: E402
from rbk_sym.codegen.mpc.scenario_c import scenario_controller  # noqa: E402
from rbk_sym.io.vessel import SHIPPED_VESSELS, load_vessel  # noqa: E402
from rbk_sym.mpc.closed_loop import run_scenario  # noqa: E402
from rbk_sym.mpc.scenario import default_scenario  # noqa: E402


def build(vessel: str, out: Path, include: list[str], lib: str, how: CBuild | None = None) -> Path:
    """The controller of ``vessel``'s scenario and closed_loop in ``out``, built against ``lib``
    (HPIPM), or on its own QP solver (``how.qp == "riccati"``: no library)."""
    how = how or CBuild()
    v = load_vessel(vessel)
    _, files = scenario_controller(v, default_scenario(v), "rbk_mpc", "rbk-sym mpc-c --out DIR",
                                   build=how)  # fmt: skip
    out.mkdir(parents=True, exist_ok=True)
    for name, text in files.items():
        (out / name).write_text(text)
    exe = out / "closed_loop"
    srcs = ["rbk_mpc.c", "rbk_mpc_model.c", "closed_loop.c"] + (
        ["rbk_mpc_ipm.c"] if how.qp == "riccati" else []
    )
    libs = [f"-L{lib}", "-lhpipm", "-lblasfeo", f"-Wl,-rpath,{lib}"] if how.qp == "hpipm" else []
    cmd = ["gcc", "-std=c99", "-O3", "-Wall", "-Wextra", "-Wpedantic", "-Werror", f"-I{out}",
           *[f"-I{d}" for d in include], *[str(out / f) for f in srcs], "-o", str(exe), *libs, "-lm"]  # fmt: skip
    subprocess.run(cmd, check=True)
    return exe


def run_c(exe: Path, steps: int, lib: str, *extra: str) -> dict:
    env = {**os.environ, "LD_LIBRARY_PATH": lib}  # libhpipm finds its libblasfeo
    r = subprocess.run(
        [str(exe), str(steps), *extra], capture_output=True, text=True, check=True, env=env
    )
    return json.loads(r.stdout)


def acados_dir(venv: Path) -> str:
    """The install tree (lib, include) of ``comma-deps-acados`` in ``venv``."""
    return subprocess.run([str(venv / "bin" / "python"), "-c", "import acados; print(acados.DIR)"],
                          capture_output=True, text=True, check=True).stdout.strip()  # fmt: skip


def acados_server(venv: Path, steps: int) -> subprocess.Popen[str]:
    site = acados_dir(venv)
    env = {**os.environ, "LD_LIBRARY_PATH": f"{site}/lib"}
    p = subprocess.Popen([str(venv / "bin" / "python"), str(ROOT / "benchmarks" / "acados_bench.py"),
                          "--serve", "--steps", str(steps)], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                         text=True, env=env)  # fmt: skip
    assert p.stdout is not None and json.loads(p.stdout.readline()) == {"ready": True}
    return p


def acados_run(p: subprocess.Popen[str]) -> dict:
    assert p.stdin is not None and p.stdout is not None
    p.stdin.write("run\n")
    p.stdin.flush()
    return json.loads(p.stdout.readline())


def med(runs: list[dict], *path: str) -> float:
    vals = []
    for r in runs:
        for k in path:
            r = r[k]
        vals.append(float(r))  # type: ignore[arg-type]
    return float(np.median(vals))


def worst_step(each: list[list[float]]) -> float:
    """The slowest step after the first over its median, each step's time the fastest of the
    repeats: the spread of the algorithm (QP iterations), without the machine's interruptions."""
    t = np.min(np.array(each), axis=0)
    return float(t[1:].max() / np.median(t))


def main() -> int:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--steps", type=int, default=50)
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument(
        "--acados-venv", type=Path, help="a venv with comma-deps-acados (benchmark only)"
    )
    ap.add_argument(
        "--all-vessels",
        action="store_true",
        help="also every shipped vessel's scenario, C against Python",
    )
    ap.add_argument("--vessel", default="nmpc_benchmark", help="the vessel whose scenario runs")
    args = ap.parse_args()
    ca_dir = Path(ca.__file__).parent
    builds: dict[str, tuple[Path, str]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        print("building the C controllers (casadi wheel's HPIPM, riccati) ...", file=sys.stderr)
        builds["C, casadi wheel's HPIPM (generic BLASFEO)"] = (
            build(args.vessel, Path(tmp) / "generic", [str(ca_dir / "include")], str(ca_dir)),
            str(ca_dir),
        )
        for i, (label, how) in enumerate(RICCATI.items()):
            builds[label] = (build(args.vessel, Path(tmp) / f"riccati{i}", [], "", how), "")
        server = None
        if args.acados_venv:
            site = acados_dir(args.acados_venv)
            inc = [f"{site}/include/hpipm/include", f"{site}/include/blasfeo/include"]
            print("building the C controller (acados' HPIPM, AVX2 BLASFEO) ...", file=sys.stderr)
            builds["C, acados' HPIPM (AVX2 BLASFEO)"] = (
                build("nmpc_benchmark", Path(tmp) / "avx2", inc, f"{site}/lib"),
                f"{site}/lib",
            )
            print("acados: generating and compiling its solver ...", file=sys.stderr)
            server = acados_server(args.acados_venv, args.steps)
        runs: dict[str, list[dict]] = {k: [] for k in builds}
        ac_runs: list[dict] = []
        py_runs: list[dict] = []
        v = load_vessel(args.vessel)
        sc = default_scenario(v)
        for i in range(args.repeats):
            print(f"repeat {i + 1}/{args.repeats} ...", file=sys.stderr)
            for name, (exe, lib) in builds.items():
                runs[name].append(run_c(exe, args.steps, lib, "--trajectory"))
            if server is not None:
                ac_runs.append(acados_run(server))
            py_runs.append(run_scenario(v, sc, "rti", args.steps).figures())
        if server is not None:
            server.communicate("stop\n")
        first = next(iter(builds.values()))
        traj = run_c(first[0], args.steps, first[1], "--trajectory")
        ric = run_c(builds[next(iter(RICCATI))][0], args.steps, "", "--trajectory")
        sizes = {
            f.name: f.stat().st_size for f in first[0].parent.iterdir() if f.suffix in (".c", ".h")
        }
    py = run_scenario(v, sc, "rti", args.steps)
    rel = float(
        (np.abs(np.array(traj["X"]) - py.X) / np.maximum(1.0, np.abs(py.X).max(axis=0))).max()
    )

    print(
        f"{args.vessel}, {args.steps} steps, medians of {args.repeats} interleaved runs (microseconds);"
    )
    print("worst = the slowest step after the first / the median, each step's fastest of the runs")
    print(
        f"{'controller':44} {'median':>8} {'max>1st':>8} {'max/med':>8} {'worst':>6} {'lin':>6} {'prep':>6} {'qp':>6} {'QP it':>6} {'cost':>10}"
    )
    for name, rs in runs.items():
        m, mx = med(rs, "step_us", "median"), med(rs, "step_us", "max_after_first")
        w = worst_step([r["step_us_each"] for r in rs])
        print(f"{name:44} {m:8.1f} {mx:8.1f} {mx / m:8.2f} {w:6.2f} {med(rs, 'split_us', 'linearization'):6.1f} "
              f"{med(rs, 'split_us', 'qp_preparation'):6.1f} {med(rs, 'split_us', 'qp_solve'):6.1f} "
              f"{med(rs, 'qp_iterations', 'median'):6g} {rs[0]['closed_loop_cost']:10.6g}")  # fmt: skip
    pm, pmx = (
        1e3 * med(py_runs, "solve_ms", "median"),
        1e3 * med(py_runs, "solve_ms", "max_after_first"),
    )
    print(f"{'Python RTI (rbk_sym.mpc, same HPIPM as C generic)':44} {pm:8.1f} {pmx:8.1f} {pmx / pm:8.2f} "
          f"{'':6} {'':6} {'':6} {'':6} {med(py_runs, 'iterations', 'median'):6g} {py_runs[0]['closed_loop_cost']:10.6g}")  # fmt: skip
    if ac_runs:
        am, amx = 1e3 * med(ac_runs, "internal_median"), 1e3 * med(ac_runs, "internal_max")
        w = worst_step([r["internal_each"] for r in ac_runs])
        print(f"{'acados SQP-RTI, time_tot (AVX2 BLASFEO)':44} {am:8.1f} {amx:8.1f} {amx / am:8.2f} {w:6.2f} "
              f"{'':6} {'':6} {'':6} {'':6} {ac_runs[0]['cost']:10.6g}")  # fmt: skip
        print(f"{'acados SQP-RTI, around its Python call':44} {1e3 * med(ac_runs, 'median'):8.1f} "
              f"{1e3 * med(ac_runs, 'max_after_first'):8.1f}")  # fmt: skip
        for name, rs in runs.items():
            print(f"{name} / acados time_tot (median): {med(rs, 'step_us', 'median') / am:.2f}")
    c0 = next(iter(runs.values()))
    print(f"C generic / Python RTI (median): {med(c0, 'step_us', 'median') / pm:.2f}")
    for label in RICCATI:
        print(f"{label} / C casadi wheel's HPIPM (median): "
              f"{med(runs[label], 'step_us', 'median') / med(c0, 'step_us', 'median'):.2f}")  # fmt: skip
    rel_r = float((np.abs(np.array(ric["X"]) - np.array(traj["X"])) /
                   np.maximum(1.0, np.abs(py.X).max(axis=0))).max())  # fmt: skip
    print(f"riccati (double) vs HPIPM closed loop in C: max relative state difference {rel_r:.1e}")
    print(f"C vs Python closed loop: max relative state difference {rel:.1e}, statuses equal: "
          f"{traj['statuses'] == list(py.statuses)}")  # fmt: skip
    print(
        f"emitted C: {sum(sizes.values())} bytes ({', '.join(f'{k} {n}' for k, n in sorted(sizes.items()))})"
    )
    mem = c0[0]["memory_bytes"]
    print(f"static memory: solver struct {mem['solver']} bytes, work memory {mem['work']} bytes")
    if args.all_vessels:
        every_vessel(ca_dir)
    return 0


#: The controller on its own QP solver: double, float, float with a budget of 3 iterations
RICCATI = {
    "C, riccati (double)": CBuild(qp="riccati"),
    "C, riccati (float)": CBuild(qp="riccati", real="float"),
    "C, riccati (float, budget 3)": CBuild(qp="riccati", real="float", max_qp_iterations=3),
}


def every_vessel(ca_dir: Path) -> None:
    """Each shipped vessel's default scenario: C (casadi wheel's HPIPM) against Python RTI."""
    print("every shipped vessel's scenario, one run each (casadi wheel's HPIPM):")
    print(
        f"{'vessel':16} {'steps':>5} {'C median us':>12} {'Python median us':>17} {'C / Python':>10} {'max rel state diff':>19} {'same statuses':>14}"
    )
    for name in SHIPPED_VESSELS:
        with tempfile.TemporaryDirectory() as tmp:
            exe = build(name, Path(tmp), [str(ca_dir / "include")], str(ca_dir))
            v = load_vessel(name)
            sc = default_scenario(v)
            c = run_c(exe, sc.steps, str(ca_dir), "--trajectory")
        py = run_scenario(v, sc, "rti")
        rel = float(
            (np.abs(np.array(c["X"]) - py.X) / np.maximum(1.0, np.abs(py.X).max(axis=0))).max()
        )
        cm, pm = c["step_us"]["median"], 1e3 * float(np.median(py.solve_ms))
        print(
            f"{name:16} {sc.steps:5d} {cm:12.1f} {pm:17.1f} {cm / pm:10.2f} {rel:19.1e} {c['statuses'] == list(py.statuses)!s:>14}"
        )


if __name__ == "__main__":
    sys.exit(main())
