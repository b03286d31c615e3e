"""Thrust allocation per call: the emitted C (gcc -O2), Python's, and an LP solver's, one run.

    python benchmarks/alloc_bench.py [--vessels osv,supply]

For each vessel, on the seeded demands of the C ``bench`` (``rbk-sym alloc-c``: 240 cold
starts, each thruster failed in turn, and 600 steps from the last with a failure halfway):

- ``c``: the bench's JSON (``median_us``, ``max_us`` of the steps, the same under ``cold``,
  ``max_diff_python``);
- ``python``: :meth:`rbk_sym.marine.allocation.Allocator.allocate` on the same demands;
- ``lp``: HiGHS (``scipy.optimize.linprog``) on the least weighted L1 residual of the cold
  demands over the same polygon model (one LP a lobe combination, as the allocation solves
  one QP each): what an LP-based allocator would pay a call.

Prints one JSON object, with the ratios of Python's and the LP's median to the C's.
"""

from __future__ import annotations

import argparse
import itertools
import json
import shutil
import subprocess
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

from rbk_sym.codegen.alloc_c import BENCH_COLD, alloc_files, bench_demands, python_results
from rbk_sym.io.vessel import load_vessel
from rbk_sym.marine.allocation import Allocation, Allocator
from rbk_sym.marine.allocation_problem import Problem


def _c(A: Allocator, name: str) -> dict:
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        for rel, text in alloc_files(A, name, name, "benchmarks/alloc_bench.py").items():
            (tmp / rel).parent.mkdir(parents=True, exist_ok=True)
            (tmp / rel).write_text(text)
        exe = tmp / "bench"
        subprocess.run([shutil.which("gcc") or "cc", "-std=c99", "-O2", f"-I{tmp}/include",
                        str(tmp / "examples/bench.c"), str(tmp / f"src/{name}_alloc.c"), "-o",
                        str(exe), "-lm"], check=True)  # fmt: skip
        return json.loads(subprocess.run([str(exe)], capture_output=True, text=True,
                                         check=True).stdout)  # fmt: skip


def _python(A: Allocator) -> dict:
    times: list[float] = []

    def timed(*args: Any, **kw: Any) -> Allocation:
        t0 = time.perf_counter()
        r = A.allocate(*args, **kw)
        times.append(time.perf_counter() - t0)
        return r

    python_results(A, timed)
    tc, ts = times[:BENCH_COLD], times[BENCH_COLD:]
    return {"median_us": 1e6 * float(np.median(ts)), "max_us": 1e6 * max(ts),
            "cold": {"median_us": 1e6 * float(np.median(tc)), "max_us": 1e6 * max(tc)}}  # fmt: skip


def _lp(A: Allocator) -> dict:
    """HiGHS on min sum |W s| (s = tau - T x) over each lobe combination's polygons."""
    from scipy.optimize import linprog

    cold, _ = bench_demands(A)
    L = A.layout
    times = []
    for tau, f in cold:
        dead = A.failed_mask((L.names[f],) if f >= 0 else ())
        P = Problem(L, A._w, tau, dead, None, None)
        t0 = time.perf_counter()
        for combo in itertools.product(*P.lobes):
            C, d, _ = P.constraints(combo)
            nx, m = C.shape[1], tau.size
            W = L.weight
            # variables [x, e]: -e <= W (tau - T x) <= e, minimize sum e
            A_ub = np.block([[C, np.zeros((len(C), m))],
                             [-W[:, None] * P.T, -np.eye(m)], [W[:, None] * P.T, -np.eye(m)]])  # fmt: skip
            b_ub = np.r_[d, -W * tau, W * tau]
            linprog(np.r_[np.zeros(nx), np.ones(m)], A_ub=A_ub, b_ub=b_ub,
                    bounds=[(None, None)] * (nx + m), method="highs")  # fmt: skip
        times.append(time.perf_counter() - t0)
    return {"cold": {"median_us": 1e6 * float(np.median(times)), "max_us": 1e6 * max(times)}}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--vessels", default="osv,supply")
    out = {}
    for name in ap.parse_args().vessels.split(","):
        A = Allocator(load_vessel(name).actuators)
        c, py, lp = _c(A, name), _python(A), _lp(A)
        out[name] = {
            "c": c, "python": py, "lp": lp,
            "python_over_c": py["median_us"] / c["median_us"],
            "lp_over_c_cold": lp["cold"]["median_us"] / c["cold"]["median_us"],
        }  # fmt: skip
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
