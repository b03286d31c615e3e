"""The parametric library ``rbk.h`` / ``rbk.c`` (target ``c``), the same for every vessel.

Its SymPy derivation and CSE take seconds and give the same text for every vessel and run
(only the first comment's regenerate command differs), so the text after that comment is
kept in ``parametric.json`` beside this module, with the hash of the sources it is derived
from and the libraries' versions (as :mod:`rbk_sym.verify.kept` keeps the verification
report). ``generate`` takes the kept text while both hold and derives it otherwise; a test
holds the kept text to a fresh derivation. After a change that moves the fingerprint:

    python -m rbk_sym.codegen.parametric
"""

from __future__ import annotations

import json
import pkgutil
from importlib import resources
from pathlib import Path

from rbk_sym import rigid as rigid_pkg
from rbk_sym.codegen.c_file import banner, render_header, render_source
from rbk_sym.codegen.routines import parametric_routines
from rbk_sym.verify.kept import fingerprint as kept_fingerprint
from rbk_sym.verify.kept import versions

__all__ = ["STORE", "derive", "fingerprint", "parametric_library"]

#: The kept library, beside this module
STORE = Path(__file__).with_name("parametric.json")
_WHAT_H = "Rigid-body kinetics, parametric in p = [m, xg, yg, zg, Ix, Iy, Iz, Ixy, Ixz, Iyz]."
_WHAT_C = "Rigid-body kinetics, parametric in p."
#: The modules the library is derived and printed from (a change elsewhere that moves it is
#: caught by the test that holds the kept text to a fresh derivation)
_MODULES = (
    "rbk_sym.names", "rbk_sym.io.preamble", "rbk_sym.backend", "rbk_sym.backend.base",
    "rbk_sym.backend.sympy_backend", "rbk_sym.functions", "rbk_sym.functions.quantity",
    "rbk_sym.functions.builders", "rbk_sym.codegen.c_file", "rbk_sym.codegen.printer",
    "rbk_sym.codegen.routines", "rbk_sym.codegen.parametric",
)  # fmt: skip


def fingerprint() -> str | None:
    """The hash of the modules (the rigid body's all) and templates the library comes from."""
    rigid = [f"rbk_sym.rigid.{m.name}" for m in pkgutil.iter_modules(rigid_pkg.__path__)]
    tpl = resources.files("rbk_sym.codegen.templates")
    templates = sorted(
        (f for f in tpl.iterdir() if f.name.startswith("casadi_")), key=lambda f: f.name
    )
    return kept_fingerprint([*_MODULES, "rbk_sym.rigid", *rigid], templates)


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
