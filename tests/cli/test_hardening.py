"""No false verdicts, no silent NaN, one line and the right exit status for every failure."""

from __future__ import annotations

import json
import math
import re
import shutil
import subprocess
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from rbk_sym import RigidBody, load_vessel
from rbk_sym.cli import main
from rbk_sym.io.vessel import SHIPPED_VESSELS
from rbk_sym.verify import run_verification

ROOT = Path(__file__).resolve().parents[2]
GCC = shutil.which("gcc") or "gcc"


def _strict_json(text: str) -> Any:
    """RFC 8259: NaN and Infinity are not JSON."""

    def refuse(c: str) -> None:
        raise ValueError(f"not JSON: {c}")

    return json.loads(text, parse_constant=refuse)


def _run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    try:
        code = main(list(argv))
    except SystemExit as e:  # argparse's own usage errors
        code = int(e.code or 0)
    out, err = capsys.readouterr()
    return code, out, err


def _one_line_error(err: str) -> str:
    lines = [ln for ln in err.replace("\r", "\n").splitlines() if ln.strip()]
    errors = [ln for ln in lines if ": error: " in ln]
    assert len(errors) == 1 and "Traceback" not in err and "Warning" not in err, err
    return errors[0]


# --- verdicts ----------------------------------------------------------------------------------
def _edge_bodies() -> dict[str, RigidBody]:
    I_g = [[2.0, -0.1, -0.2], [-0.1, 3.0, -0.3], [-0.2, -0.3, 4.0]]
    return {
        "cg_at_co": RigidBody.from_inertia(10.0, [0, 0, 0], I_g),
        "cg_on_x": RigidBody.from_inertia(10.0, [0.5, 0, 0], I_g),
        "cg_on_z": RigidBody.from_inertia(10.0, [0, 0, -0.3], I_g),
        "tiny": RigidBody.from_inertia(1e-3, [1e-3, 0, 2e-3], (np.array(I_g) * 1e-9).tolist()),
        "huge": RigidBody.from_inertia(1e8, [30.0, 1.0, -2.0], (np.array(I_g) * 1e10).tolist()),
    }


@pytest.mark.parametrize("name", SHIPPED_VESSELS)
@pytest.mark.slow
def test_every_shipped_vessel_passes_verify(name: str) -> None:
    rep = run_verification(load_vessel(name), samples=20, timings=False)
    failed = [c.id for c in rep.checks if not c.passed]
    assert rep.passed, failed


@pytest.mark.parametrize("name", list(_edge_bodies()))
@pytest.mark.slow
def test_edge_bodies_pass_verify(name: str) -> None:
    from dataclasses import replace

    body = _edge_bodies()[name]
    vessel = replace(load_vessel(), body=body, name=name)
    rep = run_verification(vessel, samples=20, timings=False)
    assert rep.passed, [c.id for c in rep.checks if not c.passed]


# --- NaN never passes as a result -------------------------------------------------------------
def test_a_failed_nmpc_exits_1_with_valid_json(capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:  # fmt: skip
    monkeypatch.chdir(tmp_path)  # no local file named like the vessel
    (tmp_path / "s.toml").write_text(  # ipopt stopped after 3 iterations: every solve fails
        'name = "three_iterations"\ninputs = "actuators"\ndofs = "3dof"\nsteps = 8\n'
        "solver_options = {ipopt = {max_iter = 3}}\n"
        '[reference]\nkind = "setpoint"\nx = 10.0\n'
    )
    code, out, err = _run(capsys, "nmpc", "--vessel", "otter", "--scenario", "s.toml",
                          "--solver", "ipopt", "--json")  # fmt: skip
    assert code == 1
    d = _strict_json(out)
    assert d["failed_steps"] == 8 and d["status_counts"] == {"Maximum_Iterations_Exceeded": 8}
    assert np.all(np.isfinite(list(d["final_state"].values())))
    assert "solve failed" in _one_line_error(err)


@pytest.mark.slow
def test_solve_never_returns_nan_as_a_command(monkeypatch: pytest.MonkeyPatch) -> None:
    from rbk_sym.mpc.closed_loop import benchmark_settings
    from rbk_sym.mpc.nmpc import NMPC

    ctrl = NMPC(
        load_vessel("nmpc_benchmark").model.state_space("SX"), benchmark_settings("rti", N=5)
    )
    x, r = np.zeros(12), np.r_[1.0, np.zeros(11)]
    u1, info1 = ctrl.solve(x, r)
    assert info1.success and np.all(np.isfinite(u1))
    real = ctrl.solver.step
    monkeypatch.setattr(ctrl.solver, "step", lambda *a: (np.full_like(a[0], np.nan), real(*a)[1]))
    u2, info2 = ctrl.solve(x, r)
    assert not info2.success and "non-finite" in info2.status
    assert np.all(np.isfinite(u2)) and np.all(np.abs(u2) <= 5000)
    monkeypatch.undo()
    u3, info3 = ctrl.solve(x, r)  # recovers, from a cold start
    assert info3.success and np.all(np.isfinite(u3))


def test_json_is_always_strict(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    for argv in (["show", "--json"], ["show", "--vessel", "otter", "--json"], ["vessels", "--json"],
                 ["simulate", "--T", "1", "--json"], ["simulate", "--T", "1", "--tau", "1", "0", "0", "0", "0", "0", "--json"]):  # fmt: skip
        code, out, _ = _run(capsys, *argv)
        assert code == 0, argv
        _strict_json(out)


@pytest.mark.parametrize(
    ("rigid_body", "field"),
    [
        (
            "mass = 1e308\nr_bg = [1e200, 0, 0]\nradii_of_gyration = [1, 1, 1]",
            "rigid_body.mass: must be a number in [1e-6, 1e10] kg (got 1e+308)",
        ),
        (
            "mass = 5e-324\nr_bg = [0, 0, 0]\nradii_of_gyration = [1, 1, 1]",
            "rigid_body.mass: must be a number in [1e-6, 1e10] kg (got 5e-324)",
        ),
        (
            "mass = 1.0\nr_bg = [1e308, 0, 0]\nradii_of_gyration = [1, 1, 1]",
            "rigid_body.r_bg[0]: must be a number in [-1e4, 1e4] m (got 1e+308)",
        ),
        (
            f"mass = {'9' * 400}\nr_bg = [0, 0, 0]\nradii_of_gyration = [1, 1, 1]",
            "rigid_body.mass: must be a number in [1e-6, 1e10] kg (got 999",
        ),
    ],
)
def test_values_beyond_double_precision_are_refused(
    rigid_body: str, field: str, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    v = tmp_path / "v.toml"
    v.write_text(f'name = "x"\n[rigid_body]\n{rigid_body}\n')
    for cmd in ("show", "generate"):
        extra = ["--out", str(tmp_path / "g")] if cmd == "generate" else []
        code, _, err = _run(capsys, cmd, "--vessel", str(v), *extra)
        assert code == 2 and field in _one_line_error(err)
    assert not (tmp_path / "g").exists()


def test_huge_restoring_is_refused(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    text = (ROOT / "rbk_sym" / "vessels" / "otter.toml").read_text()
    text = re.sub(r"(?m)^(GM_T|waterplane_area) = .*$", r"\1 = 1e306", text)
    v = tmp_path / "v.toml"
    v.write_text(text)
    code, _, err = _run(capsys, "show", "--vessel", str(v))
    assert (
        code == 2
        and "restoring.waterplane_area: must be a number in [1e-8, 1e8] m^2" in _one_line_error(err)
    )


@pytest.mark.needs_cc
@pytest.mark.slow
def test_every_constant_in_emitted_c_is_exact(tmp_path: Path) -> None:
    from rbk_sym import parse_vessel
    from rbk_sym.codegen.project import generate_files

    v = parse_vessel('name = "big"\n[rigid_body]\nmass = 1e10\nr_bg = [1, 0, 0.5]\n'
                     "radii_of_gyration = [2e3, 3e3, 1e3]\nenforce_triangle_inequality = false\n")  # fmt: skip
    files, _ = generate_files(v, "rbk_big", 1.0, 0.1)
    src = files["src/rbk_big.c"]
    for lit in re.findall(r"(?<![\w.])\d+(?![\w.])", src):  # integer literals
        assert int(lit) <= 2**53, lit
    for lit in re.findall(r"(?<![\w])\d+\.\d*(?:e[-+]?\d+)?|\d+e[-+]?\d+", src):
        assert math.isfinite(float(lit))
    (tmp_path / "include").mkdir()
    (tmp_path / "src").mkdir()
    for rel in ("include/rbk.h", "include/rbk_big.h", "src/rbk_big.c"):
        (tmp_path / rel).write_text(files[rel])
    r = subprocess.run([GCC, "-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-c",
                        str(tmp_path / "src/rbk_big.c"), "-I", str(tmp_path / "include"),
                        "-o", str(tmp_path / "x.o")], capture_output=True, text=True)  # fmt: skip
    assert r.returncode == 0, r.stderr


# --- simulate -----------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("args", "says"),
    [
        (
            ["--attitude", "euler", "--eta0", "0", "0", "0", "0", "1.5707963267948966", "0"],
            "theta reached +-90 deg at t = 0",
        ),
        (
            ["--attitude", "euler", "--nu0", "0", "0", "0", "0", "1", "0", "--T", "3"],
            "theta reached +-90 deg at t = 1.6",
        ),
        (["--nu0", "1e10", "1e10", "0", "1e10", "0", "0"], "integration failed"),
        (["--tau", "1e300", "0", "0", "1e300", "0", "0", "--T", "2"], "integration failed"),
    ],
)
def test_numerical_failures_are_one_line_and_exit_1(
    args: list[str], says: str, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, err = _run(capsys, "simulate", *args)
    assert code == 1 and says in _one_line_error(err) and out == ""


def test_absurd_sample_counts_are_refused_up_front(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = _run(capsys, "simulate", "--T", "1e9", "--dt", "0.001")
    assert code == 2 and "--dt: T / dt = 1e+12 output samples" in _one_line_error(err)


@pytest.mark.slow
def test_violent_but_valid_vessels_fail_in_one_line(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:  # fmt: skip
    base = (ROOT / "rbk_sym" / "vessels" / "otter.toml").read_text()
    skew = tmp_path / "skew.toml"
    skew.write_text(base + "\n")
    text = re.sub(
        r"(?ms)^\[damping\].*?(?=^\[|\Z)",
        "[damping]\nlinear = [[0, 1e6, 0, 0, 0, 0], [-1e6, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0]]\n\n",
        base,
    )
    skew.write_text(text)
    code, _, err = _run(capsys, "simulate", "--vessel", str(skew), "--T", "1")  # stiff at once
    assert code in (0, 1) and ("Traceback" not in err)
    if code:
        _one_line_error(err)


# --- identify -------------------------------------------------------------------------------------
def _log(path: Path, t: np.ndarray, nu: np.ndarray, tau: np.ndarray) -> Path:
    rows = ["t,u,v,w,p,q,r,X,Y,Z,K,M,N"] + [
        ",".join(repr(float(x)) for x in (tk, *n, *f)) for tk, n, f in zip(t, nu, tau, strict=True)
    ]
    path.write_text("\n".join(rows) + "\n")
    return path


@pytest.mark.parametrize("case", ["constant_nu", "huge_t", "imprecise_t", "tiny_steps"])
def test_logs_that_identify_nothing_are_refused(case: str, capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:  # fmt: skip
    n = 200
    k = np.arange(n, dtype=float)
    rng = np.random.default_rng(1)
    nu, tau = rng.normal(size=(n, 6)), rng.normal(size=(n, 6)) * 100
    t = {"constant_nu": 0.1 * k, "huge_t": 1e300 + k * 1e290, "imprecise_t": 1e12 + k * 1e-2,
         "tiny_steps": k * 1e-9}[case]  # fmt: skip
    if case == "constant_nu":
        nu = np.tile([1.0, 0, 0, 0, 0, 0], (n, 1))
    log = _log(tmp_path / "l.csv", t, nu, tau)
    code, _, err = _run(capsys, "identify", "--data", str(log))
    line = _one_line_error(err)
    assert code == 2 and ("constant over the whole log" in line or "column t" in line), line


def test_csv_with_a_bom_and_a_large_header(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    log = tmp_path / "l.csv"
    assert main(["simulate", "--excite", "--log", str(log), "--T", "30"]) == 0
    capsys.readouterr()
    bom = tmp_path / "bom.csv"
    bom.write_bytes(b"\xef\xbb\xbf" + log.read_bytes())
    assert _run(capsys, "identify", "--data", str(bom))[0] == 0
    wide = tmp_path / "wide.csv"
    lines = log.read_text().splitlines()
    extra = [f"c{i}" for i in range(100_000)]
    wide.write_text(
        "\n".join([",".join([lines[0], *extra])] + [ln + ",0" * len(extra) for ln in lines[1:4]])
        + "\n"
    )
    code, _, err = _run(capsys, "identify", "--data", str(wide))
    assert code == 2 and "data rows" in _one_line_error(err)  # refused fast, by its rule


# --- command-line values and names -----------------------------------------------------------------
def test_negative_numbers_in_exponent_form(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = _run(
        capsys, "show", "--nu", "-5.2e-06", "0", "0", "0", "0", "-1e+30", "--U", "-1e3", "--json"
    )
    d = _strict_json(out)
    assert code == 0 and d["nu"][0] == -5.2e-06 and d["U"] == -1000.0


@pytest.mark.parametrize(
    "argv",
    [
        ["generate", "--prefix", "foo\n"], ["generate", "--prefix", "_STDIO"], ["generate", "--prefix", "_MATH"],
        ["generate", "--prefix", "RBK"], ["generate", "--prefix", "Rbk"], ["generate", "--prefix", "all"],
        ["generate", "--prefix", "clean"], ["generate", "--prefix", "math"], ["generate", "--prefix", ""],
        ["generate", "--prefix", "a" * 240], ["generate", "--out", ""], ["verify", "--out", ""],
        ["identify", "--data", "x.csv", "--name", ""], ["show", "--vessel", ""], ["show", "--vessel", "nosuch"],
        ["show", "--vessel", "/dev/zero"],
    ],
)  # fmt: skip
def test_bad_names_are_refused_before_any_work(argv: list[str], capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:  # fmt: skip
    monkeypatch.chdir(tmp_path)
    code, _, err = _run(capsys, *argv)
    line = _one_line_error(err)
    assert code == 2 and "verifying" not in err, line
    assert list(tmp_path.iterdir()) == []  # nothing written


def _value_options() -> list[tuple[str, str]]:
    """Every (subcommand, option) that takes one value, from the parser itself."""
    from rbk_sym.cli import build_parser

    sub = next(a for a in build_parser()._actions if a.dest == "command")
    return [(name, max(a.option_strings, key=len)) for name, p in sub.choices.items()
            for a in p._actions if a.option_strings and a.nargs is None and a.dest != "help"]  # fmt: skip


@pytest.mark.parametrize(("command", "option"), _value_options())
def test_an_empty_value_of_any_option_is_refused_and_named(command: str, option: str, capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:  # fmt: skip
    monkeypatch.chdir(tmp_path)
    argv = [command, option, ""]
    if command == "identify" and option != "--data":
        Path("log.csv").write_text("t,u,v,w,p,q,r,X,Y,Z,K,M,N\n")
        argv += ["--data", "log.csv"]
    if command == "estimate" and option != "--log":  # its --log is required
        argv += ["--log", "log.csv"]
    if command == "import-hydro":  # its FILE.mat and --out are required
        argv += ["x.mat", *(["--out", "o"] if option != "--out" else [])]
    if command == "generate" and option != "--out":  # its --out is required
        argv += ["--out", "o"]
    before = sorted(tmp_path.iterdir())
    code, out, err = _run(capsys, *argv)
    assert code == 2 and option in _one_line_error(err) and out == "", err
    assert sorted(tmp_path.iterdir()) == before  # nothing written


def test_a_path_wins_over_a_shipped_name_and_nosuch_lists_them(capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:  # fmt: skip
    monkeypatch.chdir(tmp_path)
    Path("otter").write_text(
        'name = "my otter"\n[rigid_body]\nmass = 5.0\nr_bg = [0, 0, 0]\nradii_of_gyration = [1, 1, 1]\n'
    )
    assert (
        _strict_json(_run(capsys, "show", "--vessel", "otter", "--json")[1])["vessel"] == "my otter"
    )
    code, _, err = _run(capsys, "show", "--vessel", "nosuch")
    assert code == 2 and all(n in err for n in SHIPPED_VESSELS)
    code, out, _ = _run(capsys, "vessels", "--json")
    assert [v["name"] for v in _strict_json(out)["vessels"]] == list(SHIPPED_VESSELS)


@pytest.mark.parametrize(
    "make",
    ["afile", "readonly", "dangling", "include_file"],
)
@pytest.mark.slow
def test_unwritable_outputs_are_one_line(make: str, capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:  # fmt: skip
    import os

    out = tmp_path / "out"
    if make == "afile":
        out.write_text("x")
    elif make == "readonly":
        ro = tmp_path / "ro"
        ro.mkdir()
        ro.chmod(0o500)
        out = ro / "out"
    elif make == "dangling":
        os.symlink(tmp_path / "missing", out)
    else:
        out.mkdir()
        (out / "include").write_text("x")
    cmds = [["generate", "--out", str(out)]]
    if make != "include_file":  # verify writes only verification.*: an include file is fine
        cmds.append(["verify", "--samples", "2", "--out", str(out)])
    for argv in cmds:
        code, _, err = _run(capsys, *argv)
        if make == "readonly" and os.geteuid() == 0:
            continue  # root writes anyway
        assert code == 2, (argv, err)
        _one_line_error(err)


def test_broken_pipe_is_not_a_traceback(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    import builtins

    real = builtins.print

    def closed(*a: Any, **k: Any) -> None:
        if k.get("file") is None:
            raise BrokenPipeError(32, "Broken pipe")
        real(*a, **k)

    monkeypatch.setattr(builtins, "print", closed)
    monkeypatch.setattr("os.dup2", lambda *a: None)
    assert main(["show", "--json"]) == 1
    assert "Traceback" not in capsys.readouterr().err


@pytest.mark.slow
def test_regenerate_lines_reproduce_the_files(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    # a shipped vessel and a file: the command lines are tested, not the models (cheap ones)
    shutil.copy(ROOT / "rbk_sym" / "vessels" / "example.toml", "my.toml")
    for argv in (
        ["--vessel", "nmpc_benchmark", "--U", "1.25"],
        ["--vessel", "my.toml", "--dt", "0.05"],
    ):
        assert main(["generate", "--out", "a", *argv]) == 0
        cmd = next(
            ln
            for ln in Path("a/CMakeLists.txt").read_text().splitlines()
            if "Regenerate with:" in ln
        )
        again = cmd.split("Regenerate with: rbk-sym ", 1)[1].split()
        assert again[-2:] == ["--out", "DIR"]
        assert main([*again[:-1], "b"]) == 0
        for p in Path("a").rglob("*"):
            if p.is_file():
                assert p.read_bytes() == (Path("b") / p.relative_to("a")).read_bytes(), p
        shutil.rmtree("a")
        shutil.rmtree("b")


@pytest.mark.parametrize(
    ("argv", "says"),
    [
        (["simulate", "--excite", "--log", "s.csv", "--seed", "-1"], "--seed: must be >= 0"),
        (["generate", "--U", "1e308", "--out", "g"], "--U: 1e+308 m/s: the linearized model"),
        (["generate", "--dt", "1e308", "--out", "g"], "--dt: 1e+308 s is too long"),
        (["show", "--U", "1e308", "--json"], "C_RB_lin is not finite"),
        (["verify", "--samples", "100000000", "--out", "v"], "--samples: must be from 1 to"),
        (["nmpc", "--steps", "100000000"], "--steps: must be from 1 to"),
        (["nmpc", "--steps", "0"], "--steps: must be from 1 to 100000 (got 0)"),
    ],
)
def test_absurd_values_are_refused_up_front(argv: list[str], says: str, capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:  # fmt: skip
    monkeypatch.chdir(tmp_path)
    code, out, err = _run(capsys, *argv)
    assert code == 2 and says in _one_line_error(err) and out == ""
    assert "verifying" not in err and "building" not in err and list(tmp_path.iterdir()) == []


def test_toml_with_a_bom_and_overlong_names(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    v = tmp_path / "bom.toml"
    v.write_bytes(b"\xef\xbb\xbf" + (ROOT / "rbk_sym" / "vessels" / "otter.toml").read_bytes())
    assert _run(capsys, "show", "--vessel", str(v))[0] == 0
    code, _, err = _run(capsys, "verify", "--samples", "2", "--out", str(tmp_path / ("x" * 300)))
    assert code == 2 and "longer than" in _one_line_error(err)


@pytest.mark.slow
def test_a_negative_definite_restoring_spring_fails_in_one_line(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:  # fmt: skip
    G = (-1e3 * np.eye(6)).tolist()
    v = tmp_path / "neg.toml"
    v.write_text('name = "neg"\n[rigid_body]\nmass = 10.0\nr_bg = [0, 0, 0]\nradii_of_gyration = [1, 1, 1]\n'
                 f'[restoring]\nkind = "linear"\nG = {G}\n')  # fmt: skip
    code, _, err = _run(
        capsys,
        "simulate",
        "--vessel",
        str(v),
        "--T",
        "60",
        "--eta0",
        "0",
        "0",
        "1",
        "0.1",
        "0",
        "0",
    )
    assert "Traceback" not in err
    if code == 2:
        assert "restoring" in _one_line_error(err)
    else:
        assert code in (0, 1) and (code == 0 or "integration" in _one_line_error(err))
