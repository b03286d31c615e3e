"""The commands of the README and of the site's pages, read once for the tests and figures.

The pages are README.md, then every Markdown page under ``docs/`` (:func:`pages`; those the
site's build writes, the API and command-line references, hold no commands). In each:

- ``sh`` blocks: the commands a user types, run in order in a fresh directory (each block
  alone: a block reads only what its own commands write, under ``scratch/``), after writing
  the files the page shows above it (``<!-- file: scratch/NAME -->`` over a code block);
- ``python`` blocks: examples, each run (``python -``) with the ``sh`` block before it;
- ``text`` blocks: ``$ command`` lines, each followed by lines it prints (``...`` elides);
- figures: a command with ``--plot scratch/NAME.png`` draws ``docs/NAME.png``.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
#: The setup of the first line (a venv, the install) and the test command are CI's own steps.
SETUP = ("python3 -m venv", ". .venv/bin/activate", "pip install", "python -m pytest")
#: Where a command draws a figure of docs/
FIGURE = re.compile(r"--plot scratch/([\w-]+\.png)")


#: The pages the build writes (docs/.gitignore): rendered from the parsers and ``__all__``
WRITTEN = ("reference/api", "reference/cli", "_build")


def pages() -> list[Path]:
    """README.md, then the site's Markdown pages in path order."""
    docs = sorted(p for p in (ROOT / "docs").rglob("*.md")
                  if not str(p.relative_to(ROOT / "docs")).startswith(WRITTEN))  # fmt: skip
    return [ROOT / "README.md", *docs]


#: An ``sh`` block; a file a page shows (``<!-- file: PATH -->`` over a code block), which the
#: page's next ``sh`` block writes before its commands; or a ``python`` example, which runs
#: after the page's last ``sh`` block before it (with what that wrote), or first in the next
_BLOCK = re.compile(
    r"<!-- file: (\S+) -->\n```\w*\n(.*?)```|```sh\n(.*?)```|```python\n(.*?)```", re.S
)


def _heredoc(cmd: str, text: str) -> str:
    """``cmd`` reading ``text`` on its standard input, as the shell writes it."""
    return f"{cmd} <<'RBK_EOF'\n{text}RBK_EOF"


def _blocks(text: str) -> list[list[str]]:
    """The commands of each ``sh`` block of one page: its files and examples with them."""
    out: list[list[str]] = []
    pending: list[str] = []
    for m in _BLOCK.finditer(text):
        if m[1]:
            pending.append(_heredoc(f'mkdir -p "$(dirname {m[1]})" && cat > {m[1]}', m[2]))
        elif m[4] is not None:
            example = _heredoc("python -", m[4])
            (out[-1] if out else pending).append(example)
        elif cmds := _cmds(m[3]):
            out.append(pending + cmds)
            pending = []
    if any(not c.startswith("python -") for c in pending):
        raise ValueError(f"docs: no sh block follows the file of {pending[0].splitlines()[0]!r}")
    return out + ([pending] if pending else [])


def block_pages() -> list[str]:
    """The page of each of :func:`sh_blocks`'s blocks (relative to the repository)."""
    return [str(p.relative_to(ROOT)) for p in pages() for _ in _blocks(p.read_text())]


def sh_blocks(text: str | None = None) -> list[list[str]]:
    """The ``sh`` blocks, each its commands (setup steps and synopses ``[--flag ...]`` left out).

    Every page's, in :func:`pages`' order, or ``text``'s.
    """
    if text is not None:
        return _blocks(text)
    return [b for p in pages() for b in _blocks(p.read_text())]


def _cmds(block: str) -> list[str]:
    """A block's commands."""
    cmds = []
    for line in block.splitlines():
        if not line.strip() or line.startswith((" ", "#")) or re.search(r"\[--\w", line):
            continue
        for part in line.split("  #")[0].split("&&"):
            if part.strip() and not part.strip().startswith(SETUP):
                cmds.append(part.strip())
    return cmds


def output_pages() -> list[str]:
    """The page of each of :func:`output_blocks`' blocks (relative to the repository)."""
    return [str(p.relative_to(ROOT)) for p in pages() for _ in output_blocks(p.read_text())]


def output_blocks(text: str | None = None) -> list[list[tuple[str, list[str]]]]:
    """The ``text`` blocks: per block, its ``$`` commands, each with the lines quoted after it."""
    if text is None:
        return [b for p in pages() for b in output_blocks(p.read_text())]
    out = []
    for block in re.findall(r"```text\n(.*?)```", text, re.S):
        runs: list[tuple[str, list[str]]] = []
        for line in block.splitlines():
            if line.startswith("$ "):
                runs.append((line[2:], []))
            elif not runs:
                raise ValueError(f"docs: an output block starts with its command: {block[:60]!r}")
            else:
                runs[-1][1].append(line.rstrip())
        out.append(runs)
    return out


def figures() -> dict[str, int]:
    """Each figure a command draws, and the index of its ``sh`` block."""
    found: dict[str, int] = {}
    for k, block in enumerate(sh_blocks()):
        for cmd in block:
            for name in FIGURE.findall(cmd):
                if name in found:
                    raise ValueError(f"docs: scratch/{name} is drawn twice")
                found[name] = k
    return found


def run(cmd: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    """``cmd`` by the shell in ``cwd``, this interpreter's ``rbk-sym`` first on PATH."""
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"}
    return subprocess.run(cmd, shell=True, cwd=cwd, env=env, capture_output=True, text=True,
                          check=False)  # fmt: skip
