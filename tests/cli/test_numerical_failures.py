"""A numerical failure of a valid run is one line and exit 1, never NaN reported as success."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from support import one_line_error, run_cli, strict_json

from rbk_sym import load_vessel

ROOT = Path(__file__).resolve().parents[2]


# --- NaN never passes as a result -------------------------------------------------------------
def test_a_failed_nmpc_exits_1_with_valid_json(capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:  # fmt: skip
    monkeypatch.chdir(tmp_path)  # no local file named like the vessel
    (tmp_path / "s.toml").write_text(  # ipopt stopped after 3 iterations: every solve fails
        'name = "three_iterations"\ninputs = "actuators"\ndofs = "3dof"\nsteps = 8\n'
        "solver_options = {ipopt = {max_iter = 3}}\n"
        '[reference]\nkind = "setpoint"\nx = 10.0\n'
    )
    code, out, err = run_cli(capsys, "nmpc", "--vessel", "otter", "--scenario", "s.toml",
                          "--solver", "ipopt", "--json")  # fmt: skip
    assert code == 1
    d = strict_json(out)
    assert d["failed_steps"] == 8 and d["status_counts"] == {"Maximum_Iterations_Exceeded": 8}
    assert np.all(np.isfinite(list(d["final_state"].values())))
    assert "solve failed" in one_line_error(err)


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
    code, out, err = run_cli(capsys, "simulate", *args)
    assert code == 1 and says in one_line_error(err) and out == ""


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
    code, _, err = run_cli(capsys, "simulate", "--vessel", str(skew), "--T", "1")  # stiff at once
    assert code in (0, 1) and ("Traceback" not in err)
    if code:
        one_line_error(err)


@pytest.mark.slow
def test_a_negative_definite_restoring_spring_fails_in_one_line(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:  # fmt: skip
    G = (-1e3 * np.eye(6)).tolist()
    v = tmp_path / "neg.toml"
    v.write_text('name = "neg"\n[rigid_body]\nmass = 10.0\nr_bg = [0, 0, 0]\nradii_of_gyration = [1, 1, 1]\n'
                 f'[restoring]\nkind = "linear"\nG = {G}\n')  # fmt: skip
    code, _, err = run_cli(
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
        assert "restoring" in one_line_error(err)
    else:
        assert code in (0, 1) and (code == 0 or "integration" in one_line_error(err))
