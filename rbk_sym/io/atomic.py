"""Write files so that a failed or interrupted run leaves the previous ones whole.

Each file is written to a temporary beside its target (a name unique to the run, recorded in
the run's journal, :mod:`rbk_sym.temporaries`) and renamed into place only when complete.
"""

from __future__ import annotations

import os
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path

from rbk_sym import temporaries as journal

__all__ = ["atomic_file", "umask", "write_files_atomically"]


def write_files_atomically(out_dir: str | Path, files: Mapping[str, str]) -> list[Path]:
    """Write ``files`` (relative path -> text) under ``out_dir``.

    Everything is first written to temporary files beside the targets; only when all are
    written are they moved into place with ``os.replace`` (atomic per file). Files not named
    are never touched.
    """
    out = Path(out_dir)
    staged: list[tuple[Path, Path]] = []
    try:
        for rel, text in files.items():
            target = out / rel
            target.parent.mkdir(parents=True, exist_ok=True)
            tmp = journal.temporary_file(f".{target.name}.rbk-", ".tmp", target.parent)
            staged.append((tmp, target))
            with open(tmp, "w", encoding="utf-8", newline="\n") as fh:
                fh.write(text)
            os.chmod(tmp, 0o666 & ~umask())  # created 0600; give what open() would
        for tmp, target in staged:
            os.replace(tmp, target)
            journal.forget(tmp)
    finally:
        for tmp, _ in staged:
            if str(tmp) in journal.pending():  # not renamed into place
                journal.remove(tmp)
    return [t for _, t in staged]


@contextmanager
def atomic_file(target: str | Path) -> Iterator[Path]:
    """A temporary path beside ``target`` to write; renamed onto it if the block ends well."""
    p = Path(target)
    p.parent.mkdir(parents=True, exist_ok=True)
    tmp = journal.temporary_file(f".{p.name}.rbk-", ".tmp", p.parent)
    try:
        yield tmp
        os.chmod(tmp, 0o666 & ~umask())
        os.replace(tmp, p)
        journal.forget(tmp)
    finally:
        if str(tmp) in journal.pending():
            journal.remove(tmp)


def umask() -> int:
    """The process umask (read by setting and restoring it)."""
    mask = os.umask(0)
    os.umask(mask)
    return mask
