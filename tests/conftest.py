"""Shared fixtures, the test markers and the one probe of each tool a marker needs.

Markers (``pytest --markers`` lists them): ``slow`` (left out of the everyday lane,
``pytest -m "not slow"``), ``needs_cc`` (gcc; ``tools=(...)`` names more, e.g. cmake),
``needs_octave`` (GNU Octave with mkoctfile) and ``needs_fmpy`` (FMPy). A missing tool skips
the test, except under ``CI=true``, where it fails: CI never passes with an export untested.
"""

from __future__ import annotations

import importlib.util
import os
import shutil
from collections.abc import Callable

import numpy as np
import pytest

#: Each ``needs_*`` marker: its probe (None when the tools are there, else what is missing)
#: and its line in ``pytest --markers``.
PROBES: dict[str, tuple[Callable[[tuple[str, ...]], str | None], str]] = {}


def _tools(*names: str) -> Callable[[tuple[str, ...]], str | None]:
    def probe(extra: tuple[str, ...]) -> str | None:
        missing = [t for t in (*names, *extra) if shutil.which(t) is None]
        return f"needs {', '.join(missing)} on PATH" if missing else None

    return probe


def _module(name: str) -> Callable[[tuple[str, ...]], str | None]:
    def probe(extra: tuple[str, ...]) -> str | None:
        missing = [m for m in (name, *extra) if importlib.util.find_spec(m) is None]
        return f"needs the Python package {', '.join(missing)}" if missing else None

    return probe


PROBES["needs_cc"] = (_tools("gcc"), "gcc (tools=(...): more programs, e.g. cmake, valgrind)")
PROBES["needs_octave"] = (
    _tools("octave", "mkoctfile"),
    "GNU Octave with mkoctfile (apt-get install octave liboctave-dev)",
)
PROBES["needs_fmpy"] = (_module("fmpy"), "FMPy (modules=(...): more Python packages)")


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line("markers", "slow: takes seconds; left out of the everyday lane")
    for name, (_, doc) in PROBES.items():
        config.addinivalue_line(
            "markers", f"{name}: {doc}; skipped without it, an error under CI=true"
        )


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """The modules with slow tests first, and in each module its slow tests first.

    pytest-xdist hands tests out in this order, so the long ones start early and the workers
    finish together; a module's tests stay together (its fixtures are made once a worker).
    """
    module = {id(it): it.module.__name__ if it.module else "" for it in items}
    slow_modules = {module[id(it)] for it in items if it.get_closest_marker("slow")}
    first = {m: i for i, m in reversed(list(enumerate(module[id(it)] for it in items)))}

    def key(it: pytest.Item) -> tuple[int, int, int]:
        m = module[id(it)]
        return (m not in slow_modules, first[m], it.get_closest_marker("slow") is None)

    items.sort(key=key)


@pytest.hookimpl(tryfirst=True)
def pytest_runtest_setup(item: pytest.Item) -> None:
    for name, (probe, _) in PROBES.items():
        for mark in item.iter_markers(name):
            extra = tuple(mark.kwargs.get("tools", ())) + tuple(mark.kwargs.get("modules", ()))
            missing = probe(extra)
            if missing is None:
                continue
            if os.environ.get("CI") == "true":
                pytest.fail(f"{name}: {missing}, and CI=true forbids skipping it", pytrace=False)
            pytest.skip(f"{name}: {missing}")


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
