"""``rbk-sym vessels``: where each shipped file is, and a copy to edit that never overwrites."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from rbk_sym.cli import main
from rbk_sym.io.vessel import SHIPPED_VESSELS, load_vessel, shipped_file


def test_the_list_says_where_each_file_is(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["vessels", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)["vessels"]
    assert [r["name"] for r in rows] == list(SHIPPED_VESSELS)
    for r in rows:
        assert Path(r["file"]) == shipped_file(r["name"]) and Path(r["file"]).is_file()
    assert main(["vessels"]) == 0
    assert "--copy NAME FILE" in capsys.readouterr().out


@pytest.mark.parametrize("name", SHIPPED_VESSELS)
def test_a_copy_is_the_shipped_file_and_loads_as_the_same_vessel(
    name: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    dest = tmp_path / f"my_{name}.toml"
    assert main(["vessels", "--copy", name, str(dest)]) == 0
    assert dest.read_bytes() == shipped_file(name).read_bytes()
    a, b = load_vessel(name), load_vessel(str(dest))
    x = np.r_[np.zeros(6), 1.0, 0.1, 0.0, 0.0, 0.0, 0.05]
    assert np.array_equal(a.model.xdot(x, np.zeros(6)), b.model.xdot(x, np.zeros(6)))
    capsys.readouterr()


def test_a_copy_never_overwrites(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    dest = tmp_path / "mine.toml"
    dest.write_text("my notes")
    assert main(["vessels", "--copy", "otter", str(dest)]) == 2
    assert "refusing to overwrite" in capsys.readouterr().err and dest.read_text() == "my notes"
    assert main(["vessels", "--copy", "titanic", str(tmp_path / "t.toml")]) == 2
    assert "not a shipped vessel" in capsys.readouterr().err
    assert not (tmp_path / "t.toml").exists()


def test_every_vessel_option_says_file_or_shipped_name_and_its_default(
    capsys: pytest.CaptureFixture[str],
) -> None:
    for cmd in (
        "show",
        "simulate",
        "generate",
        "verify",
        "nmpc",
        "mpc-c",
        "mex",
        "fmu",
        "identify",
    ):
        with pytest.raises(SystemExit):
            main([cmd, "--help"])
        text = " ".join(capsys.readouterr().out.split())
        assert "--vessel FILE|NAME" in text, cmd
        assert "shipped name" in text and "default:" in text, cmd
