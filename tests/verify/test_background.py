"""The verification in a second process: the same report, and a failed proof writes nothing."""

from __future__ import annotations

from pathlib import Path

import pytest
from support import ROOT

from rbk_sym.cli import main
from rbk_sym.codegen import project
from rbk_sym.verify import background, report_files
from rbk_sym.verify.report import CheckResult, MethodResult, Report


@pytest.mark.slow
def test_the_second_process_gives_the_report_of_a_direct_run(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setattr(background, "_cores", lambda: 2)
    monkeypatch.setattr(background, "_proven", [])
    with background.verifying() as report:
        rep = report()
    for name, text in report_files(rep).items():  # the committed report is a direct run's
        assert text == (ROOT / "generated" / name).read_text(), name
    with background.verifying() as again:  # kept: no second process
        assert again() is rep


def _failed() -> Report:
    bad = CheckResult(
        id="skew",
        title="S(a)",
        reference="(3.8)",
        statement="S = -S^T",
        claims=[],
        methods=[MethodResult("sympy-exact", False, "x", None)],
    )
    return Report({"kind": "symbolic"}, [bad], None)


def test_a_failed_verification_writes_nothing(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setattr(background, "_cores", lambda: 1)  # in this process, so it can fail
    monkeypatch.setattr(background, "_proven", [])
    monkeypatch.setattr(background, "_symbolic_report", _failed)
    # the C is not what is under test here: a stand-in, so only the verification can fail
    monkeypatch.setattr(project, "generate_files", lambda *a, **k: ({"x.c": "/* */\n"}, {}))
    out = tmp_path / "g"
    assert main(["generate", "--vessel", "example", "--out", str(out)]) == 1
    assert "failed its own verification; nothing written" in capsys.readouterr().err
    assert not out.exists()


def test_a_failed_emission_stops_the_second_process(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(background, "_cores", lambda: 2)
    monkeypatch.setattr(background, "_proven", [])
    with pytest.raises(RuntimeError, match="emission"), background.verifying():
        raise RuntimeError("emission")
