"""Checks on mass properties and on the names and texts of input files.

Each failure is a ``ValueError`` naming the field and the rule.
"""

from __future__ import annotations

import math
import unicodedata
from collections.abc import Collection
from typing import Any

import numpy as np

__all__ = [
    "check_inertia",
    "check_mass",
    "check_matrix",
    "check_positive_vector",
    "check_psd",
    "check_symmetric",
    "check_table",
    "check_text",
    "check_vector",
    "shown",
]

#: Unicode categories no name or text may hold: controls (a carriage return ends a comment line
#: in MATLAB, ESC drives a terminal), format characters (bidi overrides, zero widths) and the
#: line and paragraph separators; they reach generated C, m-files, XML and the terminal.
_UNSAFE = frozenset({"Cc", "Cf", "Cs", "Co", "Cn", "Zl", "Zp"})
#: Longest name or description (a line of a report, a comment, an XML attribute).
MAX_TEXT = 200


def check_text(value: Any, field: str, *, empty: bool = False) -> str:
    """``value`` if it is a string of at most :data:`MAX_TEXT` printable characters.

    ``empty``: an empty (or blank) string is allowed. ``ValueError`` names the first unsafe
    character by its code point and position.
    """
    if not isinstance(value, str) or (not empty and not value.strip()):
        raise ValueError(f"{field}: must be a {'' if empty else 'non-empty '}string")
    if len(value) > MAX_TEXT:
        raise ValueError(f"{field}: at most {MAX_TEXT} characters (got {len(value)})")
    for i, ch in enumerate(value):
        if unicodedata.category(ch) in _UNSAFE:
            raise ValueError(
                f"{field}: must not hold control or format characters "
                f"(U+{ord(ch):04X} at position {i + 1})"
            )
    return value


def shown(text: str) -> str:
    """``text`` as a message may print it: itself if safe, else its escaped Python form.

    A newline or an ESC sequence in a user's string then cannot forge or clear the output.
    """
    if all(unicodedata.category(ch) not in _UNSAFE for ch in text) and len(text) <= MAX_TEXT:
        return text
    return ascii(text[:MAX_TEXT]) + ("..." if len(text) > MAX_TEXT else "")


#: Relative tolerance for symmetry and the triangle inequality (round-off, not physics).
REL_TOL = 1e-9


def check_table(
    t: Any,
    field: str,
    allowed: Collection[str] | None = None,
    *,
    required: Collection[str] = (),
    header: str = "",
    kind: str = "",
) -> dict[str, Any]:
    """``t`` as a table (a TOML section) of keys from ``allowed`` (None: any) with the ``required``.

    ``field`` names it in the errors ("" for the file's top level), ``header`` is the TOML
    header they quote (default ``[field]``), ``kind`` what ``allowed`` belongs to ("a sphere").
    """
    if not isinstance(t, dict):
        raise ValueError(f"{field}: must be a table ({header or f'[{field}]'})")
    where = f"{field}." if field else ""
    keys = set(t) if allowed is None else set(allowed)
    unknown = sorted(set(t) - keys)
    if unknown:
        of = f" for {kind}" if kind else ""
        raise ValueError(
            f"{where}{unknown[0]}: unknown key{of} (allowed: {', '.join(sorted(keys))})"
        )
    missing = sorted(k for k in required if k not in t)
    if missing:
        raise ValueError(f"{where}{missing[0]}: missing required key")
    return t


def _number(x: Any, field: str) -> float:
    if isinstance(x, bool) or not isinstance(x, (int, float, np.integer, np.floating)):
        raise ValueError(f"{field}: must be a number (got {x!r})")
    try:
        return float(x)
    except OverflowError:  # an integer of hundreds of digits
        raise ValueError(f"{field}: {str(x)[:20]}... is beyond double precision") from None


def check_unique_name(name: Any, field: str, seen: set[str], becomes: str) -> str:
    """``name`` as an ASCII identifier not in ``seen`` (then added): what ``becomes`` of it."""
    if not isinstance(name, str) or not (name.isascii() and name.isidentifier()):
        raise ValueError(
            f"{field}: must be a name of ASCII letters, digits and _ (got {name!r}): it {becomes}"
        )
    if name in seen:
        raise ValueError(f"{field}: {name!r} is given twice")
    seen.add(name)
    return name


def check_mass(m: Any, field: str = "mass") -> float:
    """``m`` must be a finite number > 0 (kg)."""
    v = _number(m, field)
    if not math.isfinite(v) or v <= 0.0:
        raise ValueError(f"{field}: must be finite and > 0 kg (got {v!r})")
    return v


def check_vector(x: Any, n: int, field: str) -> np.ndarray:
    """``x`` must be a list of ``n`` finite numbers."""
    if isinstance(x, (str, bytes)) or not hasattr(x, "__len__"):
        raise ValueError(f"{field}: must be a list of {n} numbers (got {x!r})")
    if len(x) != n:
        raise ValueError(f"{field}: must have {n} entries (got {len(x)})")
    v = np.array([_number(e, f"{field}[{i}]") for i, e in enumerate(x)])
    bad = [i for i in range(n) if not math.isfinite(v[i])]
    if bad:
        raise ValueError(f"{field}[{bad[0]}]: must be finite (got {v[bad[0]]!r})")
    return v


def check_positive_vector(x: Any, n: int, field: str) -> np.ndarray:
    """``x`` must be ``n`` finite numbers, each > 0."""
    v = check_vector(x, n, field)
    bad = [i for i in range(n) if v[i] <= 0.0]
    if bad:
        raise ValueError(f"{field}[{bad[0]}]: must be > 0 (got {v[bad[0]]!r})")
    return v


def check_inertia(tensor: Any, field: str = "inertia_cg", triangle: bool = True) -> np.ndarray:
    """A validated 3x3 inertia dyadic (kg m^2).

    A 3x3 inertia dyadic: finite, symmetric, positive definite and, when ``triangle``,
    its principal moments satisfy ``I1 + I2 >= I3`` (and the two cyclic twins).

    The triangle inequality holds for every real mass distribution: ``I1 + I2 - I3 =
    2 int z'^2 dm >= 0`` in principal axes.
    """
    if isinstance(tensor, (str, bytes)) or not hasattr(tensor, "__len__") or len(tensor) != 3:
        raise ValueError(f"{field}: must be a 3x3 matrix (a list of 3 rows of 3 numbers)")
    A = np.array([check_vector(row, 3, f"{field}[{i}]") for i, row in enumerate(tensor)])
    scale = float(np.max(np.abs(A))) or 1.0
    asym = float(np.max(np.abs(A - A.T)))
    if asym > REL_TOL * scale:
        i, j = np.unravel_index(int(np.argmax(np.abs(A - A.T))), A.shape)
        raise ValueError(
            f"{field}: must be symmetric ({field}[{i}][{j}] = {A[i, j]!r} but "
            f"{field}[{j}][{i}] = {A[j, i]!r})"
        )
    A = 0.5 * A + 0.5 * A.T  # halves first: no overflow near the double range
    lam = np.linalg.eigvalsh(A / scale) * scale  # scaled: entries near the double range
    if lam[0] <= REL_TOL * scale:
        raise ValueError(
            f"{field}: must be positive definite (smallest eigenvalue {lam[0]:.6g} kg m^2)"
        )
    if triangle and lam[0] + lam[1] < lam[2] * (1.0 - REL_TOL):
        raise ValueError(
            f"{field}: principal moments {lam[0]:.6g}, {lam[1]:.6g}, {lam[2]:.6g} kg m^2 break "
            "the triangle inequality I1 + I2 >= I3 that every rigid body satisfies"
        )
    return A


def check_matrix(x: Any, n: int, field: str) -> np.ndarray:
    """An ``n x n`` matrix of finite numbers (a list of ``n`` rows)."""
    if isinstance(x, (str, bytes)) or not hasattr(x, "__len__") or len(x) != n:
        raise ValueError(f"{field}: must be a {n}x{n} matrix (a list of {n} rows of {n} numbers)")
    return np.array([check_vector(row, n, f"{field}[{i}]") for i, row in enumerate(x)])


def check_symmetric(A: np.ndarray, field: str) -> np.ndarray:
    """Symmetric ``A`` up to round-off (symmetrized), else ``ValueError`` naming the entry."""
    scale = float(np.max(np.abs(A))) or 1.0
    if float(np.max(np.abs(A - A.T))) > REL_TOL * scale:
        i, j = np.unravel_index(int(np.argmax(np.abs(A - A.T))), A.shape)
        raise ValueError(
            f"{field}: must be symmetric ({field}[{i}][{j}] = {A[i, j]!r} but "
            f"{field}[{j}][{i}] = {A[j, i]!r})"
        )
    return 0.5 * A + 0.5 * A.T


def check_psd(A: np.ndarray, field: str, rule: str, strict: bool = False) -> None:
    """Symmetric ``A`` positive semidefinite (or definite when ``strict``), up to round-off."""
    scale = float(np.max(np.abs(A))) or 1.0
    lam = np.linalg.eigvalsh(0.5 * A / scale + 0.5 * A.T / scale) * scale
    bad = lam[0] <= REL_TOL * scale if strict else lam[0] < -REL_TOL * scale
    if bad:
        raise ValueError(f"{field}: {rule} (smallest eigenvalue {lam[0]:.6g})")
