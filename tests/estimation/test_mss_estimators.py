"""MSS's estimators against MSS run in GNU Octave (tests/fixtures/mss/estimators.mat, made by
tests/fixtures/mss/make_estimator_fixtures.sh): EKF_5states at every step of a 120 s track."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from rbk_sym.estimation.mss import EKF_5states

sio = pytest.importorskip("scipy.io")
FIX = sio.loadmat(str(Path(__file__).parents[1] / "fixtures" / "mss" / "estimators.mat"))
H, Z = float(FIX["h"].ravel()[0]), int(FIX["Z"].ravel()[0])


def _run(p1: np.ndarray, p2: np.ndarray, frame: str, Rd: np.ndarray, **kw: object) -> np.ndarray:
    state, out = None, []
    for a, b in zip(p1, p2, strict=True):
        x_hat, state = EKF_5states(a, b, H, Z, frame, FIX["Qd"], Rd, state=state, **kw)  # type: ignore[arg-type]
        out.append(x_hat)
    return np.array(out).T


def _close(got: np.ndarray, want: np.ndarray) -> None:
    """Each state to 1e-9 of its range over the track (absolute for the small ones)."""
    scale = np.maximum(np.abs(want).max(axis=1, keepdims=True), 1.0)
    assert got.shape == want.shape == (5, 1201)
    np.testing.assert_array_less(np.abs(got - want) / scale, 1e-9)


def test_ekf_5states_ned_equals_mss_at_every_step() -> None:
    _close(_run(FIX["x"].ravel(), FIX["y"].ravel(), "NED", FIX["Rd"]), FIX["x_hat"])


def test_ekf_5states_with_singer_constants_and_an_initial_state_equals_mss() -> None:
    got = _run(FIX["x"].ravel(), FIX["y"].ravel(), "NED", FIX["Rd"], alpha_1=0.02, alpha_2=0.3,
               x_prd_init=FIX["x_prd_init"])  # fmt: skip
    _close(got, FIX["x_hat_init"])


def test_ekf_5states_latitude_longitude_equals_mss_at_every_step() -> None:
    """Latitude and longitude (rad) to 1e-14 rad (1e-9 of the track's 100 m), the rest as NED."""
    got = _run(FIX["mu"].ravel(), FIX["l"].ravel(), "LL", FIX["Rd_LL"])
    want = FIX["x_hat_LL"]
    np.testing.assert_array_less(np.abs(got[:2] - want[:2]), 1e-14)
    _close(
        np.r_[np.zeros((2, want.shape[1])), got[2:]], np.r_[np.zeros((2, want.shape[1])), want[2:]]
    )


def test_the_track_s_speed_and_course_are_estimated() -> None:
    """By hand: the circle's speed is 100 * 0.02 = 2 m/s, its course rate 0.02 rad/s."""
    x_hat = FIX["x_hat"]
    assert abs(np.mean(x_hat[2, 600:]) - 2.0) < 0.2
    assert abs(np.mean(x_hat[4, 600:]) - 0.02) < 0.01


@pytest.mark.parametrize(
    ("kw", "says"),
    [({"frame": "ENU"}, "frame: must be 'NED' or 'LL'"), ({"Z": 0}, "Z: must be a positive"),
     ({"alpha_1": 0.1}, "alpha_1, alpha_2: give both")],
)  # fmt: skip
def test_bad_arguments_are_refused(kw: dict[str, object], says: str) -> None:
    args: dict[str, object] = {"frame": "NED", "Z": 10, **kw}
    with pytest.raises(ValueError, match=says):
        EKF_5states(0.0, 0.0, 0.1, args.pop("Z"), args.pop("frame"), np.eye(2), np.eye(2), **args)  # type: ignore[arg-type]
