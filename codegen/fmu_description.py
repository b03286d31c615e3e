"""``modelDescription.xml`` of the vessel FMU, FMI 2.0 or 3.0, from one list of variables.

Value references (the same in both versions and in ``templates/fmu_core.h.in``): the 12
states ``x = [eta; nu]`` (outputs), their derivatives, ``nu_dot`` (outputs), the inputs, then
the parameters (:data:`Parameter`: ``current.speed`` (m/s, 0 to 20), ``current.direction``
(rad, where the current goes in {n}), with a sea ``waves.Hs`` and ``waves.direction``, with a
wind ``wind.speed`` and ``wind.direction``, then ``eta0``, ``nu0`` (the initial state) and
``rk4_step`` (s)), then the sea's and wind's loads and the wave elevation (outputs, with a sea
or a wind); FMI 3.0's independent variable ``time`` is the last. Names, units and
descriptions come from :mod:`rbk_sym.names` and the vessel's actuators.
"""

from __future__ import annotations

from dataclasses import dataclass
from xml.sax.saxutils import quoteattr

import numpy as np

from rbk_sym.codegen.printer import float_literal
from rbk_sym.io.templates import render
from rbk_sym.names import DESCRIPTIONS, ETA_NAMES, ETA_UNITS, NU_NAMES, NU_UNITS

__all__ = [
    "NX",
    "VR_DER",
    "VR_NUDOT",
    "VR_U",
    "Input",
    "Output",
    "Parameter",
    "Variable",
    "model_description",
    "parameters",
    "value_references",
    "variables",
]

#: The states; the first value references of their derivatives, of nu_dot and of the inputs
#: (the C core, ``templates/fmu_core.h.in``, is rendered with these) of a model without a
#: fluid memory; with one, :func:`value_references`
NX, VR_DER, VR_NUDOT, VR_U = 12, 12, 24, 30


def value_references(n_memory: int) -> tuple[int, int, int, int]:
    """``(NX, VR_DER, VR_NUDOT, VR_U)`` with a fluid memory's ``n_memory`` states after ``nu``."""
    nx = NX + n_memory
    return nx, nx, 2 * nx, 2 * nx + 6


#: Units in modelDescription.xml: name -> SI base-unit exponents
_UNITS = {
    "m": {"m": 1}, "rad": {"rad": 1}, "m/s": {"m": 1, "s": -1}, "rad/s": {"rad": 1, "s": -1},
    "m/s2": {"m": 1, "s": -2}, "rad/s2": {"rad": 1, "s": -2}, "N": {"kg": 1, "m": 1, "s": -2},
    "N.m": {"kg": 1, "m": 2, "s": -2}, "s": {"s": 1}, "1/s": {"s": -1},
}  # fmt: skip
_DER_UNIT = {"m": "m/s", "rad": "rad/s", "m/s": "m/s2", "rad/s": "rad/s2", "": ""}

#: An input: name, unit, description, lower and upper limit
Input = tuple[str, str, str, float, float]
#: A parameter: name, unit, description, lower and upper limit, start value
Parameter = tuple[str, str, str, float, float, float]
#: An output beyond the states and nu_dot: name, unit, description
Output = tuple[str, str, str]


@dataclass(kw_only=True, frozen=True)
class Variable:
    """One real variable of the FMU, in both versions' terms."""

    vr: int
    name: str
    causality: str
    variability: str
    description: str
    unit: str
    initial: str = ""
    start: float | None = None
    lo: float = -np.inf
    hi: float = np.inf
    #: the value reference of the state this is the derivative of
    derivative_of: int | None = None

    def identity(self) -> str:
        """Name, value reference, description, causality, variability, initial (both versions)."""
        out = f'name={quoteattr(self.name)} valueReference="{self.vr}"'
        out += f' description={quoteattr(self.description)} causality="{self.causality}"'
        out += f' variability="{self.variability}"'
        return out + (f' initial="{self.initial}"' if self.initial else "")

    def attributes(self) -> str:
        """The attributes FMI 2.0's ``<Real>`` and FMI 3.0's ``<Float64>`` share."""
        out = f' unit="{self.unit}"' if self.unit else ""
        out += f' start="{float_literal(self.start)}"' if self.start is not None else ""
        out += f' min="{float_literal(self.lo)}"' if np.isfinite(self.lo) else ""
        out += f' max="{float_literal(self.hi)}"' if np.isfinite(self.hi) else ""
        return out


def parameters(current: tuple[float, float], environment: list[Parameter]) -> list[Parameter]:
    """The parameters in value-reference order: the current, ``environment``'s, the start, the step."""
    inf = np.inf
    return [
        ("current.speed", "m/s", "current speed (constant in {n})", 0.0, 20.0, current[0]),
        ("current.direction", "rad", "direction the current goes in {n}, from North", -inf,
         inf, current[1]),
        *environment,
        *[(f"eta0.{n}", u, f"initial {DESCRIPTIONS[n]}", -inf, inf, 0.0)
          for n, u in zip(ETA_NAMES, ETA_UNITS, strict=True)],
        *[(f"nu0.{n}", u, f"initial {DESCRIPTIONS[n]}", -inf, inf, 0.0)
          for n, u in zip(NU_NAMES, NU_UNITS, strict=True)],
        ("rk4_step", "s", "co-simulation: the largest RK4 substep", 1e-9, 10.0, 0.01),
    ]  # fmt: skip


def variables(
    inputs: list[Input], params: list[Parameter], outputs: list[Output],
    memory: tuple[str, ...] = (),
) -> list[Variable]:  # fmt: skip
    """The variables in value-reference order (see the module's docstring).

    ``memory``: a fluid memory's state names (``z_K11_1``, ...), states after ``nu`` as
    ``z.K11_1`` (their units are each coupling's own: none given).
    """
    states = [(f"eta.{n}", u, DESCRIPTIONS[n]) for n, u in zip(ETA_NAMES, ETA_UNITS, strict=True)]
    states += [(f"nu.{n}", u, DESCRIPTIONS[n]) for n, u in zip(NU_NAMES, NU_UNITS, strict=True)]
    states += [(f"z.{n.removeprefix('z_')}", "", "fluid memory state (Cummins' radiation, 0 at rest)")
               for n in memory]  # fmt: skip
    _, VR_DER, VR_NUDOT, VR_U = value_references(len(memory))
    out = [Variable(vr=i, name=n, causality="output", variability="continuous", description=d, unit=u, initial="calculated")
           for i, (n, u, d) in enumerate(states)]  # fmt: skip
    out += [Variable(vr=VR_DER + i, name=f"der({n})", causality="local", variability="continuous", description=f"time derivative of {n}",
                     unit=_DER_UNIT[u], initial="calculated", derivative_of=i)
            for i, (n, u, _) in enumerate(states)]  # fmt: skip
    out += [Variable(vr=VR_NUDOT + i, name=f"nu_dot.{n}", causality="output", variability="continuous",
                     description=f"acceleration d{n}/dt in {{b}}", unit=_DER_UNIT[u], initial="calculated")
            for i, (n, u) in enumerate(zip(NU_NAMES, NU_UNITS, strict=True))]  # fmt: skip
    out += [Variable(vr=VR_U + i, name=n, causality="input", variability="continuous", description=d, unit=u, start=0.0, lo=lo, hi=hi)
            for i, (n, u, d, lo, hi) in enumerate(inputs)]  # fmt: skip
    vr = VR_U + len(inputs)
    out += [Variable(vr=vr + i, name=n, causality="parameter", variability="fixed", description=d, unit=u, initial="exact", start=start, lo=lo, hi=hi)
            for i, (n, u, d, lo, hi, start) in enumerate(params)]  # fmt: skip
    vr += len(params)
    out += [Variable(vr=vr + i, name=n, causality="output", variability="continuous", description=d, unit=u, initial="calculated")
            for i, (n, u, d) in enumerate(outputs)]  # fmt: skip
    return out


def _fmi2_variable(v: Variable) -> str:
    attrs = v.identity()
    der = f' derivative="{v.derivative_of + 1}"' if v.derivative_of is not None else ""  # index
    return (
        f"    <ScalarVariable {attrs}>\n      <Real{v.attributes()}{der}/>\n    </ScalarVariable>"
    )


def _fmi3_variable(v: Variable) -> str:
    attrs = v.identity()
    der = f' derivative="{v.derivative_of}"' if v.derivative_of is not None else ""  # a vr
    return f"    <Float64 {attrs}{v.attributes()}{der}/>"


def _units() -> str:
    return "\n".join(
        f'    <Unit name="{k}"><BaseUnit {" ".join(f"{a}={chr(34)}{e}{chr(34)}" for a, e in v.items())}/></Unit>'
        for k, v in _UNITS.items())  # fmt: skip


def model_description(
    fmi: str, ident: str, token: str, description: str, var: list[Variable],
    sources: list[str], derivatives: bool = True,
) -> str:  # fmt: skip
    """The XML text for FMI ``fmi`` (``"2"`` or ``"3"``): ``templates/modelDescription<fmi>.xml.in``.

    ``sources`` the C files to compile; ``derivatives`` whether directional derivatives are
    provided (not with a sea or a wind, whose loads are not differentiated).
    """
    desc = quoteattr(f"{description}: M nu_dot + C(nu) nu + D(nu) nu + g(eta) = tau in 6 DOF (rbk-sym)")  # fmt: skip
    common = render("rbk_sym.codegen", "fmi_common.xml.in", units=_units()).rstrip("\n")
    calculated = [v for v in var if v.initial == "calculated"]
    outputs = [v for v in var if v.causality == "output"]
    ders = [v for v in var if v.derivative_of is not None]
    values: dict[str, object] = {"ident": ident, "ident_attr": quoteattr(ident), "token": token,
                                 "desc": desc, "common": common,
                                 "derivatives_provided": "true" if derivatives else "false",
                                 "source_files": "\n".join(f"        <File name={quoteattr(f)}/>"
                                                           for f in sources)}  # fmt: skip
    if fmi == "2":
        idx = lambda vs: "\n".join(f'      <Unknown index="{v.vr + 1}"/>' for v in vs)  # noqa: E731
        values |= {"variables": "\n".join(_fmi2_variable(v) for v in var),
                   "outputs": idx(outputs), "derivatives": idx(ders),
                   "initial_unknowns": idx(calculated)}  # fmt: skip
    else:
        rows = lambda tag, vs: "\n".join(f'    <{tag} valueReference="{v.vr}"/>' for v in vs)  # noqa: E731
        values |= {"variables": "\n".join(_fmi3_variable(v) for v in var), "time_vr": len(var),
                   "outputs": rows("Output", outputs),
                   "derivatives": rows("ContinuousStateDerivative", ders),
                   "initial_unknowns": rows("InitialUnknown", calculated)}  # fmt: skip
    return render("rbk_sym.codegen", f"modelDescription{fmi}.xml.in", **values)
