"""``rbk-sym mex``: write C MEX functions (MATLAB and GNU Octave) of the vessel, M_RB, C_RB, m2c and rbody.

Write C MEX sources for MATLAB and GNU Octave: <prefix>_M_RB(p), <prefix>_C_RB_lagrangian(p,
nu), <prefix>_nudot(nu, tau[, eta]), <prefix>_xdot(x, tau), with actuators <prefix>_xdot_u(x, u),
[A, B, u0] = <prefix>_linss(U), with [waves] [tau_wave1, tau_drift, zeta] =
<prefix>_wave_loads(t, eta, nu[, sea]), with [wind] tau_wind = <prefix>_wind_loads(t, eta, nu[,
wind]), and in mss/ MSS's m2c(M, nu), m2c3(M, nu) and [MRB, CRB] = rbody(m, R44, R55, R66, nu2,
r_bg); a build.m that compiles them in either (mex / mkoctfile --mex) and their help texts.
"""

from __future__ import annotations

import argparse
import sys

from rbk_sym.cli.common import flag_names, out_dir_options, vessel_option
from rbk_sym.io.jsonout import dumps as json_dumps
from rbk_sym.io.preamble import regenerate_command
from rbk_sym.io.vessel import load_vessel, vessel_files


def add_arguments(g: argparse.ArgumentParser) -> None:
    """The options of ``rbk-sym mex``."""
    vessel_option(g)
    g.add_argument("--prefix", metavar="NAME", help="function prefix (default: rbk_<vessel name>)")
    out_dir_options(g, "mex")
    g.add_argument("--json", action="store_true", help="print one JSON object")
    flag_names(g, out_dir="--out")


def run(args: argparse.Namespace) -> int:
    """Write the MEX sources; print what was written."""
    from rbk_sym.codegen.mex import check_mex_prefix, mex_files
    from rbk_sym.codegen.project import default_prefix, validate_prefix
    from rbk_sym.codegen.tree import check_tree, write_tree

    check_tree(args.out, force=args.force, inputs={"vessel": args.vessel})
    vessel = load_vessel(args.vessel)
    check_tree(args.out, force=args.force, inputs=vessel_files(vessel))  # and its hydro data
    default = default_prefix(vessel.name)
    prefix = check_mex_prefix(vessel, validate_prefix(args.prefix or default))
    print(f"rbk-sym mex: writing the MEX sources of {vessel.name} ...", file=sys.stderr)
    opts = {"--vessel": args.vessel, "--prefix": prefix if prefix != default else None}
    files = mex_files(vessel, prefix, regenerate_command("mex", opts, "DIR"))
    written = write_tree(args.out, files, force=args.force)
    mex = sorted(n.removesuffix(".c").rsplit("/", 1)[-1] for n in files
                 if n.endswith(".c") and not n.endswith("_core.c"))  # fmt: skip
    if args.json:
        print(json_dumps({"out": str(args.out), "prefix": prefix, "vessel": vessel.name,
                          "functions": mex, "files": sorted(files)}))  # fmt: skip
        return 0
    print(f"wrote {len(written)} files to {args.out}: {', '.join(mex)}")
    print(f"build: in MATLAB or GNU Octave, run('{args.out}/build.m')")
    return 0
