"""Shared fixtures, the test markers and the one probe of each tool a marker needs.

Markers (``pytest --markers`` lists them): ``slow`` (left out of the everyday lane,
``pytest -m "not slow"``), ``needs_cc`` (gcc; ``tools=(...)`` names more, e.g. cmake),
``needs_octave`` (GNU Octave with mkoctfile) and ``needs_fmpy`` (FMPy). A missing tool skips
the test, except under ``CI=true``, where it fails: CI never passes with an export untested.
"""

from __future__ import annotations

import importlib.util
import json
import os
import shutil
import tempfile
from collections.abc import Callable
from pathlib import Path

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
    _register_durations(config)
    _share_compiled(config)
    config.addinivalue_line("markers", "slow: takes seconds; left out of the everyday lane")
    for name, (_, doc) in PROBES.items():
        config.addinivalue_line(
            "markers", f"{name}: {doc}; skipped without it, an error under CI=true"
        )


def _share_compiled(config: pytest.Config) -> None:
    """One folder of compiled functions for the run (``RBK_SYM_COMPILE_CACHE``), made by the
    controller before its workers start (they inherit it) and removed as the run ends."""
    from rbk_sym.backend.compiled import CACHE_ENV

    if hasattr(config, "workerinput") or CACHE_ENV in os.environ:
        return
    d = tempfile.mkdtemp(prefix="rbk-sym-tests-compiled-")
    os.environ[CACHE_ENV] = d
    config.add_cleanup(
        lambda: (shutil.rmtree(d, ignore_errors=True), os.environ.pop(CACHE_ENV, None))
    )


#: Each test's last measured call time (s, those of 0.5 s or more), by node id: the order the
#: workers take the tests in. ``pytest --store-durations`` writes it again.
DURATIONS = Path(__file__).with_name("durations.json")


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """The modules that take longest first, and in each module its longest tests first.

    pytest-xdist hands tests out in this order, so the long ones start early and the workers
    finish together; a module's tests stay together (its fixtures are made once a worker). The
    times are the last ones measured (:data:`DURATIONS`); a test without one counts as slow
    when it is marked so.
    """
    known = json.loads(DURATIONS.read_text()) if DURATIONS.exists() else {}

    def seconds(it: pytest.Item) -> float:
        return known.get(it.nodeid, 1.0 if it.get_closest_marker("slow") else 0.0)

    module = {id(it): it.module.__name__ if it.module else "" for it in items}
    weight: dict[str, float] = {}
    for it in items:
        weight[module[id(it)]] = weight.get(module[id(it)], 0.0) + seconds(it)
    items.sort(key=lambda it: (-weight[module[id(it)]], module[id(it)], -seconds(it)))


def _register_durations(config: pytest.Config) -> None:
    """Register the recorder of ``--store-durations`` (on the process that gets the reports)."""
    if config.getoption("--store-durations") and not hasattr(config, "workerinput"):
        config.pluginmanager.register(_Durations(), "rbk-durations")


class _Durations:
    """Collects each test's call time and writes :data:`DURATIONS` at the end of the run."""

    def __init__(self) -> None:
        self.seen: dict[str, float] = {}

    def pytest_runtest_logreport(self, report: pytest.TestReport) -> None:
        if report.when == "call" and report.passed:
            self.seen[report.nodeid] = report.duration

    def pytest_sessionfinish(self) -> None:
        """The times of this run over the file's (a run of some tests keeps the others')."""
        old = json.loads(DURATIONS.read_text()) if DURATIONS.exists() else {}
        new = {**old, **{k: round(v, 1) for k, v in self.seen.items()}}
        kept = {k: v for k, v in new.items() if v >= 0.5}
        DURATIONS.write_text(json.dumps(kept, indent=0, sort_keys=True) + "\n")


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
        "--store-durations",
        action="store_true",
        help="write each test's call time to tests/durations.json (the order tests run in)",
    )
    parser.addoption(
        "--update-goldens",
        action="store_true",
        help="rewrite generated/ from the rendered files instead of failing on a difference",
    )


@pytest.fixture
def update_goldens(request: pytest.FixtureRequest) -> bool:
    return bool(request.config.getoption("--update-goldens"))


class Exports:
    """Each shipped vessel's emitted files, made once a test process (a session fixture).

    ``generate(name)``, ``mex(name)`` and ``fmu(name)`` are :func:`generate_files`,
    :func:`mex_files` and :func:`fmu_files` of the vessel ``name`` (``"at_sea"``: the supply
    vessel with :data:`support.AT_SEA`), with prefix ``rbk_v``; treat what they return as
    read-only.
    """

    def __init__(self, tmp: Path) -> None:
        self._tmp = tmp
        self._made: dict[tuple[str, str], dict[str, str]] = {}
        self._vessels: dict[str, object] = {}

    def vessel(self, name: str):  # type: ignore[no-untyped-def]
        """The vessel ``name``, loaded once."""
        from support import supply_at_sea

        from rbk_sym.io.vessel import load_vessel

        if name not in self._vessels:
            path = str(supply_at_sea(self._tmp / "at_sea.toml")) if name == "at_sea" else name
            self._vessels[name] = load_vessel(path)
        return self._vessels[name]

    def _get(self, kind: str, name: str, make: Callable[..., dict[str, str]]) -> dict[str, str]:
        if (kind, name) not in self._made:
            self._made[kind, name] = make(self.vessel(name))
        return self._made[kind, name]

    def generate(self, name: str) -> dict[str, str]:
        from rbk_sym.codegen.project import generate_files

        return self._get("generate", name, lambda v: generate_files(v, "rbk_v", 1.0, 0.1)[0])

    def mex(self, name: str) -> dict[str, str]:
        from rbk_sym.codegen.mex import mex_files

        return self._get("mex", name, lambda v: mex_files(v, "rbk_v", "rbk-sym mex --out DIR"))

    def fmu(self, name: str) -> dict[str, str]:
        from rbk_sym.codegen.fmu import fmu_files

        return self._get("fmu", name, lambda v: fmu_files(v, "rbk_v", "rbk-sym fmu", "2"))


@pytest.fixture(scope="session")
def exports(tmp_path_factory: pytest.TempPathFactory) -> Exports:
    """The shipped vessels' generated C, MEX files and FMU sources, each made once."""
    return Exports(tmp_path_factory.mktemp("exports"))
