"""Thin backend layer: the few array operations the chapter's formulas need.

Every formula in :mod:`rbk_sym` is written once against this layer and runs unchanged on
SymPy (exact algebra), CasADi SX/MX/DM (derivatives, code generation, optimization) and numpy
(quick numbers). Arithmetic (``+``, ``-``, scalar ``*``, ``@``, ``.T``, indexing) is native to
all three; only construction, concatenation and linear solves differ, and those live here.

Vectors are columns: ``(n, 1)`` in SymPy and CasADi, 1-D arrays of length ``n`` in numpy.
The backend is picked from the arguments: any CasADi object selects CasADi, else any SymPy
object selects SymPy, else numpy.
"""

from __future__ import annotations

import casadi as ca
import numpy as np
import sympy as sp

from rbk_sym.backend.base import Backend, Expr
from rbk_sym.backend.casadi_backend import CasadiBackend
from rbk_sym.backend.numpy_backend import NumpyBackend
from rbk_sym.backend.sympy_backend import SympyBackend

__all__ = [
    "NUMPY",
    "Backend",
    "CasadiBackend",
    "Expr",
    "NumpyBackend",
    "SympyBackend",
    "backend_for",
]

#: The numpy backend (one instance: backends hold no state).
NUMPY = NumpyBackend()
_SYMPY = SympyBackend()
_CASADI = {k: CasadiBackend(k) for k in (ca.SX, ca.MX, ca.DM)}


def _leaves(x: Expr) -> list[Expr]:
    if isinstance(x, (list, tuple)):
        return [leaf for item in x for leaf in _leaves(item)]
    if isinstance(x, np.ndarray) and x.dtype == object:
        return list(x.reshape(-1))
    return [x]


def backend_for(*args: Expr) -> Backend:
    """The backend that can hold every argument (CasADi > SymPy > numpy).

    Raises ``TypeError`` when SX and MX are mixed, which CasADi cannot combine.
    """
    kinds: set[type] = set()
    symbolic = False
    for leaf in (leaf for a in args for leaf in _leaves(a)):
        if isinstance(leaf, ca.SX):
            kinds.add(ca.SX)
        elif isinstance(leaf, ca.MX):
            kinds.add(ca.MX)
        elif isinstance(leaf, ca.DM):
            kinds.add(ca.DM)
        elif isinstance(leaf, (sp.Basic, sp.MatrixBase)):
            symbolic = True
    if ca.SX in kinds and ca.MX in kinds:
        raise TypeError("cannot mix CasADi SX and MX in one expression")
    for k in (ca.SX, ca.MX, ca.DM):
        if k in kinds:
            return _CASADI[k]
    return _SYMPY if symbolic else NUMPY
