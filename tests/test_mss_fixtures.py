"""Shipped vessels against Fossen's MSS toolbox, from values stored by a run of MSS in Octave.

``tests/fixtures/mss/make_fixtures.sh MSS_DIR`` writes the fixtures (GNU Octave runs MSS
unchanged); the tests only read them.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from rbk_sym.io.vessel import load_vessel

FIXTURES = Path(__file__).resolve().parent / "fixtures" / "mss"


def test_the_otters_inertia_is_otter_m_s() -> None:
    """M = M_RB + M_A of CRAFT/USV/models/otter.m (2026, with its payload-inertia correction)."""
    ref = json.loads((FIXTURES / "otter.json").read_text())
    assert ref["mp"] == 25 and ref["rp"] == [0.05, 0, -0.35]
    v = load_vessel("otter")
    M_ref = np.asarray(ref["M"], dtype=float)
    np.testing.assert_allclose(v.model.M(), M_ref, rtol=0, atol=1e-12 * np.abs(M_ref).max())
    # M_RB: otter.m's M less its diagonal added mass (formulas of otter.m, evaluated by hand)
    Ig = v.body.I_g
    M_A = np.diag(
        [5.2815210095763945, 1.5 * 55, 55.0, 0.2 * Ig[0, 0], 0.8 * Ig[1, 1], 1.7 * Ig[2, 2]]
    )
    np.testing.assert_allclose(v.body.M_RB(), M_ref - M_A, rtol=0, atol=1e-12 * np.abs(M_ref).max())
    assert [c.name for c in v.components or ()] == ["hull", "payload"]
    assert abs(v.body.I_g[0, 0] - 10.65103875) < 1e-9  # about the CG of hull and payload
