"""``rbk-sym scenarios``: the shipped scenarios listed, and a copy to edit that never overwrites."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from rbk_sym.cli import main
from rbk_sym.cli.scenarios import shipped_scenario_file
from rbk_sym.mpc.scenario import SHIPPED_SCENARIOS, load_scenario


def test_the_list_says_where_each_file_is(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["scenarios", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)["scenarios"]
    assert [r["name"] for r in rows] == list(SHIPPED_SCENARIOS)
    assert "path_following" in SHIPPED_SCENARIOS and "turn_points" not in SHIPPED_SCENARIOS
    for r in rows:
        assert Path(r["file"]).is_file() and r["description"]
        assert r["dofs"] == load_scenario(r["name"]).dofs
    assert main(["scenarios"]) == 0
    assert "--copy NAME FILE" in capsys.readouterr().out


@pytest.mark.parametrize("name", SHIPPED_SCENARIOS)
def test_a_copy_is_the_shipped_file_named_after_it(name: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    dest = tmp_path / "mine.toml"
    assert main(["scenarios", "--copy", name, str(dest)]) == 0
    shipped = shipped_scenario_file(name).read_text()
    assert dest.read_text() == shipped.replace(f'\nname = "{name}"\n', '\nname = "mine"\n', 1)
    a, b = load_scenario(name), load_scenario(str(dest))
    assert b.name == "mine" and (a.N, a.dt, a.steps, a.dofs) == (b.N, b.dt, b.steps, b.dofs)
    capsys.readouterr()


def test_a_copy_never_overwrites(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    dest = tmp_path / "mine.toml"
    dest.write_text("my notes")
    assert main(["scenarios", "--copy", "otter", str(dest)]) == 2
    assert "refusing to overwrite" in capsys.readouterr().err and dest.read_text() == "my notes"
    assert main(["scenarios", "--copy", "nowhere", str(tmp_path / "t.toml")]) == 2
    assert "not a shipped scenario" in capsys.readouterr().err
    assert main(["scenarios", "--name", "x"]) == 2
    assert "--name: with --copy only" in capsys.readouterr().err
    assert not (tmp_path / "t.toml").exists()
