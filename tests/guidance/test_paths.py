"""Paths (rbk_sym.guidance.paths) and the LOS guidance object (rbk_sym.guidance.los).

The legs' errors equal MSS's cross-track error on the fixture's 400 s track at every step
with no switch; a 3-D example by hand; the lawn-mower's lanes, spacing, depths and half-circle
turns; bad paths refused naming the field; LOSGuidance is MSS's laws, step for step.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_mss_guidance import DH, RS, WPT, F, H

from rbk_sym import ALOSpsi, ILOSpsi
from rbk_sym.guidance.los import LOSGuidance, LOSSettings
from rbk_sym.guidance.paths import WaypointPath, lawn_mower

PATH = WaypointPath(np.c_[F["wpt_x"], F["wpt_y"]], RS)


def test_the_cross_track_error_is_mss_on_every_leg() -> None:
    """ALOSpsi's ``y_e`` at step i is on the leg active before its switch (k_{i-1})."""
    P, out = F["ALOSpsi_pos"], F["ALOSpsi_out"]
    k_prev = np.r_[1, out[:-1, 3]].astype(int)
    same = k_prev == out[:, 3]
    got = np.array([PATH._on_leg(p, min(k - 1, 3))[1] for p, k in zip(P, k_prev, strict=True)])
    on = same & (k_prev <= 4)  # past the last waypoint MSS continues the last leg 1e10 m on
    assert np.abs(got[on] - out[on, 1]).max() < 1e-9
    e = PATH.errors(P[-1], 3)
    assert e.leg == 3 and e.along > PATH.lengths[-1]  # the last leg continued past its end


def test_errors_in_3d_by_hand() -> None:
    """A leg north and 3 m down over 4 m: pi_v = -atan2(3, 4); a point 1 m to starboard and
    on the leg's line otherwise has cross 1, vertical 0, along its distance."""
    p = WaypointPath(np.array([[0.0, 0.0, 0.0], [4.0, 0.0, 3.0], [4.0, 10.0, 3.0]]), 1.0)
    assert p.angles(0) == pytest.approx((0.0, -math.atan2(3, 4)))
    e = p.errors([2.0, 1.0, 1.5])
    assert (e.along, e.cross, e.vertical, e.leg) == pytest.approx((2.5, 1.0, 0.0, 0))
    e = p.errors([4.0, 0.2, 3.0])  # within R_switch of the end of leg 0: on leg 1
    assert e.leg == 1 and e.progress == pytest.approx(5.0 + 0.2)


def test_the_lawn_mower() -> None:
    P = lawn_mower([10.0, 20.0], 90.0, 100.0, 30.0, 3, depth=5.0, depth_step=2.0)
    assert P.shape == (6, 3)
    np.testing.assert_allclose(P[:2, :2], [[10, 20], [10, 120]], atol=1e-12)  # east first
    np.testing.assert_allclose(P[2:4, :2], [[-20, 120], [-20, 20]], atol=1e-12)  # to starboard
    np.testing.assert_allclose(P[:, 2], [5, 5, 7, 7, 9, 9])
    T = lawn_mower([0.0, 0.0], 0.0, 50.0, 20.0, 2, turn_points=9)
    turn = T[2:11]
    assert T.shape == (13, 2) and np.allclose(np.hypot(turn[:, 0] - 50, turn[:, 1] - 10), 10)
    WaypointPath(T, 2.0)  # a path a law can follow: the turn's chords are over R_switch


@pytest.mark.parametrize(
    ("points", "R", "says"),
    [([[0, 0]], 1.0, "2 or more waypoints"), ([[0, 0], [0, 0], [1, 1]], 0.1, "are the same"),
     ([[0, 0], [3, 4]], 6.0, "shorter than the shortest leg"),
     ([[0, 0], [float("nan"), 1]], 0.1, "finite"), ([[0, 0], [1, 1]], -1.0, "R_switch")],
)  # fmt: skip
def test_bad_paths(points: list, R: float, says: str) -> None:  # type: ignore[type-arg]
    with pytest.raises(ValueError, match=says):
        WaypointPath(np.array(points, dtype=float), R)


@pytest.mark.parametrize("law", ["alos", "ilos"])
def test_LOSGuidance_is_mss_step_for_step(law: str) -> None:
    g = LOSGuidance(PATH, LOSSettings(law=law, Delta_h=DH), H)
    state = None
    for p in F["ALOSpsi_pos"][:600]:
        got = g.step(p[0], p[1])
        if law == "alos":
            psi, ye, _, k, state = ALOSpsi(p[0], p[1], DH, 0.001, H, RS, WPT, state=state)
        else:
            psi, ye, state = ILOSpsi(p[0], p[1], DH, 0.001, H, RS, WPT, state=state)
            k = state.k
        assert (got.psi, got.cross, got.leg) == (psi, ye, k - 1)
    with pytest.raises(ValueError, match="law: must be one of los, ilos, alos"):
        LOSGuidance(PATH, LOSSettings(law="pid"), H)
