"""The two kinds of failure a run can end in, and how the command line reports them.

- ``ValueError``: the user's input breaks a rule. The message starts with the field or
  parameter and states the rule; the CLI prints it on one line and exits 2.
- :class:`NumericalError`: a valid run failed numerically (an integrator or solver gave up,
  a result is not finite). The CLI prints one line naming what failed and exits 1; a
  non-finite number is never reported as a result.
"""

from __future__ import annotations

import math
from typing import Any

__all__ = ["InputWarning", "NumericalError", "require_finite"]


class NumericalError(RuntimeError):
    """A valid run that failed numerically; the message names what failed."""


class InputWarning(UserWarning):
    """Valid input that is likely not what the user meant; the message names the field.

    The CLI prints each one once, as one line (``rbk-sym CMD: warning: ...``), and goes on.
    """


def require_finite(value: Any, what: str) -> None:
    """``NumericalError`` naming the first non-finite number inside ``value``.

    ``value`` may nest lists, dicts, tuples and arrays; the name is its path, e.g.
    ``solve_ms.median``.
    """
    bad = _first_non_finite(value, what)
    if bad is not None:
        raise NumericalError(f"{bad}: not finite; the run failed numerically")


def _first_non_finite(v: Any, path: str) -> str | None:
    if isinstance(v, dict):
        for k, x in v.items():
            found = _first_non_finite(x, f"{path}.{k}" if path else str(k))
            if found:
                return found
        return None
    if isinstance(v, (list, tuple)):
        for i, x in enumerate(v):
            found = _first_non_finite(x, f"{path}[{i}]")
            if found:
                return found
        return None
    if hasattr(v, "tolist") and not isinstance(v, (str, bytes)):
        return _first_non_finite(v.tolist(), path)
    if isinstance(v, float) and not math.isfinite(v):
        return path or "value"
    return None
