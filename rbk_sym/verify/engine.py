"""``rbk-sym verify``: prove every identity of Chapter 3, twice, and write a report.

Methods, independent of each other:

- ``sympy-exact``: the claim's two sides are built from SymPy symbols (all ten entries of
  ``p``, the velocities, free vectors) and their difference expands to exactly zero;
- ``casadi-numeric``: the same claim is built as a CasADi SX graph and evaluated at many random
  physically valid bodies and velocities; ``detail`` gives the worst relative error.

``seed_example`` compares the model with the chapter's MATLAB numbers and is numeric only; it
runs for the symbolic body and the chapter's example, not for another vessel (whose numbers the
seed does not give).
"""

from __future__ import annotations

import functools
import math
import sys
import time
from collections.abc import Callable
from typing import Any, TextIO

import casadi as ca
import numpy as np
import sympy as sp

from rbk_sym.backend import backend_for
from rbk_sym.marine.vessel import Vessel
from rbk_sym.names import P_SYMBOLS
from rbk_sym.rigid.body import RigidBody
from rbk_sym.rigid.random_bodies import random_body, random_nu
from rbk_sym.verify.checks import CHECKS, N_THETA_H
from rbk_sym.verify.claims import Check, Claim, Ctx, Model
from rbk_sym.verify.report import NUMERIC_RTOL, CheckResult, Method, MethodResult, Report
from rbk_sym.verify.seed_data import SEED_CRB_LIN, SEED_CRB_M2C, SEED_CRB_RBODY, SEED_MRB, SEED_NU

__all__ = ["NUMERIC_RTOL", "run_verification"]

#: A "differ" claim needs at least this relative difference at every sample.
DIFFER_MIN = 1e-6
N_SAMPLES = 1000
SEED = 3


# --- contexts: the symbols of each backend --------------------------------------------------
def _sympy_ctx(model: Model, body: RigidBody | None) -> Ctx:
    if body is None:
        body, _ = RigidBody.symbolic("sympy")
    else:  # the vessel's numbers as exact rationals
        q = [sp.Rational(str(float(x))) for x in body.to_p()]
        body = RigidBody.from_p(sp.Matrix(q))
    sy = sp.symbols
    nu = sp.Matrix(sy("u v w p q r", real=True))
    nud = sp.Matrix(sy("udot vdot wdot pdot qdot rdot", real=True))
    a, c = sp.Matrix(sy("a1:4", real=True)), sp.Matrix(sy("b1:4", real=True))
    U = sp.Symbol("U", positive=True)
    v_c = sp.Matrix(sy("u_c v_c w_c", real=True))
    eta = sp.Matrix(sy("x y z phi theta psi", real=True))
    theta_h = sp.Matrix(sy(f"h_0:{N_THETA_H}", real=True))
    return Ctx(
        b=backend_for(nu),
        body=body,
        nu=nu,
        nu_dot=nud,
        a=a,
        c=c,
        U=U,
        v_c=v_c,
        model=model,
        eta=eta,
        theta_h=theta_h,
    )


_SIZES = {
    "p": 10,
    "nu": 6,
    "nu_dot": 6,
    "a": 3,
    "c": 3,
    "U": 1,
    "v_c": 3,
    "eta": 6,
    "theta_h": N_THETA_H,
}


def _casadi_ctx(model: Model) -> tuple[Ctx, ca.SX]:
    z = {k: ca.SX.sym(k, n) for k, n in _SIZES.items()}
    body = RigidBody.from_p(z["p"])
    ctx = Ctx(
        b=backend_for(z["p"]),
        body=body,
        nu=z["nu"],
        nu_dot=z["nu_dot"],
        a=z["a"],
        c=z["c"],
        U=z["U"],
        v_c=z["v_c"],
        model=model,
        eta=z["eta"],
        theta_h=z["theta_h"],
    )
    return ctx, ca.vertcat(*z.values())


def _pack(parts: dict[str, Any]) -> np.ndarray:
    """One sample point: ``parts`` laid out in the order of ``_SIZES``, absent entries 0."""
    return np.concatenate(
        [np.reshape(parts.get(k, np.zeros(n)), n).astype(float) for k, n in _SIZES.items()]
    )


def _samples(body: RigidBody | None, n: int) -> np.ndarray:
    """``n`` columns of sample points: random valid bodies (or the given one) and velocities."""
    rng = np.random.default_rng(SEED)
    cols = []
    for _ in range(n):
        bd = body if body is not None else random_body(rng)
        cols.append(
            _pack(
                {
                    "p": bd.to_p(), "nu": random_nu(rng), "nu_dot": random_nu(rng),
                    "a": rng.normal(size=3), "c": rng.normal(size=3), "U": rng.uniform(0.1, 10.0),
                    "v_c": rng.normal(size=3), "eta": rng.normal(size=6),
                    "theta_h": rng.normal(size=N_THETA_H),
                }
            )
        )  # fmt: skip
    return np.array(cols).T


# --- the two methods ------------------------------------------------------------------------
def _entries(x: Any) -> list[sp.Expr]:
    return list(x) if isinstance(x, sp.MatrixBase) else [sp.sympify(x)]


def _zero(e: sp.Expr) -> bool:
    e = sp.expand(e)
    return e == 0 or sp.cancel(e) == 0 or sp.simplify(e) == 0  # cancel: rational functions


def _sympy_claim(cl: Claim, vessel: bool) -> tuple[bool, str]:
    if cl.kind == "equal":
        diff = _entries(
            sp.Matrix(cl.lhs - cl.rhs) if isinstance(cl.lhs, sp.MatrixBase) else cl.lhs - cl.rhs
        )
        bad = [e for e in diff if not _zero(e)]
        if bad:
            return False, f"residual {sp.sstr(sp.expand(bad[0]))[:200]} != 0"
        return True, f"expand(lhs - rhs) = 0 ({len(diff)} entries)"
    if cl.kind == "differ":
        D = sp.Matrix(cl.lhs - cl.rhs).expand()
        if all(e == 0 for e in D):
            return False, "the two sides are identical"
        return True, "differ: " + sp.latex(D.applyfunc(sp.factor))
    if cl.kind == "congruent":
        T, inner = cl.extra["T"], cl.rhs
        ok = all(_zero(e) for e in (cl.lhs - T.T @ inner @ T))
        det = sp.simplify(T.det())
        if not ok or det == 0:
            return False, "lhs != T^T D T or T singular"
        if vessel:
            minors = [inner[:k, :k].det() for k in range(1, 7)]
            if not all(mn > 0 for mn in minors):
                return False, "a leading principal minor of D is not positive"
            return True, f"congruent to D with det T = {det}; leading minors of D all > 0"
        return True, f"congruent to blkdiag(m I3, I_g) with det T = {det}; > 0 for m > 0, I_g > 0"
    raise ValueError(f"unknown claim kind {cl.kind!r}")


def _rel(lhs: np.ndarray, rhs: np.ndarray, scale: np.ndarray | None) -> np.ndarray:
    """Per-sample relative error; columns are samples."""
    mag = np.maximum(np.abs(lhs).max(axis=0), np.abs(rhs).max(axis=0))
    if scale is not None:
        mag = np.maximum(mag, np.abs(scale).max(axis=0))
    err = np.abs(lhs - rhs).max(axis=0)
    return np.where(mag > 0, err / np.where(mag > 0, mag, 1.0), err)


def _fmt_err(x: float, exact_digits: bool) -> str:
    if exact_digits:
        return f"{x:.2e}"
    if x == 0:
        return "0"
    return f"<= 1e{math.ceil(math.log10(x))}"  # stable across machines: a decade bound


def _numeric_check(claims: list[Claim], z: ca.SX, Z: np.ndarray, timings: bool) -> tuple[bool, str]:
    outs: list[ca.SX] = []
    for cl in claims:
        rhs = cl.extra["T"].T @ cl.rhs @ cl.extra["T"] if cl.kind == "congruent" else cl.rhs
        lhs_sx = ca.SX(cl.lhs)
        outs += [
            ca.vec(lhs_sx),
            ca.vec(ca.SX(rhs) + 0 * lhs_sx),
            ca.vec(ca.SX(cl.extra.get("scale", 0))),
        ]
    f = ca.Function("claims", [z], outs).map(Z.shape[1])
    vals = [np.array(v) for v in f(Z)]
    worst, notes, ok = 0.0, [], True
    for k, cl in enumerate(claims):
        lhs, rhs, scale = vals[3 * k], vals[3 * k + 1], vals[3 * k + 2]
        rel = _rel(lhs, rhs, scale)
        if cl.kind == "differ":
            least = float(rel.min())
            ok &= least > DIFFER_MIN
            notes.append(f"least relative difference {least:.3g}")
            continue
        worst = max(worst, float(rel.max()))
        if cl.kind == "congruent":
            n = math.isqrt(lhs.shape[0])
            eig = [np.linalg.eigvalsh(lhs[:, j].reshape(n, n)) for j in range(lhs.shape[1])]
            least = min(float(e[0] / e[-1]) for e in eig)
            ok &= least > 0
            notes.append(f"smallest eigenvalue / largest {least:.3g} > 0")
    ok &= worst <= NUMERIC_RTOL
    head = f"worst relative error {_fmt_err(worst, timings)} over {Z.shape[1]} samples"
    return bool(ok), "; ".join([head, *notes]) if notes else head


# --- the seed example ---------------------------------------------------------------------
def _seed_claims(x: Ctx) -> list[Claim]:
    md = x.model
    return [
        Claim("MRB", "equal", md.M_RB(*x.mri), ca.DM(SEED_MRB)),
        Claim("CRB = rbody(...)", "equal", md.C_RB_rbody(*x.mri, x.nu), ca.DM(SEED_CRB_RBODY)),
        Claim("CRB = m2c(MRB, nu)", "equal", md.C_RB_lagrangian(*x.mri, x.nu), ca.DM(SEED_CRB_M2C)),
        Claim("CRB = U * MRB * L", "equal", md.C_RB_lin(*x.mri, x.U), ca.DM(SEED_CRB_LIN)),
    ]


SEED_CHECK = Check(
    "seed_example", "The chapter's MATLAB numbers", "Section 3.3, Matlab listings",
    r"\texttt{MRB},\ \texttt{rbody},\ \texttt{m2c},\ \mathbf{C}_{RB}^* \text{ for } m = 1000,\ \mathbf{r}_{bg} = [10, 0, 1]^\top,\ R_{44,55,66} = 10, 20, 5",
    _seed_claims, numeric_only=True,
)  # fmt: skip


def _seed_point() -> np.ndarray:
    from rbk_sym.verify.seed_data import SEED_U, SEED_VESSEL

    b = RigidBody.from_radii(**SEED_VESSEL, triangle=False)  # type: ignore[arg-type]
    return _pack({"p": b.to_p(), "nu": SEED_NU, "U": SEED_U})[:, None]


def _is_seed_body(body: RigidBody) -> bool:
    """Whether ``body`` is the chapter's example (the body the seed's MATLAB outputs are of)."""
    from rbk_sym.verify.seed_data import SEED_VESSEL

    seed = RigidBody.from_radii(**SEED_VESSEL, triangle=False)  # type: ignore[arg-type]
    return bool(np.allclose(np.asarray(body.to_p(), dtype=float), seed.to_p(), rtol=1e-12, atol=0))


# --- the run ------------------------------------------------------------------------------
def run_verification(
    vessel: Vessel | None = None,
    model: Model | None = None,
    *,
    samples: int = N_SAMPLES,
    timings: bool = True,
    progress: TextIO | None = sys.stderr,
    only: set[str] | None = None,
) -> Report:
    """Run every check (or those in ``only``) for a symbolic body, or for ``vessel``'s numbers.

    ``timings=False`` leaves out the seconds and bounds numeric errors by a decade, so the
    report is byte-identical on every machine (the one committed to ``generated/``).
    """
    model = model or Model()
    body = vessel.body if vessel else None
    t_all = time.perf_counter()
    sctx = _sympy_ctx(model, body)
    cctx, z = _casadi_ctx(model)
    Z = _samples(body, samples)
    results = []
    # the seed's MATLAB outputs are of the chapter's example body: a check of another vessel
    seed = [SEED_CHECK] if body is None or _is_seed_body(body) else []
    checks = [c for c in (*CHECKS, *seed) if only is None or c.id in only]
    for i, chk in enumerate(checks, 1):
        if progress:
            print(f"[{i}/{len(checks)}] {chk.id} ...", file=progress, end="", flush=True)
        res = CheckResult(
            id=chk.id, title=chk.title, reference=chk.reference, statement=chk.statement, claims=[]
        )
        if not chk.numeric_only:
            sym = functools.partial(_sympy_all, chk, sctx, body is not None, res.exhibits)
            res.methods.append(_timed("sympy-exact", sym, timings))
        res.claims = _labels(chk, cctx)
        pts = _seed_point() if chk.numeric_only else Z
        num = functools.partial(_numeric_all, chk, cctx, z, pts, timings)
        res.methods.append(_timed("casadi-numeric", num, timings))
        if progress:
            status = "ok" if res.passed else "FAILED"
            print(f" {status}", file=progress, flush=True)
        results.append(res)
    if vessel is None:
        body_info: dict[str, Any] = {"kind": "symbolic", "p": list(P_SYMBOLS)}
    else:
        body_info = {
            "kind": "vessel",
            "name": vessel.name,
            "p": [float(v) + 0.0 for v in vessel.body.to_p()],
        }
    total = time.perf_counter() - t_all
    return Report(body_info, results, round(total, 3) if timings else None)


def _labels(chk: Check, ctx: Ctx) -> list[str]:
    try:
        return [cl.label for cl in chk.claims(ctx)]
    except Exception as e:  # reported by the methods; keep the run going
        return [f"(claims could not be built: {e.__class__.__name__})"]


def _numeric_all(
    chk: Check, ctx: Ctx, z: ca.SX, pts: np.ndarray, timings: bool
) -> tuple[bool, str]:
    return _numeric_check(chk.claims(ctx), z, pts, timings)


def _sympy_all(chk: Check, ctx: Ctx, vessel: bool, exhibits: dict[str, str]) -> tuple[bool, str]:
    details, ok = [], True
    for cl in chk.claims(ctx):
        passed, detail = _sympy_claim(cl, vessel)
        ok &= passed
        if passed and detail.startswith("differ: "):
            exhibits[cl.label] = detail.removeprefix("differ: ")
            detail = f"`{cl.label}`: nonzero difference shown below"
        details.append(detail if cl.kind != "equal" or not passed else "")
    summary = [d for d in details if d]
    head = "every claim proven exactly" if ok else "a claim failed"
    return ok, "; ".join([head, *summary])


def _timed(method: Method, fn: Callable[[], tuple[bool, str]], timings: bool) -> MethodResult:
    t0 = time.perf_counter()
    try:
        ok, detail = fn()
    except Exception as e:  # a broken formula under test must fail its check, not the run
        ok, detail = False, f"error: {e.__class__.__name__}: {e}"
    dt = time.perf_counter() - t0
    return MethodResult(method, ok, detail, round(dt, 3) if timings else None)


# --- writing --------------------------------------------------------------------------------
