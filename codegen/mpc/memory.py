"""The RAM of the C controller, known at generation time (``rbk-sym mpc-c --memory-budget``).

The controller's RAM is its state (``P_solver``), its work memory (``P_WORK_SIZE``) and the
stack of a step. The first two are the C structs' sizes, counted here as C lays them out (a
test compares them with ``sizeof`` in the built program); the stack is a bound: every local
array on the deepest calls of a step (the linearization's RK4 with its sensitivities, the
Riccati interior point's back-solves), as if no frame shared any, and an allowance for saved
registers and spills, which the measured peak on QEMU stays below (``closed_loop``'s report).
"""

from __future__ import annotations

from dataclasses import dataclass

from rbk_sym.codegen.mpc.choices import REALS
from rbk_sym.codegen.mpc.qp import HpipmQp, RiccatiQp, Sizes, up64
from rbk_sym.names import Real

__all__ = ["ControllerRam", "controller_ram"]

#: Bytes of saved registers, spilled temporaries and small locals over a step's call chain
STACK_ALLOWANCE = 1024


@dataclass(frozen=True)
class ControllerRam:
    """Bytes of RAM: the solver's struct, the work memory, a bound on a step's stack."""

    solver: int
    work: int
    stack: int

    @property
    def total(self) -> int:
        """All three: what ``--memory-budget`` is held against."""
        return self.solver + self.work + self.stack


def _align(n: int, a: int) -> int:
    return (n + a - 1) // a * a


def controller_ram(
    d: Sizes, qp: HpipmQp | RiccatiQp, real: Real, pointer: int = 4
) -> ControllerRam:
    """The RAM of the controller of sizes ``d`` and QP solver ``qp``, in ``real``.

    ``pointer``: the target's pointer size (4 on a Cortex-M, 8 on a 64-bit host).
    """
    b = REALS[real]
    N, nx, nu, nz, nv, nw, ng1 = d.N, d.nx, d.nu, d.nz, d.nv, d.nw, d.ng1
    info = _align(4 * 4 + 4 * 8, 8)  # P_info: 4 ints, 4 doubles
    reals = 2 * nw + nx + 2 * nu + d.n_p1 + (N + 1) * nx + nu
    solver = _align(_align(2 * 4 + b * reals, 8) + info + 6 * pointer, 8)
    stage_reals = (
        N * nz * nz + N * nz * nv + N * nz + (N + 1) * nz * nz + N * nv * nz + N * nv * nv
        + (N + 1) * nz + N * nv + 2 * (N + 1) * nz + 2 * N * nv + N * ng1 * nz + N * ng1 * nv
        + 2 * N * ng1 + ng1 + (N + 1) * nz + N * nv + nw
    )  # fmt: skip
    stage = _align(b * stage_reals + 4 * (nz + max(1, d.nix) + max(1, d.niv)), max(b, 4))
    work = 64 + up64(stage) + qp.work_bytes
    ns = nx + nu
    rk4 = 6 * nx + 6 * nx * ns + nx * nx + nx * nu  # rk4_sens (its Jacobians dense at most)
    dynamics = nx * nx + nx * nu + 2 * nz  # stage_dynamics, the step's z0, the terminal error
    ngr = qp.ngr or ng1
    nzv = nz + nv
    ipm = (
        N * nz + 2 * (ngr + 1) + nz * nzv + nzv * nzv + nz * nv + nz + nz + nv + 2 * max(nz, nv)
    )  # db, W, gp; factorize's PZ, M, L_xu, a column; backsolve's; mv's and av's sums
    qp_struct = pointer * (13 * (N + 1) + 1) + 4 * 4 + 2 * b  # P_ipm_qp and its info
    stack = b * (rk4 + dynamics + ipm) + qp_struct + STACK_ALLOWANCE
    return ControllerRam(solver, work, _align(stack, 8))
