"""Writers killed at every file-system operation: the output is the old one or the new one.

A forked child runs the writer and sends itself SIGINT, SIGTERM or SIGKILL just before its
N-th file-system call, for every N the uninterrupted run makes. After it: the output is whole
(the old tree or the new one, with the user's files), SIGINT and SIGTERM leave nothing beside
it, and after SIGKILL the next run's sweep leaves nothing either. Directories of the user's
whose names look like the writer's temporaries are never touched.
"""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest

from rbk_sym import temporaries
from rbk_sym.codegen import tree
from rbk_sym.codegen.tree import write_tree
from rbk_sym.io.atomic import atomic_file, write_files_atomically

pytestmark = pytest.mark.skipif(not hasattr(os, "fork"), reason="needs fork")

OPS = ("rename", "replace", "link", "mkdir", "open", "write", "unlink", "rmdir", "chmod")
SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGKILL)
A = {"include/v.h": "a\n", "src/v.c": "a\n", "README.md": "a\n"}
B = {"include/v.h": "b\n", "src/w.c": "b\n", "CMakeLists.txt": "b\n"}
LOOKALIKES = (".gen.rbk-old-backup", ".gen.rbk-staging-mine", ".gen.rbk-sym.lock.d")


def snapshot(root: Path) -> dict[str, str]:
    """Every entry under ``root``: file -> its text, link -> its target, directory -> '/'."""
    out: dict[str, str] = {}
    for dirpath, dirnames, filenames in os.walk(root):
        for name in dirnames + filenames:
            p = Path(dirpath) / name
            rel = str(p.relative_to(root))
            if p.is_symlink():
                out[rel] = "-> " + os.readlink(p)
            elif p.is_dir():
                out[rel] = "/"
            else:
                out[rel] = p.read_text()
    return out


def _counted(at: int | None, sig: int, count: list[int]) -> None:
    """Patch ``os``'s file-system calls (in the child) to count, and signal before call ``at``."""
    for name in OPS:
        real = getattr(os, name)

        def f(*a, _real=real, **k):  # type: ignore[no-untyped-def]
            count[0] += 1
            if count[0] == at:
                os.kill(os.getpid(), sig)
            return _real(*a, **k)

        setattr(os, name, f)
    real_exchange = tree._exchange

    def exchange(a, b):  # type: ignore[no-untyped-def]
        count[0] += 1
        if count[0] == at:
            os.kill(os.getpid(), sig)
        return real_exchange(a, b)

    tree._exchange = exchange  # type: ignore[assignment]


def in_child(job: Callable[[], object], tmp: Path, at: int | None = None, sig: int = 0) -> int:
    """Run ``job`` in a forked child (journal under ``tmp``); its exit status, or the number
    of file-system calls it made when ``at`` is None."""
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:  # pragma: no cover - the child
        os.close(r)
        code = 0
        try:
            tempfile.tempdir = str(tmp)
            temporaries._live.clear()
            temporaries._journal.clear()  # the parent's journal is not this run's
            temporaries.raise_on_signals()
            count = [0]
            _counted(at, sig, count)
            try:
                job()
            except KeyboardInterrupt:
                code = 3
            except ValueError:
                code = 2
            temporaries.finish()  # what the command line does at exit
            os.write(w, str(count[0]).encode())
        finally:
            os._exit(code)
    os.close(w)
    with os.fdopen(r) as fh:
        ops = fh.read()
    _, status = os.waitpid(pid, 0)
    if at is None:
        assert os.waitstatus_to_exitcode(status) == 0
        return int(ops)
    return os.waitstatus_to_exitcode(status)


@contextlib.contextmanager
def swept(tmp: Path) -> Iterator[None]:
    """The next run's sweep of what a killed child left, journals under ``tmp``."""
    saved = tempfile.tempdir
    tempfile.tempdir = str(tmp)
    try:
        temporaries.sweep()
        yield
    finally:
        tempfile.tempdir = saved


def _journal_empty(tmp: Path) -> bool:
    d = tmp / f"rbk-sym-{os.getuid()}"
    return not d.exists() or not list(d.iterdir())


def _user_files(out: Path) -> None:
    (out / "mine.txt").write_text("notes")
    (out / "include" / "mine.h").write_text("/* mine */")
    (out / "build" / "deep").mkdir(parents=True)
    (out / "build" / "deep" / "x.o").write_text("obj")
    (out / "readonly").mkdir()
    (out / "readonly" / "keep.txt").write_text("kept")
    (out / "readonly").chmod(0o555)
    os.symlink("/nonexistent/target", out / "link")


@pytest.mark.slow
@pytest.mark.parametrize("situation", ["new", "existing", "foreign", "no exchange"])
def test_a_tree_is_old_or_new_at_every_instant(
    tmp_path: Path, situation: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    """ "no exchange": a system without an atomic exchange, where a run killed between the two
    renames has its old tree renamed back by the sweep (the output is missing meanwhile)."""
    if situation == "no exchange":
        monkeypatch.setattr(tree, "_exchange", lambda a, b: False)
    work, tmp = tmp_path / "w", tmp_path / "tmp"
    work.mkdir()
    tmp.mkdir()
    out = work / "gen"
    for name in LOOKALIKES:
        (work / name).mkdir()
        (work / name / "theirs.txt").write_text("not rbk-sym's")

    def prepare() -> None:
        if out.exists():
            subprocess.run(["chmod", "-R", "u+w", str(out)], check=True)
            subprocess.run(["rm", "-rf", str(out)], check=True)
        if situation in ("existing", "no exchange"):
            write_tree(out, A)
            _user_files(out)
        elif situation == "foreign":
            out.mkdir()
            (out / "notes.txt").write_text("a foreign directory")

    prepare()
    before = snapshot(out) if out.exists() else None
    ops = in_child(lambda: write_tree(out, B, force=situation == "foreign"), tmp)
    after = snapshot(out)
    assert after != before
    user = {k: v for k, v in (before or {}).items() if k not in {*A, ".rbk-sym-manifest"}}
    assert {k: v for k, v in after.items() if k in user} == user  # carried over
    for sig in SIGNALS:
        for at in range(1, ops + 1):
            prepare()
            code = in_child(lambda: write_tree(out, B, force=situation == "foreign"), tmp, at, sig)
            now = snapshot(out) if out.exists() else None
            if now is None and situation == "no exchange" and sig == signal.SIGKILL:
                with swept(tmp):
                    now = snapshot(out)  # the old tree, renamed back
            assert now in (before, after), (sig, at, code)
            names = {*LOOKALIKES, "gen"} if now is not None else set(LOOKALIKES)
            if sig != signal.SIGKILL:  # the run removed its own temporaries
                assert code == 3 or now == after, (sig, at, code)
                assert set(os.listdir(work)) == names, (sig, at, code)
            with swept(tmp):
                pass
            assert (snapshot(out) if out.exists() else None) == now
            assert set(os.listdir(work)) == names, (sig, at, code)
            assert _journal_empty(tmp), (sig, at, code)
            for name in LOOKALIKES:
                assert snapshot(work / name) == {"theirs.txt": "not rbk-sym's"}


@pytest.mark.parametrize("writer", ["atomic_file", "write_files_atomically"])
def test_a_file_is_old_or_new_at_every_instant(tmp_path: Path, writer: str) -> None:
    work, tmp = tmp_path / "w", tmp_path / "tmp"
    work.mkdir()
    tmp.mkdir()
    target = work / "out.csv"
    (work / ".out.csv.rbk-mine.tmp").write_text("theirs")

    def job() -> None:
        if writer == "atomic_file":
            with atomic_file(target) as t:
                t.write_text("new\n" * 1000)
        else:
            write_files_atomically(work, {"out.csv": "new\n" * 1000, "b.txt": "new"})

    def prepare() -> None:
        target.write_text("old\n")
        (work / "b.txt").unlink(missing_ok=True)

    prepare()
    ops = in_child(job, tmp)
    new = snapshot(work)
    for sig in SIGNALS:
        for at in range(1, ops + 1):
            prepare()
            in_child(job, tmp, at, sig)
            with swept(tmp):
                pass
            now = snapshot(work)
            assert now["out.csv"] in ("old\n", new["out.csv"]), (sig, at)
            assert set(now) <= set(new) and now[".out.csv.rbk-mine.tmp"] == "theirs", (sig, at)
            assert _journal_empty(tmp)


@pytest.mark.skipif(os.geteuid() != 0, reason="chattr +i needs root")
def test_an_immutable_file_in_the_old_tree_is_refused_before_the_swap(tmp_path: Path) -> None:
    out = tmp_path / "gen"
    write_tree(out, A)
    if subprocess.run(["chattr", "+i", str(out / "src" / "v.c")], check=False).returncode:
        pytest.skip("this file system has no immutable flag")
    try:
        before = snapshot(out)
        with pytest.raises(ValueError, match=r"v\.c is immutable or append-only; the old tree"):
            write_tree(out, B)
        assert snapshot(out) == before and sorted(os.listdir(tmp_path)) == ["gen"]
    finally:
        subprocess.run(["chattr", "-i", str(out / "src" / "v.c")], check=True)
