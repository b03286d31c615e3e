"""``rbk-sym show``: the chapter's matrices for one vessel, as text (MSS-like) or JSON."""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence
from typing import Any

import numpy as np

from rbk_sym.backend import NUMPY
from rbk_sym.cli.common import finite, six
from rbk_sym.io.vessel import Vessel, load_vessel
from rbk_sym.marine.hydrodynamics import C_A, damping
from rbk_sym.marine.kinematics import Rzyx
from rbk_sym.names import CHAPTER_NU, CHAPTER_U, ETA_NAMES, NU_NAMES, TAU_NAMES

NP = NUMPY

__all__ = ["add_parser", "format_matrix", "run", "show_data", "show_text"]


_TITLES = {
    "M_RB": "rigid-body system inertia matrix about the CO, H^T M_RB^CG H (Property 3.1)",
    "I_b": "inertia dyadic about the CO, I_g - m S^2(r_bg) (3.36)",
    "C_RB_rbody": "C_RB = H^T C_RB^CG H, as MSS rbody returns it",
    "C_RB_co": "C_RB, linear-velocity-independent parametrization with I_b (3.63)",
    "C_RB_lagrangian": "C_RB, Lagrangian parametrization (Theorem 3.2), as MSS m2c",
    "coriolis": "C_RB(nu) nu, the same from every parametrization [X Y Z K M N]",
    "C_RB_lin": "linearized C*_RB = M_RB L U about nu_0 = [U 0 0 0 0 0] (3.67)",
    "M": "system inertia matrix M = M_RB + M_A",
    "C_A": "added-mass Coriolis matrix C_A(nu_r), Theorem 3.2 applied to M_A",
    "D": "damping force D(nu_r) nu_r [X Y Z K M N]",
    "g": "restoring force g(eta) [X Y Z K M N]",
    "nudot": "nu_dot from the full model at eta, nu, tau",
    "xdot": "x_dot = [J(eta) nu; nu_dot], x = [eta; nu]",
}


def _clean(a: np.ndarray) -> Any:
    """Nested lists of floats with -0.0 turned into 0.0 (stable text and JSON)."""
    return (np.asarray(a, dtype=float) + 0.0).tolist()


def show_data(
    vessel: Vessel,
    nu: Sequence[float],
    U: float,
    eta: Sequence[float] = (0.0,) * 6,
    tau: Sequence[float] = (0.0,) * 6,
) -> dict[str, Any]:
    """Every quantity ``show`` prints, as plain lists (matrices as lists of rows).

    The marine-craft terms are evaluated at ``eta`` (Euler angles) and ``nu_r = nu - nu_c``.
    """
    b = vessel.body
    craft = vessel.model
    nu_a = np.asarray(nu, dtype=float)
    eta_a = np.asarray(eta, dtype=float)
    tau_a = np.asarray(tau, dtype=float)
    R = np.asarray(Rzyx(*eta_a[3:]), dtype=float)
    nu_r = nu_a - np.asarray(craft.nu_c(NP, R), dtype=float)
    return {
        "vessel": vessel.name,
        "nu": _clean(nu_a),
        "U": float(U),
        "eta": _clean(eta_a),
        "tau": _clean(tau_a),
        "nu_r": _clean(nu_r),
        "M": _clean(craft.M()),
        "C_A": _clean(C_A(craft.M_A, nu_r)),
        "D": _clean(damping(craft.D, craft.d_quad, nu_r)),
        "g": _clean(craft.restoring_force(NP, eta_a[:3], R)),
        "nudot": _clean(craft.nudot(NP, eta_a[:3], R, nu_a, tau_a)),
        "xdot": _clean(craft.xdot(np.r_[eta_a, nu_a], tau_a)),
        "M_RB": _clean(b.M_RB()),
        "I_b": _clean(b.I_b()),
        "C_RB_rbody": _clean(b.C_RB_rbody(nu_a)),
        "C_RB_co": _clean(b.C_RB_co(nu_a)),
        "C_RB_lagrangian": _clean(b.C_RB_lagrangian(nu_a)),
        "coriolis": _clean(b.coriolis(nu_a)),
        "C_RB_lin": _clean(b.C_RB_lin(float(U))),
    }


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


def show_text(data: dict[str, Any]) -> str:
    """The human-readable form of :func:`show_data`."""
    nu = " ".join(f"{x:g}" for x in data["nu"])
    eta = " ".join(f"{x:g}" for x in data["eta"])
    tau = " ".join(f"{x:g}" for x in data["tau"])
    out = [
        f"vessel: {data['vessel']}    nu = [{nu}]    U = {data['U']:g} m/s",
        f"eta = [{eta}]    tau = [{tau}]",
        "",
    ]
    for key, title in _TITLES.items():
        out += [f"% {title}", format_matrix(key, data[key]), ""]
    return "\n".join(out)


def add_parser(sub: Any) -> None:
    """Register ``show``."""
    s = sub.add_parser(
        "show",
        help="print M_RB, I_b, C_RB in each parametrization, C_RB(nu) nu and C*_RB",
        description="Print the chapter's matrices for a vessel (default: the chapter's example).",
    )
    s.add_argument("--vessel", metavar="FILE", help="vessel TOML file (default: built-in example)")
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
    s.add_argument("--json", action="store_true", help="print one JSON object")
    s.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Print the quantities of :func:`show_data`, as text or JSON."""
    vessel = load_vessel(args.vessel)
    data = show_data(vessel, args.nu, args.U, args.eta, args.tau)
    print(json.dumps(data, indent=2) if args.json else show_text(data))
    return 0
