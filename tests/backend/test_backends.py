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
from rbk_sym.functions import Model, Quantity, select
from rbk_sym.rigid.random_bodies import random_body, random_nu

N_BODIES = 200
RTOL = 1e-12

_nu_s = sp.Matrix(sp.symbols("u v w p q r", real=True))
_nud_s = sp.Matrix(sp.symbols("udot vdot wdot pdot qdot rdot", real=True))
_tau_s = sp.Matrix(sp.symbols("X Y Z K M N", real=True))
_U_s = sp.Symbol("U", real=True)


def _sympy_functions() -> dict[str, Callable[..., list[np.ndarray]]]:
    """Each catalogue entry lambdified from the fully symbolic SymPy body."""
    body, p = RigidBody.symbolic("sympy")
    s = {"nu": _nu_s, "nu_dot": _nud_s, "tau": _tau_s, "U": _U_s}
    args = [list(p), list(_nu_s), list(_nud_s), list(_tau_s), _U_s]
    return {
        q.name: sp.lambdify(args, list(q.build(Model(body=body), s)), "numpy")
        for q in select("casadi")
    }


@pytest.fixture(scope="module")
def sym_f() -> dict[str, Callable[..., list[np.ndarray]]]:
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


@pytest.mark.parametrize("q", select("casadi"), ids=lambda q: q.name)
@pytest.mark.slow
def test_every_catalogue_entry_agrees_on_four_backends(
    q: Quantity, rng: np.random.Generator, sym_f: dict, sx_f: dict, mx_f: dict
) -> None:
    """numpy, SymPy (lambdified), CasADi SX and MX give the same values at random bodies;
    derivatives, which numpy has not, are compared with SX's."""
    for k in range(N_BODIES // 4):
        body = random_body(rng)
        p = body.to_p()
        vals = {"nu": random_nu(rng), "nu_dot": random_nu(rng), "U": float(rng.uniform(0.1, 10.0))}
        vals["tau"] = rng.normal(size=6) * body.m
        ins = [vals[a] for a in q.inputs]
        sx = [
            np.array(v)
            for v in (
                sx_f[q.name](p, *ins) if len(q.output_args()) > 1 else [sx_f[q.name](p, *ins)]
            )
        ]
        mx = mx_f[q.name](p, *ins)
        mx = [np.array(v) for v in (mx if len(q.output_args()) > 1 else [mx])]
        ref = sx if q.derivative else [np.asarray(v) for v in q.build(Model(body=body), vals)]
        sym = sym_f[q.name](
            list(p), *(list(vals[a]) if a != "U" else vals[a] for a in ("nu", "nu_dot", "tau", "U"))
        )
        for i, out in enumerate(q.output_args()):
            w = f"body {k} {q.name}.{out.name}"
            _close(sym[i], ref[i], f"{w} sympy")
            _close(sx[i], ref[i], f"{w} SX")
            _close(mx[i], ref[i], f"{w} MX")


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
        J_nu, J_tau = (np.array(J) for J in sx_f["nudot_RB_jac"](p, nu, tau))
        h = 1e-6
        fd = np.column_stack(
            [
                (body.nudot(nu + h * e, tau) - body.nudot(nu - h * e, tau)) / (2 * h)
                for e in np.eye(6)
            ]
        )
        np.testing.assert_allclose(J_nu, fd, rtol=1e-6, atol=1e-8 * np.abs(fd).max())
        np.testing.assert_allclose(J_tau, body.M_RB_inv(), rtol=1e-12, atol=1e-15)
