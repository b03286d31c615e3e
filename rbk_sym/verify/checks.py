"""The identities of Chapter 3, stated once as claims on symbolic quantities of any backend.

A check builds its claims (:mod:`rbk_sym.verify.claims`) from the symbols of one backend and
the formulas under test. :mod:`rbk_sym.verify.engine` proves each
claim twice: exactly with SymPy and numerically with CasADi SX at random bodies.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from rbk_sym.backend import Backend, Expr
from rbk_sym.marine.hydrodynamics import C_A, damping
from rbk_sym.marine.kinematics import Rzyx
from rbk_sym.marine.regressor import SURFACE_ENTRIES, Structure, matrix_from_entries
from rbk_sym.marine.restoring import g_submerged
from rbk_sym.names import TAU_NAMES
from rbk_sym.rigid import sname as _s
from rbk_sym.rigid.regressor import pi_from_body
from rbk_sym.verify.claims import Check, Claim, Ctx, eq

__all__ = ["CHECKS", "N_THETA_H"]


def _parallel_axis(x: Ctx) -> list[Claim]:
    md = x.model
    Ib = md.I_b(*x.mri)
    return [
        eq("I_g - m S^2(r) = I_g + m (r^T r I - r r^T)", Ib, md.I_b_outer(*x.mri)),
        eq("(3.36) = (3.37)", Ib, md.I_b_expanded(*x.mri)),
    ]


def _composite(x: Ctx) -> list[Claim]:
    """Two parts: the chapter's body and a second of free mass, CG and symmetric inertia."""
    md, b = x.model, x.b
    m1, r1, I1 = x.mri
    h = [x.theta_h[i] for i in range(7)]
    m2, r2 = h[0] * h[0], x.c  # a mass >= 0, so the total never vanishes in the samples
    I2 = b.matrix([[h[1], h[4], h[5]], [h[4], h[2], h[6]], [h[5], h[6], h[3]]])
    m, r, I_g = md.combine([m1, m2], [r1, r2], [I1, I2])
    return [
        eq("I_b of the whole = I_b of part 1 + I_b of part 2 (about the CO)",
           md.I_b(m, r, I_g), md.I_b(m1, r1, I1) + md.I_b(m2, r2, I2)),
        eq("M_RB of the whole = M_RB of part 1 + M_RB of part 2",
           md.M_RB(m, r, I_g), md.M_RB(m1, r1, I1) + md.M_RB(m2, r2, I2)),
    ]  # fmt: skip


def _M_RB_transform(x: Ctx) -> list[Claim]:
    md = x.model
    return [eq("H^T M_RB^CG H = Property 3.1", md.M_RB(*x.mri), md.M_RB_property31(*x.mri))]


def _M_RB_properties(x: Ctx) -> list[Claim]:
    md, b = x.model, x.b
    m, r, I_g = x.mri
    M = md.M_RB(*x.mri)
    # M_RB depends on the parameters only: its derivative along any motion is zero.
    dM = [M[i, j] for i in range(6) for j in range(6)]
    state = b.vcat([x.nu, x.nu_dot])
    return [
        eq("M_RB = M_RB^T", M, M.T),
        Claim(
            "M_RB = H^T blkdiag(m I3, I_g) H, det H = 1: M_RB > 0 iff m > 0 and I_g > 0",
            "congruent",
            M,
            md.M_RB_CG(m, I_g),
            {"T": md.H(r)},
        ),
        eq(
            "d M_RB / d(nu, nu_dot) = 0 (constant in time)",
            _jacobian(b, dM, state),
            0 * _jacobian(b, dM, state),
        ),
    ]


def _jacobian(b: Backend, entries: list[Expr], wrt: Expr) -> Expr:
    """Jacobian of a list of scalar expressions, by the backend's own differentiation."""
    return b.jacobian(b.vector(entries), wrt)


def _C_RB_transform(x: Ctx) -> list[Claim]:
    md = x.model
    return [
        eq("H^T C_RB^CG H = (3.32)", md.C_RB_rbody(*x.mri, x.nu), md.C_RB_block_form(*x.mri, x.nu))
    ]


def _jacobi(x: Ctx) -> list[Claim]:
    md, b = x.model, x.b
    S = md.S
    a, c = x.a, x.c
    m, r, I_g = x.mri
    w = x.seg(x.nu, 3, 6)
    C22 = md.C_RB_block_form(*x.mri, x.nu)[3:6, 3:6]
    return [
        eq("S(a) S(b) S(a) b = -S(S^2(a) b) b", S(a) @ S(c) @ S(a) @ c, -S(S(a) @ S(a) @ c) @ c),
        eq("a x (b x (c x ...)): Jacobi with c = a x b, native cross", b.cross(a, b.cross(c, b.cross(a, c))), -b.cross(b.cross(a, b.cross(a, c)), c)),
        eq("C22 (3.32) w = -S(I_b w) w", C22 @ w, -S(md.I_b(m, r, I_g) @ w) @ w),
    ]  # fmt: skip


def _params_fn(x: Ctx) -> list[tuple[str, Callable[[Expr], Expr]]]:
    """Each CO parametrization as a function ``nu -> C_RB(nu)``."""
    md = x.model
    return [
        ("H^T C^CG H", lambda nu: md.C_RB_rbody(*x.mri, nu)),
        ("(3.32)", lambda nu: md.C_RB_block_form(*x.mri, nu)),
        ("(3.63)", lambda nu: md.C_RB_co(*x.mri, nu)),
        ("Theorem 3.2", lambda nu: md.C_RB_lagrangian(*x.mri, nu)),
    ]


def _params(x: Ctx) -> list[tuple[str, Expr]]:
    return [(n, f(x.nu)) for n, f in _params_fn(x)]


def _skew(x: Ctx) -> list[Claim]:
    return [eq(f"{n}: C = -C^T", C, -C.T) for n, C in _params(x)]


def _quadratic(x: Ctx) -> list[Claim]:
    nn = x.b.dot(x.nu, x.nu)
    return [
        Claim(f"{n}: nu^T C nu = 0", "equal", x.b.dot(x.nu, C @ x.nu), 0 * nn, {"scale": nn * C})
        for n, C in _params(x)
    ]


def _sname_args(x: Ctx, nu_dot: Expr) -> list[Expr]:
    """Arguments of the book's component form: inertia about the CO (I_b), then nu, nu_dot."""
    m, r, _ = x.mri
    Ib = x.model.I_b(*x.mri)
    inertia = [Ib[0, 0], Ib[1, 1], Ib[2, 2], -Ib[0, 1], -Ib[0, 2], -Ib[1, 2]]
    return [
        m,
        r[0],
        r[1],
        r[2],
        *inertia,
        *(x.nu[i] for i in range(6)),
        *(nu_dot[i] for i in range(6)),
    ]


def _book(x: Ctx, nu_dot: Expr) -> Expr:
    f = _s.book_sname_function(x.model.sname_book)
    return x.b.vector(f(*_sname_args(x, nu_dot)))


def _agree(x: Ctx) -> list[Claim]:
    ps = _params(x)
    ref = x.model.coriolis(*x.mri, x.nu)
    zero = 0 * x.nu
    claims = [eq(f"{n}: C nu = [nu2 x h1; nu1 x h1 + nu2 x h2]", C @ x.nu, ref) for n, C in ps]
    claims.append(eq("SNAME component form with nu_dot = 0", _book(x, zero), ref))
    rb, co, lag = ps[0][1], ps[2][1], ps[3][1]
    b, (m, r, _) = x.b, x.mri
    Z3 = b.zeros(3, 3)
    # exact for every body; zero (the two coincide) exactly when r_bg = 0
    gap = b.block([[Z3, Z3], [Z3, -m * b.dot(r, r) * x.model.S(x.seg(x.nu, 3, 6))]])
    claims += [
        eq("(3.63) - H^T C^CG H = -m |r_bg|^2 S(nu2) in C22, as matrices", co - rb, gap),
        Claim("Theorem 3.2 differs from H^T C^CG H as a matrix", "differ", lag, rb),
    ]
    return claims


def _component(x: Ctx) -> list[Claim]:
    lhs = x.model.M_RB(*x.mri) @ x.nu_dot + x.model.C_RB_co(*x.mri, x.nu) @ x.nu
    book = _book(x, x.nu_dot)
    return [
        eq(f"row {k}: matrix form = SNAME (1950)", lhs[i], book[i]) for i, k in enumerate(TAU_NAMES)
    ]


def _co_equations(x: Ctx) -> list[Claim]:
    md, b = x.model, x.b
    S, cr = md.S, b.cross
    m, r, _ = x.mri
    Ib = md.I_b(*x.mri)
    v, w = x.seg(x.nu, 0, 3), x.seg(x.nu, 3, 6)
    vd, wd = x.seg(x.nu_dot, 0, 3), x.seg(x.nu_dot, 3, 6)
    rows = md.M_RB(*x.mri) @ x.nu_dot + md.C_RB_co(*x.mri, x.nu) @ x.nu
    f, mom = x.seg(rows, 0, 3), x.seg(rows, 3, 6)
    return [
        eq("m[v' + S(w')r + S(w)v + S^2(w)r] = rows X, Y, Z", m * (vd + S(wd) @ r + S(w) @ v + S(w) @ S(w) @ r), f),
        eq("m[v' + w' x r + w x v + w x (w x r)] = rows X, Y, Z", m * (vd + cr(wd, r) + cr(w, v) + cr(w, cr(w, r))), f),
        eq("I_b w' + S(w) I_b w + m S(r) v' + m S(r) S(w) v = rows K, M, N", Ib @ wd + S(w) @ Ib @ w + m * S(r) @ vd + m * S(r) @ S(w) @ v, mom),
        eq("I_b w' + w x I_b w + m r x (v' + w x v) = rows K, M, N", Ib @ wd + cr(w, Ib @ w) + m * cr(r, vd + cr(w, v)), mom),
    ]  # fmt: skip


def _cg_to_co(x: Ctx) -> list[Claim]:
    md, b = x.model, x.b
    m, r, I_g = x.mri
    v, w = x.seg(x.nu, 0, 3), x.seg(x.nu, 3, 6)
    vd, wd = x.seg(x.nu_dot, 0, 3), x.seg(x.nu_dot, 3, 6)
    # v_g = v + w x r and, r_bg fixed in {b}, v_g' = v' + w' x r (Section 3.1).
    nu_g = b.vcat([v + b.cross(w, r), w])
    nu_g_dot = b.vcat([vd + b.cross(wd, r), wd])
    f_g = md.M_RB_CG(m, I_g) @ nu_g_dot + md.C_RB_CG(m, I_g, w) @ nu_g
    co = md.M_RB(*x.mri) @ x.nu_dot + md.C_RB_rbody(*x.mri, x.nu) @ x.nu
    return [
        eq("[v_g; w] = H(r_bg) [v; w]", nu_g, md.H(r) @ x.nu),
        eq("H^T (M^CG nu_g' + C^CG nu_g) = M_RB nu' + C_RB nu", md.H(r).T @ f_g, co),
    ]


def _current(x: Ctx) -> list[Claim]:
    md, b = x.model, x.b
    w = x.seg(x.nu, 3, 6)
    zero3 = 0 * x.v_c
    # Irrotational current constant in {n}: v_c^b = R^T v_c^n, so v_c^b' = -S(w) v_c^b.
    nu_c = b.vcat([x.v_c, zero3])
    nu_c_dot = b.vcat([-md.S(w) @ x.v_c, zero3])
    nu_r, nu_r_dot = x.nu - nu_c, x.nu_dot - nu_c_dot
    M = md.M_RB(*x.mri)
    claims = []
    for n, C in (("(3.63)", md.C_RB_co), ("H^T C^CG H", md.C_RB_rbody)):
        claims.append(
            eq(
                f"{n}: M nu' + C(nu) nu = M nu_r' + C(nu_r) nu_r",
                M @ x.nu_dot + C(*x.mri, x.nu) @ x.nu,
                M @ nu_r_dot + C(*x.mri, nu_r) @ nu_r,
            )
        )
    return claims


def _nu0(x: Ctx) -> Expr:
    z = 0 * x.U
    return x.b.vector([x.U, z, z, z, z, z])


def _times_nu(C: Callable[[Expr], Expr]) -> Callable[[Expr], Expr]:
    return lambda nu: C(nu) @ nu


def _linearization(x: Ctx) -> list[Claim]:
    md = x.model
    ref = md.M_RB(*x.mri) @ md.L_matrix(x.b) * x.U
    vectors: list[tuple[str, Callable[[Expr], Expr]]] = [
        (f"{n} nu", _times_nu(f)) for n, f in _params_fn(x)
    ]
    vectors.append(("[nu2 x h1; nu1 x h1 + nu2 x h2]", lambda nu: md.coriolis(*x.mri, nu)))
    claims = [eq("C*_RB = M_RB L U (3.67)", md.C_RB_lin(*x.mri, x.U), ref)]
    claims += [eq(f"d[{n}]/d nu at nu_0 = M_RB L U", _jac_at(x, f), ref) for n, f in vectors]
    return claims


def _jac_at(x: Ctx, f: Callable[[Expr], Expr]) -> Expr:
    """Jacobian of ``f(nu)`` at ``nu_0 = [U, 0, ...]``, by the backend's own differentiation."""
    b = x.b
    return b.substitute(b.jacobian(f(x.nu), x.nu), x.nu, _nu0(x))


#: The two structures the extended-regressor claims check: (a) symmetric M_A, full D,
#: quadratic damping, submerged restoring; (b) diagonal M_A and D, surface springs.
_ST_A = Structure(
    added_mass="symmetric", linear_damping="full", quadratic_damping=True, restoring="submerged"
)
_ST_B = Structure(
    added_mass="diagonal", linear_damping="diagonal", quadratic_damping=True, restoring="surface"
)
#: Free coefficients of those claims: (a) uses W, B and r_bb (5) for its restoring forces.
N_THETA_H = max(sum(_ST_A.sizes[:3]) + 5, _ST_B.n_hydro)


def _take(t: list[Expr], *sizes: int) -> list[list[Expr]]:
    """Consecutive pieces of ``t`` of the given sizes."""
    ends = np.cumsum(sizes)
    return [t[e - n : e] for n, e in zip(sizes, ends, strict=True)]


def _regressor(x: Ctx) -> list[Claim]:
    md, b = x.model, x.b
    m, r, I_g = x.mri
    rigid = md.M_RB(*x.mri) @ x.nu_dot + md.C_RB_rbody(*x.mri, x.nu) @ x.nu
    pi = pi_from_body(m, r, I_g)
    claims = [
        eq("Y(nu, nu') pi = M_RB nu' + H^T C^CG H nu", md.regressor(x.nu, x.nu_dot) @ pi, rigid)
    ]
    t = [x.theta_h[i] for i in range(N_THETA_H)]
    st_a, st_b = _ST_A, _ST_B
    # (a) symmetric M_A, full D, quadratic damping, submerged restoring (W, B at r_bg, r_bb)
    t_A, t_D, t_q, (W, B, *t_rbb) = _take(t, *st_a.sizes[:3], 5)
    M_A = matrix_from_entries(b, st_a.added_mass_entries(), t_A, True)
    D = matrix_from_entries(b, st_a.damping_entries(), t_D, False)
    dq, r_bb = b.vector(t_q), b.vector(t_rbb)
    R = Rzyx(x.eta[3], x.eta[4], x.eta[5])
    hydro = M_A @ x.nu_dot + C_A(M_A, x.nu) @ x.nu + damping(D, dq, x.nu)
    g = g_submerged(W, B, r, r_bb, R)
    theta = b.vcat([pi, b.vector(t_A + t_D + t_q), b.vector([W - B]), W * r - B * r_bb])
    claims.append(
        eq(
            "Y_full theta = tau: symmetric M_A, C_A (Theorem 3.2), full D, |nu| nu, g(eta) submerged",
            md.regressor_full(st_a, x.nu, x.nu_dot, x.eta) @ theta,
            rigid + hydro + g,
        )
    )
    # (b) diagonal M_A and D, surface springs g = G eta over heave, roll and pitch
    t_A, t_D, t_q, t_G = _take(t, *st_b.sizes)
    M_A = matrix_from_entries(b, st_b.added_mass_entries(), t_A, True)
    D = matrix_from_entries(b, st_b.damping_entries(), t_D, False)
    G = matrix_from_entries(b, SURFACE_ENTRIES, t_G, True)
    hydro = M_A @ x.nu_dot + C_A(M_A, x.nu) @ x.nu + damping(D, b.vector(t_q), x.nu) + G @ x.eta
    claims.append(
        eq(
            "Y_full theta = tau: diagonal M_A and D, |nu| nu, g = G eta (surface)",
            md.regressor_full(st_b, x.nu, x.nu_dot, x.eta)
            @ b.vcat([pi, b.vector(t_A + t_D + t_q + t_G)]),
            rigid + hydro,
        )
    )
    return claims  # fmt: skip


def _not_skew(x: Ctx) -> list[Claim]:
    C = x.model.C_RB_lin(*x.mri, x.U)
    return [Claim("C*_RB + C*_RB^T != 0", "differ", C, -C.T)]


CHECKS: tuple[Check, ...] = (
    Check("parallel_axis", "Parallel-axis theorem", "Theorem 3.1, (3.36) = (3.37)",
          r"\mathbf{I}_b = \mathbf{I}_g - m\mathbf{S}^2(\mathbf{r}_{bg}) = \mathbf{I}_g + m(\mathbf{r}_{bg}^\top\mathbf{r}_{bg}\mathbf{I}_3 - \mathbf{r}_{bg}\mathbf{r}_{bg}^\top) = (3.37)",
          _parallel_axis),
    Check("composite_body", "A body from its parts: inertias about the CO add", "Theorem 3.1 on a sum of parts",
          r"m = \sum m_i, \; \mathbf{r}_{bg} = \tfrac{1}{m}\sum m_i\mathbf{r}_i, \; \mathbf{I}_g = \sum \left(\mathbf{I}_i - m_i\mathbf{S}^2(\mathbf{r}_i - \mathbf{r}_{bg})\right) \Rightarrow \mathbf{M}_{RB} = \sum \mathbf{M}_{RB,i}",
          _composite),
    Check("M_RB_transform", "M_RB about the CO", "Section 3.2, Property 3.1",
          r"\mathbf{H}^\top\mathbf{M}_{RB}^{CG}\mathbf{H} = \begin{bmatrix} m\mathbf{I}_3 & -m\mathbf{S}(\mathbf{r}_{bg}) \\ m\mathbf{S}(\mathbf{r}_{bg}) & \mathbf{I}_b \end{bmatrix}",
          _M_RB_transform),
    Check("M_RB_properties", "M_RB symmetric, positive definite, constant", "Property 3.1",
          r"\mathbf{M}_{RB} = \mathbf{M}_{RB}^\top > 0, \quad \dot{\mathbf{M}}_{RB} = \mathbf{0}",
          _M_RB_properties),
    Check("C_RB_transform", "C_RB about the CO", "Section 3.2, (3.32)",
          r"\mathbf{H}^\top\mathbf{C}_{RB}^{CG}\mathbf{H} = \begin{bmatrix} m\mathbf{S}(\boldsymbol{\omega}) & -m\mathbf{S}(\boldsymbol{\omega})\mathbf{S}(\mathbf{r}_{bg}) \\ m\mathbf{S}(\mathbf{r}_{bg})\mathbf{S}(\boldsymbol{\omega}) & -m\mathbf{S}(\mathbf{r}_{bg})\mathbf{S}(\boldsymbol{\omega})\mathbf{S}(\mathbf{r}_{bg}) - \mathbf{S}(\mathbf{I}_g\boldsymbol{\omega}) \end{bmatrix}",
          _C_RB_transform),
    Check("jacobi_identity", "Jacobi identity and the C22 block", "Section 3.2",
          r"\mathbf{S}(\mathbf{a})\mathbf{S}(\mathbf{b})\mathbf{S}(\mathbf{a})\mathbf{b} = -\mathbf{S}(\mathbf{S}^2(\mathbf{a})\mathbf{b})\mathbf{b}, \quad \mathbf{C}_{RB}^{\{22\}}\boldsymbol{\omega} = -\mathbf{S}(\mathbf{I}_b\boldsymbol{\omega})\boldsymbol{\omega}",
          _jacobi),
    Check("C_RB_skew", "C_RB skew-symmetric in every parametrization", "Property 3.2",
          r"\mathbf{C}_{RB}(\boldsymbol{\nu}) = -\mathbf{C}_{RB}^\top(\boldsymbol{\nu})", _skew),
    Check("quadratic_form_zero", "The quadratic form vanishes", "Property 3.2",
          r"\boldsymbol{\nu}^\top\mathbf{C}_{RB}(\boldsymbol{\nu})\boldsymbol{\nu} \equiv 0", _quadratic),
    Check("parametrizations_agree", "Every parametrization gives the same C_RB(nu) nu", "(3.32), Theorem 3.2, (3.63), SNAME",
          r"\mathbf{C}_{RB}^{H^\top C H}\boldsymbol{\nu} = \mathbf{C}_{RB}^{Lagr}\boldsymbol{\nu} = \mathbf{C}_{RB}^{(3.63)}\boldsymbol{\nu}, \quad \mathbf{C}_{RB}^{(3.63)} - \mathbf{C}_{RB}^{H^\top C H} = \mathrm{diag}(\mathbf{0}, -m|\mathbf{r}_{bg}|^2\mathbf{S}(\boldsymbol{\nu}_2))",
          _agree),
    Check("component_form", "Matrix form = SNAME (1950) component form", "Section 3.3, SNAME (1950)",
          r"\mathbf{M}_{RB}\dot{\boldsymbol{\nu}} + \mathbf{C}_{RB}(\boldsymbol{\nu})\boldsymbol{\nu} = [X, Y, Z, K, M, N]^\top_{\text{SNAME}}",
          _component),
    Check("co_equations", "Translational and rotational equations about the CO", "Section 3.2",
          r"m[\dot{\mathbf{v}} + \mathbf{S}(\dot{\boldsymbol{\omega}})\mathbf{r}_{bg} + \mathbf{S}(\boldsymbol{\omega})\mathbf{v} + \mathbf{S}^2(\boldsymbol{\omega})\mathbf{r}_{bg}] = \mathbf{f}_b, \quad \mathbf{I}_b\dot{\boldsymbol{\omega}} + \mathbf{S}(\boldsymbol{\omega})\mathbf{I}_b\boldsymbol{\omega} + m\mathbf{S}(\mathbf{r}_{bg})\dot{\mathbf{v}} + m\mathbf{S}(\mathbf{r}_{bg})\mathbf{S}(\boldsymbol{\omega})\mathbf{v} = \mathbf{m}_b",
          _co_equations),
    Check("cg_to_co", "Newton-Euler about the CG, mapped with H, is the CO form", "Sections 3.1-3.2",
          r"\mathbf{H}^\top(\mathbf{M}_{RB}^{CG}\dot{\boldsymbol{\nu}}_g + \mathbf{C}_{RB}^{CG}\boldsymbol{\nu}_g) = \mathbf{M}_{RB}\dot{\boldsymbol{\nu}} + \mathbf{C}_{RB}(\boldsymbol{\nu})\boldsymbol{\nu}, \quad \boldsymbol{\nu}_g = \mathbf{H}\boldsymbol{\nu}",
          _cg_to_co),
    Check("current_invariance", "Irrotational current: nu and nu_r give the same forces", "(3.63), Property 10.1",
          r"\mathbf{M}_{RB}\dot{\boldsymbol{\nu}} + \mathbf{C}_{RB}(\boldsymbol{\nu})\boldsymbol{\nu} = \mathbf{M}_{RB}\dot{\boldsymbol{\nu}}_r + \mathbf{C}_{RB}(\boldsymbol{\nu}_r)\boldsymbol{\nu}_r, \quad \boldsymbol{\nu}_r = \boldsymbol{\nu} - [u_c, v_c, w_c, 0, 0, 0]^\top",
          _current),
    Check("linearization", "Jacobian of C_RB(nu) nu at nu_0 is M_RB L U", "(3.67)",
          r"\left.\frac{\partial\, \mathbf{C}_{RB}(\boldsymbol{\nu})\boldsymbol{\nu}}{\partial \boldsymbol{\nu}}\right|_{\boldsymbol{\nu}_0} = \mathbf{C}_{RB}^* = \mathbf{M}_{RB}\mathbf{L}U",
          _linearization),
    Check("regressor", "Regressor form, rigid body and marine craft", "Section 3.3, Theorem 3.2; Fossen (2021) Ch. 6",
          r"\mathbf{M}_{RB}\dot{\boldsymbol{\nu}} + \mathbf{C}_{RB}(\boldsymbol{\nu})\boldsymbol{\nu} = \mathbf{Y}(\boldsymbol{\nu}, \dot{\boldsymbol{\nu}})\boldsymbol{\pi}, \quad \boldsymbol{\pi} = [m, m\mathbf{r}_{bg}^\top, I_{xx}, I_{yy}, I_{zz}, I_{xy}, I_{xz}, I_{yz}]^\top_{CO}",
          _regressor),
    Check("linearization_not_skew", "Linearization destroys skew symmetry", "Section 3.3",
          r"\mathbf{C}_{RB}^* \neq -(\mathbf{C}_{RB}^*)^\top", _not_skew),
)  # fmt: skip
