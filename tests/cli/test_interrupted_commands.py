"""Every command that writes, killed at a random instant: the output is the old one or a whole
new one, and after the next run nothing is left beside it or in ``$TMPDIR``.

The instants inside the writers themselves (every file-system call) are covered by
tests/io/test_interrupted_writes.py; here the signal lands wherever the run happens to be,
mostly in its work (compiling, solving, proving), with a private ``$TMPDIR``.
"""

from __future__ import annotations

import os
import random
import signal
import subprocess
import sys
import time
import tomllib
import zipfile
from pathlib import Path

import pytest

from rbk_sym.codegen.tree import MANIFEST

pytestmark = pytest.mark.slow

#: command line (OUT is the output), kind of output, seconds the run takes here (about).
COMMANDS = {
    "generate": (["generate", "--out", "OUT"], "tree", 7.0),
    "mex": (["mex", "--out", "OUT"], "tree", 1.0),
    "mpc-c": (["mpc-c", "--out", "OUT"], "tree", 1.0),
    "verify": (["verify", "--out", "OUT"], "files", 5.0),
    "fmu": (["fmu", "--out", "OUT"], "fmu", 1.5),
    "simulate --csv": (["simulate", "--csv", "OUT"], "csv", 1.1),
    "simulate --plot": (["simulate", "--plot", "OUT"], "png", 2.7),
    "simulate --log": (["simulate", "--excite", "--log", "OUT"], "csv", 1.5),
    "identify --out": (["identify", "--data", "LOG", "--out", "OUT"], "toml", 1.5),
    "vessels --copy": (["vessels", "--copy", "otter", "OUT"], "toml", 0.6),
    "nmpc --plot": (["nmpc", "--steps", "20", "--plot", "OUT"], "png", 4.0),
}
SUFFIX = {"tree": "", "files": "", "fmu": ".fmu", "csv": ".csv", "png": ".png", "toml": ".toml"}


def _env(tmp: Path) -> dict[str, str]:
    return {**os.environ, "TMPDIR": str(tmp), "PYTHONWARNINGS": "ignore"}


def _cli(args: list[str], cwd: Path, tmp: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "rbk_sym", *args], cwd=cwd, env=_env(tmp),
                          capture_output=True, text=True, check=False)  # fmt: skip


@pytest.fixture(scope="module")
def log(tmp_path_factory: pytest.TempPathFactory) -> Path:
    d = tmp_path_factory.mktemp("log")
    r = _cli(["simulate", "--excite", "--log", "log.csv", "--T", "20"], d, d)
    assert r.returncode == 0, r.stderr
    return d / "log.csv"


def _old(out: Path, kind: str) -> None:
    """The output as an earlier run left it, with a file of the user's in a tree."""
    if kind == "tree":
        out.mkdir()
        (out / MANIFEST).write_text("# Files generated here by rbk-sym generate\nold.txt\n")
        (out / "old.txt").write_text("old")
        (out / "mine.txt").write_text("the user's")
    elif kind == "files":
        out.mkdir()
        (out / "mine.txt").write_text("the user's")
    else:
        out.write_text("old")


def _whole_new(out: Path, kind: str) -> bool:
    if kind == "tree":
        listed = (out / MANIFEST).read_text().split("\n")[1:-1]
        return (not (out / "old.txt").exists() and bool(listed)
                and all((out / rel).is_file() for rel in listed))  # fmt: skip
    if kind == "files":
        return len(list(out.iterdir())) > 1
    data = out.read_bytes()
    if kind == "fmu":
        with zipfile.ZipFile(out) as z:
            return z.testzip() is None and "modelDescription.xml" in z.namelist()
    if kind == "png":
        return data.startswith(b"\x89PNG\r\n\x1a\n") and data.endswith(b"IEND\xaeB`\x82")
    if kind == "toml":
        return bool(tomllib.loads(data.decode()))
    return data.startswith(b"t,") and data.endswith(b"\n") and data.count(b"\n") > 10


def _is_old(out: Path, kind: str) -> bool:
    if kind == "tree":
        return (out / "old.txt").is_file() and (out / MANIFEST).read_text().endswith("old.txt\n")
    if kind == "files":
        return [p.name for p in out.iterdir()] == ["mine.txt"]
    return out.read_text(errors="replace") == "old"


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGKILL], ids=["SIGTERM", "SIGKILL"])
@pytest.mark.parametrize("command", list(COMMANDS))
def test_a_killed_command_leaves_the_old_output_or_the_new(
    tmp_path: Path, command: str, sig: int, log: Path
) -> None:
    argv, kind, seconds = COMMANDS[command]
    work, tmp = tmp_path / "w", tmp_path / "tmp"
    work.mkdir()
    tmp.mkdir()
    out = work / f"out{SUFFIX[kind]}"
    _old(out, kind)
    args = [str(out) if a == "OUT" else str(log) if a == "LOG" else a for a in argv]
    delay = random.Random(f"{command}{sig}").uniform(0.3, 1.2 * seconds)
    p = subprocess.Popen([sys.executable, "-m", "rbk_sym", *args], cwd=work, env=_env(tmp),
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)  # fmt: skip
    time.sleep(delay)
    p.send_signal(sig)
    _, err = p.communicate(timeout=120)
    if sig == signal.SIGTERM and p.returncode == -sig:
        pass  # before rbk-sym's handler (no temporaries yet) or after (at interpreter exit)
    elif sig == signal.SIGTERM and p.returncode == 2 and "refusing to overwrite" in err:
        pass  # done before the signal: --copy keeps an existing file (the old output, whole)
    elif sig == signal.SIGTERM:
        assert p.returncode in (0, 128 + sig), err
        if p.returncode:
            assert err.strip().endswith("interrupted (SIGTERM)"), err
        assert os.listdir(work) == [out.name], (delay, os.listdir(work))
    assert _is_old(out, kind) or _whole_new(out, kind), (delay, p.returncode)
    if kind in ("tree", "files"):
        assert (out / "mine.txt").read_text() == "the user's"
    r = _cli(["vessels"], work, tmp)  # the next run, which sweeps
    assert r.returncode == 0, r.stderr
    assert os.listdir(work) == [out.name], (delay, os.listdir(work))
    left = [p.name for p in tmp.iterdir()]
    assert left in ([], [f"rbk-sym-{os.getuid()}"]), left
    assert not list((tmp / f"rbk-sym-{os.getuid()}").glob("*")) if left else True
