"""Write a set of files so that a failed or interrupted run leaves the previous ones whole."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Mapping
from pathlib import Path

__all__ = ["umask", "write_files_atomically"]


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
            fd, name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
            staged.append((Path(name), target))
            try:
                fh = os.fdopen(fd, "w", encoding="utf-8", newline="\n")
            except BaseException:
                os.close(fd)
                raise
            with fh:
                fh.write(text)
            os.chmod(name, 0o666 & ~umask())  # mkstemp makes 0600; give what open() would
        for tmp, target in staged:
            os.replace(tmp, target)
    finally:
        for tmp, _ in staged:
            if tmp.exists():
                tmp.unlink()
    return [t for _, t in staged]


def umask() -> int:
    """The process umask (read by setting and restoring it)."""
    mask = os.umask(0)
    os.umask(mask)
    return mask
