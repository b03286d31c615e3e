"""Logs that cannot identify anything (constant, gaps, jumps, no forces, odd headers, a BOM)
are refused in one line saying why."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from support import one_line_error, refused, run_cli

from rbk_sym.cli import main


# --- identify -------------------------------------------------------------------------------------
def _log(path: Path, t: np.ndarray, nu: np.ndarray, tau: np.ndarray) -> Path:
    rows = ["t,u,v,w,p,q,r,X,Y,Z,K,M,N"] + [
        ",".join(repr(float(x)) for x in (tk, *n, *f)) for tk, n, f in zip(t, nu, tau, strict=True)
    ]
    path.write_text("\n".join(rows) + "\n")
    return path


@pytest.mark.parametrize("case", ["constant_nu", "huge_t", "imprecise_t", "tiny_steps"])
def test_logs_that_identify_nothing_are_refused(case: str, capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:  # fmt: skip
    n = 200
    k = np.arange(n, dtype=float)
    rng = np.random.default_rng(1)
    nu, tau = rng.normal(size=(n, 6)), rng.normal(size=(n, 6)) * 100
    t = {"constant_nu": 0.1 * k, "huge_t": 1e300 + k * 1e290, "imprecise_t": 1e12 + k * 1e-2,
         "tiny_steps": k * 1e-9}[case]  # fmt: skip
    if case == "constant_nu":
        nu = np.tile([1.0, 0, 0, 0, 0, 0], (n, 1))
    log = _log(tmp_path / "l.csv", t, nu, tau)
    code, _, err = run_cli(capsys, "identify", "--data", str(log))
    line = one_line_error(err)
    assert code == 2 and ("constant over the whole log" in line or "column t" in line), line


def test_csv_with_a_bom_and_a_large_header(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    log = tmp_path / "l.csv"
    assert main(["simulate", "--excite", "--log", str(log), "--T", "30"]) == 0
    capsys.readouterr()
    bom = tmp_path / "bom.csv"
    bom.write_bytes(b"\xef\xbb\xbf" + log.read_bytes())
    assert run_cli(capsys, "identify", "--data", str(bom))[0] == 0
    wide = tmp_path / "wide.csv"
    lines = log.read_text().splitlines()
    extra = [f"c{i}" for i in range(100_000)]
    wide.write_text(
        "\n".join([",".join([lines[0], *extra])] + [ln + ",0" * len(extra) for ln in lines[1:4]])
        + "\n"
    )
    code, _, err = run_cli(capsys, "identify", "--data", str(wide))
    assert code == 2 and "data rows" in one_line_error(err)  # refused fast, by its rule


def _log_variant(tmp_path: Path, name: str, change: object) -> Path:
    """The example's own excited log with ``change(header, rows)`` applied."""
    base = tmp_path / "base.csv"
    if not base.exists():
        assert main(["simulate", "--excite", "--log", str(base), "--T", "20"]) == 0
    lines = base.read_text().splitlines()
    header, rows = lines[0].split(","), [r.split(",") for r in lines[1:]]
    text = change(header, rows)  # type: ignore[operator]
    out = tmp_path / name
    if isinstance(text, bytes):
        out.write_bytes(text)
    else:
        out.write_text("\n".join(",".join(r) for r in [header, *rows]) + "\n")
    return out


def _gap(h: list[str], rows: list[list[str]]) -> None:
    for r in rows[200:]:
        r[0] = repr(float(r[0]) + 100.0)


def _jump(h: list[str], rows: list[list[str]]) -> None:
    for r in rows[200:]:
        r[0] = repr(float(r[0]) + 1e6)


def _zero_forces(h: list[str], rows: list[list[str]]) -> None:
    for r in rows:
        r[h.index("X") : h.index("N") + 1] = ["0"] * 6


def _huge_force(h: list[str], rows: list[list[str]]) -> None:
    rows[5][h.index("X")] = "1e300"


def _long_header(h: list[str], rows: list[list[str]]) -> None:
    h[0] = "t" + "x" * 200_000


@pytest.mark.parametrize(
    ("change", "says"),
    [
        (_gap, "column t: a step of 100 s after t = 9.95 s, more than 10 times the median"),
        (_jump, "row 202, column t: a step of 1e+06 s after t = 9.95 s, longer than 10000 s"),
        (_zero_forces, "columns X Y Z K M N: zero over the whole log"),
        (_huge_force, "row 7, column X: 1e+300 is beyond 1e+12 N in magnitude"),
        (_long_header, "the header row: field larger than field limit (131072)"),
        (lambda h, rows: b"\0" * 200_000, "the first line holds NUL bytes"),
        (lambda h, rows: b"t,u\0v\n1,2\n", "the first line holds NUL bytes"),
    ],
    ids=["gap", "jump", "zero forces", "1e300 N", "long header", "NUL, no newline", "NUL"],
)
def test_a_log_that_cannot_identify_says_why(
    change: object, says: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    log = _log_variant(tmp_path, "log.csv", change)
    capsys.readouterr()
    refused(["identify", "--data", str(log), "--out", str(tmp_path / "fit.toml")],
             f"{log}: {says}", capsys)  # fmt: skip
    assert not (tmp_path / "fit.toml").exists()


def test_a_half_width_that_smooths_nothing_is_refused(capsys: pytest.CaptureFixture[str]) -> None:
    refused(["identify", "--data", "any.csv", "--half-width", "2"],
             "--half-width: must be >= 3 (got 2): a narrower window of degree 4 fits every "
             "sample exactly", capsys)  # fmt: skip
