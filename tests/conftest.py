"""Shared fixtures; the chapter's MATLAB outputs live in :mod:`rbk_sym.verify.seed_data`."""

from __future__ import annotations

import numpy as np
import pytest

from rbk_sym.verify.seed_data import (  # noqa: F401  (re-exported for the tests)
    SEED_CRB_LIN,
    SEED_CRB_M2C,
    SEED_CRB_RBODY,
    SEED_MRB,
    SEED_NU,
)


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20261213)


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption(
        "--update-goldens",
        action="store_true",
        help="rewrite generated/ from the rendered files instead of failing on a difference",
    )


@pytest.fixture
def update_goldens(request: pytest.FixtureRequest) -> bool:
    return bool(request.config.getoption("--update-goldens"))
