"""Every figure in docs/, drawn again by the command (of the README or a site page) that shows it.

    python docs/figures.py [--out DIR] [NAME.png ...]     # default: all, into docs/ itself

A figure ``docs/NAME.png`` is the plot of the command with ``--plot scratch/NAME.png``;
its ``sh`` block runs in a fresh directory (:mod:`readme`). ``tests/test_readme_commands.py``
runs the same blocks and compares each plot with the committed figure
(``matplotlib.testing.compare``, a small RMS tolerance for font rendering).
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import readme


def render(out: Path, names: list[str] | None = None) -> list[Path]:
    """Draw the figures (all, or ``names``) into ``out``; the paths written."""
    where = readme.figures()
    unknown = sorted(set(names or ()) - set(where))
    if unknown:
        raise SystemExit(
            f"docs/figures.py: no command of the README or docs/ draws {', '.join(unknown)}"
        )
    blocks = readme.sh_blocks()
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for k in sorted({where[n] for n in names or where}):
        with tempfile.TemporaryDirectory(prefix="rbk-figures-") as work:
            for cmd in blocks[k]:
                print(f"docs/figures.py: {cmd}", file=sys.stderr)
                r = readme.run(cmd, Path(work))
                if r.returncode != 0:
                    raise SystemExit(f"docs/figures.py: {cmd} failed:\n{r.stderr[-2000:]}")
            for name in sorted(n for n, b in where.items() if b == k and n in (names or where)):
                shutil.copyfile(Path(work) / "scratch" / name, out / name)
                written.append(out / name)
    return written


if __name__ == "__main__":
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--out", type=Path, default=Path(__file__).resolve().parent)
    ap.add_argument("names", nargs="*", metavar="NAME.png")
    args = ap.parse_args()
    render(args.out, args.names or None)
