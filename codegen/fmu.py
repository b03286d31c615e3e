"""An FMU of a vessel, FMI 2.0 or 3.0: Model Exchange and Co-Simulation in one, sources and a binary.

The model is the vessel's ``x_dot = f(x, u, theta)`` (Euler angles, ``x = [eta; nu]``;
``u`` its actuators' inputs, or ``tau``; ``theta`` the current ``[V_c, beta_c]``), printed
from CasADi SX by :mod:`rbk_sym.codegen.sx_kernel` with its dense Jacobians (the FMU's directional
derivatives). ``templates/fmu_core.h.in`` holds what both versions share (value references,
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
    VR_DER,
    VR_NUDOT,
    VR_U,
    Input,
    model_description,
    variables,
)
from rbk_sym.codegen.printer import float_literal
from rbk_sym.codegen.routines import sx_routines
from rbk_sym.functions import Model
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
    ss = vessel.model.state_space("SX", params=("current",), actuators=acts)
    model = Model(vessel.body, vessel.model, acts, ss)
    routines = sx_routines("fmu", model, lambda q: f"{ident}_{q.name}")
    doc = (f"The model of the {ident} FMU: x_dot = f(x, u, theta), x = [eta; nu] (Euler), "
           f"u = [{', '.join(ss.input_names)}], theta = [current speed m/s, direction rad].")  # fmt: skip
    return kernel_files(f"{ident}_model", doc, command, routines, dense=True)


def fmu_files(vessel: Vessel, ident: str, command: str, fmi: str = "2") -> dict[str, str]:
    """The FMU's text files by their path in the archive (no binary), for FMI ``fmi``."""
    if fmi not in FMI_VERSIONS:
        raise ValueError(f"fmi: must be 2 or 3 (got {fmi!r})")
    inputs = _inputs(vessel)
    vc = np.asarray(vessel.model.v_c_ned, dtype=float)
    p_start = [float(np.hypot(vc[0], vc[1])), float(np.arctan2(vc[1], vc[0])), *[0.0] * 12, 0.01]
    model = _model_c(vessel, ident, command)
    values = {
        "id": ident, "ID": ident.upper(), "nu": len(inputs), "nx": NX, "vr_der": VR_DER,
        "vr_nudot": VR_NUDOT, "vr_u": VR_U,
        "u_min": _c_doubles([i[3] for i in inputs]), "u_max": _c_doubles([i[4] for i in inputs]),
        "p_start": _c_doubles(p_start),
    }  # fmt: skip
    text = "".join(model.values()) + repr(sorted(values.items())) + fmi
    token = str(uuid.UUID(hashlib.sha256(text.encode()).hexdigest()[:32]))
    doc = (f"FMI {fmi}.0 functions of the {ident} FMU (Model Exchange and Co-Simulation): "
           f"the vessel {comment_safe(vessel.name)}.")  # fmt: skip
    core_doc = (f"The {ident} FMU's model state, value references, limits and RK4 step "
                "(shared by FMI 2.0 and 3.0).")  # fmt: skip
    files = {f"sources/{k}": v for k, v in model.items()}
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
    if fmi == "3":
        files["sources/buildDescription.xml"] = render(
            "rbk_sym.codegen", "buildDescription.xml.in", ident=ident
        )
    var = variables(inputs, p_start)
    files["modelDescription.xml"] = model_description(
        fmi, ident, token, vessel.description or vessel.name, var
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
