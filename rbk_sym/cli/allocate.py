"""``rbk-sym allocate``: thrusts and azimuth angles for a demanded force, or the attainable envelope.

Allocate a demanded tau over the vessel's thrusters (MSS optimalAlloc's cost: thrust, slack,
angle and thrust changes; thrust bounds and rates, azimuth limits, rates and forbidden
sectors), with thrusters failed (--failed); --tau-file allocates many demands (--dt: each from
the last, within the rates), --envelope draws the largest force the thrusters hold in each
direction. The inputs are the vessel's, by name and in its order (thrusts N, angles rad).
"""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from rbk_sym.cli.common import finite, flag_names, natural, positive, progress_stream, vessel_option
from rbk_sym.io.jsonout import dumps as json_dumps
from rbk_sym.io.vessel import load_vessel
from rbk_sym.marine.allocation import Allocation, Allocator
from rbk_sym.marine.allocation_layout import DOF_INDEX
from rbk_sym.names import TAU_NAMES, TAU_UNITS
from rbk_sym.progress import Progress

__all__ = ["add_arguments", "allocation_record", "run"]


def add_arguments(g: argparse.ArgumentParser) -> None:
    """The options of ``rbk-sym allocate``."""
    vessel_option(g, "osv")
    what = g.add_mutually_exclusive_group()
    what.add_argument("--tau", nargs="+", type=finite, metavar="F",
                      help="the demand: X Y N (N, N m; --dofs 6dof: X Y Z K M N)")  # fmt: skip
    what.add_argument("--tau-file", metavar="CSV",
                      help="demands, one a row (header X,Y,N or X,Y,Z,K,M,N)")  # fmt: skip
    what.add_argument("--envelope", action="store_true",
                      help="the largest force held in each direction (--directions, --yaw-moment)")  # fmt: skip
    g.add_argument("--dofs", choices=tuple(DOF_INDEX), default="3dof",
                   help="the DOFs balanced (default 3dof: X, Y, N)")  # fmt: skip
    g.add_argument("--failed", metavar="NAME,...",
                   help="thrusters that give no thrust (comma-separated names)")  # fmt: skip
    g.add_argument("--dt", type=positive, metavar="S",
                   help="--tau-file: each demand from the last one's solution, dt seconds later "
                   "(the rates apply; default: each on its own)")  # fmt: skip
    g.add_argument("--directions", type=natural, default=36, metavar="K",
                   help="--envelope: directions, equally spaced (default 36: every 10 deg)")  # fmt: skip
    g.add_argument("--yaw-moment", type=finite, default=0.0, metavar="N",
                   help="--envelope: the yaw moment held with the force (N m, default 0)")  # fmt: skip
    g.add_argument("--csv", metavar="FILE", help="--envelope: write it as CSV")
    g.add_argument("--plot", metavar="FILE.png",
                   help="--envelope: the polar figure (intact solid, --failed dashed)")  # fmt: skip
    g.add_argument("--json", action="store_true", help="JSON (one object a demand with --tau-file)")
    flag_names(g, tau_file="--tau-file", yaw_moment="--yaw-moment")


def _shaft_speeds(A: Allocator, r: Allocation) -> dict[str, float] | None:
    """Each thruster's shaft speed for its thrust: ``f = k n|n|``, in the unit k is given for.

    None unless every thruster has ``k_pos`` and ``k_neg``.
    """
    items = A.actuators.items
    if not all(a.k_pos > 0 and a.k_neg > 0 for a in items):
        return None
    out, j = {}, 0
    for a in items:
        out[a.name] = a.shaft_speed(float(r.u[j]))
        j += a.n_inputs
    return out


def allocation_record(A: Allocator, r: Allocation, failed: tuple[str, ...]) -> dict[str, Any]:
    """One allocation as JSON: ``u`` by the vessel's input names, ``tau`` and ``residual``.

    ``shaft_speed``: each thruster's shaft speed for its thrust, where the file gives ``k``.
    """
    names = [TAU_NAMES[k] for k in DOF_INDEX[A.layout.dofs]]
    return {
        "failed": list(failed),
        "demand": dict(zip(names, map(float, r.demand), strict=True)),
        "u": dict(zip(A.actuators.input_names, map(float, r.u), strict=True)),
        "shaft_speed": _shaft_speeds(A, r),
        "tau": dict(zip(names, map(float, r.tau), strict=True)),
        "residual": dict(zip(names, map(float, r.residual), strict=True)),
        "held": A.held(r), "cost": r.cost, "qp_iterations": r.iterations, "qps": r.pieces,
    }  # fmt: skip


def _failed(A: Allocator, text: str | None) -> tuple[str, ...]:
    names = tuple(n.strip() for n in (text or "").split(",") if n.strip())
    try:
        A.failed_mask(names)
    except ValueError as e:
        raise ValueError(f"--failed: {str(e).split(': ', 1)[1]}") from None
    return names


def _text(rec: dict[str, Any]) -> str:
    units = dict(zip(TAU_NAMES, TAU_UNITS, strict=True))
    lines = [
        f"failed: {', '.join(rec['failed']) or 'none'}; held: {'yes' if rec['held'] else 'no'}"
    ]
    for key in ("demand", "tau", "residual"):
        lines.append(
            f"  {key:9}" + "  ".join(f"{k} = {v:12.1f} {units[k]}" for k, v in rec[key].items())
        )
    for name, v in rec["u"].items():
        unit = "rad" if name.endswith((".alpha", ".delta")) else "N"
        lines.append(f"  {name:28} {v:14.6g} {unit}")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    """Allocate, or draw the envelope; print the results."""
    vessel = load_vessel(args.vessel or "osv")
    if vessel.actuators is None:
        raise ValueError(f"--vessel: {vessel.name} has no [[actuators]] section")
    A = Allocator(vessel.actuators, args.dofs)
    failed = _failed(A, args.failed)
    if args.envelope:
        return _envelope(args, vessel.name, A, failed)
    for flag, v in (
        ("--directions", args.directions != 36),
        ("--csv", args.csv),
        ("--plot", args.plot),
    ):
        if v:
            raise ValueError(f"{flag}: only with --envelope")
    m = len(DOF_INDEX[args.dofs])
    if args.tau_file:
        from rbk_sym.io.demands import read_demands

        demands = read_demands(args.tau_file, args.dofs)
    elif args.tau:
        if len(args.tau) != m:
            raise ValueError(f"--tau: must be {m} numbers for {args.dofs} "
                             f"({' '.join(TAU_NAMES[k] for k in DOF_INDEX[args.dofs])})")  # fmt: skip
        demands = np.array([args.tau])
        if args.dt is not None:
            raise ValueError("--dt: only with --tau-file (a sequence of demands)")
    else:
        raise ValueError("--tau: give a demand (or --tau-file, or --envelope)")
    prev: Allocation | None = None
    with Progress(progress_stream(args) if len(demands) > 1 else None) as bar:
        for k, tau in enumerate(demands):
            r = A.allocate(tau, failed=failed, previous=prev if args.dt else None,
                           dt=args.dt if prev is not None else None)  # fmt: skip
            prev = r
            rec = allocation_record(A, r, failed)
            if args.json:
                line = {"vessel": vessel.name, "dofs": args.dofs, **rec}
                print(json_dumps(line, indent=None if len(demands) > 1 else 2))
            else:
                print(
                    f"demand {k + 1} of {len(demands)} on {vessel.name} ({args.dofs}): "
                    + _text(rec)
                )
            if len(demands) > 1 and (k + 1) % 50 == 0:
                bar.update(f"rbk-sym allocate: {k + 1} of {len(demands)} demands")
    return 0


def _envelope(args: argparse.Namespace, name: str, A: Allocator, failed: tuple[str, ...]) -> int:
    from rbk_sym.marine.envelope import envelope

    if args.dofs != "3dof":
        raise ValueError("--dofs: the envelope is 3dof (X, Y at a yaw moment N)")
    if args.directions < 4:
        raise ValueError(f"--directions: must be at least 4 (got {args.directions})")
    for flag, v in (("--dt", args.dt),):
        if v is not None:
            raise ValueError(f"{flag}: not with --envelope")
    cases = [()] + ([failed] if failed else [])
    out = []
    with Progress(progress_stream(args)) as bar:
        for c in cases:
            label = ", ".join(c) or "intact"

            def shown(k: int, n: int, label: str = label) -> None:
                bar.update(f"rbk-sym allocate --envelope ({label}): {k} of {n} directions")

            out.append(envelope(A, args.directions, args.yaw_moment, c, shown))
    deg = np.degrees(out[0].theta)
    if args.csv:
        from rbk_sym.io.atomic import atomic_file
        from rbk_sym.io.paths import check_output_file

        path = check_output_file(args.csv, "--csv")
        head = "direction_deg," + ",".join(
            f"force_N_{'intact' if not e.failed else 'failed'}" for e in out
        )
        rows = [f"{d:.6g}," + ",".join(f"{e.force[k]:.6g}" for e in out) for k, d in enumerate(deg)]
        with atomic_file(path) as tmp:
            tmp.write_text(head + "\n" + "\n".join(rows) + "\n", encoding="utf-8")
    if args.plot:
        from rbk_sym.io.paths import check_output_file
        from rbk_sym.plots.envelope import plot_envelope

        plot_envelope(
            check_output_file(args.plot, "--plot", ".png"), out, f"{name}: attainable force"
        )
    if args.json:
        print(json_dumps({"vessel": name, "yaw_moment": args.yaw_moment, "direction_deg": deg.tolist(),
                          "envelopes": [{"failed": list(e.failed), "force_N": e.force.tolist()} for e in out]}))  # fmt: skip
        return 0
    print(f"{name}: the largest force (kN) held in each direction (from the bow towards starboard), "
          f"yaw moment {args.yaw_moment:g} N m")  # fmt: skip
    print("direction_deg " + " ".join(f"{'intact' if not e.failed else 'failed':>10}" for e in out))
    for k, d in enumerate(deg):
        print(f"{d:13.1f} " + " ".join(f"{e.force[k] / 1e3:10.1f}" for e in out))
    return 0
