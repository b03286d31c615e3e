"""The catalogue's rigid-body quantities as CasADi Functions of ``p`` (SX or MX).

Target ``casadi`` of :mod:`rbk_sym.functions`: inputs and outputs named as there (``p``,
``nu``, ``nu_dot``, ``tau``, ``U``); matrix outputs are stored column-major, as CasADi does.
"""

from __future__ import annotations

import casadi as ca

from rbk_sym.functions import Model, select
from rbk_sym.names import SymbolicKind
from rbk_sym.rigid.body import RigidBody

__all__ = ["functions"]


def functions(kind: SymbolicKind = "SX") -> dict[str, ca.Function]:
    """One ``casadi.Function`` per entry of target ``casadi``, all of one symbolic body."""
    body, p = RigidBody.symbolic(kind)
    model = Model(body=body)
    sym = getattr(ca, kind).sym
    out = {}
    for q in select("casadi"):
        s = {a.name: sym(a.name, a.rows, a.cols) for a in q.input_args()}
        ins = [p, *s.values()]
        out[q.name] = ca.Function(
            q.name,
            ins,
            list(q.build(model, s)),
            ["p", *q.inputs],
            [o.name for o in q.output_args()],
        )
    return out
