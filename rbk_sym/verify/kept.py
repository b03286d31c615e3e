"""The symbolic body's verification report, kept for the code it proves.

``rbk-sym generate`` attaches the verification of the fully symbolic body, which depends on
nothing but the code: the same modules give the same report. It is kept in
``symbolic_report.json`` beside this module with the modules the verification ran (the
``rbk_sym`` modules it imported), the hash of their sources and SymPy's, CasADi's and NumPy's
versions; while both hold, ``generate`` takes the kept report, and otherwise it proves the
model again. A test holds the kept report to a fresh run. After a change:

    python -m rbk_sym.verify.kept
"""

from __future__ import annotations

import hashlib
import importlib.util
import json
import subprocess
import sys
from collections.abc import Sequence
from importlib.metadata import version
from importlib.resources.abc import Traversable
from pathlib import Path

from rbk_sym.verify.report import Report

__all__ = ["STORE", "fingerprint", "kept_report", "versions"]

#: The kept report, beside this module
STORE = Path(__file__).with_name("symbolic_report.json")


def versions() -> dict[str, str]:
    """The versions of the libraries whose arithmetic and printing shape the report."""
    return {p: version(p) for p in ("sympy", "casadi", "numpy")}


def fingerprint(modules: list[str], files: Sequence[Traversable] = ()) -> str | None:
    """The hash of ``modules``' sources and of ``files`` (None if a module is not found)."""
    h = hashlib.sha256()
    for name in sorted(modules):
        spec = importlib.util.find_spec(name)
        if spec is None or spec.origin is None or not Path(spec.origin).is_file():
            return None
        h.update(name.encode() + b"\0" + Path(spec.origin).read_bytes() + b"\0")
    for f in files:
        h.update(f.name.encode() + b"\0" + f.read_bytes() + b"\0")
    return h.hexdigest()


def kept_report() -> Report | None:
    """The kept report while the code it proves is unchanged, else None."""
    if not STORE.is_file():
        return None
    kept = json.loads(STORE.read_text())
    if fingerprint(kept["modules"]) != kept["fingerprint"] or kept["versions"] != versions():
        return None
    return Report.from_json(kept["report"])


_RUN = """
import json, sys
from rbk_sym.verify.engine import run_verification
rep = run_verification(timings=False, progress=None)
mods = sorted(m for m, v in sys.modules.items() if m.split(".")[0] == "rbk_sym" and v is not None)
print(json.dumps({"modules": mods, "report": rep.to_json()}))
"""


def main() -> None:
    """Prove the symbolic body in a fresh interpreter and keep its report in :data:`STORE`."""
    out = subprocess.run([sys.executable, "-c", _RUN], capture_output=True, text=True, check=True)
    run = json.loads(out.stdout)
    if not run["report"]["passed"]:
        raise SystemExit("the verification failed: nothing kept")
    kept = {"fingerprint": fingerprint(run["modules"]), "versions": versions(), **run}
    STORE.write_text(json.dumps(kept, indent=1, sort_keys=True) + "\n")
    print(f"wrote {STORE} ({len(run['modules'])} modules)")


if __name__ == "__main__":
    main()
