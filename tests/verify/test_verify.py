"""The verifier: it passes for the real model and catches deliberately wrong formulas."""

from __future__ import annotations

import json
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest
import sympy as sp
from golden import compare_or_update_text

from rbk_sym import C_RB_co, C_RB_rbody, I_b, S, load_vessel
from rbk_sym.backend import Backend, backend_for
from rbk_sym.marine.regressor import Structure, regressor_full
from rbk_sym.rigid.coriolis import split_nu
from rbk_sym.rigid.linear import L_matrix
from rbk_sym.rigid.regressor import regressor
from rbk_sym.rigid.sname import BOOK_SNAME, book_sname, derive_sname
from rbk_sym.verify import report_json, report_markdown, run_verification
from rbk_sym.verify.checks import CHECKS
from rbk_sym.verify.claims import Model

ROOT = Path(__file__).resolve().parents[2]
IDS = [c.id for c in CHECKS] + ["seed_example"]


def _methods(rep, check_id: str) -> dict[str, bool]:  # type: ignore[no-untyped-def]
    c = next(c for c in rep.checks if c.id == check_id)
    return {m.method: m.passed for m in c.methods}


@pytest.mark.slow
def test_all_checks_pass_for_the_symbolic_body() -> None:
    rep = run_verification(samples=300, progress=None)
    assert [c.id for c in rep.checks] == IDS
    for c in rep.checks:
        methods = [m.method for m in c.methods]
        assert methods == (
            ["casadi-numeric"] if c.id == "seed_example" else ["sympy-exact", "casadi-numeric"]
        )
        assert c.passed, (c.id, [m.detail for m in c.methods])
    d = json.loads(report_json(rep))
    assert d["passed"] is True and d["body"]["kind"] == "symbolic"
    for c in d["checks"]:
        assert {"id", "title", "reference", "statement", "passed", "methods"} <= set(c)
        for m in c["methods"]:
            assert set(m) == {"method", "passed", "detail", "seconds"}
            assert isinstance(m["seconds"], float)


@pytest.mark.parametrize("name", ["example.toml"])
@pytest.mark.slow
def test_all_checks_pass_for_a_vessel(name: str) -> None:
    rep = run_verification(load_vessel(), samples=100, progress=None)
    assert rep.passed and rep.body["kind"] == "vessel"


def test_sname_derived_equals_book_and_prints() -> None:
    d, b = derive_sname(), book_sname()
    assert all(sp.expand(d.lhs[k] - b.lhs[k]) == 0 for k in "XYZKMN")
    assert d.latex().startswith("\\begin{aligned}") and d.latex().count("&=") == 6
    assert d.text().splitlines()[0].endswith("= X")


# --- mutations: each wrong formula is caught by the check meant for it, by both methods ------
def _flip_sname() -> Model:
    eq = dict(BOOK_SNAME)
    eq["K"] = eq["K"].replace("(r**2 - q**2)*I_yz", "(q**2 - r**2)*I_yz")
    assert eq["K"] != BOOK_SNAME["K"]
    return Model(sname_book=eq)


def _transposed_C() -> Model:
    return replace(Model(), C_RB_co=lambda m, r, I_g, nu: C_RB_co(m, r, I_g, nu).T)


def _I_g_for_I_b() -> Model:
    def wrong(m, r, I_g, nu):  # type: ignore[no-untyped-def]
        b = backend_for(m, r, I_g, nu)
        _, w = split_nu(nu)
        Sr, Sw = S(r), S(w)
        return b.block([[m * Sw, -m * Sw @ Sr], [m * Sr @ Sw, -S(I_g @ w)]])

    return replace(Model(), C_RB_co=wrong)


def _wrong_L() -> Model:
    def L(b: Backend):  # type: ignore[no-untyped-def]
        M = L_matrix(b)
        return M.T

    return replace(Model(), L_matrix=L)


def _wrong_parallel_axis() -> Model:
    return replace(Model(), I_b=lambda m, r, I_g: I_g + m * S(r) @ S(r))


def _wrong_rbody() -> Model:
    return replace(Model(), C_RB_rbody=lambda m, r, I_g, nu: -C_RB_rbody(m, r, I_g, nu))


def _wrong_regressor() -> Model:
    """The product-of-inertia sign convention lost: I_xy enters with the tensor's sign."""

    def Y(nu, nu_dot):  # type: ignore[no-untyped-def]
        Y0 = regressor(nu, nu_dot)
        return backend_for(Y0).hcat([Y0[:, j] * (-1 if j == 7 else 1) for j in range(10)])

    return replace(Model(), regressor=Y)


def _regressor_without_C_A() -> Model:
    """The extended regressor forgets the added-mass Coriolis term (Theorem 3.2 on M_A)."""

    def Yf(st, nu, nu_dot, eta=None):  # type: ignore[no-untyped-def]
        b = backend_for(nu, nu_dot)
        st0 = Structure(
            added_mass="none",
            linear_damping=st.linear_damping,
            quadratic_damping=st.quadratic_damping,
            restoring=st.restoring,
        )
        Y0 = regressor_full(st0, nu, nu_dot, eta)
        nA = st.sizes[0]
        M_cols = b.hcat([
            (lambda E: E @ b.as_vector(nu_dot, 6))(
                b.matrix([[1 if (i, j) in ((a, c), (c, a)) else 0 for j in range(6)] for i in range(6)])
            )
            for a, c in st.added_mass_entries()
        ])  # fmt: skip
        assert nA == M_cols.shape[1]
        return b.hcat([Y0[:, :10], M_cols, Y0[:, 10:]])

    return replace(Model(), regressor_full=Yf)


@pytest.mark.parametrize(
    ("make", "caught_by"),
    [
        (_flip_sname, "component_form"),
        (_transposed_C, "parametrizations_agree"),
        (_I_g_for_I_b, "parametrizations_agree"),
        (_wrong_L, "linearization"),
        (_wrong_parallel_axis, "parallel_axis"),
        (_wrong_rbody, "C_RB_transform"),
        (_wrong_regressor, "regressor"),
        (_regressor_without_C_A, "regressor"),
    ],
    ids=[
        "flipped-SNAME-sign",
        "transposed-C_RB",
        "I_g-for-I_b",
        "wrong-L",
        "parallel-axis-sign",
        "negated-rbody",
        "regressor-I_xy-sign",
        "regressor-without-C_A",
    ],
)
@pytest.mark.slow
def test_wrong_formula_is_caught_by_both_methods(make, caught_by: str) -> None:  # type: ignore[no-untyped-def]
    rep = run_verification(model=make(), samples=50, progress=None, only={caught_by})
    assert _methods(rep, caught_by) == {"sympy-exact": False, "casadi-numeric": False}
    assert not rep.passed


def test_the_real_I_b_is_used() -> None:
    """Guard on the I_g-for-I_b mutation: it really changes the matrix."""
    m, r, I_g = sp.Symbol("m", positive=True), sp.Matrix(sp.symbols("x y z")), sp.eye(3)
    assert I_b(m, r, I_g) != I_g


# --- CLI and the committed report ----------------------------------------------------------
@pytest.mark.slow
def test_cli_writes_report_and_exit_codes(tmp_path: Path) -> None:
    out = tmp_path / "rep"
    r = subprocess.run(
        [sys.executable, "-m", "rbk_sym", "verify", "--out", str(out), "--samples", "50"],
        capture_output=True, text=True, check=False,
    )  # fmt: skip
    assert r.returncode == 0, r.stderr
    n = len(CHECKS) + 1  # and the seed example
    assert f"{n}/{n} checks passed" in r.stdout and f"[{n}/{n}] seed_example" in r.stderr
    d = json.loads((out / "verification.json").read_text())
    assert d["passed"] and len(d["checks"]) == n
    md = (out / "verification.md").read_text()
    assert "| check | reference | sympy-exact | casadi-numeric |" in md and "$$" in md
    bad = tmp_path / "bad.toml"
    bad.write_text("name = 1\n")
    r = subprocess.run(
        [sys.executable, "-m", "rbk_sym", "verify", "--vessel", str(bad), "--out", str(tmp_path / "x")],
        capture_output=True, text=True, check=False,
    )  # fmt: skip
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "x").exists()


def test_cli_exit_1_when_a_check_fails(monkeypatch, tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    import rbk_sym.verify as v
    from rbk_sym.cli import main

    real = v.run_verification
    monkeypatch.setattr(
        v,
        "run_verification",
        lambda *a, **k: real(*a, **k, model=_wrong_L(), only={"linearization"}),
    )
    assert main(["verify", "--out", str(tmp_path), "--samples", "20"]) == 1
    assert "FAILED" in capsys.readouterr().out
    assert json.loads((tmp_path / "verification.json").read_text())["passed"] is False


@pytest.mark.slow
def test_committed_report_is_in_sync(update_goldens: bool) -> None:
    rep = run_verification(timings=False, progress=None)
    gen = ROOT / "generated"
    compare_or_update_text(report_markdown(rep), gen / "verification.md", update_goldens)
    compare_or_update_text(report_json(rep), gen / "verification.json", update_goldens)
