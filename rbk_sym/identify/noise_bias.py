"""The bias that noise on ``nu`` leaves in an estimate, measured by doubling that noise.

With ``nu_dot`` differentiated from a noisy ``nu``, the regressor itself is noisy (errors in
variables) and least squares shrinks the estimate by an amount that grows as the noise
variance; the standard errors do not show it. Adding white noise of the estimated level to
``nu`` doubles that variance, so the fit moves by about the bias already in it (the first step
of SIMEX, Cook and Stefanski 1994).
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np

from rbk_sym.errors import NumericalError
from rbk_sym.identify.estimate import Estimate, identify
from rbk_sym.io.logs import LogData

__all__ = ["MAX_SAMPLES", "noise_bias"]

#: The bias does not depend on the log's length: the check takes at most its first this many
#: samples (the fit and each refit), so a long log costs it a few seconds at most.
MAX_SAMPLES = 50_000
#: Refits, each with its own noise, averaged: the bias is their mean move, the rest is chance
REFITS = 3
#: Standard deviations of a parameter's move within which it may be chance, not bias
SPREAD = 3.0
#: The inertial parameters by kind: kg, kg m, kg m^2
_GROUPS = (slice(0, 1), slice(1, 4), slice(4, 10))


def _scales(theta: np.ndarray) -> tuple[float, float, float]:
    """The size of each kind: kg, kg m and kg m^2.

    ``m``; ``m`` times the largest radius of gyration about the CO (so that a CG at the CO
    does not make ``m r_bg`` tiny); the largest moment of inertia about the CO.
    """
    m, I_max = abs(float(theta[0])), float(np.abs(theta[4:7]).max())
    return m, float(np.sqrt(m * I_max)), I_max


def noise_bias(log: LogData, est: Estimate, seed: int = 0, **options: Any) -> float:
    """Largest relative mean move of the inertial parameters when the noise on ``nu`` is doubled.

    ``options`` are those ``est`` was fitted with (:func:`~rbk_sym.identify.estimate.identify`).
    The mean of :data:`REFITS` refits, each with fresh noise, is compared with ``est``; a
    parameter's move counts beyond :data:`SPREAD` times its standard error plus the scatter of
    that mean (each new noise also moves it at random; unexcited ones do not count), relative
    to the size of its kind (:func:`_scales`). 0 for a logged ``nu_dot``;
    1 when a refit ends at a body that is not physical (the noise alone would undo the fit).
    """
    if log.nu_dot is not None:
        return 0.0
    rng = np.random.default_rng(seed)
    try:
        if len(log.t) > MAX_SAMPLES:
            h = slice(0, MAX_SAMPLES)  # nu_dot is None here
            log = replace(log, t=log.t[h], nu=log.nu[h], tau=log.tau[h],
                          eta=None if log.eta is None else log.eta[h])  # fmt: skip
            est = replace(identify(log, **options), nu_noise=est.nu_noise)
        sigma = np.asarray(est.nu_noise)
        refits = np.array([identify(replace(log, nu=log.nu + rng.normal(size=log.nu.shape) * sigma),
                                    **options).theta[:10] for _ in range(REFITS)])  # fmt: skip
        base = est.theta[:10]
    except NumericalError:
        return 1.0
    se = np.array([np.inf if s is None else s for s in est.std_errors[:10]])
    chance = se + refits.std(axis=0, ddof=1) / np.sqrt(REFITS)  # the mean refit's own scatter
    move = np.maximum(np.abs(refits.mean(axis=0) - base) - SPREAD * chance, 0.0)
    return max(
        float(move[g].max()) / max(s, 1e-300) for g, s in zip(_GROUPS, _scales(base), strict=True)
    )
