"""The C controller on QEMU's Cortex-M boards: instructions per step, flash and RAM.

    python benchmarks/mcu_bench.py [--budget 2 3] [--all-vessels]

Generates ``rbk-sym mpc-c --qp riccati --real float --target cortex-m4|cortex-m7`` for the
Otter and the 6-DOF benchmark (their shipped scenarios), with no budget and with each
``--max-qp-iterations BUDGET``, builds each with arm-none-eabi-gcc and runs it in
``qemu-system-arm -icount`` (``cmake --build B --target run``). Prints per build: the
closed-loop cost against the double controller on the host (Python's RTI on HPIPM), the
statuses, QEMU's instructions per step (median, the worst after the first, their ratio, the
first: the cold start) against 4.3 M (50 Hz on a 216 MHz Cortex-M7), flash (text + data) and
RAM (data + bss + peak stack + newlib's heap) against 256 kB and 64 kB, and the RAM the
generator bounds (``--memory-budget``). Instructions are QEMU's count, a proxy for cycles.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from rbk_sym.cli import main as cli  # noqa: E402
from rbk_sym.codegen.mpc.target import build_and_run  # noqa: E402
from rbk_sym.io.vessel import SHIPPED_VESSELS, load_vessel  # noqa: E402
from rbk_sym.mpc.closed_loop import run_scenario  # noqa: E402
from rbk_sym.mpc.scenario import default_scenario  # noqa: E402


def board_run(vessel: str, target: str, budget: int | None, tmp: Path) -> tuple[dict, dict]:
    """The generator's figures and the board's report of one build."""
    out = tmp / f"{vessel}-{target}-{budget}"
    argv = ["mpc-c", "--vessel", vessel, "--qp", "riccati", "--real", "float", "--target",
            target, "--out", str(out), "--json"]  # fmt: skip
    if budget is not None:
        argv += ["--max-qp-iterations", str(budget)]
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf), contextlib.redirect_stderr(io.StringIO()):
        if cli(argv) != 0:
            raise RuntimeError(f"rbk-sym {' '.join(argv)} failed")
    return json.loads(buf.getvalue()), build_and_run(out)


def main() -> int:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--budget", type=int, nargs="+", default=[2, 3],
                    help="the --max-qp-iterations to compare")  # fmt: skip
    ap.add_argument("--all-vessels", action="store_true", help="every shipped vessel on the M7")
    args = ap.parse_args()
    runs = [("otter", "cortex-m4"), ("otter", "cortex-m7"), ("nmpc_benchmark", "cortex-m4"),
            ("nmpc_benchmark", "cortex-m7")]  # fmt: skip
    if args.all_vessels:
        runs += [(v, "cortex-m7") for v in SHIPPED_VESSELS if v not in ("otter", "nmpc_benchmark")]
    print(f"{'vessel':15} {'board':10} {'budget':>6} {'cost/double':>11} {'statuses':24} "
          f"{'median':>9} {'max>1st':>9} {'ratio':>6} {'first':>11} {'flash':>7} {'RAM':>7} "
          f"{'RAM bound':>9}")  # fmt: skip
    ref: dict[str, float] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for vessel, target in runs:
            if vessel not in ref:
                v = load_vessel(vessel)
                ref[vessel] = run_scenario(v, default_scenario(v), "rti").closed_loop_cost
            for budget in (None, *args.budget):
                print(f"{vessel} on {target}, budget {budget} ...", file=sys.stderr)
                try:
                    fig, c = board_run(vessel, target, budget, Path(tmp))
                except RuntimeError as e:
                    print(f"{vessel:15} {target:10} {budget!s:>6} failed: {str(e)[:200]}")
                    continue
                n, m = c["instructions_per_step"], c["memory_bytes"]
                ram = m["data"] + m["bss"] + m["stack_peak"] + m["heap"]
                st = ", ".join(f"{k} {v}" for k, v in c["status_counts"].items())
                print(f"{vessel:15} {target:10} {budget!s:>6} {c['closed_loop_cost'] / ref[vessel]:11.5f} "
                      f"{st:24} {n['median'] / 1e6:8.3f}M {n['max_after_first'] / 1e6:8.3f}M "
                      f"{n['max_after_first'] / n['median']:6.3f} {n['max'] / 1e6:10.1f}M "
                      f"{(m['text'] + m['data']) / 1024:6.1f}k {ram / 1024:6.1f}k "
                      f"{fig['ram_bytes']['total'] / 1024:8.1f}k")  # fmt: skip
    print("instructions: QEMU -icount (the cycle proxy); 50 Hz on a 216 MHz Cortex-M7 is 4.3M")
    print(
        "RAM = data + bss + peak stack + newlib's heap of the whole closed_loop; RAM bound: "
        "the controller's (solver, work, a step's stack), as --memory-budget holds it"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
