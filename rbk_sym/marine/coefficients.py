"""A coefficient (SNAME derivative) model of a torpedo-shaped AUV: the NPS AUV II of MSS.

Healey and Lienard (1993), *Multivariable sliding mode control for autonomous diving and
steering of unmanned underwater vehicles*, IEEE J. Oceanic Eng. 18(3); as MSS
``CRAFT/AUV/models/npsauv.m`` writes it (the form ``"npsauv"``). The hydrodynamic forces are
sums of nondimensional derivatives (``Xvv``, ``Yr``, ``Mqn`` ...) times products of the relative
velocities, scaled by ``r_k = 1/2 rho L^k`` (``k = 2`` for a force of two velocities, one more
per angular rate and for a moment); the Munk moments are in the derivatives, so the model has
no ``C_A(nu_r)``. Added mass: the ``*dot`` derivatives, ``M_A = -r_3 T^-1 [derivatives] T^-1``,
``T^-1 = diag(1, 1, 1, L, L, L)``. The restoring forces are the chapter's.

The rigid body's Coriolis terms: ``rigid_body = "npsauv"`` takes them as npsauv.m writes them
out, which differ from the chapter's ``C_RB(nu_r) nu_r`` in the heave and pitch rows (there
``m (v p - u q ...)`` and ``-(I_z - I_x) p r ...`` where Newton-Euler gives ``m (u q - v p ...)``
and ``(I_z - I_x) p r ...``: the signs of both rows); ``rigid_body = "chapter"`` takes the
chapter's. The shipped ``npsauv`` reproduces npsauv.m, so it takes npsauv.m's.

:meth:`Coefficients.hydrodynamic` gives the forces of the motion (the derivatives and the
cross-flow drag of npsauv.m, 11 sections with an eps-regularized speed), :meth:`control` those
of the rudder, stern planes, bow planes and propeller: inputs ``[delta_r, delta_s, delta_bp,
delta_bs]`` (rad) and the shaft speed ``n`` (rev/s; npsauv.m takes rpm), through the propeller
factor ``epsilon(n, u)``. Relative velocities in {b} (m/s, rad/s); forces in N and N m.
Valid for forward speed (``u`` well above 0: the propeller factor divides by it).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from rbk_sym.backend import Backend, Expr

__all__ = ["FORMS", "INPUTS", "NAMES", "Coefficients", "parse_coefficients"]

FORMS = ("npsauv",)
#: The derivatives of the form, by npsauv.m's names
NAMES = (
    "Xpp", "Xqq", "Xrr", "Xpr", "Xudot", "Xwq", "Xvp", "Xvr", "Xqds", "Xqdb2", "Xrdr", "Xvv",
    "Xww", "Xvdr", "Xwds", "Xwdb2", "Xdsds", "Xdrdr", "Xqdsn", "Xwdsn", "Xdsdsn", "Ypdot",
    "Yrdot", "Ypq", "Yqr", "Yvdot", "Yp", "Yr", "Yvq", "Ywp", "Ywr", "Yv", "Yvw", "Ydr",
    "Zqdot", "Zpp", "Zpr", "Zrr", "Zwdot", "Zq", "Zvp", "Zvr", "Zw", "Zvv", "Zds", "Zdb2",
    "Zqn", "Zwn", "Zdsn", "Kpdot", "Krdot", "Kpq", "Kqr", "Kvdot", "Kp", "Kr", "Kvq", "Kwp",
    "Kwr", "Kv", "Kvw", "Kdb2", "Kpn", "Kprop", "Mqdot", "Mpp", "Mpr", "Mrr", "Mwdot", "Muq",
    "Mvp", "Mvr", "Muw", "Mvv", "Mds", "Mdb2", "Mqn", "Mwn", "Mdsn", "Npdot", "Nrdot", "Npq",
    "Nqr", "Nvdot", "Np", "Nr", "Nvq", "Nwp", "Nwr", "Nv", "Nvw", "Ndr", "Nprop",
)  # fmt: skip
#: The inputs of the form, in order (names as :class:`~rbk_sym.marine.actuators.Actuators`)
INPUTS = ("rudder.delta", "stern_plane.delta", "bow_plane_port.delta",
          "bow_plane_starboard.delta", "propeller.n")  # fmt: skip

_NU = "uvwpqr"
#: npsauv.m's forces of the motion, X to N: groups ``(k, terms)`` scaled by ``r_k``, each term
#: ``name:ab``, the derivative ``name`` times the velocities ``a b`` in the order npsauv.m
#: multiplies them
_MOTION = {
    "X": ((2, "Xvv:vv Xww:ww"), (3, "Xvr:vr Xwq:wq Xvp:vp"), (4, "Xqq:qq Xrr:rr Xpr:pr Xpp:pp")),
    "Y": ((2, "Yv:uv Yvw:vw"), (3, "Yp:up Yr:ur Yvq:vq Ywp:wp Ywr:wr"), (4, "Ypq:pq Yqr:qr")),
    "Z": ((2, "Zw:wu Zvv:vv"), (3, "Zq:uq Zvp:vp Zvr:vr"), (4, "Zpp:pp Zpr:pr Zrr:rr")),
    "K": ((3, "Kv:uv Kvw:vw"), (4, "Kp:up Kr:ur Kvq:vq Kwp:wp Kwr:wr"), (5, "Kpq:pq Kqr:qr")),
    "M": ((3, "Muw:uw Mvv:vv"), (4, "Muq:uq Mvp:vp Mvr:vr"), (5, "Mpp:pp Mpr:pr Mrr:rr")),
    "N": ((3, "Nv:uv Nvw:vw"), (4, "Np:up Nr:ur Nvq:vq Nwp:wp Nwr:wr"), (5, "Npq:pq Nqr:qr")),
}


@dataclass(kw_only=True, frozen=True)
class Coefficients:
    """The derivatives by name (nondimensional), the length ``L`` (m) and the density."""

    length: float
    rho: float
    c: dict[str, float] = field(default_factory=dict)
    #: npsauv.m's cross-flow drag: ``Cdy``, ``Cdz``, mean height and width of the hull (m)
    cdy: float = 0.5
    cdz: float = 0.6
    height: float = 0.53
    width: float = 0.53
    sections: int = 10
    #: Propeller drag ``Cd0`` of npsauv.m's thrust model
    cd0: float = 0.00385
    #: ``"npsauv"``: npsauv.m's rigid-body terms (then no C_RB of the chapter), or ``"chapter"``
    rigid_body: str = "npsauv"
    #: Input limits: the control surfaces' angle (deg) and the shaft speed (rev/s)
    delta_max_deg: float = 20.0
    n_max: float = 25.0

    def _r(self, k: int) -> float:
        return 0.5 * self.rho * self.length**k

    def hydrodynamic(self, b: Backend, nu_r: Expr, M_RB: np.ndarray | None = None) -> Expr:
        """The hull's forces: the derivatives', the cross-flow drag and the resistance (6, N, N m).

        The resistance ``-rho/2 L^2 Cd0 u_r^2`` is the part of npsauv.m's thrust term
        ``rho/2 L^2 u_r^2 Cd0 (|prop| prop - 1)`` that does not depend on the propeller, so a
        model driven by ``tau`` keeps it. With ``rigid_body = "npsauv"``, npsauv.m's rigid-body
        terms too, from ``M_RB``.
        """
        nu = [nu_r[i] for i in range(6)]
        forces = []
        for groups in _MOTION.values():
            total: Expr = 0
            for k, terms in groups:
                group: Expr = 0
                for term in terms.split():
                    name, _, ab = term.partition(":")
                    group = group + self.c[name] * nu[_NU.index(ab[0])] * nu[_NU.index(ab[1])]
                total = total + self._r(k) * group
            forces.append(total)
        out = b.vector(forces) + self._crossflow(b, nu[1], nu[2], nu[4], nu[5])
        out = out + b.vector([-self._r(2) * self.cd0 * nu[0] * nu[0], 0, 0, 0, 0, 0])
        if self.rigid_body == "npsauv":
            assert M_RB is not None
            out = out + _rigid_npsauv(b, nu_r, M_RB)
        return out

    def _crossflow(self, b: Backend, v: Expr, w: Expr, q: Expr, r: Expr) -> Expr:
        """npsauv.m's cross-flow integrals over ``sections + 1`` stations, as it writes them.

        Its pitch moment takes ``w_r + x q`` where the others take ``w_r - x q``.
        """
        L, n = self.length, self.sections
        dx = L / n
        Cy, Cz, Cm, Cn = 0, 0, 0, 0  # the sums over the stations
        for i in range(n + 1):
            x = -L / 2 + i * dx
            a, e = v + x * r, w - x * q
            U_cf = b.norm(a * a + e * e) + 1e-6  # sqrt, with a zero slope at 0
            drag = self.cdy * self.height * a * a + self.cdz * self.width * e * e
            Cy = Cy + dx * drag * a / U_cf
            Cz = Cz + dx * drag * e / U_cf
            Cm = Cm + dx * drag * (w + x * q) / U_cf * x
            Cn = Cn + dx * drag * a / U_cf * x
        k = self.rho / 2
        return b.vector([0, -k * Cy, -k * Cz, 0, -k * Cm, -k * Cn])

    def control(self, b: Backend, uc: Expr, nu: Expr, nu_r: Expr) -> Expr:
        """The control surfaces' and the propeller's forces (6) at the inputs ``uc``.

        With ``hydrodynamic`` they sum to npsauv.m's forces. At zero inputs they are not zero:
        npsauv.m's propeller terms (``eps = -1`` at ``n = 0``, its roll torque ``Kprop``) stay.
        """
        c, L, r2, r3, r4 = self.c, self.length, self._r(2), self._r(3), self._r(4)
        dr, ds, dbp, dbs = uc[0], uc[1], uc[2], uc[3]
        n_p = 2 * np.pi * uc[4]  # rad/s
        u = nu[0]
        ur, vr, wr, p, q, r = (nu_r[i] for i in range(6))
        eps_p = 1e-10
        prop = 0.012 * n_p / (u + eps_p)
        Xprop = self.cd0 * b.fabs(prop) * prop  # its "- Cd0" is the hull's (hydrodynamic)
        Ct = 0.008 * L**2 * b.fabs(prop) * prop / 2
        Ct1 = 0.008 * L**2 / 2
        sgn = lambda x: b.if_positive(x, 1.0, b.if_positive(-x, -1.0, 0.0))  # noqa: E731
        eps = -1 + sgn(n_p) / sgn(u + eps_p) * (b.sqrt(Ct + 1) - 1) / (np.sqrt(Ct1 + 1) - 1 + eps_p)
        X = (
            r3
            * (
                c["Xrdr"] * ur * r * dr
                + (c["Xqds"] * ds + c["Xqdb2"] * dbp + c["Xqdb2"] * dbs) * ur * q
            )
            + r2
            * (
                c["Xvdr"] * ur * vr * dr
                + (c["Xwds"] * ds + c["Xwdb2"] * dbs + c["Xwdb2"] * dbp) * ur * wr
                + (c["Xdsds"] * ds * ds + c["Xdrdr"] * dr * dr) * ur * ur
            )
            + r3 * c["Xqdsn"] * ur * q * ds * eps
            + r2 * (c["Xwdsn"] * ur * wr * ds + c["Xdsdsn"] * ur * ur * ds * ds) * eps
            + r2 * ur * ur * Xprop
        )
        Y = r2 * c["Ydr"] * ur * ur * dr
        Z = (
            r2 * ur * ur * (c["Zds"] * ds + c["Zdb2"] * dbs + c["Zdb2"] * dbp)
            + r3 * c["Zqn"] * ur * q * eps
            + r2 * (c["Zwn"] * ur * wr + c["Zdsn"] * ur * ur * ds) * eps
        )
        K = (
            r4 * c["Kpn"] * ur * p * eps
            + r3 * ur**3 * c["Kprop"]
            + r3 * ur * ur * (c["Kdb2"] * dbp + c["Kdb2"] * dbs)
        )
        M = (
            r4 * c["Mqn"] * ur * q * eps
            + r3 * (c["Mwn"] * wr * ur + c["Mdsn"] * ur * ur * ds) * eps
            + r3 * ur * ur * (c["Mds"] * ds + c["Mdb2"] * dbp + c["Mdb2"] * dbs)
        )
        N = r3 * ur * ur * c["Nprop"] + r3 * ur * ur * c["Ndr"] * dr  # fmt: skip
        return b.vector([X, Y, Z, K, M, N])

    def added_mass(self) -> np.ndarray:
        """``M_A = -r_3 T^-1 [the *dot derivatives] T^-1`` (6x6, symmetric)."""
        c = self.c
        D = -np.array([
            [c["Xudot"], 0, 0, 0, 0, 0], [0, c["Yvdot"], 0, c["Ypdot"], 0, c["Yrdot"]],
            [0, 0, c["Zwdot"], 0, c["Zqdot"], 0], [0, c["Kvdot"], 0, c["Kpdot"], 0, c["Krdot"]],
            [0, 0, c["Mwdot"], 0, c["Mqdot"], 0], [0, c["Nvdot"], 0, c["Npdot"], 0, c["Nrdot"]],
        ])  # fmt: skip
        Ti = np.diag([1, 1, 1, self.length, self.length, self.length])
        return self._r(3) * Ti @ D @ Ti


def parse_coefficients(t: Any) -> Coefficients:
    """``[coefficients]`` of a vessel file (``ValueError`` naming the field)."""
    if not isinstance(t, dict):
        raise ValueError("coefficients: must be a table ([coefficients])")
    if t.get("form") not in FORMS:
        raise ValueError(f"coefficients.form: must be one of {', '.join(FORMS)}")
    named = ("length", "rho", "cdy", "cdz", "height", "width", "cd0", "delta_max_deg", "n_max")
    vals: dict[str, float] = {}
    rigid = t.get("rigid_body", "npsauv")
    if rigid not in ("npsauv", "chapter"):
        raise ValueError(f'coefficients.rigid_body: must be "npsauv" or "chapter" (got {rigid!r})')
    for k, v in t.items():
        if k in ("form", "rigid_body"):
            continue
        if k not in NAMES and k not in named:
            raise ValueError(f"coefficients.{k}: unknown key (a derivative of npsauv.m or one of "
                             f"{', '.join(named)})")  # fmt: skip
        if isinstance(v, bool) or not isinstance(v, int | float) or not np.isfinite(v):
            raise ValueError(f"coefficients.{k}: must be a finite number (got {v!r})")
        vals[k] = float(v)
    missing = [k for k in ("length", "rho", *NAMES) if k not in vals]
    if missing:
        raise ValueError(f"coefficients.{missing[0]}: missing required key")
    for k in ("length", "rho"):
        if not vals[k] > 0:
            raise ValueError(f"coefficients.{k}: must be > 0 (got {vals[k]!r})")
    c = {k: vals[k] for k in NAMES}
    extra: dict[str, Any] = {k: vals[k] for k in named[2:] if k in vals}
    extra["rigid_body"] = rigid
    return Coefficients(length=vals["length"], rho=vals["rho"], c=c, **extra)


def _rigid_npsauv(b: Backend, nu_r: Expr, M_RB: np.ndarray) -> Expr:
    """npsauv.m's rigid-body terms of X_h ... N_h, as it writes them (inertia about the CO)."""
    m = float(M_RB[0, 0])
    xg, yg, zg = M_RB[5, 1] / m, M_RB[3, 2] / m, M_RB[4, 0] / m  # m S(r_bg) below M_11
    I_b = M_RB[3:, 3:]
    Ix, Iy, Iz = I_b[0, 0], I_b[1, 1], I_b[2, 2]
    Ixy, Ixz, Iyz = -I_b[0, 1], -I_b[0, 2], -I_b[1, 2]
    u, v, w, p, q, r = (nu_r[i] for i in range(6))
    return b.vector([
        m * (v * r - w * q) + m * (xg * (q * q + r * r) - yg * p * q - zg * p * r),
        -m * (u * r - w * p + xg * p * q - yg * (p * p + r * r) + zg * q * r),
        m * (v * p - u * q + xg * p * r + yg * q * r - zg * (p * p + q * q)),
        (Iy - Iz) * q * r - Ixy * p * r - (r * r - q * q) * Iyz + Ixz * p * q
        - m * (yg * (v * p - u * q) - zg * (u * r - w * p)),
        -(Iz - Ix) * p * r + Ixy * q * r - Iyz * p * q - (p * p - r * r) * Ixz
        + m * (xg * (v * p - u * q) - zg * (w * q - v * r)),
        (Ix - Iy) * p * q + (p * p - q * q) * Ixy + Iyz * p * r - Ixz * q * r
        - m * (xg * (u * r - w * p) - yg * (w * q - v * r)),
    ])  # fmt: skip
