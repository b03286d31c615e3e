"""Nothing lost, nothing written outside the output: links, races, inputs.

Interruptions at every file-system call: tests/io/test_interrupted_writes.py.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import threading
from pathlib import Path

import pytest

from rbk_sym.codegen.tree import MANIFEST, write_tree


def _tree(d: Path) -> dict[str, bytes]:
    return {str(p.relative_to(d)): p.read_bytes() for p in sorted(d.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def two_vessels(exports) -> tuple[dict[str, str], dict[str, str]]:  # type: ignore[no-untyped-def]
    """The generated files of two vessels under one prefix (the same file names, other texts).

    Two cheap vessels: what is tested is the tree's handling, not the model (the Otter's C is
    tested in tests/codegen).
    """
    return exports.generate("example"), exports.generate("nmpc_benchmark")


def _as_tree(files: dict[str, str]) -> dict[str, bytes]:
    return {k: v.encode() for k, v in files.items()}


def _is_one_whole_run(out: Path, *runs: dict[str, str]) -> bool:
    got = {k: v for k, v in _tree(out).items() if k != MANIFEST and not k.startswith("mine")}
    return any(got == _as_tree(r) for r in runs)


def _no_leftovers(out: Path) -> bool:
    """No staging tree, no old tree and no lock beside ``out`` (the lock goes with the run)."""
    return not [p for p in out.parent.iterdir() if p.name.startswith(f".{out.name}.rbk-")]


@pytest.mark.slow
def test_links_in_the_tree_are_never_followed(tmp_path: Path, two_vessels) -> None:  # type: ignore[no-untyped-def]
    a, b = two_vessels
    out, victim, elsewhere = tmp_path / "gen", tmp_path / "victim", tmp_path / "elsewhere"
    victim.mkdir()
    elsewhere.mkdir()
    (victim / "precious.txt").write_text("keep me")
    write_tree(out, a)
    os.symlink(victim, out / "link")
    with (out / MANIFEST).open("a") as fh:
        fh.write("link/precious.txt\n")
    write_tree(out, b)  # the manifest's link/precious.txt: the link goes, the victim stays
    assert (victim / "precious.txt").read_text() == "keep me"
    assert not (out / "link").exists() and _is_one_whole_run(out, b)
    shutil.rmtree(out / "include")
    os.symlink(elsewhere, out / "include")  # headers must not land in `elsewhere`
    with pytest.raises(ValueError, match="include is a symbolic link where the generated"):
        write_tree(out, a)
    assert list(elsewhere.iterdir()) == [] and (out / "include").is_symlink()
    os.unlink(out / "include")
    (out / "include").write_text("a file of the user's")
    with pytest.raises(ValueError, match="include is a file where the generated directory"):
        write_tree(out, a)
    assert (out / "include").read_text() == "a file of the user's"


@pytest.mark.slow
def test_user_files_are_carried_over(tmp_path: Path, two_vessels) -> None:  # type: ignore[no-untyped-def]
    a, b = two_vessels
    out = tmp_path / "gen"
    write_tree(out, a)
    (out / "mine.txt").write_text("notes")
    (out / "include" / "mine.h").write_text("/* mine */")
    (out / "build").mkdir()
    (out / "build" / "x.o").write_text("obj")
    write_tree(out, b)
    assert (out / "mine.txt").read_text() == "notes"
    assert (out / "include" / "mine.h").read_text() == "/* mine */"
    assert (out / "build" / "x.o").read_text() == "obj"
    assert _no_leftovers(out)


@pytest.mark.slow
def test_concurrent_runs_are_serialized(tmp_path: Path, two_vessels) -> None:  # type: ignore[no-untyped-def]
    a, b = two_vessels
    out = tmp_path / "gen"
    errors: list[str] = []

    def run(files: dict[str, str]) -> None:
        for _ in range(20):
            try:
                write_tree(out, files)
            except ValueError as e:
                errors.append(str(e))

    threads = [threading.Thread(target=run, args=(f,)) for f in (a, b)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert _is_one_whole_run(out, a, b) and _no_leftovers(out)
    assert all("another rbk-sym run is writing" in e for e in errors), errors


def _cli(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "rbk_sym", *args], capture_output=True,
                          text=True, check=False, cwd=cwd)  # fmt: skip


@pytest.mark.slow
def test_two_generate_commands_into_one_directory(tmp_path: Path, exports) -> None:  # type: ignore[no-untyped-def]
    out = tmp_path / "gen"
    cmd = [sys.executable, "-m", "rbk_sym", "generate", "--prefix", "rbk_v", "--out", str(out)]
    pipes = {"stdout": subprocess.PIPE, "stderr": subprocess.PIPE, "text": True}
    vessels = ("example", "nmpc_benchmark")
    procs = [subprocess.Popen([*cmd, "--vessel", v], **pipes) for v in vessels]
    results = [(p.wait(), p.communicate()[1]) for p in procs]
    for code, err in results:
        assert code == 0 or (code == 2 and "another rbk-sym run" in err), err
    runs = [exports.generate(v) for v in vessels]
    got = {
        k: v
        for k, v in _tree(out).items()
        if k not in (MANIFEST, "verification.md", "verification.json")
    }
    assert any(got == {k: v.encode() for k, v in r.items()} for r in runs)


@pytest.mark.slow
def test_outputs_never_overwrite_inputs(tmp_path: Path) -> None:
    v = tmp_path / "v.toml"
    v.write_text(
        (Path(__file__).resolve().parents[2] / "rbk_sym" / "vessels" / "otter.toml").read_text()
    )
    before = v.read_bytes()
    for args in (
        ["simulate", "--vessel", str(v), "--csv", str(v), "--T", "1"],
        ["simulate", "--vessel", str(v), "--plot", str(v), "--T", "1"],
        ["simulate", "--excite", "--vessel", str(v), "--log", str(v), "--T", "5"],
    ):
        r = _cli(*args)
        assert r.returncode == 2 and "refusing to overwrite" in r.stderr, (args, r.stderr)
        assert len(r.stderr.strip().splitlines()) == 1
    log = tmp_path / "log.csv"
    assert (
        _cli("simulate", "--excite", "--log", str(log), "--T", "10", "--dt", "0.1").returncode == 0
    )
    data = log.read_bytes()
    for out in (log, tmp_path / "." / "log.csv"):
        r = _cli("identify", "--data", str(log), "--out", str(out))
        assert r.returncode == 2 and "refusing to overwrite" in r.stderr, r.stderr
    assert log.read_bytes() == data and v.read_bytes() == before


@pytest.mark.slow
def test_foreign_directories_are_refused(tmp_path: Path) -> None:
    foreign = tmp_path / "home"
    foreign.mkdir()
    (foreign / "thesis.tex").write_text("years of work")
    r = _cli("generate", "--out", str(foreign))
    assert r.returncode == 2 and "not empty and no rbk-sym run wrote it" in r.stderr
    assert [p.name for p in foreign.iterdir()] == ["thesis.tex"]
    assert "rbk-sym generate: verifying" not in r.stderr  # refused before the work
    r = _cli("generate", "--out", "/")
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1


@pytest.mark.slow
def test_files_keep_the_umask(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    plot, csv = tmp_path / "s.png", tmp_path / "s.csv"
    r = _cli("simulate", "--T", "1", "--plot", str(plot), "--csv", str(csv))
    assert r.returncode == 0, r.stderr
    mask = os.umask(0)
    os.umask(mask)
    for p in (plot, csv):
        assert p.stat().st_mode & 0o777 == 0o666 & ~mask, p
