"""The time column of every log a command reads: one set of rules, one message form.

``identify --data`` (:mod:`rbk_sym.io.logs`), ``estimate`` and ``identify --log``
(:mod:`rbk_sym.io.sensor_log`) read logs whose ``t`` must be finite and increase (checked row by
row as they are read), and then (:func:`check_times`):

- its median step within :data:`STEP_RANGE` (seconds of vessel motion, not milliseconds or
  days);
- no step longer than :data:`MAX_STEP` (a logger stopped for hours is two logs: an estimator
  would predict across it step by step, minutes of work for nothing);
- no step below double's precision at the log's times (time from the start of the log).

Each refusal names the file, the row and the column ``t``.
"""

from __future__ import annotations

import numpy as np

__all__ = ["MAX_STEP", "STEP_RANGE", "check_times"]

#: Median sample steps a log of vessel motion can have, in seconds
STEP_RANGE = (1e-6, 1e4)
#: The longest single step (s) of a log
MAX_STEP = 1e4


def check_times(src: str, t: np.ndarray, row0: int = 2) -> None:
    """``ValueError`` for a time column ``t`` (increasing, finite) that breaks a rule above.

    ``row0`` is the file's row of ``t[0]`` (the header is row 1).
    """
    if t.size < 2:
        return
    dts = np.diff(t)
    med = float(np.median(dts))
    lo, hi = STEP_RANGE
    if not lo <= med <= hi:
        raise ValueError(
            f"{src}: column t: the median step is {med:.3g} s; a log of vessel motion needs time "
            f"in seconds with steps from {lo:g} to {hi:g} s"
        )
    k = int(np.argmax(dts))
    if dts[k] > MAX_STEP:
        raise ValueError(
            f"{src}: row {k + 1 + row0}, column t: a step of {dts[k]:.6g} s after t = {t[k]:.6g} "
            f"s, longer than {MAX_STEP:g} s; split the log there (its parts are logs of their own)"
        )
    t_max = float(np.abs(t).max())
    if float(dts.min()) < 1e-9 * t_max:
        raise ValueError(
            f"{src}: column t: steps of {dts.min():.3g} s at times near {t_max:.3g} s lose "
            "precision in double; give the time from the start of the log"
        )
