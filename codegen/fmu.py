"""An FMI 2.0 FMU of a vessel: Model Exchange and Co-Simulation in one, sources and a binary.

The model is the vessel's ``x_dot = f(x, u, theta)`` (Euler angles, ``x = [eta; nu]``;
``u`` its actuators' inputs, or ``tau``; ``theta`` the current ``[V_c, beta_c]``), printed
from CasADi SX by :mod:`codegen.sx_kernel` with its dense Jacobians (the FMU's directional
derivatives). ``templates/fmu2.c.in`` holds the FMI functions; Co-Simulation steps by classic
RK4 in ``ceil(h / rk4_step)`` equal substeps, with no allocation after instantiation.

Variables (``modelDescription.xml``), value references in this order: the 12 states (outputs),
their derivatives, ``nu_dot`` (outputs), the inputs, then the parameters ``current.speed``
(m/s, 0 to 20), ``current.direction`` (rad, where the current goes in {n}), ``eta0``,
``nu0`` (the initial state) and ``rk4_step`` (s). Names, units and descriptions come from
:mod:`rbk_sym.names` and the vessel's actuators.
"""

from __future__ import annotations

import hashlib
import uuid
import zipfile
from importlib import resources
from pathlib import Path
from xml.sax.saxutils import quoteattr

import casadi as ca
import numpy as np

from codegen.printer import float_literal
from codegen.sx_kernel import sx_kernel
from rbk_sym.io.preamble import preamble
from rbk_sym.io.templates import render
from rbk_sym.io.vessel import Vessel
from rbk_sym.names import (
    DESCRIPTIONS,
    ETA_NAMES,
    ETA_UNITS,
    NU_NAMES,
    NU_UNITS,
    TAU_NAMES,
    TAU_UNITS,
)

__all__ = ["FMI_HEADERS", "fmu_files", "platform_dir", "write_fmu"]

#: The FMI 2.0 headers (Modelica Association, 2-clause BSD), taken from FMPy's copy.
FMI_HEADERS = ("fmi2Functions.h", "fmi2FunctionTypes.h", "fmi2TypesPlatform.h")
#: Units in modelDescription.xml: name -> SI base-unit exponents
_UNITS = {
    "m": {"m": 1}, "rad": {"rad": 1}, "m/s": {"m": 1, "s": -1}, "rad/s": {"rad": 1, "s": -1},
    "m/s2": {"m": 1, "s": -2}, "rad/s2": {"rad": 1, "s": -2}, "N": {"kg": 1, "m": 1, "s": -2},
    "N.m": {"kg": 1, "m": 2, "s": -2}, "s": {"s": 1}, "1/s": {"s": -1},
}  # fmt: skip


def platform_dir() -> str:
    """The FMI platform folder of this machine (binaries/<it>/)."""
    import platform
    import sys

    bits = "64" if sys.maxsize > 2**32 else "32"
    system = {"Linux": "linux", "Darwin": "darwin", "Windows": "win"}.get(platform.system())
    if system is None:
        raise ValueError(f"fmu: no FMI platform name for {platform.system()}")
    return f"{system}{bits}"


#: An input: name, unit, description, lower and upper limit
Input = tuple[str, str, str, float, float]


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
    acts = vessel.actuators
    ss = vessel.model.state_space("SX", params=("current",), actuators=acts)
    x, u, th = ca.SX.sym("x", 12), ca.SX.sym("u", ss.n_u), ca.SX.sym("theta", 2)
    f = ss.f(x, u, th)
    k_f = sx_kernel(ca.Function("f", [x, u, th], [f]), ["x", "u", "theta"], ["f"])
    jac = ca.Function("f_jac", [x, u, th], [f, ca.jacobian(f, x), ca.jacobian(f, u)])
    k_j = sx_kernel(jac, ["x", "u", "theta"], ["f", "jx", "ju"])
    doc = (f"The model of the {ident} FMU: x_dot = f(x, u, theta), x = [eta; nu] (Euler), "
           f"u = [{', '.join(ss.input_names)}], theta = [current speed m/s, direction rad].")  # fmt: skip
    sig = "const double *x, const double *u, const double *theta"
    h = "\n".join([
        preamble(doc, command).rstrip("\n"), f"#ifndef {ident.upper()}_MODEL_H",
        f"#define {ident.upper()}_MODEL_H", "",
        f"/* x_dot ({k_f.flops} flops). */", f"void {ident}_f({sig}, double *f);",
        "/* x_dot and its dense Jacobians d f/d x (12x12) and d f/d u (12 x nu), column-major. */",
        f"void {ident}_f_jac({sig}, double *f, double *jx, double *ju);", "", "#endif", "",
    ])  # fmt: skip
    body = lambda k: "\n".join("    " + ln for ln in k.lines)  # noqa: E731
    c = "\n".join([
        preamble(doc, command).rstrip("\n"), f'#include "{ident}_model.h"', "",
        "#include <math.h>", "", f"void {ident}_f({sig}, double *f) {{", body(k_f), "}", "",
        f"void {ident}_f_jac({sig}, double *f, double *jx, double *ju) {{", body(k_j), "}", "",
    ])  # fmt: skip
    return {f"{ident}_model.h": h, f"{ident}_model.c": c}


def _variable(vr: int, name: str, causality: str, description: str, unit: str,
              extra: str = "", child: str = "<Real/>") -> str:  # fmt: skip
    attrs = f'name={quoteattr(name)} valueReference="{vr}" description={quoteattr(description)}'
    real = child.replace("<Real", f'<Real unit="{unit}"', 1) if unit else child
    return f'    <ScalarVariable {attrs} causality="{causality}"{extra}>\n      {real}\n    </ScalarVariable>'


def _variables(inputs: list[Input], p_start: list[float]) -> list[str]:
    """The ScalarVariables in value-reference order (see the module's docstring)."""
    states = [(f"eta.{n}", u, DESCRIPTIONS[n]) for n, u in zip(ETA_NAMES, ETA_UNITS, strict=True)]
    states += [(f"nu.{n}", u, DESCRIPTIONS[n]) for n, u in zip(NU_NAMES, NU_UNITS, strict=True)]
    dunit = {"m": "m/s", "rad": "rad/s", "m/s": "m/s2", "rad/s": "rad/s2"}
    var: list[str] = []
    for i, (n, u, d) in enumerate(states):
        var.append(
            _variable(i, n, "output", d, u, ' variability="continuous" initial="calculated"')
        )
    for i, (n, u, _) in enumerate(states):
        var.append(_variable(12 + i, f"der({n})", "local", f"time derivative of {n}", dunit[u],
                             ' variability="continuous" initial="calculated"',
                             f'<Real derivative="{i + 1}"/>'))  # fmt: skip
    for i, (n, u) in enumerate(zip(NU_NAMES, NU_UNITS, strict=True)):
        var.append(_variable(24 + i, f"nu_dot.{n}", "output", f"acceleration d{n}/dt in {{b}}",
                             dunit[u], ' variability="continuous" initial="calculated"'))  # fmt: skip
    vr = 30
    for n, u, d, lo, hi in inputs:
        bounds = (f' min="{float_literal(lo)}"' if np.isfinite(lo) else "") + (
            f' max="{float_literal(hi)}"' if np.isfinite(hi) else ""
        )
        var.append(_variable(vr, n, "input", d, u, ' variability="continuous"',
                             f'<Real start="0.0"{bounds}/>'))  # fmt: skip
        vr += 1
    params = [
        ("current.speed", "m/s", "current speed (constant in {n})", ' min="0.0" max="20.0"'),
        ("current.direction", "rad", "direction the current goes in {n}, from North", ""),
    ]
    params += [
        (f"eta0.{n}", u, f"initial {DESCRIPTIONS[n]}", "")
        for n, u in zip(ETA_NAMES, ETA_UNITS, strict=True)
    ]
    params += [
        (f"nu0.{n}", u, f"initial {DESCRIPTIONS[n]}", "")
        for n, u in zip(NU_NAMES, NU_UNITS, strict=True)
    ]
    params += [
        ("rk4_step", "s", "co-simulation: the largest RK4 substep", ' min="1e-9" max="10.0"')
    ]
    for (n, u, d, b), start in zip(params, p_start, strict=True):
        var.append(_variable(vr, n, "parameter", d, u, ' variability="fixed" initial="exact"',
                             f'<Real start="{float_literal(start)}"{b}/>'))  # fmt: skip
        vr += 1
    return var


def _model_description(
    vessel: Vessel, ident: str, guid: str, inputs: list[Input], p_start: list[float]
) -> str:
    var = _variables(inputs, p_start)
    units = "\n".join(
        f'    <Unit name="{k}"><BaseUnit {" ".join(f"{a}={chr(34)}{e}{chr(34)}" for a, e in v.items())}/></Unit>'
        for k, v in _UNITS.items())  # fmt: skip
    src = f'      <SourceFiles>\n        <File name="{ident}.c"/>\n        <File name="{ident}_model.c"/>\n      </SourceFiles>'
    outputs = "\n".join(f'      <Unknown index="{i}"/>' for i in [*range(1, 13), *range(25, 31)])
    ders = "\n".join(f'      <Unknown index="{i}"/>' for i in range(13, 25))
    init = "\n".join(f'      <Unknown index="{i}"/>' for i in range(1, 31))
    desc = vessel.description or vessel.name
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName={quoteattr(ident)} guid="{guid}"
  description={quoteattr(f"{desc}: M nu_dot + C(nu) nu + D(nu) nu + g(eta) = tau in 6 DOF (rbk-sym)")}
  generationTool="rbk-sym" variableNamingConvention="structured" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="{ident}" providesDirectionalDerivative="true">
{src}
  </ModelExchange>
  <CoSimulation modelIdentifier="{ident}" canHandleVariableCommunicationStepSize="true" providesDirectionalDerivative="true">
{src}
  </CoSimulation>
  <UnitDefinitions>
{units}
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="errors: out-of-range values, a diverged state"/>
    <Category name="logAll" description="everything"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="60.0" stepSize="0.01"/>
  <ModelVariables>
{chr(10).join(var)}
  </ModelVariables>
  <ModelStructure>
    <Outputs>
{outputs}
    </Outputs>
    <Derivatives>
{ders}
    </Derivatives>
    <InitialUnknowns>
{init}
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"""


def fmu_files(vessel: Vessel, ident: str, command: str) -> dict[str, str]:
    """The FMU's text files by their path in the archive (no binary)."""
    inputs = _inputs(vessel)
    vc = np.asarray(vessel.model.v_c_ned, dtype=float)
    p_start = [float(np.hypot(vc[0], vc[1])), float(np.arctan2(vc[1], vc[0])), *[0.0] * 12, 0.01]
    model = _model_c(vessel, ident, command)
    fmu_c_values = {
        "id": ident, "nu": len(inputs),
        "u_min": _c_doubles([i[3] for i in inputs]), "u_max": _c_doubles([i[4] for i in inputs]),
        "p_start": _c_doubles(p_start),
    }  # fmt: skip
    text = "".join(model.values()) + repr(sorted(fmu_c_values.items()))
    guid = str(uuid.UUID(hashlib.sha256(text.encode()).hexdigest()[:32]))
    doc = (f"FMI 2.0 functions of the {ident} FMU (Model Exchange and Co-Simulation): "
           f"the vessel {vessel.name}.")  # fmt: skip
    fmu_c = render("codegen", "fmu2.c.in", preamble=preamble(doc, command).rstrip("\n"),
                   guid=guid, **fmu_c_values)  # fmt: skip
    headers = resources.files("fmpy").joinpath("c-code")
    files = {f"sources/{k}": v for k, v in model.items()}
    files[f"sources/{ident}.c"] = fmu_c
    for h in FMI_HEADERS:
        files[f"sources/{h}"] = headers.joinpath(h).read_text("utf-8")
    files["modelDescription.xml"] = _model_description(vessel, ident, guid, inputs, p_start)
    return files


def write_fmu(files: dict[str, str], binary: bytes, ident: str, path: Path) -> None:
    """The FMU archive at ``path`` (entries sorted, fixed timestamps: the same bytes each run)."""
    entries = dict(files)
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        for name in sorted(entries):
            info = zipfile.ZipInfo(name, date_time=(1980, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            z.writestr(info, entries[name])
        info = zipfile.ZipInfo(
            f"binaries/{platform_dir()}/{ident}.so", date_time=(1980, 1, 1, 0, 0, 0)
        )
        info.compress_type = zipfile.ZIP_DEFLATED
        z.writestr(info, binary)
