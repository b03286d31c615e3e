"""The parametric library ``rbk.h`` / ``rbk.c`` (target ``c``), the same for every vessel.

Its SymPy derivation and CSE take seconds and give the same text for every vessel and run
(only the first comment's regenerate command differs), so the text after that comment is
kept in ``parametric.json`` beside this module, with the hash of the sources it is derived
from and SymPy's and CasADi's versions. ``generate`` takes the kept text while both hold and
derives it otherwise; a test
holds the kept text to a fresh derivation. After a change that moves the fingerprint:

    python -m rbk_sym.codegen.parametric
"""

from __future__ import annotations

import hashlib
import json
from importlib import resources
from importlib.metadata import version
from pathlib import Path

from rbk_sym.codegen.c_file import banner, render_header, render_source
from rbk_sym.codegen.routines import parametric_routines

__all__ = ["STORE", "derive", "fingerprint", "parametric_library", "versions"]

#: The kept library, beside this module
STORE = Path(__file__).with_name("parametric.json")
_WHAT_H = "Rigid-body kinetics, parametric in p = [m, xg, yg, zg, Ix, Iy, Iz, Ixy, Ixz, Iyz]."
_WHAT_C = "Rigid-body kinetics, parametric in p."
#: The modules the library is derived and printed from (a change elsewhere that moves it is
#: caught by the test that holds the kept text to a fresh derivation), and its templates
_SOURCES = (
    ("rbk_sym", ("names.py",)),
    ("rbk_sym.io", ("preamble.py",)),
    ("rbk_sym.rigid", None),
    ("rbk_sym.backend", ("__init__.py", "base.py", "sympy_backend.py")),
    ("rbk_sym.functions", ("__init__.py", "quantity.py", "builders.py")),
    ("rbk_sym.codegen", ("c_file.py", "printer.py", "routines.py", "parametric.py")),
)


def fingerprint() -> str:
    """The hash of the sources and templates the library comes from."""
    h = hashlib.sha256()
    files = []
    for pkg, names in _SOURCES:
        base = resources.files(pkg)
        chosen = [
            f
            for f in base.iterdir()
            if f.name.endswith(".py") and (names is None or f.name in names)
        ]
        files += sorted(chosen, key=lambda f: f.name)
    tpl = resources.files("rbk_sym.codegen.templates")
    files += sorted(
        (f for f in tpl.iterdir() if f.name.startswith("casadi_")), key=lambda f: f.name
    )
    for f in files:
        h.update(f.name.encode() + b"\0" + f.read_bytes() + b"\0")
    return h.hexdigest()


def versions() -> dict[str, str]:
    """SymPy's and CasADi's versions: their printers and simplifications shape the text."""
    return {p: version(p) for p in ("sympy", "casadi")}


def derive(command: str) -> tuple[str, str, dict[str, int]]:
    """``rbk.h``, ``rbk.c`` and each function's flops, derived and printed now."""
    par = parametric_routines()
    src, flops = render_source("rbk.h", _WHAT_C, command, par)
    return render_header("RBK_H", _WHAT_H, command, par), src, flops


def parametric_library(command: str) -> tuple[str, str, dict[str, int]]:
    """``rbk.h``, ``rbk.c`` (saying ``command`` regenerates them) and their functions' flops.

    The kept text when its fingerprint is today's, else :func:`derive`'s.
    """
    kept = json.loads(STORE.read_text()) if STORE.is_file() else None
    if kept is None or kept["fingerprint"] != fingerprint() or kept["versions"] != versions():
        return derive(command)
    return (banner(_WHAT_H, command) + kept["header"], banner(_WHAT_C, command) + kept["source"],
            {k: int(v) for k, v in kept["flops"].items()})  # fmt: skip


def main() -> None:
    """Derive the library and keep it in :data:`STORE`."""
    command = "rbk-sym generate --out DIR"
    head, src, flops = derive(command)
    bh, bc = banner(_WHAT_H, command), banner(_WHAT_C, command)
    assert head.startswith(bh) and src.startswith(bc)
    kept = {"fingerprint": fingerprint(), "versions": versions(), "header": head[len(bh):],
            "source": src[len(bc):], "flops": flops}  # fmt: skip
    STORE.write_text(json.dumps(kept, indent=1, sort_keys=True) + "\n")
    print(f"wrote {STORE}")


if __name__ == "__main__":
    main()
