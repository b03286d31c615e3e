"""The README's commands, read once for the tests and for ``docs/figures.py``.

- ``sh`` blocks: the commands a user types, run in order in a fresh directory (each block
  alone: a block reads only what its own commands write, under ``scratch/``);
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


def sh_blocks(text: str | None = None) -> list[list[str]]:
    """The ``sh`` blocks, each its commands (setup steps and synopses ``[--flag ...]`` left out)."""
    text = (ROOT / "README.md").read_text() if text is None else text
    out = []
    for block in re.findall(r"```sh\n(.*?)```", text, re.S):
        cmds = []
        for line in block.splitlines():
            if not line.strip() or line.startswith((" ", "#")) or re.search(r"\[--\w", line):
                continue
            for part in line.split("  #")[0].split("&&"):
                if part.strip() and not part.strip().startswith(SETUP):
                    cmds.append(part.strip())
        if cmds:
            out.append(cmds)
    return out


def output_blocks(text: str | None = None) -> list[list[tuple[str, list[str]]]]:
    """The ``text`` blocks: per block, its ``$`` commands, each with the lines quoted after it."""
    text = (ROOT / "README.md").read_text() if text is None else text
    out = []
    for block in re.findall(r"```text\n(.*?)```", text, re.S):
        runs: list[tuple[str, list[str]]] = []
        for line in block.splitlines():
            if line.startswith("$ "):
                runs.append((line[2:], []))
            elif not runs:
                raise ValueError(f"README: an output block starts with its command: {block[:60]!r}")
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
                    raise ValueError(f"README: scratch/{name} is drawn twice")
                found[name] = k
    return found


def run(cmd: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    """``cmd`` by the shell in ``cwd``, this interpreter's ``rbk-sym`` first on PATH."""
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"}
    return subprocess.run(cmd, shell=True, cwd=cwd, env=env, capture_output=True, text=True,
                          check=False)  # fmt: skip
