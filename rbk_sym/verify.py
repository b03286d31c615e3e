"""``rbk-sym verify``: prove every identity of Chapter 3, twice, and write a report.

Methods, independent of each other:

- ``sympy-exact``: the claim's two sides are built from SymPy symbols (all ten entries of
  ``p``, the velocities, free vectors) and their difference expands to exactly zero;
- ``casadi-numeric``: the same claim is built as a CasADi SX graph and evaluated at many random
  physically valid bodies and velocities; ``detail`` gives the worst relative error.

``seed_example`` compares the model with the chapter's MATLAB numbers and is numeric only.
"""

from __future__ import annotations

import functools
import json
import math
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, TextIO

import casadi as ca
import numpy as np
import sympy as sp

from rbk_sym.backend import backend_for
from rbk_sym.body import P_SYMBOLS, RigidBody
from rbk_sym.checks import CHECKS, N_THETA_H, Check, Claim, Ctx, Model
from rbk_sym.random_bodies import random_body, random_nu
from rbk_sym.seed_data import SEED_CRB_LIN, SEED_CRB_M2C, SEED_CRB_RBODY, SEED_MRB, SEED_NU
from rbk_sym.sname import derive_sname
from rbk_sym.vessel import Vessel

__all__ = [
    "CheckResult",
    "MethodResult",
    "Report",
    "report_json",
    "report_markdown",
    "report_text",
    "run_verification",
]

#: Tolerance of the numeric method: relative to the magnitude of the compared quantities.
NUMERIC_RTOL = 1e-9
#: A "differ" claim needs at least this relative difference at every sample.
DIFFER_MIN = 1e-6
N_SAMPLES = 1000
SEED = 3


@dataclass
class MethodResult:
    method: str
    passed: bool
    detail: str
    seconds: float | None


@dataclass
class CheckResult:
    id: str
    title: str
    reference: str
    statement: str
    claims: list[str]
    methods: list[MethodResult] = field(default_factory=list)
    #: LaTeX of what a check shows (e.g. how two parametrizations differ), by claim label.
    exhibits: dict[str, str] = field(default_factory=dict)

    @property
    def passed(self) -> bool:
        return all(m.passed for m in self.methods)


@dataclass
class Report:
    body: dict[str, Any]
    checks: list[CheckResult]
    seconds: float | None

    @property
    def passed(self) -> bool:
        return all(c.passed for c in self.checks)

    def to_json(self) -> dict[str, Any]:
        return {
            "passed": self.passed,
            "body": self.body,
            "seconds": self.seconds,
            "checks": [
                {
                    "id": c.id,
                    "title": c.title,
                    "reference": c.reference,
                    "statement": c.statement,
                    "claims": c.claims,
                    "passed": c.passed,
                    "methods": [m.__dict__ for m in c.methods],
                    "exhibits": c.exhibits,
                }
                for c in self.checks
            ],
        }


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
    return Ctx(backend_for(nu), body, nu, nud, a, c, U, v_c, model, eta, theta_h)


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
        backend_for(z["p"]),
        body,
        z["nu"],
        z["nu_dot"],
        z["a"],
        z["c"],
        z["U"],
        z["v_c"],
        model,
        z["eta"],
        z["theta_h"],
    )
    return ctx, ca.vertcat(*z.values())


def _samples(body: RigidBody | None, n: int) -> np.ndarray:
    """``n`` columns ``[p; nu; nu_dot; a; c; U; v_c; eta; theta_h]``: random valid bodies, or the given one."""
    rng = np.random.default_rng(SEED)
    cols = []
    for _ in range(n):
        bd = body if body is not None else random_body(rng)
        cols.append(
            np.concatenate(
                [
                    bd.to_p(), random_nu(rng), random_nu(rng), rng.normal(size=3),
                    rng.normal(size=3), [rng.uniform(0.1, 10.0)], rng.normal(size=3),
                    rng.normal(size=6), rng.normal(size=N_THETA_H),
                ]
            )
        )  # fmt: skip
    return np.array(cols).T


# --- the two methods ------------------------------------------------------------------------
def _entries(x: Any) -> list[sp.Expr]:
    return list(x) if isinstance(x, sp.MatrixBase) else [sp.sympify(x)]


def _zero(e: sp.Expr) -> bool:
    e = sp.expand(e)
    return e == 0 or sp.simplify(e) == 0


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
    from rbk_sym.seed_data import SEED_U, SEED_VESSEL

    b = RigidBody.from_radii(**SEED_VESSEL, triangle=False)  # type: ignore[arg-type]
    z = np.zeros(sum(_SIZES.values()))
    z[0:10], z[10:16], z[28] = b.to_p(), SEED_NU, SEED_U
    return z[:, None]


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
    checks = [c for c in (*CHECKS, SEED_CHECK) if only is None or c.id in only]
    for i, chk in enumerate(checks, 1):
        if progress:
            print(f"[{i}/{len(checks)}] {chk.id} ...", file=progress, end="", flush=True)
        res = CheckResult(chk.id, chk.title, chk.reference, chk.statement, [])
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


def _timed(method: str, fn: Callable[[], tuple[bool, str]], timings: bool) -> MethodResult:
    t0 = time.perf_counter()
    try:
        ok, detail = fn()
    except Exception as e:  # a broken formula under test must fail its check, not the run
        ok, detail = False, f"error: {e.__class__.__name__}: {e}"
    dt = time.perf_counter() - t0
    return MethodResult(method, ok, detail, round(dt, 3) if timings else None)


# --- writing --------------------------------------------------------------------------------
def report_markdown(rep: Report) -> str:
    """The report for a code forge: summary table, then each check with its methods."""
    if rep.body["kind"] == "symbolic":
        body = (
            "fully symbolic body, $p = ["
            + ", ".join(rep.body["p"])
            + "]$ (products of inertia included)"
        )
    else:
        body = f"vessel `{rep.body['name']}`, $p = {rep.body['p']}$"
    total = "" if rep.seconds is None else f" in {rep.seconds:.1f} s"
    out = [
        "# rbk-sym verification report",
        "",
        "<!-- Generated by rbk-sym verify; do not edit. -->",
        "",
        f"Body: {body}. Result: **{'PASSED' if rep.passed else 'FAILED'}**{total}.",
        "",
        "Methods: `sympy-exact` builds both sides from SymPy symbols and expands their difference to",
        "exactly zero; `casadi-numeric` evaluates the same claim as a CasADi SX graph at random",
        f"physically valid bodies (point-mass clouds, products of inertia included) and velocities, tolerance {NUMERIC_RTOL:g} relative.",
        "",
        "| check | reference | sympy-exact | casadi-numeric |",
        "|---|---|---|---|",
    ]
    for c in rep.checks:
        by = {m.method: ("pass" if m.passed else "**FAIL**") for m in c.methods}
        out.append(
            f"| [`{c.id}`](#{c.id.lower()}) | {c.reference} | {by.get('sympy-exact', 'n/a')} | {by.get('casadi-numeric', 'n/a')} |"
        )
    for c in rep.checks:
        out += [
            "",
            f"## {c.id}",
            "",
            f"**{c.title}** ({c.reference}).",
            "",
            "$$",
            c.statement,
            "$$",
            "",
            "Claims:",
        ]
        out += [f"- `{cl}`" for cl in c.claims]
        out += ["", "| method | result | detail | seconds |", "|---|---|---|---|"]
        for m in c.methods:
            secs = "-" if m.seconds is None else f"{m.seconds:.3f}"
            detail = m.detail.replace("|", "\\|").replace("\n", " ")
            out.append(f"| {m.method} | {'pass' if m.passed else '**FAIL**'} | {detail} | {secs} |")
        for label, tex in c.exhibits.items():
            out += ["", f"`{label}`, lhs - rhs:", "", "$$", tex, "$$"]
    form = derive_sname()
    out += [
        "",
        "## The SNAME (1950) component form, derived",
        "",
        "Expanded from $\\mathbf{M}_{RB}\\dot{\\boldsymbol{\\nu}} + \\mathbf{C}_{RB}(\\boldsymbol{\\nu})\\boldsymbol{\\nu}$ "
        "with SymPy and grouped as the chapter prints it; $I_x, \\dots, I_{yz}$ are about the CO ($\\mathbf{I}_b$).",
        "",
        "$$",
        form.latex(),
        "$$",
        "",
        "```text",
        form.text(),
        "```",
        "",
    ]
    return "\n".join(out)


def report_json(rep: Report) -> str:
    return json.dumps(rep.to_json(), indent=2) + "\n"


def report_text(rep: Report) -> str:
    """The short summary printed on stdout."""
    lines = [f"{'check':24} {'sympy-exact':12} {'casadi-numeric':15} seconds"]
    for c in rep.checks:
        by = {m.method: m for m in c.methods}
        cells = [
            ("pass" if by[k].passed else "FAIL") if k in by else "n/a"
            for k in ("sympy-exact", "casadi-numeric")
        ]
        secs = sum(m.seconds or 0.0 for m in c.methods)
        lines.append(f"{c.id:24} {cells[0]:12} {cells[1]:15} {secs:.2f}")
    n_ok = sum(c.passed for c in rep.checks)
    total = f" in {rep.seconds:.1f} s" if rep.seconds is not None else ""
    lines.append(
        f"{n_ok}/{len(rep.checks)} checks passed{total}: {'PASSED' if rep.passed else 'FAILED'}"
    )
    return "\n".join(lines)
