"""The regressor's marine-craft extension: ``tau = Y_full(nu, nu_dot, eta) theta``.

``theta = [pi; theta_h]``: the ten inertial parameters of :mod:`rbk_sym.rigid.regressor`, then
the hydrodynamic ones a :class:`Structure` selects (Fossen 2021, Ch. 6 and 4): added mass
(``M_A nu_dot + C_A(nu) nu``, Theorem 3.2), linear and quadratic damping, and restoring
forces; then, where the craft has them, the strip-theory cross-flow drag (linear in its
``C_d``) and a payload's weight on the springs (linear in its mass). Identification takes ``nu``
as the velocity relative to the water (no current).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from rbk_sym.backend import NUMPY, Backend, Expr, backend_for
from rbk_sym.marine.craft import MarineCraft
from rbk_sym.marine.crossflow import CrossFlow
from rbk_sym.marine.hydrodynamics import C_A, damping
from rbk_sym.marine.kinematics import Rzyx
from rbk_sym.marine.restoring import (
    GRAVITY,
    Submerged,
    Surface,
    g_submerged_moments,
    payload_weight,
)
from rbk_sym.rigid.regressor import PI_NAMES, body_from_pi, linear_jacobian, pi_from_body, tau_RB_pi

__all__ = [
    "SURFACE_ENTRIES",
    "Structure",
    "craft_from_theta",
    "hydro_forces",
    "matrix_from_entries",
    "regressor_full",
    "theta_from_craft",
]

#: ``(i, j)`` of the surface spring ``G`` the regressor carries: heave, roll, pitch couplings.
SURFACE_ENTRIES = ((2, 2), (3, 3), (4, 4), (2, 3), (2, 4), (3, 4))
_SYM_IJ = tuple((i, j) for i in range(6) for j in range(i, 6))
_FULL_IJ = tuple((i, j) for i in range(6) for j in range(6))


@dataclass(kw_only=True, frozen=True)
class Structure:
    """Which hydrodynamic parameters the extended regressor carries, after the ten of ``pi``.

    ``added_mass``: ``"none"``, ``"diagonal"`` (6) or ``"symmetric"`` (21, upper triangle by
    rows); ``linear_damping``: ``"none"``, ``"diagonal"`` (6) or ``"full"`` (36, by rows);
    ``quadratic_damping``: the six ``d_i |nu_i| nu_i`` coefficients; ``restoring``: ``"none"``,
    ``"submerged"`` (``W - B`` and ``W r_bg - B r_bb``, 4, which need the Euler angles) or
    ``"surface"`` (the symmetric heave-roll-pitch springs of ``g = G eta``, 6).
    """

    added_mass: str = "diagonal"
    linear_damping: str = "diagonal"
    quadratic_damping: bool = True
    restoring: str = "none"
    #: the cross-flow drag's geometry (its ``C_d`` is a parameter), or none
    crossflow: CrossFlow | None = None
    #: where a payload's weight acts on the springs (its mass is a parameter), or none
    payload_position: tuple[float, float, float] | None = None
    #: False: the model has no Coriolis terms (C_RB, C_A), as the linear DP model
    coriolis: bool = True
    #: the gravity the payload's weight is taken with (m/s^2)
    payload_g: float = GRAVITY

    def __post_init__(self) -> None:
        """Refuse unknown structure names."""
        for field_, allowed in (
            ("added_mass", ("none", "diagonal", "symmetric")),
            ("linear_damping", ("none", "diagonal", "full")),
            ("restoring", ("none", "submerged", "surface")),
        ):
            if getattr(self, field_) not in allowed:
                raise ValueError(f"{field_}: must be one of {', '.join(allowed)}")

    @property
    def sizes(self) -> tuple[int, int, int, int]:
        """Parameter counts: added mass, linear damping, quadratic damping, restoring."""
        nA = {"none": 0, "diagonal": 6, "symmetric": 21}[self.added_mass]
        nD = {"none": 0, "diagonal": 6, "full": 36}[self.linear_damping]
        return (
            nA,
            nD,
            6 if self.quadratic_damping else 0,
            {"none": 0, "submerged": 4, "surface": 6}[self.restoring],
        )

    @property
    def n_extra(self) -> int:
        """``C_d`` of the cross-flow drag and the payload mass, where the structure has them."""
        return int(self.crossflow is not None) + int(self.payload_position is not None)

    @property
    def n_hydro(self) -> int:
        """Number of hydrodynamic parameters."""
        return sum(self.sizes) + self.n_extra

    @property
    def n_params(self) -> int:
        """Number of parameters: the ten of ``pi`` and the hydrodynamic ones."""
        return 10 + self.n_hydro

    @property
    def needs_eta(self) -> bool:
        """True when the restoring forces need the pose ``eta``."""
        return self.restoring != "none" or self.payload_position is not None

    def names(self) -> tuple[str, ...]:
        """All parameter names: ``pi``, then ``M_Aij``, ``Dij``, ``Dq_i``, restoring (1-based)."""
        out = list(PI_NAMES)
        out += [f"M_A{i + 1}{j + 1}" for i, j in self.added_mass_entries()]
        out += [f"D{i + 1}{j + 1}" for i, j in self.damping_entries()]
        out += [f"Dq{i + 1}" for i in range(6)] if self.quadratic_damping else []
        if self.restoring == "submerged":
            out += ["W-B", "Wx_g-Bx_b", "Wy_g-By_b", "Wz_g-Bz_b"]
        elif self.restoring == "surface":
            out += [f"G{i + 1}{j + 1}" for i, j in SURFACE_ENTRIES]
        out += ["C_d"] if self.crossflow is not None else []
        out += ["m_payload"] if self.payload_position is not None else []
        return tuple(out)

    def added_mass_entries(self) -> tuple[tuple[int, int], ...]:
        """``(i, j)`` (0-based) of the added-mass parameters, in their order in ``theta``."""
        return {"none": (), "diagonal": tuple((i, i) for i in range(6)), "symmetric": _SYM_IJ}[
            self.added_mass
        ]

    def damping_entries(self) -> tuple[tuple[int, int], ...]:
        """``(i, j)`` (0-based) of the linear-damping parameters, in their order in ``theta``."""
        return {"none": (), "diagonal": tuple((i, i) for i in range(6)), "full": _FULL_IJ}[
            self.linear_damping
        ]

    @classmethod
    def of_craft(cls, craft: MarineCraft) -> Structure:
        """The smallest structure that holds ``craft``'s hydrodynamic terms exactly.

        A ``ValueError`` names a term it cannot hold (not linear in a parameter here).
        """
        beyond = {
            "hull_lift_drag": craft.lift_drag is not None,
            "damping.fade_surge_rate": craft.damping_fade is not None,
            "damping.surge_blend": craft.surge_blend is not None,
            "added_mass.coriolis_zero": bool(craft.c_a_zero),
            "coefficients": craft.coefficients is not None,
            "added_mass.fluid_memory": craft.fluid_memory is not None,
        }
        for name, present in beyond.items():
            if present:
                raise ValueError(f"{name}: the regressor does not model this term")

        def kind(A: np.ndarray, full: str) -> str:
            if not np.any(A):
                return "none"
            return "diagonal" if not np.any(A - np.diag(np.diag(A))) else full

        rs = craft.restoring
        restoring = {Submerged: "submerged", Surface: "surface"}.get(type(rs), "none")
        payload = rs.payload if isinstance(rs, Surface) else None
        return cls(
            added_mass=kind(craft.M_A, "symmetric"),
            linear_damping=kind(craft.D, "full"),
            quadratic_damping=bool(np.any(craft.d_quad)),
            restoring=restoring,
            crossflow=craft.crossflow,
            payload_position=None if payload is None else tuple(float(x) for x in payload[1]),  # type: ignore[arg-type]
            coriolis=craft.coriolis,
            payload_g=rs.g if isinstance(rs, Surface) else GRAVITY,
        )


def matrix_from_entries(
    b: Backend, ij: tuple[tuple[int, int], ...], vals: Expr, symmetric: bool
) -> Expr:
    """The 6x6 matrix with ``vals[k]`` at ``ij[k]`` (and its mirror when ``symmetric``), else 0."""
    rows: list[list[Expr]] = [[0] * 6 for _ in range(6)]
    for k, (i, j) in enumerate(ij):
        rows[i][j] = vals[k]
        if symmetric:
            rows[j][i] = vals[k]
    return b.matrix(rows)


def hydro_forces(st: Structure, theta_h: Expr, nu: Expr, nu_dot: Expr, eta: Expr | None) -> Expr:
    """``M_A nu_dot + C_A(nu) nu + D nu + diag(Dq |nu|) nu + g(eta)``, linear in ``theta_h``.

    ``eta = [x, y, z, phi, theta, psi]`` (m, rad, zyx Euler) is needed for restoring forces only.
    """
    b = backend_for(theta_h, nu, nu_dot, eta if eta is not None else 0)
    nu, nu_dot = b.as_vector(nu, 6), b.as_vector(nu_dot, 6)
    nA, nD, nq, ng = st.sizes
    th = b.as_vector(theta_h, st.n_hydro) if st.n_hydro else None
    out = b.vector([0] * 6)
    k = 0
    if nA:
        M_A = matrix_from_entries(b, st.added_mass_entries(), b.segment(th, k, k + nA), True)
        out = out + M_A @ nu_dot
        if st.coriolis:
            out = out + C_A(M_A, nu) @ nu
        k += nA
    if nD or nq:
        D = (
            matrix_from_entries(b, st.damping_entries(), b.segment(th, k, k + nD), False)
            if nD
            else b.zeros(6, 6)
        )
        dq = b.segment(th, k + nD, k + nD + nq) if nq else b.vector([0] * 6)
        out = out + damping(D, dq, nu)
        k += nD + nq
    if ng:
        if eta is None:
            raise ValueError("eta: the restoring forces need [x, y, z, phi, theta, psi]")
        e = b.as_vector(eta, 6)
        g_th = b.segment(th, k, k + ng)
        if st.restoring == "submerged":
            out = out + g_submerged_moments(g_th[0], b.segment(g_th, 1, 4), Rzyx(e[3], e[4], e[5]))
        else:
            out = out + matrix_from_entries(b, SURFACE_ENTRIES, g_th, True) @ e
        k += ng
    if st.crossflow is not None:  # a force on the right-hand side: minus here
        assert th is not None
        out = out - th[k] * replace(st.crossflow, cd=1.0).force(b, nu)
        k += 1
    if st.payload_position is not None:
        if eta is None:
            raise ValueError("eta: the payload's weight needs [x, y, z, phi, theta, psi]")
        e = b.as_vector(eta, 6)
        R = Rzyx(e[3], e[4], e[5])
        assert th is not None
        out = out - th[k] * payload_weight(b, np.asarray(st.payload_position), R, st.payload_g)
    return out


def regressor_full(st: Structure, nu: Expr, nu_dot: Expr, eta: Expr | None = None) -> Expr:
    """``Y_full`` (6 x ``st.n_params``): ``Y_full theta = tau`` of the model with structure ``st``.

    ``theta = [pi; theta_h]`` in the order of :meth:`Structure.names`.
    """
    b = backend_for(nu, nu_dot, eta if eta is not None else 0)

    def f(th: Expr) -> Expr:
        bb = backend_for(th, nu)
        tv = bb.as_vector(th, st.n_params)
        # without Coriolis terms the rigid body is M_RB nu_dot: tau_RB at nu = 0
        rigid = tau_RB_pi(bb.segment(tv, 0, 10), nu if st.coriolis else bb.vector([0] * 6), nu_dot)
        if not st.n_hydro:
            return rigid
        return rigid + hydro_forces(st, bb.segment(tv, 10, st.n_params), nu, nu_dot, eta)

    return linear_jacobian(f, st.n_params, b)


def theta_from_craft(craft: MarineCraft, st: Structure) -> np.ndarray:
    """The parameters of ``craft`` in structure ``st`` (``ValueError`` if it cannot hold them)."""
    body = craft.body
    out = list(np.asarray(pi_from_body(body.m, body.r_bg, body.I_g), dtype=float))
    A_ij, D_ij = st.added_mass_entries(), st.damping_entries()
    for name, M, ij, sym in (
        ("added_mass", craft.M_A, A_ij, True),
        ("damping", craft.D, D_ij, False),
    ):
        keep = np.zeros((6, 6), dtype=bool)
        for i, j in ij:
            keep[i, j] = True
            if sym:
                keep[j, i] = True
        if np.any(M[~keep]):
            raise ValueError(f"{name}: the vessel has entries the structure does not carry")
        out += [float(M[i, j]) for i, j in ij]
    if st.quadratic_damping:
        out += [float(x) for x in craft.d_quad]
    elif np.any(craft.d_quad):
        raise ValueError("damping.quadratic_diagonal: the structure carries no quadratic damping")
    rs = craft.restoring
    if st.restoring == "submerged" and isinstance(rs, Submerged):
        W, B = rs.weight, rs.buoyancy
        out += [W - B, *(W * np.asarray(body.r_bg, dtype=float) - B * rs.r_bb)]
    elif st.restoring == "surface" and isinstance(rs, Surface):
        out += [float(rs.G[i, j]) for i, j in SURFACE_ENTRIES]
    elif st.restoring != "none" or rs is not None:
        raise ValueError(f"restoring: the vessel's and the structure's ({st.restoring}) differ")
    if (st.crossflow is None) != (craft.crossflow is None):
        raise ValueError("crossflow_drag: the vessel's and the structure's differ")
    if craft.crossflow is not None:
        out.append(craft.crossflow.cd)
    payload = rs.payload if isinstance(rs, Surface) else None
    if (st.payload_position is None) != (payload is None):
        raise ValueError("restoring.payload_mass: the vessel's and the structure's differ")
    if payload is not None:
        out.append(payload[0])
    return np.array(out)


def craft_from_theta(
    st: Structure, theta: np.ndarray, prior: MarineCraft | None = None, *, triangle: bool = True
) -> MarineCraft:
    """The marine craft of the parameters ``theta``.

    The marine craft of ``theta``; the current and, for submerged restoring, the split of
    ``W - B`` into weight and buoyancy come from ``prior`` (``W = m g`` without one).
    """
    theta = np.asarray(theta, dtype=float)
    body = body_from_pi(theta[:10], triangle=triangle)
    nA, nD, nq, _ = st.sizes
    k = 10
    M_A = np.asarray(
        matrix_from_entries(NUMPY, st.added_mass_entries(), theta[k : k + nA], True), dtype=float
    )
    k += nA
    D = np.asarray(
        matrix_from_entries(NUMPY, st.damping_entries(), theta[k : k + nD], False), dtype=float
    )
    k += nD
    d_quad = theta[k : k + nq] if nq else np.zeros(6)
    k += nq
    restoring: Submerged | Surface | None = None
    if st.restoring == "submerged":
        W = body.m * GRAVITY
        if prior is not None and isinstance(prior.restoring, Submerged):
            W = prior.restoring.weight * body.m / prior.body.m
        B = W - theta[k]
        r_bb = (W * np.asarray(body.r_bg, dtype=float) - theta[k + 1 : k + 4]) / B
        restoring = Submerged(float(W), float(B), r_bb)
    kg = k  # the restoring parameters
    k += st.sizes[3]
    crossflow = None
    if st.crossflow is not None:
        crossflow = replace(st.crossflow, cd=float(theta[k]))
        k += 1
    if st.restoring == "surface":
        G = matrix_from_entries(NUMPY, SURFACE_ENTRIES, theta[kg : kg + 6], True)
        payload = None
        if st.payload_position is not None:
            payload = (float(theta[k]), np.asarray(st.payload_position, dtype=float))
        restoring = Surface(np.asarray(G, dtype=float), payload, st.payload_g)
    v_c = prior.v_c_ned if prior is not None else np.zeros(3)
    return MarineCraft(
        body=body, M_A=M_A, D=D, d_quad=np.asarray(d_quad, dtype=float), restoring=restoring,
        v_c_ned=v_c, crossflow=crossflow, coriolis=st.coriolis,
        current_form=prior.current_form if prior is not None else "exact",
        kinematics=prior.kinematics if prior is not None else "exact",
    )  # fmt: skip
