"""Every temporary file and directory a run creates, recorded so a killed run's are removed.

A run keeps a journal (``$TMPDIR/rbk-sym-<uid>/<pid>.<token>.jsonl``, one JSON object a
line) and holds an exclusive ``flock`` on it while it lives. Each temporary is recorded
*before* it is created (its path) and again once it exists (its device and inode), with a
name no other file has (a random token, created with ``O_EXCL`` / ``mkdir``). A run that ends
in any way Python sees (success, error, SIGINT, SIGTERM, SIGHUP: :func:`raise_on_signals`)
removes what it left and its journal. After SIGKILL or a crash the journal stays, unlocked:
:func:`sweep`, at the start of the next run, removes the temporaries it lists, and only a
path that still is the recorded file (same device and inode), or an empty file or directory
the killed run was creating. Nothing the runs did not create is ever removed.

On a platform without ``fcntl`` (Windows) the journal is not written; the run still removes
its own temporaries as it ends.
"""

from __future__ import annotations

import atexit
import contextlib
import json
import os
import secrets
import shutil
import signal
import stat
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path
from types import FrameType

try:
    import fcntl
except ImportError:  # not on Windows
    fcntl = None  # type: ignore[assignment]

__all__ = [
    "Interrupted",
    "also_may_be",
    "finish",
    "forget",
    "journal_dir",
    "lock_intent",
    "lock_taken",
    "pending",
    "raise_on_signals",
    "remove",
    "signals_arrived",
    "sweep",
    "temporary_dir",
    "temporary_directory",
    "temporary_file",
    "temporary_name",
]

#: Temporaries of this process not yet removed or put in place: path -> (dev, ino) pairs.
_live: dict[str, list[tuple[int, int]]] = {}
_restore: dict[str, str] = {}  # temporary_name's path -> the original it holds
_journal_at_exit: list[bool] = []
_journal: list[tuple[int, str]] = []  # the open, locked journal (descriptor, path) once made


def journal_dir() -> Path:
    """``$TMPDIR/rbk-sym-<uid>``, private to the user (created 0700, refused if not theirs)."""
    uid = os.getuid() if hasattr(os, "getuid") else 0
    d = Path(tempfile.gettempdir()) / f"rbk-sym-{uid}"
    with contextlib.suppress(FileExistsError):
        d.mkdir(mode=0o700)
    st = os.lstat(d)
    if not stat.S_ISDIR(st.st_mode) or (hasattr(os, "getuid") and st.st_uid != uid):
        raise OSError(f"{d}: not a directory of this user; remove it")
    return d


def _record(entry: dict[str, object]) -> None:
    if not _journal_at_exit:  # the run removes its own temporaries as it ends, journal or not
        atexit.register(finish)
        _journal_at_exit.append(True)
    if fcntl is None:
        return
    if not _journal:
        d = journal_dir()
        name = d / f"{os.getpid()}.{secrets.token_hex(4)}.jsonl"
        fd = os.open(name, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_APPEND, 0o600)
        fcntl.flock(fd, fcntl.LOCK_EX)
        _journal.append((fd, str(name)))
    os.write(_journal[0][0], (json.dumps(entry) + "\n").encode())


def _ident(path: str) -> tuple[int, int]:
    st = os.lstat(path)
    return st.st_dev, st.st_ino


def _create(parent: Path, prefix: str, suffix: str, make: Callable[[str], None]) -> Path:
    for _ in range(100):
        path = str(parent.absolute() / f"{prefix}{secrets.token_hex(6)}{suffix}")
        _record({"intent": path})
        try:
            make(path)
        except FileExistsError:
            continue
        _live[path] = [_ident(path)]
        _record({"path": path, "ids": _live[path]})
        return Path(path)
    raise FileExistsError(f"{parent}: no free temporary name with prefix {prefix}")


def temporary_dir(prefix: str, dir: str | Path | None = None) -> Path:
    """A new empty directory (0700) named ``prefix<token>`` in ``dir`` (default ``$TMPDIR``)."""
    parent = Path(dir) if dir is not None else Path(tempfile.gettempdir())
    return _create(parent, prefix, "", lambda p: os.mkdir(p, 0o700))


def temporary_file(prefix: str, suffix: str, dir: str | Path) -> Path:
    """A new empty file (0600) named ``prefix<token>suffix`` in ``dir``."""

    def make(p: str) -> None:
        os.close(os.open(p, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600))

    return _create(Path(dir), prefix, suffix, make)


def temporary_name(prefix: str, dir: str | Path, restore: str | Path) -> Path:
    """A free name in ``dir`` for ``restore`` to be renamed to, and back if the run dies.

    The caller renames ``restore`` to the returned name and calls :func:`forget` once it may
    be removed; a sweep finding ``restore`` missing renames it back instead of removing it.
    """
    path = _create(Path(dir), prefix, "", lambda p: os.mkdir(p, 0o700))
    os.rmdir(path)
    _restore[str(path)] = str(Path(restore).absolute())
    _live[str(path)] = [_ident(str(restore))]
    _record({"path": str(path), "ids": _live[str(path)], "restore": str(Path(restore).absolute())})
    return path


def also_may_be(path: str | Path, other: str | Path) -> None:
    """``path`` may next hold what ``other`` holds now (a rename exchange is coming)."""
    p = str(Path(path).absolute())
    _live[p] = [*_live.get(p, []), _ident(str(other))]
    _record({"path": p, "ids": _live[p]})


def lock_intent(path: str | Path) -> None:
    """Record that the lock file ``path`` is about to be opened (maybe created) and locked."""
    _record({"intent": str(Path(path).absolute()), "lock": True})


def lock_taken(path: str | Path, fd: int) -> None:
    """Record that this run holds the ``flock`` of the lock file ``path`` (open as ``fd``).

    A sweep finding it left by a dead run removes it the way its holder would: locked, then
    unlinked.
    """
    p = str(Path(path).absolute())
    st = os.fstat(fd)
    _live[p] = [(st.st_dev, st.st_ino)]
    _record({"path": p, "ids": _live[p], "lock": True})


def forget(path: str | Path) -> None:
    """``path`` is no longer a temporary: it was removed, or renamed into place."""
    p = str(Path(path).absolute())
    if _live.pop(p, None) is not None:
        _record({"done": p})


def pending() -> set[str]:
    """The absolute paths of this run's temporaries still to be removed or put in place."""
    return set(_live)


def _remove(path: str) -> None:
    if os.path.isdir(path) and not os.path.islink(path):
        shutil.rmtree(path, ignore_errors=True)
    else:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(path)


def remove(path: str | Path) -> None:
    """Remove the temporary ``path`` (a tree or a file) and forget it.

    One made by :func:`temporary_name` whose original is missing is renamed back instead.
    """
    p = str(Path(path).absolute())
    back = _restore.pop(p, None)
    if back is not None and os.path.lexists(p) and not os.path.lexists(back):
        os.rename(p, back)
    else:
        _remove(p)
    forget(path)


@contextlib.contextmanager
def temporary_directory(prefix: str) -> Iterator[Path]:
    """A temporary directory in ``$TMPDIR`` for the ``with`` block, recorded in the journal."""
    d = temporary_dir(prefix)
    try:
        yield d
    finally:
        remove(d)


def finish() -> None:
    """Remove what this run left, then its journal (done at exit)."""
    for path in list(_live):
        remove(path)
    while _journal:
        fd, name = _journal.pop()
        with contextlib.suppress(OSError):
            os.unlink(name)
        with contextlib.suppress(OSError):
            os.close(fd)


def _undo(lines: list[str]) -> None:
    """Remove (or rename back) what a dead run's journal lists as still temporary."""
    intents: set[str] = set()
    locks: set[str] = set()
    live: dict[str, dict[str, object]] = {}
    for line in lines:
        try:
            e = json.loads(line)
        except ValueError:  # the last line, cut by the kill
            continue
        if "intent" in e and e.get("lock"):
            locks.add(e["intent"])
        elif "intent" in e:
            intents.add(e["intent"])
        elif "done" in e:
            intents.discard(e["done"])
            live.pop(e["done"], None)
        elif "path" in e:
            intents.discard(e["path"])
            live[e["path"]] = e
    for path, e in live.items():
        try:
            now = _ident(path)
        except OSError:
            now = None
        if e.get("lock"):
            _unlock_stale(path, e)
            continue
        restore = e.get("restore")
        if isinstance(restore, str) and now is not None and not os.path.lexists(restore):
            os.rename(path, restore)  # killed between the two renames of a swap
            continue
        if now is not None and list(now) in [list(i) for i in e["ids"]]:  # type: ignore[attr-defined]
            _remove(path)
    for path in locks - set(live):
        _unlock_stale(path, None)
    for path in intents:  # created, maybe, but not yet recorded: only if still empty
        with contextlib.suppress(OSError):
            if os.path.isdir(path) and not os.path.islink(path):
                os.rmdir(path)
            elif os.path.isfile(path) and os.path.getsize(path) == 0:
                os.unlink(path)


def _unlock_stale(path: str, e: dict[str, object] | None) -> None:
    """Remove a dead run's lock file, unless a live run holds it (or it is another file now).

    Without ``e`` (the dead run was opening it) any lock file no one holds: a run that opened
    it but has not yet locked it finds it gone after locking, and says the output is busy.
    """
    try:
        fd = os.open(path, os.O_RDWR | os.O_NOFOLLOW)
    except OSError:
        return
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        st = os.fstat(fd)
        if e is None or [st.st_dev, st.st_ino] in [list(i) for i in e["ids"]]:  # type: ignore[attr-defined]
            os.unlink(path)  # while locked, as its holder does; no one holds it
    except OSError:  # held: a live run took it over
        pass
    finally:
        os.close(fd)


def sweep() -> None:
    """Remove the temporaries of runs that died without removing them (SIGKILL, a crash)."""
    if fcntl is None:
        return
    try:
        d = journal_dir()
        names = sorted(d.glob("*.jsonl"))
    except OSError:
        return
    for name in names:
        try:
            fd = os.open(name, os.O_RDONLY | os.O_NOFOLLOW)
        except OSError:
            continue
        try:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                continue  # its run is alive
            if not os.path.exists(name) or os.stat(name).st_ino != os.fstat(fd).st_ino:
                continue  # another sweep got it first
            with os.fdopen(os.dup(fd), encoding="utf-8", errors="replace") as fh:
                _undo(fh.read().splitlines())
            name.unlink(missing_ok=True)
        finally:
            os.close(fd)


class Interrupted(KeyboardInterrupt):
    """A signal that ends the run (SIGTERM, SIGHUP); ``signum`` gives the exit status 128 + it."""

    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


#: The signals that arrived, in order: CasADi turns an exception raised inside its evaluation
#: into a failure of its own ("rhs failed: KeyboardInterrupt"), which must not be reported as one
_ARRIVED: list[int] = []


def _raise(signum: int, frame: FrameType | None) -> None:
    _ARRIVED.append(signum)
    raise Interrupted(signum)


def signals_arrived() -> tuple[int, ...]:
    """The SIGTERMs and SIGHUPs this process received, in order (their exceptions may be lost)."""
    return tuple(_ARRIVED)


def raise_on_signals() -> None:
    """Make SIGTERM and SIGHUP unwind like SIGINT, so ``finally`` blocks remove temporaries."""
    for name in ("SIGTERM", "SIGHUP"):
        sig = getattr(signal, name, None)
        if sig is not None and signal.getsignal(sig) == signal.SIG_DFL:
            signal.signal(sig, _raise)
