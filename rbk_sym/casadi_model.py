"""The catalogue's quantities as CasADi Functions of ``p`` (SX or MX), for derivatives and codegen.

Inputs and outputs are named as in :mod:`rbk_sym.functions` (``p``, ``nu``, ``nu_dot``, ``tau``,
``U``); matrix outputs are stored column-major, as CasADi does.
"""

from __future__ import annotations

import casadi as ca

from rbk_sym.functions import ARGS, QUANTITIES
from rbk_sym.rigid.body import RigidBody

__all__ = ["functions"]


def functions(kind: str = "SX") -> dict[str, ca.Function]:
    """One ``casadi.Function`` per catalogue entry, all built from the same symbolic body."""
    body, p = RigidBody.symbolic(kind)
    sym = getattr(ca, kind).sym
    s = {name: sym(name, a.rows) for name, a in ARGS.items() if name != "p"}
    out = {}
    for q in QUANTITIES:
        ins = [p, *(s[a] for a in q.inputs)]
        out[q.name] = ca.Function(
            q.name, ins, list(q.build(body, s)), ["p", *q.inputs], [o.name for o in q.outputs]
        )
    return out
