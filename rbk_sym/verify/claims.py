"""The vocabulary of a verification: claims, checks, the symbols they use, the formulas tested.

A :class:`Check` builds its :class:`Claim` list from a :class:`Ctx` (the symbols of one
backend) and a :class:`Model` (the formulas under test; tests swap in wrong ones).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal

from rbk_sym.backend import Backend, Expr
from rbk_sym.marine.regressor import regressor_full
from rbk_sym.rigid import sname as _s
from rbk_sym.rigid.body import RigidBody
from rbk_sym.rigid.composite import combine
from rbk_sym.rigid.coriolis import (
    C_RB_CG,
    C_RB_block_form,
    C_RB_co,
    C_RB_lagrangian,
    C_RB_rbody,
    coriolis,
)
from rbk_sym.rigid.inertia import I_b, I_b_expanded, I_b_outer
from rbk_sym.rigid.linear import C_RB_lin, L_matrix
from rbk_sym.rigid.mass import M_RB, M_RB_CG, M_RB_property31
from rbk_sym.rigid.regressor import regressor
from rbk_sym.rigid.skew import H, S

__all__ = ["Check", "Claim", "Ctx", "Model", "eq"]


@dataclass(kw_only=True, frozen=True)
class Model:
    """The formulas a verification run checks; defaults are the package's own."""

    S: Callable[..., Expr] = S
    H: Callable[..., Expr] = H
    I_b: Callable[..., Expr] = I_b
    I_b_outer: Callable[..., Expr] = I_b_outer
    I_b_expanded: Callable[..., Expr] = I_b_expanded
    M_RB_CG: Callable[..., Expr] = M_RB_CG
    M_RB: Callable[..., Expr] = M_RB
    M_RB_property31: Callable[..., Expr] = M_RB_property31
    combine: Callable[..., Expr] = combine
    C_RB_CG: Callable[..., Expr] = C_RB_CG
    C_RB_rbody: Callable[..., Expr] = C_RB_rbody
    C_RB_block_form: Callable[..., Expr] = C_RB_block_form
    C_RB_co: Callable[..., Expr] = C_RB_co
    C_RB_lagrangian: Callable[..., Expr] = C_RB_lagrangian
    coriolis: Callable[..., Expr] = coriolis
    L_matrix: Callable[..., Expr] = L_matrix
    C_RB_lin: Callable[..., Expr] = C_RB_lin
    sname_book: dict[str, str] = field(default_factory=lambda: dict(_s.BOOK_SNAME))
    regressor: Callable[..., Expr] = regressor
    regressor_full: Callable[..., Expr] = regressor_full


@dataclass(kw_only=True)
class Ctx:
    """The symbols of one backend that claims are built from.

    Symbols of one backend: a body (``m, r, I_g``), velocities, two free 3-vectors ``a, c``,
    a speed ``U``, a current ``v_c`` (linear, in {b}), a pose ``eta`` and free hydrodynamic
    coefficients ``theta_h`` (:data:`N_THETA_H`).
    """

    b: Backend
    body: RigidBody
    nu: Expr
    nu_dot: Expr
    a: Expr
    c: Expr
    U: Expr
    v_c: Expr
    model: Model
    eta: Expr = None
    theta_h: Expr = None

    @property
    def mri(self) -> tuple[Expr, Expr, Expr]:
        """``(m, r_bg, I_g)`` of the body."""
        return self.body.m, self.body.r_bg, self.body.I_g

    def seg(self, x: Expr, i: int, j: int) -> Expr:
        """Entries ``i:j`` of a column vector."""
        return self.b.segment(x, i, j)


@dataclass
class Claim:
    """One claim of a check, proven by each method.

    ``kind``: ``equal`` (lhs = rhs), ``differ`` (lhs != rhs somewhere; ``rhs`` sets the scale)
    or ``congruent`` (lhs = T^T D T with ``T = extra['T']`` invertible: lhs > 0 iff D > 0).
    """

    label: str
    kind: Literal["equal", "differ", "congruent"]
    lhs: Expr
    rhs: Expr
    extra: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class Check:
    """One identity of the chapter: its id, title, reference, LaTeX statement and claims."""

    id: str
    title: str
    reference: str
    statement: str
    claims: Callable[[Ctx], list[Claim]]
    numeric_only: bool = False


def eq(label: str, lhs: Expr, rhs: Expr) -> Claim:
    """The claim ``lhs = rhs``."""
    return Claim(label, "equal", lhs, rhs)
