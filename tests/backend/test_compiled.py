"""A compiled CasADi Function: once a process, and kept by hash in ``RBK_SYM_COMPILE_CACHE``."""

from __future__ import annotations

import subprocess
import tempfile
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from rbk_sym.backend import compiled
from rbk_sym.backend.compiled import CACHE_ENV, CompiledFunction

pytestmark = pytest.mark.needs_cc


def _f(k: float) -> ca.Function:
    x = ca.SX.sym("x", 3)
    return ca.Function("f", [x], [ca.sin(x) * k + ca.dot(x, x)])


def _run(f: ca.Function, x: np.ndarray) -> np.ndarray:
    out = np.zeros(3)
    CompiledFunction(f, [x], [out])()
    return out


def test_a_source_is_compiled_once_then_kept_and_loaded(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:  # fmt: skip
    monkeypatch.setenv(CACHE_ENV, str(tmp_path / "cache"))
    monkeypatch.setattr(compiled, "_LOADED", {})
    calls: list[list[str]] = []
    run = subprocess.run

    def counting(args, **kw):  # type: ignore[no-untyped-def]
        calls.append(list(args))
        return run(args, **kw)

    monkeypatch.setattr(compiled.subprocess, "run", counting)
    x = np.array([0.1, -0.2, 0.3])
    want = np.asarray(_f(2.0)(x)).ravel()
    np.testing.assert_allclose(_run(_f(2.0), x), want, rtol=1e-15)
    np.testing.assert_allclose(_run(_f(2.0), x), want, rtol=1e-15)  # this process: loaded
    assert len(calls) == 1
    kept = list((tmp_path / "cache").iterdir())
    assert len(kept) == 1 and kept[0].suffix == ".so"
    monkeypatch.setattr(compiled, "_LOADED", {})  # a later run: the cache's, no compiler
    np.testing.assert_allclose(_run(_f(2.0), x), want, rtol=1e-15)
    assert len(calls) == 1
    other = _run(_f(3.0), x)  # another source: compiled, kept beside the first
    np.testing.assert_allclose(other, np.asarray(_f(3.0)(x)).ravel(), rtol=1e-15)
    assert len(calls) == 2 and len(list((tmp_path / "cache").glob("*.so"))) == 2


def test_without_the_variable_nothing_is_kept(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv(CACHE_ENV, raising=False)
    monkeypatch.setattr(compiled, "_LOADED", {})
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    x = np.array([1.0, 2.0, 3.0])
    np.testing.assert_allclose(_run(_f(5.0), x), np.asarray(_f(5.0)(x)).ravel(), rtol=1e-15)
    libs = list(tmp_path.rglob("*.so"))  # only in the run's own temporaries (removed at exit)
    assert compiled._LOADED and libs and all(p.parent.name.startswith("rbk_cf_") for p in libs)


def test_an_unwritable_cache_does_not_fail_the_run(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    blocked = tmp_path / "file"
    blocked.write_text("not a folder")
    monkeypatch.setenv(CACHE_ENV, str(blocked / "cache"))
    monkeypatch.setattr(compiled, "_LOADED", {})
    x = np.array([0.5, 0.5, 0.5])
    np.testing.assert_allclose(_run(_f(7.0), x), np.asarray(_f(7.0)(x)).ravel(), rtol=1e-15)
