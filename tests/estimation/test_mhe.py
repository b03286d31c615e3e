"""The moving-horizon estimator (rbk_sym.estimation.mhe) on the Otter with the EKF tests' sensors.

Its window's solution is the minimum of the cost it states (checked against that cost written
out here and differentiated numerically); it tracks as well as the EKF through a GNSS outage,
from a heading wrong by 180 deg too; its bounds hold; bad samples never reach the estimate.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from test_ekf import SENSORS, SS, U, _heading_error, _run, _truth

from rbk_sym.errors import NumericalError
from rbk_sym.estimation.ekf import EKFSettings, ModelEKF
from rbk_sym.estimation.mhe import MHESettings, ModelMHE
from rbk_sym.marine.kinematics import ssa

GYRO = SENSORS[2]


@functools.cache
def _mhe() -> ModelMHE:
    """One window of 10 (its C compiled once a run, when a test first needs it)."""
    return ModelMHE(SS, SENSORS, np.zeros(SS.nx), MHESettings(N=10, dt=0.1))


def _cost(m: ModelMHE, z0: np.ndarray, W: np.ndarray) -> float:
    """The MHE's cost of its docstring at the window's samples, from ``z_0`` and the noises."""
    N = m.settings.N
    zbar, Pbar = m.window.prior
    J = 0.5 * (z0 - zbar) @ np.linalg.solve(Pbar, z0 - zbar)
    h, qd = np.diff(m.window.T), np.diag(m.ekf.Qc)[m.window.noisy]
    z = z0
    for k in range(N + 1):
        for s in SENSORS:
            r = m.window.rows[s.name]
            c = m.window.ycnt[r.start, k]
            if c:
                e = (
                    m.window.ysum[r, k] / c
                    - np.asarray(m.ekf.h[s.name](z, m.window.U[:, k], m.theta)[0]).ravel()
                )
                e = ssa(e) if s.kind == "compass" else e
                J += 0.5 * c * (e @ e) / s.noise_std**2
        if k < N:
            J += 0.5 * np.sum(W[:, k] ** 2 / (qd * h[k]))
            zn = z
            for _ in range(2):  # the window's map: RK4 in substeps of at most dt_max
                zn = np.asarray(m.ekf.step(zn, m.window.U[:, k + 1], m.theta, h[k] / 2)[0]).ravel()
            zn[m.window.noisy] += W[:, k]
            z = zn
    return float(J)


@pytest.mark.slow
def test_the_window_is_the_minimum_of_the_stated_cost() -> None:
    """Gauss-Newton to convergence on a full window (after a shift, so the arrival cost is
    the recursion's): the gradient of the cost written out above, by central differences in
    ``z_0`` and every ``w_k``, vanishes there, and a step in any direction raises the cost."""
    rng = np.random.default_rng(3)
    m = ModelMHE(SS, SENSORS, np.zeros(SS.nx), MHESettings(N=10, dt=0.1, iterations=10))
    t, Z = _truth(1.5, 0.1, rng, m.ekf)
    _run(m, t, Z, np.random.default_rng(5))
    assert m.full
    z0, W = m.window.Z[:, 0].copy(), m.window.W.copy()
    J0 = _cost(m, z0, W)
    g = []
    for i in range(z0.size + W.size):
        d = np.zeros(z0.size + W.size)
        d[i] = 1e-6 * max(1.0, abs(np.r_[z0, W.ravel()][i]))
        up = _cost(m, z0 + d[: z0.size], W + d[z0.size :].reshape(W.shape))
        dn = _cost(m, z0 - d[: z0.size], W - d[z0.size :].reshape(W.shape))
        g.append((up - dn) / (2 * d[i]))
        assert min(up, dn) > J0 - 1e-9 * max(1.0, J0)
    scale = np.r_[np.sqrt(np.diag(np.linalg.inv(m.window.prior[1]))), np.ones(W.size)]
    assert np.abs(np.array(g) / scale).max() < 1e-3, np.abs(g).max()


@pytest.mark.slow
def test_it_tracks_like_the_ekf_through_a_gnss_outage() -> None:
    """60 s, GNSS out from 30 to 60 s (RTI, one QP a step): the position rms within 20 % of
    the EKF's on the same samples, under 3 m all through the outage; the bias found."""
    rng = np.random.default_rng(3)
    ekf = ModelEKF(SS, SENSORS, np.zeros(SS.nx))
    t, Z = _truth(60.0, 0.1, rng, ekf)
    mhe = ModelMHE(SS, SENSORS, np.zeros(SS.nx), MHESettings(N=20, dt=0.1))
    Xe = _run(ekf, t, Z, np.random.default_rng(5))
    Xm = _run(mhe, t, Z, np.random.default_rng(5))
    de, dm = (np.hypot(*(X - Z)[:, :2].T) for X in (Xe, Xm))
    assert np.sqrt(np.mean(dm**2)) < 1.2 * np.sqrt(np.mean(de**2)), (dm.mean(), de.mean())
    assert dm[(t >= 30) & (t < 60)].max() < 3.0
    assert np.abs((Xm - Z)[-1, SS.nx :]).max() < 3e-3
    s_m, s_e = mhe.std, ekf.std  # the window's covariance: as the EKF's, within a factor 2
    assert np.all(s_m[:3] < 2 * s_e[:3]) and np.all(s_m[:3] > s_e[:3] / 2), (s_m, s_e)


def test_from_a_heading_wrong_by_180_deg_it_converges() -> None:
    rng = np.random.default_rng(7)
    s = MHESettings(N=20, dt=0.05, ekf=EKFSettings(p0={"psi": math.pi, "x": 5, "y": 5}))
    mhe = ModelMHE(SS, SENSORS, np.zeros(SS.nx), s)
    t, Z = _truth(30.0, 0.05, rng, mhe.ekf)
    x0 = Z[0, : SS.nx].copy()
    x0[SS.state_names.index("psi")] += math.pi
    mhe.reset(x0)
    E = _run(mhe, t, Z, rng) - Z
    assert _heading_error(E)[t >= 10].max() < 2.0
    assert np.hypot(E[:, 0], E[:, 1])[t >= 20].max() < 1.0


@pytest.mark.slow
def test_the_bounds_hold() -> None:
    """The yaw gyro's bias bounded to +-4e-3 rad/s while the truth's is larger: every
    estimate within the bound; unbounded, the estimate goes past it."""
    rng = np.random.default_rng(1)
    ekf = ModelEKF(SS, SENSORS, np.zeros(SS.nx))
    t, Z = _truth(20.0, 0.1, rng, ekf)
    Z[:, SS.nx + 2] = 0.01  # the yaw rate's bias
    i = SS.nx + 2
    out = {}
    for bounded in (False, True):
        b = {"gyro_br": (-4e-3, 4e-3)} if bounded else {}
        m = ModelMHE(SS, SENSORS, np.zeros(SS.nx), MHESettings(N=10, dt=0.1, bounds=b))
        out[bounded] = _run(m, t, Z, np.random.default_rng(2))[:, i]
    full = t > 1.05  # the window is the EKF's before
    assert np.abs(out[True][full]).max() <= 4e-3 + 1e-8
    assert out[False][-1] > 6e-3


@pytest.mark.parametrize(
    ("kw", "says"),
    [({"N": 1}, "N: the window needs at least 2"), ({"dt": 0.0}, "dt: must be a positive"),
     ({"bounds": {"speed": (0.0, 1.0)}}, "bounds.speed: not a state"),
     ({"bounds": {"u": (1.0, 1.0)}}, r"bounds.u: lower < upper")],
)  # fmt: skip
def test_bad_settings_name_the_field(kw: dict, says: str) -> None:  # type: ignore[type-arg]
    with pytest.raises(ValueError, match=says):
        ModelMHE(SS, SENSORS, np.zeros(SS.nx), MHESettings(**kw))


bad = st.sampled_from([math.nan, math.inf, -math.inf, 1e308])


@pytest.mark.slow
@settings(max_examples=30, deadline=None)
@given(st.lists(st.tuples(st.sampled_from(["gnss", "compass", "gyro"]), st.integers(0, 2), bad),
                min_size=1, max_size=30),
       st.lists(st.floats(0.0, 2.0), min_size=1, max_size=30))  # fmt: skip
def test_bad_and_missing_samples_never_reach_the_estimate(
    spoil: list[tuple[str, int, float]], gaps: list[float]
) -> None:
    """NaN, inf and entries beyond the sensor's physical range (1e308) are rejected and
    counted; the estimate and its std stay finite (or a finite sample stops the run with
    NumericalError, never a non-finite estimate); gaps of any length (nodes without samples)
    keep the estimate finite."""
    mhe = _mhe()
    mhe.reset(np.zeros(SS.nx))
    t, rejected = 0.0, 0
    try:
        for (name, j, v), gap in zip(spoil, gaps * (len(spoil) // len(gaps) + 1), strict=False):
            t += gap
            mhe.predict(t, U)
            s = next(x for x in SENSORS if x.name == name)
            y = np.zeros(s.size)
            y[min(j, s.size - 1)] = v
            usable = math.isfinite(v) and abs(v) <= s.range  # 1e308: beyond any sensor's range
            rejected += not usable
            assert mhe.update(name, y) == usable
            assert np.all(np.isfinite(mhe.x)) and np.all(np.isfinite(mhe.std))
    except NumericalError:
        assert any(math.isfinite(v) for _, _, v in spoil)
        return
    assert sum(mhe.rejected.values()) == rejected
