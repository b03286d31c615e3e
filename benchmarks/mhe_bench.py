"""The model's MHE (``rbk_sym.estimation.mhe``, RTI on HPIPM) on the Otter, beside do-mpc's.

    python benchmarks/mhe_bench.py [--steps 300] [--dompc-venv DIR]

The problem: the Otter's 3-DOF model with its two propellers and a gyro bias (9 states), a
turn at constant thrust from rest, GNSS (0.5 m, antenna 0.5 m forward and up), compass
(0.01 rad) and gyro (0.002 rad/s, bias 0.01 rad/s) all at 10 Hz, a window of N = 20 steps of
0.1 s. Prints the milliseconds of one step (a node added, three samples, the QP solved), the
median and the maximum over ``--steps`` steps after the window is full, and the position and
heading rms errors against the truth. With ``--dompc-venv`` (a venv with ``do-mpc``, e.g.
``python -m venv V && V/bin/pip install do-mpc``), do-mpc's MHE on the same model, samples,
weights and horizon (``mhe_dompc.py``) in that venv, and the ratio of the medians. The goals:
the step at most 1 ms, and at least 30x faster than do-mpc's. Prints one JSON object.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import casadi as ca
import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from rbk_sym.estimation.ekf import EKFSettings  # noqa: E402
from rbk_sym.estimation.mhe import MHESettings, ModelMHE  # noqa: E402
from rbk_sym.io.vessel import load_vessel  # noqa: E402
from rbk_sym.marine.kinematics import ssa  # noqa: E402
from rbk_sym.marine.sensors import Sensor  # noqa: E402

N, DT = 20, 0.1
SENSORS = (
    Sensor(kind="gnss", name="gnss", rate=10.0, noise_std=0.5, r=(0.5, 0.0, -0.5)),
    Sensor(kind="compass", name="compass", rate=10.0, noise_std=0.01),
    Sensor(kind="gyro", name="gyro", rate=10.0, noise_std=0.002, bias_std=0.01, bias_walk=1e-4),
)


def problem(steps: int) -> tuple[ModelMHE, np.ndarray, np.ndarray, np.ndarray]:
    """The MHE, the inputs and samples of each step, and the true states (rows)."""
    otter = load_vessel("otter")
    ss = otter.model.state_space("SX", dofs="3dof", actuators=otter.actuators)
    mhe = ModelMHE(ss, SENSORS, np.zeros(ss.nx), MHESettings(N=N, dt=DT, ekf=EKFSettings()))
    rng = np.random.default_rng(7)
    z = np.r_[np.zeros(ss.nx), rng.normal(0.0, 0.01, 3)]
    U = np.tile([60.0, 40.0], (steps + N + 1, 1))
    Z, Y = [], []
    for k in range(steps + N + 1):
        Z.append(z)
        y = [mhe.ekf._h[s.name](z, U[k], mhe.theta)[0] for s in SENSORS]
        Y.append(np.concatenate([np.asarray(v).ravel() for v in y]))
        z = mhe.window.phi_at(z, U[k], U[k], DT)
    sigma = np.concatenate([[s.noise_std] * s.size for s in SENSORS])
    Y = np.array(Y) + rng.normal(size=np.shape(Y)) * sigma
    return mhe, U, Y, np.array(Z)


def run_ours(mhe: ModelMHE, U: np.ndarray, Y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    ms, X, rows = [], [], [mhe.window.rows[s.name] for s in SENSORS]
    for k in range(Y.shape[0]):
        t0 = time.perf_counter()
        mhe.predict(k * DT, U[max(k - 1, 0)])
        for s, r in zip(SENSORS, rows, strict=True):
            mhe.update(s.name, Y[k, r])
        X.append(mhe.x)
        ms.append(1e3 * (time.perf_counter() - t0))
    return np.array(ms[N + 1 :]), np.array(X)


def errors(X: np.ndarray, Z: np.ndarray) -> dict[str, float]:
    e = X[N + 1 :] - Z[N + 1 :]
    return {
        "position_rms_m": float(np.sqrt(np.mean(e[:, 0] ** 2 + e[:, 1] ** 2))),
        "heading_rms_deg": float(np.degrees(np.sqrt(np.mean(ssa(e[:, 2]) ** 2)))),
    }


def run_dompc(venv: Path, mhe: ModelMHE, U: np.ndarray, Y: np.ndarray) -> dict:  # type: ignore[type-arg]
    """do-mpc's MHE on the same problem, in its own venv."""
    ss, n = mhe.ss, mhe.n
    z, u = ca.SX.sym("z", n), ca.SX.sym("u", ss.n_u)
    f = ca.Function("f", [z, u], [ca.vertcat(ss.f(z[: ss.nx], u), ca.SX.zeros(n - ss.nx))])
    y = ca.vertcat(*[mhe.ekf._h[s.name](z, u, mhe.theta)[0] for s in SENSORS])
    sigma = np.concatenate([[s.noise_std] * s.size for s in SENSORS])
    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        f.save(str(d / "f.casadi"))
        ca.Function("h", [z], [y]).save(str(d / "h.casadi"))
        np.savez(d / "problem.npz", N=N, dt=DT, P0=mhe.ekf.P0, Qd=mhe.ekf.Qc * DT + 1e-12 * np.eye(n),
                 sigma=sigma, z0=np.zeros(n), U=U, Y=Y)  # fmt: skip
        out = subprocess.run([str(venv / "bin" / "python"), str(ROOT / "benchmarks" / "mhe_dompc.py"),
                              str(d)], capture_output=True, text=True, check=True)  # fmt: skip
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> int:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--dompc-venv", type=Path, help="a venv with do-mpc installed")
    a = ap.parse_args()
    mhe, U, Y, Z = problem(a.steps)
    print(f"mhe_bench: the Otter, {mhe.n} states, N = {N}, {a.steps} steps", file=sys.stderr)
    ms, X = run_ours(mhe, U, Y)
    out: dict = {  # type: ignore[type-arg]
        "ours": {"median_ms": float(np.median(ms)), "max_ms": float(ms.max()), **errors(X, Z)},
        "goal_ms": 1.0,
    }
    if a.dompc_venv:
        print("mhe_bench: do-mpc's MHE (IPOPT) on the same problem", file=sys.stderr)
        d = run_dompc(a.dompc_venv, mhe, U, Y)
        dm = np.array(d["ms"])
        out["do_mpc"] = {"version": d["version"], "median_ms": float(np.median(dm)),
                         "max_ms": float(dm.max()), **errors(np.array(d["X"]), Z)}  # fmt: skip
        out["speedup_median"] = out["do_mpc"]["median_ms"] / out["ours"]["median_ms"]
        out["goal_speedup"] = 30.0
    print(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
