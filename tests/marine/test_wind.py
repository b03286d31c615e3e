"""Wind loads against MSS's isherwood72.m and blendermann94.m run in GNU Octave (fixtures).

tests/fixtures/mss/environment.mat: both over relative wind directions 0 to 360 deg in steps
of 5 deg at 20 m/s; blendermann94 for each of its 17 vessel types.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from rbk_sym.marine.wind import BLENDERMANN_VESSELS, blendermann94, isherwood72

sio = pytest.importorskip("scipy.io")
FIX = sio.loadmat(str(Path(__file__).parents[1] / "fixtures" / "mss" / "environment.mat"))
GAMMA = FIX["wind_gamma_r"].ravel()
V_R = float(FIX["wind_V_r"].ravel()[0])


def _close(got: np.ndarray, want: np.ndarray) -> None:
    """To 1e-9 relative to each column's range over the directions (zero crossings included)."""
    scale = np.maximum(np.abs(want).max(axis=0), 1e-300)
    np.testing.assert_array_less(np.abs(got - want) / scale, 1e-9)


def test_isherwood72_equals_mss_all_around() -> None:
    args = FIX["wind_isherwood_args"].ravel()
    got = np.array([np.r_[t, cx, cy, cn] for t, cx, cy, cn in
                    (isherwood72(g, V_R, *args) for g in GAMMA)])  # fmt: skip
    _close(got, FIX["wind_isherwood"])


@pytest.mark.parametrize("vessel_no", range(1, len(BLENDERMANN_VESSELS) + 1))
def test_blendermann94_equals_mss_all_around(vessel_no: int) -> None:
    args = FIX["wind_blendermann_args"].ravel()
    got = np.array([np.r_[t, cx, cy, ck, cn] for t, cx, cy, ck, cn in
                    (blendermann94(g, V_R, *args, vessel_no) for g in GAMMA)])  # fmt: skip
    _close(got, FIX["wind_blendermann"][vessel_no - 1])
    tau, *_ = blendermann94(GAMMA, V_R, *args, vessel_no)  # an array of angles at once
    np.testing.assert_allclose(tau.T, got[:, :3], rtol=1e-15, atol=0)


def test_head_wind_pushes_aft_and_beam_wind_pushes_sideways() -> None:
    """By hand, Blendermann: at gamma_r = 0, X = -0.5 rho V^2 AFw CD_l_AF(0), Y = N = 0."""
    tau, CX, CY, *_ = blendermann94(0.0, 10.0, 100.0, 400.0, 5.0, 1.0, 50.0, 11)
    assert tau[0] == pytest.approx(-0.5 * 1.224 * 100 * 100 * 0.55) and CY == 0 and tau[1] == 0
    tau, CX, CY, *_ = blendermann94(math.pi / 2, 10.0, 100.0, 400.0, 5.0, 1.0, 50.0, 11)
    assert abs(CX) < 1e-15 and CY == pytest.approx(0.90) and tau[1] > 0


@pytest.mark.parametrize(
    ("call", "says"),
    [(lambda: isherwood72(0.3, math.nan, 100, 30, 900, 300, 100, 300, 50, 2), "V_r: must be a finite number"),
     (lambda: isherwood72(0.3, 20, -100, 30, 900, 300, 100, 300, 50, 2), "Loa: must be > 0"),
     (lambda: blendermann94(0.3, 20, 160.7, 434.8, 5.1, 1.48, 55.0, 18), "vessel_no: must be an integer from 1 to 17"),
     (lambda: blendermann94(math.inf, 20, 160.7, 434.8, 5.1, 1.48, 55.0, 1), "gamma_r: must be finite")],
)  # fmt: skip
def test_bad_wind_arguments_are_refused(call: object, says: str) -> None:
    with pytest.raises(ValueError, match=re.escape(says)):
        call()  # type: ignore[operator]
