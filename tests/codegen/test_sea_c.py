"""The sea's and the wind's C (``<prefix>_wave_loads``, ``<prefix>_wind_loads``) against Python.

Compiled with ``-std=c99 -Wall -Wextra -Wpedantic -Werror`` and ``-fsanitize=address,undefined``
into a driver that reads (t, psi, u, v) lines; its loads equal the CasADi expressions of
:mod:`rbk_sym.marine.sea` (which equal MSS's waveForceRAO.m, tests/marine/test_wave_loads.py)
to 1e-12 of their range; NaN and 1e300 arguments run clean under the sanitizers.
"""

from __future__ import annotations

import shutil
import subprocess
from importlib import resources
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from support import AT_SEA

from rbk_sym.codegen.sea_c import sea_files
from rbk_sym.io.vessel import parse_vessel

pytestmark = pytest.mark.needs_cc

DRIVER = r"""
#include <stdio.h>
#include "rbk_s_sea.h"
int main(void) {
    double t, psi, u, v, sea[2], wind[2], w1[6], dr[6], wi[6], z;
    while (scanf("%lf %lf %lf %lf %lf %lf %lf %lf", &t, &psi, &u, &v, &sea[0], &sea[1], &wind[0],
                 &wind[1]) == 8) {
        double eta[6] = {0, 0, 0, 0, 0, 0}, nu[6] = {0, 0, 0, 0, 0, 0};
        int i, a, b;
        eta[5] = psi; nu[0] = u; nu[1] = v;
        a = rbk_s_wave_loads(t, eta, nu, sea, w1, dr, &z);
        b = rbk_s_wind_loads(t, eta, nu, wind, wi);
        printf("%d %d", a, b);
        for (i = 0; i < 6; i++) printf(" %.17g", w1[i]);
        for (i = 0; i < 6; i++) printf(" %.17g", dr[i]);
        for (i = 0; i < 6; i++) printf(" %.17g", wi[i]);
        printf(" %.17g\n", z);
    }
    return 0;
}
"""


@pytest.fixture(scope="module")
def vessel():  # type: ignore[no-untyped-def]
    text = resources.files("rbk_sym").joinpath("vessels", "supply.toml").read_text()
    return parse_vessel(text + AT_SEA, "supply_sea.toml")


def _build(tmp: Path, vessel, flags: list[str]) -> Path:  # type: ignore[no-untyped-def]
    for rel, text in sea_files(vessel, "rbk_s", "cmd").items():
        (tmp / Path(rel).name).write_text(text)
    (tmp / "driver.c").write_text(DRIVER)
    exe = tmp / "driver"
    cc = shutil.which("gcc") or "cc"
    cmd = [cc, "-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Werror", *flags, f"-I{tmp}",
           str(tmp / "driver.c"), str(tmp / "rbk_s_sea.c"), "-o", str(exe), "-lm"]  # fmt: skip
    r = subprocess.run(cmd, capture_output=True, text=True, check=False)
    assert r.returncode == 0, r.stderr
    return exe


def _run(exe: Path, rows: np.ndarray) -> np.ndarray:
    text = "\n".join(" ".join(repr(float(x)) for x in r) for r in rows) + "\n"
    r = subprocess.run([str(exe)], input=text, capture_output=True, text=True, check=False)
    assert r.returncode == 0 and r.stderr == "", r.stderr
    return np.array([[float(x) for x in ln.split()] for ln in r.stdout.splitlines()])


def test_the_c_loads_equal_python(tmp_path: Path, vessel) -> None:  # type: ignore[no-untyped-def]
    """At random times, headings, velocities, sea states and winds; the file's among them."""
    exe = _build(tmp_path, vessel, ["-O2"])
    rng = np.random.default_rng(5)
    n = 200
    rows = np.c_[rng.uniform(0, 3600, n), rng.uniform(-20, 20, n), rng.uniform(-3, 8, n),
                 rng.uniform(-2, 2, n), rng.uniform(0, 6, n), rng.uniform(-7, 7, n),
                 rng.uniform(0, 30, n), rng.uniform(-7, 7, n)]  # fmt: skip
    rows[0, 4:] = vessel.sea.Hs, vessel.sea.beta_wave, vessel.wind.speed, vessel.wind.direction
    out = _run(exe, rows)
    assert np.all(out[:, :2] == 0)
    t, psi, U, v, Hs, beta, V, d = (ca.SX.sym(n) for n in "t psi U v Hs beta V d".split())
    w1, dr, z = vessel.sea.loads(t, psi, vessel.sea.U, Hs, beta)  # the encounter speed is fixed
    F = ca.Function("F", [t, psi, U, v, Hs, beta, V, d],
                    [w1, dr, vessel.wind.loads(t, psi, U, v, V, d), z])  # fmt: skip
    want = np.array([np.concatenate([np.asarray(o).ravel() for o in F(*r)]) for r in rows])
    # the file's sea and wind are the model's own (no parameter given)
    w1f, drf, zf = vessel.sea.loads(t, psi, vessel.sea.U)
    Ff = ca.Function("Ff", [t, psi, U, v], [w1f, drf, vessel.wind.loads(t, psi, U, v), zf])
    own = np.concatenate([np.asarray(o).ravel() for o in Ff(*rows[0, :4])])
    np.testing.assert_allclose(want[0], own, rtol=1e-13, atol=0)
    got = out[:, 2:]
    scale = np.abs(want).max(axis=0)
    scale[scale == 0] = 1.0
    np.testing.assert_array_less(np.abs(got - want) / scale, 1e-12)


def test_nan_and_huge_arguments_run_clean_under_the_sanitizers(tmp_path: Path, vessel) -> None:  # type: ignore[no-untyped-def]
    exe = _build(tmp_path, vessel, ["-O1", "-g", "-fsanitize=address,undefined",
                                    "-fno-sanitize-recover=all"])  # fmt: skip
    nan, huge = float("nan"), 1e308
    ok = [2.5, 1.0, 10.0, 3.0]
    rows = np.array([[nan, 0, 0, 0, *ok], [0, nan, 1, 0, *ok], [1, 0, nan, 0, *ok],
                     [1, 0, 0, nan, *ok], [1, 0, 0, 0, nan, 1, 10, 3], [1, 0, 0, 0, 2.5, nan, 10, 3],
                     [1, 0, 0, 0, 2.5, 1, nan, 3], [1, 0, 0, 0, 2.5, 1, 10, nan],
                     [1, 0, 0, 0, -1, 1, -1, 3],
                     [huge, 0, 1, 0, *ok], [1, huge, 1, 0, *ok], [1, 0, huge, 0, *ok],
                     [1, 0, 0, huge, *ok], [1, 0, 0, 0, huge, huge, huge, huge],
                     [-huge] * 8, [5.0, 1.0, 2.0, 0.5, *ok]])  # fmt: skip
    out = _run(exe, rows)
    # the wave loads read t, psi and the sea state (their encounter speed is the sea's own);
    # the wind t, psi, u, v and the wind; a negative Hs or wind speed is refused
    assert list(out[:9, 0]) == [1, 1, 0, 0, 1, 1, 0, 0, 1]
    assert list(out[:9, 1]) == [1, 1, 1, 1, 0, 0, 1, 1, 1]
    assert np.all(out[out[:, 0] == 1, 2:14] == 0) and np.all(np.isfinite(out[-1]))
    # beyond their ranges (1e308 in each): refused, never status 0 with a non-finite load
    assert list(out[9:15, 0]) == [1, 1, 0, 0, 1, 1] and list(out[9:15, 1]) == [1, 1, 1, 1, 1, 1]
    assert np.all(np.isfinite(out)) and list(out[-1, :2]) == [0, 0]


NULL_DRIVER = r"""
#include <stdio.h>
#include "rbk_s_sea.h"
int main(void) {
    double eta[6] = {0}, nu[6] = {0}, sea[2] = {2.5, 1.0}, wind[2] = {10.0, 3.0};
    double w1[6], dr[6], wi[6], z;
    int bad = 0;
    bad |= rbk_s_wave_loads(1.0, NULL, nu, sea, w1, dr, &z) != 1;
    bad |= rbk_s_wave_loads(1.0, eta, nu, NULL, w1, dr, &z) != 1;
    bad |= rbk_s_wave_loads(1.0, eta, nu, sea, NULL, dr, &z) != 1;
    bad |= rbk_s_wave_loads(1.0, eta, nu, sea, w1, NULL, &z) != 1;
    bad |= rbk_s_wave_loads(1.0, eta, nu, sea, w1, dr, NULL) != 1;
    bad |= rbk_s_wind_loads(1.0, NULL, nu, wind, wi) != 1;
    bad |= rbk_s_wind_loads(1.0, eta, NULL, wind, wi) != 1;
    bad |= rbk_s_wind_loads(1.0, eta, nu, NULL, wi) != 1;
    bad |= rbk_s_wind_loads(1.0, eta, nu, wind, NULL) != 1;
    bad |= rbk_s_wave_loads(1.0, eta, NULL, sea, w1, dr, &z) != 0;  /* nu is not read */
    bad |= rbk_s_wind_loads(1.0, eta, nu, wind, wi) != 0;
    printf("%d\n", bad);
    return bad;
}
"""


def test_null_pointers_are_refused_under_the_sanitizers(tmp_path: Path, vessel) -> None:  # type: ignore[no-untyped-def]
    _build(tmp_path, vessel, ["-O1"])
    (tmp_path / "null.c").write_text(NULL_DRIVER)
    exe = tmp_path / "null"
    r = subprocess.run(["gcc", "-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-O1", "-g",
                        "-fsanitize=address,undefined", "-fno-sanitize-recover=all", f"-I{tmp_path}",
                        str(tmp_path / "null.c"), str(tmp_path / "rbk_s_sea.c"), "-o", str(exe),
                        "-lm"], capture_output=True, text=True, check=False)  # fmt: skip
    assert r.returncode == 0, r.stderr
    run = subprocess.run([str(exe)], capture_output=True, text=True, check=False)
    assert run.returncode == 0 and run.stdout.strip() == "0" and "runtime error" not in run.stderr


def test_generate_builds_the_sea_into_the_library(vessel) -> None:  # type: ignore[no-untyped-def]
    from rbk_sym.codegen.project import _cmake

    files = sea_files(vessel, "rbk_s", "cmd")
    assert set(files) == {"include/rbk_s_sea.h", "src/rbk_s_sea.c"}
    assert "src/rbk_s_sea.c" in _cmake("rbk_s", "cmd", sea=True)
    assert "sea" not in _cmake("rbk_s", "cmd")
    calm = parse_vessel(resources.files("rbk_sym").joinpath("vessels", "supply.toml").read_text())
    assert sea_files(calm, "rbk_s", "cmd") == {}
