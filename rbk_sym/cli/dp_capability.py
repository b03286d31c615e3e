"""``rbk-sym dp-capability``: the weather a vessel holds from each heading (DNV-ST-0111).

Intact and with each redundancy group lost in turn (``--failures single``): the limiting wind
from each heading, the DP capability numbers A B C D, a CSV and a polar plot.

- Level 1: the standard's own force formulas from the main dimensions and its thrust from the
  power (:class:`~rbk_sym.marine.dnv_balance.Level1`), of a vessel file's ``[dp_level1]`` or a
  DPCAP47 ``.DPV`` file.
- Level 2: the vessel's own wind model, current model and wave-drift data against its thrusters
  and the constrained allocation; the models come from the vessel file's ``[wind]`` and
  ``[waves]`` (its hydrodynamic data), or a ``--scenario``'s.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from rbk_sym.cli.common import flag_names, positive, progress_stream
from rbk_sym.cli.dp_level3 import (
    add_level3_arguments,
    level3_json,
    refuse_level3_options,
    run_level3,
)
from rbk_sym.io.dpv import load_dpv
from rbk_sym.io.jsonout import dumps as json_dumps
from rbk_sym.io.vessel import load_vessel
from rbk_sym.io.vessel_checks import warn_environment_fit
from rbk_sym.marine.allocation import Allocator
from rbk_sym.marine.dnv_balance import Level1
from rbk_sym.marine.dp_capability import (
    AllocatorBalance,
    Balance,
    CapabilityCase,
    capability,
    capability_numbers,
)
from rbk_sym.marine.dp_environment import Environment
from rbk_sym.marine.dp_weather import DYNAMIC_ALLOWANCE
from rbk_sym.names import TAU_NAMES
from rbk_sym.progress import Progress

__all__ = ["add_arguments", "failure_cases", "run"]

_XYN = [TAU_NAMES[k] for k in (0, 1, 5)]


def add_arguments(g: argparse.ArgumentParser) -> None:
    """The options of ``rbk-sym dp-capability``."""
    g.add_argument("--vessel", metavar="FILE|NAME|FILE.DPV",
                   help="vessel TOML file or shipped name (default osv), or at level 1 a "
                   "DPCAP47 .DPV file")  # fmt: skip
    g.add_argument("--scenario", metavar="NAME|FILE.toml",
                   help="take the wind model and the hydrodynamic data from this scenario's "
                   "[wind] and [waves] (default: the vessel file's)")  # fmt: skip
    g.add_argument("--level", type=int, choices=(1, 2, 3), default=2,
                   help="DNV-ST-0111's level: 1 the standard's formulas from the main "
                   "dimensions, 2 the vessel's own models (default), 3 the time-domain sweep")  # fmt: skip
    g.add_argument("--failures", default="single", metavar="none|single|NAME,...",
                   help="intact only, each redundancy group lost in turn (default), or the "
                   "thrusters named lost together")  # fmt: skip
    g.add_argument("--headings-deg", type=positive, default=10.0, metavar="DEG",
                   help="the headings' spacing (deg from the bow, default 10)")  # fmt: skip
    g.add_argument("--dynamic-allowance", type=positive, default=DYNAMIC_ALLOWANCE, metavar="K",
                   help=f"the factor on the mean loads (default {DYNAMIC_ALLOWANCE}, the standard's)")  # fmt: skip
    g.add_argument("--out", metavar="DIR", help="write DIR/capability.csv")
    g.add_argument(
        "--plot", metavar="FILE.png", help="the polar plot (intact solid, worst failure dashed)"
    )
    g.add_argument("--json", action="store_true", help="print one JSON object")
    add_level3_arguments(g)
    flag_names(g, headings_deg="--headings-deg", dynamic_allowance="--dynamic-allowance")


def failure_cases(balance: Balance, text: str) -> list[tuple[str, ...]]:
    """Intact, then the cases ``--failures`` names: each redundancy group, or the names given."""
    cases: list[tuple[str, ...]] = [()]
    if text == "none":
        return cases
    groups = balance.groups()
    if text == "single":
        return [*cases, *groups.values()]
    names = tuple(n.strip() for n in text.split(",") if n.strip())
    if not names:
        raise ValueError("--failures: must be none, single or thruster names (got '')")
    known = [n for g in groups.values() for n in g]
    for n in names:
        if n not in known:
            raise ValueError(f"--failures: no thruster {n!r} (the vessel's: {', '.join(known)})")
    return [*cases, names]


def _record(cases: list[CapabilityCase]) -> list[dict[str, Any]]:
    return [{
        "failed": list(c.failed) or None,
        "headings": [{
            "from_deg": h.from_deg, "limiting_wind": h.limiting_wind, "beaufort": h.beaufort,
            "beyond_table": h.beyond_table,
            "tau_limit": dict(zip(_XYN, map(float, h.tau_limit), strict=True)),
            "tau_over": dict(zip(_XYN, map(float, h.tau_over), strict=True)),
        } for h in c.headings],
    } for c in cases]  # fmt: skip


def _csv(path: Path, cases: list[CapabilityCase]) -> None:
    from rbk_sym.io.atomic import atomic_file

    head = "failed,from_deg,limiting_wind_m_s,beaufort,beyond_table," + ",".join(
        f"{k}_limit" for k in _XYN) + "," + ",".join(f"{k}_over" for k in _XYN)  # fmt: skip
    rows = [head]
    for c in cases:
        for h in c.headings:
            rows.append(",".join([
                "+".join(c.failed) or "none", f"{h.from_deg:g}", f"{h.limiting_wind:.4f}",
                str(h.beaufort), str(int(h.beyond_table)),
                *(f"{v:.6g}" for v in (*h.tau_limit, *h.tau_over)),
            ]))  # fmt: skip
    with atomic_file(path) as tmp:
        tmp.write_text("\n".join(rows) + "\n", encoding="utf-8")


def _level1(args: argparse.Namespace) -> tuple[Level1, str]:
    """The level-1 vessel of ``--vessel``: a ``.DPV`` file, or a vessel file's [dp_level1]."""
    if args.scenario:
        raise ValueError("--scenario: level 1 takes the standard's weather and formulas, "
                         "not a scenario's (level 2 takes its models)")  # fmt: skip
    name = args.vessel or "osv"
    if name.lower().endswith(".dpv"):
        level1 = load_dpv(name)
    else:
        vessel = load_vessel(name)
        if vessel.dp_level1 is None:
            raise ValueError(f"--vessel: {vessel.name} has no [dp_level1] section (level 1's "
                             "main dimensions and thrusters), nor is it a .DPV file")  # fmt: skip
        level1 = vessel.dp_level1
    level1 = replace(level1, dynamic_allowance=args.dynamic_allowance)
    return level1, "waves: the standard's drift formulas (3.7)"


def _level2(args: argparse.Namespace) -> tuple[AllocatorBalance, str]:
    """The vessel's own models against its allocation (``--scenario``'s wind and waves)."""
    if args.vessel and args.vessel.lower().endswith(".dpv"):
        raise ValueError("--vessel: a .DPV file holds level 1's data only (use --level 1)")
    vessel = load_vessel(args.vessel or "osv")
    if args.level == 2:  # level 3's closed loop carries the memory's states
        vessel.model.without_memory("dp-capability --level 2")
    if vessel.actuators is None:
        raise ValueError(f"--vessel: {vessel.name} has no [[actuators]] section")
    if args.scenario:
        from rbk_sym.mpc.scenario import load_scenario

        sea, wind = load_scenario(args.scenario).weather(vessel)
    else:
        sea, wind = vessel.sea, vessel.wind
    warn_environment_fit(float(vessel.body.m), sea, wind)
    env = Environment.of(vessel, sea, wind, dynamic_allowance=args.dynamic_allowance)
    drift = "the mean drift of " + env.hydro.name if env.has_drift and env.hydro else (
        "none (no drift data)")  # fmt: skip
    return AllocatorBalance(Allocator(vessel.actuators, "3dof"), env), f"waves: {drift}"


def _print_worst(result: list[CapabilityCase], beaufort: bool) -> None:
    """Each case's worst heading, a line each."""
    for c in result:
        worst = min(c.headings, key=lambda h: h.limiting_wind)
        bf = f"(Beaufort {worst.beaufort}) " if beaufort else ""
        print(
            f"  {', '.join(c.failed) or 'intact':32} worst {worst.limiting_wind:6.2f} m/s "
            f"{bf}from {worst.from_deg:g} deg"
        )


def _print_level3(args: argparse.Namespace, name: str, record: dict[str, Any],
                  result: list[CapabilityCase]) -> int:  # fmt: skip
    if args.json:
        print(level3_json(name, record, result))
        return 0
    print(f"DP capability of {name}, DNV-ST-0111 level 3 ({record['duration']:g} s a case, held "
          f"within {record['footprint_m']:g} m and {record['footprint_deg']:g} deg; "
          f"{record['cases_run']} cases in {record['cases_csv']})")  # fmt: skip
    _print_worst(result, beaufort=False)
    return 0


def run(args: argparse.Namespace) -> int:
    """Find the limiting winds; print them (or JSON), write the CSV and the plot."""
    from rbk_sym.io.paths import check_output_dir, check_output_file

    if not 1 <= args.headings_deg <= 90 or (360 / args.headings_deg) % 1 > 1e-9:
        raise ValueError(
            f"--headings-deg: must divide 360 and be from 1 to 90 (got {args.headings_deg:g})"
        )
    plot = check_output_file(args.plot, "--plot", ".png") if args.plot else None
    out = check_output_dir(args.out, "--out") if args.out else None
    balance: Balance
    if args.level == 1:
        balance, drift = _level1(args)
        for note in balance.notes:
            print(f"dp-capability: assumed: {note}", file=sys.stderr)
        name = balance.name
    else:
        balance, drift = _level2(args)
        name = balance.environment.vessel.name
    cases = failure_cases(balance, args.failures)
    headings = [float(h) for h in np.arange(0.0, 360.0 - 1e-9, args.headings_deg)]
    with Progress(progress_stream(args)) as bar:
        if args.level == 3:
            result, record = run_level3(args, cases, balance, bar.update)
        else:
            refuse_level3_options(args)
            result = capability(balance, cases, headings, bar.update)
    title = f"DNV-ST-0111 level {args.level}"
    if plot is not None:
        from rbk_sym.plots.capability import plot_capability

        plot_capability(plot, result, f"{name}: DP capability, {title}")
    if args.level == 3:
        return _print_level3(args, name, record, result)
    numbers = capability_numbers(result)
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        _csv(out / "capability.csv", result)
    if args.json:
        print(json_dumps({
            "vessel": name, "level": args.level, "dynamic_allowance": args.dynamic_allowance,
            "wave_drift": drift.removeprefix("waves: "), "numbers": numbers,
            "cases": _record(result),
        }))  # fmt: skip
        return 0
    print(f"DP capability of {name}, {title} (dynamic allowance {args.dynamic_allowance:g}; "
          f"{drift}): A {numbers['A']}, B {numbers['B']}, C {numbers['C']}, D {numbers['D']}")  # fmt: skip
    _print_worst(result, beaufort=True)
    return 0
