"""The model an output-error fit adjusts: ``x_dot = f(x, u, q)`` and ``y = h(x, u, q)``.

``q`` holds, in order: each free key's value relative to the start vessel's (1 at the start;
its absolute value where the start's is 0, :mod:`rbk_sym.identify.free_keys`), each biased
sensor's constant bias per component (its unit), and a constant current ``[v_N, v_E]``
(m/s in {n}). ``x`` is the state of the chosen DOFs in Euler angles
(:func:`rbk_sym.marine.state_space.state_names`), ``u`` the actuators' inputs (SI). ``y``
stacks every sensor's measurement (:func:`rbk_sym.marine.sensors.measurement`, an
accelerometer's at ``x_dot = f(x, u, q)``) with its bias, in the sensors' order.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from rbk_sym.backend import backend_for
from rbk_sym.identify.free_keys import FreeKey
from rbk_sym.marine.sensors import Sensor, measurement
from rbk_sym.marine.state_space import Online, model_xdot, state_names
from rbk_sym.marine.vessel import Vessel
from rbk_sym.names import DOF_SETS, NU_NAMES, Dofs

__all__ = ["OEModel", "oe_model"]

#: The DOF names for messages (0-based, of u..r)
DOF_WORDS = ("surge", "sway", "heave", "roll", "pitch", "yaw")


@dataclass(kw_only=True, frozen=True)
class OEModel:
    """The fit's model: its Functions, the layout of ``q`` and the sensors' rows."""

    f: ca.Function
    h: ca.Function
    keys: tuple[FreeKey, ...]
    sensors: tuple[Sensor, ...]
    dofs: Dofs
    state_names: tuple[str, ...]
    input_names: tuple[str, ...]
    #: ``q``'s entries: the keys, ``<sensor>.bias_<component>``, ``current_north``/``_east``
    q_names: tuple[str, ...]
    #: The start's ``q`` (ones for the keys, zero biases and current)
    q0: np.ndarray
    #: Each key's start value: ``value = scale q`` for the keys
    key_scale: np.ndarray
    #: Per row of ``y``: its sensor's noise standard deviation, and whether it is an angle
    y_std: np.ndarray
    y_angle: np.ndarray
    #: The log's columns of the rows of ``y``
    y_columns: tuple[str, ...]

    @property
    def nx(self) -> int:
        """States."""
        return len(self.state_names)

    @property
    def nq(self) -> int:
        """Entries of ``q``."""
        return len(self.q_names)

    def values(self, q: np.ndarray) -> dict[str, float]:
        """The keys' values (the vessel file's units) at ``q``."""
        return {k.key: float(s * q[i]) for i, (k, s) in
                enumerate(zip(self.keys, self.key_scale, strict=True))}  # fmt: skip


def _check_dofs(keys: tuple[FreeKey, ...], dofs: Dofs) -> None:
    kept = DOF_SETS[dofs][1]
    for k in keys:
        if k.hoerner_draft is not None or "cd" in k.slopes:
            continue  # the cross-flow drag acts in sway and yaw in every model
        out = [d for d in k.dofs if d not in kept]
        if out:
            raise ValueError(
                f"free: {k.key}: {DOF_WORDS[out[0]]} ({NU_NAMES[out[0]]}) is not in the {dofs} "
                "model; fit it with --dofs 6dof from a log of a manoeuvre that moves it"
            )


def oe_model(vessel: Vessel, keys: tuple[FreeKey, ...], sensors: tuple[Sensor, ...],
             dofs: Dofs) -> OEModel:  # fmt: skip
    """The fit's model of ``vessel`` with ``keys`` free, seen by ``sensors``, in ``dofs``."""
    if vessel.actuators is None:
        raise ValueError(f"vessel {vessel.name!r}: has no [[actuators]]; the log's inputs "
                         "drive its actuators")  # fmt: skip
    _check_dofs(keys, dofs)
    craft = vessel.model
    names = state_names("euler", dofs)
    scale = np.array([k.value if k.value != 0 else 1.0 for k in keys])
    bias_names = [f"{s.name}.bias_{c}" for s in sensors if s.spec.biased for c in s.components]
    q_names = (*(k.key for k in keys), *bias_names, "current_north", "current_east")
    x, u, q = (
        ca.SX.sym("x", len(names)),
        ca.SX.sym("u", vessel.actuators.n_u),
        ca.SX.sym("q", len(q_names)),
    )
    b = backend_for(x)
    terms = {"M_A": b.const(craft.M_A), "D": b.const(craft.D), "d_quad": b.const(craft.d_quad),
             "cd": craft.crossflow.cd if craft.crossflow is not None else 0.0}  # fmt: skip
    for i, k in enumerate(keys):
        k.move(b, scale[i] * q[i], terms)
    moved = {n for k in keys for n in (*k.slopes, *(["cd"] if k.hoerner_draft else []))}
    nb = len(keys) + len(bias_names)
    online = Online(v_c_ned=ca.vertcat(q[nb], q[nb + 1], 0),
                    hydro={n: terms[n] for n in moved})  # fmt: skip
    xdot = model_xdot(craft, x, u, dofs, "euler", vessel.actuators, online)
    ys, std, angle, cols = [], [], [], []
    j = len(keys)
    for s in sensors:
        y = measurement(s, names, x, xdot)
        if s.spec.biased:
            y = y + q[j : j + s.size]
            j += s.size
        ys.append(y)
        std += [s.noise_std] * s.size
        angle += [s.spec.angular] * s.size
        cols += list(s.columns)
    f = ca.Function("oe_f", [x, u, q], [xdot], ["x", "u", "q"], ["xdot"])
    h = ca.Function("oe_h", [x, u, q], [ca.vertcat(*ys)], ["x", "u", "q"], ["y"])
    q0 = np.r_[np.where([k.value != 0 for k in keys], 1.0, 0.0), np.zeros(len(bias_names) + 2)]
    return OEModel(
        f=f,
        h=h,
        keys=keys,
        sensors=sensors,
        dofs=dofs,
        state_names=names,
        input_names=vessel.actuators.input_names,
        q_names=q_names,
        q0=q0,
        key_scale=scale,
        y_std=np.array(std),
        y_angle=np.array(angle, dtype=bool),
        y_columns=tuple(cols),
    )
