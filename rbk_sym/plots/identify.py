"""The held-out validation of ``identify --log`` as a PNG: measured against both models."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from rbk_sym.marine.sensors import Sensor
from rbk_sym.plots.common import pyplot, save_png

__all__ = ["held_out_plot"]


def held_out_plot(path: str | Path, res: Any, sensors: tuple[Sensor, ...], title: str) -> None:
    """One panel per measured sensor row (GNSS as the track): measured, start, fitted."""
    plt = pyplot()
    h = res.held_out
    cols = [c for s in sensors for c in s.columns]
    rows = [(s, [cols.index(c) for c in s.columns]) for s in sensors
            if s.spec.held_out is not None]  # fmt: skip
    fig, ax = plt.subplots(1, len(rows), figsize=(4.6 * len(rows), 4), constrained_layout=True)
    ax = np.atleast_1d(ax)
    t = h["t"]
    for a, (s, idx) in zip(ax, rows, strict=True):
        m = h["mask"][:, idx[0]]
        if s.spec.plotted is None:  # a position: the track in the plane
            a.plot(h["measured"][m, idx[1]], h["measured"][m, idx[0]], "k.", ms=2, label="measured")
            for name, style in (("start", "C1--"), ("fitted", "C0-")):
                a.plot(h[name][:, idx[1]], h[name][:, idx[0]], style, lw=1, label=name)
            a.set(xlabel="east (m)", ylabel="north (m)", title="GNSS track")
            a.axis("equal")
        else:
            j = idx[s.spec.plotted]
            k = np.degrees if s.spec.angular else (lambda v: v)
            unwrap = np.unwrap if s.spec.angular else (lambda v: v)
            meas = k(unwrap(h["measured"][m, j]))
            a.plot(t[m], meas, "k.", ms=2, label="measured")
            for name, style in (("start", "C1--"), ("fitted", "C0-")):
                y = k(unwrap(h[name][:, j]))
                if s.spec.angular:  # the same turn count as the samples at the start
                    y = y - 360.0 * np.round((y[np.argmax(m)] - meas[0]) / 360.0)
                a.plot(t, y, style, lw=1, label=name)
            a.set(xlabel="t (s)", title=cols[j])
        a.legend(fontsize=8)
    fig.suptitle(title + ": held-out data")
    save_png(fig, path)
