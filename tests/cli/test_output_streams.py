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
