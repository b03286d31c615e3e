"""Shared plotting plumbing: matplotlib as an optional dependency, PNGs written atomically."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from rbk_sym.io.atomic import atomic_file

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
    try:
        with atomic_file(path) as tmp:
            fig.savefig(tmp, dpi=90, format="png")
    finally:
        plt.close(fig)
