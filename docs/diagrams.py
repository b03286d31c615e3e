"""The site's two pictures: the frames and sign conventions, and the closed loop's blocks.

    python docs/diagrams.py [--out DIR]      # default: docs/ itself

``frames.png``: the North-East-Down frame {n}, the body frame {b} at the body origin CO, the
centre of gravity CG at ``r_bg``, the velocities ``nu = [u, v, w, p, q, r]`` along and about
{b}'s axes and the Euler angles ``phi, theta, psi`` (Fossen, Chapter 2 and Section 3.1).
``loop.png``: the plant with its sea, the sensors, the estimator, guidance, the controller and
the thrust allocation, each block named by the subcommand or module that provides it.
``tests/test_readme_commands.py`` draws both again and compares them with the committed files.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.patches import Arc, Ellipse, FancyArrowPatch, FancyBboxPatch

DOCS = Path(__file__).resolve().parent
#: The figures this script draws, each by its function
NAMES = ("frames.png", "loop.png")


def _arrow(ax, a, b, color="black", text="", at=1.08, lw=1.6, **kw):
    """An arrow from ``a`` to ``b``, labelled ``text`` just past its head."""
    ax.add_patch(FancyArrowPatch(a, b, arrowstyle="-|>", mutation_scale=14, color=color, lw=lw))
    if text:
        x = a[0] + at * (b[0] - a[0])
        y = a[1] + at * (b[1] - a[1])
        ax.text(x, y, text, color=color, ha="center", va="center", **kw)


def frames(path: Path) -> None:
    """{n} and {b}, the CO and the CG, ``nu``'s components and the Euler angles."""
    fig, ax = plt.subplots(figsize=(9.0, 5.2), dpi=100)
    ax.set_xlim(0, 9)
    ax.set_ylim(0, 5.2)
    ax.set_aspect("equal")
    ax.axis("off")
    # {n}: North-East-Down, seen from above (z into the page, down)
    o = (0.6, 2.9)
    _arrow(ax, o, (0.6, 4.4), text="$x_n$ North", at=1.1)
    _arrow(ax, o, (2.1, 2.9), text="$y_n$ East", at=1.25)
    ax.add_patch(plt.Circle(o, 0.09, fill=False, lw=1.4))
    ax.plot(*o, marker="x", color="black", ms=6)
    ax.text(0.3, 2.25, "$z_n$ down (into the page)\n{n}: North-East-Down", fontsize=8)
    # the hull seen from above, heading psi from North
    hull = Ellipse((5.2, 2.8), 5.2, 1.5, angle=30, fill=True, fc="#dde8f3", ec="#38608a", lw=1.5)
    ax.add_patch(hull)
    co = (5.2, 2.8)
    import math

    psi = math.radians(30)
    ex = (math.cos(psi), math.sin(psi))
    ey = (math.sin(psi), -math.cos(psi))
    _arrow(ax, co, (co[0] + 2.2 * ex[0], co[1] + 2.2 * ex[1]), "#b03030",
           "$x_b$: $u$ (surge), $p$ (roll)", at=1.12, fontsize=9)  # fmt: skip
    _arrow(ax, co, (co[0] + 1.4 * ey[0], co[1] + 1.4 * ey[1]), "#b03030",
           "$y_b$ starboard: $v$ (sway), $q$ (pitch)", at=1.3, fontsize=9)  # fmt: skip
    ax.text(co[0] + 1.0, co[1] - 1.05, "$z_b$ down (into the page):\n$w$ (heave), $r$ (yaw)",
            color="#b03030", fontsize=9, ha="left")  # fmt: skip
    ax.plot(*co, "o", color="#b03030")
    ax.text(co[0] - 0.1, co[1] - 0.3, "CO", color="#b03030", ha="right", fontsize=10)
    cg = (co[0] + 0.9 * ex[0] + 0.15 * ey[0], co[1] + 0.9 * ex[1] + 0.15 * ey[1])
    ax.plot(*cg, "o", color="#2a7a2a")
    ax.text(cg[0] + 0.12, cg[1] - 0.32, "CG", color="#2a7a2a", fontsize=10)
    _arrow(ax, co, cg, "#2a7a2a", lw=1.2)
    ax.text((co[0] + cg[0]) / 2 - 0.05, (co[1] + cg[1]) / 2 + 0.12, "$r_{bg}$",
            color="#2a7a2a", fontsize=10)  # fmt: skip
    # heading psi from North (x_n) to x_b
    ax.plot([co[0], co[0]], [co[1], co[1] + 1.7], ls="--", color="gray", lw=1)
    ax.add_patch(Arc(co, 2.4, 2.4, theta1=30, theta2=90, color="gray", lw=1))
    ax.text(co[0] + 0.45, co[1] + 1.25, r"$\psi$", color="gray", fontsize=12)
    ax.text(4.5, 0.3, (r"$\eta = [x, y, z, \phi, \theta, \psi]$: position in {n}, zyx Euler angles"
                        "\n"
                        r"$\nu = [u, v, w, p, q, r]$, $\tau = [X, Y, Z, K, M, N]$ in {b}; "
                        "positive about each axis by the right hand"),
            fontsize=9, ha="center")  # fmt: skip
    fig.savefig(path, metadata={"Software": None})
    plt.close(fig)


#: The loop's blocks: (x, y, label), centre in axes units
_BLOCKS = {
    "guidance": (1.2, 3.4, "guidance\n(LOS, paths)\nrbk_sym.guidance"),
    "controller": (3.5, 3.4, "NMPC / C controller\nnmpc, mpc-c"),
    "allocation": (5.9, 3.4, "thrust allocation\nallocate, alloc-c"),
    "plant": (8.3, 3.4, "plant: the vessel\n" r"$M\dot\nu + C(\nu)\nu + D\nu + g = \tau$"),
    "sea": (8.3, 5.2, "sea: waves, wind,\ncurrent"),
    "sensors": (8.3, 1.4, "sensors\nGNSS, compass, gyro,\nDVL, depth"),
    "estimator": (3.5, 1.4, "estimator\nEKF, MHE: estimate"),
}


def loop(path: Path) -> None:
    """The closed loop, block by block, with what flows between them."""
    fig, ax = plt.subplots(figsize=(9.6, 4.6), dpi=100)
    ax.set_xlim(0, 9.7)
    ax.set_ylim(0.4, 6.0)
    ax.axis("off")
    for key, (x, y, text) in _BLOCKS.items():
        color = "#dde8f3" if key in ("plant", "sea") else "#f3ecdd"
        ax.add_patch(FancyBboxPatch((x - 0.9, y - 0.45), 1.8, 0.9, boxstyle="round,pad=0.05",
                                    fc=color, ec="#444444", lw=1.2))  # fmt: skip
        ax.text(x, y, text, ha="center", va="center", fontsize=8.5)

    def link(a: str, b: str, label: str, dx: float = 1.0, dy: float = 0.0) -> None:
        (xa, ya, _), (xb, yb, _) = _BLOCKS[a], _BLOCKS[b]
        start = (xa + dx, ya + dy) if dx else (xa, ya + dy)
        end = (xb - dx, yb - dy) if dx else (xb, yb - dy)
        start, end = ((start[0] - 0.05, start[1]), (end[0] + 0.05, end[1])) if dx else (start, end)
        _arrow(ax, start, end)
        ax.text((start[0] + end[0]) / 2, (start[1] + end[1]) / 2 + 0.2, label, ha="center",
                fontsize=8)  # fmt: skip

    link("guidance", "controller", r"$\eta_d$, $U_d$", dx=0.95)
    link("controller", "allocation", r"$\tau$", dx=0.95)
    link("allocation", "plant", "f, angles", dx=0.95)
    link("sea", "plant", r"$\tau_{wave}$, $\tau_{wind}$", dx=0, dy=-0.45)
    link("plant", "sensors", "", dx=0, dy=-0.45)
    ax.text(8.45, 2.4, r"$\eta$, $\nu$", fontsize=8)
    _arrow(ax, (7.4, 1.4), (4.4, 1.4))
    ax.text(5.9, 1.6, "samples y", ha="center", fontsize=8)
    _arrow(ax, (3.5, 1.85), (3.5, 2.95))
    ax.text(3.6, 2.35, r"$\hat x$", fontsize=9)
    _arrow(ax, (2.6, 1.4), (1.2, 1.4))
    ax.plot([1.2, 1.2], [1.4, 2.95], color="black", lw=1.6)
    _arrow(ax, (1.2, 2.5), (1.2, 2.95))
    ax.text(1.3, 2.0, r"$\hat\eta$", fontsize=9)
    fig.savefig(path, metadata={"Software": None})
    plt.close(fig)


def main() -> None:
    """Draw both figures into ``--out`` (default: docs/)."""
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", type=Path, default=DOCS)
    out = p.parse_args().out
    out.mkdir(parents=True, exist_ok=True)
    frames(out / "frames.png")
    loop(out / "loop.png")


if __name__ == "__main__":
    main()
