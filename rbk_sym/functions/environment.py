"""The vessel file's sea and wind loads as every target exports them: one list.

Each load is ``<prefix>_<name>(t, eta, nu, <state>[2], outputs...)`` in C (``generate``'s
``<prefix>_sea.h``), a MEX function of the same name, FMU parameters (its state) and outputs,
and ``show``'s keys; its :attr:`EnvironmentLoad.formula` is :meth:`rbk_sym.marine.sea.Sea.loads` or
:meth:`~rbk_sym.marine.sea.Wind.loads`, which the C (``codegen/sea_c.py``) prints and ``show``
evaluates. Loads in {b}: N and N m; ``eta`` in {n} (m, rad),
``nu`` in {b} (m/s, rad/s), ``t`` in s.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Literal

import casadi as ca
import numpy as np

from rbk_sym.marine.sea import SEA_OUTPUTS, WIND_OUTPUTS
from rbk_sym.names import ETA_BOUNDS

__all__ = ["ENVIRONMENT_LOADS", "EnvironmentLoad", "LoadOutput", "StateEntry"]


@dataclass(frozen=True, kw_only=True)
class StateEntry:
    """One entry of a load's state argument: an FMU parameter, a C macro of the file's value."""

    #: the vessel file's ``<section>.<key>``, which names the FMU parameter too
    key: str
    unit: str
    doc: str
    #: ``<PREFIX>_<macro>``: the vessel file's value in C
    macro: str
    lo: float
    #: None: the vessel file's range (the schema's, for ``key``)
    hi: float | None
    #: the vessel file's value, from its ``Sea`` or ``Wind``
    value: Callable[[Any], float]


@dataclass(frozen=True, kw_only=True)
class LoadOutput:
    """One output: ``rows`` entries (6: ``[X, Y, Z, K, M, N]``), what it is, in a target's words."""

    name: str
    rows: int
    #: the FMU's words (``<what>, <X..N> in {b}``; one entry: ``<what>``)
    what: str
    #: the MEX help's line
    doc: str
    unit: str = ""


@dataclass(frozen=True, kw_only=True)
class EnvironmentLoad:
    """A load of the sea or of the wind: its name, state argument, outputs and refusal rule."""

    name: Literal["wave_loads", "wind_loads"]
    #: the catalogue's doc line
    doc: str
    #: how its C is printed: ``tables``, a kernel over constant tables (the sea's components
    #: and RAOs, the element formula's SX inside a template's loop); ``expr``, its SX
    body: Literal["expr", "tables"]
    #: the vessel's attribute (``Vessel.sea`` or ``Vessel.wind``) and the C argument's name
    part: Literal["sea", "wind"]
    state_doc: str
    state: tuple[StateEntry, StateEntry]
    outputs: tuple[LoadOutput, ...]
    #: what the C refuses (the MEX error's text)
    rule: str
    #: ``(part, t, eta, nu, state) -> outputs`` in order: the load of the ``Sea`` or ``Wind``
    #: ``part`` at time ``t`` (s), ``eta``, ``nu`` and its state argument (CasADi SX or DM)
    formula: Callable[[Any, Any, Any, Any, Any], tuple[Any, ...]]

    @property
    def section(self) -> str:
        """The vessel file's section of the load (``waves``, ``wind``): ``show``'s key too."""
        return self.state[0].key.split(".")[0]

    def of(self, vessel: Any) -> Any:
        """The ``Sea`` or ``Wind`` of a vessel (or of a catalogue ``Model``), or None."""
        return getattr(vessel, "sea" if self.part == "sea" else "wind")

    def evaluate(
        self, vessel: Any, t: float, eta: Sequence[float], nu: Sequence[float]
    ) -> dict[str, Any]:
        """The outputs at the vessel file's state: 6-vectors as lists, one entry as a float."""
        part = self.of(vessel)
        state = ca.DM([e.value(part) for e in self.state])
        out = self.formula(part, float(t), ca.DM(list(eta)), ca.DM(list(nu)), state)
        vals = [np.asarray(ca.DM(v), dtype=float).ravel() + 0.0 for v in out]
        return {o.name: (v.tolist() if o.rows > 1 else float(v[0]))
                for o, v in zip(self.outputs, vals, strict=True)}  # fmt: skip


#: What each output of the loads' formulas (:data:`~rbk_sym.marine.sea.SEA_OUTPUTS`,
#: :data:`~rbk_sym.marine.sea.WIND_OUTPUTS`) is, in the targets' words
_LOAD_OUTPUTS: dict[str, dict[str, Any]] = {
    "tau_wave1": {"rows": 6, "what": "1st-order wave load", "doc": "1st-order wave loads in {b}, N and N m"},
    "tau_drift": {"rows": 6, "what": "2nd-order mean drift load", "doc": "2nd-order mean drift loads in {b}, N and N m"},
    "zeta": {"rows": 1, "what": "wave elevation at the CO", "doc": "wave elevation at the CO, m", "unit": "m"},
    "tau_wind": {"rows": 6, "what": "wind load", "doc": "Blendermann's wind loads [X Y 0 K 0 N] in {b}, N and N m"},
}  # fmt: skip

#: A direction's bound (rad): an angle's in the contract (:data:`rbk_sym.names.ETA_BOUNDS`)
_ANGLE = ETA_BOUNDS[5]

ENVIRONMENT_LOADS: tuple[EnvironmentLoad, ...] = (
    EnvironmentLoad(
        name="wave_loads", body="tables",
        doc="The sea's 1st-order wave loads (MSS waveForceRAO), mean drift and elevation at t, eta, nu; its state [Hs, beta_wave].",
        part="sea", state_doc="[Hs (m), beta_wave (rad, where the waves go in {n})]",
        state=(StateEntry(key="waves.Hs", unit="m", doc="significant wave height: the vessel file's sea scaled by Hs over its Hs",
                          macro="WAVES_HS", lo=0.0, hi=None, value=lambda s: s.Hs),
               StateEntry(key="waves.direction", unit="rad", doc="where the waves go in {n} (MSS beta_wave)",
                          macro="WAVES_DIRECTION", lo=-_ANGLE, hi=_ANGLE, value=lambda s: s.beta_wave)),
        outputs=tuple(LoadOutput(name=n, **_LOAD_OUTPUTS[n]) for n in SEA_OUTPUTS),
        rule="sea must be finite and Hs >= 0",
        formula=lambda sea, t, eta, nu, st: sea.loads(t, eta[5], sea.U, st[0], st[1]),
    ),
    EnvironmentLoad(
        name="wind_loads", body="expr",
        doc="Blendermann's wind loads (MSS blendermann94, the file's gusts) at t, eta, nu; its state [speed, direction].",
        part="wind", state_doc="[mean speed (m/s), direction (rad, where it comes from in {n})]",
        state=(StateEntry(key="wind.speed", unit="m/s", doc="mean wind speed (the vessel file's gusts added)",
                          macro="WIND_SPEED", lo=0.0, hi=None, value=lambda w: w.speed),
               StateEntry(key="wind.direction", unit="rad", doc="where the wind comes from in {n}",
                          macro="WIND_DIRECTION", lo=-_ANGLE, hi=_ANGLE, value=lambda w: w.direction)),
        outputs=tuple(LoadOutput(name=n, **_LOAD_OUTPUTS[n]) for n in WIND_OUTPUTS),
        rule="wind must be finite and its speed >= 0",
        formula=lambda wind, t, eta, nu, st: (wind.loads(t, eta[5], nu[0], nu[1], st[0], st[1]),),
    ),
)  # fmt: skip
