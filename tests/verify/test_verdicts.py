"""No false verdict: every shipped vessel and the edge bodies (CG at the CO, on one axis,
tiny, huge) pass ``verify``."""

from __future__ import annotations

import numpy as np
import pytest

from rbk_sym import RigidBody, load_vessel
from rbk_sym.io.vessel import SHIPPED_VESSELS
from rbk_sym.verify import run_verification


# --- verdicts ----------------------------------------------------------------------------------
def _edge_bodies() -> dict[str, RigidBody]:
    I_g = [[2.0, -0.1, -0.2], [-0.1, 3.0, -0.3], [-0.2, -0.3, 4.0]]
    return {
        "cg_at_co": RigidBody.from_inertia(10.0, [0, 0, 0], I_g),
        "cg_on_x": RigidBody.from_inertia(10.0, [0.5, 0, 0], I_g),
        "cg_on_z": RigidBody.from_inertia(10.0, [0, 0, -0.3], I_g),
        "tiny": RigidBody.from_inertia(1e-3, [1e-3, 0, 2e-3], (np.array(I_g) * 1e-9).tolist()),
        "huge": RigidBody.from_inertia(1e8, [30.0, 1.0, -2.0], (np.array(I_g) * 1e10).tolist()),
    }


@pytest.mark.parametrize("name", SHIPPED_VESSELS)
@pytest.mark.slow
def test_every_shipped_vessel_passes_verify(name: str) -> None:
    rep = run_verification(load_vessel(name), samples=20, timings=False)
    failed = [c.id for c in rep.checks if not c.passed]
    assert rep.passed, failed


@pytest.mark.parametrize("name", list(_edge_bodies()))
@pytest.mark.slow
def test_edge_bodies_pass_verify(name: str) -> None:
    from dataclasses import replace

    body = _edge_bodies()[name]
    vessel = replace(load_vessel(), body=body, name=name)
    rep = run_verification(vessel, samples=20, timings=False)
    assert rep.passed, [c.id for c in rep.checks if not c.passed]
