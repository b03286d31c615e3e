"""``rbk-sym mpc-c --target``: the controller and ``closed_loop`` for a Cortex-M board in QEMU.

A target adds ``toolchain-<target>.cmake`` (arm-none-eabi-gcc, hard float), the board's
linker script ``<board>.ld``, ``startup.c`` and ``target.h`` (vector table, FPU, painted stack,
newlib's semihosting, SysTick), and a CMake target ``run``: QEMU with ``-icount``, so that
``closed_loop`` reports its instructions per step and its memory in the same JSON as on the host.
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path
from typing import Any

from rbk_sym.codegen.mpc.choices import TARGETS, TargetName
from rbk_sym.io.preamble import preamble
from rbk_sym.io.templates import render

__all__ = ["build_and_run", "cmake_values", "qemu_command", "target_files"]

#: QEMU's -icount shift: one instruction is 64 ns of virtual time, 1.6 ticks of SysTick at 25 MHz
ICOUNT_SHIFT = 6
#: closed_loop's stack and newlib's heap on the board (bytes; the report gives what is used)
STACK_SIZE, HEAP_SIZE = 32768, 8192


def qemu_command(target: TargetName, kernel: str = "closed_loop.elf") -> list[str]:
    """QEMU's command line that runs ``kernel`` on the target's board, counting instructions."""
    t = TARGETS[target]
    return ["qemu-system-arm", "-M", t.board, "-nographic", "-monitor", "none", "-serial", "none",
            "-semihosting-config", "enable=on,target=native", "-icount", f"shift={ICOUNT_SHIFT}",
            "-kernel", kernel]  # fmt: skip


def cmake_values(target: TargetName, P: str) -> dict[str, str]:
    """The CMakeLists' parts for ``target``: its default toolchain, startup and run target."""
    if target == "host":
        return {"toolchain": "", "startup": "", "target_section": ""}
    t = TARGETS[target]
    toolchain = (
        "if(NOT CMAKE_TOOLCHAIN_FILE) # rbk-sym mpc-c --target: the board's compiler\n"
        f"  set(CMAKE_TOOLCHAIN_FILE ${{CMAKE_CURRENT_SOURCE_DIR}}/toolchain-{target}.cmake)\n"
        "endif()\n"
    )
    qemu = " ".join(qemu_command(target)[:-2])
    section = render("rbk_sym.codegen", "mpc_cmake_target.txt.in", P=P, PU=P.upper(),
                     board=t.board, qemu=qemu)  # fmt: skip
    return {"toolchain": toolchain, "startup": " startup.c", "target_section": section}


def target_files(target: TargetName, command: str) -> dict[str, str]:
    """The files ``target`` adds to the controller's: toolchain, linker script, startup."""
    if target == "host":
        return {}
    t = TARGETS[target]
    what = f"closed_loop on QEMU's {t.board} ({t.cpu})."
    pre = preamble(what, command).rstrip("\n")
    line = what + " Regenerate: " + command
    return {
        f"toolchain-{target}.cmake": render(
            "rbk_sym.codegen", "target_toolchain.cmake.in", cpu=t.cpu, fpu=t.fpu,
            preamble=preamble(f"The toolchain of {target}.", command, style="hash").rstrip("\n")),
        f"{t.board}.ld": render("rbk_sym.codegen", "target_mps2.ld.in", preamble_line=line,
                                board=t.board, stack_size=STACK_SIZE, heap_size=HEAP_SIZE),
        "startup.c": render("rbk_sym.codegen", "target_startup.c.in", preamble=pre, board=t.board),
        "target.h": render("rbk_sym.codegen", "target.h.in", preamble=pre, board=t.board,
                           icount_shift=ICOUNT_SHIFT, sysclk_hz=t.sysclk_hz),
    }  # fmt: skip


def build_and_run(out: Path, cflags: str = "") -> dict[str, Any]:
    """Configure, build and run ``out`` (an ``mpc-c --target`` tree) in QEMU: its JSON report.

    ``RuntimeError`` with the tool's last lines when a step fails. Needs cmake,
    arm-none-eabi-gcc (with newlib) and qemu-system-arm.
    """
    build = out / "build"
    env = {**os.environ, "CFLAGS": cflags}
    for cmd in (["cmake", "-S", str(out), "-B", str(build)],
                ["cmake", "--build", str(build), "--target", "run"]):  # fmt: skip
        r = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=600, check=False)
        if r.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)}: {(r.stdout + r.stderr)[-1500:]}")
    lines = [ln for ln in r.stdout.splitlines() if ln.startswith("{")]
    if len(lines) != 1:
        raise RuntimeError(f"closed_loop printed no report: {r.stdout[-1500:]}")
    report: dict[str, Any] = json.loads(lines[0])
    return report
