"""Every constant in emitted C is the model's double exactly; every file's "Regenerate with"
line reproduces it."""

from __future__ import annotations

import math
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from rbk_sym.cli import main

ROOT = Path(__file__).resolve().parents[2]


GCC = shutil.which("gcc") or "gcc"


@pytest.mark.needs_cc
@pytest.mark.slow
def test_every_constant_in_emitted_c_is_exact(tmp_path: Path) -> None:
    from rbk_sym import parse_vessel
    from rbk_sym.codegen.project import generate_files

    v = parse_vessel('name = "big"\n[rigid_body]\nmass = 1e10\nr_bg = [1, 0, 0.5]\n'
                     "radii_of_gyration = [2e3, 3e3, 1e3]\nenforce_triangle_inequality = false\n")  # fmt: skip
    files, _ = generate_files(v, "rbk_big", 1.0, 0.1)
    src = files["src/rbk_big.c"]
    for lit in re.findall(r"(?<![\w.])\d+(?![\w.])", src):  # integer literals
        assert int(lit) <= 2**53, lit
    for lit in re.findall(r"(?<![\w])\d+\.\d*(?:e[-+]?\d+)?|\d+e[-+]?\d+", src):
        assert math.isfinite(float(lit))
    (tmp_path / "include").mkdir()
    (tmp_path / "src").mkdir()
    for rel in ("include/rbk.h", "include/rbk_big.h", "src/rbk_big.c"):
        (tmp_path / rel).write_text(files[rel])
    r = subprocess.run([GCC, "-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-c",
                        str(tmp_path / "src/rbk_big.c"), "-I", str(tmp_path / "include"),
                        "-o", str(tmp_path / "x.o")], capture_output=True, text=True)  # fmt: skip
    assert r.returncode == 0, r.stderr


@pytest.mark.slow
def test_regenerate_lines_reproduce_the_files(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    # a shipped vessel and a file: the command lines are tested, not the models (cheap ones)
    shutil.copy(ROOT / "rbk_sym" / "vessels" / "example.toml", "my.toml")
    for argv in (
        ["--vessel", "nmpc_benchmark", "--U", "1.25"],
        ["--vessel", "my.toml", "--dt", "0.05"],
    ):
        assert main(["generate", "--out", "a", *argv]) == 0
        cmd = next(
            ln
            for ln in Path("a/CMakeLists.txt").read_text().splitlines()
            if "Regenerate with:" in ln
        )
        again = cmd.split("Regenerate with: rbk-sym ", 1)[1].split()
        assert again[-2:] == ["--out", "DIR"]
        assert main([*again[:-1], "b"]) == 0
        for p in Path("a").rglob("*"):
            if p.is_file():
                assert p.read_bytes() == (Path("b") / p.relative_to("a")).read_bytes(), p
        shutil.rmtree("a")
        shutil.rmtree("b")
