"""C of the vessel file's sea and wind: ``<prefix>_wave_loads`` and ``<prefix>_wind_loads``.

The sea's components (frequencies, directions, amplitudes, phases) and its RAO and drift tables
at those frequencies, by heading, are static arrays; each call interpolates the RAOs linearly
(extrapolated, as MSS's ``interp1``) at the relative heading of each direction and sums

    tau_i += A (Re H_i cos(w_e t + eps) - Im H_i sin(w_e t + eps))

which is ``|H_i| A cos(w_e t + arg H_i + eps)`` of ``waveForceRAO.m`` without its square root
and arctangent: one ``sin`` and one ``cos`` a component (the sums at the two tabulated
headings are blended once a direction, which is the same linear interpolation). The
component's C is :func:`~rbk_sym.marine.sea.wave_component` printed from its SX, the formula
:meth:`~rbk_sym.marine.sea.Sea.loads` evaluates; the loop over the tables and the heading
lookup are ``templates/sea_waves.c.in``. The sea state
``[Hs, beta_wave]`` and the mean wind ``[speed, direction]`` are arguments, the vessel file's
as macros. The wind is :meth:`rbk_sym.marine.sea.Wind.loads` printed from its SX
(:mod:`rbk_sym.codegen.sx_kernel`).
Written by ``rbk-sym generate`` for a vessel with
``[waves]`` or ``[wind]``, as ``include/<prefix>_sea.h`` and ``src/<prefix>_sea.c``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import casadi as ca
import numpy as np

from rbk_sym.codegen.printer import float_literal
from rbk_sym.codegen.sx_kernel import sx_kernel
from rbk_sym.functions import ARGS, Model, Quantity, select
from rbk_sym.functions.environment import ENVIRONMENT_LOADS, StateEntry
from rbk_sym.io.preamble import COLUMN_MAJOR, preamble
from rbk_sym.io.schema import SCHEMA
from rbk_sym.io.templates import render
from rbk_sym.marine.sea import Sea, Wind, encounter_doppler, wave_component
from rbk_sym.marine.vessel import Vessel

__all__ = ["sea_files", "state_bounds"]


def _array(name: str, a: np.ndarray) -> str:
    vals = [float_literal(float(v)) for v in np.asarray(a, dtype=float).ravel()]
    rows = [", ".join(vals[i : i + 6]) for i in range(0, len(vals), 6)]
    return f"static const double {name}[{len(vals)}] = {{\n    " + ",\n    ".join(rows) + "\n};\n"


def _segments(re: np.ndarray, im: np.ndarray) -> np.ndarray:
    """[segment][frequency][24]: ``re``, ``im`` [heading][frequency][DOF] at both ends."""
    return np.concatenate([re[:-1], re[1:], -im[:-1], -im[1:]], axis=2)


#: The arguments' ranges in C: the contract's (the catalogue's arguments, :data:`ARGS`)
_T_MAX, _ANGLE_MAX, _SPEED_MAX = ARGS["t"].bounds[0], ARGS["eta"].bounds[5], ARGS["nu"].bounds[0]


def state_bounds(e: StateEntry) -> tuple[float, float]:
    """The range of a load's state entry (:data:`ENVIRONMENT_LOADS`), in C and in the FMU.

    An upper bound the table leaves open is the vessel file's, its ``<section>.<key>``'s.
    """
    section, key = e.key.split(".")
    return e.lo, e.hi if e.hi is not None else SCHEMA[section].key(key).bounds()[1]


def _most(key: str) -> float:
    """The upper bound of the state entry ``key`` (``waves.Hs``, ``wind.direction``)."""
    entries = [e for load in ENVIRONMENT_LOADS for e in load.state if e.key == key]
    return state_bounds(entries[0])[1]


def _indented(lines: tuple[str, ...], depth: int) -> str:
    return "\n".join(" " * depth + ln for ln in lines)


def _component_kernels(sea: Sea) -> dict[str, str]:
    """The C of :func:`encounter_doppler` and :func:`wave_component`, printed from their SX.

    The loop of ``sea_waves.c.in`` runs them over the tables: the sea's speed and g folded in.
    """
    b, t, w, A, ph, dop = (ca.SX.sym(n) for n in ("beta", "t", "w", "A", "phase", "doppler"))
    doppler = ca.Function("doppler", [b], [encounter_doppler(b, sea.U, sea.hydro.g)])
    component = ca.Function("component", [t, w, A, ph, dop], [wave_component(t, w, A, ph, dop)])
    return {
        "doppler": _indented(sx_kernel(doppler, ["beta"], ["doppler"]).lines, 12),
        "component": _indented(
            sx_kernel(component, ["t_now", "w", "A", "phase", "doppler"], ["cs_j"]).lines, 12
        ),
    }


def _wave_body(q: Quantity, sea: Sea, P: str) -> tuple[str, str]:
    """A kernel over constant tables (body ``tables``): the sea's components and RAOs."""
    st = sea.rao_state
    h = np.asarray(sea.hydro.headings, dtype=float)
    nf, nd, nh = sea.Omega.size, sea.mu.size, h.size
    drift = sea.drift_table if sea.drift_table is not None else np.zeros((nh, 6))
    arrays = "".join([
        _array("OMEGA", sea.Omega), _array("MU", sea.mu), _array("AMP", sea.Amp),
        _array("PHASE", sea.phases), _array("HEADING", h),
        # [heading segment][frequency][Re at its 2 ends, -Im at its 2 ends] (24 = 4 x 6 DOFs):
        # one contiguous row a component, so the 12 sums of a direction are one axpy
        _array("RAO", _segments(st.re.transpose(2, 1, 0), st.im.transpose(2, 1, 0))),
        _array("DRIFT", drift),
    ])  # fmt: skip
    decl = render("rbk_sym.codegen", "sea_waves.h.in", P=P, PU=P.upper(), nf=nf, nd=nd,
                  direction_deg=f"{math.degrees(sea.beta_wave):g}", hs_g=f"{sea.Hs:g}",
                  hs=float_literal(sea.Hs), direction=float_literal(sea.beta_wave),
                  t_max=f"{_T_MAX:g}", angle_max=f"{_ANGLE_MAX:g}", hs_max=f"{_most('waves.Hs'):g}",
                  direction_max=f"{_most('waves.direction'):g}")  # fmt: skip
    code = render("rbk_sym.codegen", "sea_waves.c.in", nf=nf, nd=nd, nh=nh, P=P,
                  hs=float_literal(sea.Hs), arrays=arrays, t_max=repr(_T_MAX),
                  angle_max=repr(_ANGLE_MAX), hs_max=repr(_most("waves.Hs")),
                  direction_max=repr(_most("waves.direction")),
                  **_component_kernels(sea))  # fmt: skip
    return decl, code


def _wind_body(q: Quantity, wind: Wind, P: str) -> tuple[str, str]:
    """An SX kernel (body ``expr``): the entry's outputs (:meth:`~rbk_sym.marine.sea.Wind.loads`)."""
    t, eta, nu, w = ca.SX.sym("t"), ca.SX.sym("eta", 6), ca.SX.sym("nu", 6), ca.SX.sym("wind", 2)
    model = Model(wind=wind)
    f = ca.Function(
        "wind", [t, eta, nu, w], list(q.build(model, {"t": t, "eta": eta, "nu": nu, "wind": w}))
    )
    kernel = sx_kernel(f, ["t_now", "eta", "nu", "wind"], ["tau_wind"])
    gusts = (f" plus {wind.gusts}'s gusts\n * ({len(wind.gust_f)} components drawn at the file's "
             "speed, scaled by the speed over it)" if wind.gusts else "")  # fmt: skip
    decl = render("rbk_sym.codegen", "sea_wind.h.in", P=P, PU=P.upper(),
                  speed_g=f"{wind.speed:g}", direction_deg=f"{math.degrees(wind.direction):g}",
                  speed=float_literal(wind.speed), direction=float_literal(wind.direction),
                  gusts=gusts, t_max=f"{_T_MAX:g}", angle_max=f"{_ANGLE_MAX:g}",
                  speed_max=f"{_SPEED_MAX:g}", wind_max=f"{_most('wind.speed'):g}",
                  direction_max=f"{_most('wind.direction'):g}")  # fmt: skip
    body = _indented(kernel.lines, 4)
    code = render("rbk_sym.codegen", "sea_wind.c.in", P=P, t_max=repr(_T_MAX),
                  angle_max=repr(_ANGLE_MAX), speed_max=repr(_SPEED_MAX),
                  wind_max=repr(_most("wind.speed")), direction_max=repr(_most("wind.direction")),
                  body=body)  # fmt: skip
    return decl, code


#: The C of an environment entry, by the kind of its body
_BODIES: dict[str, Callable[[Quantity, Any, str], tuple[str, str]]] = {
    "tables": _wave_body,
    "expr": _wind_body,
}


def sea_files(vessel: Vessel, P: str, command: str) -> dict[str, str]:
    """``include/<P>_sea.h`` and ``src/<P>_sea.c``, or nothing without a sea or a wind.

    One function a catalogue entry of scope ``environment`` the vessel has (target ``c_vessel``).
    """
    model = Model.of(vessel)
    parts = [_BODIES[q.body](q, q.load.of(model), P) for q in select("c_vessel", model)
             if q.scope == "environment" and q.load is not None]  # fmt: skip
    if not parts:
        return {}
    what = f"The sea and the wind of vessel {P}: loads for a simulator or a disturbance model."
    head = render("rbk_sym.codegen", "sea.h.in", preamble=preamble(what, command, notes=(COLUMN_MAJOR,)),
                  GUARD=f"{P.upper()}_SEA_H", declarations="\n".join(p[0] for p in parts))  # fmt: skip
    src = render("rbk_sym.codegen", "sea.c.in", preamble=preamble(what, command), P=P,
                 body="\n".join(p[1] for p in parts))  # fmt: skip
    return {f"include/{P}_sea.h": head, f"src/{P}_sea.c": src}
