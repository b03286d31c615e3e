"""The optimal control problem of the NMPC, validated once and frozen, apart from any solver.

Multiple shooting over ``N`` intervals of ``dt`` with RK4, on a model ``x_dot = f(x, u, theta)``
(``u`` is ``tau`` or the actuators' inputs, ``theta`` the online parameters)::

    min  sum_{k<N} [ y_k' W y_k + l1' s_k ]  +  (x_N - r_N)' P (x_N - r_N)
    y_k = [x_k - r_k;  u_k - u_ref;  u_k - u_{k-1} (with S);  s_k;  e(x_k, u_k)]
    W   = blkdiag(Q, R, S, soft_l2 I, I)
    s.t. x_{k+1} = F(x_k, u_k, theta),  x_0 = measured state,
         u_min <= u_k <= u_max,  |u_k - u_{k-1}| <= du_max dt,  x_min <= x_k <= x_max (k >= 1),
         xs_min - s <= x_k <= xs_max + s,  h_j(x_k, u_k) <= upper_j + s  (k = 1..N-1),  s >= 0

``r_k`` is one reference per stage (``N + 1``, set per solve), ``e`` the user's extra
least-squares residual (``stage_cost``); the slacks ``s`` make the soft state bounds and the
path constraints ``h`` never infeasible (L1 weight ``soft_l1``, L2 weight ``soft_l2``). The
decision vector is ``w = [z_0, v_0, z_1, v_1, ..., z_N]`` with the shooting state ``z = x``,
or ``z = [x; u_prev]`` with rate bounds or an ``S`` weight, and the stage input
``v = [u; s]``. Every interval calls one SX stage function from an MX graph (no inlining): the
structure fatrop and HPIPM detect.

:class:`Ocp` is composed as acados composes its OCP: ``settings`` (:mod:`rbk_sym.mpc.settings`,
with the one table of defaults), ``dims``, ``model``, ``cost``, ``constraints`` and ``nlp``
(:mod:`rbk_sym.mpc.ocp_parts`). Solvers (:mod:`rbk_sym.mpc.solvers`), exports
(:mod:`rbk_sym.mpc.export`) and the C controller (``rbk_sym.codegen.mpc.controller``) read only these.
"""

from __future__ import annotations

from dataclasses import dataclass

from rbk_sym.marine.kinematics import ssa
from rbk_sym.marine.state_space import StateSpace
from rbk_sym.mpc.bounds import OPEN, bound_vectors, closed, weight_matrix
from rbk_sym.mpc.ocp_build import build, rk4_stage
from rbk_sym.mpc.ocp_parts import OcpConstraints, OcpCost, OcpDims, OcpModel, OcpNlp
from rbk_sym.mpc.settings import DEFAULTS, RTI_QPS, SOLVERS, NMPCSettings, PathConstraint

__all__ = [
    "DEFAULTS",
    "OPEN",
    "RTI_QPS",
    "SOLVERS",
    "NMPCSettings",
    "Ocp",
    "OcpConstraints",
    "OcpCost",
    "OcpDims",
    "OcpModel",
    "OcpNlp",
    "PathConstraint",
    "bound_vectors",
    "closed",
    "rk4_stage",
    "weight_matrix",
    "wrap_angle",
]


def wrap_angle(a: float) -> float:
    """The angle in ``[-pi, pi)`` equal to ``a`` modulo ``2 pi`` (rad)."""
    return float(ssa(a))


@dataclass(frozen=True, eq=False)
class Ocp:
    """The problem of :class:`NMPCSettings` on a state-space model, in its solver-ready form.

    Build it with :meth:`build`; its parts are in :mod:`rbk_sym.mpc.ocp_parts`.
    """

    settings: NMPCSettings
    dims: OcpDims
    model: OcpModel
    cost: OcpCost
    constraints: OcpConstraints
    nlp: OcpNlp

    @classmethod
    def build(cls, ss: StateSpace, settings: NMPCSettings | None = None) -> Ocp:
        """Validate ``settings`` against ``ss`` and build the problem (``ValueError`` first)."""
        return cls(**build(ss, settings or NMPCSettings()))
