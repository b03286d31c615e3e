"""The emitted thrust allocator (``rbk-sym alloc-c``) against Python's.

Compiled with ``-std=c99 -Wall -Wextra -Wpedantic -Werror`` at -O2, under ASan/UBSan and
valgrind; its ``bench`` compares each of its seeded demands (cold starts with each thruster
failed, and 600 steps from the last with a failure halfway) with Python's allocation of the
same demand. A driver checks the error codes (NULL, NaN, a bad ``dt``) and that a refused call
changes nothing.
"""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from support import strict_json

from rbk_sym.codegen.alloc_c import alloc_files
from rbk_sym.io.vessel import load_vessel
from rbk_sym.marine.allocation import Allocator

STRICT = ["-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Werror"]
SANITIZE = ["-O1", "-g", "-fsanitize=address,undefined", "-fno-sanitize-recover=all"]

_TREES: dict[str, dict[str, str]] = {}


def _tree(name: str) -> dict[str, str]:
    if name not in _TREES:
        A = Allocator(load_vessel(name).actuators)
        _TREES[name] = alloc_files(A, name, name, f"rbk-sym alloc-c --vessel {name} --out DIR")
    return _TREES[name]


def _write(tmp: Path, name: str) -> Path:
    for rel, text in _tree(name).items():
        (tmp / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp / rel).write_text(text)
    return tmp


def _cc(tmp: Path, name: str, flags: list[str], main: str = "examples/bench.c") -> Path:
    exe = tmp / f"run_{abs(hash(tuple(flags))) % 10**6}"
    r = subprocess.run([shutil.which("gcc") or "cc", *STRICT, *flags, f"-I{tmp}/include",
                        str(tmp / main), str(tmp / f"src/{name}_alloc.c"), "-o", str(exe), "-lm"],
                       capture_output=True, text=True, check=False)  # fmt: skip
    assert r.returncode == 0, r.stderr
    return exe


def _bench(exe: Path, prefix: list[str] | None = None) -> dict:
    r = subprocess.run([*(prefix or []), str(exe)], capture_output=True, text=True, check=False)
    assert r.returncode == 0, r.stdout + r.stderr
    return strict_json(r.stdout)


@pytest.mark.needs_cc
@pytest.mark.parametrize("name", ["osv", "supply"])
def test_the_c_allocator_equals_python_s_on_every_bench_demand(tmp_path: Path, name: str) -> None:
    _write(tmp_path, name)
    got = _bench(_cc(tmp_path, name, ["-O2"]))
    assert got["failed_calls"] == 0 and got["calls"] == 600 and got["cold"]["calls"] == 240
    assert got["max_diff_python"] <= 1e-6
    assert 0 < got["median_us"] <= got["max_us"] and 0 < got["cold"]["median_us"]


@pytest.mark.needs_cc
@pytest.mark.slow
@pytest.mark.parametrize("name", ["osv", "supply"])
def test_the_c_allocator_is_clean_under_sanitizers_and_valgrind(tmp_path: Path, name: str) -> None:
    _write(tmp_path, name)
    assert _bench(_cc(tmp_path, name, SANITIZE))["max_diff_python"] <= 1e-6
    if shutil.which("valgrind") is None:
        pytest.skip("no valgrind")
    vg = ["valgrind", "--error-exitcode=9", "--leak-check=full", "-q"]
    assert _bench(_cc(tmp_path, name, ["-O1", "-g"]), vg)["failed_calls"] == 0


DRIVER = r"""
#include "osv_alloc.h"
#include <math.h>
#include <stdio.h>
#include <string.h>
int main(void) {
    osv_alloc_state s, before;
    osv_alloc_result r;
    double tau[3] = {1e5, 2e4, 1e6}, bad[3] = {1e5, NAN, 0.0}, inf[3] = {INFINITY, 0.0, 0.0};
    int failed[4] = {1, 0, 0, 0}, code;
    printf("%d %d %d\n", osv_alloc_init(NULL), osv_alloc_set_failed(NULL, failed),
           osv_alloc_solve(NULL, tau, 0.1, &r));
    osv_alloc_init(&s);
    printf("%d %d\n", osv_alloc_solve(&s, NULL, 0.1, &r), osv_alloc_solve(&s, tau, 0.1, NULL));
    printf("%d\n", osv_alloc_solve(&s, tau, 0.0, &r));
    memcpy(&before, &s, sizeof s);
    printf("%d %d %d %d\n", osv_alloc_solve(&s, bad, 0.1, &r), osv_alloc_solve(&s, inf, 0.1, &r),
           osv_alloc_solve(&s, tau, -1.0, &r), osv_alloc_solve(&s, tau, NAN, &r));
    printf("%d\n", memcmp(&before, &s, sizeof s) == 0);
    osv_alloc_set_failed(&s, failed);
    code = osv_alloc_solve(&s, tau, 0.1, &r); /* (an argument's order of evaluation is free) */
    printf("%d %.17g %.3g %d\n", code, r.u[0], r.residual[0], r.pieces);
    osv_alloc_set_failed(&s, NULL);
    return 0;
}
"""


@pytest.mark.needs_cc
def test_null_non_finite_and_a_bad_dt_are_error_codes_and_change_nothing(tmp_path: Path) -> None:
    _write(tmp_path, "osv")
    (tmp_path / "driver.c").write_text(DRIVER)
    r = subprocess.run([str(_cc(tmp_path, "osv", SANITIZE, "driver.c"))], capture_output=True,
                       text=True, check=False)  # fmt: skip
    assert r.returncode == 0, r.stderr
    lines = r.stdout.split("\n")
    assert lines[0] == "-1 -1 -1" and lines[1] == "-1 -1" and lines[2] == "0"
    assert lines[3] == "1 1 1 1" and lines[4] == "1"  # INPUT, and the state as it was
    code, u0, _, pieces = lines[5].split()
    assert code == "0" and float(u0) == 0.0 and int(pieces) >= 1  # the failed tunnel is idle


def test_the_tree_is_deterministic_and_says_how_to_regenerate_it() -> None:
    A = Allocator(load_vessel("osv").actuators)
    a = alloc_files(A, "osv", "osv", "rbk-sym alloc-c --vessel osv --out DIR")
    assert a == _tree("osv")
    assert set(a) == {
        "include/osv_alloc.h",
        "src/osv_alloc.c",
        "examples/bench.c",
        "CMakeLists.txt",
    }
    for rel in ("include/osv_alloc.h", "src/osv_alloc.c"):
        assert "Regenerate with: rbk-sym alloc-c --vessel osv --out DIR" in a[rel]
        assert "column-major" in a[rel]
    assert (
        "bow_tunnel_1.thrust, bow_tunnel_2.thrust, stern_azimuth_1.thrust"
        in a["include/osv_alloc.h"]
    )


@pytest.mark.needs_cc(tools=("cmake",))
@pytest.mark.slow
def test_the_cli_writes_a_cmake_tree_whose_bench_prints_json(tmp_path: Path) -> None:
    from rbk_sym.cli import main

    out = tmp_path / "alloc"
    assert main(["alloc-c", "--vessel", "supply", "--out", str(out), "--json"]) == 0
    b = tmp_path / "build"
    for cmd in (["cmake", "-S", str(out), "-B", str(b), "-DCMAKE_C_FLAGS=-Wall -Wextra -Wpedantic -Werror"],
                ["cmake", "--build", str(b)]):  # fmt: skip
        r = subprocess.run(cmd, capture_output=True, text=True, check=False)
        assert r.returncode == 0, r.stdout + r.stderr
    got = json.loads(subprocess.run([str(b / "bench")], capture_output=True, text=True,
                                    check=True).stdout)  # fmt: skip
    assert got["max_diff_python"] <= 1e-6 and np.isfinite(got["max_us"])


@pytest.mark.needs_cc(tools=("cmake",))
@pytest.mark.slow
def test_mpc_c_s_closed_loop_allocates_as_python_s_and_keeps_the_footprints(tmp_path: Path) -> None:
    from rbk_sym.cli import main
    from rbk_sym.mpc.closed_loop import run_scenario
    from rbk_sym.mpc.scenario import load_scenario

    """dp_osv at sea (its waves, wind and current on the plant), bow tunnel 1 failing."""
    out, b = tmp_path / "mc", tmp_path / "build"
    assert (
        main(
            ["mpc-c", "--vessel", "osv", "--scenario", "dp_osv", "--allocation", "--out", str(out)]
        )
        == 0
    )
    assert "--allocation --out DIR" in (out / "closed_loop.c").read_text()
    for cmd in (["cmake", "-S", str(out), "-B", str(b)], ["cmake", "--build", str(b)]):
        r = subprocess.run(cmd, capture_output=True, text=True, check=False)
        assert r.returncode == 0, r.stdout + r.stderr
    c = strict_json(subprocess.run([str(b / "closed_loop")], capture_output=True, text=True,
                                   check=True).stdout)["allocation"]  # fmt: skip
    py = run_scenario(load_vessel("osv"), load_scenario("dp_osv"), "rti").allocation
    assert py is not None
    for k in ("footprint_before_m", "footprint_after_m", "max_position_error_after_m"):
        assert c[k] == pytest.approx(py[k], rel=0.01), k
    assert max(c["max_residual"].values()) < 1e-3


def test_mpc_c_refuses_an_allocation_it_cannot_emit(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    from support import one_line_error, run_cli

    for argv, says in (
        (["--scenario", "osv", "--allocation"], '--allocation: the scenario must have inputs = "tau" and dofs = "3dof"'),
        (["--scenario", "dp_osv", "--qp", "riccati", "--real", "float"], "--allocation: emitted in double"),
    ):  # fmt: skip
        code, out, err = run_cli(
            capsys, "mpc-c", "--vessel", "osv", *argv, "--out", str(tmp_path / "a")
        )
        assert code == 2 and says in one_line_error(err) and out == "", err
        assert not (tmp_path / "a").exists()
