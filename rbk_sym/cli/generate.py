"""``rbk-sym generate``: emit C sources (CasADi ABI and plain wrappers), CMake, the linear model, the report.

Write C99 sources for the parametric model (rbk_*) and the vessel-specialized one (<prefix>_*),
a CMake library, an RK4 example, the linear model and the verification report into DIR.
"""

from __future__ import annotations

import argparse
import sys

from rbk_sym.cli.common import finite, flag_names, out_dir_options, positive, vessel_option
from rbk_sym.io.vessel import load_vessel, vessel_files


def add_arguments(g: argparse.ArgumentParser) -> None:
    """The options of ``rbk-sym generate``."""
    vessel_option(g)
    g.add_argument("--prefix", metavar="NAME", help="C prefix (default: rbk_<vessel name>)")
    g.add_argument("--U", type=finite, default=1.0, metavar="SPEED", help="m/s (default 1)")
    g.add_argument("--dt", type=positive, default=0.1, metavar="SECONDS", help="ZOH step (0.1)")
    # required: a default of generated/ would overwrite the checkout's committed tree
    out_dir_options(g, None)
    flag_names(g, out_dir="--out")


def run(args: argparse.Namespace) -> int:
    """Verify the model, then write the tree; exit 1 if the model fails its verification."""
    from rbk_sym.codegen.project import (
        default_prefix,
        example_run,
        generate_files,
        linear_model,
        validate_prefix,
    )
    from rbk_sym.codegen.tree import check_tree, write_tree
    from rbk_sym.verify import report_files
    from rbk_sym.verify.background import proven, verifying

    if args.prefix is not None:
        validate_prefix(args.prefix)
    check_tree(args.out, force=args.force, inputs={"vessel": args.vessel})
    vessel = load_vessel(args.vessel)
    check_tree(args.out, force=args.force, inputs=vessel_files(vessel))  # and its hydro data
    prefix = validate_prefix(args.prefix or default_prefix(vessel.name))
    linear_model(vessel, args.U, args.dt)  # U and dt checked before the work
    example_run(vessel, args.U)

    def say(phase: str) -> None:
        print(f"rbk-sym generate: {phase} ...", file=sys.stderr, flush=True)

    with verifying() as report:
        kept = proven()
        say("verifying the model: the report kept for this code" if kept
            else "verifying the model (in a second process)")  # fmt: skip
        files, flops = generate_files(vessel, prefix, args.U, args.dt, progress=say)
        if not kept:
            say("waiting for the verification")
        rep = report()
    if not rep.passed:
        print("rbk-sym generate: the model failed its own verification; nothing written",
              file=sys.stderr)  # fmt: skip
        return 1
    files |= report_files(rep)
    written = write_tree(args.out, files, force=args.force)
    print(f"wrote {len(written)} files to {args.out}")
    for name in sorted(flops):
        print(f"  {name:28} {flops[name]:5d} flops")
    return 0
