"""``rbk-sym show``: text and JSON for the default vessel and a vessel file."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
from conftest import SEED_CRB_LIN, SEED_CRB_M2C, SEED_CRB_RBODY, SEED_MRB

from rbk_sym.cli import main

KEYS = {"M_RB", "I_b", "C_RB_rbody", "C_RB_co", "C_RB_lagrangian", "coriolis", "C_RB_lin"}


def test_show_json_defaults_are_the_chapter(capsys) -> None:  # type: ignore[no-untyped-def]
    assert main(["show", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert KEYS <= set(d)
    assert d["nu"] == [8.0, 0.5, 0.1, 0.2, -0.3, 0.2] and d["U"] == 1.0
    np.testing.assert_allclose(d["M_RB"], SEED_MRB, atol=1e-9)
    np.testing.assert_allclose(d["C_RB_rbody"], SEED_CRB_RBODY, atol=1e-9)
    np.testing.assert_allclose(d["C_RB_lagrangian"], SEED_CRB_M2C, atol=1e-9)
    np.testing.assert_allclose(d["C_RB_lin"], SEED_CRB_LIN, atol=1e-9)
    nu = np.array(d["nu"])
    for k in ("C_RB_rbody", "C_RB_co", "C_RB_lagrangian"):
        np.testing.assert_allclose(np.array(d[k]) @ nu, d["coriolis"], atol=1e-9)
    np.testing.assert_allclose(d["I_b"], [[101000, 0, -10000], [0, 501000, 0], [-10000, 0, 125000]])


def test_show_text_reads_like_mss(capsys) -> None:  # type: ignore[no-untyped-def]
    assert main(["show"]) == 0
    out = capsys.readouterr().out
    block = out.split("M_RB =\n")[1].split("\n\n")[0].splitlines()
    assert [int(x) for x in block[3].split()] == [0, -1000, 0, 101000, 0, -10000]
    for k in KEYS:
        assert f"\n{k} =\n" in out


def test_show_options_and_console_script(tmp_path: Path) -> None:
    f = tmp_path / "v.toml"
    f.write_text(
        'name = "cube"\n[rigid_body]\nmass = 6.0\nr_bg = [0.0, 0.0, 0.0]\n'
        "inertia_cg = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]\n"
    )
    r = subprocess.run(
        [sys.executable, "-m", "rbk_sym", "show", "--vessel", str(f), "--json",
         "--nu", "1", "0", "0", "0", "0", "1", "--U", "2"],
        capture_output=True, text=True, check=True,
    )  # fmt: skip
    d = json.loads(r.stdout)
    assert d["vessel"] == "cube"
    # Hand value: nu2 x m nu1 = [0, 0, 1] x [6, 0, 0] = [0, 6, 0]; no moment for a CG at the CO.
    np.testing.assert_allclose(d["coriolis"], [0, 6, 0, 0, 0, 0], atol=1e-12)
    assert d["C_RB_lin"][1][5] == 12.0 and d["C_RB_lin"][2][4] == -12.0
