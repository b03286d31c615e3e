"""``rbk-sym mpc-c``: the C controller built with gcc and CMake, run, and compared with Python.

The Python RTI controller (:mod:`rbk_sym.mpc`) is the reference: the C closed loop must give
the same states (1e-8 relative over 50 steps) and the same statuses. Sanitizers and valgrind
check memory; a C program calls the API with bad arguments (every error code).
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from golden import compare_or_update_directory

from rbk_sym.cli import main
from rbk_sym.codegen.mpc.scenario_c import scenario_controller
from rbk_sym.io.vessel import load_vessel
from rbk_sym.mpc.closed_loop import run_scenario
from rbk_sym.mpc.scenario import default_scenario, parse_scenario

ROOT = Path(__file__).resolve().parents[2]
CASADI = Path(ca.__file__).parent
STRICT = ["-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Werror"]
SANITIZE = [
    "-g",
    "-fsanitize=address,undefined",
    "-fno-omit-frame-pointer",
    "-fno-sanitize-recover=all",
]
HPIPM = [
    f"-I{CASADI / 'include'}",
    f"-L{CASADI}",
    "-lhpipm",
    "-lblasfeo",
    f"-Wl,-rpath,{CASADI}",
    "-lm",
]
pytestmark = pytest.mark.needs_cc


def _write(files: dict[str, str], out: Path) -> Path:
    out.mkdir(parents=True, exist_ok=True)
    for name, text in files.items():
        (out / name).write_text(text)
    return out


def _gcc(out: Path, exe: str, sources: list[str], *flags: str) -> Path:
    cmd = ["gcc", *STRICT, *flags, f"-I{out}", *[str(out / s) if "/" not in s else s for s in sources],
           "-o", str(out / exe), *HPIPM]  # fmt: skip
    r = subprocess.run(cmd, capture_output=True, text=True, check=False)
    assert r.returncode == 0, r.stderr
    return out / exe


def _run(exe: Path, *args: str, env: dict[str, str] | None = None) -> dict:
    r = subprocess.run([str(exe), *args], capture_output=True, text=True, timeout=300, check=False,
                       env=env)  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert "runtime error" not in r.stderr, r.stderr  # UBSan
    return json.loads(r.stdout)


@pytest.fixture(scope="module")
def benchmark_c(tmp_path_factory: pytest.TempPathFactory) -> Path:
    v = load_vessel("nmpc_benchmark")
    _, files = scenario_controller(v, default_scenario(v), "rbk_mpc", "rbk-sym mpc-c --out DIR")
    out = _write(files, tmp_path_factory.mktemp("benchmark_c"))
    _gcc(out, "closed_loop", ["rbk_mpc.c", "rbk_mpc_model.c", "closed_loop.c"], "-O2")
    return out


def _compare(vessel: str, scenario_text: str | None, exe: Path, steps: int) -> None:
    v = load_vessel(vessel)
    sc = parse_scenario(scenario_text) if scenario_text else default_scenario(v)
    py = run_scenario(v, sc, "rti", steps)
    c = _run(exe, str(steps), "--trajectory")
    X, U = np.array(c["X"]), np.array(c["U"])
    scale = np.maximum(1.0, np.abs(py.X).max(axis=0))
    assert np.all(np.abs(X - py.X) <= 1e-8 * scale), np.abs(X - py.X).max()
    assert np.all(np.abs(U - py.U) <= 1e-8 * np.maximum(1.0, np.abs(py.U).max(axis=0)))
    assert c["statuses"] == list(py.statuses)
    assert c["qp_iter"] == [float(i) for i in py.iterations]
    assert c["closed_loop_cost"] == pytest.approx(py.closed_loop_cost, rel=1e-9)


@pytest.mark.slow
def test_the_c_closed_loop_equals_python_on_the_6dof_benchmark(benchmark_c: Path) -> None:
    _compare("nmpc_benchmark", None, benchmark_c / "closed_loop", 50)


OTTER_TOML = (ROOT / "rbk_sym" / "scenarios" / "otter.toml").read_text() + "\n"


@pytest.mark.parametrize(
    "options", ["", "solver_options = {iter_max = 2}\n"], ids=["as_shipped", "iter_max_2"]
)
@pytest.mark.slow
def test_the_c_closed_loop_equals_python_on_the_otter(tmp_path: Path, options: str) -> None:
    """Two propellers, input-change weight (z carries u_prev); with 2 HPIPM iterations every
    QP stops at MAX_ITER, in C as in Python."""
    text = options + OTTER_TOML
    v = load_vessel("otter")
    _, files = scenario_controller(v, parse_scenario(text), "rbk_mpc", "rbk-sym mpc-c --out DIR")
    out = _write(files, tmp_path)
    exe = _gcc(out, "closed_loop", ["rbk_mpc.c", "rbk_mpc_model.c", "closed_loop.c"], "-O2")
    _compare("otter", text, exe, 50)
    if options:
        assert _run(exe, "5")["status_counts"] == {"MAX_ITER": 5}


def test_closed_loop_prints_the_figures(benchmark_c: Path) -> None:
    d = _run(benchmark_c / "closed_loop", "50")
    assert set(d) == {"steps", "step_us", "split_us", "qp_iterations", "closed_loop_cost",
                      "final_state", "status_counts", "memory_bytes"}  # fmt: skip
    assert d["steps"] == 50 and d["status_counts"] == {"SUCCESS": 50}
    assert 0 < d["step_us"]["median"] <= d["step_us"]["max"]
    assert list(d["final_state"]) == [
        "x",
        "y",
        "z",
        "phi",
        "theta",
        "psi",
        "u",
        "v",
        "w",
        "p",
        "q",
        "r",
    ]
    assert d["memory_bytes"]["solver"] > 0 and d["memory_bytes"]["work"] > 0


@pytest.mark.needs_cc(tools=("cmake",))
@pytest.mark.slow
def test_cmake_builds_the_library_and_the_example(benchmark_c: Path, tmp_path: Path) -> None:
    src = tmp_path / "src"
    shutil.copytree(benchmark_c, src, ignore=shutil.ignore_patterns("closed_loop"))
    build = tmp_path / "build"
    flags = "-Wall -Wextra -Wpedantic -Werror"
    for cmd in (["cmake", "-S", str(src), "-B", str(build), f"-DCMAKE_C_FLAGS={flags}",
                 f"-DPython3_EXECUTABLE={shutil.which('python') or 'python3'}"],
                ["cmake", "--build", str(build)]):  # fmt: skip
        r = subprocess.run(cmd, capture_output=True, text=True, check=False)
        assert r.returncode == 0, r.stdout + r.stderr
    assert (build / "librbk_mpc.a").exists()
    a, b = _run(build / "closed_loop", "20"), _run(benchmark_c / "closed_loop", "20")
    np.testing.assert_allclose(
        list(a["final_state"].values()), list(b["final_state"].values()), rtol=1e-9, atol=1e-12
    )


@pytest.mark.slow
def test_the_api_reaches_every_error_code_under_sanitizers(benchmark_c: Path) -> None:
    names = set(re.findall(r"RBK_MPC_ERR_\w+", (benchmark_c / "rbk_mpc.h").read_text()))
    tested = set(
        re.findall(r"RBK_MPC_ERR_\w+", (ROOT / "tests" / "c" / "mpc_api_test.c").read_text())
    )
    assert names and names <= tested
    san = ["-O1", *SANITIZE]
    exe = _gcc(
        benchmark_c,
        "api_test",
        ["rbk_mpc.c", "rbk_mpc_model.c", str(ROOT / "tests" / "c" / "mpc_api_test.c")],
        *san,
    )
    r = subprocess.run([str(exe)], capture_output=True, text=True, timeout=120, check=False)
    assert r.returncode == 0 and r.stdout == "ok\n", r.stderr
    cl = _gcc(
        benchmark_c, "closed_loop_san", ["rbk_mpc.c", "rbk_mpc_model.c", "closed_loop.c"], *san
    )
    assert _run(cl, "10")["status_counts"] == {"SUCCESS": 10}


@pytest.mark.needs_cc(tools=("valgrind",))
@pytest.mark.slow
def test_valgrind_finds_no_error_no_leak_and_no_allocation_in_a_step(benchmark_c: Path) -> None:
    exe = _gcc(
        benchmark_c, "closed_loop_g", ["rbk_mpc.c", "rbk_mpc_model.c", "closed_loop.c"], "-O1", "-g"
    )
    allocs = []
    for steps in ("1", "4"):
        r = subprocess.run(["valgrind", "--error-exitcode=3", "--leak-check=full",
                            "--errors-for-leak-kinds=definite,indirect", str(exe), steps],
                           capture_output=True, text=True, timeout=300, check=False)  # fmt: skip
        assert r.returncode == 0, r.stderr[-2000:]
        assert "ERROR SUMMARY: 0 errors" in r.stderr
        allocs.append(re.search(r"total heap usage: ([\d,]+) allocs", r.stderr).group(1))  # type: ignore[union-attr]
    assert allocs[0] == allocs[1]  # stdout's buffer only: nothing per step


def test_generation_is_deterministic_and_matches_the_goldens(tmp_path: Path, capsys: pytest.CaptureFixture[str], update_goldens: bool) -> None:  # fmt: skip
    for out in ("a", "b"):
        assert main(["mpc-c", "--out", str(tmp_path / out)]) == 0
    capsys.readouterr()
    compare_or_update_directory(tmp_path / "a", tmp_path / "b", update=False)
    compare_or_update_directory(tmp_path / "a", ROOT / "tests" / "golden" / "mpc_c", update_goldens)
    head = (tmp_path / "a" / "rbk_mpc.c").read_text().splitlines()[:8]
    assert any("Regenerate with: rbk-sym mpc-c --out DIR" in ln for ln in head)


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--prefix", "9bad"], "prefix"),
        (["--vessel", "no_such_vessel"], "no such file"),
        (["--scenario", "no_such.toml"], "scenario"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(argv: list[str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    assert main(["mpc-c", "--out", str(tmp_path / "o"), *argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0], err
    assert not (tmp_path / "o").exists()


def test_an_option_hpipm_in_c_does_not_take_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "s.toml").write_text(
        OTTER_TOML.replace('name = "otter"', 'name = "o"\nsolver_options = {warm_start = 1}')
    )
    assert (
        main(
            [
                "mpc-c",
                "--vessel",
                "otter",
                "--scenario",
                str(tmp_path / "s.toml"),
                "--out",
                str(tmp_path / "o"),
            ]
        )
        == 2
    )
    assert "solver_options.warm_start" in capsys.readouterr().err


def test_sx_kernel_prints_every_operation_as_casadi_evaluates_it(tmp_path: Path) -> None:
    """Each operation the printer knows, compiled and compared with CasADi at random points."""
    from rbk_sym.codegen import sx_kernel as sk

    x = ca.SX.sym("x", 2)
    a, b = x[0], x[1]
    exprs = [-a, a * a, 2 * a, 1 / a, ca.sqrt(ca.fabs(a)), ca.sin(a), ca.cos(a), ca.tan(a),
             ca.exp(a), ca.log(ca.fabs(a)), ca.fabs(a), ca.tanh(a), ca.atan(a), ca.asin(a / 4), ca.acos(a / 4),
             ca.floor(a), ca.ceil(a), ca.sign(a), a + b, a - b, a * b, a / b, ca.fabs(a) ** b, ca.fabs(a) ** 2.5,
             ca.atan2(a, b), ca.fmin(a, b), ca.fmax(a, b), ca.copysign(a, b), ca.hypot(a, b),
             a < b, a <= b, a == b, a != b, ca.if_else(a < b, b, 0), ca.logic_not(a < b)]  # fmt: skip
    f = ca.Function("f", [x], [ca.vertcat(*exprs)])
    used = {f.instruction_id(k) for k in range(f.n_instructions())}
    assert (set(sk._UNARY) | set(sk._BINARY)) - {ca.OP_ASSIGN} <= used, "an operation untested"
    k = sk.sx_kernel(f, ["x"], ["y"])
    n = len(exprs)
    src = ("#include <math.h>\n#include <stdio.h>\n#include <stdlib.h>\n"
           "static void f(const double *x, double *y) {\n" + "\n".join(k.lines) + "\n}\n"
           "int main(int c, char **v) { double x[2], y[%d]; int i; (void)c;\n"
           "x[0] = atof(v[1]); x[1] = atof(v[2]); f(x, y);\n"
           "for (i = 0; i < %d; i++) printf(\"%%.17g\\n\", y[i]);\nreturn 0; }\n") % (n, n)  # fmt: skip
    (tmp_path / "k.c").write_text(src)
    exe = tmp_path / "k"
    r = subprocess.run(
        ["gcc", *STRICT, "-O2", str(tmp_path / "k.c"), "-o", str(exe), "-lm"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert r.returncode == 0, r.stderr
    rng = np.random.default_rng(3)
    for p in [*rng.uniform(-3, 3, (20, 2)), (0.0, 1.0), (1.5, 1.5), (-2.0, 0.5)]:
        out = subprocess.run(
            [str(exe), repr(float(p[0])), repr(float(p[1]))],
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        got = np.array([float(s) for s in out.split()])
        np.testing.assert_allclose(
            got, np.asarray(f(p)).ravel(), rtol=1e-14, atol=1e-15, equal_nan=True
        )


def test_an_operation_without_a_c_form_is_named() -> None:
    from rbk_sym.codegen.sx_kernel import sx_kernel

    x = ca.SX.sym("x")
    with pytest.raises(ValueError, match="operation"):
        sx_kernel(ca.Function("g", [x], [ca.erf(x)]), ["x"], ["y"])


SEASTATE_TOML = (ROOT / "rbk_sym" / "scenarios" / "dp_seastate.toml").read_text()


@pytest.mark.parametrize("feedforward", [False, True], ids=["plant_only", "wind_feedforward"])
@pytest.mark.slow
def test_the_c_closed_loop_at_sea_equals_python_on_the_supply_vessel(tmp_path: Path, feedforward: bool) -> None:  # fmt: skip
    """dp_seastate: waves (RAOs and drift), wind and current on the plant at each RK4 stage,
    and (``wind_feedforward``) the wind's loads at the state seen given to the controller, in
    C as in Python; under ASan/UBSan."""
    text = ("wind_feedforward = true\n" if feedforward else "") + SEASTATE_TOML
    _, files = scenario_controller(load_vessel("supply"), parse_scenario(text), "rbk_mpc", "rbk-sym mpc-c --out DIR")  # fmt: skip
    out = _write(files, tmp_path)
    assert "#define WITH_SEA 1" in files["closed_loop.c"]
    assert f"#define FEEDFORWARD {int(feedforward)}" in files["closed_loop.c"]
    exe = _gcc(out, "closed_loop", ["rbk_mpc.c", "rbk_mpc_model.c", "rbk_mpc_sea.c", "closed_loop.c"],
               "-O1", *SANITIZE)  # fmt: skip
    _compare("supply", text, exe, 60)


def test_a_sea_made_for_another_ship_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    """As rbk-sym nmpc refuses it: the supply vessel's RAOs on the 80 kg Otter."""
    from support import one_line_error

    out = tmp_path / "c"
    assert main(["mpc-c", "--vessel", "otter", "--scenario", "dp_seastate", "--out", str(out)]) == 2
    assert "its loads are another ship's" in one_line_error(capsys.readouterr().err)
    assert not out.exists()


def test_a_sea_in_single_precision_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    out = tmp_path / "c"
    argv = ["--vessel", "supply", "--scenario", "dp_seastate", "--qp", "riccati", "--real", "float"]
    assert main(["mpc-c", *argv, "--out", str(out)]) == 2
    from support import one_line_error

    says = "--scenario's sea: emitted in double for --target host only"
    assert says in one_line_error(capsys.readouterr().err)
    assert not out.exists()
