"""``rbk-sym dp-capability --level 3``: the time-domain sweep, on a Dask cluster.

Each case (heading x wind x failure) is a closed loop in compiled C
(:mod:`rbk_sym.codegen.dp3_c`) run for ``--duration``; the sweep
(:mod:`rbk_sym.cli.dp_sweep`) runs on a local Dask cluster of ``--workers`` processes (one a
core by default) or the cluster at ``--scheduler``, keeps each case under ``--out DIR`` as it
ends, and with ``--resume`` computes only what is missing.
"""

from __future__ import annotations

import argparse
import contextlib
import logging
import math
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

from rbk_sym.cli.common import natural, positive
from rbk_sym.cli.dp_sweep import Sweep, limits, run_sweep
from rbk_sym.io.jsonout import dumps as json_dumps
from rbk_sym.marine.dp_capability import CapabilityCase, HeadingLimit
from rbk_sym.marine.dp_level3 import Level3Setup

__all__ = [
    "add_level3_arguments",
    "level3_json",
    "local_client",
    "refuse_level3_options",
    "run_level3",
]


def add_level3_arguments(g: argparse.ArgumentParser) -> None:
    """The options only level 3 takes."""
    g.add_argument(
        "--duration",
        type=positive,
        default=3 * 3600.0,
        metavar="S",
        help="level 3: simulated time a case (s, default 10800: 3 hours)",
    )
    g.add_argument(
        "--footprint-m",
        type=positive,
        default=5.0,
        metavar="M",
        help="level 3: held within this distance of the set point (m, default 5)",
    )
    g.add_argument(
        "--footprint-deg",
        type=positive,
        default=3.0,
        metavar="DEG",
        help="level 3: and this heading error (deg, default 3)",
    )
    g.add_argument(
        "--winds",
        metavar="V1,V2,...",
        help="level 3: run just these mean winds (m/s) a heading and failure, no bisection",
    )
    g.add_argument(
        "--wind-tolerance",
        type=positive,
        default=0.25,
        metavar="M_S",
        help="level 3: the bisection's width (m/s, default 0.25)",
    )
    g.add_argument(
        "--workers",
        type=natural,
        metavar="N",
        help="level 3: worker processes of the local Dask cluster (default: one a core)",
    )
    g.add_argument(
        "--scheduler",
        metavar="tcp://HOST:8786",
        help="level 3: run on this Dask cluster instead of a local one",
    )
    g.add_argument(
        "--resume",
        action="store_true",
        help="level 3: go on with the sweep under --out, computing only what is missing",
    )


def _winds(text: str | None) -> tuple[float, ...] | None:
    if text is None:
        return None
    try:
        w = tuple(float(x) for x in text.split(",") if x.strip())
    except ValueError:
        raise ValueError(
            f"--winds: must be speeds in m/s, comma-separated (got {text!r})"
        ) from None
    if not w or any(not (math.isfinite(x) and 0 < x <= 60) for x in w):
        raise ValueError(f"--winds: each must be a speed in (0, 60] m/s (got {text!r})")
    return tuple(sorted({round(x, 3) for x in w}))


@contextlib.contextmanager
def _client(args: argparse.Namespace) -> Iterator[Any]:
    from dask.distributed import Client

    if args.scheduler:
        if args.workers is not None:
            raise ValueError("--workers: not with --scheduler (the cluster has its own)")
        with Client(args.scheduler, timeout="20s") as c:
            yield c
        return
    with local_client(args.workers if args.workers else (os.cpu_count() or 1)) as c:
        yield c


@contextlib.contextmanager
def local_client(n: int) -> Iterator[Any]:
    """A Dask client of a local cluster of ``n`` worker processes, a thread each, quiet."""
    from dask.distributed import Client, LocalCluster

    with (
        LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0",
                     silence_logs=logging.ERROR) as cl,
        Client(cl) as c,
    ):  # fmt: skip
        yield c


def run_level3(
    args: argparse.Namespace, cases: list[tuple[str, ...]], balance: Any, progress: Any
) -> tuple[list[CapabilityCase], dict[str, Any]]:
    """The sweep under ``--out``: the capability cases and the JSON's ``level3`` record."""
    from rbk_sym.codegen.dp3_c import dp3_sources, sources_key

    if not args.out:
        raise ValueError("--out: level 3 needs a DIR to keep its cases in")
    out = Path(args.out)
    env = balance.environment
    vessel = env.vessel
    setup = Level3Setup(
        vessel=vessel,
        wind=env.wind,
        hydro=env.hydro,
        allocator=balance.allocator,
        gamma=env.gamma,
        duration=args.duration,
        footprint_m=args.footprint_m,
        footprint_deg=args.footprint_deg,
    )
    headings = tuple(float(h) for h in np.arange(0.0, 360.0 - 1e-9, args.headings_deg))
    sweep = Sweep(
        headings=headings,
        failures=tuple(cases),
        winds=_winds(args.winds),
        tolerance=args.wind_tolerance,
        duration=args.duration,
        footprint_m=args.footprint_m,
        footprint_deg=args.footprint_deg,
    )
    if not 0.01 <= args.wind_tolerance <= 5.0:
        raise ValueError(
            f"--wind-tolerance: must be from 0.01 to 5 m/s (got {args.wind_tolerance:g})"
        )
    sources = dp3_sources(
        setup, "rbk-sym dp-capability --level 3 (it builds this under --out DIR/.build)"
    )
    # the loop's own hash too: another model, allocation or controller is another sweep
    settings = {**sweep.settings(vessel.name, args.scenario or ""), "loop": sources_key(sources)}
    build = (
        str(out / ".build")
        if not args.scheduler
        else str(Path(tempfile.gettempdir()) / "rbk-sym-dp3")
    )
    with _client(args) as client:
        results = run_sweep(
            setup, sweep, sources, out, settings, client, build, args.resume, progress
        )
    lim = limits(results, sweep)
    z = np.zeros(3)
    capability = [
        CapabilityCase(
            failed=f,
            headings=tuple(
                HeadingLimit(from_deg=h, limiting_wind=lim[(h, f)], tau_limit=z, tau_over=z)
                for h in headings
            ),
        )
        for f in sweep.failures
    ]
    record = {
        "duration": args.duration,
        "footprint_m": args.footprint_m,
        "footprint_deg": args.footprint_deg,
        "cases_csv": str(out / "cases.csv"),
        "cases_run": len(results),
    }
    return capability, record


def level3_json(name: str, record: dict[str, Any], cases: list[CapabilityCase]) -> str:
    """The JSON of a level-3 run: the sweep's record and each case's limiting winds."""
    return json_dumps(
        {
            "vessel": name,
            "level": 3,
            **record,
            "cases": [
                {
                    "failed": list(c.failed) or None,
                    "headings": [
                        {"from_deg": h.from_deg, "limiting_wind": h.limiting_wind}
                        for h in c.headings
                    ],
                }
                for c in cases
            ],
        }
    )


def refuse_level3_options(args: argparse.Namespace) -> None:
    """``ValueError`` for a level-3 option at level 1 or 2."""
    for flag, given in (
        ("--winds", args.winds is not None),
        ("--workers", args.workers is not None),
        ("--scheduler", args.scheduler is not None),
        ("--resume", args.resume),
    ):
        if given:
            raise ValueError(f"{flag}: level 3 only (the time-domain sweep)")
