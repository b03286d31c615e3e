"""``rbk-sym identify`` on a 10^6-row log: wall time and peak memory, and a 100k-column header;
``identify --log`` (the output-error fit) on a 10^5-sample sea-trial log.

The log is the default vessel driven by ``rbk-sym simulate --excite`` (multi-sine, 1 % noise,
10^6 samples at 0.01 s). Each identify run is a fresh process (its peak RSS is its own). The
baseline, run in this process, is numpy's ``np.loadtxt`` of the same file: reading the numbers
once, the least any CSV-based estimate must do.

The sea-trial log is the Otter's zig-zag 20/20 for 1000 s at 100 Hz (``simulate --manoeuvre``,
the default sensors), from a truth whose sway and yaw damping and added mass are 15-30 % off the
shipped file's, fitted whole, with a 100 s turning circle held out (``--validate``; it turns
from the start: the Otter is unstable on a straight course, so an open-loop run of one turns
away on the least error in its initial state); the fit starts from the shipped Otter. Its baseline, in this process: one
open-loop simulation of the log (the same compiled intervals, ``Intervals.simulate``), what
a single evaluation of the model over the log costs.

    python benchmarks/identify_bench.py [--rows N] [--oe-samples N]
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

RBK = [sys.executable, "-m", "rbk_sym"]


def _child(argv: list[str]) -> tuple[float, float, str]:
    """Wall time (s), peak RSS (MB) and stdout of one ``rbk-sym`` process."""
    t0 = time.perf_counter()
    r = subprocess.run(
        [
            sys.executable,
            "-c",
            "import resource, runpy, sys; sys.argv = ['rbk-sym'] + sys.argv[1:]\n"
            "try:\n    runpy.run_module('rbk_sym', run_name='__main__')\n"
            "finally:\n    print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, "
            "file=sys.stderr)",
            *argv,
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    wall = time.perf_counter() - t0
    if r.returncode not in (0, 2):
        sys.exit(f"rbk-sym {' '.join(argv)} failed:\n{r.stderr}")
    rss_kb = float(r.stderr.strip().splitlines()[-1])
    return wall, rss_kb / 1024, r.stdout


OE_KEYS = (
    "damping.linear_diagonal[1]",
    "damping.linear_diagonal[5]",
    "damping.quadratic_diagonal[5]",
    "added_mass.diagonal[1]",
    "added_mass.diagonal[5]",
)
OE_FACTORS = (0.8, 1.3, 0.75, 1.25, 0.85)


def _output_error(work: Path, samples: int) -> None:
    """The output-error fit of a ``samples``-long zig-zag log of a perturbed Otter."""
    from rbk_sym.identify.free_keys import free_keys, with_values
    from rbk_sym.io.vessel import load_vessel
    from rbk_sym.io.writer import vessel_file

    start = load_vessel("otter")
    fk = free_keys(start, list(OE_KEYS))
    truth = with_values(start, {k.path: k.value * f for k, f in zip(fk, OE_FACTORS, strict=True)})
    (work / "truth.toml").write_text(vessel_file(truth))
    T = (samples - 1) * 0.01
    print(f"writing a {samples}-sample zig-zag log (simulate --manoeuvre) ...", file=sys.stderr)
    subprocess.run(
        [*RBK, "simulate", "--vessel", str(work / "truth.toml"), "--dofs", "3dof",
         "--manoeuvre", "zigzag", "--angle", "20", "--T", repr(T), "--sensors", "default",
         "--out", str(work / "trial")],
        check=True, capture_output=True,
    )  # fmt: skip
    subprocess.run(
        [*RBK, "simulate", "--vessel", str(work / "truth.toml"), "--dofs", "3dof",
         "--manoeuvre", "turning", "--angle", "20", "--T", "100", "--approach", "0",
         "--sensors", "default", "--seed", "1", "--out", str(work / "held")],
        check=True, capture_output=True,
    )  # fmt: skip
    wall, rss, out = _child(["identify", "--vessel", "otter", "--log", str(work / "trial/log.csv"),
                             "--validate", str(work / "held/log.csv"), "--free",
                             ",".join(OE_KEYS), "--json"])  # fmt: skip
    d = json.loads(out)
    err = max(abs(d["estimates"][k.key] / (k.value * f) - 1)
              for k, f in zip(fk, OE_FACTORS, strict=True))  # fmt: skip
    v = d["validation"]
    print(f"identify --log, {d['samples']} samples fitted ({samples} in the log), "
          f"{os.cpu_count()} cores, "
          f"{len(OE_KEYS)} keys: {wall:.1f} s wall, {rss:.0f} MB peak RSS, "
          f"{d['iterations']} iterations; largest error {err:.2%}; held-out position rms "
          f"{v['start']['position_rms_m']:.3g} m (start) -> {v['fitted']['position_rms_m']:.3g} m")  # fmt: skip
    base = _one_simulation(start, work / "trial/log.csv")
    print(f"baseline one open-loop simulation of the log: {base:.2f} s; fit / simulation = "
          f"{wall / base:.0f}")  # fmt: skip


def _one_simulation(start, log: Path) -> float:  # type: ignore[no-untyped-def]
    """Seconds of one run of the fit's compiled intervals through the whole log."""
    from rbk_sym.identify.free_keys import free_keys
    from rbk_sym.identify.output_error.model import oe_model
    from rbk_sym.identify.output_error.shooting import Intervals
    from rbk_sym.io.trial_log import default_sensors, read_trial_log

    sensors = default_sensors(start)
    model = oe_model(start, free_keys(start, list(OE_KEYS)), sensors, "3dof")
    lg = read_trial_log(log, sensors, model.input_names, model.state_names)
    iv = Intervals(model, 100, 0.01, lg.u)
    t0 = time.perf_counter()
    iv.simulate(np.zeros(model.nx), model.q0)
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rows", type=int, default=1_000_000)
    ap.add_argument("--oe-samples", type=int, default=100_000)
    args = ap.parse_args()
    work = Path(tempfile.mkdtemp(prefix="rbk-identify-bench-"))
    try:
        log = work / "log.csv"
        T = (args.rows - 1) * 0.01
        print(f"writing a {args.rows}-row log (simulate --excite) ...", file=sys.stderr)
        subprocess.run(
            [*RBK, "simulate", "--excite", "--T", repr(T), "--dt", "0.01", "--noise", "0.01",
             "--log", str(log)],
            check=True, capture_output=True,
        )  # fmt: skip
        t0 = time.perf_counter()
        np.loadtxt(log, delimiter=",", skiprows=1)
        base = time.perf_counter() - t0

        wall, rss, out = _child(["identify", "--data", str(log), "--json"])
        d = json.loads(out)
        print(f"identify, {args.rows} rows ({log.stat().st_size / 1e6:.0f} MB CSV): "
              f"{wall:.2f} s wall, {rss:.0f} MB peak RSS (m = {d['mass']:.6g} kg, true 1000; "
              f"noise_bias {d['noise_bias']:.3f})")  # fmt: skip
        print(f"baseline np.loadtxt of the same file: {base:.2f} s; "
              f"identify / loadtxt = {wall / base:.2f}")  # fmt: skip

        _output_error(work, args.oe_samples)

        wide = work / "wide.csv"
        cols = ["t", "u", "v", "w", "p", "q", "r", "X", "Y", "Z", "K", "M", "N"]
        wide.write_text(",".join(cols + [f"c{i}" for i in range(100_000)]) + "\n")
        wall, rss, _ = _child(["identify", "--data", str(wide)])
        print(f"identify, a header of 100,013 columns: refused in {wall:.2f} s, {rss:.0f} MB")
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
