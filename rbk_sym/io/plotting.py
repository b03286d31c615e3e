"""Shared plotting plumbing: matplotlib as an optional dependency, PNGs written atomically."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Any

from rbk_sym.io.atomic import umask

__all__ = ["finish", "pyplot", "save_png"]


def pyplot() -> Any:
    """``matplotlib.pyplot`` with the file-only Agg backend, or a clear error without it."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:  # an optional dependency: say how to get it
        raise ValueError("plot: needs matplotlib (pip install 'rbk-sym[plot]')") from None
    return plt


def finish(fig: Any, axes: Any, title: str, path: str | Path) -> None:
    """Grid every axis, title the figure and save it (:func:`save_png`)."""
    for a in axes.flat:
        a.grid(True, alpha=0.3)
    fig.suptitle(title)
    save_png(fig, path)


def save_png(fig: Any, path: str | Path) -> None:
    """Save ``fig`` to a temporary file beside ``path``, then rename: never a half-written PNG."""
    plt = pyplot()
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".png", dir=p.parent)
    os.close(fd)
    try:
        fig.savefig(tmp, dpi=90)
        os.chmod(tmp, 0o666 & ~umask())  # mkstemp makes 0600; give what open() would
        os.replace(tmp, p)
    finally:
        plt.close(fig)
        if os.path.exists(tmp):
            os.unlink(tmp)
