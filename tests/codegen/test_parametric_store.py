"""The kept parametric library (``codegen/parametric.json``) is what SymPy derives today."""

from __future__ import annotations

import json

from rbk_sym.codegen import parametric
from rbk_sym.codegen.c_file import banner

REGENERATE = "python -m rbk_sym.codegen.parametric"


def test_the_kept_library_is_today_s_derivation() -> None:
    kept = json.loads(parametric.STORE.read_text())
    assert kept["fingerprint"] == parametric.fingerprint(), (
        f"the kept library is stale: {REGENERATE}"
    )
    cmd = "rbk-sym generate --vessel x --out DIR"
    head, src, flops = parametric.derive(cmd)
    assert head == banner(parametric._WHAT_H, cmd) + kept["header"], REGENERATE
    assert src == banner(parametric._WHAT_C, cmd) + kept["source"], REGENERATE
    assert flops == kept["flops"]
    assert parametric.parametric_library(cmd) == (head, src, flops)


def test_a_stale_fingerprint_derives_the_library(monkeypatch) -> None:  # type: ignore[no-untyped-def]
    monkeypatch.setattr(parametric, "fingerprint", lambda: "not today's")
    cmd = "rbk-sym generate --out DIR"
    assert parametric.parametric_library(cmd) == parametric.derive(cmd)
