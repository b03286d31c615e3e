"""Shared fixtures; the chapter's MATLAB outputs live in :mod:`rbk_sym.seed_data`."""

from __future__ import annotations

import numpy as np
import pytest

from rbk_sym.seed_data import (  # noqa: F401  (re-exported for the tests)
    SEED_CRB_LIN,
    SEED_CRB_M2C,
    SEED_CRB_RBODY,
    SEED_MRB,
    SEED_NU,
)


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20261213)
