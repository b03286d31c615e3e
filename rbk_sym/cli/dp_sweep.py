"""A DNV-ST-0111 level-3 sweep: its cases on a Dask cluster, each kept the moment it ends.

The cases are the headings x the failure cases x the winds: the ``--winds`` given, or for each
(heading, failure) the limiting wind found as levels 1 and 2 find it, up Table 2-1's steps
from calm until one is not held, then by bisection to ``tolerance`` (m/s). A chain's next wind
follows from its results alone, so the chains run side by side and a resumed sweep replays the
cases it has and computes only the rest.

Each case's environment (:meth:`~rbk_sym.marine.dp_level3.Level3Setup.inputs`) is drawn here
from its own seed; a worker (:func:`~rbk_sym.codegen.dp3_c.run_case`) compiles the closed
loop's sources once and runs the case. As each case ends its result
is written to ``DIR/cases/<key>.json`` (atomically: whole or not at all) and ``DIR/cases.csv``
rewritten from every case so far, so a sweep killed at any time loses no finished case and
``resume`` computes only what is missing. ``DIR/sweep.json`` holds the settings; a resumed
sweep must have the same.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from rbk_sym.codegen.dp3_c import run_case
from rbk_sym.io.atomic import atomic_file
from rbk_sym.marine.dp_level3 import Level3Case, Level3Result, Level3Setup
from rbk_sym.marine.dp_weather import BEAUFORT

__all__ = ["CSV_COLUMNS", "Sweep", "limits", "run_sweep"]

CSV_COLUMNS = (
    "heading_deg",
    "wind_m_s",
    "failed",
    "held",
    "max_position_m",
    "max_heading_deg",
    "seed",
)
_STEPS = tuple(row[1] for row in BEAUFORT[1:])


@dataclass(frozen=True, kw_only=True)
class Sweep:
    """What a sweep runs: its headings (deg), failure cases, winds (m/s; None: bisection)."""

    headings: tuple[float, ...]
    failures: tuple[tuple[str, ...], ...]
    winds: tuple[float, ...] | None
    tolerance: float
    duration: float
    footprint_m: float
    footprint_deg: float

    def settings(self, vessel: str, scenario: str) -> dict[str, Any]:
        """The record ``DIR/sweep.json`` keeps: a resumed sweep must match it."""
        d = asdict(self)
        d["failures"] = [list(f) for f in self.failures]
        return {"vessel": vessel, "scenario": scenario, **d}


def _chain(
    results: dict[str, Level3Result], heading: float, failed: tuple[str, ...], tolerance: float
) -> Iterator[Level3Case]:
    """The cases of one (heading, failure) in order: each next one from the results so far.

    Yields a case not yet in ``results`` and stops (to be called again when it is); ends
    when the limit is found.
    """

    def held(w: float) -> bool | None:
        r = results.get(Level3Case(heading, round(w, 3), failed).key)
        return None if r is None else r.held

    lo, hi = 0.0, None
    for w in _STEPS:
        h = held(w)
        if h is None:
            yield Level3Case(heading, round(w, 3), failed)
            return
        if not h:
            hi = w
            break
        lo = w
    if hi is None:
        return
    while hi - lo > tolerance:
        mid = round(0.5 * (lo + hi), 3)
        if not lo < mid < hi:  # the winds' millimetre per second: no narrower
            return
        h = held(mid)
        if h is None:
            yield Level3Case(heading, mid, failed)
            return
        lo, hi = (mid, hi) if h else (lo, mid)


def limits(
    results: dict[str, Level3Result], sweep: Sweep
) -> dict[tuple[float, tuple[str, ...]], float]:
    """The limiting wind of each (heading, failure): the highest wind held below any not held."""
    out = {}
    for f in sweep.failures:
        for h in sweep.headings:
            rs = sorted(
                (r for r in results.values() if r.case.heading_deg == h and r.case.failed == f),
                key=lambda r: r.case.wind,
            )
            lim = 0.0
            for r in rs:
                if not r.held:
                    break
                lim = r.case.wind
            out[(h, f)] = lim
    return out


def _load(out: Path) -> dict[str, Level3Result]:
    res = {}
    for p in sorted((out / "cases").glob("*.json")):
        d = json.loads(p.read_text("utf-8"))
        case = Level3Case(float(d["heading_deg"]), float(d["wind_m_s"]), tuple(d["failed"]))
        res[case.key] = Level3Result(
            case=case,
            held=bool(d["held"]),
            max_position_m=float(d["max_position_m"]),
            max_heading_deg=float(d["max_heading_deg"]),
            seed=int(d["seed"]),
        )
    return res


def _row(r: Level3Result) -> dict[str, Any]:
    return {
        "heading_deg": r.case.heading_deg,
        "wind_m_s": r.case.wind,
        "failed": list(r.case.failed),
        "held": r.held,
        "max_position_m": r.max_position_m,
        "max_heading_deg": r.max_heading_deg,
        "seed": r.seed,
    }


def _keep(out: Path, r: Level3Result, results: dict[str, Level3Result]) -> None:
    """The case's file, then the CSV of every case so far: each written whole or not at all."""
    with atomic_file(out / "cases" / f"{r.case.key}.json") as tmp:
        tmp.write_text(json.dumps(_row(r), sort_keys=True) + "\n", encoding="utf-8")
    results[r.case.key] = r
    lines = [",".join(CSV_COLUMNS)]
    for k in sorted(results):
        x = results[k]
        lines.append(
            f"{x.case.heading_deg:g},{x.case.wind:g},{'+'.join(x.case.failed) or 'none'},"
            f"{int(x.held)},{x.max_position_m:.6f},{x.max_heading_deg:.6f},{x.seed}"
        )
    with atomic_file(out / "cases.csv") as tmp:
        tmp.write_text("\n".join(lines) + "\n", encoding="utf-8")


def _start(out: Path, settings: dict[str, Any], resume: bool) -> dict[str, Level3Result]:
    record = out / "sweep.json"
    if record.exists() or (out / "cases").exists():
        if not resume:
            raise ValueError(
                f"--out: {out} holds a sweep already; --resume goes on with it "
                "(or give another DIR)"
            )
        old = json.loads(record.read_text("utf-8")) if record.exists() else {}
        if old != json.loads(json.dumps(settings)):
            diff = sorted(k for k in settings if old.get(k) != json.loads(json.dumps(settings[k])))
            raise ValueError(f"--resume: {out}'s sweep has other settings ({', '.join(diff)})")
        for stale in (out / "cases").glob(".*.tmp"):  # a write the kill cut short
            stale.unlink()
        return _load(out)
    out.mkdir(parents=True, exist_ok=True)
    with atomic_file(record) as tmp:
        tmp.write_text(json.dumps(settings, sort_keys=True, indent=1) + "\n", encoding="utf-8")
    return {}


def _pending(results: dict[str, Level3Result], sweep: Sweep, running: set[str]) -> list[Level3Case]:
    if sweep.winds is not None:
        cases = [
            Level3Case(h, w, f) for f in sweep.failures for h in sweep.headings for w in sweep.winds
        ]
        return [c for c in cases if c.key not in results and c.key not in running]
    out = []
    for f in sweep.failures:
        for h in sweep.headings:
            for c in _chain(results, h, f, sweep.tolerance):
                if c.key not in running:
                    out.append(c)
    return out


def run_sweep(
    setup: Level3Setup,
    sweep: Sweep,
    sources: dict[str, str],
    out: Path,
    settings: dict[str, Any],
    client: Any,
    build_dir: str,
    resume: bool = False,
    progress: Callable[[str], None] | None = None,
) -> dict[str, Level3Result]:
    """Run every case of ``sweep`` not under ``out`` on the Dask ``client``; all results."""
    from dask.distributed import as_completed

    results = _start(out, settings, resume)
    src = client.scatter(sources, broadcast=True)
    running: dict[Any, str] = {}
    t0, done0 = time.monotonic(), len(results)
    seq = as_completed()

    def submit(cases: Sequence[Level3Case]) -> None:
        for c in cases:
            fut = client.submit(
                run_case,
                src,
                build_dir,
                setup.inputs(c),
                c,
                sweep.duration,
                sweep.footprint_m,
                sweep.footprint_deg,
                key=f"dp3-{c.key}",
                pure=False,
            )
            running[fut] = c.key
            seq.add(fut)

    submit(_pending(results, sweep, set(running.values())))
    for fut in seq:
        r = fut.result()
        del running[fut]
        _keep(out, r, results)
        submit(_pending(results, sweep, set(running.values())))
        if progress is not None:
            progress(_progress(results, sweep, len(results) - done0, len(running), t0))
    return results


def _progress(
    results: dict[str, Level3Result], sweep: Sweep, new: int, running: int, t0: float
) -> str:
    """The count, and the time left at this run's pace (by the cases left, or chains left)."""
    rate = (time.monotonic() - t0) / max(new, 1)
    if sweep.winds is not None:
        total = len(sweep.headings) * len(sweep.failures) * len(sweep.winds)
        left = rate * (total - len(results))
        return f"dp-capability: {len(results)}/{total} cases, about {left:.0f} s left"
    chains = len(sweep.headings) * len(sweep.failures)
    open_ = sum(
        1
        for f in sweep.failures
        for h in sweep.headings
        if next(_chain(results, h, f, sweep.tolerance), None) is not None
    )
    per_chain = len(results) / max(chains - open_, 1) if open_ < chains else 8.0
    return (
        f"dp-capability: {len(results)} cases, {chains - open_}/{chains} limits found, about "
        f"{rate * max(open_ * per_chain / 2, running):.0f} s left"
    )
