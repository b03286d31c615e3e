"""RTI's Gauss-Newton QP in the increments ``dw``, defined once stage by stage.

:func:`stage_qp` is the one definition; :func:`sparse_qp` lays it out as one sparse QP over the
whole ``dw`` (CasADi's ``conic`` interface, and :mod:`rbk_sym.mpc.export`'s qrqp for C), and
:mod:`rbk_sym.mpc.solvers` writes it stage-wise into HPIPM's OCP-QP buffers.

Stage ``k`` (``dz_k``, ``dv_k``), with the residual ``y`` of :class:`~rbk_sym.mpc.ocp.Ocp`
and its Jacobians ``Jz``, ``Jv``: Hessian blocks ``Hzz = 2 Jz' W Jz``, ``Hvz = 2 Jv' W Jz``,
``Hvv = 2 Jv' W Jv`` and gradients ``gz = 2 Jz' W y``, ``gv = 2 Jv' W y + l1``; dynamics
``dz_{k+1} = A_k dz_k + B_k dv_k + b_k``; constraint rows ``C_k dz_k + D_k dv_k`` within
``[h_lo - h, h_hi - h]``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

from rbk_sym.mpc.bounds import closed
from rbk_sym.mpc.ocp import Ocp

__all__ = [
    "COST_OUT",
    "STAGE_OUT",
    "SparseQp",
    "linearization",
    "sparse_qp",
    "stage_cost",
    "stage_qp",
    "terminal",
]

#: The outputs of one stage of :func:`linearization`, in order.
STAGE_OUT = ("z_next", "A", "B", "Hzz", "Hvz", "Hvv", "gz", "gv", "h", "C", "D")


#: The outputs of :func:`stage_cost`, in order (the last ones of :data:`STAGE_OUT`).
COST_OUT = STAGE_OUT[3:]


def stage_cost(ocp: Ocp) -> ca.Function:
    """``(z, v, r, u_ref) -> COST_OUT``: one stage's Gauss-Newton cost and constraint rows.

    The previous-input states carry no cost of their own; a tiny weight there keeps HPIPM's
    Riccati recursion well conditioned without changing the solution measurably.
    """
    nz, nv, nx = ocp.dims.nz, ocp.dims.nv, ocp.dims.nx
    z, v = ca.SX.sym("z", nz), ca.SX.sym("v", nv)
    r, ur = ca.SX.sym("r", nx), ca.SX.sym("u_ref", ocp.dims.n_u)
    y = ocp.cost.res(z, v, r, ur)
    W = ca.DM(ocp.cost.W)
    Jz, Jv = ca.jacobian(y, z), ca.jacobian(y, v)
    reg = 1e-9 * max(1.0, float(np.abs(ocp.cost.R).max()))
    Hzz = 2 * ca.mtimes([Jz.T, W, Jz]) + ca.diag(ca.DM(np.r_[np.zeros(nx), reg * np.ones(nz - nx)]))
    h = ocp.constraints.h(z, v)
    outs = [Hzz, 2 * ca.mtimes([Jv.T, W, Jz]), 2 * ca.mtimes([Jv.T, W, Jv]),
            2 * ca.mtimes([Jz.T, W, y]), 2 * ca.mtimes([Jv.T, W, y]) + ca.DM(ocp.cost.l1), h,
            ca.jacobian(h, z), ca.jacobian(h, v)]  # fmt: skip
    return ca.Function("qp_cost", [z, v, r, ur], outs, ["z", "v", "r", "u_ref"], list(COST_OUT))


def linearization(ocp: Ocp, opts: dict[str, Any] | None = None) -> ca.Function:
    """``(Z, V, R, u_ref, theta) -> STAGE_OUT`` for all ``N`` stages in one mapped call.

    ``R`` holds the references of stages ``0..N-1`` as columns; ``u_ref`` and ``theta`` are
    repeated. The dynamics and their Jacobians, then :func:`stage_cost`.
    """
    z, v = ca.SX.sym("z", ocp.dims.nz), ca.SX.sym("v", ocp.dims.nv)
    r, ur, th = (
        ca.SX.sym("r", ocp.dims.nx),
        ca.SX.sym("u_ref", ocp.dims.n_u),
        ca.SX.sym("theta", ocp.dims.n_p),
    )
    nxt = ocp.model.Fz(z, v, th)
    outs = [nxt, ca.jacobian(nxt, z), ca.jacobian(nxt, v), *stage_cost(ocp)(z, v, r, ur)]
    f = ca.Function("qp_stage", [z, v, r, ur, th], outs, ["z", "v", "r", "u_ref", "theta"],
                    list(STAGE_OUT), opts or {})  # fmt: skip
    return f.map(ocp.dims.N, [False, False, False, True, True], [False] * len(outs), {})


def terminal(ocp: Ocp) -> tuple[np.ndarray, np.ndarray]:
    """``(Hzz_N, Pz)``: the terminal Hessian on ``z_N`` and the weight of ``x_N - r_N``."""
    reg = 1e-9 * max(1.0, float(np.abs(ocp.cost.R).max()))
    Pz = reg * np.eye(ocp.dims.nz)
    Pz[: ocp.dims.nx, : ocp.dims.nx] = ocp.cost.P
    return 2 * Pz, Pz


def stage_qp(
    ocp: Ocp, lin: ca.Function, w: ca.MX, z0: ca.MX, R: ca.MX, ur: ca.MX, th: ca.MX
) -> dict[str, ca.MX]:
    """The RTI QP in the increments, stage by stage (column block k is stage k).

    ``R`` is ``nx x (N + 1)``, the reference of each stage. Keys: :data:`STAGE_OUT`'s matrices
    as ``A``, ``B``, ``Hzz``/``Hvz``/``Hvv`` (N + 1 blocks of ``Hzz``, the last terminal),
    ``b``, ``gz`` (N + 1 columns), ``gv``; the bounds of ``dz`` (``lbz``, ``ubz``: the first
    column fixes ``dz_0 = z0 - z_0``), of ``dv`` (``lbv``, ``ubv``) and of the rows (``lg``,
    ``ug``; stage 0 keeps only its first ``n_rate`` rows).
    """
    N, nz, nv = ocp.dims.N, ocp.dims.nz, ocp.dims.nv
    stages = ca.reshape(w[: N * (nz + nv)], nz + nv, N)
    Z, V = stages[:nz, :], stages[nz:, :]
    Zall = ca.horzcat(Z, w[N * (nz + nv) :])
    o = dict(zip(STAGE_OUT, lin(Z, V, R[:, :N], ur, th), strict=True))
    H_N, Pz = terminal(ocp)
    eN = Zall[:, N] - ca.vertcat(R[:, N], ca.DM.zeros(nz - ocp.dims.nx))
    lbw, ubw = closed(ocp.constraints.lbw, ocp.constraints.ubw)
    lbz, ubz = ca.DM(lbw[:nz]), ca.DM(ubw[:nz])
    lbv, ubv = ca.DM(lbw[nz : nz + nv]), ca.DM(ubw[nz : nz + nv])
    t = {
        "A": o["A"], "B": o["B"], "b": o["z_next"] - Zall[:, 1:],
        "Hzz": ca.horzcat(o["Hzz"], ca.DM(H_N)), "Hvz": o["Hvz"], "Hvv": o["Hvv"],
        "gz": ca.horzcat(o["gz"], ca.mtimes(ca.DM(2 * Pz), eN)), "gv": o["gv"],
        "lbz": ca.horzcat(z0 - Zall[:, 0], ca.repmat(lbz, 1, N) - Zall[:, 1:]),
        "ubz": ca.horzcat(z0 - Zall[:, 0], ca.repmat(ubz, 1, N) - Zall[:, 1:]),
        "lbv": ca.repmat(lbv, 1, N) - V, "ubv": ca.repmat(ubv, 1, N) - V,
        "C": o["C"], "D": o["D"],
        "lg": ca.repmat(ca.DM(ocp.constraints.h_lo), 1, N) - o["h"],
        "ug": ca.repmat(ca.DM(ocp.constraints.h_hi), 1, N) - o["h"],
    }  # fmt: skip
    return t


@dataclass(frozen=True, eq=False)
class SparseQp:
    """The RTI QP in the sparse layout of the whole increment ``dw``.

    ``data(w, z0, R, u_ref, theta) -> (h, g, a, lba, uba, lbx, ubx)``; ``h`` has the pattern
    ``H_sp``, ``a`` the pattern ``A_sp``.
    """

    H_sp: ca.Sparsity
    A_sp: ca.Sparsity
    data: ca.Function


class _Layout:
    """A sparse matrix assembled from blocks of mapped outputs, as gather indices.

    ``place(src, k, r0, c0)`` puts stage ``k``'s block of the source ``src`` (a mapped output
    of pattern ``pattern``) at row ``r0``, column ``c0``; ``const`` puts a number. ``build``
    gives the pattern and, per nonzero in its order, the index into ``[src_0; src_1; ...;
    consts]``.
    """

    def __init__(self, shape: tuple[int, int], sources: list[tuple[str, ca.Sparsity, int]]) -> None:
        self.shape = shape
        self.offset: dict[str, int] = {}
        self.pattern: dict[str, ca.Sparsity] = {}
        n = 0
        for name, sp, stages in sources:
            self.offset[name], self.pattern[name] = n, sp
            n += sp.nnz() * stages
        self.n_src = n
        self.entries: dict[tuple[int, int], float] = {}
        self.consts: list[float] = []

    def place(
        self, name: str, k: int, r0: int, c0: int, transpose: bool = False, rows_below: int = -1
    ) -> None:
        sp = self.pattern[name]
        rows, cols = sp.get_triplet()
        base = self.offset[name] + k * sp.nnz()
        for j, (i, c) in enumerate(zip(rows, cols, strict=True)):
            if 0 <= rows_below <= i:  # only the block's first rows_below rows
                continue
            rc = (r0 + c, c0 + i) if transpose else (r0 + i, c0 + c)
            self.entries[rc] = base + j

    def const(self, r: int, c: int, value: float) -> None:
        self.entries[(r, c)] = -1 - len(self.consts)
        self.consts.append(value)

    def build(self) -> tuple[ca.Sparsity, np.ndarray, np.ndarray]:
        keys = sorted(self.entries, key=lambda rc: (rc[1], rc[0]))  # column-major
        sp = ca.Sparsity.triplet(*self.shape, [r for r, _ in keys], [c for _, c in keys])
        idx = np.array([self.entries[k] for k in keys])
        idx = np.where(idx < 0, self.n_src + (-1 - idx), idx)
        return sp, idx, np.array(self.consts)


def sparse_qp(ocp: Ocp, lin: ca.Function) -> SparseQp:
    """The QP of :func:`stage_qp` in the sparse layout of the whole ``dw``."""
    N, nz, nv = ocp.dims.N, ocp.dims.nz, ocp.dims.nv
    stage = lin.sparsity_out
    pat = {n: stage(i) for i, n in enumerate(STAGE_OUT)}
    one = {n: ca.Sparsity(p.size1(), p.size2() // N, *_first_block(p, N)) for n, p in pat.items()}
    Hn = ca.Sparsity.dense(nz, nz)
    H = _Layout((ocp.dims.nw, ocp.dims.nw), [("Hzz", one["Hzz"], N), ("HzzN", Hn, 1),
                                   ("Hvz", one["Hvz"], N), ("Hvv", one["Hvv"], N)])  # fmt: skip
    for k in range(N):
        c = k * (nz + nv)
        H.place("Hzz", k, c, c)
        H.place("Hvz", k, c + nz, c)
        H.place("Hvz", k, c, c + nz, transpose=True)
        H.place("Hvv", k, c + nz, c + nz)
    H.place("HzzN", 0, N * (nz + nv), N * (nz + nv))
    H_sp, H_idx, H_c = H.build()
    n_rows = N * nz + sum(ocp.dims.stage_ng)
    A = _Layout((n_rows, ocp.dims.nw), [("A", one["A"], N), ("B", one["B"], N), ("C", one["C"], N),
                                   ("D", one["D"], N)])  # fmt: skip
    row = 0
    for k in range(N):
        c = k * (nz + nv)
        A.place("A", k, row, c)
        A.place("B", k, row, c + nz)
        for i in range(nz):
            A.const(row + i, c + nz + nv + i, -1.0)
        row += nz
        m = ocp.dims.rows(k)
        if m:
            A.place("C", k, row, c, rows_below=m)
            A.place("D", k, row, c + nz, rows_below=m)
            row += m
    A_sp, A_idx, A_c = A.build()

    w, z0 = ca.MX.sym("w", ocp.dims.nw), ca.MX.sym("z0", nz)
    R, ur = ca.MX.sym("r", ocp.dims.nx, N + 1), ca.MX.sym("u_ref", ocp.dims.n_u)
    th = ca.MX.sym("theta", ocp.dims.n_p)
    t = stage_qp(ocp, lin, w, z0, R, ur, th)
    srcH = ca.vertcat(t["Hzz"].nz[:], t["Hvz"].nz[:], t["Hvv"].nz[:], ca.DM(H_c))
    srcA = ca.vertcat(t["A"].nz[:], t["B"].nz[:], t["C"].nz[:], t["D"].nz[:], ca.DM(A_c))
    Hm = ca.MX(H_sp, srcH[H_idx.tolist()])
    Am = ca.MX(A_sp, srcA[A_idx.tolist()])

    def interleave(zs: ca.MX, vs: ca.MX) -> ca.MX:  # stage columns -> [z0, v0, ..., zN]
        return ca.vertcat(*[ca.vertcat(zs[:, k], vs[:, k]) for k in range(N)], zs[:, N])

    lo, hi = [], []  # per stage: the dynamics rows, then its constraint rows
    for k in range(N):
        lo.append(-t["b"][:, k])
        hi.append(-t["b"][:, k])
        m = ocp.dims.rows(k)
        if m:
            lo.append(t["lg"][:m, k])
            hi.append(t["ug"][:m, k])
    data = ca.Function(
        "rti_qp_data", [w, z0, R, ur, th],
        [Hm, interleave(t["gz"], t["gv"]), Am, ca.vertcat(*lo), ca.vertcat(*hi),
         interleave(t["lbz"], t["lbv"]), interleave(t["ubz"], t["ubv"])],
        ["w", "z0", "r", "u_ref", "theta"], ["h", "g", "a", "lba", "uba", "lbx", "ubx"],
    )  # fmt: skip
    return SparseQp(H_sp, A_sp, data)


def _first_block(p: ca.Sparsity, N: int) -> tuple[list[int], list[int]]:
    """Column pointers and rows of the first of ``N`` equal horizontal blocks of ``p``."""
    n = p.size2() // N
    colind = list(p.colind())[: n + 1]
    return colind, list(p.row())[: colind[-1]]
