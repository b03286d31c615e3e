"""``rbk-sym fmu``: FMI 2.0 and 3.0 FMUs that FMPy validates and simulates like ``rbk-sym simulate``.

Model Exchange (FMPy's CVode) and Co-Simulation (the FMU's RK4) against ``simulate`` (CVODES)
over 60 s, directional derivatives against the CasADi Jacobians, bad values refused through
the FMI status; and a second importer, the FMU Manipulation Toolbox (its checker and the C
runtime of its container FMU, which loads ours through the FMI functions).
"""

from __future__ import annotations

import ctypes
import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from support import module_or_skip, sanitizer_runtimes, with_current

from rbk_sym.cli import main
from rbk_sym.io.vessel import load_vessel

pytestmark = [pytest.mark.needs_cc, pytest.mark.needs_fmpy]
# without FMPy the module skips (its collection fails under CI=true), as the marker does
fmpy = module_or_skip("fmpy")
validate_fmu = module_or_skip("fmpy.validation").validate_fmu
STATES = [f"eta.{n}" for n in ("x", "y", "z", "phi", "theta", "psi")] + [
    f"nu.{n}" for n in ("u", "v", "w", "p", "q", "r")
]


@pytest.fixture(scope="module", params=["2", "3"])
def otter_fmu(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The Otter's FMU, FMI 2.0 and 3.0."""
    out = tmp_path_factory.mktemp("fmu") / f"otter{request.param}.fmu"
    assert main(["fmu", "--vessel", "otter", "--fmi", request.param, "--out", str(out)]) == 0
    return out


def _fmi(path: Path) -> str:
    return fmpy.read_model_description(str(path)).fmiVersion[0]


@pytest.mark.parametrize(("name", "fmi"), [("example", "2"), ("remus100", "2"), ("remus100", "3")])
@pytest.mark.slow
def test_every_kind_of_input_validates(name: str, fmi: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    out = tmp_path / f"{name}.fmu"
    assert main(["fmu", "--vessel", name, "--fmi", fmi, "--out", str(out), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["model_identifier"] == f"rbk_{name}" and info["fmi"] == f"{fmi}.0"
    assert validate_fmu(str(out)) == []
    md = fmpy.read_model_description(str(out))
    assert md.fmiVersion == f"{fmi}.0"
    inputs = [v.name for v in md.modelVariables if v.causality == "input"]
    acts = load_vessel(name).actuators
    assert inputs == (list(acts.input_names) if acts else [f"tau.{n}" for n in "XYZKMN"])
    assert all(v.unit for v in md.modelVariables), "every variable has a unit"


@pytest.mark.slow
def test_the_otter_fmu_validates_and_is_deterministic(otter_fmu: Path, tmp_path: Path) -> None:
    assert validate_fmu(str(otter_fmu)) == []
    again = tmp_path / "again.fmu"
    assert main(["fmu", "--vessel", "otter", "--fmi", _fmi(otter_fmu), "--out", str(again)]) == 0
    assert again.read_bytes() == otter_fmu.read_bytes()


def test_the_archive_has_the_layout_of_its_fmi_version(otter_fmu: Path) -> None:
    """binaries/linux64 (2.0) or x86_64-linux (3.0); 3.0: time, derivatives by value reference."""
    import zipfile

    from rbk_sym.codegen.fmu import platform_dir

    fmi = _fmi(otter_fmu)
    assert platform_dir(fmi) == (fmpy.platform_tuple if fmi == "3" else fmpy.platform)
    names = zipfile.ZipFile(otter_fmu).namelist()
    assert f"binaries/{platform_dir(fmi)}/rbk_otter.so" in names
    assert "sources/rbk_otter_core.h" in names and f"sources/fmi{fmi}Functions.h" in names
    md = fmpy.read_model_description(str(otter_fmu))
    by_vr = {v.valueReference: v for v in md.modelVariables}
    ders = [v for v in md.modelVariables if v.name.startswith("der(")]
    assert [d.derivative.name for d in ders] == STATES
    if fmi == "3":
        assert "sources/buildDescription.xml" in names
        time = [v for v in md.modelVariables if v.causality == "independent"]
        assert [v.name for v in time] == ["time"] and by_vr[time[0].valueReference] is time[0]
        assert md.instantiationToken == md.guid


V_C, BETA_C, THRUST = 0.3, 1.0, [50.0, 30.0]
START = {"port.thrust": THRUST[0], "starboard.thrust": THRUST[1], "current.speed": V_C,
         "current.direction": BETA_C, "nu0.u": 0.5}  # fmt: skip


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> np.ndarray:
    """60 s of ``rbk-sym simulate`` (CVODES) with the FMU tests' inputs, current and start."""
    import contextlib
    import io

    f = with_current("otter", V_C, BETA_C, tmp_path_factory.mktemp("ref") / "otter.toml")
    argv = ["simulate", "--vessel", str(f), "--T", "60", "--attitude", "euler", "--json",
            "--nu0", "0.5", *["0"] * 5, "--u", *map(repr, THRUST)]  # fmt: skip
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(argv) == 0
    d = json.loads(out.getvalue())
    return np.r_[d["eta"], d["nu"]]


@pytest.mark.parametrize("fmi_type", ["CoSimulation", "ModelExchange"])
def test_60_s_of_the_fmu_equal_rbk_sym_simulate(fmi_type: str, otter_fmu: Path, reference: np.ndarray) -> None:  # fmt: skip
    ref, start = reference, START
    opts = ({"start_values": {**start, "rk4_step": 0.005}} if fmi_type == "CoSimulation" else
            {"start_values": start, "relative_tolerance": 1e-10, "solver": "CVode"})  # fmt: skip
    res = fmpy.simulate_fmu(str(otter_fmu), fmi_type=fmi_type, stop_time=60.0,
                            output_interval=0.5, output=[*STATES, "nu_dot.r"], **opts)  # fmt: skip
    got = np.array([res[n][-1] for n in STATES])
    assert res["time"][-1] == pytest.approx(60.0)
    assert np.abs(got[:3] - ref[:3]).max() < 1e-6, (got, ref)
    np.testing.assert_allclose(got[3:], ref[3:], rtol=0, atol=1e-7)
    assert np.linalg.norm(got[:2]) > 10  # it moved


def test_directional_derivatives_are_the_model_s_jacobians(otter_fmu: Path) -> None:
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Model
    from fmpy.fmi3 import FMU3Model

    md = read_model_description(str(otter_fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    d = extract(str(otter_fmu))
    fmi3 = md.fmiVersion == "3.0"
    fmu = (FMU3Model if fmi3 else FMU2Model)(
        guid=md.guid, unzipDirectory=d, modelIdentifier=md.modelExchange.modelIdentifier
    )
    fmu.instantiate()
    if not fmi3:
        fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    x = np.array([1.0, 2.0, 0.01, 0.02, -0.03, 0.5, 1.2, 0.1, 0.02, 0.01, -0.02, 0.05])
    fmu.setContinuousStates((ctypes.c_double * 12)(*x), 12)
    set_real = fmu.setFloat64 if fmi3 else fmu.setReal
    set_real([vr["port.thrust"], vr["starboard.thrust"]], [40.0, 60.0])
    v = load_vessel("otter")
    ss = v.model.state_space("SX", params=("current",), actuators=v.actuators)
    A, B = (np.asarray(M) for M in ss.jac(x, [40.0, 60.0], [0.0, 0.0]))
    ders = [vr[f"der({n})"] for n in STATES]
    for j, n in enumerate([*STATES, "port.thrust"]):
        col = np.asarray(fmu.getDirectionalDerivative(ders, [vr[n]], [1.0]))
        want = A[:, j] if j < 12 else B[:, 0]
        np.testing.assert_allclose(col, want, rtol=1e-12, atol=1e-12)
    fmu.terminate()
    fmu.freeInstance()


EXTREME = [
    {"nu.u": 1e200, "nu.q": 1e200},
    {"nu.r": 1e200, "nu.v": -1e160},
    {"eta.theta": np.pi / 2, "nu.q": 0.1},
]


@pytest.mark.parametrize("state", EXTREME, ids=["1e200 m/s", "1e200 rad/s", "theta 90 deg"])
def test_get_real_never_returns_a_non_finite_derivative(otter_fmu: Path, state: dict[str, float]) -> None:  # fmt: skip
    """fmi2GetReal / fmi3GetFloat64 of a derivative or nu_dot: a finite value, or fmi*Error as
    GetDerivatives reports; the states themselves are read back as set."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Model
    from fmpy.fmi3 import FMU3Model

    md = read_model_description(str(otter_fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmi3 = md.fmiVersion == "3.0"
    fmu = (FMU3Model if fmi3 else FMU2Model)(
        guid=md.guid, unzipDirectory=extract(str(otter_fmu)),
        modelIdentifier=md.modelExchange.modelIdentifier,
    )  # fmt: skip
    fmu.instantiate()
    if not fmi3:
        fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    x = np.zeros(12)
    for k, v in state.items():
        x[STATES.index(k)] = v
    fmu.setContinuousStates((ctypes.c_double * 12)(*x), 12)
    get = fmu.getFloat64 if fmi3 else fmu.getReal
    np.testing.assert_array_equal(get([vr[n] for n in STATES]), x)
    refused = 0
    names = [f"der({n})" for n in STATES] + [f"nu_dot.{n}" for n in "uvwpqr"]
    for name in names:
        try:
            value = get([vr[name]])[0]
        except Exception as e:  # FMPy raises on fmi*Error
            assert "status 3" in str(e)
            refused += 1
        else:
            assert np.isfinite(value), name
    if "nu.u" in state or "nu.r" in state:
        assert refused > 0  # the quadratic damping overflows
    fmu.freeInstance()


@pytest.mark.parametrize(("name", "value"), [("current.speed", -1.0), ("rk4_step", 0.0), ("eta0.x", float("nan"))])  # fmt: skip
def test_out_of_range_parameters_are_an_fmi_error_not_a_crash(name: str, value: float, otter_fmu: Path) -> None:  # fmt: skip
    with pytest.raises(Exception, match=r"fmi2SetReal|fmi3SetFloat64|failed with status 3"):
        fmpy.simulate_fmu(
            str(otter_fmu), fmi_type="CoSimulation", stop_time=1.0, start_values={name: value}
        )


def test_bad_arguments_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch) -> None:  # fmt: skip
    assert main(["fmu", "--vessel", "nosuch", "--out", str(tmp_path / "x.fmu")]) == 2
    assert "--vessel: nosuch" in capsys.readouterr().err
    (tmp_path / "adir").mkdir()
    assert main(["fmu", "--out", str(tmp_path / "adir")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("rbk-sym fmu: error: --out"), err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["adir"]
    # a missing folder is made only inside the working directory (/nonexistent/x.fmu is refused)
    assert main(["fmu", "--out", str(tmp_path / "new" / "x.fmu")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "new does not exist; rbk-sym makes missing directories only" in err[0]
    assert not (tmp_path / "new").exists()
    monkeypatch.chdir(tmp_path)
    assert main(["fmu", "--out", "new/x.fmu"]) == 0 and (tmp_path / "new" / "x.fmu").is_file()


def _toolbox(tool: str, *args: str, cwd: Path) -> str:
    """A command of the FMU Manipulation Toolbox (installed with the tests), its output."""
    exe = shutil.which(tool, path=str(Path(sys.executable).parent)) or shutil.which(tool)
    assert exe is not None, f"{tool}: not installed (pip install fmu-manipulation-toolbox)"
    r = subprocess.run([exe, *args], cwd=cwd, capture_output=True, text=True, check=False)
    assert r.returncode == 0, r.stdout + r.stderr
    return r.stdout + r.stderr


@pytest.mark.needs_fmpy(modules=("fmu_manipulation_toolbox",))
def test_a_second_importer_checks_and_runs_the_fmu(otter_fmu: Path, tmp_path: Path, reference: np.ndarray) -> None:  # fmt: skip
    """The FMU Manipulation Toolbox: its conformity and semantic checks, then a container FMU
    whose C runtime (not FMPy) instantiates ours, sets the parameters and steps it: FMPy only
    drives the container. Its trajectory is ours to 1e-6 m over 60 s."""
    fmi = _fmi(otter_fmu)
    shutil.copy(otter_fmu, tmp_path / "otter.fmu")
    out = _toolbox("fmutool", "-input", "otter.fmu", "-check", cwd=tmp_path)
    assert (
        f"compliant with FMI-{fmi}.0" in out and f"No semantic error against the FMI-{fmi}" in out
    )
    rows = ["rule;from_fmu;from_port;to_fmu;to_port", "FMU;otter.fmu;;;"]
    rows += [f"START;otter.fmu;{k};{v!r};" for k, v in {**START, "rk4_step": 0.005}.items()]
    (tmp_path / "container.csv").write_text("\n".join(rows) + "\n")
    _toolbox("fmucontainer", "-container", "container.csv:0.5", "-fmu-directory", ".", cwd=tmp_path)
    res = fmpy.simulate_fmu(str(tmp_path / "container.fmu"), fmi_type="CoSimulation",
                            stop_time=60.0, output=STATES,
                            start_values={k: START[k] for k in ("port.thrust", "starboard.thrust")})  # fmt: skip
    got = np.array([res[n][-1] for n in STATES])
    assert np.abs(got[:3] - reference[:3]).max() < 1e-6, (got, reference)
    np.testing.assert_allclose(got[3:], reference[3:], rtol=0, atol=1e-7)


_SANITIZED_RUN = """
import sys, fmpy
from fmpy.fmi2 import FMU2Model
from fmpy.fmi3 import FMU3Model
d = sys.argv[1]
for t in ("CoSimulation", "ModelExchange"):
    r = fmpy.simulate_fmu(d, fmi_type=t, stop_time=5.0, output=["eta.x"],
                          start_values={"port.thrust": 50.0, "current.speed": 0.3})
    assert r["eta.x"][-1] > 1.0
md = fmpy.read_model_description(d)
fmi3 = md.fmiVersion == "3.0"
fmu = (FMU3Model if fmi3 else FMU2Model)(guid=md.guid, unzipDirectory=d, modelIdentifier="rbk_otter")
fmu.instantiate()
if not fmi3:
    fmu.setupExperiment(startTime=0.0)
fmu.enterInitializationMode()
fmu.exitInitializationMode()
for call in (lambda: (fmu.getFloat64 if fmi3 else fmu.getReal)([9999]),
             lambda: (fmu.setFloat64 if fmi3 else fmu.setReal)([0], [1.0]),
             lambda: fmu.getDirectionalDerivative([12], [9999], [1.0])):
    try:
        call()
    except Exception:
        pass
    else:
        raise SystemExit("a bad value reference was accepted")
assert len(fmu.getDirectionalDerivative(list(range(12, 24)), [6], [1.0])) == 12
fmu.reset()
fmu.terminate()
fmu.freeInstance()
print("ok")
"""


@pytest.mark.slow
def test_the_fmu_runs_clean_under_address_and_undefined_sanitizers(otter_fmu: Path, tmp_path: Path) -> None:  # fmt: skip
    """Its sources rebuilt with -fsanitize=address,undefined, then simulated (both interfaces),
    refused bad value references and freed, in a Python with the sanitizer runtimes preloaded."""
    import os
    import zipfile

    from rbk_sym.cli.fmu import CFLAGS
    from rbk_sym.codegen.fmu import platform_dir

    cc = shutil.which("gcc") or "gcc"
    libs = sanitizer_runtimes()
    d = tmp_path / "fmu"
    zipfile.ZipFile(otter_fmu).extractall(d)
    src, fmi = d / "sources", _fmi(otter_fmu)
    flags = [f for f in CFLAGS if f != "-O2"]
    subprocess.run([cc, *flags, "-O1", "-g", "-fsanitize=address,undefined", "-fno-sanitize-recover=all",
                    f"-I{src}", str(src / "rbk_otter.c"), str(src / "rbk_otter_model.c"), "-o",
                    str(d / "binaries" / platform_dir(fmi) / "rbk_otter.so"), "-lm"], check=True)  # fmt: skip
    env = {**os.environ, "LD_PRELOAD": ":".join(libs), "ASAN_OPTIONS": "detect_leaks=0"}
    r = subprocess.run([sys.executable, "-c", _SANITIZED_RUN, str(d)], env=env,
                       capture_output=True, text=True, check=False)  # fmt: skip
    assert r.returncode == 0 and r.stdout.strip().endswith("ok"), r.stdout + r.stderr[-3000:]
    assert "runtime error" not in r.stderr and "AddressSanitizer" not in r.stderr, r.stderr[-3000:]
