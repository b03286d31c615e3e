"""DNV-ST-0111 level 3's closed loop as C: a shared library run one case a call.

Three sources: ``dp3_plant.c``, CasADi's C of one RK4 step of the vessel's 3-DOF model with
its wind loads (:meth:`~rbk_sym.marine.sea.Wind.loads` at the gusty speed) and the current
(``dp3_plant(x, tau, V, wind_from, current, h)``); ``dp3_alloc.h/.c``, the vessel's constrained
allocation (:mod:`rbk_sym.codegen.alloc_c`); and ``dp3_loop.c`` (``templates/dp3_loop.c.in``),
the controller, the thrusters' lags and the gusts and slowly varying drift, with the
thrusters' geometry and the PID's gains printed in. :func:`dp3_sources` writes them,
:class:`Dp3Library` compiles them (``cc -O2``) once per content and runs cases through ctypes.
"""

from __future__ import annotations

import ctypes
import hashlib
import math
import os
import shutil
import subprocess
import tempfile
from dataclasses import replace
from pathlib import Path

import casadi as ca
import numpy as np

from rbk_sym.codegen.alloc_c import alloc_files
from rbk_sym.codegen.printer import c_doubles
from rbk_sym.errors import NumericalError
from rbk_sym.io.preamble import preamble
from rbk_sym.io.templates import render
from rbk_sym.marine.dp_environment import rest_load
from rbk_sym.marine.dp_level3 import Level3Case, Level3Inputs, Level3Result, Level3Setup

__all__ = [
    "CONTROL_PERIOD",
    "DT",
    "THRUST_LAG",
    "Dp3Library",
    "dp3_sources",
    "pid_gains",
    "run_case",
    "sources_key",
]

#: The plant's step and the controller's period (s)
DT, CONTROL_PERIOD = 0.1, 1.0
#: The thrusters' first-order lag (s)
THRUST_LAG = 2.0
#: The PID's closed-loop natural period (s) and relative damping
NATURAL_PERIOD, DAMPING = 100.0, 0.9
_P = "dp3"


def pid_gains(setup: Level3Setup) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Kp, Kd, Ki (surge, sway, yaw): ``M w^2``, ``2 zeta w M``, ``Kp w / 10``.

    ``M`` the diagonal of the 3-DOF mass matrix (rigid body and added mass), ``w = 2 pi /
    NATURAL_PERIOD``: the loop's natural period without damping.
    """
    ss = setup.vessel.model.state_space("SX", dofs="3dof", params=("current",))
    Minv, _ = rest_load(ss, ca.DM.zeros(ss.nx), ca.DM.zeros(2))
    M = np.diag(np.linalg.inv(np.asarray(ca.evalf(Minv))))
    w = 2 * math.pi / NATURAL_PERIOD
    kp = M * w**2
    return kp, 2 * DAMPING * w * M, kp * w / 10


def _plant(setup: Level3Setup) -> ca.Function:
    ss = setup.vessel.model.state_space("SX", dofs="3dof", params=("current",))
    x, tau = ca.SX.sym("x", ss.nx), ca.SX.sym("tau", 3)
    V, frm, cur, h = ca.SX.sym("V"), ca.SX.sym("wind_from"), ca.SX.sym("current", 2), ca.SX.sym("h")
    calm = replace(setup.wind, gust_f=(), gust_A=(), gust_phase=(), gusts="")

    def f(z: ca.SX) -> ca.SX:
        wind = calm.loads(0.0, z[2], z[3], z[4], V, frm)[[0, 1, 5]]
        return ss.f(z, tau + wind, cur)

    k1 = f(x)
    k2 = f(x + h / 2 * k1)
    k3 = f(x + h / 2 * k2)
    k4 = f(x + h * k3)
    step = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return ca.Function("dp3_plant", [x, tau, V, frm, cur, h], [step])


def dp3_sources(setup: Level3Setup, command: str) -> dict[str, str]:
    """The library's sources (file name -> text) for ``setup``'s vessel and allocator."""
    A = setup.allocator
    L = A.layout
    nx = setup.vessel.model.state_space("SX", dofs="3dof", params=("current",)).nx
    files = {
        Path(k).name: v
        for k, v in alloc_files(A, setup.vessel.name, _P, command, bench=False).items()
    }
    g = ca.CodeGenerator(
        "dp3_plant.c",
        {"with_header": False, "casadi_real": "double", "casadi_int": "long long int"},
    )
    g.add(_plant(setup))
    files["dp3_plant.c"] = g.dump()
    thrust_at, alpha_at, j = [], [], 0
    for a in A.actuators.items:
        thrust_at.append(j)
        alpha_at.append(j + 1 if a.kind == "azimuth" else -1)
        j += a.n_inputs
    kp, kd, ki = pid_gains(setup)
    big = 1e300
    what = f"DNV-ST-0111 level 3's closed loop of {setup.vessel.name}: one case a call."
    items = A.actuators.items
    files["dp3_loop.c"] = render(
        "rbk_sym.codegen",
        "dp3_loop.c.in",
        preamble=preamble(what, command).rstrip("\n"),
        P=_P,
        nx=nx,
        memory_doc=f"; {nx - 6} memory states" if nx > 6 else "",
        PU=_P.upper(),
        vessel=setup.vessel.name,
        n=L.n,
        n_u=A.actuators.n_u,
        pos_x=c_doubles(L.position[:, 0]),
        pos_y=c_doubles(L.position[:, 1]),
        angle=c_doubles(L.angle),
        thrust_at=", ".join(map(str, thrust_at)),
        alpha_at=", ".join(map(str, alpha_at)),
        f_min=c_doubles([a.thrust_min for a in items]),
        f_max=c_doubles([a.thrust_max for a in items]),
        f_rate=c_doubles([min(a.thrust_rate, big) for a in items]),
        a_rate=c_doubles([min(a.alpha_rate, big) for a in items]),
        kp=c_doubles(kp),
        kd=c_doubles(kd),
        ki=c_doubles(ki),
    )
    return files


def sources_key(files: dict[str, str]) -> str:
    """A short hash of the sources: the build's directory, and what a resumed sweep checks."""
    h = hashlib.sha256()
    for k in sorted(files):
        h.update(k.encode() + b"\0" + files[k].encode() + b"\0")
    return h.hexdigest()[:16]


class Dp3Library:
    """The compiled loop of ``sources``, built in ``build_dir/<hash>`` once (``cc -O2``)."""

    def __init__(self, sources: dict[str, str], build_dir: str | Path) -> None:
        cc = os.environ.get("CC") or shutil.which("cc") or shutil.which("gcc")
        if cc is None:
            raise ValueError("--level 3: needs a C compiler (cc or gcc, or set CC)")
        d = Path(build_dir).resolve() / sources_key(sources)
        lib = d / "libdp3.so"
        if not lib.exists():
            d.mkdir(parents=True, exist_ok=True)
            # each process builds in a directory of its own: workers of one sweep start together
            work = Path(tempfile.mkdtemp(prefix=".build-", dir=d))
            try:
                for name, text in sources.items():
                    (work / name).write_text(text, encoding="utf-8")
                c = [n for n in sources if n.endswith(".c")]
                cmd = [cc, "-O2", "-std=c99", "-fPIC", "-shared", "-o", "libdp3.so", *c, "-lm"]
                r = subprocess.run(cmd, cwd=work, capture_output=True, text=True, check=False)
                if r.returncode != 0:
                    raise RuntimeError(
                        f"level 3: the closed loop did not compile: {r.stderr[-800:]}"
                    )
                for name in sources:  # the sources beside the library, each whole
                    os.replace(work / name, d / name)
                os.replace(work / "libdp3.so", lib)
            finally:
                shutil.rmtree(work, ignore_errors=True)
        self._lib = ctypes.CDLL(str(lib))
        self._run = self._lib.dp3_run
        self._run.restype = ctypes.c_int

    def run(
        self, inputs: Level3Inputs, duration: float, footprint_m: float, footprint_deg: float
    ) -> tuple[bool, float, float, float]:
        """``(held, max position m, max heading rad, time reached s)`` of one case.

        The run stops where the vessel leaves the footprint. ``RuntimeError`` when the state
        stops being finite (never reported as held).
        """
        cfg = np.array(
            [
                duration,
                DT,
                CONTROL_PERIOD,
                inputs.wind_mean,
                inputs.wind_from,
                *inputs.current,
                *inputs.drift_sign,
                *inputs.tau_mean,
                footprint_m,
                math.radians(footprint_deg),
                THRUST_LAG,
            ],
            dtype=np.float64,
        )
        gust = np.ascontiguousarray(inputs.gust.T, dtype=np.float64)
        drift = np.ascontiguousarray(inputs.drift.T, dtype=np.float64)
        failed = np.ascontiguousarray(inputs.failed, dtype=np.int32)
        x0 = np.ascontiguousarray(inputs.x0, dtype=np.float64)
        out = np.zeros(4)
        p = ctypes.POINTER(ctypes.c_double)
        code = self._run(
            cfg.ctypes.data_as(p),
            gust.ctypes.data_as(p),
            len(gust),
            drift.ctypes.data_as(p),
            len(drift),
            failed.ctypes.data_as(ctypes.POINTER(ctypes.c_int)),
            x0.ctypes.data_as(p),
            out.ctypes.data_as(p),
        )
        if code != 0:
            raise NumericalError(
                f"level 3: the closed loop failed (code {code}: the state or "
                "the allocation stopped being finite)"
            )
        return bool(out[0]), float(out[1]), float(out[2]), float(out[3])


#: The worker processes' compiled loops, by the sources' build directory
_LIBRARIES: dict[str, Dp3Library] = {}


def run_case(
    sources: dict[str, str],
    build_dir: str,
    inputs: Level3Inputs,
    case: Level3Case,
    duration: float,
    footprint_m: float,
    footprint_deg: float,
) -> Level3Result:
    """One case on this process (a Dask worker): compile once, run, give the result."""
    lib = _LIBRARIES.get(build_dir)
    if lib is None:
        lib = _LIBRARIES[build_dir] = Dp3Library(sources, build_dir)
    held, pos, psi, _ = lib.run(inputs, duration, footprint_m, footprint_deg)
    return Level3Result(
        case=case, held=held, max_position_m=pos, max_heading_deg=math.degrees(psi), seed=case.seed
    )
