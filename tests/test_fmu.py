"""``rbk-sym fmu``: an FMI 2.0 FMU that FMPy validates and simulates like ``rbk-sym simulate``.

Model Exchange (FMPy's CVode) and Co-Simulation (the FMU's RK4) against ``simulate`` (CVODES)
over 60 s, directional derivatives against the CasADi Jacobians, and bad values refused
through the FMI status.
"""

from __future__ import annotations

import ctypes
import json
import shutil
from pathlib import Path

import numpy as np
import pytest
from conftest import with_current

from rbk_sym.cli import main
from rbk_sym.io.vessel import load_vessel

fmpy = pytest.importorskip("fmpy")
from fmpy.validation import validate_fmu  # noqa: E402

pytestmark = pytest.mark.skipif(shutil.which("gcc") is None and shutil.which("cc") is None,
                                reason="no C compiler")  # fmt: skip
STATES = [f"eta.{n}" for n in ("x", "y", "z", "phi", "theta", "psi")] + [
    f"nu.{n}" for n in ("u", "v", "w", "p", "q", "r")
]


@pytest.fixture(scope="module")
def otter_fmu(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("fmu") / "otter.fmu"
    assert main(["fmu", "--vessel", "otter", "--out", str(out)]) == 0
    return out


@pytest.mark.parametrize("name", ["example", "remus100"])
def test_every_kind_of_input_validates(name: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    out = tmp_path / f"{name}.fmu"
    assert main(["fmu", "--vessel", name, "--out", str(out), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["model_identifier"] == f"rbk_{name}"
    assert validate_fmu(str(out)) == []
    md = fmpy.read_model_description(str(out))
    inputs = [v.name for v in md.modelVariables if v.causality == "input"]
    acts = load_vessel(name).actuators
    assert inputs == (list(acts.input_names) if acts else [f"tau.{n}" for n in "XYZKMN"])
    assert all(v.unit for v in md.modelVariables), "every variable has a unit"


def test_the_otter_fmu_validates_and_is_deterministic(otter_fmu: Path, tmp_path: Path) -> None:
    assert validate_fmu(str(otter_fmu)) == []
    again = tmp_path / "again.fmu"
    assert main(["fmu", "--vessel", "otter", "--out", str(again)]) == 0
    assert again.read_bytes() == otter_fmu.read_bytes()


def _simulate_reference(tmp_path: Path, capsys: pytest.CaptureFixture[str], V: float, beta: float, u: list[float]) -> np.ndarray:  # fmt: skip
    f = with_current("otter", V, beta, tmp_path / "otter_current.toml")
    argv = ["simulate", "--vessel", str(f), "--T", "60", "--attitude", "euler", "--json",
            "--nu0", "0.5", *["0"] * 5, "--u", *map(repr, u)]  # fmt: skip
    assert main(argv) == 0
    d = json.loads(capsys.readouterr().out)
    return np.r_[d["eta"], d["nu"]]


@pytest.mark.parametrize("fmi_type", ["CoSimulation", "ModelExchange"])
def test_60_s_of_the_fmu_equal_rbk_sym_simulate(fmi_type: str, otter_fmu: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    V, beta, u = 0.3, 1.0, [50.0, 30.0]
    ref = _simulate_reference(tmp_path, capsys, V, beta, u)
    start = {"port.thrust": u[0], "starboard.thrust": u[1], "current.speed": V,
             "current.direction": beta, "nu0.u": 0.5}  # fmt: skip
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

    md = read_model_description(str(otter_fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    d = extract(str(otter_fmu))
    fmu = FMU2Model(
        guid=md.guid, unzipDirectory=d, modelIdentifier=md.modelExchange.modelIdentifier
    )
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    x = np.array([1.0, 2.0, 0.01, 0.02, -0.03, 0.5, 1.2, 0.1, 0.02, 0.01, -0.02, 0.05])
    fmu.setContinuousStates((ctypes.c_double * 12)(*x), 12)
    fmu.setReal([vr["port.thrust"], vr["starboard.thrust"]], [40.0, 60.0])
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


@pytest.mark.parametrize(("name", "value"), [("current.speed", -1.0), ("rk4_step", 0.0), ("eta0.x", float("nan"))])  # fmt: skip
def test_out_of_range_parameters_are_an_fmi_error_not_a_crash(name: str, value: float, otter_fmu: Path) -> None:  # fmt: skip
    with pytest.raises(Exception, match=r"fmi2SetReal|failed with status 3"):
        fmpy.simulate_fmu(
            str(otter_fmu), fmi_type="CoSimulation", stop_time=1.0, start_values={name: value}
        )


def test_bad_arguments_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["fmu", "--vessel", "nosuch", "--out", str(tmp_path / "x.fmu")]) == 2
    assert "--vessel: nosuch" in capsys.readouterr().err
    (tmp_path / "adir").mkdir()
    assert main(["fmu", "--out", str(tmp_path / "adir")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("rbk-sym fmu: error: --out"), err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["adir"]
    assert main(["fmu", "--out", str(tmp_path / "new" / "x.fmu")]) == 0  # its folder is made
