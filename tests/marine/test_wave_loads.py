"""First-order wave loads and the hydro data against MSS's waveForceRAO.m in GNU Octave.

tests/fixtures/mss/wave_loads.mat (tests/fixtures/mss/make_wave_load_fixtures.sh): MSS's supply
(ShipX), s175 (ShipX) and tanker (WAMIT) in a spread JONSWAP sea (12 directions), at wave
directions 0, 2 pi/3 and pi rad and speeds 0 and 5 m/s: the first case over 600 s at 1 Hz, the
other five over 20 s at 10 Hz (waveForceRAO.m takes about 0.24 s a call in Octave there).
tests/fixtures/mss/wave_loads_600s.mat (make_long_crested_fixtures.sh): the same vessels,
directions and speeds in a long-crested sea, each over 600 s at 10 Hz. The phases are the ones
waveForceRAO.m drew in Octave, passed in.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from rbk_sym.io.hydro import SHIPPED_HYDRO, load_hydro
from rbk_sym.marine.wave_loads import mean_drift, waveForceRAO
from rbk_sym.marine.waves import waveDirectionalSpectrum

sio = pytest.importorskip("scipy.io")
PATH = Path(__file__).parents[1] / "fixtures" / "mss" / "wave_loads.mat"
FIX = sio.loadmat(str(PATH)) if PATH.exists() else {}
CASES = [(v, k) for v in (1, 2, 3) for k in range(1, 7)]


@pytest.mark.skipif(not FIX, reason="wave_loads.mat not generated")
@pytest.mark.parametrize(("v", "k"), CASES, ids=[f"{SHIPPED_HYDRO[v - 1]}-{k}" for v, k in CASES])
def test_first_order_loads_equal_mss(v: int, k: int) -> None:
    _check_case(FIX, v, k, FIX[f"v{v}_c{k}_t"].ravel())


def _check_case(F: dict[str, np.ndarray], v: int, k: int, t: np.ndarray) -> None:
    """waveForceRAO over ``t`` for vessel ``v``, case ``k`` of fixture ``F``: each DOF to 1e-9
    of its range, and the elevation."""
    vessel = load_hydro(SHIPPED_HYDRO[v - 1])
    p, q = f"v{v}_", f"v{v}_c{k}_"
    Omega, mu, Amp, S_M = (F[p + n] for n in ("Omega", "mu", "Amp", "S_M"))
    beta, U = float(F[q + "beta"].ravel()[0]), float(F[q + "U"].ravel()[0])
    want_tau, want_zeta = F[q + "tau"], F[q + "zeta"].ravel()
    state = None
    tau = np.empty((6, t.size))
    zeta = np.empty(t.size)
    for i, ti in enumerate(t):
        tau[:, i], zeta[i], state = waveForceRAO(ti, S_M, Amp, Omega, mu, vessel, U, 0.0, beta,
                                                 Omega.size, state, phases=F[p + "phases"])  # fmt: skip
    scale = np.abs(want_tau).max(axis=1, keepdims=True)
    assert scale.max() > 0
    # a long-crested head or following sea has no sway, roll, yaw: those to 1e-9 of the largest
    scale = np.maximum(scale, 1e-9 * scale.max())
    np.testing.assert_array_less(np.abs(tau - want_tau) / scale, 1e-9)
    np.testing.assert_array_less(np.abs(zeta - want_zeta) / np.abs(want_zeta).max(), 1e-9)


LONG = Path(__file__).parents[1] / "fixtures" / "mss" / "wave_loads_600s.mat"


@pytest.fixture(scope="module")
def long_crested() -> dict[str, np.ndarray]:
    if not LONG.exists():
        pytest.skip("wave_loads_600s.mat not generated")
    return sio.loadmat(str(LONG))


@pytest.mark.slow
@pytest.mark.parametrize(("v", "k"), CASES, ids=[f"{SHIPPED_HYDRO[v - 1]}-{k}" for v, k in CASES])
def test_600_s_at_10_hz_equal_mss(v: int, k: int, long_crested: dict[str, np.ndarray]) -> None:
    """Every DOF to 1e-9 of its range over 6001 samples, and the elevation."""
    t = long_crested["t"].ravel()
    assert t.size == 6001 and t[-1] == 600.0
    _check_case(long_crested, v, k, t)


@pytest.mark.parametrize("name", SHIPPED_HYDRO)
def test_the_shipped_hydro_data_read_back(name: str) -> None:
    h = load_hydro(name)
    assert h.forceRAO.amp.shape[0] == 6 and h.forceRAO.phase is not None
    assert h.headings.size == h.forceRAO.amp.shape[2] and np.all(np.diff(h.headings) > 0)
    assert h.forceRAO.w.size == h.forceRAO.amp.shape[1] and np.all(np.diff(h.forceRAO.w) > 0)
    if name != "barge":  # a panel method's (rbk-sym bem): no mean drift
        assert h.driftfrc is not None and np.all(np.isfinite(h.driftfrc.amp))
    assert 9.7 < h.g < 9.9 and h.main["Lpp"] > 50


def test_mean_drift_is_the_sum_over_the_spectrum() -> None:
    """By hand: one frequency and the table's own heading give A^2 D, with A^2 = 2 S dw."""
    h = load_hydro("supply")
    j, b = 10, 18  # a frequency of the table; heading index 18 is pi (head sea)
    w = h.driftfrc.w[j]
    S, dw = np.array([0.7]), 0.05
    got = mean_drift(h, S, np.array([w]), dw, float(h.headings[b]))
    np.testing.assert_allclose(got, 2 * 0.7 * 0.05 * h.driftfrc.amp[:, j, b, 0], rtol=1e-12)


def test_a_sea_gives_loads_of_the_right_size() -> None:
    """Head seas of Hs = 2.5 m on the supply vessel: the heave load's standard deviation is
    of the order of rho g A_wp (the wave's hydrostatic force) times the elevation's, and the
    elevation's standard deviation is Hs / 4."""
    rng = np.random.default_rng(1)
    h = load_hydro("supply")
    S_M, Omega, Amp, _, _, mu = waveDirectionalSpectrum(
        "JONSWAP", [2.5, 0.7, 3.3], 200, 3.0, rng=rng
    )
    state, zeta, Z = None, [], []
    for t in np.arange(0, 1200, 0.5):
        tau, z, state = waveForceRAO(t, S_M, Amp, Omega, mu, h, 0.0, 0.0, math.pi, 200, state)
        zeta.append(z)
        Z.append(tau[2])
    assert np.std(zeta) == pytest.approx(2.5 / 4, rel=0.15)
    A_wp = h.main["Lpp"] * h.main["B"] * 0.8
    assert 0.1 < np.std(Z) / (1025 * 9.81 * A_wp * np.std(zeta)) < 2.0


def test_the_sea_in_the_model_is_wave_force_rao() -> None:
    """The CasADi loads the integrator sees equal waveForceRAO's at any time, heading, speed."""
    import casadi as ca

    from rbk_sym.marine.sea import Sea

    h = load_hydro("tanker")
    sea = Sea.from_spectrum(h, "Torsethaugen", [3.0, 0.6], 2.0, frequencies=60, directions=5)
    t, psi, U = ca.SX.sym("t"), ca.SX.sym("psi"), ca.SX.sym("U")
    F = ca.Function("F", [t, psi, U], list(sea.loads(t, psi, U)))
    state = None
    for ti, pi, ui in [(0.0, 0.0, 0.0), (17.3, -9.0, 4.0), (3599.9, 13.0, 7.5)]:
        tau, zeta, state = waveForceRAO(ti, None, sea.Amp, sea.Omega, sea.mu, h, ui, pi,
                                        sea.beta_wave, 60, state, phases=sea.phases)  # fmt: skip
        got = F(ti, pi, ui)
        np.testing.assert_allclose(
            np.asarray(got[0]).ravel(), tau, rtol=0, atol=1e-12 * np.abs(tau).max()
        )
        assert abs(float(got[2]) - zeta) < 1e-12
        drift = mean_drift(h, sea.S, sea.Omega, sea.dOmega, sea.beta_wave - pi)
        np.testing.assert_allclose(np.asarray(got[1]).ravel(), drift, rtol=1e-12, atol=1e-9)


DRIFT = Path(__file__).parents[1] / "fixtures" / "mss" / "drift_tables.mat"


@pytest.mark.parametrize("v", [1, 2, 3], ids=list(SHIPPED_HYDRO[:3]))
def test_the_drift_tables_hold_surge_sway_and_yaw_as_mss_does(v: int) -> None:
    """MSS keeps X, Y, N drift in ``driftfrc.amp{1..3}`` (ShipX in 6 cells, WAMIT in 3): the
    shipped tables hold them in X, Y, N, with zero heave, roll and pitch (make_drift_fixtures.sh,
    Octave's read of MSS's own files)."""
    F = sio.loadmat(str(DRIFT))
    h = load_hydro(SHIPPED_HYDRO[v - 1])
    assert h.driftfrc is not None
    for cell, dof in ((1, 0), (2, 1), (3, 5)):
        want = F[f"v{v}_amp{cell}"]
        assert np.abs(want).max() > 0
        np.testing.assert_array_equal(h.driftfrc.amp[dof, :, :, 0], want)
    assert np.all(h.driftfrc.amp[2:5] == 0)


def test_a_beam_sea_gives_the_supply_vessel_yaw_drift_and_no_heave_drift() -> None:
    """A JONSWAP sea of Hs = 4 m from 60 deg: the mean drift has a yaw moment, and no heave."""
    from rbk_sym.marine.waves import waveSpectrum

    h = load_hydro("supply")
    Omega = np.linspace(0.3, 2.0, 100)
    S = np.asarray(waveSpectrum(7, [4.0, 0.7, 3.3], Omega)).ravel()
    tau = mean_drift(h, S, Omega, float(Omega[1] - Omega[0]), math.radians(60))
    assert tau[2] == 0 and tau[3] == 0 and tau[4] == 0
    assert abs(tau[5]) > 1e4 and abs(tau[1]) > 1e3
