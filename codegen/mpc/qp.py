"""The QP solver's parts of the C controller (``rbk-sym mpc-c --qp``).

``hpipm``: HPIPM's OCP-QP interior-point method, the casadi wheel's library (double only).
``riccati``: the interior-point solver generated here at the OCP's sizes (``P_ipm.h``,
``P_ipm.c``, C99 and libm only, float or double).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

from rbk_sym.codegen.mpc.choices import REALS
from rbk_sym.codegen.mpc.model import c_ints, real_typedef
from rbk_sym.codegen.printer import float_literal
from rbk_sym.io.preamble import preamble
from rbk_sym.io.templates import render
from rbk_sym.names import Real

__all__ = [
    "RICCATI_TOL",
    "HpipmQp",
    "RiccatiQp",
    "Sizes",
    "ipm_files",
    "qp_parts",
    "riccati_qp",
    "up64",
]

#: The riccati solver's least tolerance (on mu and the rows' relative residuals): at 1e-6 its
#: closed loops equal HPIPM's (at 1e-10) to 1e-7 of each state's scale on the Otter and the
#: 6-DOF benchmark (tests/codegen/test_mpc_c_riccati.py); a float build stops at 1e-6 anyway.
RICCATI_TOL = 1e-8


def up64(n: int) -> int:
    """``n`` rounded up to a multiple of 64 (the work memory's alignment)."""
    return (n + 63) // 64 * 64


@dataclass(frozen=True, kw_only=True)
class Sizes:
    """The OCP's sizes the controller is laid out by (:class:`~rbk_sym.mpc.ocp_parts.OcpDims`).

    ``nz``, ``nv``: a stage's states and inputs of the QP (with the rate states); ``nix``,
    ``niv``: the bounded ones; ``ng`` the stage's general constraints, ``n_rate`` the rates.
    """

    N: int
    nx: int
    nu: int
    n_p: int
    nz: int
    nv: int
    nw: int
    ng: int
    nix: int
    niv: int
    n_rate: int

    @property
    def n_p1(self) -> int:
        """``n_p``, at least 1 (a C array has an element)."""
        return max(1, self.n_p)

    @property
    def ng1(self) -> int:
        """``ng``, at least 1."""
        return max(1, self.ng)


@dataclass(frozen=True, kw_only=True)
class HpipmQp:
    """``--qp hpipm``: HPIPM's mode, iterations, tolerance and the bytes of its objects."""

    kind: Literal["hpipm"] = "hpipm"
    #: bytes of HPIPM's objects with the library generated against (its ``*_memsize``)
    hpipm_bytes: int
    mode: int
    iter_cold: int
    iter_max: int
    tol: float
    #: the doubles of the scratch HPIPM's arguments and dimensions are made in
    scratch_doubles: int

    @property
    def work_bytes(self) -> int:
        """The work memory past the stage data: ``hpipm_bytes`` and a quarter (other builds)."""
        return up64(self.hpipm_bytes * 5 // 4)

    @property
    def ngr(self) -> int | None:
        """HPIPM lays out its own rows."""
        return None

    def values(self) -> dict[str, object]:
        """The template values of the solver's parts."""
        return {"hpipm_bytes": self.hpipm_bytes, "work_bytes": self.work_bytes, "mode": self.mode,
                "iter_cold": self.iter_cold, "iter_max": self.iter_max,
                "tol": float_literal(self.tol), "scratch_doubles": self.scratch_doubles}  # fmt: skip


@dataclass(frozen=True, kw_only=True)
class RiccatiQp:
    """``--qp riccati``: the generated solver's rows, its memory and its settings."""

    kind: Literal["riccati"] = "riccati"
    #: the most rows of a stage (bounds, general constraints and rates)
    ngr: int
    #: the bytes of ``P_qp_rows`` and ``P_ipm_work``, the memory past the stage data
    work_bytes: int
    iter_cold: int
    iter_max: int
    tol: float

    def values(self) -> dict[str, object]:
        """The template values of the solver's parts."""
        return {"ngr": self.ngr, "work_bytes": self.work_bytes, "iter_cold": self.iter_cold,
                "iter_max": self.iter_max, "tol": float_literal(self.tol)}  # fmt: skip


def qp_parts(P: str, qp: HpipmQp | RiccatiQp) -> dict[str, str]:
    """The QP solver's parts of the controller's C: its includes, its solve, its memory."""
    if isinstance(qp, HpipmQp):
        inc = "\n".join(f'#include "hpipm_d_ocp_qp{x}.h"' for x in ("", "_dim", "_ipm", "_sol"))
        doc = {"qp_name": "HPIPM",
               "qp_status_doc": "HPIPM's: 0 SUCCESS, 1 MAX_ITER, 2 MIN_STEP, 3 NAN_SOL, 4 INCONS_EQ",
               "work_doc": f"HPIPM's objects, which take {qp.hpipm_bytes} bytes with the HPIPM this\n"
                           " * was generated against, and a quarter more for other builds (ask"
                           f" {P}_work_size() for yours)."}  # fmt: skip
    else:
        inc = f'#include "{P}_ipm.h"\n#define NGR {qp.ngr}  /* the most rows of a stage */'
        doc = {"qp_name": f"{P}_ipm", "qp_status_doc": f"{P}_ipm's: 0 converged, 1 its budget ran out, 3 not finite",
               "work_doc": f"{P}_ipm's rows and work, exactly ({P}_work_size())."}  # fmt: skip
    v = {"P": P, **qp.values()}
    return {
        **doc,
        "qp_includes": inc,
        "qp_solve": render("rbk_sym.codegen", f"mpc_qp_{qp.kind}_solve.c.in", **v).rstrip("\n"),
        "qp_memory": render("rbk_sym.codegen", f"mpc_qp_{qp.kind}_memory.c.in", **v).rstrip("\n"),
    }


def riccati_qp(d: Sizes, real: Real, iter_cold: int, iter_max: int, tol: float) -> RiccatiQp:
    """The Riccati solver of the OCP of sizes ``d``, its tolerance at least :data:`RICCATI_TOL`.

    Its memory past the stage data is ``P_qp_rows`` and ``P_ipm_work`` (``real`` numbers,
    ``int`` counts).
    """
    b = REALS[real]
    N, nz, nv = d.N, d.nz, d.nv
    ngr = max(d.niv + d.nix + max(d.ng, d.n_rate), 1)
    rows = b * ((N + 1) * ngr * (nv + nz) + 2 * (N + 1) * ngr + N * nv + (N + 1) * nz) + 4 * (
        N + 1
    ) * (1 + ngr)
    n = nz + nv
    work = b * (N * nv + (N + 1) * nz + 9 * (N + 1) * ngr + (N + 1) * n * n + (N + 1) * n
                + (N + 1) * nz * nz + N * nv * nz + N * nv * nv + (N + 1) * nz + N * nv
                + N * nv + (N + 1) * nz)  # fmt: skip
    return RiccatiQp(ngr=ngr, work_bytes=up64(rows + 8) + up64(work), iter_cold=iter_cold,
                     iter_max=iter_max, tol=max(tol, RICCATI_TOL))  # fmt: skip


def ipm_files(
    P: str, d: Sizes, qp: RiccatiQp, command: str, real: Real, z_cols: Sequence[int]
) -> dict[str, str]:
    """``P_ipm.h`` and ``P_ipm.c``: the interior-point solver at the OCP's sizes, in ``real``.

    ``z_cols``: the structure of the columns of ``[B A]`` (:func:`~.model.z_columns`), which
    the Riccati recursion skips the products of.
    """
    if len(z_cols) != d.nv + d.nz:
        raise ValueError(f"z_cols: {len(z_cols)} columns, not nv + nz = {d.nv + d.nz}")
    vals = {"P": P, "PU": P.upper(), "real": real, "N": d.N, "NX": d.nz, "NU": d.nv,
            "NG": qp.ngr, "real_typedef": real_typedef(P, real), "zcol": c_ints(z_cols)}  # fmt: skip
    pre = preamble(f"The OCP-QP solver of the controller {P}.", command).rstrip("\n")
    return {f"{P}_ipm.h": pre + "\n" + render("rbk_sym.codegen", "ocp_ipm.h.in", **vals),
            f"{P}_ipm.c": pre + "\n" + render("rbk_sym.codegen", "ocp_ipm.c.in", **vals)}  # fmt: skip
