"""The QP solver's parts of the C controller (``rbk-sym mpc-c --qp``).

``hpipm``: HPIPM's OCP-QP interior-point method, the casadi wheel's library (double only).
``riccati``: the interior-point solver generated here at the OCP's sizes (``P_ipm.h``,
``P_ipm.c``, C99 and libm only, float or double).
"""

from __future__ import annotations

from rbk_sym.codegen.mpc.choices import REALS, QpSolver
from rbk_sym.codegen.mpc.model import real_typedef
from rbk_sym.codegen.printer import float_literal
from rbk_sym.io.preamble import preamble
from rbk_sym.io.templates import render
from rbk_sym.names import Real

__all__ = ["RICCATI_TOL", "ipm_files", "qp_parts", "riccati_values", "up64"]

#: The riccati solver's least tolerance (on mu and the rows' relative residuals): at 1e-6 its
#: closed loops equal HPIPM's (at 1e-10) to 1e-7 of each state's scale on the Otter and the
#: 6-DOF benchmark (tests/codegen/test_mpc_c_riccati.py); a float build stops at 1e-6 anyway.
RICCATI_TOL = 1e-8


def up64(n: int) -> int:
    """``n`` rounded up to a multiple of 64 (the work memory's alignment)."""
    return (n + 63) // 64 * 64


def qp_parts(v: dict[str, object], qp: QpSolver) -> dict[str, str]:
    """The QP solver's parts of the controller's C: its includes, its solve, its memory."""
    if qp == "hpipm":
        inc = "\n".join(f'#include "hpipm_d_ocp_qp{x}.h"' for x in ("", "_dim", "_ipm", "_sol"))
    else:
        inc = f'#include "{v["P"]}_ipm.h"\n#define NGR {v["ngr"]}  /* the most rows of a stage */'
    P = v["P"]
    if qp == "hpipm":
        doc = {"qp_name": "HPIPM",
               "qp_status_doc": "HPIPM's: 0 SUCCESS, 1 MAX_ITER, 2 MIN_STEP, 3 NAN_SOL, 4 INCONS_EQ",
               "work_doc": f"HPIPM's objects, which take {v['hpipm_bytes']} bytes with the HPIPM this\n"
                           " * was generated against, and a quarter more for other builds (ask"
                           f" {P}_work_size() for yours)."}  # fmt: skip
    else:
        doc = {"qp_name": f"{P}_ipm", "qp_status_doc": f"{P}_ipm's: 0 converged, 1 its budget ran out, 3 not finite",
               "work_doc": f"{P}_ipm's rows and work, exactly ({P}_work_size())."}  # fmt: skip
    return {
        **doc,
        "qp_includes": inc,
        "qp_solve": render("rbk_sym.codegen", f"mpc_qp_{qp}_solve.c.in", **v).rstrip("\n"),
        "qp_memory": render("rbk_sym.codegen", f"mpc_qp_{qp}_memory.c.in", **v).rstrip("\n"),
    }


def riccati_values(v: dict[str, object], real: Real) -> dict[str, object]:
    """``v`` for the Riccati solver: its rows and the bytes of its memory past the stage data.

    The bytes are those of ``P_qp_rows`` and ``P_ipm_work`` (``real`` numbers, ``int`` counts).
    """
    b = REALS[real]
    N, nz, nv = int(v["N"]), int(v["nz"]), int(v["nv"])  # type: ignore[call-overload]
    ngr = int(v["niv"]) + int(v["nix"]) + max(int(v["ng"]), int(v["n_rate"]))  # type: ignore[call-overload]
    ngr = max(ngr, 1)
    rows = b * ((N + 1) * ngr * (nv + nz) + 2 * (N + 1) * ngr + N * nv + (N + 1) * nz) + 4 * (N + 1)
    n = nz + nv
    work = b * (N * nv + (N + 1) * nz + 9 * (N + 1) * ngr + (N + 1) * n * n + (N + 1) * n
                + (N + 1) * nz * nz + 2 * N * nv * nz + N * nv * nv + (N + 1) * nz + N * nv
                + N * nv + (N + 1) * nz)  # fmt: skip
    tol = max(float(v["tol_value"]), RICCATI_TOL)  # type: ignore[arg-type]
    return {
        **v,
        "ngr": ngr,
        "hpipm_bytes_margin": up64(rows + 8) + up64(work),
        "tol": float_literal(tol),
    }


def ipm_files(v: dict[str, object], command: str, real: Real) -> dict[str, str]:
    """``P_ipm.h`` and ``P_ipm.c``: the interior-point solver at the OCP's sizes, in ``real``."""
    P = str(v["P"])
    vals = {"P": P, "PU": P.upper(), "real": real, "N": v["N"], "NX": v["nz"], "NU": v["nv"],
            "NG": v["ngr"], "real_typedef": real_typedef(P, real)}  # fmt: skip
    pre = preamble(f"The OCP-QP solver of the controller {P}.", command).rstrip("\n")
    return {f"{P}_ipm.h": pre + "\n" + render("rbk_sym.codegen", "ocp_ipm.h.in", **vals),
            f"{P}_ipm.c": pre + "\n" + render("rbk_sym.codegen", "ocp_ipm.c.in", **vals)}  # fmt: skip
