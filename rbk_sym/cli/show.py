"""``rbk-sym show``: print M_RB, I_b, C_RB in each parametrization, C_RB(nu) nu and C*_RB.

Print the chapter's matrices for a vessel (default: the chapter's example).
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from typing import Any

import numpy as np

from rbk_sym.backend import NUMPY
from rbk_sym.cli.common import actuator_inputs, finite, inputs_option, six, vessel_option
from rbk_sym.functions import Model, select
from rbk_sym.io.jsonout import dumps as json_dumps
from rbk_sym.io.vessel import Vessel, load_vessel
from rbk_sym.marine.kinematics import Rzyx
from rbk_sym.names import CHAPTER_NU, CHAPTER_U, ETA_NAMES, NU_NAMES, TAU_NAMES

__all__ = [
    "add_arguments",
    "format_matrix",
    "run",
    "show_data",
    "show_text",
]


def _clean(a: np.ndarray) -> Any:
    """Nested lists of floats with -0.0 turned into 0.0 (stable text and JSON)."""
    return (np.asarray(a, dtype=float) + 0.0).tolist()


def show_data(
    vessel: Vessel,
    nu: Sequence[float],
    U: float,
    eta: Sequence[float] = (0.0,) * 6,
    tau: Sequence[float] = (0.0,) * 6,
    u: Sequence[float] | None = None,
    t: float = 0.0,
) -> dict[str, Any]:
    """Every quantity ``show`` prints (target ``show``), as plain lists (matrices as rows).

    The marine-craft terms are evaluated at ``eta`` (Euler angles) and ``nu_r = nu - nu_c``;
    ``tau`` is given, or (``u``, the inputs of the vessel's actuators) the actuators' force.
    A fluid memory's states are at rest in ``x`` (``z = 0``).
    The entries of scope ``environment`` (the vessel file's sea and wind) go under
    ``environment``, at time ``t`` (s), by section (``waves``, ``wind``): the part's record and
    the entry's outputs at the vessel file's state (loads in {b}, N and N m).
    """
    craft = vessel.model
    nu_a = np.asarray(nu, dtype=float)
    eta_a = np.asarray(eta, dtype=float)
    R = np.asarray(Rzyx(*eta_a[3:]), dtype=float)
    nu_r = nu_a - np.asarray(craft.nu_c(NUMPY, R), dtype=float)
    extra: dict[str, Any] = {}
    if u is not None:
        acts = vessel.actuators
        if acts is None:
            raise ValueError(f"--u: vessel {vessel.name!r} has no [[actuators]] section")
        if len(u) != acts.n_u:
            raise ValueError(f"--u: must be {acts.n_u} numbers ({', '.join(acts.input_names)})")
        tau = acts.tau(NUMPY, np.asarray(u, dtype=float), nu_a, nu_r).tolist()
        extra["u"] = dict(zip(acts.input_names, map(float, u), strict=True))
    tau_a = np.asarray(tau, dtype=float).reshape(6)
    # a fluid memory at rest (z = 0): no radiation force from past motion
    x = np.r_[eta_a, nu_a, np.zeros(craft.n_memory)]
    inputs = {"nu": nu_a, "U": float(U), "tau": tau_a, "eta": eta_a, "x": x}
    model = Model.of(vessel)
    sel = select("show", model)
    env = {q.load.section: {**q.load.of(vessel).record(t), **q.load.evaluate(vessel, t, eta, nu)}
           for q in sel if q.load is not None}  # fmt: skip
    return {
        **extra,
        "vessel": vessel.name,
        "nu": _clean(nu_a),
        "U": float(U),
        "eta": _clean(eta_a),
        "tau": _clean(tau_a),
        "nu_r": _clean(nu_r),
        **{q.name: _clean(q.build(model, inputs)[0]) for q in sel if q.load is None},
        **({"environment": {"t": float(t), **env}} if env else {}),
    }


def environment_text(env: dict[str, Any], vessel: Vessel) -> list[str]:
    """The lines of :func:`show_data`'s ``environment`` (none without a sea or a wind)."""
    if not env:
        return []
    out = [f"% The sea and the wind at t = {env['t']:g} s (loads in {{b}}, N and N m)"]
    for load in (q.load for q in select("show", Model.of(vessel)) if q.load is not None):
        if load.section in env:
            r = env[load.section]
            out.append(load.of(vessel).record_text(r))
            out += [format_matrix(o.name, r[o.name]) if o.rows > 1 else f"{o.name} = {r[o.name]:.6g} {o.unit}"
                    for o in load.outputs]  # fmt: skip
    return [*out, ""]


def _fmt(x: float, integral: bool) -> str:
    if integral:
        return str(round(x))
    return f"{x:.6g}"


def format_matrix(name: str, a: Any) -> str:
    """``name =`` and right-aligned columns, integers printed as integers (as MATLAB does)."""
    arr = np.atleast_2d(np.asarray(a, dtype=float))
    if np.asarray(a).ndim == 1:
        arr = arr.T
    integral = bool(np.all(np.abs(arr - np.round(arr)) <= 1e-9 * max(1.0, np.abs(arr).max())))
    cells = [[_fmt(x + 0.0, integral) for x in row] for row in arr]
    width = max(len(c) for row in cells for c in row) + 3
    lines = [f"{name} ="] + ["".join(c.rjust(width) for c in row) for row in cells]
    return "\n".join(lines)


def show_text(data: dict[str, Any], vessel: Vessel) -> str:
    """The human-readable form of :func:`show_data` (and ``environment``) for ``vessel``."""
    nu = " ".join(f"{x:g}" for x in data["nu"])
    eta = " ".join(f"{x:g}" for x in data["eta"])
    tau = " ".join(f"{x:g}" for x in data["tau"])
    out = [
        f"vessel: {data['vessel']}    nu = [{nu}]    U = {data['U']:g} m/s",
        f"eta = [{eta}]    tau = [{tau}]",
        "",
    ]
    for q in select("show", Model.of(vessel)):
        if q.load is None:  # the sea's and the wind's: environment_text
            out += [f"% {q.title}", format_matrix(q.name, data[q.name]), ""]
    out += environment_text(data.get("environment", {}), vessel)
    return "\n".join(out)


def add_arguments(s: argparse.ArgumentParser) -> None:
    """The options of ``rbk-sym show``."""
    vessel_option(s)
    six(
        s,
        "--nu",
        NU_NAMES,
        CHAPTER_NU,
        "velocity in {b}, m/s and rad/s (default: the chapter's 8 0.5 0.1 0.2 -0.3 0.2)",
    )
    s.add_argument(
        "--U", type=finite, default=CHAPTER_U, metavar="SPEED",
        help="forward speed of the linearization, m/s (default 1)",
    )  # fmt: skip
    six(
        s,
        "--eta",
        ETA_NAMES,
        [0.0] * 6,
        "position (m) and zyx Euler angles (rad) in {n} (default 0)",
    )
    six(s, "--tau", TAU_NAMES, [0.0] * 6, "generalized force in {b}, N and N m (default 0)")
    s.add_argument("--t", type=finite, default=0.0, metavar="SECONDS",
                   help="time of the sea's and wind's loads, s (with [waves] or [wind]; default 0)")  # fmt: skip
    inputs_option(s)
    s.add_argument(
        "--mass-budget", action="store_true",
        help="print the rigid body's components (mass, share, CG, inertia) and their sum",
    )  # fmt: skip
    s.add_argument("--json", action="store_true", help="print one JSON object")


def run(args: argparse.Namespace) -> int:
    """Print the quantities of :func:`show_data`, as text or JSON."""
    vessel = load_vessel(args.vessel)
    if args.mass_budget:
        from rbk_sym.io.components_section import budget_text, mass_budget

        budget = mass_budget(vessel.components, vessel.body)
        print(json_dumps({"vessel": vessel.name, **budget}) if args.json
              else budget_text(vessel.name, budget, vessel.components is None))  # fmt: skip
        return 0
    if args.u is not None and any(args.tau):
        raise ValueError("--u, --tau: give the actuators' inputs or the force, not both")
    u = None if args.u is None else actuator_inputs(vessel, args.u, args.u_kind, "show").tolist()
    data = show_data(vessel, args.nu, args.U, args.eta, args.tau, u, args.t)
    bad = [k for k, v in data.items()
           if not isinstance(v, str | dict) and not np.all(np.isfinite(v))]  # fmt: skip
    if bad:
        raise ValueError(
            f"nu, U, eta, tau: {bad[0]} is not finite at these values (too large for double "
            "precision for this vessel)"
        )
    print(json_dumps(data) if args.json else show_text(data, vessel))
    return 0
