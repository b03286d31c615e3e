"""The output tree of ``rbk-sym generate``, replaced as a whole.

A run builds the new tree in a staging directory beside ``DIR`` and swaps it in with two
renames, under a lock, so ``DIR`` always holds one whole run's files: never a mix of two
vessels, never a half-written file. The user's own files in ``DIR`` (anything the manifest
of the earlier run does not list) are carried over into the new tree. Links in the old tree
are never followed: generated paths are written only into the fresh staging directory, and
the old tree is removed with ``shutil.rmtree``, which unlinks symbolic links without
following them.

Beside ``DIR``, while a run is under way: ``.DIR.rbk-sym.lock`` (the lock, removed as the
run ends), ``.DIR.rbk-staging-*`` and ``.DIR.rbk-old-*``. A run interrupted at any point leaves either
the old tree or the new one in ``DIR``; the next run finishes or undoes the swap and removes
the leftovers.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path

try:
    import fcntl
except ImportError:  # not on Windows
    fcntl = None  # type: ignore[assignment]

from filelock import FileLock, Timeout

from rbk_sym.io.atomic import umask, write_files_atomically
from rbk_sym.io.paths import check_output_dir

__all__ = ["MANIFEST", "check_tree", "read_manifest", "write_tree"]

MANIFEST = ".rbk-sym-manifest"
#: Written into the old tree once the user's files are carried over: it may then be removed.
_CARRIED = ".rbk-sym-carried"


def read_manifest(out: Path) -> set[str] | None:
    """The files an earlier run generated in ``out``, or None when ``out`` has no manifest.

    Only plain relative paths inside ``out`` are honoured.
    """
    m = out / MANIFEST
    if m.is_symlink() or not m.is_file():
        return None
    rels = {
        ln.strip()
        for ln in m.read_text("utf-8").splitlines()
        if ln.strip() and not ln.startswith("#")
    }
    return {r for r in rels if not Path(r).is_absolute() and ".." not in Path(r).parts}


def _generated_dirs(rels: set[str]) -> set[str]:
    """Every directory that holds a generated file (``include``, ``src``, ...)."""
    return {str(p) for r in rels for p in Path(r).parents if str(p) != "."}


def _carry_user_files(old: Path, new: Path, generated: set[str]) -> None:
    """Move what the user put in ``old`` (not generated, not ours) into ``new``, by rename."""
    dirs = _generated_dirs(generated)
    for dirpath, dirnames, filenames in os.walk(old):  # does not descend into links
        base = Path(dirpath)
        rel_dir = base.relative_to(old)
        for name in [*dirnames, *filenames]:
            rel = str(rel_dir / name) if str(rel_dir) != "." else name
            if rel in generated or rel in (MANIFEST, _CARRIED):
                continue
            if rel in dirs:  # a generated directory: walk into it; a link there is dropped
                if (base / name).is_symlink():
                    dirnames.remove(name)
                continue
            target = new / rel
            if os.path.lexists(target):  # the clash check keeps the new tree off user files
                continue
            target.parent.mkdir(parents=True, exist_ok=True)
            os.rename(base / name, target)
            if name in dirnames:
                dirnames.remove(name)


def _finish_or_undo(out: Path) -> None:
    """Complete a swap an earlier run left half done, and remove its leftovers."""
    parent, name = out.parent, out.name
    for old in sorted(parent.glob(f".{name}.rbk-old-*")):
        if not out.exists() and not out.is_symlink():
            os.rename(old, out)  # interrupted between the renames: the old tree comes back
            continue
        if not (old / _CARRIED).exists():
            _carry_user_files(old, out, read_manifest(old) or set())
            (old / _CARRIED).touch()
        shutil.rmtree(old)
    for staging in parent.glob(f".{name}.rbk-staging-*"):
        shutil.rmtree(staging)


def check_tree(out_dir: str | Path, *, force: bool = False) -> Path:
    """``out_dir`` checked as :func:`write_tree` does before it knows the files.

    A usable directory name, not the current directory, not a link, not a foreign
    non-empty directory (unless ``force``).
    """
    out = _checked_path(out_dir)
    _check_replaceable(out, {}, force)
    return out


def _checked_path(out_dir: str | Path) -> Path:
    """``out_dir`` as an absolute path: a usable name that does not hold the current directory."""
    out = check_output_dir(out_dir, "out_dir").absolute()
    if Path.cwd() == out or out in Path.cwd().parents:
        raise ValueError(f"out_dir: {out} holds the current directory; run from outside it")
    return out


def write_tree(out_dir: str | Path, files: Mapping[str, str], *, force: bool = False) -> list[str]:
    """Replace the tree ``out_dir`` by ``files`` (relative path -> text) as a whole.

    Refuses (``ValueError``, before writing anything) a file of ``files`` that exists in
    ``out_dir`` without the earlier run's manifest listing it, a non-empty directory that no
    rbk-sym run wrote unless ``force``, and a concurrent run into the same directory.
    """
    out = _checked_path(out_dir)  # what is in it is checked under the lock
    out.parent.mkdir(parents=True, exist_ok=True)
    with _run_lock(out):
        _finish_or_undo(out)
        old = _check_replaceable(out, files, force)
        _swap(out, files, old)
    return sorted(files)


@contextmanager
def _run_lock(out: Path) -> Iterator[None]:
    """Hold ``.DIR.rbk-sym.lock`` beside ``DIR`` for the run; it is gone when the run ends.

    POSIX: ``flock`` on the file, which the holder unlinks *before* it unlocks, and a run that
    gets the lock checks the path still names the file it locked (else the holder was just
    finishing: busy), so removing the file never lets two runs hold it. Elsewhere filelock's.
    """
    path = out.parent / f".{out.name}.rbk-sym.lock"
    busy = f"out_dir: another rbk-sym run is writing {out}; try again"
    if fcntl is None:  # Windows: filelock, which removes the file as it releases
        lock = FileLock(path)
        try:
            lock.acquire(timeout=0)
        except Timeout:
            raise ValueError(busy) from None
        try:
            yield
        finally:
            lock.release()
        return
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise ValueError(busy) from None
        mine = os.fstat(fd)
        try:
            now = os.stat(path)
        except FileNotFoundError:
            raise ValueError(busy) from None
        if (now.st_dev, now.st_ino) != (mine.st_dev, mine.st_ino):
            raise ValueError(busy)
        try:
            yield
        finally:
            path.unlink(missing_ok=True)  # while still locked
    finally:
        os.close(fd)  # unlocks


def _check_replaceable(out: Path, files: Mapping[str, str], force: bool) -> set[str]:
    """What an earlier run generated in ``out`` (empty for a new or empty directory)."""
    if not out.exists():
        return set()
    if out.is_symlink():
        raise ValueError(f"out_dir: {out} is a symbolic link; give the directory itself")
    old = read_manifest(out)
    if old is None and any(out.iterdir()) and not force:
        raise ValueError(
            f"out_dir: {out} is not empty and no rbk-sym run wrote it (no {MANIFEST}); give a "
            "new or empty directory, or --force to add the generated files to it"
        )
    old = old or set()
    for d in sorted(_generated_dirs(set(files))):  # never write through, or over, these
        q = out / d
        if q.is_symlink() or (q.exists() and not q.is_dir()):
            raise ValueError(
                f"out_dir: {q} is {'a symbolic link' if q.is_symlink() else 'a file'} where "
                "the generated directory goes; refusing to replace it"
            )
    clash = sorted(r for r in files if os.path.lexists(out / r) and r not in old)
    if clash:
        raise ValueError(
            f"out_dir: {out / clash[0]} exists and was not generated by rbk-sym here "
            f"(not in {MANIFEST}); refusing to overwrite it"
        )
    return old


def _swap(out: Path, files: Mapping[str, str], old_files: set[str]) -> None:
    manifest = "# Files generated here by rbk-sym generate; the next run replaces only these.\n"
    staged = {**files, MANIFEST: manifest + "".join(f"{rel}\n" for rel in sorted(files))}
    staging = Path(tempfile.mkdtemp(prefix=f".{out.name}.rbk-staging-", dir=out.parent))
    try:
        write_files_atomically(staging, staged)
        staging.chmod(0o777 & ~umask())
        if not out.exists():
            os.rename(staging, out)
            return
        old = Path(tempfile.mkdtemp(prefix=f".{out.name}.rbk-old-", dir=out.parent))
        os.rmdir(old)  # a free name for the rename
        os.rename(out, old)
        os.rename(staging, out)
        _carry_user_files(old, out, old_files | set(files))
        (old / _CARRIED).touch()
        shutil.rmtree(old)
    finally:
        if staging.exists():
            shutil.rmtree(staging)
