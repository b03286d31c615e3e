"""RTI's Gauss-Newton QP in the increments ``dw``, defined once stage by stage.

:func:`stage_qp` is the one definition; :func:`sparse_qp` lays it out as one sparse QP over the
whole ``dw`` (CasADi's ``conic`` interface, and :mod:`rbk_sym.mpc.export`'s qrqp for C), and
:mod:`rbk_sym.mpc.solvers` writes it stage-wise into HPIPM's OCP-QP buffers.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

from rbk_sym.mpc.ocp import Ocp

__all__ = ["SparseQp", "gauss_newton_weights", "linearization", "sparse_qp", "stage_qp"]


def linearization(ocp: Ocp, opts: dict[str, Any] | None = None) -> ca.Function:
    """``(Z, U) -> (Z_next, dF/dz, dF/du)`` for all ``N`` stages in one mapped call."""
    z, u = ca.SX.sym("z", ocp.nz), ca.SX.sym("u", ocp.n_u)
    nxt = ocp.Fz(z, u)
    lin = ca.Function("lin", [z, u], [nxt, ca.jacobian(nxt, z), ca.jacobian(nxt, u)], opts or {})
    return lin.map(ocp.N, "serial")


def gauss_newton_weights(ocp: Ocp) -> tuple[np.ndarray, np.ndarray]:
    """Stage and terminal weights of the shooting state, ``Qz`` and ``Pz`` (``nz x nz``).

    The previous-input states carry no cost; a tiny weight keeps HPIPM's Riccati recursion
    well conditioned without changing the solution measurably.
    """
    reg = 1e-9 * max(1.0, float(np.abs(ocp.R).max()))
    Qz, Pz = reg * np.eye(ocp.nz), reg * np.eye(ocp.nz)
    Qz[: ocp.nx, : ocp.nx] = ocp.Q
    Pz[: ocp.nx, : ocp.nx] = ocp.P
    return Qz, Pz


def stage_qp(
    ocp: Ocp, lin: ca.Function, w: ca.MX, z0: ca.MX, r: ca.MX, ur: ca.MX
) -> dict[str, ca.MX]:
    """The RTI QP in the increments, stage by stage (column k is stage k).

    ``dz_{k+1} = Az_k dz_k + Bu_k du_k + b_k``, ``b_k = F(z_k, u_k) - z_{k+1}``; gradients
    ``q`` (of dz, N + 1 columns) and ``r`` (of du) of the Gauss-Newton cost; bounds of
    ``dz`` (the first column fixes ``dz_0 = z0 - z_0``) and ``du``; rate rows
    ``lg <= du_k - dz_k[nx:] <= ug``.
    """
    N, nz, nu, nx = ocp.N, ocp.nz, ocp.n_u, ocp.nx
    Qz, Pz = gauss_newton_weights(ocp)
    stages = ca.reshape(w[: N * (nz + nu)], nz + nu, N)
    Z, U = stages[:nz, :], stages[nz:, :]
    Zall = ca.horzcat(Z, w[N * (nz + nu) :])
    Zn, Az, Bu = lin(Z, U)
    mask = ca.repmat(ca.DM(np.r_[np.ones(nx), np.zeros(nz - nx)]), 1, N + 1)
    E = (Zall - ca.repmat(ca.vertcat(r, ca.DM.zeros(nz - nx)), 1, N + 1)) * mask
    lbz, ubz = ca.DM(ocp.lbw[:nz]), ca.DM(ocp.ubw[:nz])
    t = {
        "Az": Az, "Bu": Bu, "b": Zn - Zall[:, 1:],
        "q": ca.horzcat(ca.mtimes(ca.DM(2 * Qz), E[:, :N]), ca.mtimes(ca.DM(2 * Pz), E[:, N])),
        "r": ca.mtimes(ca.DM(2 * ocp.R), U - ca.repmat(ur, 1, N)),
        "lbz": ca.horzcat(z0 - Zall[:, 0], ca.repmat(lbz, 1, N) - Zall[:, 1:]),
        "ubz": ca.horzcat(z0 - Zall[:, 0], ca.repmat(ubz, 1, N) - Zall[:, 1:]),
        "lbu": ca.repmat(ca.DM(ocp.u_lo), 1, N) - U,
        "ubu": ca.repmat(ca.DM(ocp.u_hi), 1, N) - U,
    }  # fmt: skip
    if ocp.du is not None:
        d = U - Z[nx:, :]
        t["lg"] = ca.repmat(ca.DM(-ocp.du), 1, N) - d
        t["ug"] = ca.repmat(ca.DM(ocp.du), 1, N) - d
    return t


@dataclass(frozen=True, eq=False)
class SparseQp:
    """The RTI QP in the sparse layout of the whole increment ``dw``.

    The RTI QP over the whole ``dw``: constant Hessian ``H``, constraint pattern ``A_sp``,
    and ``data(w, z0, r, u_ref) -> (g, a, lba, uba, lbx, ubx)`` (``a`` has pattern ``A_sp``).
    """

    H: ca.DM
    A_sp: ca.Sparsity
    data: ca.Function


def _a_pattern(ocp: Ocp, pat_z: np.ndarray, pat_u: np.ndarray) -> ca.Sparsity:
    """Rows per stage: dynamics ``A_k dz_k + B_k du_k - dz_{k+1}``, then the rate rows."""
    N, nz, nu, nx = ocp.N, ocp.nz, ocp.n_u, ocp.nx
    ng = nu if ocp.rate else 0
    A = np.zeros((N * (nz + ng), ocp.nw))
    for k in range(N):
        r0, c0 = k * (nz + ng), k * (nz + nu)
        A[r0 : r0 + nz, c0 : c0 + nz] = pat_z
        A[r0 : r0 + nz, c0 + nz : c0 + nz + nu] = pat_u
        A[r0 : r0 + nz, c0 + nz + nu : c0 + 2 * nz + nu] += np.eye(nz)
        if ocp.rate:
            A[r0 + nz : r0 + nz + nu, c0 + nz : c0 + nz + nu] = np.eye(nu)
            A[r0 + nz : r0 + nz + nu, c0 + nx : c0 + nz] = np.eye(nu)
    return ca.sparsify(ca.DM(A)).sparsity()


def _a_gather(
    ocp: Ocp, A_sp: ca.Sparsity, pat_z: np.ndarray, pat_u: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Gather indices of the nonzeros of the QP's constraint matrix ``A``.

    Where each nonzero of ``A`` comes from, as indices into ``[vec(Az); vec(Bu); consts]``,
    and the constants (the ``-I`` of ``dz_{k+1}`` and the rate rows' ``+-1``).
    """
    N, nz, nu, nx = ocp.N, ocp.nz, ocp.n_u, ocp.nx
    ng = nu if ocp.rate else 0
    rows, cols = (np.array(v) for v in A_sp.get_triplet())
    pos = {(int(r), int(c)): i for i, (r, c) in enumerate(zip(rows, cols, strict=True))}
    nnz, nAz = A_sp.nnz(), N * nz * nz
    index = nAz + N * nz * nu + np.arange(nnz)  # default: the constant at the same place
    consts = np.zeros(nnz)
    for k in range(N):
        r0, c0 = k * (nz + ng), k * (nz + nu)
        for i, j in zip(*np.nonzero(pat_z), strict=True):  # column-major in the mapped output
            index[pos[(r0 + i, c0 + j)]] = k * nz * nz + j * nz + i
        for i, j in zip(*np.nonzero(pat_u), strict=True):
            index[pos[(r0 + i, c0 + nz + j)]] = nAz + k * nz * nu + j * nz + i
        for i in range(nz):
            consts[pos[(r0 + i, c0 + nz + nu + i)]] = -1.0
        for i in range(ng):
            consts[pos[(r0 + nz + i, c0 + nz + i)]] = 1.0
            consts[pos[(r0 + nz + i, c0 + nx + i)]] = -1.0
    return index, consts


def sparse_qp(ocp: Ocp, lin: ca.Function) -> SparseQp:
    """The QP of :func:`stage_qp` in the sparse layout of the whole ``dw``."""
    N, nz, nu, nx = ocp.N, ocp.nz, ocp.n_u, ocp.nx
    Qz, Pz = gauss_newton_weights(ocp)
    blocks = [m for _ in range(N) for m in (2 * Qz, 2 * ocp.R)] + [2 * Pz]
    H = ca.DM(ca.diagcat(*[ca.DM(b) for b in blocks]))
    # structural nonzeros of dF/dz and dF/du (stage 0 of the mapped Jacobians)
    pat_z = np.array(ca.DM(lin.sparsity_out(1), 1))[:, :nz]
    pat_u = np.array(ca.DM(lin.sparsity_out(2), 1))[:, :nu]
    A_sp = _a_pattern(ocp, pat_z, pat_u)
    index, consts = _a_gather(ocp, A_sp, pat_z, pat_u)
    w = ca.MX.sym("w", ocp.nw)
    z0, r, ur = ca.MX.sym("z0", nz), ca.MX.sym("r", nx), ca.MX.sym("u_ref", nu)
    t = stage_qp(ocp, lin, w, z0, r, ur)
    src = ca.vertcat(ca.vec(t["Az"]), ca.vec(t["Bu"]), ca.DM(consts))
    A = ca.MX(A_sp, src[index.tolist()])

    def interleave(zs: ca.MX, us: ca.MX) -> ca.MX:  # stage columns -> [z0, u0, ..., zN]
        return ca.vertcat(*[ca.vertcat(zs[:, k], us[:, k]) for k in range(N)], zs[:, N])

    # Dynamics rows A_k dz_k + B_k du_k - dz_{k+1} = -b_k, then the rate rows.
    lo, hi = ([t["lg"]], [t["ug"]]) if ocp.rate else ([], [])
    lba = ca.vec(ca.vertcat(-t["b"], *lo))
    uba = ca.vec(ca.vertcat(-t["b"], *hi))
    data = ca.Function(
        "rti_qp_data", [w, z0, r, ur],
        [interleave(t["q"], t["r"]), A, lba, uba, interleave(t["lbz"], t["lbu"]), interleave(t["ubz"], t["ubu"])],
        ["w", "z0", "r", "u_ref"], ["g", "a", "lba", "uba", "lbx", "ubx"],
    )  # fmt: skip
    return SparseQp(H, A_sp, data)
