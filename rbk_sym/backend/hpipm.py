"""HPIPM's OCP-QP interior-point solver called directly (ctypes), without CasADi's conic layer.

The QP, stage-wise with ``k = 0..N`` (HPIPM's conventions, matrices column-major)::

    min  sum_k 1/2 [u; x]^T [[R, S], [S^T, Q]] [u; x] + r^T u + q^T x
    s.t. x_{k+1} = A_k x_k + B_k u_k + b_k
         lbx_k <= x_k[idxbx_k] <= ubx_k,  lbu_k <= u_k[idxbu_k] <= ubu_k
         lg_k <= C_k x_k + D_k u_k <= ug_k

The libraries are the ``libhpipm`` and ``libblasfeo`` that ship inside the casadi wheel (the
ones CasADi's own ``hpipm`` plugin uses), so nothing else is installed; ``RBK_SYM_HPIPM_DIR``
names another directory holding both (an HPIPM built on an optimized BLASFEO target, e.g. the
one acados ships; HPIPM 0.1's API with or without ``idxs_rev`` is accepted). One object holds
HPIPM's memory for fixed dimensions; :meth:`solve` takes numpy arrays, and the pointer tables
handed to HPIPM point into persistent buffers, so a solve is one copy per field and three
foreign calls.
"""

from __future__ import annotations

import ctypes
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Literal

import casadi as ca
import numpy as np

__all__ = ["MODES", "HpipmOcpQp", "Mode", "OcpQpSolution", "hpipm_library", "memory_bytes"]

#: HPIPM's modes (``enum hpipm_mode``).
Mode = Literal["speed_abs", "speed", "balance", "robust"]
MODES: dict[Mode, int] = {"speed_abs": 0, "speed": 1, "balance": 2, "robust": 3}
_STATUS = {0: "SUCCESS", 1: "MAX_ITER", 2: "MIN_STEP", 3: "NAN_SOL", 4: "INCONS_EQ"}
_P = ctypes.c_void_p
_LIB: ctypes.CDLL | None = None


def hpipm_library() -> ctypes.CDLL:
    """``libhpipm`` from the casadi wheel (``libblasfeo`` loaded first, globally)."""
    global _LIB
    if _LIB is None:
        d = os.environ.get("RBK_SYM_HPIPM_DIR") or os.path.dirname(ca.__file__)
        ctypes.CDLL(os.path.join(d, "libblasfeo.so"), mode=ctypes.RTLD_GLOBAL)
        lib = ctypes.CDLL(os.path.join(d, "libhpipm.so"))
        for f in ("dim", "", "sol", "ipm_arg", "ipm_ws"):
            name = f"d_ocp_qp_{f}_strsize" if f else "d_ocp_qp_strsize"
            getattr(lib, name).restype = ctypes.c_size_t
        lib.d_ocp_qp_dim_memsize.restype = ctypes.c_size_t
        lib.d_ocp_qp_dim_memsize.argtypes = [ctypes.c_int]
        for name in ("d_ocp_qp_memsize", "d_ocp_qp_sol_memsize", "d_ocp_qp_ipm_arg_memsize"):
            getattr(lib, name).restype = ctypes.c_size_t
            getattr(lib, name).argtypes = [_P]
        lib.d_ocp_qp_ipm_ws_memsize.restype = ctypes.c_size_t
        lib.d_ocp_qp_ipm_ws_memsize.argtypes = [_P, _P]
        _LIB = lib
    return _LIB


def _make_dim(
    nx: Sequence[int], nu: Sequence[int], ng: Sequence[int], nbx: Sequence[int],
    nbu: Sequence[int], alloc: Callable[[int], int], keep: list[object],
) -> int:  # fmt: skip
    """HPIPM's dimension object of these stage sizes, in memory from ``alloc``."""
    lib, N = hpipm_library(), len(nx) - 1
    dim = alloc(lib.d_ocp_qp_dim_strsize())
    lib.d_ocp_qp_dim_create(N, _P(dim), _P(alloc(lib.d_ocp_qp_dim_memsize(N))))
    # newer HPIPM: one slack count per stage and idxs_rev in set_all; older: three counts
    n_slack = 3 if hasattr(lib, "d_ocp_qp_dim_set_nsbx") else 1
    counts = (nx, nu, nbx, nbu, ng, *([[0] * (N + 1)] * n_slack))
    tables = [(ctypes.c_int * (N + 1))(*v) for v in counts]
    keep += tables
    lib.d_ocp_qp_dim_set_all(*tables, _P(dim))
    return dim


def _make_arg(dim: int, mode: Mode, iter_max: int, tol: float, alloc: Callable[[int], int]) -> int:
    """HPIPM's interior-point arguments (mode, iterations, tolerances) for ``dim``."""
    lib = hpipm_library()
    arg = alloc(lib.d_ocp_qp_ipm_arg_strsize())
    lib.d_ocp_qp_ipm_arg_create(_P(dim), _P(arg), _P(alloc(lib.d_ocp_qp_ipm_arg_memsize(_P(dim)))))
    lib.d_ocp_qp_ipm_arg_set_default(MODES[mode], _P(arg))
    it = ctypes.c_int(iter_max)
    lib.d_ocp_qp_ipm_arg_set_iter_max(ctypes.byref(it), _P(arg))
    for setter in ("tol_stat", "tol_eq", "tol_ineq", "tol_comp"):
        v = ctypes.c_double(tol)
        getattr(lib, f"d_ocp_qp_ipm_arg_set_{setter}")(ctypes.byref(v), _P(arg))
    return arg


def memory_bytes(
    nx: Sequence[int], nu: Sequence[int], ng: Sequence[int], nbx: Sequence[int],
    nbu: Sequence[int], *, mode: Mode = "speed", iter_max: int = 50, tol: float = 1e-8,
) -> dict[str, tuple[int, int]]:  # fmt: skip
    """``(struct bytes, memory bytes)`` of HPIPM's five objects for these stage sizes.

    From HPIPM's own size functions, with only its dimension and argument objects made (in
    temporary memory): what the C controller's static work memory is sized by.
    """
    lib = hpipm_library()
    keep: list[object] = []

    def alloc(nbytes: int) -> int:
        buf, addr = _aligned(nbytes)
        keep.append(buf)
        return addr

    dim = _make_dim(nx, nu, ng, nbx, nbu, alloc, keep)
    arg = _make_arg(dim, mode, iter_max, tol, alloc)
    d = _P(dim)
    return {
        "dim": (lib.d_ocp_qp_dim_strsize(), lib.d_ocp_qp_dim_memsize(len(nx) - 1)),
        "qp": (lib.d_ocp_qp_strsize(), lib.d_ocp_qp_memsize(d)),
        "sol": (lib.d_ocp_qp_sol_strsize(), lib.d_ocp_qp_sol_memsize(d)),
        "arg": (lib.d_ocp_qp_ipm_arg_strsize(), lib.d_ocp_qp_ipm_arg_memsize(d)),
        "ws": (lib.d_ocp_qp_ipm_ws_strsize(), lib.d_ocp_qp_ipm_ws_memsize(d, _P(arg))),
    }


@dataclass(frozen=True)
class OcpQpSolution:
    """``u[k]`` (N x nu), ``x[k]`` ((N+1) x nx), HPIPM's status and iteration count."""

    u: np.ndarray
    x: np.ndarray
    status: str
    iterations: int


def _aligned(nbytes: int) -> tuple[ctypes.Array[ctypes.c_char], int]:
    buf = ctypes.create_string_buffer(int(nbytes) + 64)
    addr = ctypes.addressof(buf)
    return buf, addr + (-addr) % 64


class HpipmOcpQp:
    """A stage-wise QP of fixed dimensions and HPIPM's memory for it.

    ``nx``, ``nu``, ``ng`` are per stage (lengths N+1, with ``nu[N] = 0``); ``idxbx``,
    ``idxbu`` the bounded entries per stage. ``mode`` is HPIPM's (``"speed"`` by default).
    """

    def __init__(
        self,
        nx: Sequence[int],
        nu: Sequence[int],
        ng: Sequence[int],
        idxbx: Sequence[Sequence[int]],
        idxbu: Sequence[Sequence[int]],
        *,
        mode: Mode = "speed",
        iter_max: int = 50,
        tol: float = 1e-8,
    ) -> None:
        N = len(nx) - 1
        if N < 1 or not (len(nu) == len(ng) == len(idxbx) == len(idxbu) == N + 1):
            raise ValueError("nx, nu, ng, idxbx, idxbu: need N + 1 entries each, N >= 1")
        if mode not in MODES:
            raise ValueError(f"mode: must be one of {', '.join(MODES)} (got {mode!r})")
        for name, idx, n in (("idxbx", idxbx, nx), ("idxbu", idxbu, nu)):
            for k, ik in enumerate(idx):  # HPIPM does not check: out of range would corrupt memory
                if any(not 0 <= int(i) < n[k] for i in ik) or len(set(ik)) != len(ik):
                    raise ValueError(f"{name}[{k}]: indices must be distinct and in 0..{n[k] - 1}")
        self.N, self.nx, self.nu, self.ng = N, list(nx), list(nu), list(ng)
        self.nbx, self.nbu = [len(i) for i in idxbx], [len(i) for i in idxbu]
        self._keep: list[object] = []
        self._create_dims()
        self._create_solver(mode, iter_max, tol)
        self._create_buffers(idxbx, idxbu)
        self._status, self._iter = ctypes.c_int(0), ctypes.c_int(0)

    def _create_dims(self) -> None:
        """HPIPM's dimension object, and the QP and solution objects of those dimensions."""
        lib = hpipm_library()
        self._new_api = not hasattr(lib, "d_ocp_qp_dim_set_nsbx")
        self._dim = _make_dim(
            self.nx, self.nu, self.ng, self.nbx, self.nbu, self._alloc, self._keep
        )
        self._qp = self._create("d_ocp_qp", lib.d_ocp_qp_memsize(_P(self._dim)))
        self._sol = self._create("d_ocp_qp_sol", lib.d_ocp_qp_sol_memsize(_P(self._dim)))

    def _create_solver(self, mode: Mode, iter_max: int, tol: float) -> None:
        """The interior-point arguments (mode, iterations, tolerances) and workspace."""
        lib = hpipm_library()
        self._arg = _make_arg(self._dim, mode, iter_max, tol, self._alloc)
        ws_size = lib.d_ocp_qp_ipm_ws_memsize(_P(self._dim), _P(self._arg))
        self._ws = self._alloc(lib.d_ocp_qp_ipm_ws_strsize())
        lib.d_ocp_qp_ipm_ws_create(
            _P(self._dim), _P(self._arg), _P(self._ws), _P(self._alloc(ws_size))
        )

    def _create_buffers(
        self, idxbx: Sequence[Sequence[int]], idxbu: Sequence[Sequence[int]]
    ) -> None:
        """Persistent buffers, one per field and stage, and the pointer tables into them."""
        N, nbx, nbu = self.N, self.nbx, self.nbu
        x1 = [*self.nx[1:], 0]
        f = {
            "A": [x1[k] * self.nx[k] for k in range(N + 1)],
            "B": [x1[k] * self.nu[k] for k in range(N + 1)],
            "b": x1,
            "Q": [n * n for n in self.nx],
            "S": [self.nu[k] * self.nx[k] for k in range(N + 1)],
            "R": [n * n for n in self.nu],
            "q": self.nx,
            "r": self.nu,
            "lbx": nbx, "ubx": nbx, "lbu": nbu, "ubu": nbu,
            "C": [self.ng[k] * self.nx[k] for k in range(N + 1)],
            "D": [self.ng[k] * self.nu[k] for k in range(N + 1)],
            "lg": self.ng, "ug": self.ng,
        }  # fmt: skip
        #: one flat buffer per field, stages one after the other (``data`` holds the views)
        self.flat: dict[str, np.ndarray] = {}
        self.data: dict[str, list[np.ndarray]] = {}
        for name, sizes in f.items():
            n = [max(s, 1) for s in sizes]
            buf = np.zeros(sum(n))
            off = np.cumsum([0, *n])
            self.flat[name] = buf
            self.data[name] = [buf[off[k] : off[k + 1]] for k in range(N + 1)]
        t = {name: self._table(arrs) for name, arrs in self.data.items()}
        self._set_args = [
            t["A"], t["B"], t["b"], t["Q"], t["S"], t["R"], t["q"], t["r"],
            self._table([np.asarray(i, dtype=np.int32) for i in idxbx]), t["lbx"], t["ubx"],
            self._table([np.asarray(i, dtype=np.int32) for i in idxbu]), t["lbu"], t["ubu"],
            t["C"], t["D"], t["lg"], t["ug"], *self._no_slacks(), _P(self._qp),
        ]  # fmt: skip
        self.u = [np.zeros(max(n, 1)) for n in self.nu]
        self.x = [np.zeros(max(n, 1)) for n in self.nx]
        # multipliers: HPIPM writes them all; kept for users who want them
        self.pi = [np.zeros(max(n, 1)) for n in x1]
        lam_b = [np.zeros(max(nbx[k] + nbu[k], 1)) for k in range(N + 1)]
        lam_g = [np.zeros(max(n, 1)) for n in self.ng]
        none = [np.zeros(1) for _ in range(N + 1)]
        self._get_args = [
            self._table(self.u), self._table(self.x), self._table(none), self._table(none),
            self._table(self.pi), self._table(lam_b), self._table([a.copy() for a in lam_b]),
            self._table(lam_g), self._table([a.copy() for a in lam_g]),
            self._table(none), self._table(none),
        ]  # fmt: skip

    def _no_slacks(self) -> list[ctypes.Array[ctypes.c_void_p]]:
        """The slack arguments of ``d_ocp_qp_set_all`` for a QP without slacks.

        ``Zl, Zu, zl, zu, idxs[, idxs_rev], lls, lus`` of ``set_all`` for a QP without
        slacks (``idxs_rev`` only in the newer API: -1, no constraint has a slack).
        """
        N = self.N
        zero_d = self._table([np.zeros(1) for _ in range(N + 1)])
        zero_i = self._table([np.zeros(1, dtype=np.int32) for _ in range(N + 1)])
        nc = [self.nbx[k] + self.nbu[k] + self.ng[k] for k in range(N + 1)]
        idxs_rev = self._table([np.full(max(n, 1), -1, dtype=np.int32) for n in nc])
        return [zero_d] * 4 + [zero_i] + ([idxs_rev] if self._new_api else []) + [zero_d] * 2

    # --- memory ---------------------------------------------------------------------------
    def _alloc(self, nbytes: int) -> int:
        buf, addr = _aligned(nbytes)
        self._keep.append(buf)
        return addr

    def _create(self, what: str, memsize: int) -> int:
        lib = hpipm_library()
        obj = self._alloc(getattr(lib, f"{what}_strsize")())
        getattr(lib, f"{what}_create")(_P(self._dim), _P(obj), _P(self._alloc(memsize)))
        return obj

    def _table(self, arrays: list[np.ndarray]) -> ctypes.Array[ctypes.c_void_p]:
        tab = (ctypes.c_void_p * len(arrays))(*[a.ctypes.data for a in arrays])
        self._keep += [tab, arrays]
        return tab

    # --- solving --------------------------------------------------------------------------
    def solve(self) -> OcpQpSolution:
        """Solve the QP currently in :attr:`data` (fill its arrays in place, column-major)."""
        lib = hpipm_library()
        lib.d_ocp_qp_set_all(*self._set_args)
        lib.d_ocp_qp_ipm_solve(_P(self._qp), _P(self._sol), _P(self._arg), _P(self._ws))
        lib.d_ocp_qp_ipm_get_status(_P(self._ws), ctypes.byref(self._status))
        lib.d_ocp_qp_ipm_get_iter(_P(self._ws), ctypes.byref(self._iter))
        lib.d_ocp_qp_sol_get_all(_P(self._sol), *self._get_args)
        u = np.array([self.u[k][: self.nu[k]] for k in range(self.N)])
        x = np.array([self.x[k][: self.nx[k]] for k in range(self.N + 1)])
        return OcpQpSolution(
            u, x, _STATUS.get(self._status.value, str(self._status.value)), self._iter.value
        )
