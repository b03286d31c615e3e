"""The thrust allocation as C99 (``<prefix>_alloc.h/.c``), a CMake tree and its ``bench``.

The allocator of :class:`rbk_sym.marine.allocation.Allocator`: ``templates/alloc.c.in`` is
:mod:`rbk_sym.marine.allocation_problem` and :mod:`rbk_sym.marine.allocation_qp` line by line, its tables (scales, bounds, positions,
allowed angles, a cold start's lobes) printed from the vessel's
:class:`~rbk_sym.marine.allocation_layout.AllocationLayout`. Static memory, libm only; a null
pointer is ``<P>_ALLOC_ERR_NULL``, a non-finite demand or a bad ``dt`` ``<P>_ALLOC_INPUT``.

``bench`` runs a seeded set of demands (cold starts, each thruster failed in turn, and a
sequence from the last step with a failure halfway) and prints JSON: ``median_us`` and
``max_us`` per call from the last step (a controller's sample), the same under ``cold``, and
``max_diff_python``, the largest difference from Python's inputs on the same demands (thrusts
as fractions of the largest, angles in rad).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from rbk_sym.codegen.printer import c_doubles
from rbk_sym.io.preamble import COLUMN_MAJOR, preamble
from rbk_sym.io.templates import render
from rbk_sym.marine.allocation import Allocation, Allocator
from rbk_sym.marine.allocation_layout import DOF_INDEX, PIECE_SPAN, SIDES, ZERO_FORCE
from rbk_sym.marine.allocation_problem import U_FLOOR
from rbk_sym.marine.allocation_qp import QP_ITERATIONS, STEP_TOL

__all__ = ["BENCH_SEED", "alloc_files", "bench_demands", "python_results"]

BENCH_SEED = 1
#: Cold demands and steps from the last one in ``bench``; the steps' sample time (s)
BENCH_COLD, BENCH_STEPS, BENCH_DT = 240, 600, 0.1
_DOF_NAMES = ("X", "Y", "Z", "K", "M", "N")


def _ints(a: list[int] | tuple[int, ...]) -> str:
    return ", ".join(str(int(v)) for v in a) if len(a) else "0"


def _nested(rows: list[list[list[float]]], inner: int, outer: int, count: int) -> str:
    """``rows`` (count x <=outer x inner) padded with zeros as a C initializer."""
    out = []
    for k in range(max(count, 1)):
        r = rows[k] if k < len(rows) else []
        items = [list(x) for x in r] + [[0.0] * inner] * (outer - len(r))
        out.append("{" + ", ".join("{" + c_doubles(x) + "}" for x in items) + "}")
    return ", ".join(out)


def bench_demands(
    A: Allocator,
) -> tuple[list[tuple[np.ndarray, int]], list[tuple[np.ndarray, int]]]:
    """The seeded demands: cold ones (each with the thruster failed, or -1) and the steps."""
    L = A.layout
    m = len(DOF_INDEX[L.dofs])
    rng = np.random.default_rng(BENCH_SEED)
    F = float(L.scale.sum())
    size = np.array([F / 3 if k < 3 else F * L.moment_arm / 6 for k in DOF_INDEX[L.dofs]])
    cases = [-1, *range(L.n)]
    cold = [(rng.normal(size=m) * size * rng.uniform(0.1, 1.5), cases[k % len(cases)])
            for k in range(BENCH_COLD)]  # fmt: skip
    phase = rng.uniform(0, 2 * np.pi, m)
    steps = []
    for k in range(BENCH_STEPS):
        t = k * BENCH_DT
        tau = 0.4 * size * np.sin(2 * np.pi * t / (40.0 + 10.0 * np.arange(m)) + phase)
        steps.append((tau, 0 if k >= BENCH_STEPS // 2 else -1))
    return cold, steps


def python_results(
    A: Allocator, allocate: Callable[..., Allocation] | None = None
) -> tuple[list[Allocation], list[Allocation]]:
    """Python's allocations of :func:`bench_demands`: the cold ones, then the steps.

    Each step from the last; ``allocate`` is ``A.allocate`` or a wrapper of it (a timer).
    """
    run = allocate or A.allocate
    cold_d, steps_d = bench_demands(A)
    names = A.layout.names
    cold = [run(t, failed=(names[f],) if f >= 0 else ()) for t, f in cold_d]
    steps: list[Allocation] = []
    prev = None
    for t, f in steps_d:
        prev = run(t, failed=(names[f],) if f >= 0 else (), previous=prev,
                   dt=None if prev is None else BENCH_DT)  # fmt: skip
        steps.append(prev)
    return cold, steps


def alloc_files(
    A: Allocator, vessel: str, P: str, command: str, bench: bool = True
) -> dict[str, str]:
    """The CMake tree of the allocator ``A`` of ``vessel``: relative path -> text.

    ``bench=False``: the header and the source only (another tree builds them).
    """
    L = A.layout
    PU = P.upper()
    n_az = len(L.azimuth)
    az_of = [-1] * L.n
    for j, i in enumerate(L.azimuth):
        az_of[i] = j
    lobes = [L.lobes(j, float(L.u_min[i]), float(L.u_max[i])) for j, i in enumerate(L.azimuth)]
    a_max = max([len(a) for a in L.allowed] + [1])
    # a window's lobes: at most two signs over the spans of its widest interval
    spans = [math.ceil((y - x) / PIECE_SPAN) for a in L.allowed for x, y in a]
    l_max = max([len(lb) for lb in lobes] + [2 * s for s in spans] + [2])
    names = A.actuators.input_names
    lobe_rows = [[[b.sign, b.a0, b.a1, b.radius, float(b.full)] for b in lb] for lb in lobes]
    values = {
        "P": P, "PU": PU, "vessel": vessel, "n": L.n, "n_az": n_az, "n_az1": max(1, n_az),
        "n_z": L.n_z, "m": len(DOF_INDEX[L.dofs]), "n_u": A.actuators.n_u,
        "a_max": a_max, "l_max": l_max, "sides": SIDES, "qp_iterations": QP_ITERATIONS,
        "piece_span": c_doubles([PIECE_SPAN]), "step_tol": c_doubles([STEP_TOL]),
        "u_floor": c_doubles([U_FLOOR]),
        "zero_force": c_doubles([ZERO_FORCE]), "weights": c_doubles(A.weights.vector()),
        "weight": c_doubles(L.weight), "rows": _ints(DOF_INDEX[L.dofs]),
        "scale": c_doubles(L.scale), "u_min": c_doubles(L.u_min), "u_max": c_doubles(L.u_max),
        "u_rate": c_doubles(L.u_rate), "position": c_doubles(L.position.T),
        "angle": c_doubles(L.angle), "az_of": _ints(az_of), "az": _ints(L.azimuth),
        "alpha_rate": c_doubles(L.alpha_rate), "n_allowed": _ints([len(a) for a in L.allowed]),
        "allowed": _nested([[list(iv) for iv in a] for a in L.allowed], 2, a_max, n_az),
        "n_lobes": _ints([len(lb) for lb in lobes]),
        "lobes": _nested(lobe_rows, 5, l_max, n_az),
        "moment_arm": f"{L.moment_arm:.6g}",
        "dof_names": ", ".join(_DOF_NAMES[k] for k in DOF_INDEX[L.dofs]),
        "thruster_list": ", ".join(f"{i} {nm}" for i, nm in enumerate(L.names)),
        "input_names": ", ".join(names),
    }  # fmt: skip
    what = f"The thrust allocation {P}_alloc of {vessel}: {L.n} thrusters, static memory."
    pre = preamble(what, command, notes=(COLUMN_MAJOR,)).rstrip("\n")
    files = {
        f"include/{P}_alloc.h": render("rbk_sym.codegen", "alloc.h.in", preamble=pre, **values),
        f"src/{P}_alloc.c": render("rbk_sym.codegen", "alloc.c.in", preamble=pre, **values),
    }
    if not bench:
        return files
    files["examples/bench.c"] = _bench(A, P, pre)
    files["CMakeLists.txt"] = render("rbk_sym.codegen", "alloc_cmake.txt.in", prefix=P,
                                     preamble=preamble(what, command, style="hash"))  # fmt: skip
    return files


def _bench(A: Allocator, P: str, pre: str) -> str:
    L = A.layout
    cold_d, steps_d = bench_demands(A)
    cold, steps = python_results(A)
    u_scale = []
    for i in range(L.n):
        u_scale.append(float(L.scale[i]))
        if i in L.azimuth:
            u_scale.append(1.0)

    def table(rows: list[np.ndarray]) -> str:
        return ",\n    ".join("{" + c_doubles(r) + "}" for r in rows)

    return render(
        "rbk_sym.codegen", "alloc_bench.c.in", preamble=pre, P=P, PU=P.upper(),
        n_cold=len(cold_d), n_steps=len(steps_d), dt=c_doubles([BENCH_DT]),
        cold_tau=table([t for t, _ in cold_d]), cold_failed=_ints([f for _, f in cold_d]),
        cold_u=table([r.u for r in cold]), step_tau=table([t for t, _ in steps_d]),
        step_failed=_ints([f for _, f in steps_d]), step_u=table([r.u for r in steps]),
        u_scale=c_doubles(u_scale),
    )  # fmt: skip
