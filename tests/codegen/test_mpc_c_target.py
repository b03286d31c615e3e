"""``mpc-c --target cortex-m4|cortex-m7``: the controller on QEMU's MPS2 boards.

The Otter's shipped scenario (3-DOF, its two propellers, its default horizon) in float on the
Cortex-M4 (mps2-an386) reaches the closed-loop cost of the double controller to 0.5 % with the
same statuses, in at most 64 kB of RAM and 256 kB of flash; with a budget of 3 interior-point
iterations (``--max-qp-iterations 3``), its worst step after the first is within 1.2 times the
median in instructions, on the Otter and on the 6-DOF benchmark (Cortex-M7, mps2-an500), whose
steps fit 50 Hz on a 216 MHz Cortex-M7 (4.3 M instructions). The RAM ``--memory-budget``
holds bounds what the board measures.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from rbk_sym.cli import main
from rbk_sym.codegen.mpc.target import build_and_run
from rbk_sym.io.vessel import load_vessel
from rbk_sym.mpc.closed_loop import run_scenario
from rbk_sym.mpc.scenario import default_scenario

STRICT = "-Wall -Wextra -Wpedantic -Werror"
pytestmark = [pytest.mark.needs_cc(tools=("cmake", "arm-none-eabi-gcc", "qemu-system-arm")),
              pytest.mark.slow]  # fmt: skip


def _board(tmp_path: Path, capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[dict, dict]:
    out = tmp_path / "out"
    assert main(["mpc-c", *argv, "--qp", "riccati", "--real", "float", "--out", str(out),
                 "--json"]) == 0  # fmt: skip
    import json

    figures = json.loads(capsys.readouterr().out)
    return figures, build_and_run(out, STRICT)


def test_the_otter_on_a_cortex_m4_matches_the_double_controller(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    v = load_vessel("otter")
    py = run_scenario(v, default_scenario(v), "rti")
    fig, c = _board(tmp_path, capsys, "--vessel", "otter", "--target", "cortex-m4")
    assert abs(c["closed_loop_cost"] - py.closed_loop_cost) <= 5e-3 * py.closed_loop_cost
    assert c["status_counts"] == {"SUCCESS": len(py.statuses)} and set(py.statuses) == {"SUCCESS"}
    m = c["memory_bytes"]
    assert m["data"] + m["bss"] + m["stack_peak"] + m["heap"] <= 64 * 1024
    assert m["text"] + m["data"] <= 256 * 1024
    # the controller's RAM as generated: its structs exactly, its stack a bound
    ram = fig["ram_bytes"]
    assert (ram["solver"], ram["work"]) == (m["solver"], m["work"])
    assert m["stack_peak"] <= ram["stack_bound"]
    assert c["instructions_per_step"]["median"] <= 4.3e6


@pytest.mark.parametrize(
    "argv, budget",
    [(["--vessel", "otter", "--target", "cortex-m4"], 2), (["--vessel", "nmpc_benchmark", "--target", "cortex-m7"], 3)],
    ids=["otter-m4", "6dof-m7"],
)  # fmt: skip
def test_a_budget_makes_every_step_the_median(argv: list[str], budget: int, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    """A budget of the median step's iterations makes the worst step after the first one."""
    v = load_vessel(argv[1])
    py = run_scenario(v, default_scenario(v), "rti")
    _, c = _board(tmp_path, capsys, *argv, "--max-qp-iterations", str(budget))
    n = c["instructions_per_step"]
    assert n["max_after_first"] <= 1.2 * n["median"] and n["median"] <= 4.3e6
    assert c["qp_iterations"]["median"] <= budget
    assert abs(c["closed_loop_cost"] - py.closed_loop_cost) <= 5e-3 * py.closed_loop_cost
