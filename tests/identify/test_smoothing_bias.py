"""The smoothing bias of the differentiated motion: reported, warned of, and kept small by default.

On every shipped vessel the tool identifies (not the NPS AUV II's derivative model, nor the
REMUS 100's hull lift: refused in one line), from a noise-free excitation log, so every error
of the fit is the window's.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from rbk_sym.identify.estimate import identify
from rbk_sym.identify.excitation import excitation_log
from rbk_sym.identify.smoothing import derivative_gain, savitzky_golay
from rbk_sym.identify.smoothing_bias import TARGET, smoothing_bias
from rbk_sym.io.vessel import SHIPPED_VESSELS, load_vessel

#: What the default window must keep the actual inertia error below, and when a report warns.
WARN = 0.02
#: The report is an estimate from the spectrum, per DOF: the fit's move is within this factor
#: of it (the supply vessel's is 4 times its estimate, the Otter's a sixth of it)
FACTOR = 5.0
#: The regressor holds no term for these vessels' force models: identify refuses them.
REFUSED = {"npsauv": "coefficients", "remus100": "hull_lift_drag", "osv": "damping.surge_blend"}
IDENTIFIED = [v for v in SHIPPED_VESSELS if v not in REFUSED]


def _fit(name: str, log, **options):  # type: ignore[no-untyped-def]
    v = load_vessel(name)
    constraint = "triangle" if v.triangle else "positive"  # as the command line decides
    return identify(log, "rigid", v.model, constraint=constraint, **options)


def _errors(a, b) -> float:  # type: ignore[no-untyped-def]
    """Largest relative difference of m and the principal moments of I_g between two fits."""
    x, y = a.craft.body, b.craft.body
    I0, I1 = np.diag(np.asarray(y.I_g, float)), np.diag(np.asarray(x.I_g, float))
    return float(max(abs(x.m / y.m - 1), *np.abs(I1 / I0 - 1)))


@pytest.fixture(scope="module")
def logs():  # type: ignore[no-untyped-def]
    """Per vessel: the log, and the fit from its exact nu_dot (what a window can at best give;
    a model the rigid regressor does not match, as the supply vessel's without C_RB, is off
    by the same there)."""
    out = {}
    for v in IDENTIFIED:
        log = excitation_log(load_vessel(v).model, 120.0, 0.05, with_accel=True)
        out[v] = (replace(log, nu_dot=None), _fit(v, log))
    return out


def test_the_derivative_gain_is_the_filters_response() -> None:
    """``G(w)`` against the filter applied to sines (inside the log, on a uniform grid)."""
    t = np.arange(400) * 0.05
    for w in (0.5, 2.0, 6.0):
        _, d = savitzky_golay(t, np.sin(w * t), 5)
        got = d[50:350] / (w * np.cos(w * t[50:350]))
        np.testing.assert_allclose(got, derivative_gain(np.array([w * 0.05]), 5)[0], rtol=1e-9)


@pytest.mark.slow
@pytest.mark.parametrize("name", IDENTIFIED)
def test_the_default_window_keeps_the_inertia_and_the_report_bounds_it(name: str, logs) -> None:  # type: ignore[no-untyped-def]  # fmt: skip
    log, exact = logs[name]
    est = _fit(name, log)
    err, report = _errors(est, exact), max(est.smoothing_bias)
    assert err <= FACTOR * max(report, TARGET) + 0.005, (name, est.half_width, err, report)
    if report <= TARGET:  # the window it chose keeps the motion
        assert err < WARN, (name, est.half_width, err)


@pytest.mark.slow
@pytest.mark.parametrize("name", IDENTIFIED)
def test_a_wide_window_that_biases_the_fit_is_reported(name: str, logs) -> None:  # type: ignore[no-untyped-def]  # fmt: skip
    log, exact = logs[name]
    est = _fit(name, log, half_width=12)
    err, report = _errors(est, exact), max(est.smoothing_bias)
    if err > WARN:  # the fit is off: the report says so, over the warning's threshold
        assert report > WARN, (name, err, report)
    assert err <= FACTOR * report + 0.005, (name, err, report)


@pytest.mark.parametrize(("name", "section"), REFUSED.items())
def test_vessels_the_regressor_cannot_hold_are_refused(name: str, section: str) -> None:
    model = load_vessel(name).model
    log = excitation_log(model, 10.0, 0.05, amplitude=0.05)
    with pytest.raises(ValueError, match=f"{section}: the regressor does not model this term"):
        identify(log, "rigid", model)


def test_no_motion_no_bias() -> None:
    t = np.arange(200) * 0.1
    assert np.all(smoothing_bias(t, np.zeros((200, 6)), np.full(6, 1e-3), 5) == 0.0)


@pytest.mark.slow
def test_the_command_reports_and_warns_of_it(
    logs, tmp_path, capsys: pytest.CaptureFixture[str]
) -> None:  # type: ignore[no-untyped-def]
    """The Otter's log through 11 samples: JSON has the figure; the text warns above 2 %."""
    import json

    from rbk_sym.cli import main
    from rbk_sym.io.logs import write_log

    path = tmp_path / "otter.csv"
    write_log(str(path), logs["otter"][0])
    argv = ["identify", "--data", str(path), "--vessel", "otter", "--half-width", "5"]
    assert main([*argv, "--json"]) == 0
    cap = capsys.readouterr()
    d = json.loads(cap.out)
    assert d["half_width"] == 5 and d["smoothing_bias"] > WARN
    assert d["smoothing_bias"] == max(d["smoothing_bias_per_dof"].values())
    assert "window smooths the motion" in cap.err
    assert main(argv[:-2]) == 0  # the default window: narrower, and said in the text
    out = capsys.readouterr().out
    assert "7 samples" in out and "bias of the inertial parameters: smoothing up to" in out
