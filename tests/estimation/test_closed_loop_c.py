"""``closed_loop.c`` on estimates: plant, sensors, the EKF in C and the controller in C.

``rbk-sym mpc-c --vessel otter --scenario gnss_dropout`` writes the example with its sensors
(their noise drawn in C, seeded) and the EKF. With exact sensors (no noise, no bias, no input
noise: nothing random) it equals Python's closed loop on the EKF at every step, states and
estimates, to 1e-9 of their scale: the same sample times, dropouts, lever arm, updates and
controller. With the shipped noise it rides out the outage as Python's does (under 3 m), runs
the same twice (seeded) and is clean under ASan and UBSan. Compiled with the strict flags.
"""

from __future__ import annotations

import json
import re
import subprocess
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from support import ROOT

from rbk_sym.cli import main
from rbk_sym.io.vessel import load_vessel
from rbk_sym.mpc.closed_loop import run_scenario
from rbk_sym.mpc.scenario import parse_scenario

pytestmark = pytest.mark.needs_cc
CASADI = Path(ca.__file__).parent
STRICT = ["-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Werror"]
GNSS_DROPOUT = (ROOT / "rbk_sym" / "scenarios" / "gnss_dropout.toml").read_text()


def _build(scenario: str, out: Path, *flags: str) -> Path:
    assert main(["mpc-c", "--vessel", "otter", "--scenario", scenario, "--out", str(out)]) == 0
    srcs = sorted(str(p) for p in out.glob("*.c"))
    cmd = ["gcc", *STRICT, *flags, f"-I{out}", f"-I{CASADI / 'include'}", *srcs, "-o",
           str(out / "closed_loop"), f"-L{CASADI}", "-lhpipm", "-lblasfeo", f"-Wl,-rpath,{CASADI}",
           "-lm"]  # fmt: skip
    r = subprocess.run(cmd, capture_output=True, text=True, check=False)
    assert r.returncode == 0, r.stderr
    return out / "closed_loop"


def _run(exe: Path, *args: str) -> dict:  # type: ignore[type-arg]
    r = subprocess.run([str(exe), *args], capture_output=True, text=True, timeout=300, check=False)
    assert r.returncode == 0 and "runtime error" not in r.stderr, r.stderr
    return json.loads(r.stdout)


@pytest.mark.slow
def test_with_exact_sensors_it_equals_python_at_every_step(tmp_path: Path) -> None:
    text = re.sub(r"noise_std = [0-9.e-]+", "noise_std = 0.0", GNSS_DROPOUT)
    text = text.replace("input_noise = 0.01", "input_noise = 0.0").replace(
        "steps = 1500", "steps = 1000"
    )
    text = text.replace("bias_std = 0.01", "bias_std = 0.0").replace(
        "bias_walk = 0.0001", "bias_walk = 0.0"
    )
    f = tmp_path / "exact.toml"
    f.write_text(text)
    c = _run(_build(str(f), tmp_path / "c", "-O2"), "--trajectory")
    py = run_scenario(load_vessel("otter"), parse_scenario(text))
    assert py.X_hat is not None and py.t[-1] > 90.0  # through the outage (60 to 90 s)
    scale = np.abs(py.X).max(axis=0) + 1.0
    assert np.abs((np.array(c["X"]) - py.X) / scale).max() < 1e-9
    assert np.abs((np.array(c["X_hat"]) - py.X_hat) / scale).max() < 1e-9
    e, pe = c["estimator"], py.figures()["estimator"]
    assert e["samples_rejected"] == pe["samples_rejected"] == {"gnss": 0, "compass": 0, "gyro": 0}


def test_on_the_shipped_noise_it_rides_out_the_outage(tmp_path: Path) -> None:
    exe = _build("gnss_dropout", tmp_path / "c", "-O2")
    a, b = _run(exe), _run(exe)
    assert a == {**b, "step_us": a["step_us"], "split_us": a["split_us"]}  # seeded: the same run
    e = a["estimator"]
    assert e["position_error_max_m"] < 3.0 and e["heading_error_max_deg"] < 3.0, e
    assert a["status_counts"] == {"SUCCESS": 1500}
    fs = a["final_state"]
    assert abs(fs["psi"] - np.pi / 2) < np.radians(3.0) and abs(fs["u"] - 1.5) < 0.05


@pytest.mark.slow
def test_it_is_clean_under_sanitizers(tmp_path: Path) -> None:
    exe = _build("gnss_dropout", tmp_path / "c", "-O1", "-g", "-fsanitize=address,undefined",
                 "-fno-sanitize-recover=all")  # fmt: skip
    d = _run(exe, "400", "--trajectory")
    assert len(d["X_hat"]) == 401 and np.all(np.isfinite(d["X_hat"]))
