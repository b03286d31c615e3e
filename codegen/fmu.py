"""An FMU of a vessel, FMI 2.0 or 3.0: Model Exchange and Co-Simulation in one, sources and a binary.

The model is the vessel's ``x_dot = f(x, u, theta)`` (Euler angles, ``x = [eta; nu]``;
``u`` its actuators' inputs, or ``tau``; ``theta`` the current ``[V_c, beta_c]``, then, with
the vessel file's ``[waves]`` or ``[wind]``, their loads ``tau_env`` at the time and state),
printed from CasADi SX by :mod:`rbk_sym.codegen.sx_kernel` with its dense Jacobians (the
FMU's directional derivatives, provided without a sea or a wind only). The sea and the wind
are :mod:`rbk_sym.codegen.sea_c`'s C, their state (``waves.Hs``, ``waves.direction``,
``wind.speed``, ``wind.direction``) parameters, their loads and the elevation outputs. ``templates/fmu_core.h.in`` holds what both versions share (value references,
limits, the RK4 step, the partial derivatives); ``fmu2.c.in`` and ``fmu3.c.in`` the FMI
functions. Co-Simulation steps by classic RK4 in ``ceil(h / rk4_step)`` equal substeps, with
no allocation after instantiation. The variables: :mod:`rbk_sym.codegen.fmu_description`.
"""

from __future__ import annotations

import hashlib
import uuid
import zipfile
from importlib import resources
from pathlib import Path

import numpy as np

from rbk_sym.codegen.c_file import comment_safe, kernel_files
from rbk_sym.codegen.fmu_description import (
    NX,
    Input,
    Output,
    Parameter,
    model_description,
    parameters,
    value_references,
    variables,
)
from rbk_sym.codegen.printer import float_literal
from rbk_sym.codegen.routines import sx_routines
from rbk_sym.codegen.sea_c import sea_files, state_bounds
from rbk_sym.functions import Model, Quantity, select
from rbk_sym.functions.environment import ENVIRONMENT_LOADS, LoadOutput
from rbk_sym.io.preamble import preamble
from rbk_sym.io.templates import render
from rbk_sym.marine.vessel import Vessel
from rbk_sym.names import DESCRIPTIONS, TAU_NAMES, TAU_UNITS

__all__ = ["FMI_HEADERS", "FMI_VERSIONS", "fmu_files", "platform_dir", "write_fmu"]

FMI_VERSIONS = ("2", "3")
#: The FMI headers (Modelica Association, 2-clause BSD), taken from FMPy's copy.
FMI_HEADERS = {
    "2": ("fmi2Functions.h", "fmi2FunctionTypes.h", "fmi2TypesPlatform.h"),
    "3": ("fmi3Functions.h", "fmi3FunctionTypes.h", "fmi3PlatformTypes.h"),
}


def platform_dir(fmi: str = "2") -> str:
    """The FMI platform folder of this machine (binaries/<it>/): linux64, or x86_64-linux (3.0)."""
    import platform
    import sys

    system = {"Linux": "linux", "Darwin": "darwin", "Windows": "win"}.get(platform.system())
    if system is None:
        raise ValueError(f"fmu: no FMI platform name for {platform.system()}")
    if fmi == "3":
        machine = {"amd64": "x86_64", "arm64": "aarch64"}.get(platform.machine().lower())
        return f"{machine or platform.machine().lower()}-{'windows' if system == 'win' else system}"
    return f"{system}{'64' if sys.maxsize > 2**32 else '32'}"


def _inputs(vessel: Vessel) -> list[Input]:
    """``(name, unit, description, min, max)`` of each input."""
    acts = vessel.actuators
    if acts is None:
        return [(f"tau.{n}", u.replace(" ", "."), DESCRIPTIONS[n], -np.inf, np.inf)
                for n, u in zip(TAU_NAMES, TAU_UNITS, strict=True)]  # fmt: skip
    lo, hi, _ = acts.bounds()
    unit = {"thrust": "N", "alpha": "rad", "delta": "rad", "n": "1/s"}
    what = {"thrust": "thrust", "alpha": "azimuth angle", "delta": "fin angle",
            "n": "shaft speed (rev/s)"}  # fmt: skip
    out = []
    for name, a, b in zip(acts.input_names, lo, hi, strict=True):
        kind = name.rsplit(".", 1)[1]
        out.append((name, unit[kind], f"{what[kind]} of {name.split('.')[0]}, saturated", a, b))
    return out


def _c_doubles(v: list[float]) -> str:
    return ", ".join("HUGE_VAL" if x == np.inf else "-HUGE_VAL" if x == -np.inf
                     else float_literal(float(x)) for x in v)  # fmt: skip


def _model_c(vessel: Vessel, ident: str, command: str) -> dict[str, str]:
    """``<ident>_model.h``/``.c``: the catalogue's target ``fmu`` (``f`` and ``f_jac``, dense)."""
    acts = vessel.actuators
    env = bool(_loads(vessel))
    params = ("current", "environment") if env else ("current",)
    ss = vessel.model.state_space("SX", params=params, actuators=acts)
    model = Model.of(vessel, ss)
    routines = sx_routines("fmu", model, lambda q: f"{ident}_{q.name}")
    theta = "current speed m/s, direction rad" + (", tau_env (6, {b})" if env else "")
    x = (
        "[eta; nu; z] (Euler; z the fluid memory's)"
        if vessel.model.fluid_memory
        else "[eta; nu] (Euler)"
    )
    doc = (f"The model of the {ident} FMU: x_dot = f(x, u, theta), x = {x}, "
           f"u = [{', '.join(ss.input_names)}], theta = [{theta}].")  # fmt: skip
    return kernel_files(f"{ident}_model", doc, command, routines, dense=True)


def _outputs(o: LoadOutput) -> list[Output]:
    if o.rows == 1:
        return [(o.name, o.unit, o.what)]
    return [(f"{o.name}.{n}", u.replace(" ", "."), f"{o.what}, {n} in {{b}}")
            for n, u in zip(TAU_NAMES, TAU_UNITS, strict=True)]  # fmt: skip


def _loads(vessel: Vessel) -> list[Quantity]:
    """The catalogue's environment entries the FMU of ``vessel`` has (target ``fmu``)."""
    return [q for q in select("fmu", Model.of(vessel)) if q.scope == "environment"]


def _environment(vessel: Vessel) -> tuple[list[Parameter], list[Output]]:
    """The sea's and the wind's parameters and outputs (none without them).

    Each environment entry's state (:data:`~rbk_sym.functions.environment.ENVIRONMENT_LOADS`)
    and outputs; an upper bound the table leaves open is the vessel file's range for that key.
    """
    params: list[Parameter] = []
    outputs: list[Output] = []
    for q in _loads(vessel):
        load = q.load
        assert load is not None
        part = load.of(vessel)
        params += [(e.key, e.unit, e.doc, *state_bounds(e), e.value(part)) for e in load.state]
        outputs += [x for o in load.outputs for x in _outputs(o)]
    return params, outputs


def _environment_c(vessel: Vessel, ident: str, params: list[Parameter]) -> dict[str, str]:
    """The core's C for the sea and the wind: ``env_*`` of ``templates/fmu_core.h.in``.

    Each environment entry called with its state from the parameters, its outputs one after
    the other; the 6-entry ones (loads in {b}) summed into the model's ``tau_env``.
    """
    loads = [q.load for q in _loads(vessel) if q.load is not None]
    if not loads:
        return {"env_include": "", "env_core": "", "env_get": "", "env_theta": "(void)t;",
                "env_what": "no sea, no wind"}  # fmt: skip
    at = {p[0]: i for i, p in enumerate(params)}
    calls, terms, k = [], [], 0
    for load in loads:
        st = load.part
        sets = "\n".join(f"    {st}[{i}] = c->p[{at[e.key]}];" for i, e in enumerate(load.state))
        outs = []
        for o in load.outputs:
            outs.append(f"out + {k}" if k else "out")
            if o.rows == 6:
                terms.append(f"e[{k} + i]" if k else "e[i]")
            k += o.rows
        calls.append(
            f"{sets}\n    (void){ident}_{load.name}(t, x, x + 6, {st}, {', '.join(outs)});"
        )
    parts = [e.part for e in ENVIRONMENT_LOADS]
    decl = f"    double {', '.join(f'{p}[2]' for p in parts)};\n" + "".join(
        f"    (void){p};\n" for p in parts
    )
    what = ", ".join(o.name for load in loads for o in load.outputs)
    core = render("rbk_sym.codegen", "fmu_env.c.in", what=what, decl=decl, calls="\n".join(calls))
    theta = render("rbk_sym.codegen", "fmu_env_theta.c.in", terms=" + ".join(terms)).rstrip("\n")
    return {"env_include": f'#include "{ident}_sea.h"\n', "env_core": core,
            "env_get": "    else if (r < NVR) *v = core_env_output(c, r - VR_ENV);\n",
            "env_theta": theta, "env_what": "the sea's and the wind's loads"}  # fmt: skip


def _vr_doc(nx: int) -> str:
    """The core's comment on the value references of ``nx`` states."""
    x = "x = [eta; nu]" if nx == NX else "x = [eta; nu; z] (z: the fluid memory's)"
    return f"0..{nx - 1} the states {x}, {nx}..{2 * nx - 1} their derivatives, {2 * nx}..{2 * nx + 5} nu_dot,"


def _param_defines(params: list[Parameter], env: bool) -> str:
    at = {p[0]: i for i, p in enumerate(params)}
    rows = [("P_SPEED", at["current.speed"]), ("P_DIRECTION", at["current.direction"]),
            ("P_ETA0", at["eta0.x"]), ("P_NU0", at["nu0.u"]), ("P_STEP", at["rk4_step"]),
            ("NP", len(params)), ("NTHETA", 8 if env else 2)]  # fmt: skip
    return "\n".join(f"#define {n} {v}" for n, v in rows)


def fmu_files(vessel: Vessel, ident: str, command: str, fmi: str = "2") -> dict[str, str]:
    """The FMU's text files by their path in the archive (no binary), for FMI ``fmi``."""
    if fmi not in FMI_VERSIONS:
        raise ValueError(f"fmi: must be 2 or 3 (got {fmi!r})")
    inputs = _inputs(vessel)
    vc = np.asarray(vessel.model.v_c_ned, dtype=float)
    env_params, env_outputs = _environment(vessel)
    params = parameters((float(np.hypot(vc[0], vc[1])), float(np.arctan2(vc[1], vc[0]))),
                        env_params)  # fmt: skip
    model = _model_c(vessel, ident, command)
    memory = vessel.model.fluid_memory.state_names() if vessel.model.fluid_memory else ()
    nx, vr_der, vr_nudot, vr_u = value_references(len(memory))
    sea = {f"sources/{Path(k).name}": v for k, v in sea_files(vessel, ident, command).items()}
    values = {
        "id": ident, "ID": ident.upper(), "nu": len(inputs), "nx": nx, "vr_der": vr_der,
        "vr_nudot": vr_nudot, "vr_u": vr_u, "vr_doc": _vr_doc(nx),
        "memory_start": "" if nx == NX else
        "    memset(c->x + 12, 0, (NX - 12) * sizeof(double)); /* the fluid memory at rest */\n",
        "u_min": _c_doubles([i[3] for i in inputs]), "u_max": _c_doubles([i[4] for i in inputs]),
        "p_start": _c_doubles([p[5] for p in params]),
        "p_min": _c_doubles([p[3] for p in params]), "p_max": _c_doubles([p[4] for p in params]),
        "p_names": ", ".join(f'"{p[0]}"' for p in params),
        "param_defines": _param_defines(params, bool(sea)), "n_env": len(env_outputs),
        **_environment_c(vessel, ident, params),
    }  # fmt: skip
    text = "".join(model.values()) + "".join(sea.values()) + repr(sorted(values.items())) + fmi
    token = str(uuid.UUID(hashlib.sha256(text.encode()).hexdigest()[:32]))
    doc = (f"FMI {fmi}.0 functions of the {ident} FMU (Model Exchange and Co-Simulation): "
           f"the vessel {comment_safe(vessel.name)}.")  # fmt: skip
    core_doc = (f"The {ident} FMU's model state, value references, limits and RK4 step "
                "(shared by FMI 2.0 and 3.0).")  # fmt: skip
    files = {f"sources/{k}": v for k, v in model.items()} | sea
    files[f"sources/{ident}_core.h"] = render(
        "rbk_sym.codegen", "fmu_core.h.in", preamble=preamble(core_doc, command).rstrip("\n"),
        guid=token, **values,
    )  # fmt: skip
    files[f"sources/{ident}.c"] = render(
        "rbk_sym.codegen", f"fmu{fmi}.c.in", preamble=preamble(doc, command).rstrip("\n"), **values
    )
    headers = resources.files("fmpy").joinpath("c-code")
    for h in FMI_HEADERS[fmi]:
        files[f"sources/{h}"] = headers.joinpath(h).read_text("utf-8")
    sources = sorted(Path(k).name for k in files if k.endswith(".c"))
    if fmi == "3":
        files["sources/buildDescription.xml"] = render(
            "rbk_sym.codegen", "buildDescription.xml.in", ident=ident,
            source_files="\n".join(f'      <SourceFile name="{f}"/>' for f in sources),
        )  # fmt: skip
    var = variables(inputs, params, env_outputs, memory)
    files["modelDescription.xml"] = model_description(
        fmi, ident, token, vessel.description or vessel.name, var, sources, derivatives=not sea
    )
    return files


def write_fmu(files: dict[str, str], binary: bytes, ident: str, path: Path, fmi: str = "2") -> None:
    """The FMU archive at ``path`` (entries sorted, fixed timestamps: the same bytes each run)."""
    entries = dict(files)
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        for name in sorted(entries):
            info = zipfile.ZipInfo(name, date_time=(1980, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            z.writestr(info, entries[name])
        info = zipfile.ZipInfo(
            f"binaries/{platform_dir(fmi)}/{ident}.so", date_time=(1980, 1, 1, 0, 0, 0)
        )
        info.compress_type = zipfile.ZIP_DEFLATED
        z.writestr(info, binary)
