"""``rbk-sym identify`` on a 10^6-row log: wall time and peak memory, and a 100k-column header.

The log is the default vessel driven by ``rbk-sym simulate --excite`` (multi-sine, 1 % noise,
10^6 samples at 0.01 s). Each identify run is a fresh process (its peak RSS is its own). The
baseline, run in this process, is numpy's ``np.loadtxt`` of the same file: reading the numbers
once, the least any CSV-based estimate must do.

    python benchmarks/identify_bench.py [--rows N]
"""

from __future__ import annotations

import argparse
import json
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


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rows", type=int, default=1_000_000)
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

        wide = work / "wide.csv"
        cols = ["t", "u", "v", "w", "p", "q", "r", "X", "Y", "Z", "K", "M", "N"]
        wide.write_text(",".join(cols + [f"c{i}" for i in range(100_000)]) + "\n")
        wall, rss, _ = _child(["identify", "--data", str(wide)])
        print(f"identify, a header of 100,013 columns: refused in {wall:.2f} s, {rss:.0f} MB")
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
