"""``mpc-c --real float``, the bounded step (``--max-qp-iterations``) and ``--memory-budget``.

On the host: the Otter's shipped scenario in float has its closed-loop cost within 0.5 % of
the double HPIPM controller's (Python's RTI) and the same statuses; a budget of iterations
leaves at most that many a step after the first, commands finite and within the input
bounds, the cost still within 0.5 %. Every ``--qp``/``--real`` pair passes the API test
(``tests/c/mpc_api_test.c``: every error, NaN and 1e300 inputs give a finite command and an
error status) under ASan and UBSan, and its closed loop under valgrind. The RAM that
``--memory-budget`` holds is the struct sizes the compiler lays out.
"""

from __future__ import annotations

import json
import re
import subprocess
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from rbk_sym.cli import main
from rbk_sym.codegen.mpc.controller import CBuild, controller_ram
from rbk_sym.codegen.mpc.scenario_c import scenario_controller
from rbk_sym.io.vessel import load_vessel
from rbk_sym.mpc.closed_loop import run_scenario
from rbk_sym.mpc.scenario import default_scenario

ROOT = Path(__file__).resolve().parents[2]
CASADI = Path(ca.__file__).parent
STRICT = ["-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Werror"]
SAN = ["-O1", "-g", "-fsanitize=address,undefined", "-fno-omit-frame-pointer",
       "-fno-sanitize-recover=all"]  # fmt: skip
PAIRS = [CBuild(), CBuild(qp="riccati"), CBuild(qp="riccati", real="float")]
pytestmark = pytest.mark.needs_cc


def _build(vessel: str, out: Path, how: CBuild, main_c: str = "closed_loop.c", *flags: str) -> Path:
    v = load_vessel(vessel)
    _, files = scenario_controller(v, default_scenario(v), "rbk_mpc", "rbk-sym mpc-c --out DIR",
                                   build=how)  # fmt: skip
    out.mkdir(parents=True, exist_ok=True)
    for name, text in files.items():
        (out / name).write_text(text)
    srcs = [str(out / s) for s in ("rbk_mpc.c", "rbk_mpc_model.c")]
    srcs += [str(out / "rbk_mpc_ipm.c")] if how.qp == "riccati" else []
    libs = ([f"-I{CASADI / 'include'}", f"-L{CASADI}", "-lhpipm", "-lblasfeo",
             f"-Wl,-rpath,{CASADI}"] if how.qp == "hpipm" else [])  # fmt: skip
    exe = out / Path(main_c).stem
    main_src = main_c if "/" in main_c else str(out / main_c)
    r = subprocess.run(["gcc", *STRICT, *flags, f"-I{out}", *srcs, main_src, "-o", str(exe),
                        *libs, "-lm"], capture_output=True, text=True, check=False)  # fmt: skip
    assert r.returncode == 0, r.stderr
    return exe


def _run(exe: Path, *args: str) -> dict:
    r = subprocess.run([str(exe), *args], capture_output=True, text=True, timeout=300, check=False)
    assert r.returncode == 0 and "runtime error" not in r.stderr, r.stderr
    return json.loads(r.stdout)


@pytest.fixture(scope="module")
def otter_double() -> tuple[float, tuple[str, ...]]:
    """The double HPIPM controller's closed loop on the Otter (Python's RTI): cost, statuses."""
    v = load_vessel("otter")
    py = run_scenario(v, default_scenario(v), "rti")
    return py.closed_loop_cost, tuple(py.statuses)


@pytest.mark.slow
def test_the_float_controller_is_within_half_a_percent(tmp_path: Path, otter_double) -> None:  # type: ignore[no-untyped-def]
    cost, statuses = otter_double
    c = _run(_build("otter", tmp_path, CBuild(qp="riccati", real="float"), "closed_loop.c", "-O2"),
             "--trajectory")  # fmt: skip
    assert abs(c["closed_loop_cost"] - cost) <= 5e-3 * cost
    assert c["statuses"] == list(statuses) == ["SUCCESS"] * len(statuses)
    assert "float" in (tmp_path / "rbk_mpc.h").read_text()
    model = (tmp_path / "rbk_mpc_model.c").read_text()
    assert "double" not in model and "sinf(" in model  # float arithmetic, float libm


@pytest.mark.slow
def test_a_budget_bounds_every_step_after_the_first(tmp_path: Path, otter_double) -> None:  # type: ignore[no-untyped-def]
    v = load_vessel("otter")
    how = CBuild(qp="riccati", real="float", max_qp_iterations=3)
    c = _run(_build("otter", tmp_path, how, "closed_loop.c", "-O2"), "--trajectory")
    assert max(c["qp_iter"][1:]) <= 3 and "MAX_ITER" in c["statuses"]
    o, _ = scenario_controller(v, default_scenario(v), "rbk_mpc", "x", build=how)
    U = np.array(c["U"])
    assert np.all(np.isfinite(U))
    assert np.all(U >= o.constraints.u_lo - 1e-6) and np.all(U <= o.constraints.u_hi + 1e-6)
    assert abs(c["closed_loop_cost"] - otter_double[0]) <= 5e-3 * otter_double[0]


@pytest.mark.slow
@pytest.mark.parametrize("how", PAIRS, ids=lambda b: f"{b.qp}-{b.real}")
def test_every_pair_is_clean_under_sanitizers(tmp_path: Path, how: CBuild) -> None:
    api = _build("otter", tmp_path, how, str(ROOT / "tests" / "c" / "mpc_api_test.c"), *SAN)
    r = subprocess.run([str(api)], capture_output=True, text=True, timeout=120, check=False)
    assert r.returncode == 0 and r.stdout == "ok\n", r.stderr
    c = _run(_build("otter", tmp_path, how, "closed_loop.c", *SAN), "20")
    assert c["status_counts"] == {"SUCCESS": 20}


@pytest.mark.slow
@pytest.mark.needs_cc(tools=("valgrind",))
@pytest.mark.parametrize("how", PAIRS, ids=lambda b: f"{b.qp}-{b.real}")
def test_every_pair_is_clean_under_valgrind(tmp_path: Path, how: CBuild) -> None:
    exe = _build("otter", tmp_path, how, "closed_loop.c", "-O1", "-g")
    r = subprocess.run(["valgrind", "--error-exitcode=3", "--leak-check=full",
                        "--errors-for-leak-kinds=definite,indirect", str(exe), "3"],
                       capture_output=True, text=True, timeout=300, check=False)  # fmt: skip
    assert r.returncode == 0 and "ERROR SUMMARY: 0 errors" in r.stderr, r.stderr[-2000:]


@pytest.mark.parametrize("how", PAIRS[1:], ids=lambda b: f"{b.qp}-{b.real}")
def test_the_ram_it_reports_is_what_c_lays_out(tmp_path: Path, how: CBuild) -> None:
    exe = _build("otter", tmp_path, how, "closed_loop.c", "-O2")
    mem = _run(exe, "2")["memory_bytes"]
    v = load_vessel("otter")
    o, _ = scenario_controller(v, default_scenario(v), "rbk_mpc", "x", build=how)
    ram = controller_ram(o, "rbk_mpc", how)  # on the host: 8-byte pointers
    assert (ram.solver, ram.work) == (mem["solver"], mem["work"])


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--qp", "hpipm", "--real", "float"], "--qp hpipm: the casadi wheel's HPIPM is double"),
        (["--target", "cortex-m4"], "--qp hpipm: the casadi wheel's HPIPM is double"),
        (["--qp", "riccati", "--real", "float", "--estimator", "ekf"], "--estimator ekf: emitted in double"),
        (["--max-qp-iterations", "0"], "max-qp-iterations: must be from 1 to 1000"),
        (["--memory-budget", "0"], "memory-budget: must be a number of bytes >= 1"),
        (["--qp", "riccati", "--real", "float", "--memory-budget", "50000"],
         "memory-budget: the controller needs 5"),
    ],
)  # fmt: skip
def test_bad_options_are_one_line_and_exit_2(argv: list[str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    out = tmp_path / "out"
    assert main(["mpc-c", "--vessel", "otter", *argv, "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith(f"rbk-sym mpc-c: error: {message}"), err
    assert not out.exists()


def test_a_budget_it_fits_is_accepted_with_its_figures(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    out = tmp_path / "out"
    argv = ["mpc-c", "--vessel", "otter", "--qp", "riccati", "--real", "float", "--target",
            "cortex-m4", "--memory-budget", "65536", "--out", str(out), "--json"]  # fmt: skip
    assert main(argv) == 0
    fig = json.loads(capsys.readouterr().out)
    ram = fig["ram_bytes"]
    assert ram["total"] == ram["solver"] + ram["work"] + ram["stack_bound"] <= 65536
    assert (fig["qp"], fig["real"], fig["target"]) == ("riccati", "float", "cortex-m4")
    assert {"toolchain-cortex-m4.cmake", "mps2-an386.ld", "startup.c", "target.h"} <= set(
        fig["files"]
    )
    regen = re.search(r"Regenerate with: (.*)", (out / "rbk_mpc.c").read_text()).group(1)  # type: ignore[union-attr]
    assert "--real float --target cortex-m4" in regen and "--memory-budget" not in regen


def test_float_output_has_float_literals_only() -> None:
    v = load_vessel("nmpc_benchmark")
    _, files = scenario_controller(v, default_scenario(v), "rbk_mpc", "x",
                                   build=CBuild(qp="riccati", real="float"))  # fmt: skip
    for name in ("rbk_mpc.c", "rbk_mpc_model.c", "rbk_mpc_ipm.c"):
        code = re.sub(r'/\*.*?\*/|"(?:[^"\\]|\\.)*"', "", files[name], flags=re.S)
        assert not re.findall(r"(?<![\w.])\d+\.\d*(?:e[-+]?\d+)?(?![\w.f])", code), name
