"""The generated Riccati interior-point OCP-QP solver against HPIPM on random QPs."""

from __future__ import annotations

import ctypes
import subprocess
from pathlib import Path

import numpy as np
import pytest

from rbk_sym.backend.hpipm import HpipmOcpQp
from rbk_sym.codegen.mpc.model import real_typedef
from rbk_sym.io.templates import render

N, NX, NU = 12, 4, 2
IX = (0, 2)  # the bounded states (stages 1..N)
NGEN = 1  # general rows per stage < N

DRIVER = r"""
#include "t_ipm.h"
int solve_flat(const t_real *A, const t_real *B, const t_real *b, const t_real *Q,
               const t_real *S, const t_real *R, const t_real *q, const t_real *r,
               const t_real *G, const t_real *lo, const t_real *hi, const int *ng,
               const t_real *x0, int max_iter, t_real tol, t_real *u, t_real *x, int *iters) {
    static t_ipm_work w;
    static int idx[T_IPM_N + 1][T_IPM_NG];
    t_ipm_qp qp;
    t_ipm_info info;
    int k, og = 0, ob = 0;
    for (k = 0; k <= T_IPM_N; k++) {
        int row, j, nz = k < T_IPM_N ? T_IPM_NZ : T_IPM_NX;
        for (row = 0; row < ng[k]; row++) { /* a unit row bounds one variable: its index */
            int nnz = 0, at = -1;
            for (j = 0; j < nz; j++)
                if (G[og + row + ng[k] * j] != 0) { nnz++; at = G[og + row + ng[k] * j] == 1 ? j : -2; }
            idx[k][row] = nnz == 1 && at >= 0 ? at : -1;
        }
        qp.idx[k] = idx[k];
        if (k < T_IPM_N) {
            qp.A[k] = A + k * T_IPM_NX * T_IPM_NX;
            qp.B[k] = B + k * T_IPM_NX * T_IPM_NU;
            qp.b[k] = b + k * T_IPM_NX;
            qp.S[k] = S + k * T_IPM_NU * T_IPM_NX;
            qp.R[k] = R + k * T_IPM_NU * T_IPM_NU;
            qp.r[k] = r + k * T_IPM_NU;
        }
        qp.Q[k] = Q + k * T_IPM_NX * T_IPM_NX;
        qp.q[k] = q + k * T_IPM_NX;
        qp.G[k] = G + og;
        qp.lo[k] = lo + ob;
        qp.hi[k] = hi + ob;
        og += ng[k] * (k < T_IPM_N ? T_IPM_NZ : T_IPM_NX);
        ob += ng[k];
    }
    qp.x0 = x0;
    k = t_ipm_solve(&qp, ng, max_iter, tol, 0, u, x, &w, &info);
    *iters = info.iterations;
    return k;
}
"""


#: The structure of [B A]'s columns the solver is generated for (its ZCOL): A's first column
#: the unit e_0 and its last zero, as the controller's positions and rate states make them.
ZCOL = [-1] * NU + [0] + [-1] * (NX - 2) + [-2]


def _random_qp(rng: np.random.Generator) -> dict:
    A = [np.eye(NX) + 0.1 * rng.normal(size=(NX, NX)) for _ in range(N)]
    for a in A:
        a[:, 0], a[:, -1] = np.eye(NX)[0], 0.0
    B = [0.3 * rng.normal(size=(NX, NU)) for _ in range(N)]
    b = [0.05 * rng.normal(size=NX) for _ in range(N)]
    Q, S, R = [], [], []
    for k in range(N + 1):
        M = rng.normal(size=(NX + NU, NX + NU))
        H = M @ M.T / (NX + NU) + 0.1 * np.eye(NX + NU)  # [[R, S], [S^T, Q]]
        R.append(H[:NU, :NU])
        S.append(H[:NU, NU:])
        Q.append(H[NU:, NU:] + (2 * np.eye(NX) if k == N else 0))
    q = [rng.normal(size=NX) for _ in range(N + 1)]
    r = [rng.normal(size=NU) for _ in range(N)]
    C = [rng.normal(size=(NGEN, NX)) for _ in range(N)]
    D = [rng.normal(size=(NGEN, NU)) for _ in range(N)]
    return {"A": A, "B": B, "b": b, "Q": Q, "S": S[:N], "R": R[:N], "q": q, "r": r, "C": C,
            "D": D, "x0": 0.5 * rng.normal(size=NX), "ulim": 0.6, "xlim": 1.6, "glim": 1.0}  # fmt: skip


def _hpipm(d: dict) -> tuple[np.ndarray, np.ndarray]:
    nx, nu = [NX] * (N + 1), [NU] * N + [0]
    ng = [NGEN] * N + [0]
    idxbx = [list(range(NX))] + [list(IX)] * N
    s = HpipmOcpQp(
        nx, nu, ng, idxbx, [list(range(NU))] * N + [[]], tol=1e-9, iter_max=200, mode="robust"
    )
    f = s.data
    for k in range(N + 1):
        f["Q"][k][:] = d["Q"][k].ravel(order="F")
        f["q"][k][:] = d["q"][k]
        if k < N:
            f["A"][k][:] = d["A"][k].ravel(order="F")
            f["B"][k][:] = d["B"][k].ravel(order="F")
            f["b"][k][:] = d["b"][k]
            f["S"][k][:] = d["S"][k].ravel(order="F")
            f["R"][k][:] = d["R"][k].ravel(order="F")
            f["r"][k][:] = d["r"][k]
            f["lbu"][k][:], f["ubu"][k][:] = -d["ulim"], d["ulim"]
            f["C"][k][:] = d["C"][k].ravel(order="F")
            f["D"][k][:] = d["D"][k].ravel(order="F")
            f["lg"][k][:], f["ug"][k][:] = -d["glim"], d["glim"]
        if k == 0:
            f["lbx"][0][:] = f["ubx"][0][:] = d["x0"]
        else:
            f["lbx"][k][:], f["ubx"][k][:] = -d["xlim"], d["xlim"]
    sol = s.solve()
    return sol.u, sol.x, sol.status


def _compiled(d: Path, real: str) -> ctypes.CDLL:
    ng_max = NU + len(IX) + NGEN
    vals = {
        "P": "t",
        "PU": "T",
        "real": real,
        "N": N,
        "NX": NX,
        "NU": NU,
        "NG": ng_max,
        "real_typedef": real_typedef("t", real),
        "zcol": ", ".join(map(str, ZCOL)),
    }
    (d / "t_ipm.h").write_text(render("rbk_sym.codegen", "ocp_ipm.h.in", **vals))
    (d / "t_ipm.c").write_text(render("rbk_sym.codegen", "ocp_ipm.c.in", **vals))
    (d / "driver.c").write_text(DRIVER)
    lib = d / "libt.so"
    subprocess.run(["gcc", "-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-O2",
                    "-fPIC", "-shared", "-I", str(d), str(d / "t_ipm.c"), str(d / "driver.c"),
                    "-o", str(lib), "-lm"], check=True)  # fmt: skip
    return ctypes.CDLL(str(lib))


@pytest.fixture(scope="module")
def ipm(tmp_path_factory: pytest.TempPathFactory) -> ctypes.CDLL:
    return _compiled(tmp_path_factory.mktemp("ipm"), "double")


@pytest.fixture(scope="module")
def ipm_float(tmp_path_factory: pytest.TempPathFactory) -> ctypes.CDLL:
    return _compiled(tmp_path_factory.mktemp("ipm_float"), "float")


def _ours(
    lib: ctypes.CDLL,
    d: dict,
    max_iter: int = 60,
    tol: float = 1e-10,  # type: ignore[no-untyped-def]
    dtype: type = np.float64,
):
    G, lo, hi, ng = [], [], [], []
    for k in range(N + 1):
        rows_ = []
        if k < N:
            rows_ += [np.r_[np.eye(NU)[i], np.zeros(NX)] for i in range(NU)]
            rows_ += [np.r_[np.zeros(NU), np.eye(NX)[i]] for i in IX] if k > 0 else []
            rows_ += [np.r_[d["D"][k][i], d["C"][k][i]] for i in range(NGEN)]
            lim = [d["ulim"]] * NU + ([d["xlim"]] * len(IX) if k > 0 else []) + [d["glim"]] * NGEN
        else:
            rows_ += [np.eye(NX)[i] for i in IX]
            lim = [d["xlim"]] * len(IX)
        Gk = np.array(rows_)
        G.append(Gk.ravel(order="F"))
        lo += [-v for v in lim]
        hi += lim
        ng.append(len(rows_))

    def flat(xs: list) -> np.ndarray:  # type: ignore[type-arg]
        return np.ascontiguousarray(
            np.concatenate([np.asarray(x).ravel(order="F") for x in xs]), dtype=dtype
        )

    args = [flat(d[k]) for k in ("A", "B", "b", "Q", "S", "R", "q", "r")]
    args += [flat(G), np.array(lo, dtype=dtype), np.array(hi, dtype=dtype)]
    x0 = np.asarray(d["x0"], dtype=dtype)
    u, x = np.zeros(N * NU, dtype=dtype), np.zeros((N + 1) * NX, dtype=dtype)
    iters = ctypes.c_int(0)
    c_real = ctypes.c_double if dtype == np.float64 else ctypes.c_float
    P = ctypes.POINTER(c_real)
    ptr = lambda a: a.ctypes.data_as(P)  # noqa: E731
    ngs = np.array(ng, dtype=np.int32)
    status = lib.solve_flat(*[ptr(a) for a in args], ngs.ctypes.data_as(ctypes.POINTER(ctypes.c_int)),
                            ptr(x0), max_iter, c_real(tol), ptr(u), ptr(x),
                            ctypes.byref(iters))  # fmt: skip
    return status, u.reshape(N, NU).astype(float), x.reshape(N + 1, NX).astype(float), iters.value


def _cost(d: dict, u: np.ndarray, x: np.ndarray) -> float:
    J = 0.0
    for k in range(N + 1):
        J += 0.5 * x[k] @ d["Q"][k] @ x[k] + d["q"][k] @ x[k]
        if k < N:
            J += 0.5 * u[k] @ d["R"][k] @ u[k] + u[k] @ d["S"][k] @ x[k] + d["r"][k] @ u[k]
    return float(J)


def _violation(d: dict, u: np.ndarray, x: np.ndarray) -> float:
    v = float(np.abs(x[0] - d["x0"]).max())
    for k in range(N):
        v = max(v, float(np.abs(d["A"][k] @ x[k] + d["B"][k] @ u[k] + d["b"][k] - x[k + 1]).max()))
        v = max(v, float((np.abs(u[k]) - d["ulim"]).max()))
        v = max(v, float((np.abs(d["C"][k] @ x[k] + d["D"][k] @ u[k]) - d["glim"]).max()))
    for k in range(1, N + 1):
        v = max(v, float((np.abs(x[k][list(IX)]) - d["xlim"]).max()))
    return v


@pytest.mark.parametrize("seed", range(12))
def test_it_equals_hpipm(ipm, seed: int) -> None:  # type: ignore[no-untyped-def]
    """The same minimizer: as feasible, the cost as low, the plan within HPIPM's tolerance."""
    d = _random_qp(np.random.default_rng(seed))
    u_ref, x_ref, hpipm_status = _hpipm(d)
    status, u, x, iters = _ours(ipm, d)
    if hpipm_status != "SUCCESS" and _violation(d, u, x) > 1e-6:  # no feasible plan (seed 5)
        assert status != 0 and np.all(np.isfinite(u)) and _violation(d, u_ref, x_ref) > 1e-6
        return
    assert status == 0 and iters < 30
    assert _violation(d, u, x) < 1e-9
    J, J_ref = _cost(d, u, x), _cost(d, u_ref, x_ref)
    assert J <= J_ref + 1e-8 * (1 + abs(J_ref)), (J, J_ref)
    if hpipm_status == "SUCCESS":  # else (MIN_STEP on some) its plan is no reference
        assert np.abs(u - u_ref).max() < 1e-5 and np.abs(x - x_ref).max() < 1e-5


def test_the_unconstrained_qp_is_the_riccati_solution_in_one_step(ipm) -> None:  # type: ignore[no-untyped-def]
    """With no row active, one Newton step from any plan is the LQ's exact minimizer."""
    d = _random_qp(np.random.default_rng(11))
    d["ulim"] = d["xlim"] = d["glim"] = 1e21  # beyond RBK_IPM_INF: rows without bounds
    _, u, _x, iters = _ours(ipm, d, max_iter=1)
    assert iters == 1 and np.abs(u - _dense_lq(d)).max() < 1e-9


def _dense_lq(d: dict) -> np.ndarray:
    """The inputs minimizing the cost under the dynamics alone (one dense KKT solve)."""
    nv = N * NU + N * NX
    H, g = np.zeros((nv, nv)), np.zeros(nv)
    iu = lambda k: slice(k * NU, (k + 1) * NU)  # noqa: E731
    ix = lambda k: slice(N * NU + (k - 1) * NX, N * NU + k * NX)  # noqa: E731
    for k in range(N + 1):
        if k >= 1:
            H[ix(k), ix(k)] += d["Q"][k]
            g[ix(k)] += d["q"][k]
        if k < N:
            H[iu(k), iu(k)] += d["R"][k]
            g[iu(k)] += d["r"][k]
            if k >= 1:
                H[iu(k), ix(k)] += d["S"][k]
                H[ix(k), iu(k)] += d["S"][k].T
            else:
                g[iu(0)] += d["S"][0] @ d["x0"]
    E, e = np.zeros((N * NX, nv)), np.zeros(N * NX)
    for k in range(N):
        r = slice(k * NX, (k + 1) * NX)
        E[r, iu(k)], E[r, ix(k + 1)] = d["B"][k], -np.eye(NX)
        if k >= 1:
            E[r, ix(k)], e[r] = d["A"][k], -d["b"][k]
        else:
            e[r] = -d["b"][0] - d["A"][0] @ d["x0"]
    K = np.block([[H, E.T], [E, np.zeros((N * NX, N * NX))]])
    return np.linalg.solve(K, np.r_[-g, e])[: N * NU].reshape(N, NU)


@pytest.mark.parametrize("seed", range(12))
def test_in_float_it_is_within_float_precision_of_hpipm(ipm_float, seed: int) -> None:  # type: ignore[no-untyped-def]
    """Single precision: as feasible, the cost as low to 1e-4, and infeasibility reported."""
    d = _random_qp(np.random.default_rng(seed))
    u_ref, x_ref, hpipm_status = _hpipm(d)
    status, u, x, iters = _ours(ipm_float, d, tol=1e-8, dtype=np.float32)  # as mpc-c passes
    if hpipm_status != "SUCCESS" and _violation(d, u_ref, x_ref) > 1e-6:  # no feasible plan
        assert status != 0 and np.all(np.isfinite(u))
        return
    assert status == 0 and iters < 30, (status, iters)
    assert _violation(d, u, x) < 1e-4
    assert abs(_cost(d, u, x) - _cost(d, u_ref, x_ref)) < 1e-4 * (1 + abs(_cost(d, u_ref, x_ref)))
    assert np.abs(u - u_ref).max() < 2e-3
