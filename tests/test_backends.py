"""SymPy, CasADi SX, CasADi MX and numpy agree on random physically valid bodies.

SymPy builds each quantity once for a fully symbolic body (products of inertia included) and
is evaluated by substitution (lambdify); CasADi SX and MX through their own graphs; numpy
directly. Agreement is relative 1e-12 of each quantity's magnitude.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest
import sympy as sp

from rbk_sym import RigidBody
from rbk_sym.casadi_model import functions
from rbk_sym.rigid.random_bodies import random_body, random_nu

N_BODIES = 200
RTOL = 1e-12

_nu_s = sp.Matrix(sp.symbols("u v w p q r", real=True))
_nud_s = sp.Matrix(sp.symbols("udot vdot wdot pdot qdot rdot", real=True))
_tau_s = sp.Matrix(sp.symbols("X Y Z K M N", real=True))
_U_s = sp.Symbol("U", real=True)


def _sympy_functions() -> dict[str, Callable[..., np.ndarray]]:
    body, p = RigidBody.symbolic("sympy")
    args = [list(p), list(_nu_s), list(_nud_s), list(_tau_s), _U_s]
    A, B = body.linss(_U_s)
    exprs = {
        "M_RB": body.M_RB(),
        "I_b": body.I_b(),
        "C_RB_rbody": body.C_RB_rbody(_nu_s),
        "C_RB_co": body.C_RB_co(_nu_s),
        "C_RB_lagrangian": body.C_RB_lagrangian(_nu_s),
        "coriolis": body.coriolis(_nu_s),
        "tau_RB": body.tau_RB(_nu_s, _nud_s),
        "nudot": body.nudot(_nu_s, _tau_s),
        "C_RB_lin": body.C_RB_lin(_U_s),
        "A": A,
        "B": B,
    }
    return {k: sp.lambdify(args, e, "numpy") for k, e in exprs.items()}


@pytest.fixture(scope="module")
def sym_f() -> dict[str, Callable[..., np.ndarray]]:
    return _sympy_functions()


@pytest.fixture(scope="module")
def sx_f() -> dict:
    return functions("SX")


@pytest.fixture(scope="module")
def mx_f() -> dict:
    return functions("MX")


def _close(a: object, b: object, what: str) -> None:
    a_, b_ = np.asarray(a, dtype=float).reshape(-1), np.asarray(b, dtype=float).reshape(-1)
    scale = max(np.abs(a_).max(), np.abs(b_).max(), 1e-300)
    err = np.abs(a_ - b_).max() / scale
    assert err <= RTOL, f"{what}: relative error {err:.3e}"


def test_four_backends_agree(rng: np.random.Generator, sym_f: dict, sx_f: dict, mx_f: dict) -> None:
    for k in range(N_BODIES):
        body = random_body(rng)
        p = body.to_p()
        nu, nud, tau = random_nu(rng), random_nu(rng), rng.normal(size=6) * body.m
        U = float(rng.uniform(0.1, 10.0))
        args = (list(p), list(nu), list(nud), list(tau), U)
        numpy_vals = {
            "M_RB": body.M_RB(),
            "I_b": body.I_b(),
            "C_RB_rbody": body.C_RB_rbody(nu),
            "C_RB_co": body.C_RB_co(nu),
            "C_RB_lagrangian": body.C_RB_lagrangian(nu),
            "coriolis": body.coriolis(nu),
            "tau_RB": body.tau_RB(nu, nud),
            "nudot": body.nudot(nu, tau),
            "C_RB_lin": body.C_RB_lin(U),
        }
        numpy_vals["A"], numpy_vals["B"] = body.linss(U)
        for name, ref in numpy_vals.items():
            _close(sym_f[name](*args), ref, f"body {k} sympy {name}")
        for f, label in ((sx_f, "SX"), (mx_f, "MX")):
            ins = {"M_RB": (p,), "I_b": (p,), "coriolis": (p, nu), "tau_RB": (p, nu, nud)}
            ins |= {n: (p, nu) for n in ("C_RB_rbody", "C_RB_co", "C_RB_lagrangian")}
            ins |= {"nudot": (p, nu, tau), "C_RB_lin": (p, U)}
            for name, a in ins.items():
                _close(f[name](*a), numpy_vals[name], f"body {k} {label} {name}")
            A, B = f["linss"](p, U)
            _close(A, numpy_vals["A"], f"body {k} {label} A")
            _close(B, numpy_vals["B"], f"body {k} {label} B")


def test_parameter_vector_round_trip(rng: np.random.Generator) -> None:
    body = random_body(rng)
    p = body.to_p()
    back = RigidBody.from_p(p)
    np.testing.assert_array_equal(back.to_p(), p)
    np.testing.assert_array_equal(back.I_g, body.I_g)
    sym, ps = RigidBody.symbolic("sympy")
    assert list(sym.to_p()) == list(ps)
    assert sym.I_g[0, 1] == -ps[7] and sym.I_g[0, 2] == -ps[8] and sym.I_g[1, 2] == -ps[9]
    sx, psx = RigidBody.symbolic("SX")
    assert sx.to_p().shape == (10, 1) and psx.shape == (10, 1)


def test_nudot_jacobian_matches_finite_differences(rng: np.random.Generator, sx_f: dict) -> None:
    for _ in range(20):
        body = random_body(rng)
        p, nu, tau = body.to_p(), random_nu(rng), rng.normal(size=6) * body.m
        J_nu, J_tau = (np.array(J) for J in sx_f["nudot_jac"](p, nu, tau))
        h = 1e-6
        fd = np.column_stack(
            [
                (body.nudot(nu + h * e, tau) - body.nudot(nu - h * e, tau)) / (2 * h)
                for e in np.eye(6)
            ]
        )
        np.testing.assert_allclose(J_nu, fd, rtol=1e-6, atol=1e-8 * np.abs(fd).max())
        np.testing.assert_allclose(J_tau, body.M_RB_inv(), rtol=1e-12, atol=1e-15)
