"""What several test modules share: the repository's root, the seed's numbers, vessel copies.

The chapter's MATLAB outputs live in :mod:`rbk_sym.verify.seed_data` and are re-exported here.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from rbk_sym.verify.seed_data import (  # noqa: F401  (re-exported for the tests)
    SEED_CRB_LIN,
    SEED_CRB_M2C,
    SEED_CRB_RBODY,
    SEED_MRB,
    SEED_NU,
)

#: The repository's root (the folder of ``pyproject.toml``).
ROOT = Path(__file__).resolve().parent.parent
#: MSS's values, stored by ``tests/fixtures/mss/make_fixtures.sh``.
MSS_FIXTURES = ROOT / "tests" / "fixtures" / "mss"


def with_current(name: str, V: float, beta: float, path: Path) -> Path:
    """A copy of shipped vessel ``name`` at ``path`` with the current ``V`` (m/s) going ``beta``."""
    text = resources.files("rbk_sym").joinpath("vessels", f"{name}.toml").read_text()
    zero = "velocity_ned = [0.0, 0.0, 0.0]"
    assert text.count(zero) == 1, name
    vc = f"velocity_ned = [{float(V * np.cos(beta))!r}, {float(V * np.sin(beta))!r}, 0.0]"
    path.write_text(text.replace(zero, vc))
    return path


#: A sea state and a wind for MSS's supply vessel (its hydro data), as a vessel file's sections:
#: JONSWAP Hs = 2.5 m, w0 = 0.7 rad/s going 150 deg; Blendermann's offshore supply vessel.
WAVES = """
[waves]
hydro = "supply"
spectrum = "JONSWAP"
Hs = 2.5
w0 = 0.7
gamma = 3.3
direction_deg = 150.0
frequencies = 40
"""
WIND = """
[wind]
speed = 10.0
direction_deg = 200.0
vessel_type = 11
AFw = 160.7
ALw = 434.8
sH = 5.1
sL = 1.48
Loa = 55.0
"""
#: Spread over 3 directions, NORSOK's gusts: every loop of the sea's and the wind's C run
AT_SEA = WAVES + "directions = 3\n" + WIND + 'gusts = "NORSOK"\ngust_frequencies = 30\n'


def supply_at_sea(path: Path, extra: str = "") -> Path:
    """The shipped supply vessel with :data:`AT_SEA` (and ``extra`` sections) at ``path``."""
    text = resources.files("rbk_sym").joinpath("vessels", "supply.toml").read_text()
    path.write_text(text + extra + AT_SEA)
    return path


def sanitizer_runtimes() -> list[str]:
    """gcc's ASan and UBSan runtimes, for LD_PRELOAD (a skip without them)."""
    import shutil
    import subprocess

    import pytest

    cc = shutil.which("gcc") or "gcc"
    libs = [subprocess.run([cc, f"-print-file-name={n}"], capture_output=True, text=True,
                           check=True).stdout.strip() for n in ("libasan.so", "libubsan.so")]  # fmt: skip
    if not all(Path(p).is_absolute() for p in libs):
        pytest.skip("no sanitizer runtimes for this gcc")
    return libs


def module_or_skip(name: str) -> Any:
    """The optional package ``name`` imported, or this test module skipped without it.

    As the ``needs_*`` markers do: under ``CI=true`` a missing package is an error (the import
    fails the module's collection), never a skip.
    """
    import importlib
    import os

    import pytest

    if os.environ.get("CI") == "true":
        return importlib.import_module(name)
    return pytest.importorskip(name, reason=f"needs the Python package {name.split('.')[0]}")


def run_cli(capsys: Any, *argv: str) -> tuple[int, str, str]:
    """``rbk-sym argv`` in this process: its exit status, stdout and stderr."""
    from rbk_sym.cli import main

    try:
        code = main(list(argv))
    except SystemExit as e:  # argparse's own usage errors
        code = int(e.code or 0)
    out, err = capsys.readouterr()
    return code, out, err


def one_line_error(err: str) -> str:
    """The one error line of ``err`` (progress lines aside): no traceback, no warning."""
    lines = [ln for ln in err.replace("\r", "\n").splitlines() if ln.strip()]
    errors = [ln for ln in lines if ": error: " in ln]
    assert len(errors) == 1 and "Traceback" not in err and "Warning" not in err, err
    return errors[0]


def strict_json(text: str) -> Any:
    """``text`` as RFC 8259 JSON: NaN and Infinity are not JSON."""
    import json

    def refuse(c: str) -> None:
        raise ValueError(f"not JSON: {c}")

    return json.loads(text, parse_constant=refuse)


def refused(argv: list[str], says: str, capsys: Any) -> None:
    """``rbk-sym argv`` exits 2 with one line that says ``says``."""
    from rbk_sym.cli import main

    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert says in err and "\n" not in err and "Traceback" not in err, err


def unsolved_loop(name: str) -> Any:
    """A one-step closed loop of the vessel's default scenario, without solving (errors only)."""
    from rbk_sym.io.vessel import load_vessel
    from rbk_sym.mpc.closed_loop import ClosedLoop
    from rbk_sym.mpc.scenario import default_scenario

    vessel = load_vessel(name)
    sc = default_scenario(vessel)
    ss = sc.state_space(vessel)
    s = sc.settings(ss, "rti")
    Q = np.diag(s.Q) if np.ndim(s.Q) == 1 else np.asarray(s.Q)
    P = np.diag(s.P) if np.ndim(s.P) == 1 else np.asarray(s.P)
    nx, nu = ss.nx, ss.n_u
    X = np.ones((2, nx))  # an error in every state
    return ClosedLoop(solver="rti", t=np.array([0.0, 0.1]), X=X, U=np.zeros((1, nu)), solve_ms=np.zeros(1),
                      iterations=np.zeros(1), reference=np.zeros((2, nx)), u_min=-np.ones(nu), u_max=np.ones(nu), Q=Q, R=np.eye(nu),
                      statuses=("ok",), successes=(True,), state_names=ss.state_names, input_names=ss.input_names, tolerance=sc.tolerance,
                      referenced=sc.referenced(ss, Q, P))  # fmt: skip


def retardation(c: Any, dt: float, n: int) -> np.ndarray:
    """A retardation model's k(t) = 2/pi int_0^inf Re K(jw) cos(w t) dw at t = 0, dt, ... (n).

    Ogilvie's cosine transform of ``c.K``'s real part, by one real FFT (frequency step
    ``2 pi / (n dt)``, up to the Nyquist frequency ``pi / dt``).
    """
    dw = 2 * np.pi / (n * dt)
    re = c.K(np.arange(n // 2 + 1) * dw).real
    x = np.fft.irfft(re, n) * n  # X0 + 2 sum X_l cos + X_N/2 (-1)^m
    cos_sum = 0.5 * (x + re[0] + re[-1] * (-1.0) ** np.arange(n))
    return 2 / np.pi * dw * (cos_sum - 0.5 * re[0])
