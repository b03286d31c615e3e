"""The plots' row of the sea: the wave spectrum, the wave elevation and the loads over time.

:func:`sea_row` replaces a figure's row of axes by four: the spectrum ``S(omega)`` the sea's
components were drawn from (or, with a wind only, the wind speed with its gusts), the wave
elevation at the CO, the horizontal loads X, Y and the yaw moment N of the 1st-order waves,
the mean drift and the wind (kN, kN m in {b}). ``rbk-sym simulate --plot`` and ``rbk-sym nmpc
--plot`` share it.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from rbk_sym.marine.sea import LOAD_COLUMNS, Sea, Wind

__all__ = ["sea_row"]


def _first_panel(a: Any, t: np.ndarray, sea: Sea | None, wind: Wind | None) -> None:
    if sea is not None:
        a.plot(sea.Omega, sea.S, ".-", ms=3,
               label=f"{sea.Omega.size} x {sea.mu.size} components")  # fmt: skip
        a.set(xlabel="omega (rad/s)", ylabel="S (m^2 s)",
              title=f"{sea.spectrum} spectrum, Hs = {sea.Hs:g} m")  # fmt: skip
        a.legend(fontsize="small")
    elif wind is not None:
        a.plot(t, wind.speed + wind.gust(t))
        a.set(xlabel="t (s)", ylabel="m/s",
              title=f"wind speed{f', {wind.gusts} gusts' if wind.gusts else ''}")  # fmt: skip


def sea_row(
    fig: Any, row: Any, t: np.ndarray, loads: dict[str, np.ndarray], sea: Sea | None,
    wind: Wind | None,
) -> list[Any]:  # fmt: skip
    """Replace the axes ``row`` (one row of ``fig``'s grid) by the sea's four; returns them."""
    spec = row[0].get_subplotspec().get_topmost_subplotspec()
    grid = spec.get_gridspec()
    r = spec.rowspan.start
    for a in row:
        a.remove()
    sub = grid[r, :].subgridspec(1, 4)
    ax = [fig.add_subplot(sub[0, i]) for i in range(4)]
    _first_panel(ax[0], t, sea, wind)
    ax[1].plot(t, loads["zeta"])
    ax[1].set(xlabel="t (s)", ylabel="m", title="wave elevation at the CO")
    for (key, prefix), style in zip(LOAD_COLUMNS, ("-", "--", ":"), strict=True):
        for j, n in ((0, "X"), (1, "Y")):
            ax[2].plot(t, loads[key][:, j] / 1e3, style, label=f"{prefix} {n}")
        ax[3].plot(t, loads[key][:, 5] / 1e3, style, label=f"{prefix} N")
    ax[2].set(xlabel="t (s)", ylabel="kN", title="loads in {b}: X, Y")
    ax[3].set(xlabel="t (s)", ylabel="kN m", title="loads in {b}: N")
    ax[2].legend(fontsize="small")
    ax[3].legend(fontsize="small")
    for a in ax:
        a.grid(True, alpha=0.3)
    return ax
