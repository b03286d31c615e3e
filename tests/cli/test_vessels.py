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
    """Byte for byte but its name, the file's stem: its C prefix and FMU identifier its own."""
    dest = tmp_path / f"my_{name}.toml"
    assert main(["vessels", "--copy", name, str(dest)]) == 0
    shipped = shipped_file(name).read_text()
    assert dest.read_text() == shipped.replace(f'\nname = "{name}"\n', f'\nname = "my_{name}"\n', 1)
    assert dest.read_text() != shipped
    a, b = load_vessel(name), load_vessel(str(dest))
    assert b.name == f"my_{name}"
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


def test_a_copy_takes_a_name_and_scaled_values(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    """``--name`` and ``--scale KEY=FACTOR`` (identify --free's keys): the README's "true" Otter."""
    dest = tmp_path / "t.toml"
    argv = ["vessels", "--copy", "otter", str(dest), "--name", "otter_true", "--scale",
            "damping.linear_diagonal[1]=0.8", "--scale", "added_mass.diagonal[5]=1.25", "--json"]  # fmt: skip
    assert main(argv) == 0
    assert json.loads(capsys.readouterr().out)["name"] == "otter_true"
    a, b = load_vessel("otter"), load_vessel(str(dest))
    assert b.name == "otter_true" and dest.read_text().startswith("# rbk-sym vessels --copy otter")
    assert b.model.D[1, 1] == pytest.approx(0.8 * a.model.D[1, 1], rel=1e-15)
    assert b.model.M_A[5, 5] == pytest.approx(1.25 * a.model.M_A[5, 5], rel=1e-15)
    assert np.array_equal(b.model.D[0], a.model.D[0]) and np.array_equal(
        b.body.M_RB(), a.body.M_RB()
    )


@pytest.mark.parametrize(
    ("extra", "says"),
    [(["--scale", "damping.linear_diagonal[1]=0"], "must be KEY=FACTOR with a factor > 0"),
     (["--scale", "damping.linear_diagonal[1]"], "must be KEY=FACTOR"),
     (["--scale", "rigid_body.mass=2"], "--scale: rigid_body.mass"),
     (["--name", "1x"], "--name: '1x': must be a letter"),
     (["--name", "supply"], "is the name of another shipped file")],
)  # fmt: skip
def test_a_bad_copy_option_is_one_line_and_writes_nothing(extra: list[str], says: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    dest = tmp_path / "c.toml"
    assert main(["vessels", "--copy", "otter", str(dest), *extra]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and says in err[0], err
    assert not dest.exists()


def test_a_copy_into_a_directory_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    """``vessels --copy otter newvc/``: a directory, never a file named newvc."""
    assert main(["vessels", "--copy", "otter", str(tmp_path / "newvc") + "/"]) == 2
    assert "is a directory; give the copy's file name" in capsys.readouterr().err
    assert not (tmp_path / "newvc").exists()


def test_a_raised_payload_is_warned_of_weight_and_buoyancy(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    """A copy whose payload is raised: the displacement no longer equals the mass; a submerged
    craft's weight no longer m g. Each warned of in one line, naming the field."""
    otter = shipped_file("otter").read_text().replace("mass = 25.0 ", "mass = 40.0 ", 1)
    (tmp_path / "o.toml").write_text(otter)
    assert main(["show", "--vessel", str(tmp_path / "o.toml")]) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "restoring.displaced_volume: rho nabla is 80 kg" in err[0]
    assert "95 kg" in err[0] and "warning" in err[0]
    remus = shipped_file("remus100").read_text()
    remus = remus.replace("mass = 31.900515266356955", "mass = 40.0", 1)
    (tmp_path / "r.toml").write_text(remus)
    assert main(["show", "--vessel", str(tmp_path / "r.toml")]) == 0
    assert (
        "restoring.weight: 313.32 N, where the rigid body's m g is 392.4 N"
        in capsys.readouterr().err
    )
    for name in SHIPPED_VESSELS:  # the shipped files balance
        assert main(["show", "--vessel", name]) == 0
        assert "warning" not in capsys.readouterr().err, name
