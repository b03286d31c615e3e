"""JSON out, always valid (RFC 8259): a non-finite number is an error, never ``NaN``."""

from __future__ import annotations

import json
from typing import Any

from rbk_sym.errors import require_finite

__all__ = ["dumps"]


def dumps(obj: Any, what: str = "") -> str:
    """``obj`` as indented JSON; ``NumericalError`` naming the first non-finite number."""
    require_finite(obj, what)
    return json.dumps(obj, indent=2, allow_nan=False)
