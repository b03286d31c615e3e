"""Every figure in docs/ is what ``docs/figures.py`` draws today (pixels, small tolerance)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest
from support import ROOT

#: RMS difference (0-255 grey levels) allowed for font rendering across machines.
TOL = 2.0


def _figures_module():  # type: ignore[no-untyped-def]
    spec = importlib.util.spec_from_file_location("figures", ROOT / "docs" / "figures.py")
    assert spec and spec.loader
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_every_png_in_docs_has_a_command() -> None:
    pngs = {p.name for p in (ROOT / "docs").glob("*.png")}
    assert pngs == set(_figures_module().FIGURES)


@pytest.mark.slow
def test_the_committed_figures_are_todays(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    from matplotlib.testing.compare import compare_images

    for path in _figures_module().render(tmp_path):
        diff = compare_images(str(ROOT / "docs" / path.name), str(path), tol=TOL, in_decorator=True)
        assert diff is None, (
            f"docs/{path.name} is stale (rms {diff['rms']:.1f}): python docs/figures.py"
        )
