"""Checks on the paths a run reads and writes, before any work is done.

Each failure is a ``ValueError`` that names the parameter (``out_dir``, ``csv``, ...) and the
rule, so a bad path is reported before a long computation, never as a traceback after it.
Inputs are read whole, as text, from regular files of bounded size.
"""

from __future__ import annotations

import os
import unicodedata
from collections.abc import Mapping
from pathlib import Path

from rbk_sym import temporaries

__all__ = [
    "MAX_INPUT_BYTES",
    "check_distinct",
    "check_input_file",
    "check_output_dir",
    "check_output_file",
    "read_input_text",
]

#: Largest input file read (vessel files and logs): 1 GiB.
MAX_INPUT_BYTES = 1 << 30


def _name(param: str, path: str | Path) -> Path:
    text = str(path)
    if not text:
        raise ValueError(f"{param}: must not be empty")
    if "\0" in text:
        raise ValueError(f"{param}: must not contain a NUL character")
    bad = next((ch for ch in text if unicodedata.category(ch) in ("Cc", "Cf")), None)
    if bad is not None:  # a newline or a bidi control would forge what is printed
        raise ValueError(
            f"{param}: must not contain the control or format character U+{ord(bad):04X}"
        )
    return Path(path)


def _check_length(param: str, p: Path) -> None:
    """Each component within NAME_MAX, the whole within PATH_MAX, of the nearest existing dir."""
    for part in p.parts:  # first: a too-long name makes even exists() fail
        if len(os.fsencode(part)) > _NAME_MAX:
            raise ValueError(f"{param}: the name {part[:40]!r}... is longer than {_NAME_MAX} bytes")
    base = _existing_ancestor(p)
    name_max = _pathconf(base, "PC_NAME_MAX", 255)
    path_max = _pathconf(base, "PC_PATH_MAX", 4096)
    for part in p.parts:
        if len(os.fsencode(part)) > name_max:
            raise ValueError(f"{param}: the name {part[:40]!r}... is longer than {name_max} bytes")
    if len(os.fsencode(str(p.absolute()))) >= path_max:
        raise ValueError(f"{param}: the path is longer than {path_max} bytes")


#: The common limit of one path component (bytes), before the file system is asked.
_NAME_MAX = 255


def _pathconf(p: Path, name: str, default: int) -> int:
    try:
        return int(os.pathconf(p, name))
    except (OSError, ValueError, AttributeError):
        return default


def _existing_ancestor(p: Path) -> Path:
    q = p.absolute()
    while not q.exists() and q != q.parent:
        q = q.parent
    return q


def _check_creatable(param: str, p: Path) -> None:
    """The directory that will hold ``p`` exists, or can be made, in a writable directory.

    For a directory too that is its parent: a tree is staged beside it and swapped in. Missing
    directories are made only inside the working directory (``scratch/out`` from a checkout);
    elsewhere (``/nonexistent/x.fmu``) they must exist, so a typo never makes a tree of its own.
    """
    if p.is_symlink() and not p.exists():
        raise ValueError(f"{param}: {p} is a dangling symbolic link")
    parent = p.absolute().parent
    base = _existing_ancestor(parent)
    if not base.is_dir():
        raise ValueError(f"{param}: {base} exists and is not a directory")
    cwd = Path.cwd().absolute()
    if base != parent and not (base == cwd or cwd in base.parents):
        raise ValueError(f"{param}: {parent} does not exist; rbk-sym makes missing directories "
                         "only inside the working directory: create it first")  # fmt: skip
    if not os.access(base, os.W_OK | os.X_OK):
        raise ValueError(f"{param}: {base} is not writable")
    try:  # what access() cannot tell: /proc, a read-only mount, a full quota
        temporaries.remove(temporaries.temporary_file(".rbk-sym-probe-", "", base))
    except OSError as e:
        raise ValueError(f"{param}: cannot create files in {base} ({e.strerror})") from None
    if p.is_dir() and not os.access(p, os.W_OK | os.X_OK):
        raise ValueError(f"{param}: {p} is not writable")


def check_output_dir(path: str | Path, param: str) -> Path:
    """A directory that exists or can be made, with a usable name."""
    p = _name(param, path)
    _check_length(param, p)
    if p.exists() and not p.is_dir():
        raise ValueError(f"{param}: {p} exists and is not a directory")
    _check_creatable(param, p)
    return p


def check_output_file(path: str | Path, param: str, suffix: str | None = None) -> Path:
    """A file that can be written (its directory exists or can be made); not a directory.

    ``suffix`` (``".png"``): the file's format, which its name must end in (case ignored).
    """
    p = _name(param, path)
    if str(path).endswith(("/", os.sep)):
        raise ValueError(f"{param}: {path} names a directory (it ends in /); give a file name")
    _check_length(param, p)
    if suffix is not None and p.suffix.lower() != suffix:
        raise ValueError(
            f"{param}: {p} must end in {suffix} (it is written as {suffix[1:].upper()})"
        )
    if p.is_dir():
        raise ValueError(f"{param}: {p} is a directory")
    if p.exists() and not p.is_file():
        raise ValueError(f"{param}: {p} exists and is not a regular file")
    _check_creatable(param, p)
    return p


def check_distinct(
    inputs: Mapping[str, str | Path | None], outputs: Mapping[str, str | Path | None]
) -> None:
    """No output is one of the inputs, nor another output (an input is never overwritten)."""
    seen: dict[str, str] = {}
    for param, path in inputs.items():
        if path:
            seen[os.path.realpath(path)] = param
    for param, path in outputs.items():
        if not path:
            continue
        real = os.path.realpath(path)
        if real in seen:
            raise ValueError(f"{param}: {path} is also {seen[real]}; refusing to overwrite it")
        seen[real] = param


def check_input_file(path: str | Path, param: str, limit: int = MAX_INPUT_BYTES) -> Path:
    """A regular file of at most ``limit`` bytes that can be read."""
    p = _name(param, path)
    try:
        st = p.stat()
    except OSError as e:
        raise ValueError(f"{param}: cannot read {p} ({e.strerror})") from None
    if not os.path.isfile(p):
        raise ValueError(f"{param}: {p} is not a regular file")
    if st.st_size > limit:
        raise ValueError(f"{param}: {p} is {st.st_size} bytes; the limit is {limit}")
    if not os.access(p, os.R_OK):
        raise ValueError(f"{param}: cannot read {p} (permission denied)")
    return p


def read_input_text(path: str | Path, param: str, limit: int = MAX_INPUT_BYTES) -> str:
    """The UTF-8 text of a regular file (a UTF-8 byte-order mark is accepted and dropped)."""
    p = check_input_file(path, param, limit)
    try:
        with open(p, "rb") as fh:
            data = fh.read(limit + 1)
    except OSError as e:
        raise ValueError(f"{param}: cannot read {p} ({e.strerror})") from None
    if len(data) > limit:
        raise ValueError(f"{param}: {p} is larger than {limit} bytes")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        raise ValueError(f"{param}: {p} is not UTF-8 text (byte {e.start})") from None
