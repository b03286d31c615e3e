"""Shared fixtures; the chapter's MATLAB outputs live in :mod:`rbk_sym.verify.seed_data`."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from rbk_sym.verify.seed_data import (  # noqa: F401  (re-exported for the tests)
    SEED_CRB_LIN,
    SEED_CRB_M2C,
    SEED_CRB_RBODY,
    SEED_MRB,
    SEED_NU,
)


def with_current(name: str, V: float, beta: float, path: Path) -> Path:
    """A copy of shipped vessel ``name`` at ``path`` with the current ``V`` (m/s) going ``beta``."""
    text = resources.files("rbk_sym").joinpath("vessels", f"{name}.toml").read_text()
    zero = "velocity_ned = [0.0, 0.0, 0.0]"
    assert text.count(zero) == 1, name
    vc = f"velocity_ned = [{float(V * np.cos(beta))!r}, {float(V * np.sin(beta))!r}, 0.0]"
    path.write_text(text.replace(zero, vc))
    return path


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
