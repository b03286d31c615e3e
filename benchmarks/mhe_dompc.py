"""do-mpc's moving-horizon estimator on a problem written by ``mhe_bench.py`` (do-mpc's venv).

    <venv-with-do-mpc>/bin/python benchmarks/mhe_dompc.py DIR

``DIR`` holds ``f.casadi`` (the continuous-time ``z_dot = f(z, u)``), ``h.casadi`` (the
stacked measurements ``y = h(z)``) and ``problem.npz`` (horizon, step, weights, prior, the
inputs and measurements of each step). do-mpc's MHE as its documentation sets it up: the
model continuous with process noise on every state and measurement noise on every output, the
inputs measured too (do-mpc estimates them; their noise 1e-3 of their scale), its default
orthogonal collocation, IPOPT with MUMPS, ``meas_from_data``. Prints one JSON object: the
milliseconds of each ``make_step`` (after the window is full) and the estimates.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import casadi as ca
import do_mpc
import numpy as np


def main() -> int:
    d = Path(sys.argv[1])
    f, h = ca.Function.load(str(d / "f.casadi")), ca.Function.load(str(d / "h.casadi"))
    p = np.load(d / "problem.npz")
    n, nu = f.size1_in(0), f.size1_in(1)
    model = do_mpc.model.Model("continuous", "SX")
    z = model.set_variable("_x", "z", shape=(n, 1))
    u = model.set_variable("_u", "u", shape=(nu, 1))
    model.set_rhs("z", f(z, u), process_noise=True)
    model.set_meas("y", h(z), meas_noise=True)
    model.set_meas("u_meas", u, meas_noise=True)
    model.setup()
    mhe = do_mpc.estimator.MHE(model)
    mhe.settings.n_horizon = int(p["N"])
    mhe.settings.t_step = float(p["dt"])
    mhe.settings.meas_from_data = True
    mhe.settings.store_full_solution = False
    mhe.settings.supress_ipopt_output()
    u_scale = np.maximum(np.abs(p["U"]).max(axis=0), 1.0)
    P_v = np.diag(np.r_[1.0 / p["sigma"] ** 2, 1.0 / (1e-3 * u_scale) ** 2])
    mhe.set_default_objective(np.linalg.inv(p["P0"]), P_v=P_v, P_w=np.linalg.inv(p["Qd"]))
    mhe.setup()
    mhe.x0 = p["z0"]
    mhe.set_initial_guess()
    ms, X = [], []
    for k in range(p["Y"].shape[0]):
        y = np.r_[p["Y"][k], p["U"][k]]
        t0 = time.perf_counter()
        x = mhe.make_step(y)
        ms.append(1e3 * (time.perf_counter() - t0))
        X.append(np.asarray(x).ravel().tolist())
    json.dump({"ms": ms[int(p["N"]) :], "X": X, "version": do_mpc.__version__}, sys.stdout)
    return 0


if __name__ == "__main__":
    sys.exit(main())
