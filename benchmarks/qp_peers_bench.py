"""The Riccati interior point of ``mpc-c --qp riccati`` side by side with OSQP and TinyMPC.

    python benchmarks/qp_peers_bench.py --peers-venv DIR [--steps 100] [--repeats 20]

The problem is the Otter's, linearized: its shipped scenario's model (3-DOF, the two
propellers) about its steady state at 1.5 m/s (the closed loop's end), discretized (zero-order
hold, its dt), its Q and R, its horizon and its propellers' bounds, in deviations from the
trim (the input-rate terms left out: TinyMPC has none). A closed loop of ``--steps`` on the
linear plant from a 30 deg heading and 0.5 m/s speed error runs each solver: its solve time
per step (median, max), its closed-loop cost, and its first inputs against the double
interior point's (the reference). ``DIR`` is a venv with ``osqp`` (1.1.3) and ``tinympc``
(0.0.8) from PyPI; they run there (``--peer``). Times: this solver's and OSQP's measured in
C (``solve_time``), TinyMPC's around its Python call (its C++ solve, pybind11 in between).
"""

from __future__ import annotations

import argparse
import ctypes
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent

DRIVER = r"""
#include <string.h>
#include <time.h>
#include "q_ipm.h"
/* LTI stages: A, B, Q, R (column-major), input bounds as rows; reps solves, the mean time. */
int solve_lti(const q_real *A, const q_real *B, const q_real *Q, const q_real *QN, const q_real *R,
              const q_real *lo, const q_real *hi, const q_real *x0, int reps, q_real *u, q_real *x,
              double *us, int *iters) {
    static q_ipm_work w;
    static q_real G[Q_IPM_NZ * Q_IPM_NU], zero[Q_IPM_NZ * Q_IPM_NZ], b[Q_IPM_NX];
    static q_real uu[Q_IPM_N][Q_IPM_NU];
    q_ipm_qp qp;
    q_ipm_info info;
    int ng[Q_IPM_N + 1], k, i, st = 0;
    struct timespec t0, t1;
    memset(G, 0, sizeof G);
    for (i = 0; i < Q_IPM_NU; i++) G[i + Q_IPM_NU * i] = 1;
    for (k = 0; k <= Q_IPM_N; k++) {
        ng[k] = k < Q_IPM_N ? Q_IPM_NU : 0;
        qp.Q[k] = k < Q_IPM_N ? Q : QN;
        qp.q[k] = zero;
        qp.G[k] = G;
        qp.lo[k] = lo;
        qp.hi[k] = hi;
        if (k < Q_IPM_N) {
            qp.A[k] = A; qp.B[k] = B; qp.b[k] = b; qp.S[k] = zero; qp.R[k] = R; qp.r[k] = zero;
        }
    }
    qp.x0 = x0;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (k = 0; k < reps; k++) {
        memset(uu, 0, sizeof uu);
        st = q_ipm_solve(&qp, ng, 50, (q_real)1e-8, 0, &uu[0][0], x, &w, &info);
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    memcpy(u, uu, sizeof uu);
    *us = (1e6 * (double)(t1.tv_sec - t0.tv_sec) + 1e-3 * (double)(t1.tv_nsec - t0.tv_nsec)) / reps;
    *iters = info.iterations;
    return st;
}
"""


def otter_lti() -> dict[str, np.ndarray]:
    """The Otter's scenario, linearized and discretized about its steady state at 1.5 m/s."""
    sys.path.insert(0, str(ROOT))
    import casadi as ca

    from rbk_sym.io.vessel import load_vessel
    from rbk_sym.mpc.closed_loop import run_scenario
    from rbk_sym.mpc.ocp import Ocp
    from rbk_sym.mpc.scenario import default_scenario
    from rbk_sym.rigid.linear import zoh

    v = load_vessel("otter")
    sc = default_scenario(v)
    ss = sc.state_space(v)
    o = Ocp.build(ss, sc.settings(ss, "rti"))
    cl = run_scenario(v, sc, "rti")
    xs, us = cl.X[-1].copy(), cl.U[-1].copy()
    x, u = ca.SX.sym("x", ss.nx), ca.SX.sym("u", ss.n_u)
    th = [ca.DM(np.asarray(sc.params(None), dtype=float))] if ss.f.n_in() == 3 else []
    f = ss.f(x, u, *th)
    jac = ca.Function("lin", [x, u], [ca.jacobian(f, x), ca.jacobian(f, u)])
    Ac, Bc = (np.array(m) for m in jac(xs, us))
    Ad, Bd = zoh(Ac, Bc, o.settings.dt)
    nx = ss.nx
    Q, R = np.asarray(o.cost.Q)[:nx, :nx], np.asarray(o.cost.R)
    return {"A": Ad, "B": Bd, "Q": Q, "R": R, "QN": 10 * Q, "N": np.array(o.dims.N),
            "u_lo": np.asarray(o.constraints.u_lo) - us, "u_hi": np.asarray(o.constraints.u_hi) - us,
            "x0": np.r_[0, 0, np.deg2rad(30), -0.5, 0, 0][:nx]}  # fmt: skip


def ours(p: dict[str, np.ndarray], steps: int, reps: int, real: str, tmp: Path) -> dict:
    """The Riccati interior point (the template mpc-c emits) in a closed loop on the LTI plant."""
    sys.path.insert(0, str(ROOT))
    from rbk_sym.codegen.mpc.model import real_typedef
    from rbk_sym.codegen.printer import single_precision
    from rbk_sym.io.templates import render

    N, nx, nu = int(p["N"]), p["A"].shape[0], p["B"].shape[1]
    vals = {
        "P": "q",
        "PU": "Q",
        "real": real,
        "N": N,
        "NX": nx,
        "NU": nu,
        "NG": nu,
        "real_typedef": real_typedef("q", real),
    }
    fix = single_precision if real == "float" else (lambda s: s)
    (tmp / "q_ipm.h").write_text(fix(render("rbk_sym.codegen", "ocp_ipm.h.in", **vals)))
    (tmp / "q_ipm.c").write_text(fix(render("rbk_sym.codegen", "ocp_ipm.c.in", **vals)))
    (tmp / "drv.c").write_text(DRIVER)
    lib = tmp / f"libq_{real}.so"
    subprocess.run(["gcc", "-std=c99", "-O2", "-fPIC", "-shared", "-D_POSIX_C_SOURCE=199309L",
                    "-I", str(tmp), str(tmp / "q_ipm.c"), str(tmp / "drv.c"), "-o", str(lib), "-lm"],
                   check=True)  # fmt: skip
    so = ctypes.CDLL(str(lib))
    dt = np.float32 if real == "float" else np.float64

    def arr(a: np.ndarray) -> np.ndarray:
        return np.ascontiguousarray(np.asarray(a, dtype=dt).ravel(order="F"))

    fixed = [arr(p[k]) for k in ("A", "B", "Q", "QN", "R", "u_lo", "u_hi")]
    x, times, U0, cost = p["x0"].copy(), [], [], 0.0
    for _ in range(steps):
        u, X = np.zeros(N * nu, dtype=dt), np.zeros((N + 1) * nx, dtype=dt)
        us, it = ctypes.c_double(), ctypes.c_int()
        args = [a.ctypes.data_as(ctypes.c_void_p) for a in (*fixed, arr(x))]
        so.solve_lti(*args, reps, u.ctypes.data_as(ctypes.c_void_p), X.ctypes.data_as(ctypes.c_void_p),
                     ctypes.byref(us), ctypes.byref(it))  # fmt: skip
        u0 = u[:nu].astype(float)
        times.append(us.value)
        U0.append(u0)
        cost += float(x @ p["Q"] @ x + u0 @ p["R"] @ u0)
        x = p["A"] @ x + p["B"] @ u0
    return {"us": times, "U0": np.array(U0).tolist(), "cost": cost}


def peers(p: dict[str, np.ndarray], steps: int) -> dict:
    """OSQP (sparse, the stages' variables) and TinyMPC (ADMM) in the same closed loop."""
    import osqp
    import scipy.sparse as sp
    import tinympc

    N, nx, nu = int(p["N"]), p["A"].shape[0], p["B"].shape[1]
    A, B = p["A"], p["B"]
    # OSQP: z = [x_0..x_N, u_0..u_{N-1}]
    P = sp.block_diag(
        [sp.kron(sp.eye(N), 2 * p["Q"]), 2 * p["QN"], sp.kron(sp.eye(N), 2 * p["R"])], format="csc"
    )
    Ax = sp.kron(sp.eye(N + 1), -sp.eye(nx)) + sp.kron(sp.eye(N + 1, k=-1), A)
    Bu = sp.kron(sp.vstack([sp.csc_matrix((1, N)), sp.eye(N)]), B)
    Aeq = sp.hstack([Ax, Bu])
    Aineq = sp.hstack([sp.csc_matrix((N * nu, (N + 1) * nx)), sp.eye(N * nu)])
    Acon = sp.vstack([Aeq, Aineq], format="csc")
    lo_u, hi_u = np.tile(p["u_lo"], N), np.tile(p["u_hi"], N)
    x = p["x0"].copy()
    leq = np.r_[-x, np.zeros(N * nx)]
    prob = osqp.OSQP()
    prob.setup(P, np.zeros(P.shape[0]), Acon, np.r_[leq, lo_u], np.r_[leq, hi_u], verbose=False,
               eps_abs=1e-6, eps_rel=1e-6, polishing=False)  # fmt: skip
    out: dict = {}
    t, U0, cost = [], [], 0.0
    for _ in range(steps):
        leq = np.r_[-x, np.zeros(N * nx)]
        prob.update(l=np.r_[leq, lo_u], u=np.r_[leq, hi_u])
        r = prob.solve()
        t.append(1e6 * r.info.solve_time)
        u0 = np.array(r.x[(N + 1) * nx : (N + 1) * nx + nu])
        U0.append(u0)
        cost += float(x @ p["Q"] @ x + u0 @ p["R"] @ u0)
        x = A @ x + B @ u0
    out["OSQP 1.1.3 (C, solve_time, eps 1e-6)"] = {
        "us": t,
        "U0": np.array(U0).tolist(),
        "cost": cost,
    }
    best = None
    for rho in (1e-4, 1e-3, 1e-2, 1e-1, 1.0):  # its penalty, tuned here: the lowest cost
        tm = tinympc.TinyMPC()  # N + 1 knot points: N inputs, as the others
        tm.setup(A, B, p["Q"], p["R"], N + 1, rho=rho, u_min=p["u_lo"], u_max=p["u_hi"],
                 verbose=False)  # fmt: skip
        x, t, U0, cost = p["x0"].copy(), [], [], 0.0
        for _ in range(steps):
            tm.set_x0(x)
            t0 = time.perf_counter()
            sol = tm.solve()
            t.append(1e6 * (time.perf_counter() - t0))
            u0 = np.array(sol["controls"], dtype=float).reshape(-1)[:nu]
            U0.append(u0)
            cost += float(x @ p["Q"] @ x + u0 @ p["R"] @ u0)
            x = A @ x + B @ u0
        if best is None or cost < best[1]["cost"]:
            best = (rho, {"us": t, "U0": np.array(U0).tolist(), "cost": cost})
    assert best is not None
    out[f"TinyMPC 0.0.8 (ADMM, rho {best[0]:g}, around its Python call)"] = best[1]
    return out


def main() -> int:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--peers-venv", type=Path, help="a venv with osqp and tinympc")
    ap.add_argument("--steps", type=int, default=100)
    ap.add_argument(
        "--repeats", type=int, default=20, help="solves per step for this solver's C time"
    )
    ap.add_argument("--peer", type=Path, help=argparse.SUPPRESS)  # run in the peers' venv
    args = ap.parse_args()
    if args.peer:
        p = dict(np.load(args.peer))
        print("\nPEERS " + json.dumps(peers(p, args.steps)))  # after TinyMPC's own prints
        return 0
    print("linearizing the Otter's scenario ...", file=sys.stderr)
    p = otter_lti()
    runs: dict[str, dict] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for real in ("double", "float"):
            print(f"the Riccati interior point ({real}) ...", file=sys.stderr)
            d = Path(tmp) / real
            d.mkdir()
            runs[f"rbk-sym riccati IPM ({real}, C)"] = ours(p, args.steps, args.repeats, real, d)
        if args.peers_venv:
            np.savez(Path(tmp) / "p.npz", **p)
            print("OSQP and TinyMPC ...", file=sys.stderr)
            r = subprocess.run([str(args.peers_venv / "bin" / "python"), __file__, "--peer",
                                str(Path(tmp) / "p.npz"), "--steps", str(args.steps)],
                               capture_output=True, text=True, check=True)  # fmt: skip
            runs.update(json.loads(r.stdout.rsplit("\nPEERS ", 1)[1]))
    ref = np.array(runs["rbk-sym riccati IPM (double, C)"]["U0"])
    scale = np.maximum(1.0, np.abs(ref).max(axis=0))
    N, nx, nu = int(p["N"]), p["A"].shape[0], p["B"].shape[1]
    print(f"the Otter linearized at 1.5 m/s: N = {N}, nx = {nx}, nu = {nu}, input bounds; "
          f"{args.steps} closed-loop steps (microseconds a solve)")  # fmt: skip
    print(f"{'solver':48} {'median':>8} {'max':>8} {'cost':>12} {'max |u0 - ref| / scale':>24}")
    for name, r in runs.items():
        dev = float((np.abs(np.array(r["U0"]) - ref) / scale).max())
        print(
            f"{name:48} {np.median(r['us']):8.1f} {np.max(r['us']):8.1f} {r['cost']:12.6g} {dev:24.1e}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
