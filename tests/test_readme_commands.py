"""Every shell command of the README runs as written and writes only under ``scratch/``.

The commands run in a fresh directory, in order (later ones read what earlier ones wrote), with
this interpreter's ``rbk-sym`` first on PATH; ``scratch/`` is ignored by git, so run from a
checkout they leave ``git status`` clean.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
from support import ROOT

#: The setup of the first line (a venv, the install) and the test command are CI's own steps.
SETUP = ("python3 -m venv", ". .venv/bin/activate", "pip install", "python -m pytest")


def readme_commands() -> list[str]:
    """The README's ``sh`` commands, setup steps left out; not the synopses (``[--flag ...]``)."""
    text = (ROOT / "README.md").read_text()
    out = []
    for block in re.findall(r"```sh\n(.*?)```", text, re.S):
        for line in block.splitlines():
            if not line.strip() or line.startswith((" ", "#")) or re.search(r"\[--\w", line):
                continue
            for part in line.split("  #")[0].split("&&"):
                if part.strip() and not part.strip().startswith(SETUP):
                    out.append(part.strip())
    return out


def test_the_readme_writes_only_under_an_ignored_scratch_directory() -> None:
    cmds = readme_commands()
    assert len(cmds) >= 12
    for cmd in cmds:
        for opt in re.findall(r"--(?:out|plot|log|csv) (\S+)", cmd):
            assert opt.startswith("scratch/"), cmd
    assert "/scratch/" in (ROOT / ".gitignore").read_text().splitlines()


@pytest.mark.slow
@pytest.mark.needs_cc(tools=("cmake", "arm-none-eabi-gcc", "qemu-system-arm"))
@pytest.mark.needs_octave
def test_every_readme_command_runs_as_written(tmp_path: Path) -> None:
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"}
    for cmd in readme_commands():
        r = subprocess.run(cmd, shell=True, cwd=tmp_path, env=env, capture_output=True, text=True,
                           check=False)  # fmt: skip
        assert r.returncode == 0, f"{cmd}\n{r.stderr[-2000:]}"
        assert "Traceback" not in r.stderr, cmd
    assert sorted(p.name for p in tmp_path.iterdir()) == ["scratch"]
    ours = tmp_path / "scratch" / "generated"  # the first line: what generated/ holds
    files = sorted(p.relative_to(ours) for p in ours.rglob("*") if p.is_file())
    assert files == sorted(
        p.relative_to(ROOT / "generated") for p in (ROOT / "generated").rglob("*") if p.is_file()
    )
    assert all((ours / f).read_bytes() == (ROOT / "generated" / f).read_bytes() for f in files)
    assert not list(tmp_path.rglob("*.rbk-sym.lock"))  # no lock is left behind


def readme_outputs() -> list[list[tuple[str, list[str]]]]:
    """The README's output blocks (```` ```text ````): per block, its ``$`` commands, each with
    the lines it prints there (``...`` elides lines)."""
    text = (ROOT / "README.md").read_text()
    out = []
    for block in re.findall(r"```text\n(.*?)```", text, re.S):
        runs: list[tuple[str, list[str]]] = []
        for line in block.splitlines():
            if line.startswith("$ "):
                runs.append((line[2:], []))
            else:
                assert runs, f"an output block starts with its command ($ ...): {block[:60]!r}"
                runs[-1][1].append(line.rstrip())
        out.append(runs)
    return out


def test_the_readme_has_output_blocks() -> None:
    blocks = readme_outputs()
    assert len(blocks) >= 2 and all(cmd.startswith("rbk-sym ") for b in blocks for cmd, _ in b)


@pytest.mark.slow
@pytest.mark.parametrize("k", range(len(readme_outputs())))
def test_every_readme_output_block_is_what_its_commands_print(k: int, tmp_path: Path) -> None:
    """Each block's commands run in a fresh directory, in order; the lines it quotes (``...``
    for lines left out) are the command's output there, in order and exactly."""
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"}
    for cmd, want in readme_outputs()[k]:
        r = subprocess.run(cmd, shell=True, cwd=tmp_path, env=env, capture_output=True, text=True,
                           check=False)  # fmt: skip
        assert r.returncode == 0, f"{cmd}\n{r.stderr[-2000:]}"
        got = [ln.rstrip() for ln in r.stdout.splitlines()]
        at = 0
        for line in want:
            if line == "...":
                continue
            assert line in got[at:], f"{cmd}: the README quotes {line!r}; it prints:\n{r.stdout}"
            at = got.index(line, at) + 1
