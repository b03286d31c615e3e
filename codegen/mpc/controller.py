"""``rbk-sym mpc-c``: the RTI controller of an :class:`~rbk_sym.mpc.ocp.Ocp` as standalone C.

The files, for a prefix ``P``:

- ``P.h``, ``P.c``: the controller and its API (``codegen/templates/mpc.*.in``): RK4 with
  forward sensitivities, the Gauss-Newton QP stage by stage, HPIPM's OCP-QP solver; static or
  caller-provided memory, no allocation;
- ``P_model.h``, ``P_model.c``: the model ``f(x, u, theta)``, its sparse Jacobians and the
  stage's cost and constraint rows, printed from CasADi's SX graphs by :mod:`rbk_sym.codegen.sx_kernel`;
- ``closed_loop.c``: the scenario in closed loop, the plant simulated in C with the same model;
- ``CMakeLists.txt``: the library and the example, HPIPM from the casadi wheel by default.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from importlib import resources

import numpy as np

from rbk_sym.codegen.c_file import comment_safe
from rbk_sym.codegen.mpc.choices import QP_SOLVERS, REALS, TARGETS, QpSolver, TargetName
from rbk_sym.codegen.mpc.memory import ControllerRam
from rbk_sym.codegen.mpc.memory import controller_ram as ram_of
from rbk_sym.codegen.mpc.model import NOTE, c_ints, model_files, real_typedef, z_columns
from rbk_sym.codegen.mpc.qp import HpipmQp, RiccatiQp, Sizes, ipm_files, qp_parts, riccati_qp, up64
from rbk_sym.codegen.mpc.target import cmake_values, target_files
from rbk_sym.codegen.printer import c_doubles, float_literal, single_precision
from rbk_sym.io.preamble import preamble
from rbk_sym.io.templates import render
from rbk_sym.marine.sensors import Sensor
from rbk_sym.mpc.bounds import closed
from rbk_sym.mpc.ocp import Ocp
from rbk_sym.mpc.rti_qp import terminal
from rbk_sym.mpc.solvers import hpipm_options
from rbk_sym.names import Real

__all__ = [
    "CBuild",
    "ClosedLoopSetup",
    "check_controller_prefix",
    "check_memory_budget",
    "controller_files",
    "controller_ram",
]


@dataclass(kw_only=True, frozen=True)
class ClosedLoopSetup:
    """What ``closed_loop.c`` runs: a scenario's initial state, references and plant."""

    name: str
    steps: int
    plant_substeps: int
    x0: np.ndarray
    references: np.ndarray  # (steps + N + 1, nx): the reference at each step's time
    theta: np.ndarray
    #: With the estimator: the plant's sensors, the seed of their noise and the inputs' noise
    sensors: tuple[Sensor, ...] = ()
    seed: int = 1
    input_noise: float = 0.0
    #: With the thrust allocation: each thruster's failing (1) and when (s)
    failed: tuple[int, ...] | None = None
    fail_at: float = 0.0
    #: At sea: the plant's section of ``closed_loop.c`` (:func:`.at_sea.sea_setup`)
    sea_section: str = ""


def _sizes(o: Ocp) -> Sizes:
    d = o.dims
    return Sizes(N=d.N, nx=d.nx, nu=d.n_u, n_p=d.n_p, nz=d.nz, nv=d.nv, nw=d.nw, ng=d.ng,
                 nix=len(d.idxbz), niv=len(d.idxbv), n_rate=d.n_rate)  # fmt: skip


def _qp(o: Ocp, build: CBuild) -> HpipmQp | RiccatiQp:
    """The QP solver's settings and memory (HPIPM is loaded only when it is the solver)."""
    s = o.settings
    if s.solver != "rti" or s.rti_qp != "hpipm":
        raise ValueError(
            "solver: the C controller is RTI with HPIPM (solver='rti', rti_qp='hpipm')"
        )
    opts = hpipm_options(dict(s.solver_options))
    cold = int(opts["iter_max"])
    most = build.max_qp_iterations or cold
    if build.qp == "riccati":
        return riccati_qp(
            _sizes(o), build.real, iter_cold=cold, iter_max=most, tol=float(opts["tol"])
        )
    from rbk_sym.backend.hpipm import MODES, memory_bytes

    d = o.dims
    nbz, nbv = [len(i) for i in d.stage_idxbz], [len(i) for i in d.stage_idxbv]
    mem = memory_bytes(d.stage_nz, d.stage_nv, d.stage_ng, nbz, nbv, **opts)
    return HpipmQp(
        hpipm_bytes=sum(up64(a) + up64(b) for a, b in mem.values()), mode=MODES[opts["mode"]],
        tol=float(opts["tol"]), scratch_doubles=2 * (64 + up64(mem["dim"][1]) + up64(mem["arg"][1])) // 8 + 8,
        iter_cold=cold, iter_max=most,
    )  # fmt: skip


def _controller_values(
    o: Ocp, P: str, build: CBuild, z: Sizes, qp: HpipmQp | RiccatiQp
) -> dict[str, object]:
    """The template values of ``P.h`` and ``P.c``: the sizes, the bounds and weights as C."""
    s = o.settings
    lbw, ubw = closed(o.constraints.lbw, o.constraints.ubw)
    ix, iv = np.array(o.dims.idxbz, dtype=int), np.array(o.dims.idxbv, dtype=int)
    nz, nv = z.nz, z.nv
    ss = o.model.ss
    return {
        "P": P, "PU": P.upper(), "nx": z.nx, "nu": z.nu, "n_p": z.n_p, "n_p1": z.n_p1,
        "N": z.N, "dt": float_literal(s.dt), "nz": nz, "nv": nv, "ng": z.ng, "ng1": z.ng1,
        "nw": z.nw, "nix": z.nix, "niv": z.niv, "work_bytes": qp.work_bytes,
        "state_names": ", ".join(ss.state_names), "input_names": ", ".join(ss.input_names),
        "param_names": ", ".join(ss.param_names) or "none",
        "heading": -1 if o.model.heading is None else o.model.heading, "rate": int(o.dims.rate),
        "n_rate": z.n_rate, "substeps": s.substeps, "warmup": s.rti_warmup,
        "lbz": c_doubles(lbw[:nz]), "ubz": c_doubles(ubw[:nz]),
        "lbv": c_doubles(lbw[nz : nz + nv]), "ubv": c_doubles(ubw[nz : nz + nv]),
        "ix": c_ints(ix), "iv": c_ints(iv), "u_lo": c_doubles(o.constraints.u_lo), "u_hi": c_doubles(o.constraints.u_hi),
        "h_lo": c_doubles(o.constraints.h_lo), "h_hi": c_doubles(o.constraints.h_hi),
        "theta0": c_doubles(o.model.theta0), "H_N": c_doubles(terminal(o)[0]),
        "iter_cold": qp.iter_cold, "iter_max": qp.iter_max,
        "real_typedef": real_typedef(P, build.real),
    }  # fmt: skip


@dataclass(frozen=True)
class CBuild:
    """How the controller is emitted: ``rbk-sym mpc-c --qp --real --target --max-qp-iterations``."""

    qp: QpSolver = "hpipm"
    real: Real = "double"
    target: TargetName = "host"
    #: the interior-point iterations a step may take (None: the solver options' iter_max)
    max_qp_iterations: int | None = None
    #: bytes of RAM the controller may take (solver, work, a step's stack): refused beyond
    memory_budget: int | None = None

    def check(self, estimator: bool) -> None:
        """``ValueError`` naming the option and the rule a combination breaks."""
        if self.qp not in QP_SOLVERS:
            raise ValueError(f"qp: must be one of {', '.join(QP_SOLVERS)} (got {self.qp!r})")
        if self.real not in REALS:
            raise ValueError(f"real: must be one of {', '.join(REALS)} (got {self.real!r})")
        if self.target != "host" and self.target not in TARGETS:
            raise ValueError(
                f"target: must be host or one of {', '.join(TARGETS)} (got {self.target!r})"
            )
        if self.qp == "hpipm" and (self.real != "double" or self.target != "host"):
            raise ValueError("--qp hpipm: the casadi wheel's HPIPM is double precision on the host "
                             "only; use --qp riccati for --real float or a --target")  # fmt: skip
        if estimator and (self.real != "double" or self.target != "host"):
            raise ValueError("--estimator ekf: emitted in double for --target host only")
        m = self.max_qp_iterations
        if m is not None and not 1 <= m <= 1000:
            raise ValueError(f"max-qp-iterations: must be from 1 to 1000 (got {m})")
        if self.memory_budget is not None and self.memory_budget < 1:
            raise ValueError(
                f"memory-budget: must be a number of bytes >= 1 (got {self.memory_budget})"
            )

    @property
    def pointer(self) -> int:
        """The target's pointer size (bytes): 4 on a Cortex-M, 8 on a 64-bit host."""
        return 8 if self.target == "host" else 4


def controller_ram(ocp: Ocp, prefix: str, build: CBuild = CBuild()) -> ControllerRam:
    """The RAM the controller of ``ocp`` takes on ``build``'s target (:mod:`.memory`)."""
    return ram_of(_sizes(ocp), _qp(ocp, build), build.real, build.pointer)


def check_memory_budget(ram: ControllerRam, build: CBuild) -> None:
    """``ValueError`` naming what does not fit when ``ram`` exceeds ``build``'s budget."""
    budget = build.memory_budget
    if budget is not None and ram.total > budget:
        hints = [h for h, ok in (("--qp riccati", build.qp == "hpipm"),
                                 ("--real float", build.real == "double")) if ok]  # fmt: skip
        raise ValueError(
            f"memory-budget: the controller needs {ram.total} bytes of RAM (solver {ram.solver}, "
            f"work {ram.work}, a step's stack at most {ram.stack}), more than {budget}; "
            f"try {', '.join([*hints, 'a shorter horizon'])}"
        )


def controller_files(
    ocp: Ocp, prefix: str, command: str, setup: ClosedLoopSetup | None = None,
    estimator: dict[str, str] | None = None, build: CBuild = CBuild(),
    library: dict[str, str] | None = None,
) -> dict[str, str]:  # fmt: skip
    """The files of the C controller of ``ocp`` (an RTI problem), by name.

    Read from the :class:`~rbk_sym.mpc.ocp.Ocp` alone: no solver is built here. ``estimator``:
    the EKF's files (:func:`rbk_sym.codegen.est_c.estimator_files`), built into the library.
    ``build``: the QP solver, the arithmetic and the target (:class:`CBuild`). ``library``:
    further files whose sources are built in too, in double on the host: the thrust
    allocation's (:func:`rbk_sym.codegen.alloc_c.alloc_files`), the sea's (:mod:`.at_sea`).
    """
    build.check(bool(estimator))
    for what, stem in (("--allocation", "_alloc.c"), ("--scenario's sea", "_sea.c")):
        if f"{prefix}{stem}" in (library or {}) and (
            build.real != "double" or build.target != "host"
        ):
            raise ValueError(f"{what}: emitted in double for --target host only")
    P, qp, real = prefix, build.qp, build.real
    z, solver = _sizes(ocp), _qp(ocp, build)
    check_memory_budget(ram_of(z, solver, real, build.pointer), build)
    v = _controller_values(ocp, P, build, z, solver)
    parts = qp_parts(P, solver)
    name = "HPIPM" if qp == "hpipm" else "its Riccati interior-point solver"
    what = f"RTI controller {P}: one Gauss-Newton QP per step ({name}), static memory, {real}."
    pre = preamble(what, command, notes=(NOTE,)).rstrip("\n")
    files = {
        f"{P}.h": render("rbk_sym.codegen", "mpc.h.in", preamble=pre, **v, **parts),
        f"{P}.c": render("rbk_sym.codegen", "mpc.c.in", preamble=pre, **v, **parts),
        **model_files(ocp, P, command, real),
    }
    if isinstance(solver, RiccatiQp):
        files.update(ipm_files(P, z, solver, command, real, z_columns(ocp)))
    if real == "float":  # literals too, or C computes x * 0.5 in double
        files = {n: single_precision(text) for n, text in files.items()}
    files.update(estimator or {})
    files.update(library or {})
    sources = (f" {P}_ipm.c" if qp == "riccati" else "") + (f" {P}_est.c" if estimator else "")
    sources += "".join(f" {n}" for n in sorted(library or {}) if n.endswith(".c"))
    files["CMakeLists.txt"] = render(
        "rbk_sym.codegen", f"mpc_cmake{'_riccati' if qp == 'riccati' else ''}.txt.in", P=P,
        est_sources=sources, **cmake_values(build.target, P),
        preamble=preamble(f"Builds the controller {P} (a library) and closed_loop.", command, style="hash").rstrip("\n"),
    )  # fmt: skip
    files.update(target_files(build.target, command))
    if setup is not None:
        files["closed_loop.c"] = _closed_loop(ocp, P, command, setup)
    return files


def _sensor_tables(names: tuple[str, ...], setup: ClosedLoopSetup) -> str:
    """``closed_loop.c``'s sensors (rates, noises, biases, dropouts) and the error's states."""
    ss = setup.sensors
    drops = [w for s in ss for w in s.dropouts]
    at = np.cumsum([0, *[len(s.dropouts) for s in ss]])
    vel = [names.index(c) for c in ("u", "v", "w") if c in names]
    ix, iy = (names.index("x"), names.index("y")) if {"x", "y"} <= set(names) else (-1, -1)
    return "\n".join([
        f"#define NS {len(ss)}", f"#define MMAX {max(s.size for s in ss)}",
        f"#define SEED {int(setup.seed)}ULL", f"#define INPUT_NOISE {float_literal(setup.input_noise)}",
        f"#define IX {ix}", f"#define IY {iy}", f"#define N_VEL {len(vel)}",
        f"static const int VEL[{max(1, len(vel))}] = {{{c_ints(vel)}}};",
        f"static const double RATE[NS] = {{{c_doubles([s.rate for s in ss])}}};",
        f"static const double NOISE_STD[NS] = {{{c_doubles([s.noise_std for s in ss])}}};",
        f"static const double BIAS_STD[NS] = {{{c_doubles([s.bias_std for s in ss])}}};",
        f"static const double BIAS_WALK[NS] = {{{c_doubles([s.bias_walk for s in ss])}}};",
        f"static const int BIASED[NS] = {{{c_ints([s.spec.biased for s in ss])}}};",
        f"static const int COMPASS_KIND[NS] = {{{c_ints([s.spec.angular for s in ss])}}};",
        f"static const int DROP_AT[NS + 1] = {{{c_ints(at)}}}; /* sensor k's: DROPS[DROP_AT[k]..] */",
        f"static const double DROPS[{max(2, 2 * len(drops))}] = "
        f"{{{c_doubles([v for w in drops for v in w] or [0.0, 0.0])}}}; /* [start, end) s */",
        "static const char *const SENSOR_NAMES[NS] = {"
        + ", ".join(f'"{s.name}"' for s in ss) + "};",
    ])  # fmt: skip


def _closed_loop(o: Ocp, P: str, command: str, setup: ClosedLoopSetup) -> str:
    names = o.model.ss.state_names
    what = (
        f"The scenario {comment_safe(setup.name)} in closed loop with {P}: prints one JSON object."
    )
    return render(
        "rbk_sym.codegen", "mpc_closed_loop.c.in", P=P, PU=P.upper(),
        preamble=preamble(what, command, notes=(NOTE,)).rstrip("\n"),
        steps=setup.steps, substeps=setup.plant_substeps, n_ref=setup.references.shape[0],
        x0=c_doubles(setup.x0), theta=c_doubles(setup.theta if o.dims.n_p else [0.0]),
        references=c_doubles(setup.references.T), Q=c_doubles(o.cost.Q), R=c_doubles(o.cost.R),
        state_names=", ".join(f'"{n}"' for n in o.model.ss.state_names),
        heading=-1 if o.model.heading is None else o.model.heading,
        with_est=int(bool(setup.sensors)), with_alloc=int(setup.failed is not None),
        with_sea=int(bool(setup.sea_section)), sea_section=setup.sea_section,
        failed=c_ints(setup.failed or (0,)), fail_at=float_literal(setup.fail_at),
        n_thrusters=len(setup.failed or (0,)), ix=names.index("x") if "x" in names else -1,
        iy=names.index("y") if "y" in names else -1,
        estimator_section=render(
            "rbk_sym.codegen", "closed_loop_est.c.in", P=P, PU=P.upper(),
            sensor_tables=_sensor_tables(o.model.ss.state_names, setup),
        ) if setup.sensors else "",
    )  # fmt: skip


def _file_scope_names(template: str) -> set[str]:
    """Identifiers a template declares at file scope (its lines that start a declaration)."""
    text = resources.files("rbk_sym.codegen").joinpath("templates", template).read_text()
    names: set[str] = set()
    for line in text.splitlines():
        if re.match(r"(static|void|int|double)\b", line):
            names |= set(re.findall(r"([A-Za-z_]\w*)\s*[\[(]", line.split("{")[0]))
    return names


def check_controller_prefix(prefix: str) -> str:
    """``prefix`` if the controller's names do not collide with ``closed_loop.c``'s.

    The example is the CMake target ``closed_loop`` and declares its own file-scope names
    (``x_init``, ``plant``, ...); ``ValueError`` names the first clash.
    """
    api = re.findall(r"\$\{P\}_(\w+)", resources.files("rbk_sym.codegen")
                     .joinpath("templates", "mpc.h.in").read_text())  # fmt: skip
    example = {"closed_loop", "main"}.union(*map(_file_scope_names, (
        "mpc_closed_loop.c.in", "closed_loop_est.c.in", "closed_loop_sea.c.in")))  # fmt: skip
    ours = {prefix} | {f"{prefix}_{a}" for a in api}
    clash = sorted(ours & example)
    if clash:
        raise ValueError(f"prefix: {prefix!r} makes {clash[0]!r}, a name of the example "
                         "closed_loop.c (or its CMake target); choose another")  # fmt: skip
    return prefix
