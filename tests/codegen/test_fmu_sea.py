"""An FMU of a vessel at sea: the vessel file's ``[waves]`` and ``[wind]`` in its C.

MSS's supply vessel (with hydrostatic restoring added: its file is 3-DOF, an FMU 6-DOF) in
JONSWAP waves with NORSOK gusts: FMPy validates it (FMI 2.0 and 3.0);
60 s of Co-Simulation (its RK4) and of Model Exchange (FMPy's CVode) equal ``rbk-sym simulate``
(CVODES on the CasADi model of :mod:`rbk_sym.marine.sea`) to 1e-6 m; its loads and elevation
outputs equal that model's at the final time and state; the sea state and wind are parameters
(Hs = 0 and no wind is calm water); directional derivatives are declared not provided.
"""

from __future__ import annotations

import contextlib
import ctypes
import io
import json
import zipfile
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from support import module_or_skip, sanitizer_runtimes, supply_at_sea

from rbk_sym.cli import main
from rbk_sym.io.vessel import load_vessel

pytestmark = [pytest.mark.needs_cc, pytest.mark.needs_fmpy]
# without FMPy the module skips (its collection fails under CI=true), as the marker does
fmpy = module_or_skip("fmpy")
validate_fmu = module_or_skip("fmpy.validation").validate_fmu
STATES = [f"eta.{n}" for n in ("x", "y", "z", "phi", "theta", "psi")] + [
    f"nu.{n}" for n in ("u", "v", "w", "p", "q", "r")
]
#: The file is 3-DOF: hydrostatics so heave, roll and pitch stay bounded in the 6-DOF FMU
RESTORING = """
[restoring]
kind = "surface"
displaced_volume = 5853.658536585366   # m^3, m / rho
waterplane_area = 1166.0               # m^2, L B Cw = 76.2 x 18 x 0.85
GM_T = 2.0                             # m
GM_L = 100.0                           # m
r_bf = [0.0, 0.0]                      # m, centre of flotation
rho = 1025.0
"""
#: The main propellers at 60 RPM, the tunnels still
N_RPM = [0.0, 0.0, 0.0, 0.0, 60.0, 60.0]


@pytest.fixture(scope="module")
def vessel_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return supply_at_sea(tmp_path_factory.mktemp("sea") / "supply_sea.toml", RESTORING)


@pytest.fixture(scope="module", params=["2", "3"])
def sea_fmu(request: pytest.FixtureRequest, vessel_file: Path) -> Path:
    out = vessel_file.parent / f"supply_sea{request.param}.fmu"
    if not out.exists():
        argv = ["fmu", "--vessel", str(vessel_file), "--fmi", request.param, "--out", str(out)]
        assert main(argv) == 0
    return out


def _inputs(path: Path) -> dict[str, float]:
    md = fmpy.read_model_description(str(path))
    names = [v.name for v in md.modelVariables if v.causality == "input"]
    return dict(zip(names, N_RPM, strict=True))


@pytest.fixture(scope="module")
def reference(vessel_file: Path) -> np.ndarray:
    """60 s of ``rbk-sym simulate`` (CVODES) from rest with the same commands."""
    argv = ["simulate", "--vessel", str(vessel_file), "--T", "60", "--attitude", "euler",
            "--json", "--nu0", *["0"] * 6, "--u", *map(repr, N_RPM)]  # fmt: skip
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(argv) == 0
    d = json.loads(out.getvalue())
    return np.r_[d["eta"], d["nu"]]


def test_the_sea_fmu_validates_and_declares_its_sea(sea_fmu: Path) -> None:
    assert validate_fmu(str(sea_fmu)) == []
    md = fmpy.read_model_description(str(sea_fmu))
    by_name = {v.name: v for v in md.modelVariables}
    for name, start in (("waves.Hs", 2.5), ("waves.direction", np.radians(150.0)),
                        ("wind.speed", 10.0), ("wind.direction", np.radians(200.0))):  # fmt: skip
        assert by_name[name].causality == "parameter"
        assert float(by_name[name].start) == pytest.approx(start, rel=1e-15)
    for name in ("tau_wave1.X", "tau_drift.N", "tau_wind.Y", "zeta"):
        assert by_name[name].causality == "output" and by_name[name].unit
    flags = [md.modelExchange, md.coSimulation]
    assert all(not (f.providesDirectionalDerivative or False) for f in flags)
    names = zipfile.ZipFile(sea_fmu).namelist()
    assert {"sources/rbk_supply_sea.c", "sources/rbk_supply_sea.h"} <= set(names)


@pytest.mark.parametrize("fmi_type", ["CoSimulation", "ModelExchange"])
def test_60_s_at_sea_equal_rbk_sym_simulate(fmi_type: str, sea_fmu: Path, reference: np.ndarray) -> None:  # fmt: skip
    start = _inputs(sea_fmu)
    opts = ({"start_values": {**start, "rk4_step": 0.005}} if fmi_type == "CoSimulation" else
            {"start_values": start, "relative_tolerance": 1e-10, "solver": "CVode"})  # fmt: skip
    res = fmpy.simulate_fmu(str(sea_fmu), fmi_type=fmi_type, stop_time=60.0, output_interval=0.5,
                            output=[*STATES, "zeta", "tau_wave1.X", "tau_drift.Y", "tau_wind.N"],
                            **opts)  # fmt: skip
    got = np.array([res[n][-1] for n in STATES])
    assert res["time"][-1] == pytest.approx(60.0)
    assert np.abs(got[:3] - reference[:3]).max() < 1e-6, (got, reference)
    np.testing.assert_allclose(got[3:], reference[3:], rtol=0, atol=1e-6)  # rad, m/s, rad/s
    assert np.linalg.norm(got[:2]) > 1.0 and np.std(res["zeta"]) > 0.2  # it moved, in waves
    assert np.std(res["tau_wave1.X"]) > 1e3 and np.abs(res["tau_wind.N"]).min() > 0


def test_the_load_outputs_equal_the_model_s(sea_fmu: Path, vessel_file: Path) -> None:
    """At t = 37.5 s and a state set by Model Exchange: every load output and zeta."""
    from fmpy import extract
    from fmpy.fmi2 import FMU2Model
    from fmpy.fmi3 import FMU3Model

    from rbk_sym.marine.sea import environment_loads

    vessel = load_vessel(str(vessel_file))
    md = fmpy.read_model_description(str(sea_fmu))
    fmi3 = md.fmiVersion == "3.0"
    d = extract(str(sea_fmu))
    cls = FMU3Model if fmi3 else FMU2Model
    fmu = cls(guid=md.guid, unzipDirectory=d, modelIdentifier=md.modelExchange.modelIdentifier)
    fmu.instantiate()
    if not fmi3:
        fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    x = np.array([3.0, -2.0, 0.0, 0.01, -0.02, 0.7, 1.5, -0.4, 0.0, 0.0, 0.0, 0.03])
    fmu.setTime(37.5)
    fmu.setContinuousStates((ctypes.c_double * 12)(*x), 12)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    names = [f"{p}.{n}" for p in ("tau_wave1", "tau_drift", "tau_wind") for n in "XYZKMN"] + [
        "zeta"
    ]
    get = fmu.getFloat64 if fmi3 else fmu.getReal
    got = np.array(get([vr[n] for n in names]))
    fmu.terminate()
    fmu.freeInstance()
    names6 = ("x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r")
    w1, dr, wi, z = environment_loads(names6, 37.5, ca.DM(x), vessel.sea, vessel.wind)
    want = np.concatenate([np.asarray(ca.DM(a)).ravel() for a in (w1, dr, wi, z)])
    scale = np.maximum(np.abs(want), 1.0)
    np.testing.assert_array_less(np.abs(got - want) / scale, 1e-9)


def test_the_sea_state_and_wind_are_parameters(sea_fmu: Path) -> None:
    """Hs = 0 and no wind (its gusts scale with it): the vessel at rest stays at rest; a higher
    sea from another heading and a stronger wind move it."""
    calm = {**dict.fromkeys(_inputs(sea_fmu), 0.0), "waves.Hs": 0.0, "wind.speed": 0.0}
    res = fmpy.simulate_fmu(str(sea_fmu), fmi_type="CoSimulation", stop_time=20.0,
                            output=["eta.x", "eta.y", "zeta", "tau_wind.Y"], start_values=calm)  # fmt: skip
    assert np.abs(res["zeta"]).max() == 0 and np.abs(res["tau_wind.Y"]).max() == 0
    assert np.abs(res["eta.x"]).max() == 0 and np.abs(res["eta.y"]).max() == 0
    rough = {**calm, "waves.Hs": 4.0, "waves.direction": 1.0, "wind.speed": 20.0}
    res2 = fmpy.simulate_fmu(str(sea_fmu), fmi_type="CoSimulation", stop_time=20.0,
                             output=["eta.y", "zeta"], start_values=rough)  # fmt: skip
    assert np.std(res2["zeta"]) > 0.5 and np.abs(res2["eta.y"]).max() > 0.01


# a direction beyond the contract's angle (1e6 rad): the C would refuse it and give no loads
@pytest.mark.parametrize(("name", "value"), [("waves.Hs", -1.0), ("wind.speed", 100.0), ("waves.direction", float("nan")),
                                             ("waves.direction", 2e6), ("wind.direction", -2e6)])  # fmt: skip
def test_out_of_range_sea_parameters_are_an_fmi_error(name: str, value: float, sea_fmu: Path) -> None:  # fmt: skip
    with pytest.raises(Exception, match=r"fmi2SetReal|fmi3SetFloat64|failed with status 3"):
        fmpy.simulate_fmu(str(sea_fmu), fmi_type="CoSimulation", stop_time=1.0,
                          start_values={name: value})  # fmt: skip


_SANITIZED_RUN = """
import sys, fmpy
from fmpy.fmi2 import FMU2Model
from fmpy.fmi3 import FMU3Model
d = sys.argv[1]
for t in ("CoSimulation", "ModelExchange"):
    r = fmpy.simulate_fmu(d, fmi_type=t, stop_time=5.0, output=["zeta", "tau_wind.N"],
                          start_values={"waves.Hs": 3.0, "wind.speed": 15.0})
    assert max(abs(r["zeta"])) > 0 and min(abs(r["tau_wind.N"])) > 0
md = fmpy.read_model_description(d)
fmi3 = md.fmiVersion == "3.0"
fmu = (FMU3Model if fmi3 else FMU2Model)(guid=md.guid, unzipDirectory=d,
                                         modelIdentifier="rbk_supply_sea")
fmu.instantiate()
if not fmi3:
    fmu.setupExperiment(startTime=0.0)
fmu.enterInitializationMode()
fmu.exitInitializationMode()
vr = {v.name: v.valueReference for v in md.modelVariables}
for t in (float("nan"), 1e300, -1e300):
    fmu.setTime(t)
    (fmu.getFloat64 if fmi3 else fmu.getReal)([vr["zeta"], vr["tau_wind.X"], vr["tau_drift.N"]])
try:
    fmu.getDirectionalDerivative([12], [0], [1.0])
except Exception:
    pass
else:
    raise SystemExit("directional derivatives were given")
fmu.terminate()
fmu.freeInstance()
print("ok")
"""


@pytest.mark.slow
def test_the_sea_fmu_runs_clean_under_address_and_undefined_sanitizers(sea_fmu: Path, tmp_path: Path) -> None:  # fmt: skip
    """Its sources (the sea's C among them) rebuilt with -fsanitize=address,undefined, then
    simulated, asked for its loads at NaN and 1e300 s and for a derivative it does not give."""
    import os
    import shutil
    import subprocess
    import sys

    from rbk_sym.cli.fmu import CFLAGS
    from rbk_sym.codegen.fmu import platform_dir

    cc = shutil.which("gcc") or "gcc"
    libs = sanitizer_runtimes()
    d = tmp_path / "fmu"
    zipfile.ZipFile(sea_fmu).extractall(d)
    src = d / "sources"
    fmi = fmpy.read_model_description(str(sea_fmu)).fmiVersion[0]
    flags = [f for f in CFLAGS if f != "-O2"]
    subprocess.run([cc, *flags, "-O1", "-g", "-fsanitize=address,undefined",
                    "-fno-sanitize-recover=all", f"-I{src}", *map(str, sorted(src.glob("*.c"))),
                    "-o", str(d / "binaries" / platform_dir(fmi) / "rbk_supply_sea.so"), "-lm"],
                   check=True)  # fmt: skip
    env = {**os.environ, "LD_PRELOAD": ":".join(libs), "ASAN_OPTIONS": "detect_leaks=0"}
    r = subprocess.run([sys.executable, "-c", _SANITIZED_RUN, str(d)], env=env,
                       capture_output=True, text=True, check=False)  # fmt: skip
    assert r.returncode == 0 and r.stdout.strip().endswith("ok"), r.stdout + r.stderr[-3000:]
    assert "runtime error" not in r.stderr and "AddressSanitizer" not in r.stderr, r.stderr[-3000:]
