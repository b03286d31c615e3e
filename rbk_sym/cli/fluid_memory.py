"""``rbk-sym fluid-memory``: the radiation force's fluid memory as state-space models (Cummins).

Identify, for each coupling of a vessel's frequency-dependent added mass A(w) and damping B(w)
(a shipped hydro name or an .npz of import-hydro), a stable retardation model K_ij(s), passive
on the diagonal, of the lowest order whose fit of both A and B reaches R^2 0.99 (Perez and
Fossen's frequency-domain identification, as MSS's vessel2ss; see rbk_sym.marine.fluid_memory_fit);
or read MSS's own NAMEABC.mat. Write DIR/NAMEABC.mat (MSS's vesselABC) and DIR/NAMEABC.json (its
Ar, Br, Cr, Dr as 6 x 6 nested lists of matrices, MA = A_inf, MRB, G, the fit).
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

from rbk_sym.cli.common import positive
from rbk_sym.io.jsonout import dumps as json_dumps
from rbk_sym.io.paths import check_distinct, check_output_dir, check_output_file
from rbk_sym.marine.fluid_memory import FluidMemory
from rbk_sym.marine.hydro import HydroData


def add_arguments(g: argparse.ArgumentParser) -> None:
    """The options of ``rbk-sym fluid-memory``."""
    g.add_argument("hydro", metavar="HYDRO",
                   help="shipped hydro data (supply, s175, tanker, fpso, semisub, barge), an .npz "
                   "of import-hydro or bem, or MSS's NAMEABC.mat to convert")  # fmt: skip
    g.add_argument("--out", metavar="DIR", help="directory for NAMEABC.mat and NAMEABC.json")
    g.add_argument("--name", metavar="NAME", help="file names' stem (default: the data's name)")
    g.add_argument("--w-max", type=positive, metavar="RAD_S",
                   help="fit up to this frequency (default: waves of 1/20 the length)")  # fmt: skip
    g.add_argument("--max-order", type=int, default=12, metavar="N",
                   help="the highest order tried per coupling (2 to 20; default 12)")  # fmt: skip
    g.add_argument("--plot", metavar="FILE.png", help="A(w), B(w) of each DOF: data and model")
    g.add_argument("--json", action="store_true", help="print the fluid memory's JSON")


def run(args: argparse.Namespace) -> int:
    """Identify (or read), write, report."""
    from rbk_sym.io.fluid_memory_files import (
        fluid_memory_json,
        read_vessel_abc,
        write_fluid_memory,
    )
    from rbk_sym.io.hydro import load_hydro

    if not 2 <= args.max_order <= 20:
        raise ValueError(f"--max-order: must be 2 to 20 (got {args.max_order})")
    imported = str(args.hydro).lower().endswith(".mat")
    if imported and (args.w_max is not None or args.plot):
        raise ValueError("--w-max, --plot: only when identifying (not with MSS's *ABC.mat)")
    outs: dict[str, str | None] = {"plot": args.plot}
    name = args.name
    if args.out is not None:
        check_output_dir(args.out, "out")
    hydro = None if imported else load_hydro(args.hydro)
    if name is None:
        name = Path(args.hydro).stem.removesuffix("ABC") if hydro is None else hydro.name
    if not re.fullmatch(r"[A-Za-z0-9_-]{1,64}", name):
        raise ValueError(f"name: must be 1 to 64 letters, digits, - or _ (got {name!r})")
    if args.out is not None:
        outs |= {"out": str(Path(args.out) / f"{name}ABC.mat"),
                 "json": str(Path(args.out) / f"{name}ABC.json")}  # fmt: skip
        for k in ("out", "json"):
            if Path(args.out).is_dir():
                check_output_file(str(outs[k]), "out")
    if args.plot:
        check_output_file(args.plot, "plot", ".png")
    check_distinct({"hydro": args.hydro}, outs)

    def say(msg: str) -> None:
        print(f"rbk-sym fluid-memory: {msg}", file=sys.stderr, flush=True)

    if hydro is None:
        fm = read_vessel_abc(args.hydro)
    else:
        from rbk_sym.marine.fluid_memory_fit import default_w_max, fluid_memory

        top = args.w_max if args.w_max is not None else default_w_max(hydro)
        upto = f"up to {top:.3g} rad/s" if top is not None else "at every frequency"
        say(f"identifying {hydro.name}'s couplings {upto} ...")
        fm = fluid_memory(hydro, w_max=args.w_max, max_order=args.max_order, progress=say)
    data = fluid_memory_json(fm)
    if args.out is not None:
        Path(args.out).mkdir(parents=True, exist_ok=True)
        write_fluid_memory(fm, Path(outs["out"] or ""), Path(outs["json"] or ""))
    if args.plot and hydro is not None:
        _plot(args.plot, fm, hydro)
    if args.json:
        print(json_dumps(data))
        return 0
    print(f"{fm.name}: {fm.n_states} states ({fm.source})")
    print("  K_ij  order   R^2 A   R^2 B  stable  passive")
    for f in data["fit"]:
        r2 = [f"{x:7.4f}" if x is not None else "      -" for x in (f["r2_A"], f["r2_B"])]
        yes = {True: "yes", False: "no", None: "-"}
        print(f"  K{f['i']}{f['j']}  {f['order']:5d} {r2[0]} {r2[1]}  {yes[f['stable']]:6s}  "
              f"{yes[f['passive']]}")  # fmt: skip
    if args.out is not None:
        print(f"wrote {outs['out']} and {outs['json']}")
    return 0


def _plot(path: str, fm: FluidMemory, hydro: HydroData) -> None:
    import numpy as np

    from rbk_sym.plots.fluid_memory import plot_fluid_memory

    arr = hydro.arrays
    f = np.asarray(arr["freqs"], float).ravel()
    a, b = (np.asarray(arr[k], float) for k in ("A", "B"))
    a, b = (x[..., 0] if x.ndim == 4 else x for x in (a, b))
    use = (f > 0) & (f < 10)
    title = f"{hydro.name}: fluid memory, {fm.n_states} states"
    plot_fluid_memory(path, fm, f[use], a[:, :, use], b[:, :, use], title)
