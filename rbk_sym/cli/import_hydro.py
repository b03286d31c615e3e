"""``rbk-sym import-hydro``: convert MSS's vessel hydrodynamic data (a MAT file) to rbk-sym's.

Read MSS's vessel structure (MAT v5, as in MSS's HYDRO/vessels_shipx and HYDRO/vessels_wamit:
main particulars, headings, speeds, force and motion RAOs, mean drift) and write it as
DIR/NAME.npz (rbk-sym hydro format 2; see rbk_sym.io.hydro), which needs no MATLAB or scipy
to read. Shipped already: supply, s175, tanker.
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

from rbk_sym.io.jsonout import dumps as json_dumps
from rbk_sym.io.paths import check_distinct, check_output_dir, check_output_file


def add_arguments(g: argparse.ArgumentParser) -> None:
    """The options of ``rbk-sym import-hydro``."""
    g.add_argument("mat", metavar="FILE.mat", help="MSS's vessel structure (MAT v5)")
    g.add_argument("--out", metavar="DIR", required=True, help="directory for NAME.npz")
    g.add_argument("--name", metavar="NAME", help="file name (default: the MAT file's stem)")
    g.add_argument("--json", action="store_true", help="print one JSON object")


def run(args: argparse.Namespace) -> int:
    """Read, check, write; print what was written."""
    from rbk_sym.io.hydro import read_mss_mat, write_hydro

    name = args.name if args.name is not None else Path(args.mat).stem
    if not re.fullmatch(r"[A-Za-z0-9_-]{1,64}", name):
        raise ValueError(f"name: must be 1 to 64 letters, digits, - or _ (got {name!r})")
    check_output_dir(args.out, "out")
    out = Path(args.out) / f"{name}.npz"
    if out.parent.is_dir():  # else the directory is made, empty
        check_output_file(out, "out")
    check_distinct({"mat": args.mat}, {"out": str(out)})
    print(f"rbk-sym import-hydro: reading {args.mat} ...", file=sys.stderr)
    h = read_mss_mat(args.mat)
    write_hydro(h, out)
    rao = h.forceRAO
    info = {"out": str(out), "name": name, "frequencies": int(rao.w.size),
            "headings": int(h.headings.size), "speeds": int(h.velocities.size),
            "motionRAO": h.motionRAO is not None, "driftfrc": h.driftfrc is not None}  # fmt: skip
    print(json_dumps(info) if args.json else
          f"wrote {out}: {rao.w.size} frequencies, {h.headings.size} headings, "
          f"{h.velocities.size} speeds")  # fmt: skip
    return 0
