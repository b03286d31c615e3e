"""stdout is strict JSON (no NaN or Infinity); a closed pipe is not a traceback."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from support import run_cli, strict_json

from rbk_sym.cli import main


def test_json_is_always_strict(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    for argv in (["show", "--json"], ["show", "--vessel", "otter", "--json"], ["vessels", "--json"],
                 ["simulate", "--T", "1", "--json"], ["simulate", "--T", "1", "--tau", "1", "0", "0", "0", "0", "0", "--json"]):  # fmt: skip
        code, out, _ = run_cli(capsys, *argv)
        assert code == 0, argv
        strict_json(out)


def test_broken_pipe_is_not_a_traceback(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    import builtins

    real = builtins.print

    def closed(*a: Any, **k: Any) -> None:
        if k.get("file") is None:
            raise BrokenPipeError(32, "Broken pipe")
        real(*a, **k)

    monkeypatch.setattr(builtins, "print", closed)
    monkeypatch.setattr("os.dup2", lambda *a: None)
    assert main(["show", "--json"]) == 1
    assert "Traceback" not in capsys.readouterr().err


def test_a_signal_casadi_swallows_is_still_the_interruption(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """CasADi turns the exception a SIGTERM raises inside its evaluation into a failure of its
    own ("rhs failed: KeyboardInterrupt"): the run is reported interrupted (143), not failed."""
    import os
    import signal
    import time

    from rbk_sym.cli import simulate
    from rbk_sym.temporaries import Interrupted

    def interrupted_inside_casadi(args: Any) -> int:
        try:
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(1.0)  # the handler runs here and raises
        except Interrupted:
            raise RuntimeError(
                ".../casadi/core/integrator.cpp: rhs failed: KeyboardInterrupt"
            ) from None
        return 0

    old = signal.getsignal(signal.SIGTERM)
    monkeypatch.setattr(simulate, "run", interrupted_inside_casadi)
    try:
        code, _, err = run_cli(capsys, "simulate")
    finally:
        signal.signal(signal.SIGTERM, old)
    assert code == 128 + signal.SIGTERM, err
    assert err.strip().splitlines()[-1] == "rbk-sym simulate: interrupted (SIGTERM)"
