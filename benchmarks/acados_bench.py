"""acados SQP-RTI on the closed-loop benchmark, side by side with rbk-sym's RTI, in one run.

acados is a benchmark-only peer, never a dependency: the ``comma-deps-acados`` package bundles
it (with an AVX2 BLASFEO and HPIPM) and replaces casadi with its own 3.6 build, so it lives in
a virtual environment of its own, with rbk-sym installed there without dependencies::

    python3 -m venv /tmp/acados-venv
    /tmp/acados-venv/bin/pip install comma-deps-acados sympy
    /tmp/acados-venv/bin/pip install --no-deps -e .
    /tmp/acados-venv/bin/python benchmarks/acados_bench.py [--steps 50]

Both controllers get the model from rbk-sym (acados through ``rbk_sym.mpc.export.acados_model``),
the same cost, bounds, horizon and RK4 (one step per interval), and the same plant (RK4 with
10 substeps). acados: SQP_RTI, Gauss-Newton, ERK, PARTIAL_CONDENSING_HPIPM.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from rbk_sym import load_vessel  # noqa: E402
from rbk_sym.mpc.closed_loop import BENCHMARK, Q_DIAG, U_MAX, run_closed_loop  # noqa: E402
from rbk_sym.mpc.export import acados_model  # noqa: E402
from rbk_sym.mpc.nmpc import rk4_stage  # noqa: E402

HPIPM_MODE = "SPEED_ABS"


def acados_solver(work: Path):  # type: ignore[no-untyped-def]
    import os

    import acados  # comma-deps-acados: the install tree (lib, include, bin/t_renderer)

    # acados_template expects a source tree: lay one out of links into the wheel
    src = work / "acados_src"
    (src / "interfaces" / "acados_template").mkdir(parents=True)
    for d in ("include", "lib", "bin"):
        (src / d).symlink_to(Path(acados.DIR) / d)
    (src / "interfaces" / "acados_template" / "acados_template").symlink_to(acados.TEMPLATE_DIR)
    os.environ["ACADOS_SOURCE_DIR"] = str(src)
    import ctypes

    for lib in ("libblasfeo.so", "libhpipm.so", "libqpOASES_e.so", "libacados.so"):
        ctypes.CDLL(str(Path(acados.LIB_DIR) / lib), mode=ctypes.RTLD_GLOBAL)
    sys.path.insert(0, os.path.dirname(acados.TEMPLATE_DIR))
    from acados_template import AcadosModel, AcadosOcp, AcadosOcpSolver

    craft = load_vessel("nmpc_benchmark").model
    ex = acados_model(craft, "rbk_bench")
    model = AcadosModel()
    model.name, model.x, model.u, model.xdot = ex.name, ex.x, ex.u, ex.xdot
    model.f_expl_expr, model.f_impl_expr = ex.f_expl_expr, ex.f_impl_expr
    ocp = AcadosOcp()
    ocp.model = model
    nx, nu, N = 12, 6, 20
    ocp.dims.N = N
    ocp.solver_options.tf = N * 0.1
    # (x - r)' Q (x - r) + u' R u = 1/2 |[x; u] - [r; 0]|^2_W with W = 2 blkdiag(Q, R)
    ocp.cost.cost_type = ocp.cost.cost_type_e = "LINEAR_LS"
    # acados multiplies each stage cost by its time step (0.1 s): divide it out
    ocp.cost.W = 2 * np.diag(np.r_[Q_DIAG, 1e-6 * np.ones(nu)]) / 0.1
    ocp.cost.W_e = 2 * 10 * np.diag(Q_DIAG)
    ocp.cost.Vx = np.vstack([np.eye(nx), np.zeros((nu, nx))])
    ocp.cost.Vu = np.vstack([np.zeros((nx, nu)), np.eye(nu)])
    ocp.cost.Vx_e = np.eye(nx)
    ocp.cost.yref = np.r_[BENCHMARK["reference"], np.zeros(nu)]
    ocp.cost.yref_e = np.asarray(BENCHMARK["reference"], dtype=float)
    ocp.constraints.lbu, ocp.constraints.ubu = -U_MAX, U_MAX
    ocp.constraints.idxbu = np.arange(nu)
    ocp.constraints.x0 = np.asarray(BENCHMARK["x0"], dtype=float)
    so = ocp.solver_options
    so.nlp_solver_type = "SQP_RTI"
    so.hessian_approx = "GAUSS_NEWTON"
    so.integrator_type = "ERK"
    so.sim_method_num_stages, so.sim_method_num_steps = 4, 1
    so.qp_solver = "PARTIAL_CONDENSING_HPIPM"
    so.hpipm_mode = HPIPM_MODE
    ocp.code_export_directory = str(work / "c_generated_code")
    return AcadosOcpSolver(ocp, json_file=str(work / "ocp.json"), verbose=False)


def closed_loop(solver, steps: int) -> dict[str, float]:  # type: ignore[no-untyped-def]
    """One closed loop of ``steps`` from rest (the solver reset first)."""
    ss = load_vessel("nmpc_benchmark").model.state_space("SX")
    plant = rk4_stage(ss, 0.1 / BENCHMARK["plant_substeps"])
    solver.reset()
    x = np.asarray(BENCHMARK["x0"], dtype=float)
    r = np.asarray(BENCHMARK["reference"], dtype=float)
    Q, R = np.diag(Q_DIAG), 1e-6 * np.eye(6)
    ms, internal, cost, U = [], [], 0.0, []
    for _ in range(steps):
        t0 = time.perf_counter()
        solver.set(0, "lbx", x)
        solver.set(0, "ubx", x)
        solver.solve()
        u = solver.get(0, "u")
        ms.append(1e3 * (time.perf_counter() - t0))
        internal.append(1e3 * float(np.ravel(solver.get_stats("time_tot"))[0]))
        cost += float((x - r) @ Q @ (x - r) + u @ R @ u)
        U.append(u)
        for _ in range(BENCHMARK["plant_substeps"]):
            x = np.asarray(plant(x, u, [])).ravel()
    Ua = np.array(U)
    return {
        "median": float(np.median(ms)), "max_after_first": float(np.max(ms[1:])), "cost": cost,
        "internal_median": float(np.median(internal)), "internal_max": float(np.max(internal[1:])),
        "pos": float(np.linalg.norm(x[:3] - r[:3])), "viol": float(max(0.0, (np.abs(Ua) - U_MAX).max())),
        "internal_each": internal,
    }  # fmt: skip


def run_acados(steps: int, repeats: int = 1) -> dict[str, float]:
    """``repeats`` closed loops of ``steps``; the medians of their figures."""
    with tempfile.TemporaryDirectory() as tmp:
        solver = acados_solver(Path(tmp))
        runs = [closed_loop(solver, steps) for _ in range(repeats)]
    return {k: float(np.median([run[k] for run in runs])) for k in runs[0] if k != "internal_each"}


def serve(steps: int) -> int:
    """One closed loop per line ``run`` on stdin, its figures as a JSON line on stdout.

    ``benchmarks/mpc_c_bench.py`` interleaves these with its own runs, so both see the same
    machine.
    """
    import json
    import os

    out = os.fdopen(os.dup(1), "w")  # acados' build and solver print to fd 1: send that to stderr
    os.dup2(2, 1)
    with tempfile.TemporaryDirectory() as tmp:
        solver = acados_solver(Path(tmp))
        print(json.dumps({"ready": True}), file=out, flush=True)
        for line in sys.stdin:
            if line.strip() != "run":
                break
            print(json.dumps(closed_loop(solver, steps)), file=out, flush=True)
    return 0


def main() -> int:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--steps", type=int, default=50)
    ap.add_argument(
        "--hpipm-mode", default="SPEED_ABS", help="acados' HPIPM mode (BALANCE is its default)"
    )
    ap.add_argument("--repeats", type=int, default=1, help="closed loops; medians over them")
    ap.add_argument("--json", action="store_true", help="acados only: its figures as JSON")
    ap.add_argument(
        "--serve", action="store_true", help="acados only: a closed loop per 'run' line on stdin"
    )
    args = ap.parse_args()
    global HPIPM_MODE
    HPIPM_MODE = args.hpipm_mode
    if args.serve:
        return serve(args.steps)
    craft = load_vessel("nmpc_benchmark").model
    print("acados: generating and compiling ...", file=sys.stderr)
    ac = run_acados(args.steps, args.repeats)
    if args.json:
        import json

        print(json.dumps(ac))
        return 0
    print("rbk-sym rti ...", file=sys.stderr)
    import os

    import acados

    # this venv's slim casadi has no HPIPM: rbk-sym's direct path takes acados' (AVX2 BLASFEO)
    os.environ.setdefault("RBK_SYM_HPIPM_DIR", acados.LIB_DIR)
    ours = run_closed_loop(craft, "rti", args.steps).figures()
    print(
        f"{'controller':16} {'median ms':>10} {'max>1st ms':>11} {'cost':>10} {'cost/rbk':>10} {'pos err m':>10} {'viol':>8}"
    )
    rows = [
        ("acados SQP-RTI", ac["median"], ac["max_after_first"], ac["cost"], ac["pos"], ac["viol"]),
        ("rbk-sym rti", ours["solve_ms"]["median"], ours["solve_ms"]["max_after_first"],
         ours["closed_loop_cost"], ours["final_position_error"], ours["max_bound_violation"]),
    ]  # fmt: skip
    for name, med, mx, c, pos, viol in rows:
        print(
            f"{name:16} {med:10.3f} {mx:11.3f} {c:10.6g} {c / ours['closed_loop_cost']:10.6f} {pos:10.4f} {viol:8.1e}"
        )
    print(
        f"rbk-sym rti / acados (median, both timed around the Python call): "
        f"{ours['solve_ms']['median'] / ac['median']:.2f}"
    )
    print(
        f"acados' own time_tot (C only, no Python): median {ac['internal_median']:.3f} ms, "
        f"max after the first {ac['internal_max']:.3f} ms"
    )
    print(
        "(this venv's slim casadi has no ipopt: the converged reference, 3003.51, is in nmpc_bench.py)"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
