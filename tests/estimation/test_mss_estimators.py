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


INS = Path(__file__).parents[1] / "fixtures" / "mss" / "ins_mekf.mat"


@pytest.mark.parametrize("case", ["a", "b", "c"])
def test_ins_mekf_equals_mss_at_every_step(case: str) -> None:
    """Position and magnetometer aiding (a); with velocity and gravity aiding (b); with the
    sea-level pseudo-measurement's 17th state (c): x_ins and P's diagonal after each of
    2001 calls (aided every 50th) to 1e-9 of each entry's range."""
    from rbk_sym.estimation.mss import INSNoise, ins_mekf

    F = sio.loadmat(str(INS))
    h, mu, Z = float(F["h"].ravel()[0]), float(F["mu"].ravel()[0]), int(F["Z"].ravel()[0])
    Qd = F["Qd"]
    ps = case == "c"
    if ps:
        Qd = np.block([[Qd, np.zeros((12, 1))], [np.zeros((1, 12)), 0.01 * np.ones((1, 1))]])
    Rd = INSNoise(position=0.25 * np.eye(3), velocity=0.0025 * np.eye(3), magnetometer=1e-4 * np.eye(3), gravityRefVector=1e-3 * np.eye(3), pseduoMeasSeaLevel=1e-2,
                  applicationFlag=case == "b", pseudoFlag=ps)  # fmt: skip
    x = np.r_[0, 0, 0, 2, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, *([0] if ps else [])].astype(float)
    P = np.eye(16 if ps else 15)
    imu, yp, yv, m_ref = F["imu"], F["y_pos"], F["y_vel"], F["m_ref"].ravel()
    X, Pd = [], []
    for k in range(imu.shape[1]):
        aid = {} if k % Z else {"y_pos": yp[:, k], **({"y_vel": yv[:, k]} if case == "b" else {})}
        x, P = ins_mekf(x, P, mu, h, Qd, Rd, imu[:, k], m_ref, **aid)
        X.append(x)
        Pd.append(np.diag(P))
    for got, want in ((np.array(X).T, F[f"x_{case}"]), (np.array(Pd).T, F[f"Pd_{case}"])):
        scale = np.maximum(np.abs(want).max(axis=1, keepdims=True), 1e-12)
        np.testing.assert_array_less(np.abs(got - want) / scale, 1e-9)
    np.testing.assert_allclose(P, F[f"P_{case}"], rtol=1e-9, atol=1e-12)
    # it navigates: the position within a few metres of the GNSS fixes at the end
    assert np.linalg.norm(X[-1][:2] - yp[:2, -1]) < 3.0
