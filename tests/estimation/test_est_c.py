"""The EKF in C (``<prefix>_est.c``) against the Python filter it is printed from.

Compiled with ``-std=c99 -Wall -Wextra -Wpedantic -Werror`` (and ASan/UBSan, and valgrind): a
driver replays predictions and sensor samples, the Otter's (3 DOF, GNSS with a lever arm,
compass, gyro with bias); after every step the estimate and its covariance equal Python's to
1e-10 (relative to each entry's scale); NaN, inf and samples beyond the sensor's physical
range (1e308, a GNSS fix 1e300 m away) are refused and counted in both, and a null pointer is
``ERR_NULL`` under the sanitizers.
"""

from __future__ import annotations

import math
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from rbk_sym.codegen.est_c import estimator_files
from rbk_sym.estimation.ekf import EKFSettings, ModelEKF
from rbk_sym.io.vessel import load_vessel
from rbk_sym.marine.sensors import Sensor

pytestmark = pytest.mark.needs_cc
OTTER = load_vessel("otter")
SS = OTTER.model.state_space("SX", dofs="3dof", actuators=OTTER.actuators)
SENSORS = (Sensor(kind="gnss", name="gnss", rate=5.0, noise_std=0.5, r=(0.5, 0.0, -0.5)), Sensor(kind="compass", name="compass", rate=10.0, noise_std=0.02),
           Sensor(kind="gyro", name="gyro", rate=20.0, noise_std=0.002, bias_std=0.01, bias_walk=1e-4))  # fmt: skip
SETTINGS = EKFSettings(p0={"psi": math.pi, "x": 5.0, "y": 5.0})
X0 = np.array([1.0, -2.0, 3.0, 0.2, 0.0, 0.0])
DRIVER = r"""
#include <stdio.h>
#include "rbk_e_est.h"
int main(void) {
    static rbk_e_est e;
    char c;
    int i, k, rc;
    double v[16], t;
    for (i = 0; i < RBK_E_EST_NX; i++) if (scanf("%lf", &v[i]) != 1) return 3;
    if (rbk_e_est_init(&e, v, 0.0, NULL) != 0) return 4;
    while (scanf(" %c", &c) == 1) {
        if (c == 'p') {
            if (scanf("%lf", &t) != 1) return 3;
            for (i = 0; i < RBK_E_EST_NU; i++) if (scanf("%lf", &v[i]) != 1) return 3;
            rc = rbk_e_est_predict(&e, t, v);
        } else {
            if (scanf("%d", &k) != 1) return 3;
            for (i = 0; i < (k >= 0 && k < RBK_E_EST_NSENSORS ? rbk_e_est_size[k] : 3); i++)
                if (scanf("%lf", &v[i]) != 1) return 3;
            rc = rbk_e_est_update(&e, k, v);
        }
        printf("%d", rc);
        for (i = 0; i < RBK_E_EST_N; i++) printf(" %.17g", e.x[i]);
        for (i = 0; i < RBK_E_EST_N * RBK_E_EST_N; i++) printf(" %.17g", e.P[i]);
        for (i = 0; i < RBK_E_EST_NSENSORS; i++) printf(" %ld", e.rejected[i]);
        printf("\n");
    }
    return 0;
}
"""


def _build(tmp: Path, flags: list[str]) -> Path:
    ekf = ModelEKF(SS, SENSORS, X0, SETTINGS)
    for name, text in estimator_files(ekf, "rbk_e", "cmd").items():
        (tmp / name).write_text(text)
    (tmp / "driver.c").write_text(DRIVER)
    cc = shutil.which("gcc") or "cc"
    exe = tmp / "driver"
    r = subprocess.run([cc, "-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Werror", *flags,
                        f"-I{tmp}", str(tmp / "driver.c"), str(tmp / "rbk_e_est.c"), "-o", str(exe),
                        "-lm"], capture_output=True, text=True, check=False)  # fmt: skip
    assert r.returncode == 0, r.stderr
    return exe


def _script(
    rng: np.random.Generator, bad: bool = False
) -> list[tuple[str, float | int, np.ndarray]]:
    """Predictions over 20 s at 0.1 s with random thrusts, and samples (some bad)."""
    out: list[tuple[str, float | int, np.ndarray]] = []
    for k in range(1, 201):
        out.append(("p", 0.1 * k, rng.uniform(-60, 110, 2)))
        for j, s in enumerate(SENSORS):
            if rng.random() < 0.6:
                y = rng.normal(0.0, 1.0, s.size) + (X0[:2] if s.kind == "gnss" else 0.0)
                if bad and rng.random() < 0.2:
                    y[rng.integers(s.size)] = rng.choice([math.nan, math.inf, -math.inf, 1e308,
                                                          -1e300, 3 * s.range])  # fmt: skip
                out.append(("u", j, y))
    return out


def _run(
    exe: Path, script: list[tuple[str, float | int, np.ndarray]], tool: list[str] = ()
) -> tuple[np.ndarray, str]:  # type: ignore[assignment]
    lines = [" ".join(map(repr, X0.tolist()))]
    for op, a, v in script:
        lines.append(f"{op} {a!r} " + " ".join(repr(float(x)) for x in v))
    r = subprocess.run([*tool, str(exe)], input="\n".join(lines) + "\n", capture_output=True,
                       text=True, check=False)  # fmt: skip
    assert r.returncode == 0, r.stderr[-2000:]
    return np.array([[float(x) for x in ln.split()] for ln in r.stdout.splitlines()]), r.stderr


def _python(script: list[tuple[str, float | int, np.ndarray]]) -> np.ndarray:
    ekf = ModelEKF(SS, SENSORS, X0, SETTINGS)
    rows = []
    for op, a, v in script:
        if op == "p":
            ekf.predict(float(a), v)
            rc = 0
        else:
            rc = 0 if ekf.update(SENSORS[int(a)].name, v) else 1
        rows.append(np.r_[rc, ekf.x, ekf.P.ravel(order="F"), list(ekf.rejected.values())])
    return np.array(rows)


def test_the_c_filter_equals_python_at_every_step(tmp_path: Path) -> None:
    script = _script(np.random.default_rng(3), bad=True)
    got, _ = _run(_build(tmp_path, ["-O2"]), script)
    want = _python(script)
    assert got.shape == want.shape
    np.testing.assert_array_equal(got[:, 0], want[:, 0])  # the same samples refused
    n = SS.nx + 3
    scale = np.maximum(np.abs(want[:, 1:]).max(axis=0), 1e-12)
    np.testing.assert_array_less(np.abs(got[:, 1:] - want[:, 1:]) / scale, 1e-10)
    assert got[-1, 1 + n + n * n :].sum() > 0  # some were counted


@pytest.mark.slow
def test_the_c_filter_runs_clean_under_sanitizers_and_valgrind(tmp_path: Path) -> None:
    script = _script(np.random.default_rng(4), bad=True)[:300]
    script += [("p", 1e300, np.zeros(2)), ("p", math.nan, np.zeros(2)), ("u", 7, np.zeros(3)),
               ("p", 100.0, np.array([math.inf, 0.0]))]  # fmt: skip
    san = tmp_path / "san"
    san.mkdir()
    got, err = _run(_build(san, ["-O1", "-g", "-fsanitize=address,undefined",
                                 "-fno-sanitize-recover=all"]), script)  # fmt: skip
    assert "runtime error" not in err
    assert list(got[-4:, 0]) == [1, 1, 1, 1] and np.all(np.isfinite(got[:, 1:]))
    if shutil.which("valgrind") is None:
        pytest.skip("no valgrind")
    plain = tmp_path / "plain"
    plain.mkdir()
    _, err = _run(_build(plain, ["-O1", "-g"]), script[:60],
                  ["valgrind", "--error-exitcode=9", "--leak-check=full", "-q"])  # fmt: skip
    assert "ERROR SUMMARY" not in err or "0 errors" in err


def test_mpc_c_emits_the_estimator_with_the_controller(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    """``mpc-c`` of a scenario with an estimator writes <prefix>_est.h/.c into the library
    (static memory: no allocation anywhere in it); ``--estimator none`` leaves it out."""
    import json

    from rbk_sym.cli import main

    out = tmp_path / "c"
    assert (
        main(
            [
                "mpc-c",
                "--vessel",
                "otter",
                "--scenario",
                "gnss_dropout",
                "--out",
                str(out),
                "--json",
            ]
        )
        == 0
    )
    files = json.loads(capsys.readouterr().out)["files"]
    assert {"rbk_mpc_est.h", "rbk_mpc_est.c"} <= set(files)
    text = (out / "rbk_mpc_est.c").read_text() + (out / "rbk_mpc_est.h").read_text()
    assert not any(w in text for w in ("malloc", "calloc", "realloc", "free("))
    assert "rbk_mpc_est.c" in (out / "CMakeLists.txt").read_text()
    assert "rbk-sym mpc-c --vessel otter --scenario gnss_dropout --out DIR" in text
    bare = tmp_path / "bare"
    argv = ["mpc-c", "--vessel", "otter", "--scenario", "gnss_dropout", "--estimator", "none",
            "--out", str(bare), "--json"]  # fmt: skip
    assert main(argv) == 0
    assert not any("_est." in f for f in json.loads(capsys.readouterr().out)["files"])


NULL_DRIVER = r"""
#include <stdio.h>
#include "rbk_e_est.h"
int main(void) {
    static rbk_e_est e;
    double x0[RBK_E_EST_NX] = {0}, u[RBK_E_EST_NU] = {0}, y[3] = {0}, z[RBK_E_EST_N] = {0};
    int bad = 0;
    bad |= rbk_e_est_init(NULL, x0, 0.0, NULL) != RBK_E_EST_ERR_NULL;
    bad |= rbk_e_est_init(&e, NULL, 0.0, NULL) != RBK_E_EST_ERR_NULL;
    bad |= rbk_e_est_init(&e, x0, 0.0, NULL) != RBK_E_EST_OK;
    bad |= rbk_e_est_predict(NULL, 1.0, u) != RBK_E_EST_ERR_NULL;
    bad |= rbk_e_est_predict(&e, 1.0, NULL) != RBK_E_EST_ERR_NULL;
    bad |= rbk_e_est_update(NULL, 0, y) != RBK_E_EST_ERR_NULL;
    bad |= rbk_e_est_update(&e, 0, NULL) != RBK_E_EST_ERR_NULL;
    bad |= rbk_e_est_measure(NULL, 0, z, u, y) != RBK_E_EST_ERR_NULL;
    bad |= rbk_e_est_measure(&e, 0, NULL, u, y) != RBK_E_EST_ERR_NULL;
    bad |= rbk_e_est_measure(&e, 0, z, NULL, y) != RBK_E_EST_ERR_NULL;
    bad |= rbk_e_est_measure(&e, 0, z, u, NULL) != RBK_E_EST_ERR_NULL;
    y[0] = 1e308;  /* a GNSS fix beyond any vessel's reach: refused, counted, x kept */
    bad |= rbk_e_est_update(&e, 0, y) != RBK_E_EST_REFUSED || e.rejected[0] != 1 || e.x[0] != 0.0;
    bad |= rbk_e_est_range[0] != 1e7;
    printf("%d\n", bad);
    return bad;
}
"""


@pytest.mark.slow
def test_null_pointers_are_an_error_code_under_the_sanitizers(tmp_path: Path) -> None:
    ekf = ModelEKF(SS, SENSORS, X0, SETTINGS)
    for name, text in estimator_files(ekf, "rbk_e", "cmd").items():
        (tmp_path / name).write_text(text)
    (tmp_path / "null.c").write_text(NULL_DRIVER)
    exe = tmp_path / "null"
    r = subprocess.run(["gcc", "-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-O1", "-g",
                        "-fsanitize=address,undefined", "-fno-sanitize-recover=all",
                        f"-I{tmp_path}", str(tmp_path / "null.c"), str(tmp_path / "rbk_e_est.c"),
                        "-o", str(exe), "-lm"], capture_output=True, text=True, check=False)  # fmt: skip
    assert r.returncode == 0, r.stderr
    run = subprocess.run([str(exe)], capture_output=True, text=True, check=False)
    assert run.returncode == 0 and run.stdout.strip() == "0", run.stdout + run.stderr
    assert "runtime error" not in run.stderr


def test_python_rejects_samples_beyond_the_physical_range_as_c_does() -> None:
    ekf = ModelEKF(SS, SENSORS, X0, SETTINGS)
    x = ekf.x.copy()
    for bad in (np.array([1e308, 0.0]), np.array([2e7, 0.0])):
        assert not ekf.update("gnss", bad)
    assert not ekf.update("compass", np.array([1e6]))
    assert not ekf.update("gyro", np.array([0.0, 0.0, 1e3]))
    assert ekf.rejected == {"gnss": 2, "compass": 1, "gyro": 1}
    assert np.array_equal(ekf.x, x)
    assert ekf.update("compass", np.array([3.0]))
