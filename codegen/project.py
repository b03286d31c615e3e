"""``rbk-sym generate``: the whole C tree for one vessel, written safely.

Layout of ``DIR``: ``include/rbk.h``, ``src/rbk.c`` (parametric in ``p``),
``include/<prefix>.h``, ``src/<prefix>.c`` (specialized), ``include/<prefix>_linear_model.h``,
``linear_model.json``, ``CMakeLists.txt``, ``examples/simulate.c``, the verification report
and ``.rbk-sym-manifest`` (the files a run generated, so the next run replaces only those).
"""

from __future__ import annotations

import keyword
import re
from collections.abc import Callable
from dataclasses import dataclass

import casadi as ca
import numpy as np

from rbk_sym.codegen.c_file import comment_safe, render_header, render_source
from rbk_sym.codegen.parametric import parametric_library
from rbk_sym.codegen.routines import library_routines
from rbk_sym.codegen.sea_c import sea_files
from rbk_sym.functions import Model
from rbk_sym.io.jsonout import dumps as json_dumps
from rbk_sym.io.preamble import COLUMN_MAJOR, preamble, regenerate_command
from rbk_sym.io.templates import render
from rbk_sym.io.vessel import DEFAULT_VESSEL, Vessel
from rbk_sym.marine.linearize import CraftLinearModel, linearize, trim_linear_model
from rbk_sym.names import NU_NAMES, TAU_NAMES
from rbk_sym.rigid.linear import zoh

__all__ = [
    "ExampleRun",
    "default_prefix",
    "example_run",
    "generate_files",
    "linear_model",
    "validate_prefix",
]

_IDENT = re.compile(r"[A-Za-z][A-Za-z0-9_]*", re.ASCII)
_C_KEYWORDS = frozenset(
    "auto break case char const continue default do double else enum extern float for goto if "
    "inline int long register restrict return short signed sizeof static struct switch typedef "
    "union unsigned void volatile while".split()
)
#: Names that would clash, compared case-insensitively (case-insensitive file systems):
#: ``rbk`` (``rbk.h``, ``RBK_H``), the C standard headers (``<prefix>.h`` is on the include
#: path) and CMake's reserved targets (the library target is named ``<prefix>``).
_RESERVED = frozenset(
    "rbk assert complex ctype errno fenv float inttypes iso646 limits locale math setjmp signal "
    "stdalign stdarg stdatomic stdbool stddef stdint stdio stdlib stdnoreturn string tgmath "
    "threads time uchar wchar wctype casadi all clean help install test package package_source "
    "edit_cache rebuild_cache depend list_install_components all_build zero_check run_tests".split()
)
#: Longest prefix: file names (``<prefix>_linear_model.h``) and identifiers stay portable.
MAX_PREFIX = 64


def default_prefix(vessel_name: str) -> str:
    """``rbk_<vessel name>`` made a valid prefix (lower case ASCII, one ``_`` for each run of the rest)."""
    s = re.sub(r"[^a-z0-9]+", "_", vessel_name.lower(), flags=re.ASCII).strip("_")
    return f"rbk_{s}"[:MAX_PREFIX].rstrip("_") if s else "rbk_vessel"


def validate_prefix(prefix: str) -> str:
    """``prefix`` if it is a valid C prefix for the generated names, else ``ValueError``.

    A letter, then letters, digits and single ``_`` (a leading underscore is reserved in C), not
    ending in ``_``, at most :data:`MAX_PREFIX` characters, not a C keyword and not one of the
    reserved names.
    """
    if not isinstance(prefix, str) or not _IDENT.fullmatch(prefix):
        raise ValueError(
            f"prefix: must be a letter followed by letters, digits or _ (got {prefix!r})"
        )
    if len(prefix) > MAX_PREFIX:
        raise ValueError(f"prefix: at most {MAX_PREFIX} characters (got {len(prefix)})")
    if "__" in prefix or prefix.endswith("_"):
        raise ValueError(
            f"prefix: must not hold __ or end in _ (got {prefix!r}): <prefix>_<name> would, and "
            "C++ reserves such names and CasADi refuses them"
        )
    if prefix in _C_KEYWORDS or keyword.iskeyword(prefix):
        raise ValueError(f"prefix: {prefix!r} is a keyword")
    if prefix.lower() in _RESERVED:
        raise ValueError(
            f"prefix: {prefix!r} is reserved (it clashes with rbk.h, a C standard header or a "
            "CMake target, also on case-insensitive file systems)"
        )
    return prefix


def _number(x: float) -> str:
    """The shortest text that reads back as ``x`` (``1`` for 1.0)."""
    r = repr(float(x))
    return r[:-2] if r.endswith(".0") else r


def _command(vessel: Vessel, prefix: str, U: float, dt: float) -> str:
    """The command that writes these files again (into its ``--out DIR``)."""
    default = vessel.shipped == DEFAULT_VESSEL.removesuffix(".toml")
    name = None if default else (vessel.shipped or vessel.source)
    opts = {"--vessel": name, "--prefix": prefix, "--U": _number(U), "--dt": _number(dt)}
    return regenerate_command("generate", opts, "DIR")


def _c_array(name: str, a: np.ndarray) -> str:
    vals = ", ".join(f"{x + 0.0:.17g}" for x in np.asarray(a, dtype=float).T.reshape(-1))
    return f"static const double {name}[{a.size}] = {{{vals}}};"


def linear_model(vessel: Vessel, U: float, dt: float) -> tuple[np.ndarray, ...]:
    """``C*_RB``, ``A``, ``B``, ``A_d``, ``B_d`` of the rigid body at ``U`` and ``dt``.

    ``ValueError`` naming ``U`` or ``dt`` when they do not fit in double precision; cheap, so
    ``generate`` checks it before its work.
    """
    b = vessel.body
    with np.errstate(all="ignore"):
        C_lin = np.asarray(b.C_RB_lin(U), dtype=float)
        A, B = (np.asarray(x, dtype=float) for x in b.linss(U))
    if not (np.all(np.isfinite(C_lin)) and np.all(np.isfinite(A))):
        raise ValueError(f"U: {U!r} m/s: the linearized model C*_RB = M_RB L U overflows")
    Ad, Bd = zoh(A, B, dt)
    return C_lin, A, B, Ad, Bd


def _linear(
    vessel: Vessel, prefix: str, U: float, dt: float, banner_cmd: str, craft: CraftLinearModel
) -> dict[str, str]:
    C_lin, A, B, Ad, Bd = linear_model(vessel, U, dt)
    data = {
        "generated_by": f"rbk-sym: {banner_cmd}",
        "vessel": vessel.name,
        "U": U,
        "dt": dt,
        "states": list(NU_NAMES),
        "inputs": list(TAU_NAMES),
        "model": "nu_dot = A nu + B tau about nu_0 = [U, 0, 0, 0, 0, 0]; nu[k+1] = A_d nu[k] + B_d tau[k] (zero-order hold)",
        "matrices_are": "lists of rows",
        "C_RB_lin": (C_lin + 0.0).tolist(),
        "A": (A + 0.0).tolist(),
        "B": (B + 0.0).tolist(),
        "A_d": (Ad + 0.0).tolist(),
        "B_d": (Bd + 0.0).tolist(),
        "craft": craft.to_json(dt),
    }
    guard = f"{prefix.upper()}_LINEAR_MODEL_H"
    what = (
        f"Linear model of vessel {comment_safe(vessel.name)} about nu_0 = [U, 0, 0, 0, 0, 0], "
        f"U = {U:g} m/s, dt = {dt:g} s."
    )
    notes = (
        "States nu = [u, v, w, p, q, r], inputs tau = [X, Y, Z, K, M, N]; nu_dot = A nu + B tau,",
        "nu[k+1] = A_d nu[k] + B_d tau[k] (exact zero-order hold).",
        COLUMN_MAJOR,
    )
    arrays = [(f"{prefix}_C_RB_lin", C_lin), (f"{prefix}_A", A), (f"{prefix}_B", B),
              (f"{prefix}_A_d", Ad), (f"{prefix}_B_d", Bd)]  # fmt: skip
    header = render(
        "rbk_sym.codegen", "linear_model.h.in", preamble=preamble(what, banner_cmd, notes=notes),
        guard=guard, PREFIX=prefix.upper(), U=repr(U), dt=repr(dt),
        arrays="\n".join(_c_array(n, a) for n, a in arrays),
    )  # fmt: skip
    return {
        "linear_model.json": json_dumps(data) + "\n",
        f"include/{prefix}_linear_model.h": header,
    }


def _cmake(prefix: str, cmd: str, sea: bool = False) -> str:
    what = f"CMake build of {prefix}: static and shared libraries and, as the top project, the example."
    return render(
        "rbk_sym.codegen",
        "CMakeLists.txt.in",
        preamble=preamble(what, cmd, "hash"),
        prefix=prefix,
        sea_sources=f" src/{prefix}_sea.c" if sea else "",
    )


#: The example runs this long (s) in RK4 steps of SIM_DT (s).
SIM_T, SIM_DT = 20.0, 0.01
#: The actuators that propel a craft; the example runs each at half its largest input.
PROPULSION = frozenset({"propeller", "screw"})


@dataclass(frozen=True)
class ExampleRun:
    """What ``examples/simulate.c`` integrates: a function of the C library and its input.

    From ``x0`` (Euler angles, at the origin surging at ``U``) for :data:`SIM_T` s. A craft
    with actuators runs ``<prefix>_xdot_u`` with each propeller and screw at half its upper
    input bound and every other input at zero (straight ahead); one without runs
    ``<prefix>_xdot`` under the trim force of ``2 U`` (it speeds up towards ``2 U``; a rigid
    body with no hull forces has a zero trim force and keeps ``U``).
    """

    function: str
    input: str
    values: tuple[float, ...]
    x0: tuple[float, ...]
    doc: str


def example_run(vessel: Vessel, U: float) -> ExampleRun:
    """The generated example's run for ``vessel`` at ``U`` (m/s)."""
    x0 = (0.0,) * 6 + (float(U),) + (0.0,) * (5 + vessel.model.n_memory)  # a memory at rest
    act = vessel.actuators
    if act is not None:
        kinds = [a.kind for a in act.items for _ in range(a.n_inputs)]
        hi = act.bounds()[1]
        u = tuple(float(h) / 2 if k in PROPULSION and np.isfinite(h) else 0.0
                  for k, h in zip(kinds, hi, strict=True))  # fmt: skip
        names = ", ".join(act.input_names)
        doc = f"u = [{names}]: each propeller and screw at half its largest input, the rest 0"
        return ExampleRun("xdot_u", "u", u, x0, doc)
    u0 = trim_linear_model(vessel.model, ca.SX(2.0 * U))[2]
    tau = tuple(float(v) + 0.0 for v in np.array(ca.evalf(u0)).ravel())
    if not all(np.isfinite(tau)):
        raise ValueError(f"U: {U!r} m/s: the example's trim force at 2 U overflows")
    doc = f"tau = [X Y Z K M N] (N, N m): the trim force at {_number(2 * U)} m/s"
    return ExampleRun("xdot", "tau", tau, x0, doc)


def _simulate(vessel: Vessel, prefix: str, U: float, cmd: str) -> str:
    run = example_run(vessel, U)
    name = comment_safe(vessel.name)
    what = (f"Integrates vessel {name} ({prefix}_{run.function}, the whole model) with RK4 for "
            f"{SIM_T:g} s from surge at {_number(U)} m/s under a constant input; prints eta and nu.")  # fmt: skip
    lit = lambda v: ", ".join(repr(float(x)) for x in v)  # noqa: E731  (shortest exact)
    return render(
        "rbk_sym.codegen", "simulate.c.in", preamble=preamble(what, cmd, notes=(COLUMN_MAJOR,)),
        prefix=prefix, function=run.function, input=run.input, n_input=len(run.values),
        input_values=lit(run.values), input_doc=comment_safe(run.doc), x0=lit(run.x0),
        U=_number(U), dt=repr(SIM_DT), steps=round(SIM_T / SIM_DT), nx=len(run.x0),
        state_doc="x = [eta; nu] (Euler angles)" if len(run.x0) == 12 else
        "x = [eta; nu; z] (Euler angles; z the fluid memory's states, at rest)",
    )  # fmt: skip


def generate_files(
    vessel: Vessel,
    prefix: str,
    U: float,
    dt: float,
    report: dict[str, str] | None = None,
    progress: Callable[[str], None] | None = None,
) -> tuple[dict[str, str], dict[str, int]]:
    """Every generated file (relative path -> text) and the flops of each function.

    ``progress(phase)`` is called as each phase starts (the parametric library, the
    vessel's library, the files).
    """
    say = progress or (lambda _: None)
    validate_prefix(prefix)
    cmd = _command(vessel, prefix, U, dt)
    name = comment_safe(vessel.name)
    say("the parametric library rbk_*")
    files: dict[str, str] = {}
    files["include/rbk.h"], files["src/rbk.c"], flops = parametric_library(cmd)
    say(f"the library of {name}, {prefix}_*")
    lin = linearize(vessel.model, U)
    ves = library_routines(prefix, Model.of(vessel), U)
    say("printing C")
    what = f"Rigid-body kinetics specialized to vessel {name} (constants folded in)."
    files[f"include/{prefix}.h"] = render_header(f"{prefix.upper()}_H", what, cmd, ves)
    src, f2 = render_source(f"{prefix}.h", what, cmd, ves)
    files[f"src/{prefix}.c"] = src
    flops |= f2
    files |= _linear(vessel, prefix, U, dt, cmd, lin)
    sea = sea_files(vessel, prefix, cmd)
    files |= sea
    files["CMakeLists.txt"] = _cmake(prefix, cmd, bool(sea))
    files["examples/simulate.c"] = _simulate(vessel, prefix, U, cmd)
    files |= report or {}
    return files, flops
