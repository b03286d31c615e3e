"""``rbk-sym allocate --envelope --plot``: the attainable force's polar envelope."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from rbk_sym.marine.envelope import Envelope
from rbk_sym.plots.common import pyplot, save_png

__all__ = ["plot_envelope"]


def plot_envelope(path: str | Path, envelopes: Sequence[Envelope], title: str) -> None:
    """Each envelope's largest force (kN) by direction: the bow up, starboard to the right.

    The first solid (intact), the others dashed (a failure each).
    """
    plt = pyplot()
    fig = plt.figure(figsize=(6.5, 6.5))
    a = fig.add_subplot(projection="polar")
    a.set_theta_zero_location("N")
    a.set_theta_direction(-1)  # from x (the bow) towards y (starboard): clockwise seen from above
    for k, e in enumerate(envelopes):
        th = np.r_[e.theta, e.theta[:1]]
        f = np.r_[e.force, e.force[:1]] / 1e3
        label = "intact" if not e.failed else "failed: " + ", ".join(e.failed)
        a.plot(th, f, "-" if k == 0 else "--", lw=2 if k == 0 else 1.5, label=label)
    a.set_title(f"{title}\nlargest force (kN) by direction, yaw moment "
                f"{envelopes[0].yaw_moment / 1e3:g} kN m", fontsize=10)  # fmt: skip
    a.legend(loc="lower left", bbox_to_anchor=(-0.1, -0.12), fontsize=8)
    a.grid(True, alpha=0.4)
    save_png(fig, path)
