"""DNV-ST-0111 level 3: the compiled closed loop's speed, and a sweep on 1 and on 2 Dask workers.

    python benchmarks/dp_level3_bench.py [--vessel osv --scenario dp_osv]

- ``loop``: one 3-hour case (beam weather at 10 m/s, intact) in this process, on one core:
  the wall time and ``real_time_factor``, simulated time over wall time (the goal: >= 500);
- ``sweep``: 8 headings x 4 winds x (intact, the first thruster lost) = 64 cases of 3 hours
  on a local Dask cluster of 1 worker, then of 2 (the clusters started, and their workers
  having imported rbk-sym, before the clock: a fixed cost of a second or two however long the
  sweep), and ``ratio_2_to_1``, the two-worker sweep's time over the one-worker's (the goal:
  <= 0.6).

Prints one JSON object.
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

from rbk_sym.cli.dp_level3 import local_client
from rbk_sym.cli.dp_sweep import Sweep, run_sweep
from rbk_sym.codegen.dp3_c import Dp3Library, dp3_sources
from rbk_sym.io.vessel import load_vessel
from rbk_sym.marine.allocation import Allocator
from rbk_sym.marine.dp_level3 import Level3Case, Level3Setup
from rbk_sym.mpc.scenario import load_scenario

DURATION = 3 * 3600.0


def _warm() -> None:
    import rbk_sym.codegen.dp3_c  # noqa: F401


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--vessel", default="osv")
    p.add_argument("--scenario", default="dp_osv")
    a = p.parse_args()
    v = load_vessel(a.vessel)
    sea, wind = load_scenario(a.scenario).weather(v)
    A = Allocator(v.actuators)  # type: ignore[arg-type]
    setup = Level3Setup(vessel=v, wind=wind, hydro=sea.hydro, allocator=A, duration=DURATION)
    sources = dp3_sources(setup, "benchmarks/dp_level3_bench.py")
    out: dict = {"vessel": v.name, "duration_s": DURATION}
    with tempfile.TemporaryDirectory() as d:
        lib = Dp3Library(sources, Path(d) / "build")
        inputs = setup.inputs(Level3Case(90.0, 10.0))
        t0 = time.perf_counter()
        _, pos, _, reached = lib.run(inputs, DURATION, 1e9, 1e9)  # no early stop
        wall = time.perf_counter() - t0
        out["loop"] = {
            "wall_s": wall,
            "simulated_s": reached,
            "real_time_factor": reached / wall,
            "max_position_m": pos,
        }
        sweep = Sweep(
            headings=tuple(45.0 * k for k in range(8)),
            failures=((), (A.layout.names[0],)),
            winds=(6.0, 9.0, 12.0, 15.0),
            tolerance=0.25,
            duration=DURATION,
            footprint_m=5.0,
            footprint_deg=3.0,
        )
        times = {}
        for n in (1, 2):
            with local_client(n) as c:
                c.run(_warm)  # the workers up, rbk-sym imported
                t0 = time.perf_counter()
                res = run_sweep(
                    setup, sweep, sources, Path(d) / f"w{n}", {"n": n}, c, str(Path(d) / "build")
                )
                times[n] = time.perf_counter() - t0
            out[f"sweep_{n}_worker"] = {"wall_s": times[n], "cases": len(res)}
        out["ratio_2_to_1"] = times[2] / times[1]
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
