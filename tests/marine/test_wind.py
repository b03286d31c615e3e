"""Wind loads against MSS's isherwood72.m and blendermann94.m run in GNU Octave (fixtures).

tests/fixtures/mss/environment.mat: both over relative wind directions 0 to 360 deg in steps
of 5 deg at 20 m/s; blendermann94 for each of its 17 vessel types. The gust spectra (MSS has
none) against their variances derived by hand in closed form (Gamma functions), and their
realizations against the spectra.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from rbk_sym.marine.sea import Wind
from rbk_sym.marine.wind import (
    BLENDERMANN_VESSELS,
    GustSpectrum,
    blendermann94,
    gust_components,
    harris_spectrum,
    isherwood72,
    norsok_spectrum,
)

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


@pytest.mark.parametrize("V10", [2.0, 10.0, 35.0])
def test_harris_spectrum_integrates_to_its_closed_form_variance(V10: float) -> None:
    """sigma^2 = 4 kappa V10^2 int_0^inf (2 + x^2)^(-5/6) dx, x = L f / V10, and that integral
    is 2^(-1/3) sqrt(pi) Gamma(1/3) / (2 Gamma(5/6)) (the Beta function): sigma ~ 0.13 V10."""
    from scipy.integrate import quad
    from scipy.special import gamma

    got = quad(lambda f: harris_spectrum(f, V10), 0, np.inf, limit=500)[0]
    want = (
        4 * 0.0026 * V10**2 * 2 ** (-1 / 3) * math.sqrt(math.pi) * gamma(1 / 3) / (2 * gamma(5 / 6))
    )
    assert got == pytest.approx(want, rel=1e-9)
    assert math.sqrt(want) / V10 == pytest.approx(0.1318, abs=1e-4)


@pytest.mark.parametrize(("U0", "z"), [(10.0, 10.0), (20.0, 30.0), (5.0, 2.0)])
def test_norsok_spectrum_integrates_to_its_closed_form_variance(U0: float, z: float) -> None:
    """With f~ = c f, c = 172 (z/10)^(2/3) (U0/10)^(-3/4): sigma^2 = 320 (U0/10)^2 (z/10)^0.45 / c
    int_0^inf (1 + x^n)^(-5/(3n)) dx, and that integral is Gamma(1 + 1/n) Gamma(a - 1/n) / Gamma(a),
    a = 5/(3n)."""
    from scipy.integrate import quad
    from scipy.special import gamma

    n = 0.468
    a, c = 5 / (3 * n), 172 * (z / 10) ** (2 / 3) * (U0 / 10) ** -0.75
    got = quad(lambda f: norsok_spectrum(f, U0, z), 0, np.inf, limit=500)[0]
    want = (
        320 * (U0 / 10) ** 2 * (z / 10) ** 0.45 / c * gamma(1 + 1 / n) * gamma(a - 1 / n) / gamma(a)
    )
    assert got == pytest.approx(want, rel=1e-8)
    # at f = 0 the spectrum is its numerator: 320 (U0/10)^2 (z/10)^0.45
    assert norsok_spectrum(0.0, U0, z) == pytest.approx(320 * (U0 / 10) ** 2 * (z / 10) ** 0.45)


def _supply_wind(speed: float, gust: tuple[np.ndarray, ...], spectrum: GustSpectrum) -> Wind:
    """Blendermann's vessel 11 with the supply vessel's areas, and gusts of ``spectrum``."""
    f, A, ph = gust
    return Wind(speed=speed, direction=0.0, vessel_no=11, AFw=160.7, ALw=434.8, sH=5.1, sL=1.48,
                Loa=55.0, gust_f=tuple(f), gust_A=tuple(A), gust_phase=tuple(ph), gusts=spectrum)  # fmt: skip


@pytest.mark.slow
@pytest.mark.parametrize("spectrum", ["Harris", "NORSOK"])
def test_gusts_have_the_variance_of_their_spectrum_band(spectrum: GustSpectrum) -> None:
    """sum A^2 / 2 is the band's integral of S (to the bins' midpoint error); a long record of
    the realization has that variance and zero mean; a seed draws the same gusts."""
    from scipy.integrate import quad

    S = (
        (lambda f: harris_spectrum(f, 12.0))
        if spectrum == "Harris"
        else (lambda f: norsok_spectrum(f, 12.0))
    )
    f, A, ph = gust_components(spectrum, 12.0, frequencies=200)
    band = quad(S, 1e-3, 1.0, limit=500)[0]
    assert np.sum(A**2) / 2 == pytest.approx(band, rel=1e-3)
    w = _supply_wind(12.0, (f, A, ph), spectrum)
    t = np.arange(0.0, 200000.0, 0.5)
    g = w.gust(t)
    assert abs(np.mean(g)) < 0.05 * math.sqrt(band)
    assert np.var(g) == pytest.approx(np.sum(A**2) / 2, rel=0.05)
    again = gust_components(spectrum, 12.0, frequencies=200)
    assert all(np.array_equal(x, y) for x, y in zip(again, (f, A, ph), strict=True))
    assert not np.array_equal(gust_components(spectrum, 12.0, frequencies=200, seed=2)[2], ph)


def test_the_model_s_wind_adds_the_gusts_to_the_mean_speed() -> None:
    """Wind.loads in a head wind at rest: X = q CX AFw with q of (V + V_g(t))^2."""
    import casadi as ca

    f, A, ph = gust_components("NORSOK", 15.0, frequencies=50)
    w = _supply_wind(15.0, (f, A, ph), "NORSOK")
    t = ca.SX.sym("t")
    X = ca.Function("X", [t], [w.loads(t, 0.0, 0.0, 0.0)[0]])
    for tk in (0.0, 17.3, 400.0):
        V = 15.0 + float(w.gust(np.array([tk]))[0])
        tau, *_ = blendermann94(0.0, V, 160.7, 434.8, 5.1, 1.48, 55.0, 11)
        assert float(X(tk)) == pytest.approx(float(tau[0]), rel=1e-12)
