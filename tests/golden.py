"""Golden files: compare a rendered tree with the committed one, or rewrite it when asked.

On a mismatch the failure shows a unified diff of each differing file and says how to update:
``rbk-sym generate`` (the committed ``generated/`` is its output) or ``pytest --update-goldens``.
"""

from __future__ import annotations

import difflib
import shutil
from pathlib import Path

UPDATE_HINT = (
    "update with `rbk-sym generate` (from the repository root) or `pytest --update-goldens`"
)
#: Lines of diff shown per file; the rest is counted.
MAX_DIFF_LINES = 60


def _tree(d: Path) -> dict[str, bytes]:
    return {str(p.relative_to(d)): p.read_bytes() for p in sorted(d.rglob("*")) if p.is_file()}


def _diff(rel: str, old: bytes, new: bytes) -> str:
    try:
        a, b = old.decode().splitlines(keepends=True), new.decode().splitlines(keepends=True)
    except UnicodeDecodeError:
        return f"{rel}: binary files differ\n"
    lines = list(difflib.unified_diff(a, b, f"golden/{rel}", f"rendered/{rel}"))
    shown = "".join(lines[:MAX_DIFF_LINES])
    more = len(lines) - MAX_DIFF_LINES
    return shown + (f"... ({more} more diff lines)\n" if more > 0 else "")


def compare_or_update_directory(rendered: Path, golden: Path, update: bool) -> None:
    """Assert ``rendered`` equals ``golden`` file by file; with ``update``, replace ``golden``."""
    new, old = _tree(rendered), _tree(golden)
    if new == old:
        return
    if update:
        shutil.rmtree(golden)
        shutil.copytree(rendered, golden)
        return
    report = []
    for rel in sorted(set(new) | set(old)):
        if rel not in old:
            report.append(f"{rel}: rendered, but not in the goldens\n")
        elif rel not in new:
            report.append(f"{rel}: in the goldens, but no longer rendered\n")
        elif new[rel] != old[rel]:
            report.append(_diff(rel, old[rel], new[rel]))
    raise AssertionError(f"{golden} is stale; {UPDATE_HINT}\n" + "".join(report))


def compare_or_update_text(rendered: str, golden: Path, update: bool) -> None:
    """Assert the file ``golden`` holds ``rendered``; with ``update``, rewrite it."""
    old = golden.read_text() if golden.exists() else ""
    if rendered == old:
        return
    if update:
        golden.write_text(rendered)
        return
    raise AssertionError(
        f"{golden} is stale; {UPDATE_HINT}\n" + _diff(golden.name, old.encode(), rendered.encode())
    )
