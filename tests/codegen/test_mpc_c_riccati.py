"""``mpc-c --qp riccati``: the controller with its own interior-point solver (no HPIPM).

Its closed loop equals Python's RTI on HPIPM to 1e-6 of each state's scale, on the Otter and
the 6-DOF benchmark; it builds with C99 and libm alone, clean under ASan and UBSan.
"""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from rbk_sym.codegen.mpc.controller import CBuild
from rbk_sym.codegen.mpc.model import z_columns
from rbk_sym.codegen.mpc.scenario_c import scenario_controller
from rbk_sym.io.vessel import SHIPPED_VESSELS, load_vessel
from rbk_sym.mpc.closed_loop import run_scenario
from rbk_sym.mpc.ocp import Ocp
from rbk_sym.mpc.scenario import default_scenario

STRICT = ["-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Werror"]
pytestmark = pytest.mark.needs_cc


def _build(vessel: str, out: Path, *flags: str) -> Path:
    v = load_vessel(vessel)
    _, files = scenario_controller(v, default_scenario(v), "rbk_mpc", "rbk-sym mpc-c --out DIR",
                                   build=CBuild(qp="riccati"))  # fmt: skip
    out.mkdir(parents=True, exist_ok=True)
    for name, text in files.items():
        (out / name).write_text(text)
    assert not any("hpipm" in t for n, t in files.items() if n.endswith((".c", ".h")) and
                   n != "rbk_mpc.h"), "no HPIPM in the sources"  # fmt: skip
    srcs = [
        str(out / s) for s in ("rbk_mpc.c", "rbk_mpc_model.c", "rbk_mpc_ipm.c", "closed_loop.c")
    ]
    exe = out / "closed_loop"
    r = subprocess.run(["gcc", *STRICT, *flags, f"-I{out}", *srcs, "-o", str(exe), "-lm"],
                       capture_output=True, text=True, check=False)  # fmt: skip
    assert r.returncode == 0, r.stderr
    return exe


@pytest.mark.slow
@pytest.mark.parametrize("vessel, steps", [("otter", 100), ("nmpc_benchmark", 50)])
def test_the_closed_loop_equals_hpipm(tmp_path: Path, vessel: str, steps: int) -> None:
    exe = _build(vessel, tmp_path, "-O2")
    v = load_vessel(vessel)
    py = run_scenario(v, default_scenario(v), "rti", steps)
    c = json.loads(subprocess.run([str(exe), str(steps), "--trajectory"], capture_output=True,
                                  text=True, check=True).stdout)  # fmt: skip
    X = np.array(c["X"])
    scale = np.maximum(1.0, np.abs(py.X).max(axis=0))
    assert np.all(np.abs(X - py.X) <= 1e-6 * scale), np.abs(X - py.X).max()
    assert c["closed_loop_cost"] == pytest.approx(py.closed_loop_cost, rel=1e-6)
    assert set(c["status_counts"]) == {"SUCCESS"}


@pytest.mark.slow
def test_it_is_clean_under_sanitizers(tmp_path: Path) -> None:
    exe = _build("otter", tmp_path, "-O1", "-g", "-fsanitize=address,undefined",
                 "-fno-sanitize-recover=all")  # fmt: skip
    r = subprocess.run([str(exe), "30"], capture_output=True, text=True, check=False)
    assert r.returncode == 0 and "runtime error" not in r.stderr, r.stderr


@pytest.mark.parametrize(("qp", "loaded"), [("riccati", False), ("hpipm", True)])
def test_hpipm_is_loaded_only_for_the_hpipm_controller(
    qp: str, loaded: bool, tmp_path: Path
) -> None:
    """``--qp riccati`` needs nothing of HPIPM: its library is never loaded (Linux's maps)."""
    import sys

    code = ("import sys; from rbk_sym.cli import main; "
            f"rc = main(['mpc-c', '--vessel', 'otter', '--qp', {qp!r}, '--out', 'out']); "
            "maps = open('/proc/self/maps').read(); print(rc, 'libhpipm' in maps)")  # fmt: skip
    r = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True)
    assert r.stdout.split()[-2:] == ["0", str(loaded)], r.stdout + r.stderr


@pytest.mark.parametrize("vessel", SHIPPED_VESSELS)
def test_the_unit_columns_are_the_rk4_steps(vessel: str) -> None:
    """``z_columns``' unit columns are exactly ``e_r`` in the Jacobian of the OCP's RK4 interval
    on the shooting state (``Fz``) at a random point, its dense ones are not, and its zero
    columns (the rate states') are zero."""
    v = load_vessel(vessel)
    sc = default_scenario(v)
    ss = sc.state_space(v)
    o = Ocp.build(ss, sc.settings(ss, "rti"))
    cols = z_columns(o)
    nv, nz, nx = o.dims.nv, o.dims.nz, ss.nx
    assert cols[:nv] == [-1] * nv and cols[nv + nx :] == [-2] * (nz - nx)
    z, w, th = ca.SX.sym("z", nz), ca.SX.sym("v", nv), ca.SX.sym("th", ss.n_p)
    Z = ca.Function("Z", [z, w, th], [ca.jacobian(o.model.Fz(z, w, th), ca.vertcat(w, z))])
    rng = np.random.default_rng(3)
    J = np.array(Z(0.3 * rng.normal(size=nz), 0.3 * rng.normal(size=nv), np.zeros(ss.n_p)))
    for j, kind in enumerate(cols):
        unit = kind >= 0 and np.array_equal(J[:, j], np.eye(nz)[kind])
        if kind == -2:
            assert not J[:, j].any(), (j, J[:, j])
        elif nv <= j < nv + nx:
            assert (kind == j - nv) == np.array_equal(J[:, j], np.eye(nz)[j - nv]), (j, J[:, j])
        assert kind < 0 or unit, (j, J[:, j])
