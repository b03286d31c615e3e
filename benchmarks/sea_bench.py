"""ns per call of the generated ``<prefix>_wave_loads`` against a bare loop of the same number
of ``sin`` and ``cos`` calls on the same arguments' frequencies and phases, compiled and
timed in the same run (gcc -O2).

    python benchmarks/sea_bench.py [--frequencies N] [--directions N] [--calls N]

The sea: MSS's supply vessel in JONSWAP Hs = 2.5 m, w0 = 0.7 rad/s (N frequencies, N
directions). ``wave_loads`` makes one ``sin`` and one ``cos`` a component (Re/Im form of
waveForceRAO's sum), so the baseline is ``2 nf nd`` of them on the same arguments' kind; the
goal is a ratio of at most 1.5. Prints one JSON object.
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import tempfile
from importlib import resources
from pathlib import Path

import numpy as np

from rbk_sym.codegen.sea_c import sea_files
from rbk_sym.io.vessel import parse_vessel

HARNESS = r"""
#include <math.h>
#include <stdio.h>
#include <time.h>
#include "rbk_b_sea.h"
/* the sea's frequencies and phases: the baseline's arguments are the loads' */
static const double W[] = {W_VALUES}, PH[] = {PH_VALUES};
static double now(void) { struct timespec s; clock_gettime(CLOCK_MONOTONIC, &s); return s.tv_sec + 1e-9 * s.tv_nsec; }
int main(int argc, char **argv) {
    long n = atol(argv[1]), k, j;
    int comps = atoi(argv[2]);
    double eta[6] = {0, 0, 0, 0, 0, 0.3}, nu[6] = {2, 0, 0, 0, 0, 0}, sea[2] = {RBK_B_WAVES_HS, RBK_B_WAVES_DIRECTION}, a[6], b[6], z, acc = 0, t0, t1, t2;
    t0 = now();
    for (k = 0; k < n; k++) { rbk_b_wave_loads(0.1 * (double)k, eta, nu, sea, a, b, &z); acc += a[0] + z; }
    t1 = now();
    for (k = 0; k < n; k++) for (j = 0; j < comps; j++) { double x = W[j] * (0.1 * (double)k) + PH[j]; acc += sin(x) + cos(x); }
    t2 = now();
    printf("%.17g %.17g %.17g\n", (t1 - t0) / (double)n * 1e9, (t2 - t1) / (double)n * 1e9, acc);
    return 0;
}
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--frequencies", type=int, default=100)
    ap.add_argument("--directions", type=int, default=1)
    ap.add_argument("--calls", type=int, default=20000)
    a = ap.parse_args()
    supply = resources.files("rbk_sym").joinpath("vessels", "supply.toml").read_text()
    sea = (
        f'\n[waves]\nhydro = "supply"\nspectrum = "JONSWAP"\nHs = 2.5\nw0 = 0.7\ngamma = 3.3\n'
        f"direction_deg = 150.0\nfrequencies = {a.frequencies}\ndirections = {a.directions}\n"
    )
    vessel = parse_vessel(supply + sea, "bench.toml")
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        for rel, text in sea_files(vessel, "rbk_b", "bench").items():
            (tmp / Path(rel).name).write_text(text)
        w = np.repeat(vessel.sea.Omega, vessel.sea.mu.size)  # [frequency][direction], as PHASE
        ph = vessel.sea.phases.ravel()
        harness = HARNESS.replace("W_VALUES", ", ".join(map(repr, w.tolist()))).replace(
            "PH_VALUES", ", ".join(map(repr, ph.tolist()))
        )
        (tmp / "harness.c").write_text("#include <stdlib.h>\n" + harness)
        cc = shutil.which("gcc") or "cc"
        subprocess.run([cc, "-O2", "-std=gnu99", f"-I{tmp}", str(tmp / "harness.c"),
                        str(tmp / "rbk_b_sea.c"), "-o", str(tmp / "h"), "-lm"], check=True)  # fmt: skip
        comps = a.frequencies * a.directions
        best = None
        for _ in range(5):
            out = subprocess.run([str(tmp / "h"), str(a.calls), str(comps)], capture_output=True,
                                 text=True, check=True).stdout.split()  # fmt: skip
            loads, bare = float(out[0]), float(out[1])
            if best is None or loads / bare < best[0] / best[1]:
                best = (loads, bare)
    assert best is not None
    print(json.dumps({"frequencies": a.frequencies, "directions": a.directions,
                      "wave_loads_ns": round(best[0], 1), "bare_sin_cos_loop_ns": round(best[1], 1),
                      "ratio": round(best[0] / best[1], 3), "goal_ratio": 1.5}, indent=2))  # fmt: skip


if __name__ == "__main__":
    main()
