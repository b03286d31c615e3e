"""Outputs that cannot be written, or would land on an input or outside the output, are
refused in one line before the work."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import pytest
from support import one_line_error, refused, run_cli

from rbk_sym.cli import main


@pytest.mark.parametrize(
    "make",
    ["afile", "readonly", "dangling", "include_file"],
)
@pytest.mark.slow
def test_unwritable_outputs_are_one_line(make: str, capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:  # fmt: skip
    import os

    out = tmp_path / "out"
    if make == "afile":
        out.write_text("x")
    elif make == "readonly":
        ro = tmp_path / "ro"
        ro.mkdir()
        ro.chmod(0o500)
        out = ro / "out"
    elif make == "dangling":
        os.symlink(tmp_path / "missing", out)
    else:
        out.mkdir()
        (out / "include").write_text("x")
    cmds = [["generate", "--out", str(out)]]
    if make != "include_file":  # verify writes only verification.*: an include file is fine
        cmds.append(["verify", "--samples", "2", "--out", str(out)])
    for argv in cmds:
        code, _, err = run_cli(capsys, *argv)
        if make == "readonly" and os.geteuid() == 0:
            continue  # root writes anyway
        assert code == 2, (argv, err)
        one_line_error(err)


OTTER = resources.files("rbk_sym").joinpath("vessels", "otter.toml").read_text()


SCENARIO = resources.files("rbk_sym").joinpath("scenarios", "otter.toml").read_text()


@pytest.mark.parametrize("which", ["scenario", "vessel"])
def test_a_plot_never_overwrites_an_input(which: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    f = tmp_path / "in.toml"
    f.write_text(SCENARIO if which == "scenario" else OTTER)
    other = ["--vessel", "otter"] if which == "scenario" else ["--scenario", "otter"]
    refused(
        ["nmpc", f"--{which}", str(f), *other, "--plot", str(f)], "refusing to overwrite", capsys
    )
    assert f.read_text() == (SCENARIO if which == "scenario" else OTTER)


def test_a_plot_is_a_png_by_name(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    for argv in (["simulate", "--T", "1"], ["nmpc", "--steps", "1"]):
        refused([*argv, "--plot", str(tmp_path / "out.xyz")], "must end in .png", capsys)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    "name", ["../escape_fmu", "/tmp/abs", "sub/dir", 'a"/><ScalarVariable', "..", "x\\y"]
)
def test_the_fmu_default_output_is_a_plain_file_here(name: str) -> None:
    from rbk_sym.cli.fmu import default_out

    out = default_out(name)
    assert out.parent == Path(".") and out.suffix == ".fmu" and "/" not in out.name
    assert out.name.removesuffix(".fmu").replace("_", "").replace("-", "").isalnum() or set(
        out.name.removesuffix(".fmu")
    ) <= {"_", "-"}


@pytest.mark.needs_fmpy
@pytest.mark.needs_cc
def test_a_vessel_name_does_not_choose_where_the_fmu_goes(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    work = tmp_path / "work"
    work.mkdir()
    f = work / "v.toml"
    f.write_text(OTTER.replace('name = "otter"', 'name = "../escape_fmu"', 1))
    monkeypatch.chdir(work)
    assert main(["fmu", "--vessel", str(f)]) == 0
    capsys.readouterr()
    assert sorted(p.name for p in work.iterdir()) == ["___escape_fmu.fmu", "v.toml"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["work"]


@pytest.mark.parametrize(
    ("argv", "says"),
    [
        (["fmu", "--out", "/proc/x.fmu"], "--out: cannot create files in /proc"),
        (["simulate", "--csv", "/proc/x.csv"], "--csv: cannot create files in /proc"),
        (["generate", "--out", "/proc/gen"], "--out: cannot create files in /proc"),
        (["simulate", "--csv", "newdir/"], "--csv: newdir/ names a directory (it ends in /)"),
        (["simulate", "--plot", "newdir/"], "--plot: newdir/ names a directory (it ends in /)"),
        (
            ["simulate", "--csv", "a\rb.csv"],
            "--csv: must not contain the control or format character U+000D",
        ),
        (
            ["simulate", "--csv", "a\u202eb.csv"],
            "--csv: must not contain the control or format character U+202E",
        ),
        (
            ["generate", "--out", "g\nen"],
            "--out: must not contain the control or format character U+000A",
        ),
    ],
)
def test_an_output_location_is_checked_before_the_work(
    argv: list[str], says: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:  # fmt: skip
    monkeypatch.chdir(tmp_path)
    refused(argv, says, capsys)
    assert list(tmp_path.iterdir()) == []


def test_an_fmu_out_ending_in_a_slash_is_a_directory(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:  # fmt: skip
    monkeypatch.chdir(tmp_path)
    assert main(["fmu", "--vessel", "example", "--out", "newdir/"]) == 0
    assert [p.name for p in tmp_path.iterdir()] == ["newdir"]
    assert [p.name for p in (tmp_path / "newdir").iterdir()] == ["example.fmu"]


@pytest.mark.parametrize("command", ["mex", "mpc-c"])
def test_an_input_generated_in_the_output_tree_is_refused(
    command: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "out"
    assert main([command, "--out", str(out)]) == 0
    capsys.readouterr()
    listed = (out / ".rbk-sym-manifest").read_text().split("\n")[1]
    before = (out / listed).read_bytes()
    refused([command, "--out", str(out), "--vessel", str(out / listed)],
             f"--vessel: {out / listed} is a file generated in", capsys)  # fmt: skip
    assert (out / listed).read_bytes() == before
