"""The fluid memory in the targets: the C library, the FMU, the MEX files, the C controller, the NMPC.

The semi-submersible of tests/fixtures/vessels (MSS's WAMIT data, Cummins' 66 states): each
target's numbers against the Python model's (CasADi SX of :meth:`MarineCraft.xdot`), and the
trim linearization's structured form against its Jacobians.
"""

from __future__ import annotations

import ctypes
import json
import subprocess
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from support import ROOT

from rbk_sym.cli import main
from rbk_sym.codegen.mpc.scenario_c import scenario_controller
from rbk_sym.codegen.project import generate_files
from rbk_sym.io.vessel import load_vessel
from rbk_sym.marine.fluid_memory import zero_frequency
from rbk_sym.marine.linearize import linearize
from rbk_sym.mpc.closed_loop import run_scenario
from rbk_sym.mpc.scenario import parse_scenario

SEMISUB = ROOT / "tests" / "fixtures" / "vessels" / "semisub.toml"
DP = ROOT / "tests" / "fixtures" / "scenarios" / "dp_semisub.toml"
STRICT = ["-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Werror"]
#: Station keeping in calm water from 5 m off (3 DOF: 6 + 18 memory states)
CALM = """
name = "calm"
dofs = "3dof"
inputs = "tau"
N = 60
dt = 1.0
steps = 40
plant_substeps = 10
[solver_options]
tol = 1e-8
[x0]
x = 5.0
y = 5.0
[reference]
kind = "setpoint"
[weights]
Q = {x = 10.0, y = 10.0, psi = 1e5, u = 1e3, v = 1e3, r = 1e8}
R = 1e-12
S = 1e-9
[bounds]
u_min = {X = -6e6, Y = -6e6, N = -2e8}
u_max = {X = 6e6, Y = 6e6, N = 2e8}
[current]
speed = 0.5
direction_deg = 210.0
"""


def _rel(a: np.ndarray, b: np.ndarray) -> float:
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.abs(a - b).max() / max(1.0, np.abs(b).max()))


@pytest.fixture(scope="module")
def lib(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """``generate``'s library of the semisub, with -Werror and UBSan."""
    out = tmp_path_factory.mktemp("semisub_c")
    files, _ = generate_files(load_vessel(SEMISUB), "rbk_ss", 0.0, 0.1)
    for rel, text in files.items():
        (out / rel).parent.mkdir(parents=True, exist_ok=True)
        (out / rel).write_text(text)
    so = out / "libss.so"
    subprocess.run(
        ["gcc", *STRICT, "-O1", "-fPIC", "-shared", "-fsanitize=undefined", "-fno-sanitize-recover",
         f"-I{out / 'include'}", str(out / "src" / "rbk_ss.c"), "-o", str(so), "-lm"],
        check=True, capture_output=True, text=True,
    )  # fmt: skip
    return so


@pytest.mark.needs_cc
def test_the_c_library_s_state_space_and_trim_are_the_model_s(lib: Path) -> None:
    v = load_vessel(SEMISUB)
    ss, ssu = v.model.state_space(), v.model.state_space(actuators=v.actuators)
    f, J = ca.external("rbk_ss_xdot", str(lib)), ca.external("rbk_ss_xdot_jac", str(lib))
    fu = ca.external("rbk_ss_xdot_u", str(lib))
    assert f.size1_in(0) == 78 and f.size1_out(0) == 78
    rng = np.random.default_rng(7)
    for _ in range(20):
        x = np.r_[rng.normal(size=6) * [5, 5, 1, 0.05, 0.05, 1], rng.normal(size=6) * 0.5,
                  rng.normal(size=66) * 0.2]  # fmt: skip
        tau, u = rng.normal(size=6) * 1e6, rng.uniform(0, 20, 12) * np.tile([1, 0], 6)
        u[1::2] = rng.uniform(-np.pi, np.pi, 6)
        assert _rel(f(x, tau), ss.f(x, tau)) <= 1e-12
        for a, b in zip(J(x, tau), ss.jac(x, tau), strict=True):
            assert _rel(a, b) <= 1e-12
        assert _rel(fu(x, u), ssu.f(x, u)) <= 1e-12
    # the trim linearization at U = 0 (generate's --U), the memory at rest
    L = ctypes.CDLL(str(lib))
    A, B, u0 = np.zeros(78 * 78), np.zeros(78 * 6), np.zeros(6)
    ptr = [a.ctypes.data_as(ctypes.POINTER(ctypes.c_double)) for a in (A, B, u0)]
    assert L.rbk_ss_linss_eval(*ptr) == 0
    ref = linearize(load_vessel(SEMISUB).model, 0.0)
    assert _rel(A.reshape(78, 78, order="F"), ref.A) <= 1e-12
    assert _rel(B.reshape(78, 6, order="F"), ref.B) <= 1e-12


@pytest.mark.parametrize(
    ("dofs", "U"), [("6dof", 0.0), ("6dof", 0.5), ("3dof", 0.5), ("4dof", 0.3)]
)
def test_the_linear_model_reassembles_with_the_memory(dofs: str, U: float) -> None:
    """A = [[K, J0, 0], [-M^-1 G, -M^-1 N, -M^-1 Cr], [0, Br, Ar]] at the trim, whose memory
    holds still (z_dot = 0) and gives no force (K(0) = 0)."""
    craft = load_vessel(SEMISUB).model
    lin = linearize(craft, U, dofs)  # type: ignore[arg-type]
    assert lin.memory is not None
    Ar, Br, Cr = lin.memory
    n, ne = len(Ar), len(lin.K)
    Minv = np.linalg.inv(lin.M)
    A = np.block([[lin.K, lin.J0, np.zeros((ne, n))],
                  [-Minv @ lin.G, -Minv @ lin.N, -Minv @ Cr],
                  [np.zeros((n, ne)), Br, Ar]])  # fmt: skip
    assert _rel(A, lin.A) <= 1e-12 and len(lin.states) == 2 * ne + n
    ss = craft.state_space(dofs=dofs)  # type: ignore[arg-type]
    xdot0 = np.asarray(ss.f(lin.x0, lin.u0)).ravel()
    assert np.abs(xdot0[ne:]).max() <= 1e-9  # the trim holds, the memory too
    assert np.abs(lin.x0[2 * ne :]).max() > 0 or U == 0.0
    assert np.abs(Cr @ lin.x0[2 * ne :]).max() <= 1e-6 * max(1.0, np.abs(lin.u0).max())


def test_zero_frequency_is_the_memory_s_own_a0() -> None:
    """A(0) = A_inf - Cr Ar^-2 Br: within the fit of WAMIT's A at w = 0 (surge, sway, yaw:
    under 7 %), and the model without states."""
    craft = load_vessel(SEMISUB).model
    zf = zero_frequency(craft)
    assert zf.fluid_memory is None and zf.n_memory == 0
    data = np.load(ROOT / "rbk_sym" / "hydro" / "semisub.npz")["array_A"][:, :, 0]
    for i in (0, 1, 5):
        assert abs(zf.M_A[i, i] / data[i, i] - 1) < 0.07, (i, zf.M_A[i, i], data[i, i])
    np.testing.assert_array_equal(zf.M_A, zf.M_A.T)
    # the same by the frequency response at a low frequency: A(w) = A_inf + Im K(jw) / w
    w = 1e-4
    a = craft.M_A + craft.fluid_memory.K(np.array([w]))[:, :, 0].imag / w
    assert _rel(0.5 * (a + a.T), zf.M_A) <= 1e-6


@pytest.mark.slow
@pytest.mark.needs_cc
def test_the_c_controller_with_the_memory_equals_python(tmp_path: Path) -> None:
    """The C closed loop (24 states) against the Python RTI, 1e-8 of each state's scale."""
    import casadi as _ca

    v, sc = load_vessel(SEMISUB), parse_scenario(CALM)
    _, files = scenario_controller(v, sc, "rbk_mpc", "rbk-sym mpc-c --out DIR")
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    cas = Path(_ca.__file__).parent
    subprocess.run(
        ["gcc", *STRICT, "-O2", f"-I{tmp_path}", *(str(tmp_path / s) for s in
         ("rbk_mpc.c", "rbk_mpc_model.c", "closed_loop.c")), "-o", str(tmp_path / "cl"),
         f"-I{cas / 'include'}", f"-L{cas}", "-lhpipm", "-lblasfeo", f"-Wl,-rpath,{cas}", "-lm"],
        check=True, capture_output=True, text=True,
    )  # fmt: skip
    steps = 20
    py = run_scenario(v, sc, "rti", steps)
    r = subprocess.run([str(tmp_path / "cl"), str(steps), "--trajectory"], capture_output=True,
                       text=True, check=True, timeout=300)  # fmt: skip
    c = json.loads(r.stdout)
    X = np.array(c["X"])
    assert X.shape == (steps + 1, 24)
    scale = np.maximum(1.0, np.abs(py.X).max(axis=0))
    assert np.all(np.abs(X - py.X) <= 1e-8 * scale), np.abs(X - py.X).max()
    assert c["statuses"] == list(py.statuses)


@pytest.mark.slow
def test_the_dp_run_with_and_without_the_memory(capsys: pytest.CaptureFixture[str]) -> None:
    """The README's DP scenario over 200 steps: no failed solve, and a closed-loop cost more
    than 5 % apart when the memory is replaced by its A(0) (the manoeuvring model)."""
    out = {}
    for fm in ("cummins", "zero-frequency"):
        argv = ["nmpc", "--vessel", str(SEMISUB), "--scenario", str(DP), "--steps", "200",
                "--fluid-memory", fm, "--json"]  # fmt: skip
        assert main(argv) == 0
        out[fm] = json.loads(capsys.readouterr().out)
    mem, zf = out["cummins"], out["zero-frequency"]
    assert len(mem["final_state"]) == 6 + 18 and len(zf["final_state"]) == 6
    assert mem["failed_steps"] == 0 and zf["failed_steps"] == 0
    ratio = zf["closed_loop_cost"] / mem["closed_loop_cost"]
    assert abs(ratio - 1) > 0.05, ratio


def test_zero_frequency_needs_a_memory(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["nmpc", "--vessel", "osv", "--fluid-memory", "zero-frequency"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--fluid-memory" in err[0] and "fluid_memory" in err[0], err


def test_what_takes_12_states_refuses_the_memory(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    """The capability sweep takes ``[eta; nu]``: refused, one line, nothing written."""
    out = tmp_path / "d"
    assert main(["dp-capability", "--vessel", str(SEMISUB), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "fluid memory" in err[0], err
    assert not out.exists()


def _heave_memory_vessel(tmp_path: Path) -> Path:
    """The semisub with the K33 coupling alone (8 states): a memory small enough for Octave."""
    from rbk_sym.io.fluid_memory_files import write_fluid_memory_json

    fm = load_vessel(SEMISUB).model.fluid_memory
    assert fm is not None
    write_fluid_memory_json(fm.restricted((2,)), tmp_path / "heaveABC.json")
    text = SEMISUB.read_text().replace('fluid_memory = "semisub"', 'fluid_memory = "heaveABC.json"')
    (tmp_path / "heave.toml").write_text(text.replace('name = "semisub"', 'name = "heave"'))
    return tmp_path / "heave.toml"


@pytest.mark.slow
@pytest.mark.needs_cc
@pytest.mark.needs_fmpy
@pytest.mark.parametrize("fmi", ["2", "3"])
def test_the_fmu_with_the_memory_equals_simulate(fmi: str, tmp_path: Path) -> None:
    """60 s of heave and roll decay, the memory's 66 states in the FMU: FMPy's CVode (Model
    Exchange) and the FMU's RK4 (Co-Simulation) against simulate (CVODES)."""
    import fmpy
    from fmpy.validation import validate_fmu

    from rbk_sym.marine.simulate import simulate

    fmu = tmp_path / "semisub.fmu"
    assert main(["fmu", "--vessel", str(SEMISUB), "--fmi", fmi, "--out", str(fmu)]) == 0
    assert validate_fmu(str(fmu)) == []
    md = fmpy.read_model_description(str(fmu))
    assert (
        len(md.derivatives) == 78
        and {v.name: v.valueReference for v in md.modelVariables}["z.K11_1"] == 12
    )
    x0 = np.r_[0, 0, 1.0, 0.05, 0, 0, np.zeros(6)]
    traj = simulate(load_vessel(SEMISUB).model, x0, np.zeros(6), 60.0, 1.0, attitude="euler")
    start = {"eta0.z": 1.0, "eta0.phi": 0.05}
    for kind, opts in (("ModelExchange", {"relative_tolerance": 1e-10, "solver": "CVode"}),
                       ("CoSimulation", {})):  # fmt: skip
        st = {**start, "rk4_step": 0.005} if kind == "CoSimulation" else start
        res = fmpy.simulate_fmu(str(fmu), fmi_type=kind, stop_time=60.0, output_interval=1.0,
                                start_values=st, output=["eta.z", "eta.phi"], **opts)  # fmt: skip
        assert abs(res["eta.z"][-1] - traj.X[-1, 2]) <= 1e-8, kind
        assert abs(res["eta.phi"][-1] - traj.X[-1, 3]) <= 1e-9, kind


@pytest.mark.slow
@pytest.mark.needs_cc
@pytest.mark.needs_octave
def test_the_mex_files_with_the_memory_equal_the_model(tmp_path: Path) -> None:
    """xdot, xdot_u and linss of a vessel with a memory, built and called in GNU Octave."""
    import shutil

    vessel = _heave_memory_vessel(tmp_path)
    out = tmp_path / "mex"
    assert main(["mex", "--vessel", str(vessel), "--out", str(out)]) == 0
    res = tmp_path / "res.json"
    script = (
        f"run('{out}/build.m'); addpath('{out}'); x = [0.1 0.2 0.3 0.01 0.02 0.03 0.5 0.1 0.05 "
        "0.01 0.02 0.03 0.01*(1:8)]'; tau = 1e5*(1:6)'; u = repmat([5e5; 0.3], 6, 1); "
        "r.d = rbk_heave_xdot(x, tau); r.du = rbk_heave_xdot_u(x, u); [r.A, r.B, r.u0] = "
        "rbk_heave_linss(0.3); try, rbk_heave_xdot(zeros(12, 1), tau); r.err = ''; catch e, "
        f"r.err = e.message; end; fid = fopen('{res}', 'w'); fputs(fid, jsonencode(r)); fclose(fid);"
    )
    p = subprocess.run([shutil.which("octave") or "octave", "--no-gui", "--quiet", "--norc",
                        "--eval", script], capture_output=True, text=True, timeout=600, check=False)  # fmt: skip
    assert res.exists(), p.stderr
    r = json.loads(res.read_text())
    v = load_vessel(vessel)
    x = np.r_[
        0.1, 0.2, 0.3, 0.01, 0.02, 0.03, 0.5, 0.1, 0.05, 0.01, 0.02, 0.03, 0.01 * np.arange(1, 9)
    ]
    ss, ssu = v.model.state_space(), v.model.state_space(actuators=v.actuators)
    assert _rel(np.ravel(r["d"]), np.ravel(ss.f(x, 1e5 * np.arange(1, 7)))) <= 1e-12
    assert _rel(np.ravel(r["du"]), np.ravel(ssu.f(x, np.tile([5e5, 0.3], 6)))) <= 1e-12
    lin = linearize(v.model, 0.3)
    assert _rel(np.array(r["A"]), lin.A) <= 1e-12 and _rel(np.array(r["B"]), lin.B) <= 1e-12
    assert _rel(np.ravel(r["u0"]), lin.u0) <= 1e-12
    assert "x must have 20 elements (got 12)" in r["err"]


#: Exact sensors (no noise, no bias): nothing random, so C and Python meet at every step
SENSORS = """
[[sensors]]
kind = "gnss"
rate = 1.0
noise_std = 0.0

[[sensors]]
kind = "compass"
rate = 5.0
noise_std = 0.0

[[sensors]]
kind = "gyro"
rate = 10.0
noise_std = 0.0
"""


@pytest.mark.slow
def test_the_ekf_with_the_memory_in_python_and_in_c(tmp_path: Path) -> None:
    """The controller on the EKF's estimate (24 states: the memory's too), in Python and in the
    C closed loop (``mpc-c``, its EKF in C): the same states and estimates to 1e-7 of their
    scale (HPIPM stops at the scenario's 1e-8, in C and in Python with their own rounding)."""
    import casadi as _ca

    text = CALM.replace("plant_substeps = 10", 'plant_substeps = 10\nestimator = "ekf"') + SENSORS
    sc = tmp_path / "calm_ekf.toml"
    sc.write_text(text)
    py = run_scenario(load_vessel(SEMISUB), parse_scenario(text))
    assert py.X_hat is not None and py.X_hat.shape == py.X.shape == (41, 24)
    assert np.abs(py.X_hat[-1, :2] - py.X[-1, :2]).max() < 0.5
    out = tmp_path / "c"
    assert main(["mpc-c", "--vessel", str(SEMISUB), "--scenario", str(sc), "--out", str(out)]) == 0
    cas = Path(_ca.__file__).parent
    subprocess.run(
        ["gcc", *STRICT, "-O2", f"-I{out}", f"-I{cas / 'include'}", *sorted(str(p) for p in out.glob("*.c")),
         "-o", str(out / "cl"), f"-L{cas}", "-lhpipm", "-lblasfeo", f"-Wl,-rpath,{cas}", "-lm"],
        check=True, capture_output=True, text=True,
    )  # fmt: skip
    r = subprocess.run([str(out / "cl"), "--trajectory"], capture_output=True, text=True,
                       check=True, timeout=300)  # fmt: skip
    c = json.loads(r.stdout)
    scale = np.abs(py.X).max(axis=0) + 1.0
    assert np.abs((np.array(c["X"]) - py.X) / scale).max() < 1e-7
    assert np.abs((np.array(c["X_hat"]) - py.X_hat) / scale).max() < 1e-7


@pytest.mark.slow
@pytest.mark.parametrize("estimator", ["ekf", "mhe"])
def test_estimate_on_a_log_of_the_memory_vessel(estimator: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    """``estimate`` over 120 s of a simulated log (GNSS 0.5 m, compass, gyro): the filter
    carries the memory's 18 states (3 DOF), the log's truth is [eta; nu]."""
    vessel = tmp_path / "semisub.toml"
    noisy = SENSORS.replace("noise_std = 0.0", "noise_std = 0.01").replace("0.01", "0.5", 1)
    vessel.write_text(SEMISUB.read_text() + noisy)  # GNSS 0.5 m, compass and gyro 0.01
    log = tmp_path / "log.csv"
    assert main(["simulate", "--vessel", str(vessel), "--dofs", "3dof", "--nu0", "0.5", "0.2", "0",
                 "0", "0", "0.01", "--tau", "1e5", "5e4", "0", "0", "0", "1e6", "--T", "120",
                 "--dt", "0.1", "--csv", str(log)]) == 0  # fmt: skip
    capsys.readouterr()
    assert main(["estimate", "--vessel", str(vessel), "--log", str(log), "--dofs", "3dof",
                 "--estimator", estimator, "--json"]) == 0  # fmt: skip
    d = json.loads(capsys.readouterr().out)
    assert sum(n.startswith("z_K") for n in d["states"]) == 18
    e = d["errors"]
    assert e["position_error_rms_m"] < 0.6 and e["velocity_error_rms"] < 0.2, e


def test_qps_at_their_iteration_limit_are_said(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    """HPIPM's default absolute tolerance is not reached at this 52,000 t vessel's forces: every
    QP stops at 50 iterations, which the run says on stderr; the scenario's 1e-8 is reached."""
    sc = tmp_path / "calm.toml"
    for text, warned in ((CALM.replace("[solver_options]\ntol = 1e-8\n", ""), True), (CALM, False)):
        sc.write_text(text)
        assert main(["nmpc", "--vessel", str(SEMISUB), "--scenario", str(sc), "--steps", "5"]) == 0
        err = capsys.readouterr().err
        assert ("QPs stopped at HPIPM's iteration limit" in err) == warned, err
