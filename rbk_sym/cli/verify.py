"""``rbk-sym verify``: prove every identity of Chapter 3 (SymPy exact, CasADi numeric) and write a report.

Prove the chapter's identities for a fully symbolic body (default) or a vessel's numbers; write
DIR/verification.md and DIR/verification.json. Exit status 0: all passed, 1: a check failed, 2:
bad input.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from rbk_sym.cli.common import check_outputs, flag_names, vessel_option
from rbk_sym.io.paths import check_output_dir
from rbk_sym.io.vessel import load_vessel, vessel_files

__all__ = ["MAX_SAMPLES", "add_arguments", "run"]

#: Most random samples per numeric check (each holds a body, velocities and free terms).
MAX_SAMPLES = 100_000


def add_arguments(v: argparse.ArgumentParser) -> None:
    """The options of ``rbk-sym verify``."""
    vessel_option(v, "the fully symbolic body; a vessel verifies at its numbers")
    v.add_argument("--out", metavar="DIR", default="verification", help="default: verification/")
    v.add_argument(
        "--samples",
        type=int,
        default=1000,
        help=f"random samples per numeric check (default 1000, at most {MAX_SAMPLES})",
    )
    v.add_argument(
        "--reproducible",
        action="store_true",
        help="leave out timings and bound errors by a decade: byte-identical on every machine",
    )
    flag_names(v, out_dir="--out")


def run(args: argparse.Namespace) -> int:
    """Run the checks, write the report; exit 0 when every check passed, else 1."""
    from rbk_sym.io.atomic import write_files_atomically
    from rbk_sym.verify import report_files, report_text, run_verification

    if not 1 <= args.samples <= MAX_SAMPLES:
        raise ValueError(f"samples: must be from 1 to {MAX_SAMPLES} (got {args.samples})")
    check_output_dir(args.out, "out_dir")
    vessel = load_vessel(args.vessel) if args.vessel else None
    if vessel is not None:
        report = ("verification.md", "verification.json")
        check_outputs(vessel_files(vessel), {f"out_dir ({n})": Path(args.out) / n for n in report})
    rep = run_verification(vessel, samples=args.samples, timings=not args.reproducible)
    written = write_files_atomically(args.out, report_files(rep))
    print(report_text(rep))
    print("wrote " + ", ".join(str(p) for p in written))
    return 0 if rep.passed else 1
