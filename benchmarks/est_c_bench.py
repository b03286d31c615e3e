"""The EKF in C (``rbk-sym mpc-c --estimator ekf``) on the Otter, timed in C and beside Python.

    python benchmarks/est_c_bench.py [--calls 20000]

The filter of ``rbk_sym.estimation.ekf.ModelEKF`` on the Otter's 3-DOF model with a gyro bias
(9 states), GNSS (lever arm), compass and gyro, printed by ``rbk_sym.codegen.est_c`` and
compiled with gcc -O2: microseconds per prediction over 0.05 s (one RK4 step and its
Jacobian, ``Phi P Phi^T + Q h``) and per update of each sensor, the best of 5 runs of
``--calls`` calls each; the same calls of the Python filter in this process, and the ratio.
The goal: an update at most 10 us. Memory: the filter is one struct (its size printed), no
allocation. Prints one JSON object.
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from rbk_sym.codegen.est_c import estimator_files  # noqa: E402
from rbk_sym.estimation.ekf import ModelEKF  # noqa: E402
from rbk_sym.io.vessel import load_vessel  # noqa: E402
from rbk_sym.marine.sensors import Sensor  # noqa: E402

HARNESS = r"""
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "rbk_b_est.h"
static double now(void) { struct timespec s; clock_gettime(CLOCK_MONOTONIC, &s); return s.tv_sec + 1e-9 * s.tv_nsec; }
int main(int argc, char **argv) {
    static rbk_b_est e;
    long n = atol(argv[1]), i;
    int k;
    double x0[RBK_B_EST_NX] = {0}, u[RBK_B_EST_NU] = {60.0, 40.0}, y[3], t0, t1, best[RBK_B_EST_NSENSORS + 1];
    rbk_b_est_init(&e, x0, 0.0, NULL);
    t0 = now();
    for (i = 0; i < n; i++) rbk_b_est_predict(&e, 0.05 * (double)(i + 1), u);
    best[0] = (now() - t0) / (double)n;
    for (k = 0; k < RBK_B_EST_NSENSORS; k++) {
        rbk_b_est_init(&e, x0, 0.0, NULL);
        t1 = now();
        for (i = 0; i < n; i++) {
            y[0] = 1e-3 * (double)(i % 7); y[1] = -1e-3 * (double)(i % 5); y[2] = 1e-4;
            rbk_b_est_update(&e, k, y);
        }
        best[k + 1] = (now() - t1) / (double)n;
    }
    for (k = 0; k <= RBK_B_EST_NSENSORS; k++) printf("%.17g ", best[k] * 1e6);
    printf("%lu\n", (unsigned long)sizeof e);
    return 0;
}
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--calls", type=int, default=20000)
    a = ap.parse_args()
    otter = load_vessel("otter")
    ss = otter.model.state_space("SX", dofs="3dof", actuators=otter.actuators)
    sensors = (Sensor(kind="gnss", name="gnss", rate=5.0, noise_std=0.5, r=(0.5, 0.0, -0.5)),
               Sensor(kind="compass", name="compass", rate=10.0, noise_std=0.02),
               Sensor(kind="gyro", name="gyro", rate=20.0, noise_std=0.002, bias_std=0.01, bias_walk=1e-4))  # fmt: skip
    ekf = ModelEKF(ss, sensors, np.zeros(ss.nx))
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        for name, text in estimator_files(ekf, "rbk_b", "bench").items():
            (tmp / name).write_text(text)
        (tmp / "h.c").write_text(HARNESS)
        cc = shutil.which("gcc") or "cc"
        subprocess.run([cc, "-O2", "-std=c99", "-D_POSIX_C_SOURCE=199309L", f"-I{tmp}",
                        str(tmp / "h.c"), str(tmp / "rbk_b_est.c"), "-o", str(tmp / "h"), "-lm"],
                       check=True)  # fmt: skip
        runs = [list(map(float, subprocess.run([str(tmp / "h"), str(a.calls)], capture_output=True,
                                               text=True, check=True).stdout.split()))
                for _ in range(5)]  # fmt: skip
    c = np.min(np.array(runs)[:, :-1], axis=0)
    size = int(runs[0][-1])
    n_py = max(200, a.calls // 100)
    t0 = time.perf_counter()
    for i in range(n_py):
        ekf.predict(0.05 * (i + 1), np.array([60.0, 40.0]))
    py = [(time.perf_counter() - t0) / n_py * 1e6]
    for s in sensors:
        ekf.reset(np.zeros(ss.nx))
        t0 = time.perf_counter()
        for i in range(n_py):
            ekf.update(s.name, np.array([1e-3 * (i % 7), -1e-3 * (i % 5), 1e-4])[: s.size])
        py.append((time.perf_counter() - t0) / n_py * 1e6)
    names = ["predict_0.05s", *(f"update_{s.name}" for s in sensors)]
    print(json.dumps({
        "states": ekf.n, "sensors": [s.name for s in sensors], "struct_bytes": size,
        "c_us": {k: round(v, 3) for k, v in zip(names, c, strict=True)},
        "python_us": {k: round(v, 1) for k, v in zip(names, py, strict=True)},
        "python_over_c": {k: round(p / v, 1) for k, p, v in zip(names, py, c, strict=True)},
        "goal_update_us": 10.0,
    }, indent=2))  # fmt: skip


if __name__ == "__main__":
    main()
