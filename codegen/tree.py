"""The output tree of ``rbk-sym generate``, ``mpc-c`` and ``mex``, replaced as a whole.

A run builds the new tree in a staging directory beside ``DIR``, gives it hard links to the
user's own files in ``DIR`` (anything the manifest of the earlier run does not list), and
swaps it in with one atomic exchange of the two names (Linux ``renameat2(RENAME_EXCHANGE)``,
macOS ``renamex_np(RENAME_SWAP)``), under a lock; then the old tree, now at the staging name,
is removed. At every instant ``DIR`` is the old tree or the new one, whole, with the user's
files: never a mix of two runs, never missing. Where the system or file system has no
exchange, two renames are used and a run killed between them has its old tree renamed back
by the next run.

Beside ``DIR`` while a run is under way: ``.DIR.rbk-sym.lock`` and ``.DIR.rbk-staging-<token>``,
a name unique to the run and recorded in its journal (:mod:`rbk_sym.temporaries`). A run
that ends in any way Python sees removes both; after SIGKILL, the next rbk-sym run removes
the staging directory (only the one the killed run made) and reuses the lock. Links in the
old tree are never followed.
"""

from __future__ import annotations

import ctypes
import errno
import os
import shutil
import struct
import sys
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path

try:
    import fcntl
except ImportError:  # not on Windows
    fcntl = None  # type: ignore[assignment]

from filelock import FileLock, Timeout

from rbk_sym import temporaries
from rbk_sym.io.atomic import umask
from rbk_sym.io.paths import check_output_dir
from rbk_sym.temporaries import sweep

__all__ = ["MANIFEST", "check_tree", "read_manifest", "write_tree"]

MANIFEST = ".rbk-sym-manifest"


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


def _link_user_files(old: Path, new: Path, generated: set[str]) -> None:
    """Give ``new`` a hard link to each file the user put in ``old`` (not generated, not ours).

    Directories are made anew with the user's modes; ``old`` is not changed, so it stays whole
    until the exchange. A file that cannot be linked (immutable, another file system) is refused.
    """
    dirs = _generated_dirs(generated)
    made: list[tuple[Path, Path]] = []
    for dirpath, dirnames, filenames in os.walk(old):  # does not descend into links
        base = Path(dirpath)
        rel_dir = base.relative_to(old)
        for name in [*dirnames, *filenames]:
            rel = str(rel_dir / name) if str(rel_dir) != "." else name
            src = base / name
            if rel in generated or rel == MANIFEST:
                continue
            if rel in dirs:  # a generated directory: walk into it; a link there is dropped
                if src.is_symlink():
                    dirnames.remove(name)
                continue
            target = new / rel
            if os.path.lexists(target):  # the clash check keeps the new tree off user files
                if name in dirnames:
                    dirnames.remove(name)
                continue
            target.parent.mkdir(parents=True, exist_ok=True)
            if name in dirnames and not src.is_symlink():
                target.mkdir()
                made.append((src, target))
                continue
            try:
                os.link(src, target, follow_symlinks=False)
            except OSError as e:
                raise ValueError(
                    f"out_dir: cannot carry your file {src} into the new tree ({e.strerror}); "
                    "nothing was changed"
                ) from None
    for src, target in reversed(made):  # deepest first, once they are filled
        shutil.copystat(src, target, follow_symlinks=False)


#: ``FS_IOC_GETFLAGS`` and its immutable and append-only bits (linux/fs.h).
_FS_IOC_GETFLAGS, _FS_NO_UNLINK = 0x80086601, 0x10 | 0x20


def _unremovable(path: Path) -> str | None:
    """Why ``path`` could not be removed from its directory, or None."""
    if fcntl is None or not sys.platform.startswith("linux") or path.is_symlink():
        return None
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK)
    except OSError:
        return None
    try:
        flags = struct.unpack("l", fcntl.ioctl(fd, _FS_IOC_GETFLAGS, b"\0" * 8))[0]
    except OSError:
        return None
    finally:
        os.close(fd)
    return "immutable or append-only" if flags & _FS_NO_UNLINK else None


def _check_removable(old: Path) -> None:
    """Refuse, before the swap, an old tree that could not be removed after it."""
    uid = os.geteuid() if hasattr(os, "geteuid") else 0
    for dirpath, dirnames, filenames in os.walk(old):
        base = Path(dirpath)
        for name in [*dirnames, *filenames]:
            why = _unremovable(base / name)
            if why is None and uid != 0 and not os.access(base, os.W_OK | os.X_OK):
                if os.stat(base).st_uid != uid:
                    why = "in a directory you may not write"
            if why:
                raise ValueError(
                    f"out_dir: {base / name} is {why}; the old tree could not be removed, "
                    "nothing was changed"
                )


def _rmtree(path: Path) -> None:
    """Remove the old tree, making its read-only directories writable first (they are ours now)."""

    def retry(func: object, p: str, _exc: object) -> None:
        parent = os.path.dirname(p)
        os.chmod(parent, os.stat(parent).st_mode | 0o700)
        func(p)  # type: ignore[operator]

    for dirpath, dirnames, _ in os.walk(path):
        for d in dirnames:
            q = os.path.join(dirpath, d)
            if not os.path.islink(q):
                os.chmod(q, os.stat(q).st_mode | 0o700)
    shutil.rmtree(path, onerror=retry)


def _exchange(a: Path, b: Path) -> bool:
    """Swap the names ``a`` and ``b`` atomically; False where the system cannot."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        if sys.platform.startswith("linux"):
            ok = libc.renameat2(-100, os.fsencode(a), -100, os.fsencode(b), 2)  # AT_FDCWD, EXCHANGE
        elif sys.platform == "darwin":
            ok = libc.renamex_np(os.fsencode(a), os.fsencode(b), 2)  # RENAME_SWAP
        else:
            return False
    except (AttributeError, OSError):  # no such function in this C library
        return False
    if ok == 0:
        return True
    err = ctypes.get_errno()
    if err in (errno.ENOSYS, errno.EINVAL, errno.ENOTSUP, errno.EOPNOTSUPP):
        return False
    raise OSError(err, os.strerror(err), str(b))


def check_tree(
    out_dir: str | Path, *, force: bool = False, inputs: Mapping[str, str | Path | None] = {}
) -> Path:
    """``out_dir`` checked as :func:`write_tree` does before it knows the files.

    A usable directory name, not the current directory, not a link, not a foreign
    non-empty directory (unless ``force``); no file of ``inputs`` (parameter -> path) is one
    the earlier run generated there (the new tree replaces those).
    """
    out = _checked_path(out_dir)
    old = _check_replaceable(out, {}, force)
    real = Path(os.path.realpath(out))
    for param, path in inputs.items():
        if not path or not os.path.exists(path):
            continue
        inside = Path(os.path.realpath(path))
        if inside.is_relative_to(real) and str(inside.relative_to(real)) in old | {MANIFEST}:
            raise ValueError(
                f"{param}: {path} is a file generated in {out}, which this run replaces; "
                "copy it out first"
            )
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
    sweep()  # a killed run's staging directory
    with _run_lock(out):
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
    temporaries.lock_intent(path)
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
        temporaries.lock_taken(path, fd)
        try:
            yield
        finally:
            path.unlink(missing_ok=True)  # while still locked
            temporaries.forget(path)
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
    staging = temporaries.temporary_dir(f".{out.name}.rbk-staging-", out.parent)
    try:
        _write_new(staging, staged)
        if not out.exists():
            staging.chmod(0o777 & ~umask())
            os.rename(staging, out)
            temporaries.forget(staging)
            return
        _link_user_files(out, staging, old_files | set(files))
        _check_removable(out)
        shutil.copystat(out, staging)  # the directory keeps its mode
        temporaries.also_may_be(staging, out)
        if _exchange(staging, out):
            _rmtree(staging)  # the old tree now
            temporaries.forget(staging)
            return
        old = temporaries.temporary_name(f".{out.name}.rbk-old-", out.parent, restore=out)
        os.rename(out, old)
        os.rename(staging, out)
        temporaries.forget(staging)
        _rmtree(old)
        temporaries.forget(old)
    finally:
        if os.path.lexists(staging) and str(staging.absolute()) in temporaries.pending():
            _rmtree(staging)
            temporaries.forget(staging)


def _write_new(root: Path, files: Mapping[str, str]) -> None:
    """Write ``files`` into the fresh directory ``root`` (which only this run knows)."""
    mode = 0o666 & ~umask()
    for rel, text in files.items():
        target = root / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        fd = os.open(target, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW, mode)
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
