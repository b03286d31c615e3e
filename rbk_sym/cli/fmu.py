"""``rbk-sym fmu``: write the vessel as an FMU (FMI 2.0 or 3.0, Model Exchange and Co-Simulation, binary).

Write an FMI 2.0 or 3.0 FMU of the vessel's 6-DOF model: Model Exchange and Co-Simulation (RK4
with substeps of the parameter rk4_step), its C sources and a binary for this platform (built
with the system's C compiler). Inputs: the actuators' commands, or tau; parameters: the current
(the vessel file's sea state and wind, if it has them) and the initial state; outputs: eta, nu
and nu_dot (and the sea's and wind's loads and the wave elevation).
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from rbk_sym.cli.common import check_outputs, vessel_option
from rbk_sym.io.atomic import atomic_file
from rbk_sym.io.jsonout import dumps as json_dumps
from rbk_sym.io.paths import check_output_file
from rbk_sym.io.preamble import regenerate_command
from rbk_sym.io.vessel import load_vessel, vessel_files
from rbk_sym.temporaries import temporary_directory

CFLAGS = ["-std=c99", "-O2", "-fPIC", "-shared", "-Wall", "-Wextra", "-Wpedantic", "-Werror"]


def add_arguments(g: argparse.ArgumentParser) -> None:
    """The options of ``rbk-sym fmu``."""
    vessel_option(g)
    g.add_argument("--fmi", choices=("2", "3"), default="2", help="FMI version (default 2)")
    g.add_argument("--out", metavar="FILE.fmu", help="default: <vessel name>.fmu here, each "
                   "character other than a letter, digit, - or _ made _; DIR/ puts that name "
                   "in DIR")  # fmt: skip
    g.add_argument("--json", action="store_true", help="print one JSON object")


def _compile(files: dict[str, str], ident: str) -> bytes:
    """The shared library of the FMU's sources, by the system's C compiler."""
    cc = os.environ.get("CC") or shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        raise ValueError("fmu: no C compiler (cc or gcc, or set CC) to build the binary")
    with temporary_directory("rbk_fmu_") as src:
        for name, text in files.items():
            if name.startswith("sources/"):
                (src / name.removeprefix("sources/")).write_text(text)
        lib = src / f"{ident}.so"
        sources = sorted(str(src / Path(n).name) for n in files if n.endswith(".c"))
        cmd = [cc, *CFLAGS, f"-I{src}", *sources, "-o", str(lib), "-lm"]
        env = {**os.environ, "TMPDIR": str(src)}  # the compiler's temporaries go with ours
        r = subprocess.run(cmd, capture_output=True, text=True, check=False, env=env)
        if r.returncode != 0:
            first = (r.stderr.strip().splitlines() or ["(no message)"])[0]
            raise ValueError(f"fmu: the C compiler failed: {first}")
        return lib.read_bytes()


def default_out(vessel_name: str) -> Path:
    """``<name>.fmu`` in the working directory, whatever the name holds (never a path)."""
    stem = re.sub(r"[^A-Za-z0-9_-]", "_", vessel_name, flags=re.ASCII)
    return Path(f"{stem}.fmu")


def run(args: argparse.Namespace) -> int:
    """Build and write the FMU; print what was written."""
    try:
        import fmpy  # noqa: F401  (the FMI headers come from FMPy's copy)
    except ImportError:
        raise ValueError(
            "fmpy: not installed (pip install fmpy); it supplies the FMI headers"
        ) from None
    from rbk_sym.codegen.fmu import fmu_files, platform_dir, write_fmu
    from rbk_sym.codegen.project import default_prefix

    vessel = load_vessel(args.vessel)
    ident = default_prefix(vessel.name)
    out = default_out(vessel.name)
    if args.out is not None:  # a trailing / names the directory the default name goes in
        out = Path(args.out) / out.name if args.out.endswith(("/", os.sep)) else Path(args.out)
    check_output_file(out, "out")
    check_outputs(vessel_files(vessel), {"out": str(out)})
    print(f"rbk-sym fmu: building {ident} from {vessel.name} ...", file=sys.stderr)
    fmi_flag = args.fmi if args.fmi != "2" else None  # the default is not repeated
    command = regenerate_command("fmu", {"--vessel": args.vessel, "--fmi": fmi_flag}, "FILE.fmu")
    files = fmu_files(vessel, ident, command, args.fmi)
    binary = _compile(files, ident)
    with atomic_file(out) as tmp:
        write_fmu(files, binary, ident, tmp, args.fmi)
    fmi, where = f"{args.fmi}.0", platform_dir(args.fmi)
    info = {"out": str(out), "model_identifier": ident, "vessel": vessel.name, "fmi": fmi,
            "platform": where, "bytes": out.stat().st_size}  # fmt: skip
    print(json_dumps(info) if args.json else
          f"wrote {out}: FMI {fmi} ME + CS, {ident}, binary for {where}")  # fmt: skip
    return 0
