"""``rbk-sym dp-capability --plot``: the limiting wind by heading, as DNV-ST-0111 draws it."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from rbk_sym.marine.dp_capability import CapabilityCase
from rbk_sym.plots.common import pyplot, save_png

__all__ = ["plot_capability"]

#: One knot in m/s
KNOT = 1852.0 / 3600.0


def plot_capability(path: str | Path, cases: Sequence[CapabilityCase], title: str) -> None:
    """The limiting wind (m/s; knots on the rings too) from each heading, the bow up.

    Intact solid; the worst failure dashed (at each heading, the least of the failure cases).
    """
    plt = pyplot()
    fig = plt.figure(figsize=(6.5, 6.8))
    a = fig.add_subplot(projection="polar")
    a.set_theta_zero_location("N")
    a.set_theta_direction(-1)  # clockwise: 90 deg is weather from starboard

    def closed(c: CapabilityCase, winds: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        th = np.radians([h.from_deg for h in c.headings])
        return np.r_[th, th[:1]], np.r_[winds, winds[:1]]

    intact = [c for c in cases if not c.failed]
    failed = [c for c in cases if c.failed]
    top = 1.0
    for c in intact:
        w = np.array([h.limiting_wind for h in c.headings])
        a.plot(*closed(c, w), "-", lw=2, label="intact")
        top = max(top, float(w.max()))
    if failed:
        w = np.min([[h.limiting_wind for h in c.headings] for c in failed], axis=0)
        a.plot(*closed(failed[0], w), "--", lw=1.5, label="worst single failure")
        top = max(top, float(w.max()))
    rings = np.arange(5.0, top * 1.1 + 5, 5.0)
    a.set_rgrids(rings, labels=[f"{r:g} m/s\n{r / KNOT:.0f} kn" for r in rings], fontsize=7)
    a.set_ylim(0, rings[-1])
    a.set_title(f"{title}\nlimiting wind by the direction the weather comes from", fontsize=10)
    a.legend(loc="lower left", bbox_to_anchor=(-0.1, -0.12), fontsize=8)
    a.grid(True, alpha=0.4)
    save_png(fig, path)
