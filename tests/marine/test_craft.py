"""The marine-craft model: physics invariants, hand values, and consistency of its variants."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rbk_sym import C_lagrangian_3dof, load_vessel, parse_vessel
from rbk_sym.backend import NUMPY
from rbk_sym.io.vessel import SHIPPED_VESSELS
from rbk_sym.marine.craft import DOF_SETS, MarineCraft
from rbk_sym.marine.hydrodynamics import C_A, damping
from rbk_sym.marine.kinematics import Rzyx, Tzyx, euler_to_quat
from rbk_sym.marine.restoring import Submerged, Surface, g_submerged
from rbk_sym.marine.simulate import energies, momentum_ned, simulate
from rbk_sym.rigid.random_bodies import random_body, random_nu

NP = NUMPY
TIGHT = {"rtol": 1e-12, "atol": 1e-14}


def _added_mass(rng: np.random.Generator, body) -> np.ndarray:  # type: ignore[no-untyped-def]
    """A symmetric positive semidefinite M_A with couplings, scaled to the body."""
    X = rng.normal(size=(6, 6)) * 0.3
    s = np.sqrt(np.r_[[body.m] * 3, np.diag(body.I_g)])
    return (X @ X.T + np.diag(rng.uniform(0.1, 1.0, 6))) * np.outer(s, s)


def _quat_state(rng: np.random.Generator, speed: float = 2.0) -> np.ndarray:
    q = euler_to_quat(NP, *rng.uniform(-1, 1, 3))
    return np.r_[rng.normal(size=3), q, random_nu(rng, speed)]


@pytest.mark.slow
def test_free_motion_conserves_energy_and_momentum(rng: np.random.Generator) -> None:
    drifts = []
    for _ in range(6):
        body = random_body(rng)
        craft = MarineCraft(body=body, M_A=_added_mass(rng, body))
        tr = simulate(
            craft, _quat_state(rng), np.zeros(6), 200.0, 0.5, attitude="quaternion", **TIGHT
        )
        T, _ = energies(craft, tr)
        P = momentum_ned(craft, tr)
        e_drift = float(np.abs(T / T[0] - 1).max())
        p_drift = float(np.abs(P - P[0]).max() / np.abs(P[0]).max())
        drifts.append((e_drift, p_drift))
        assert e_drift < 1e-8 and p_drift < 1e-8
    print(
        f"\nfree motion, 200 s: worst energy drift {max(d[0] for d in drifts):.2e}, momentum {max(d[1] for d in drifts):.2e}"
    )


@pytest.mark.parametrize("name", [n for n in SHIPPED_VESSELS if n != "supply"])
def test_shipped_vessels_free_motion(name: str, rng: np.random.Generator) -> None:
    v = load_vessel(name).model
    craft = MarineCraft(body=v.body, M_A=v.M_A)  # no damping, no restoring, no current
    tr = simulate(
        craft, _quat_state(rng, 1.0), np.zeros(6), 100.0, 0.5, attitude="quaternion", **TIGHT
    )
    T, _ = energies(craft, tr)
    assert float(np.abs(T / T[0] - 1).max()) < 1e-8


def test_damping_never_increases_energy(rng: np.random.Generator) -> None:
    for name in ("otter", "remus100"):
        v = load_vessel(name).model
        craft = MarineCraft(body=v.body, M_A=v.M_A, D=v.D, d_quad=v.d_quad)
        tr = simulate(
            craft, _quat_state(rng, 1.0), np.zeros(6), 60.0, 0.2, attitude="quaternion", **TIGHT
        )
        T, _ = energies(craft, tr)
        assert np.all(np.diff(T) <= 1e-12 * T[0]), name
        assert T[-1] < 0.9 * T[0]


@pytest.mark.slow
def test_restoring_without_damping_conserves_total_energy(rng: np.random.Generator) -> None:
    for _ in range(3):
        body = random_body(rng)
        W = body.m * 9.81
        rs = Submerged(W, 1.02 * W, body.r_bg - np.array([0.0, 0.0, 0.3]) * rng.uniform(0.5, 2))
        craft = MarineCraft(body=body, M_A=_added_mass(rng, body), restoring=rs)
        tr = simulate(
            craft, _quat_state(rng, 1.0), np.zeros(6), 100.0, 0.5, attitude="quaternion", **TIGHT
        )
        T, V = energies(craft, tr)
        E = T + V
        scale = float(np.abs(T).max() + np.abs(V - V[0]).max())
        assert float(np.abs(E - E[0]).max()) / scale < 1e-8
    v = load_vessel("remus100").model
    craft = MarineCraft(body=v.body, M_A=v.M_A, restoring=v.restoring)
    tr = simulate(
        craft, _quat_state(rng, 0.5), np.zeros(6), 100.0, 0.5, attitude="quaternion", **TIGHT
    )
    T, V = energies(craft, tr)
    assert float(np.abs((T + V) - (T[0] + V[0])).max()) / float(T.max() + np.ptp(V)) < 1e-8


def test_C_A_is_theorem_32_and_matches_the_diagonal_component_form(
    rng: np.random.Generator,
) -> None:
    for _ in range(20):
        a = rng.uniform(0.1, 10, 6)  # a_i = -X_udot, -Y_vdot, ...
        u, v, w, p, q, r = nu = rng.normal(size=6)
        Xu, Yv, Zw, Kp, Mq, Nr = -a  # the hydrodynamic derivatives X_udot, ..., N_rdot
        # Fossen (2021) (6.51), the diagonal case, transcribed by hand in the derivatives.
        ref = np.array(
            [
                [0, 0, 0, 0, -Zw * w, Yv * v],
                [0, 0, 0, Zw * w, 0, -Xu * u],
                [0, 0, 0, -Yv * v, Xu * u, 0],
                [0, -Zw * w, Yv * v, 0, -Nr * r, Mq * q],
                [Zw * w, 0, -Xu * u, Nr * r, 0, -Kp * p],
                [-Yv * v, Xu * u, 0, -Mq * q, Kp * p, 0],
            ]
        )
        np.testing.assert_allclose(C_A(np.diag(a), nu), ref, atol=1e-12)
        M_A = _added_mass(rng, random_body(rng))
        C = C_A(M_A, nu)
        np.testing.assert_allclose(C, -C.T, atol=1e-9 * np.abs(C).max())


def _gvect(
    W: float, B: float, theta: float, phi: float, r_g: np.ndarray, r_b: np.ndarray
) -> np.ndarray:
    """Fossen's component form of g(eta) for a submerged body (4.6), transcribed by hand."""
    sth, cth, sphi, cphi = math.sin(theta), math.cos(theta), math.sin(phi), math.cos(phi)
    xg, yg, zg = r_g
    xb, yb, zb = r_b
    return np.array(
        [
            (W - B) * sth,
            -(W - B) * cth * sphi,
            -(W - B) * cth * cphi,
            -(yg * W - yb * B) * cth * cphi + (zg * W - zb * B) * cth * sphi,
            (zg * W - zb * B) * sth + (xg * W - xb * B) * cth * cphi,
            -(xg * W - xb * B) * cth * sphi - (yg * W - yb * B) * sth,
        ]
    )


@pytest.mark.parametrize(
    "phi,theta,psi", [(0, 0, 0), (0.3, 0, 0), (0, -0.4, 1.0), (0.5, 0.7, -2.0), (math.pi, 0.1, 0.2)]
)
def test_restoring_matches_hand_values(phi: float, theta: float, psi: float) -> None:
    W, B = 1000.0, 1100.0
    r_g, r_b = np.array([0.1, -0.05, 0.3]), np.array([0.0, 0.02, -0.1])
    g = g_submerged(W, B, r_g, r_b, Rzyx(phi, theta, psi))
    np.testing.assert_allclose(g, _gvect(W, B, theta, phi, r_g, r_b), atol=1e-12)
    if (
        phi == theta == psi == 0
    ):  # upright: net buoyancy B - W up (g on the left-hand side), moments of the CG-CB offset
        np.testing.assert_allclose(
            g, [0, 0, B - W, -(r_g[1] * W - r_b[1] * B), r_g[0] * W - r_b[0] * B, 0], atol=1e-12
        )


def test_surface_spring_of_the_otter_is_otter_py_G() -> None:
    v = load_vessel("otter").model
    G = v.restoring.G  # type: ignore[union-attr]
    rho, g = 1025.0, 9.81
    # Hand values: G33 = rho g A_wp; G35 = -x_f G33 (CF 0.2 m aft of the CO); G44 = rho g V GM_T.
    assert G[2, 2] == pytest.approx(rho * g * 0.75)
    assert G[2, 4] == pytest.approx(0.2 * rho * g * 0.75) and G[4, 2] == G[2, 4]
    assert G[3, 3] == pytest.approx(rho * g * 0.07804878048780488 * 1.2325002449912894)
    np.testing.assert_array_equal(G[:, [0, 1, 5]], 0)


def test_quaternion_model_matches_euler_model(rng: np.random.Generator) -> None:
    v = load_vessel("remus100").model
    for _ in range(3):
        ang = rng.uniform(-0.4, 0.4, 3)
        nu0 = random_nu(rng, 1.0) * 0.3
        tau = rng.normal(size=6)
        xe = np.r_[rng.normal(size=3), ang, nu0]
        xq = np.r_[xe[:3], euler_to_quat(NP, *ang), nu0]
        te = simulate(v, xe, tau, 20.0, 0.5, attitude="euler", **TIGHT)
        tq = simulate(v, xq, tau, 20.0, 0.5, attitude="quaternion", **TIGHT)
        for k in range(len(te.t)):
            Re = np.asarray(Rzyx(*te.X[k, 3:6]))
            from rbk_sym.marine.kinematics import Rquat

            Rq = np.asarray(Rquat(tq.X[k, 3:7]))
            np.testing.assert_allclose(Re, Rq, atol=1e-7)
        np.testing.assert_allclose(te.X[:, :3], tq.X[:, :3], atol=1e-7)
        np.testing.assert_allclose(te.X[:, 6:], tq.X[:, 7:], atol=1e-7)


def test_euler_singularity_is_a_clear_error() -> None:
    with pytest.raises(ValueError, match="singular at theta"):
        Tzyx(0.2, math.pi / 2)
    with pytest.raises(ValueError, match="singular at theta"):
        load_vessel().model.xdot(np.r_[0, 0, 0, 0, -math.pi / 2, 0, np.zeros(6)], np.zeros(6))


@pytest.mark.parametrize("dofs", ["3dof", "4dof"])
def test_reduced_models_are_the_6dof_model_in_their_plane(
    dofs: str, rng: np.random.Generator
) -> None:
    ie, iv = DOF_SETS[dofs]
    for name in ("otter", "supply", "remus100"):
        v = load_vessel(name).model
        ss = v.state_space(dofs=dofs)
        M = v.M()
        for _ in range(10):
            n = len(iv)
            x = np.r_[rng.normal(size=n) * 0.3, random_nu(rng, 1.0)[:n] * 0.5]
            tau = rng.normal(size=n) * M[0, 0]
            xd = np.array(ss.f(x, tau)).ravel()
            # Embed in 6-DOF: M nu_dot + n(nu) = tau holds in the kept rows.
            eta6, nu6, tau6, nud6 = (np.zeros(6) for _ in range(4))
            eta6[list(ie)], nu6[list(iv)], tau6[list(iv)], nud6[list(iv)] = (
                x[:n],
                x[n:],
                tau,
                xd[n:],
            )
            R = np.asarray(Rzyx(*eta6[3:]))
            rhs, _ = v.forces(NP, eta6[:3], R, nu6, tau6)
            np.testing.assert_allclose(
                (M @ nud6)[list(iv)], rhs[list(iv)], rtol=1e-10, atol=1e-10 * np.abs(rhs).max()
            )
            th = eta6[3:].copy()  # the Otter's (otter.m's) kinematics: less the trim eta_0
            if v.kinematics == "trim_shifted":
                assert isinstance(v.restoring, Surface)
                th[:2] -= np.asarray(v.restoring.trim(NP, R), dtype=float).ravel()[3:5]
            Jnu = np.r_[np.asarray(Rzyx(*th)) @ nu6[:3], np.asarray(Tzyx(*th[:2])) @ nu6[3:]]
            np.testing.assert_allclose(xd[:n], Jnu[list(ie)], atol=1e-12)


def test_three_dof_coriolis_is_the_restricted_6dof(rng: np.random.Generator) -> None:
    idx = [0, 1, 5]
    for _ in range(20):
        body = random_body(rng)
        craft = MarineCraft(body=body, M_A=_added_mass(rng, body))
        nu = np.zeros(6)
        nu[idx] = rng.normal(size=3)
        M3 = craft.M()[np.ix_(idx, idx)]
        rhs, _ = craft.forces(NP, np.zeros(3), np.eye(3), nu, np.zeros(6))
        # 6-DOF C(nu) nu (rigid body + added mass) restricted = Theorem 3.2 in 3-DOF.
        np.testing.assert_allclose(
            -rhs[idx],
            C_lagrangian_3dof(M3, nu[idx]) @ nu[idx],
            rtol=1e-9,
            atol=1e-9 * np.abs(rhs).max(),
        )


def test_current_enters_through_nu_r(rng: np.random.Generator) -> None:
    v = load_vessel("otter").model
    vc = np.array([0.4, -0.3, 0.0])
    cur = MarineCraft(
        body=v.body, M_A=v.M_A, D=v.D, d_quad=v.d_quad, restoring=v.restoring, v_c_ned=vc
    )
    ang = np.array([0.05, -0.02, 0.7])
    R = np.asarray(Rzyx(*ang))
    nu_c = np.r_[R.T @ vc, 0, 0, 0]
    # Drifting with the current (nu = nu_c, no rotation): no hydrodynamic force.
    x = np.r_[0, 0, 0, ang, nu_c]
    xd = cur.xdot(x, np.zeros(6))
    rhs, _ = cur.forces(NP, np.zeros(3), R, nu_c, np.zeros(6))
    g = v.restoring_force(NP, np.zeros(3), R)
    np.testing.assert_allclose(rhs, -g, atol=1e-12)
    np.testing.assert_allclose(xd[:3], vc, atol=1e-12)


def test_damping_vector() -> None:
    D = np.diag([1.0, 2, 3, 4, 5, 6])
    nu = np.array([1.0, -2, 0.5, 0, 1, -1])
    np.testing.assert_allclose(damping(D, np.ones(6), nu), D @ nu + np.abs(nu) * nu)


BASE = """name = "t"
[rigid_body]
mass = 100.0
r_bg = [0.0, 0.0, 0.1]
inertia_cg = [[10.0, 0.0, 0.0], [0.0, 12.0, 0.0], [0.0, 0.0, 15.0]]
"""


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (
            "[added_mass]\nmatrix = [[1,2,0,0,0,0],[0,1,0,0,0,0],[0,0,1,0,0,0],[0,0,0,1,0,0],[0,0,0,0,1,0],[0,0,0,0,0,1]]\n",
            "added_mass.matrix: must be symmetric",
        ),
        (
            "[added_mass]\ndiagonal = [-200, 0, 0, 0, 0, 0]\n",
            "M = M_RB + M_A must be symmetric positive definite",
        ),
        ("[added_mass]\ndiagonal = [1, 2, 3]\n", "added_mass.diagonal: must have 6 entries"),
        ("[added_mass]\ndiagonal = [1,1,1,1,1,1]\nmatrix = 1\n", "give at most one of"),
        ("[added_mass]\nmass = 3\n", "added_mass.mass: unknown key"),
        ("[damping]\nlinear_diagonal = [1, 1, -1, 1, 1, 1]\n", "must not inject energy"),
        (
            "[damping]\nlinear = [[0,5,0,0,0,0],[-5,0,0,0,0,0],[0,0,1,0,0,0],[0,0,0,1,0,0],[0,0,0,0,1,0],[0,0,0,0,0,-1]]\n",
            "damping.linear: D + D^T must be positive semidefinite",
        ),
        (
            "[damping]\nquadratic_diagonal = [1, 1, 1, 1, -0.5, 1]\n",
            "damping.quadratic_diagonal[4]: must be a number in [0, 1e18] kg/m, kg m^2 (got -0.5)",
        ),
        ('[restoring]\nkind = "floating"\n', "restoring.kind: must be"),
        (
            '[restoring]\nkind = "submerged"\nweight = 981.0\nr_bb = [0, 0, 0]\n',
            "restoring.buoyancy: missing required key",
        ),
        (
            '[restoring]\nkind = "submerged"\nweight = -1.0\nbuoyancy = 1.0\nr_bb = [0, 0, 0]\n',
            "restoring.weight: must be a number in (0, 1e11] N (got -1.0)",
        ),
        (
            '[restoring]\nkind = "surface"\ndisplaced_volume = 1.0\nwaterplane_area = 1.0\nGM_T = 0.0\nGM_L = 1.0\nr_bf = [0, 0]\n',
            "restoring.GM_T: must be finite and > 0",
        ),
        ("[current]\nvelocity_ned = [1, 2]\n", "current.velocity_ned: must have 3 entries"),
        ("[current]\n", "current.velocity_ned: missing required key"),
        ("added_mass = 3\n", "added_mass: must be a table"),
    ],
)
def test_bad_sections_are_refused(extra: str, message: str) -> None:
    text = extra + BASE if not extra.startswith("[") else BASE + extra
    with pytest.raises(ValueError) as e:
        parse_vessel(text, "v.toml")
    assert str(e.value).startswith("v.toml: ") and message in str(e.value), str(e.value)


def test_shipped_vessels_load_and_cite_their_source() -> None:
    from importlib import resources

    for name in SHIPPED_VESSELS:
        v = load_vessel(name)
        assert v.name == name
        text = resources.files("rbk_sym").joinpath("vessels").joinpath(f"{name}.toml").read_text()
        assert "Source" in text or "Fossen" in text
        assert np.linalg.eigvalsh(v.model.M())[0] > 0
    # The Otter's yaw inertia with added mass: MSS otter.m's M(6,6) since its 2026 correction
    # (PythonVehicleSimulator's heading autopilot still uses the old 41.4).
    assert load_vessel("otter").model.M()[5, 5] == pytest.approx(40.044921875, rel=1e-12)


def test_state_space_backends_agree(rng: np.random.Generator) -> None:
    """numpy, CasADi SX and MX give the same x_dot and SX/MX the same Jacobians."""
    for name in ("otter", "remus100", "example"):
        v = load_vessel(name).model
        for attitude, nx in (("euler", 12), ("quaternion", 13)):
            sx, mx = v.state_space("SX", attitude), v.state_space("MX", attitude)  # type: ignore[arg-type]
            for _ in range(5):
                x = np.r_[rng.normal(size=3), rng.uniform(-1, 1, 3), random_nu(rng, 1.0)]
                if nx == 13:
                    x = np.r_[x[:3], euler_to_quat(NP, *x[3:6]), x[6:]]
                tau = rng.normal(size=6) * 10
                ref = v.xdot(x, tau, attitude)  # type: ignore[arg-type]
                for f in (sx, mx):
                    np.testing.assert_allclose(
                        np.array(f.f(x, tau)).ravel(), ref, rtol=1e-12, atol=1e-12
                    )
                for Ja, Jb in zip(sx.jac(x, tau), mx.jac(x, tau), strict=True):
                    np.testing.assert_allclose(np.array(Ja), np.array(Jb), rtol=1e-12, atol=1e-12)
