"""Every command of the README and of the site's pages runs as written, prints what the page
quotes, draws the figure it shows, and writes only under ``scratch/``.

Each ``sh`` block runs in a fresh directory, its commands in order (later ones read what earlier
ones wrote; the files its page shows above it written first), with this interpreter's
``rbk-sym`` first on PATH (:mod:`readme`, in ``docs/``); ``scratch/`` is ignored by git, so run
from a checkout they leave ``git status`` clean. A ``text`` block quoting the commands of an
``sh`` block is checked on that block's run; a figure ``docs/NAME.png`` is the plot a command
writes to ``scratch/NAME.png``, or one of ``docs/diagrams.py``'s pictures.
"""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import pytest
from readme_claims import CLAIMS
from support import ROOT

_spec = importlib.util.spec_from_file_location("readme", ROOT / "docs" / "readme.py")
assert _spec and _spec.loader
readme = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(readme)
_spec = importlib.util.spec_from_file_location("diagrams", ROOT / "docs" / "diagrams.py")
assert _spec and _spec.loader
diagrams = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(diagrams)

#: RMS difference (0-255 grey levels) allowed for font rendering across machines.
FIGURE_TOL = 2.0
BLOCKS = readme.sh_blocks()
OUTPUTS = readme.output_blocks()
BLOCK_PAGES, OUTPUT_PAGES = readme.block_pages(), readme.output_pages()
#: Each block's test id: its page and its index on that page
IDS = [f"{page}:{BLOCK_PAGES[:k].count(page)}" for k, page in enumerate(BLOCK_PAGES)]


def _quoted_in(k: int) -> list[int]:
    """The output blocks of block ``k``'s page whose commands all run, in order, in it."""
    block, out = BLOCKS[k], []
    for j, runs in enumerate(OUTPUTS):
        if OUTPUT_PAGES[j] != BLOCK_PAGES[k]:
            continue
        cmds = [c for c, _ in runs]
        at = [block.index(c) for c in cmds if c in block]
        if len(at) == len(cmds) and at == sorted(at):
            out.append(j)
    return out


def _check_quote(cmd: str, stdout: str, want: list[str]) -> None:
    """The lines the README quotes after ``$ cmd`` (``...`` for lines left out), in order."""
    got = [ln.rstrip() for ln in stdout.splitlines()]
    at = 0
    for line in want:
        if line == "...":
            continue
        assert line in got[at:], f"{cmd}: the README quotes {line!r}; it prints:\n{stdout}"
        at = got.index(line, at) + 1


def test_the_readme_writes_only_under_an_ignored_scratch_directory() -> None:
    cmds = [c for b in BLOCKS for c in b]
    assert len(cmds) >= 12
    for cmd in cmds:
        for opt in re.findall(r"--(?:out|plot|log|csv) (\S+)", cmd):
            assert opt.startswith("scratch/"), cmd
        for path in re.findall(r"^mkdir -p \"\$\(dirname (\S+)\)\"", cmd):
            assert path.startswith("scratch/") and ".." not in path, cmd
    assert "/scratch/" in (ROOT / ".gitignore").read_text().splitlines()


def test_every_figure_in_docs_is_drawn_by_one_command_or_the_diagrams() -> None:
    drawn = set(readme.figures())
    assert not drawn & set(diagrams.NAMES)
    assert {p.name for p in (ROOT / "docs").glob("*.png")} == drawn | set(diagrams.NAMES)


@pytest.mark.parametrize("name", diagrams.NAMES)
def test_the_diagrams_are_docs_diagrams_py(name: str, tmp_path: Path) -> None:
    from matplotlib.testing.compare import compare_images

    getattr(diagrams, name.removesuffix(".png"))(tmp_path / name)
    diff = compare_images(str(ROOT / "docs" / name), str(tmp_path / name), tol=FIGURE_TOL,
                          in_decorator=True)  # fmt: skip
    assert diff is None, f"docs/{name} is stale (rms {diff['rms']:.1f}): python docs/diagrams.py"


def test_the_readme_has_output_blocks() -> None:
    assert len(OUTPUTS) >= 2
    assert all(cmd.startswith(("rbk-sym ", "scratch/")) for b in OUTPUTS for cmd, _ in b)


@pytest.mark.slow
@pytest.mark.needs_cc(tools=("cmake", "arm-none-eabi-gcc", "qemu-system-arm"))
@pytest.mark.needs_octave
@pytest.mark.parametrize("k", range(len(BLOCKS)), ids=IDS)
def test_every_readme_command_runs_as_written(k: int, tmp_path: Path) -> None:
    """The block's commands run in order in a fresh directory, write only ``scratch/`` and
    leave no lock; the output blocks it holds print what they quote; its figures are docs/'s;
    the first block, ``rbk-sym generate``, writes what ``generated/`` holds; what the README
    claims of the block's output holds (tests/readme_claims.py)."""
    quotes = {OUTPUTS[j][i][0]: OUTPUTS[j][i][1] for j in _quoted_in(k)
              for i in range(len(OUTPUTS[j]))}  # fmt: skip
    stdout = {}
    for cmd in BLOCKS[k]:
        r = readme.run(cmd, tmp_path)
        assert r.returncode == 0, f"{cmd}\n{r.stderr[-2000:]}"
        assert "Traceback" not in r.stderr, cmd
        if cmd in quotes:
            _check_quote(cmd, r.stdout, quotes[cmd])
        stdout[cmd] = r.stdout
    for cmds, claim in CLAIMS:
        if set(cmds) <= set(BLOCKS[k]):
            claim(stdout)
    assert sorted(p.name for p in tmp_path.iterdir()) in (["scratch"], []), k
    assert not list(tmp_path.rglob("*.rbk-sym.lock"))
    drawn = [n for n, b in readme.figures().items() if b == k]
    if drawn:
        from matplotlib.testing.compare import compare_images

        for name in drawn:
            diff = compare_images(str(ROOT / "docs" / name), str(tmp_path / "scratch" / name),
                                  tol=FIGURE_TOL, in_decorator=True)  # fmt: skip
            assert diff is None, (
                f"docs/{name} is stale (rms {diff['rms']:.1f}): python docs/figures.py {name}"
            )
    if k == 0:
        assert BLOCKS[0][0] == "rbk-sym generate --out scratch/generated"
        ours, theirs = tmp_path / "scratch" / "generated", ROOT / "generated"
        files = sorted(p.relative_to(ours) for p in ours.rglob("*") if p.is_file())
        assert files == sorted(p.relative_to(theirs) for p in theirs.rglob("*") if p.is_file())
        assert all((ours / f).read_bytes() == (theirs / f).read_bytes() for f in files)


ALONE = [j for j in range(len(OUTPUTS)) if not any(j in _quoted_in(k) for k in range(len(BLOCKS)))]


@pytest.mark.parametrize("j", ALONE)
def test_every_other_output_block_is_what_its_commands_print(j: int, tmp_path: Path) -> None:
    """An output block of commands no ``sh`` block runs: its commands run in a fresh directory,
    in order, and print what it quotes."""
    for cmd, want in OUTPUTS[j]:
        r = readme.run(cmd, tmp_path)
        assert r.returncode == 0, f"{cmd}\n{r.stderr[-2000:]}"
        _check_quote(cmd, r.stdout, want)


def test_every_claim_reads_commands_of_one_block() -> None:
    """Each claim of tests/readme_claims.py is checked: its commands run in one ``sh`` block."""
    for cmds, claim in CLAIMS:
        assert any(set(cmds) <= set(b) for b in BLOCKS), claim.__name__


def test_every_output_block_is_checked() -> None:
    """Each output block is checked once: on the run of its ``sh`` block, or alone."""
    on_runs = [j for k in range(len(BLOCKS)) for j in _quoted_in(k)]
    assert sorted(on_runs + ALONE) == list(range(len(OUTPUTS)))
