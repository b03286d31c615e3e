"""A CasADi Function compiled to a shared library and called on numpy buffers, no copies.

CasADi's own call path converts every argument and result to ``DM`` (a few hundred
microseconds for the RTI linearization's 5000 numbers). Here the Function's C
(``CodeGenerator``) is compiled once with the system C compiler and called through its
external-function ABI with pointers into numpy arrays that the caller keeps: inputs are read
from, and outputs written into, those arrays in CasADi's column-major layout.

A library is compiled once a process for each C source (the same Function built again is
loaded, not compiled again); with ``RBK_SYM_COMPILE_CACHE`` set to a folder, libraries are
kept there by the hash of the compiler, its flags and the source, for later runs (the test
suite's workers share one). Without it nothing is written outside the run's temporaries.
"""

from __future__ import annotations

import ctypes
import hashlib
import os
import shutil
import subprocess
from pathlib import Path

import casadi as ca
import numpy as np

from rbk_sym.temporaries import temporary_dir

__all__ = ["CACHE_ENV", "CompiledFunction", "bind", "have_compiler"]

#: The environment variable naming a folder of compiled libraries kept between runs
CACHE_ENV = "RBK_SYM_COMPILE_CACHE"
_FLAGS = ("-O2", "-fPIC", "-shared")
#: The libraries this process loaded, by the hash of their compiler, flags and source
_LOADED: dict[str, ctypes.CDLL] = {}


def have_compiler() -> bool:
    """True when ``gcc`` or ``cc`` is on the PATH."""
    return shutil.which("gcc") is not None or shutil.which("cc") is not None


class CompiledFunction:
    """``f`` compiled (``-O2``), with inputs and outputs bound to fixed numpy buffers.

    ``inputs[i]`` and ``outputs[j]`` must be float64, C-contiguous and hold
    ``f.nnz_in(i)`` / ``f.nnz_out(j)`` numbers (dense, column-major); calling writes the
    outputs in place. The buffers must outlive this object.
    """

    def __init__(self, f: ca.Function, inputs: list[np.ndarray], outputs: list[np.ndarray]) -> None:
        cc = shutil.which("gcc") or shutil.which("cc")
        if cc is None:
            raise RuntimeError("no C compiler (gcc or cc) to compile the linearization")
        for what, bufs, n_io, nnz in (
            ("input", inputs, f.n_in(), f.nnz_in), ("output", outputs, f.n_out(), f.nnz_out),
        ):  # fmt: skip
            if len(bufs) != n_io:
                raise ValueError(f"{f.name()}: {n_io} {what}s expected, got {len(bufs)}")
            for i, b in enumerate(bufs):
                if b.dtype != np.float64 or not b.flags.c_contiguous or b.size != nnz(i):
                    raise ValueError(f"{f.name()}: {what} {i} must be {nnz(i)} contiguous float64")
        self._dir = temporary_dir("rbk_cf_")  # removed as the run ends, however it ends
        name = f"{f.name()}_cf"
        g = ca.CodeGenerator(
            f"{name}.c",
            {"with_header": False, "casadi_real": "double", "casadi_int": "long long int"},
        )
        g.add(f)
        src = Path(g.generate(str(self._dir) + "/"))
        self._lib = _library(cc, src, self._dir / f"lib{name}.so")
        self._fn = getattr(self._lib, f.name())
        self._fn.restype = ctypes.c_int
        self._bind(f, inputs, outputs)

    def clone(self, inputs: list[np.ndarray], outputs: list[np.ndarray]) -> CompiledFunction:
        """The same compiled code on other buffers and work arrays (for another thread)."""
        other = object.__new__(CompiledFunction)
        other._dir, other._lib, other._fn = self._dir, self._lib, self._fn
        other._bind(self._f, inputs, outputs)
        return other

    def _bind(self, f: ca.Function, inputs: list[np.ndarray], outputs: list[np.ndarray]) -> None:
        self._f = f
        self._keep = (inputs, outputs)
        self._arg = (ctypes.c_void_p * max(f.sz_arg(), 1))(*[b.ctypes.data for b in inputs])
        self._res = (ctypes.c_void_p * max(f.sz_res(), 1))(*[b.ctypes.data for b in outputs])
        self._iw = np.zeros(max(f.sz_iw(), 1), dtype=np.int64)
        self._w = np.zeros(max(f.sz_w(), 1))
        self._args = (
            self._arg,
            self._res,
            self._iw.ctypes.data_as(ctypes.c_void_p),
            self._w.ctypes.data_as(ctypes.c_void_p),
            0,
        )

    def __call__(self) -> None:
        """Evaluate: read the input buffers, write the output buffers."""
        if self._fn(*self._args) != 0:
            raise RuntimeError("the compiled function reported an error")


def _library(cc: str, src: Path, lib: Path) -> ctypes.CDLL:
    """``src`` compiled to ``lib`` and loaded: once a process, once a cache (``CACHE_ENV``)."""
    key = hashlib.sha256("\0".join([cc, *_FLAGS, ""]).encode() + src.read_bytes()).hexdigest()
    if key in _LOADED:
        return _LOADED[key]
    cache = os.environ.get(CACHE_ENV)
    kept = Path(cache) / f"{key[:32]}.so" if cache else None
    if kept is not None and kept.is_file():
        lib = kept
    else:
        subprocess.run(
            [cc, *_FLAGS, str(src), "-o", str(lib), "-lm"],
            check=True,
            capture_output=True,
            env={**os.environ, "TMPDIR": str(lib.parent)},  # its temporaries go with ours
        )
        if kept is not None:  # published whole: a name that is there is a complete library
            try:
                kept.parent.mkdir(parents=True, exist_ok=True)
                part = kept.with_name(f".{kept.name}.{os.getpid()}")
                shutil.copyfile(lib, part)
                os.replace(part, kept)
            except OSError:
                pass  # the cache is an optimization: a read-only or full disk does not fail the run
    _LOADED[key] = ctypes.CDLL(str(lib))
    return _LOADED[key]


class _Evaluated:
    """:class:`CompiledFunction`'s interface through CasADi's own call (no compiler)."""

    def __init__(self, f: ca.Function, inputs: list[np.ndarray], outputs: list[np.ndarray]) -> None:
        self._f, self._inputs, self._outputs = f, inputs, outputs

    def __call__(self) -> None:
        res = self._f(*self._inputs)
        for buf, val in zip(
            self._outputs, res if isinstance(res, (list, tuple)) else [res], strict=True
        ):
            buf[:] = np.asarray(ca.DM(val)).ravel(order="F")


def bind(
    f: ca.Function, inputs: list[np.ndarray], outputs: list[np.ndarray], *, compile: bool = True
) -> CompiledFunction | _Evaluated:
    """A CasADi Function bound to fixed input and output buffers.

    ``f`` bound to buffers: compiled when ``compile`` and a C compiler is there, else
    evaluated by CasADi; either way, calling it writes the outputs in place.
    """
    if compile and have_compiler():
        return CompiledFunction(f, inputs, outputs)
    return _Evaluated(f, inputs, outputs)
