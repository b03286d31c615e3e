"""Wave spectra and the directional spectrum against MSS run in GNU Octave (fixtures).

tests/fixtures/mss/environment.mat (tests/fixtures/mss/make_environment_fixtures.sh): every
``waveSpectrum.m`` type at 3 parameter sets and 200 frequencies, and
``waveDirectionalSpectrum.m`` with the uniform draws its ``rand()`` made, replayed here.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from rbk_sym.marine.waves import SPECTRA, torsetSpectrum, waveDirectionalSpectrum, waveSpectrum

sio = pytest.importorskip("scipy.io")
FIX = sio.loadmat(str(Path(__file__).parents[1] / "fixtures" / "mss" / "environment.mat"))
W = FIX["W"].ravel()
SPECTRA_CASES = [
    (int(t), p[~np.isnan(p)], S)
    for t, p, S in zip(
        FIX["spectra_type"].ravel(), FIX["spectra_parameter"], FIX["spectra_S"], strict=True
    )
]
DIRECTIONAL = [
    {"spectrumType": str(FIX["dir_names"][k]).strip(), "Parameters": FIX["dir_parameters"][k],
     "spreadingFlag": bool(FIX["dir_spreading"].ravel()[k]),
     **{key: FIX[f"dir{k + 1}_{key}"] for key in ("draws", "S_M", "Omega", "Amp", "S", "M", "mu")}}
    for k in range(len(FIX["dir_names"]))
]  # fmt: skip


def _col(x: object) -> np.ndarray:
    return np.atleast_1d(np.asarray(x, dtype=float)).ravel()


@pytest.mark.parametrize(("kind", "parameter", "want"), SPECTRA_CASES,
                         ids=[f"{t}:{list(p)}" for t, p, _ in SPECTRA_CASES])  # fmt: skip
def test_every_spectrum_equals_mss(kind: int, parameter: np.ndarray, want: np.ndarray) -> None:
    S = waveSpectrum(kind, parameter, W)
    assert S.shape == (200, 1)
    np.testing.assert_allclose(S.ravel(), want, rtol=1e-12, atol=0)


def test_every_type_is_covered_three_times() -> None:
    assert sorted({t for t, _, _ in SPECTRA_CASES}) == sorted(SPECTRA)
    assert len(SPECTRA_CASES) == 3 * len(SPECTRA)


class _Replay:
    """MATLAB's rand() draws, in the order MSS made them."""

    def __init__(self, draws: list[float]) -> None:
        self.draws = list(draws)

    def random(self) -> float:
        return self.draws.pop(0)


@pytest.mark.parametrize(
    "case", DIRECTIONAL, ids=lambda c: f"{c['spectrumType']}:{c['spreadingFlag']}"
)
def test_the_directional_spectrum_equals_mss(case: dict) -> None:
    p = case["Parameters"][~np.isnan(case["Parameters"])]
    out = waveDirectionalSpectrum(case["spectrumType"], p, 100, 3.0, case["spreadingFlag"], 12,
                                  rng=_Replay(case["draws"].ravel().tolist()))  # fmt: skip
    S_M, Omega, Amp, S, M, mu = out
    np.testing.assert_allclose(Omega.ravel(), _col(case["Omega"]), rtol=1e-14)
    np.testing.assert_allclose(mu.ravel(), _col(case["mu"]), rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(M.ravel(), _col(case["M"]), rtol=1e-12)
    np.testing.assert_allclose(S.ravel(), _col(case["S"]), rtol=1e-12)
    want = np.asarray(case["S_M"], dtype=float).reshape(S_M.shape)
    np.testing.assert_allclose(S_M, want, rtol=1e-12)
    np.testing.assert_allclose(
        Amp, np.asarray(case["Amp"], dtype=float).reshape(Amp.shape), rtol=1e-12
    )
    if case["spreadingFlag"]:  # the spreading integrates to 1 over its directions
        assert np.trapezoid(M.ravel(), mu.ravel()) == pytest.approx(1.0, rel=1e-12)


def test_hs_is_four_sqrt_m0() -> None:
    """By hand: the ITTC form in (Hs, T1) and JONSWAP (Eq. 10.56) keep 4 sqrt(m0) near Hs."""
    w = np.linspace(1e-3, 30, 300_000)
    for S, Hs in (
        (waveSpectrum(4, [2.5, 7.0], w), 2.5),
        (waveSpectrum(7, [4.0, 0.6, 3.3], w), 4.0),
    ):
        m0 = float(np.trapezoid(S.ravel(), w))
        assert 4 * math.sqrt(m0) == pytest.approx(Hs, rel=0.03)


@pytest.mark.parametrize(
    ("call", "says"),
    [(lambda: waveSpectrum(9, [1, 2], [0.5]), "spectrumType: must be one of 1..8"),
     (lambda: waveSpectrum(3, [math.nan, 9], [0.5]), "Parameter: spectrum 3 takes finite [Hs, T0]"),
     (lambda: waveSpectrum(3, [2.5], [0.5]), "Parameter: spectrum 3 takes finite [Hs, T0]"),
     (lambda: waveSpectrum(3, [2.5, 9], [-1.0]), "W: must be finite frequencies >= 0"),
     (lambda: torsetSpectrum(2.0, 0.0, [0.5]), "w0 > 0"),
     (lambda: waveDirectionalSpectrum("JONSWAP", [2.5, 2.0, 3.3], 10, 3.0), "w0 sqrt(Hs) in [0, 1.75]"),
     (lambda: waveDirectionalSpectrum("PM", [2.5, 0.7], 10, 3.0), "spectrumType: must be one of")],
)  # fmt: skip
def test_bad_parameters_are_refused_naming_them(call: object, says: str) -> None:
    with pytest.raises(ValueError, match=re.escape(says)):
        call()  # type: ignore[operator]
