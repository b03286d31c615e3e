"""The choices of ``rbk-sym mpc-c``: its QP solvers, arithmetic and targets (kept once).

Light on purpose: the command line reads them before it loads the generator.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, get_args

from rbk_sym.names import Real

__all__ = ["QP_SOLVERS", "REALS", "TARGETS", "QpSolver", "Target", "TargetName"]

#: The QP solvers of the C controller: HPIPM (the casadi wheel's), or its own interior point
QpSolver = Literal["hpipm", "riccati"]
QP_SOLVERS: tuple[QpSolver, ...] = get_args(QpSolver)
#: The controller's arithmetic, and the bytes of one number
REALS: dict[Real, int] = {"double": 8, "float": 4}


@dataclass(frozen=True)
class Target:
    """A Cortex-M board of QEMU's: the CPU and FPU for gcc, the board's machine name."""

    cpu: str
    fpu: str
    board: str
    sysclk_hz: int = 25_000_000


#: ``--target``'s boards (``host``, the default, is the machine that builds: no files added)
#: ``--target``: the host, or a board of :data:`TARGETS`
TargetName = Literal["host", "cortex-m4", "cortex-m7"]
TARGETS: dict[TargetName, Target] = {
    "cortex-m4": Target("cortex-m4", "fpv4-sp-d16", "mps2-an386"),
    "cortex-m7": Target("cortex-m7", "fpv5-sp-d16", "mps2-an500"),
}
