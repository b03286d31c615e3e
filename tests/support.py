"""What several test modules share: the repository's root, the seed's numbers, vessel copies.

The chapter's MATLAB outputs live in :mod:`rbk_sym.verify.seed_data` and are re-exported here.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import numpy as np

from rbk_sym.verify.seed_data import (  # noqa: F401  (re-exported for the tests)
    SEED_CRB_LIN,
    SEED_CRB_M2C,
    SEED_CRB_RBODY,
    SEED_MRB,
    SEED_NU,
)

#: The repository's root (the folder of ``pyproject.toml``).
ROOT = Path(__file__).resolve().parent.parent
#: MSS's values, stored by ``tests/fixtures/mss/make_fixtures.sh``.
MSS_FIXTURES = ROOT / "tests" / "fixtures" / "mss"


def with_current(name: str, V: float, beta: float, path: Path) -> Path:
    """A copy of shipped vessel ``name`` at ``path`` with the current ``V`` (m/s) going ``beta``."""
    text = resources.files("rbk_sym").joinpath("vessels", f"{name}.toml").read_text()
    zero = "velocity_ned = [0.0, 0.0, 0.0]"
    assert text.count(zero) == 1, name
    vc = f"velocity_ned = [{float(V * np.cos(beta))!r}, {float(V * np.sin(beta))!r}, 0.0]"
    path.write_text(text.replace(zero, vc))
    return path


def readme_section(marker: str) -> str:
    """The README's text between ``<!-- marker -->`` and ``<!-- /marker -->`` (rendered there)."""
    import re

    readme = (ROOT / "README.md").read_text()
    m = re.search(rf"<!-- {marker} -->\n(.*?)\n<!-- /{marker} -->", readme, re.S)
    assert m, f"README.md: no <!-- {marker} --> section"
    return m.group(1)
