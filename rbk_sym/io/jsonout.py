"""JSON out, always valid (RFC 8259): a non-finite number is an error, never ``NaN``."""

from __future__ import annotations

import json
from typing import Any

from rbk_sym.errors import require_finite

__all__ = ["dumps"]


def dumps(obj: Any, what: str = "", indent: int | None = 2) -> str:
    """``obj`` as JSON, ``indent`` None: on one line.

    ``NumericalError`` naming the first non-finite number.
    """
    require_finite(obj, what)
    return json.dumps(obj, indent=indent, allow_nan=False)
