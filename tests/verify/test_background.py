"""The verification in a second process: the same report, and a failed proof writes nothing.

The kept report of this code (rbk_sym/verify/symbolic_report.json) is a fresh run's, and is
taken only while the code it proves is unchanged.
"""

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
    monkeypatch.setattr(background, "kept_report", lambda: None)  # prove, do not take the kept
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
    monkeypatch.setattr(background, "kept_report", lambda: None)  # prove, do not take the kept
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
    monkeypatch.setattr(background, "kept_report", lambda: None)  # prove, do not take the kept
    with pytest.raises(RuntimeError, match="emission"), background.verifying():
        raise RuntimeError("emission")


@pytest.mark.slow
def test_the_kept_report_is_a_fresh_run_s_of_this_code() -> None:
    """``python -m rbk_sym.verify.kept`` renews it after a change to the modules it proves."""
    import json

    from rbk_sym.verify.engine import run_verification
    from rbk_sym.verify.kept import STORE, fingerprint, kept_report

    kept = json.loads(STORE.read_text())
    assert fingerprint(kept["modules"]) == kept["fingerprint"], (
        "stale: python -m rbk_sym.verify.kept"
    )
    rep = kept_report()
    assert rep is not None and rep.passed
    assert report_files(rep) == report_files(run_verification(timings=False, progress=None))
    assert "rbk_sym.rigid.body" in kept["modules"] and "rbk_sym.verify.engine" in kept["modules"]


def test_a_changed_module_is_proven_again(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    import json

    from rbk_sym.verify import kept

    store = json.loads(kept.STORE.read_text())
    store["fingerprint"] = "the hash of other code"
    moved = tmp_path / "symbolic_report.json"
    moved.write_text(json.dumps(store))
    monkeypatch.setattr(kept, "STORE", moved)
    assert kept.kept_report() is None
    monkeypatch.setattr(kept, "STORE", tmp_path / "none.json")
    assert kept.kept_report() is None
    assert kept.fingerprint(["rbk_sym.no_such_module"]) is None


def test_generate_takes_the_kept_report_and_proves_nothing(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:  # fmt: skip
    from rbk_sym.verify import kept

    if kept.kept_report() is None:
        pytest.skip("the kept report is not this environment's (other library versions)")
    monkeypatch.setattr(background, "_proven", [])

    def no_proof() -> Report:
        raise AssertionError("proved again")

    monkeypatch.setattr(background, "_symbolic_report", no_proof)
    monkeypatch.setattr(background, "_cores", lambda: 1)
    out = tmp_path / "g"
    assert main(["generate", "--out", str(out)]) == 0
    for name in ("verification.md", "verification.json"):
        assert (out / name).read_text() == (ROOT / "generated" / name).read_text()
