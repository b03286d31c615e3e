"""What ``identify`` checks before it fits: the model, the constraint, and the log itself.

A log that cannot identify anything (constant velocities, no applied force, time stamps that
are not seconds, have lost their precision or have a gap the derivative would span, too few
rows for the filter) is refused with the reason.
"""

from __future__ import annotations

import numpy as np

from rbk_sym.identify.physical import CONSTRAINTS
from rbk_sym.io.log_times import STEP_RANGE, check_times
from rbk_sym.io.logs import LogData
from rbk_sym.marine.craft import MarineCraft
from rbk_sym.marine.regressor import Structure

__all__ = ["GAP", "RIGID", "STEP_RANGE", "check_log", "structures"]

#: The rigid body alone: the ten inertial parameters.
RIGID = Structure(
    added_mass="none", linear_damping="none", quadratic_damping=False, restoring="none"
)


def structures(
    log: LogData, model: str, prior: MarineCraft | None, constraint: str | None, half_width: int
) -> tuple[Structure, Structure | None, str]:
    """The fitted structure, the prior's known terms (or None) and the constraint, checked."""
    if model not in ("rigid", "full"):
        raise ValueError(f"model: must be 'rigid' or 'full' (got {model!r})")
    constraint = "triangle" if constraint is None else constraint
    if constraint not in CONSTRAINTS:
        raise ValueError(
            f"constraint: must be one of {', '.join(CONSTRAINTS)} (got {constraint!r})"
        )
    prior_st = Structure.of_craft(prior) if prior is not None else RIGID
    st = RIGID if model == "rigid" else (prior_st if prior_st.n_hydro else Structure())
    known = prior_st if model == "rigid" and prior_st.n_hydro else None
    for s_ in (st, known):
        if s_ is not None and s_.needs_eta and log.eta is None:
            raise ValueError(
                f"{log.source}: column x: missing (the {s_.restoring} restoring forces "
                "need x y z phi theta psi)"
            )
    if len(log.t) < 2 * half_width + 1 + 10:
        raise ValueError(
            f"half_width: {half_width} needs more rows than {log.source} has ({len(log.t)})"
        )
    return st, known, constraint


#: The longest step, in median steps, that the Savitzky-Golay derivative spans (jitter, a
#: dropped sample or two); a longer one is a gap in the log.
GAP = 10.0


def check_log(log: LogData) -> None:
    """``ValueError`` for a log that cannot identify anything, with the reason."""
    check_times(log.source, log.t)  # the rules of every log reader
    dts = np.diff(log.t)
    med = float(np.median(dts))
    if log.nu_dot is None and float(dts.max()) > GAP * med:  # differentiated across it
        k = int(np.argmax(dts))
        raise ValueError(
            f"{log.source}: column t: a step of {dts[k]:.3g} s after t = {log.t[k]:.6g} s, "
            f"more than {GAP:g} times the median step {med:.3g} s: nu cannot be differentiated "
            "across a gap; split the log there, or log u_dot ... r_dot"
        )
    if not np.any(log.tau):
        raise ValueError(
            f"{log.source}: columns X Y Z K M N: zero over the whole log; without applied "
            "forces the equations hold for any mass, so nothing can be identified"
        )
    span = log.nu.max(axis=0) - log.nu.min(axis=0)
    if np.all(span <= 1e-12 * max(1.0, float(np.abs(log.nu).max()))):
        raise ValueError(
            f"{log.source}: columns u v w p q r: constant over the whole log; without "
            "acceleration no inertial parameter can be identified"
        )
