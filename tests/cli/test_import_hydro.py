"""``rbk-sym import-hydro``: MSS's MAT vessel structures to rbk-sym's NPZ, and bad inputs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from rbk_sym.cli import main
from rbk_sym.io.hydro import load_hydro, write_hydro

sio = pytest.importorskip("scipy.io")


def _mat(tmp_path: Path, **fields: object) -> Path:
    """A small MSS-like vessel structure as a MAT v5 file."""
    w = np.linspace(0.2, 2.0, 5)
    amp = np.empty((1, 6), dtype=object)
    ph = np.empty((1, 6), dtype=object)
    for d in range(6):
        amp[0, d] = np.full((5, 4, 1), float(d + 1))
        ph[0, d] = np.full((5, 4, 1), 0.1 * d)
    vessel = {"main": {"g": 9.81, "Lpp": 50.0, "B": 10.0, "name": "toy"},
              "headings": np.deg2rad([0, 90, 180, 270])[None, :], "velocities": np.array([[0.0]]),
              "forceRAO": {"w": w[None, :], "amp": amp, "phase": ph}, "MRB": np.eye(6)}  # fmt: skip
    vessel.update(fields)
    p = tmp_path / "toy.mat"
    sio.savemat(str(p), {"vessel": vessel})
    return p


def test_a_mat_file_converts_and_reads_back(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    mat = _mat(tmp_path)
    assert main(["import-hydro", str(mat), "--out", str(tmp_path / "h")]) == 0
    assert "wrote" in capsys.readouterr().out
    h = load_hydro(tmp_path / "h" / "toy.npz")
    assert h.forceRAO.amp.shape == (6, 5, 4, 1) and h.forceRAO.amp[3, 0, 0, 0] == 4.0
    assert h.main["Lpp"] == 50.0 and h.driftfrc is None and "MRB" in h.arrays
    again = tmp_path / "again.npz"
    write_hydro(h, again)  # deterministic bytes
    assert again.read_bytes() == (tmp_path / "h" / "toy.npz").read_bytes()


@pytest.mark.parametrize(
    ("make", "says"),
    [(lambda p: p.write_text("not a mat"), "not a MAT v5 file scipy can read"),
     (lambda p: sio.savemat(str(p), {"other": np.eye(2)}), "holds no variable 'vessel'"),
     (lambda p: sio.savemat(str(p), {"vessel": {"main": {"g": 9.81}}}), "vessel.headings: missing")],
)  # fmt: skip
def test_a_bad_mat_file_is_one_line(make: object, says: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    p = tmp_path / "bad.mat"
    make(p)  # type: ignore[operator]
    assert main(["import-hydro", str(p), "--out", str(tmp_path / "h")]) == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]  # after the progress line
    assert (
        says in err
        and err.startswith("rbk-sym import-hydro: error:")
        and not (tmp_path / "h" / "bad.npz").exists()
    )


def test_non_finite_tables_are_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    amp = np.empty((1, 6), dtype=object)
    for d in range(6):
        amp[0, d] = np.full((5, 4, 1), np.nan)
    mat = _mat(tmp_path, forceRAO={"w": np.linspace(0.2, 2, 5)[None, :], "amp": amp, "phase": amp})
    assert main(["import-hydro", str(mat), "--out", str(tmp_path / "h")]) == 2
    assert "vessel.forceRAO: holds non-finite values" in capsys.readouterr().err


def test_a_name_that_is_not_a_plain_file_name_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    assert (
        main(["import-hydro", str(_mat(tmp_path)), "--out", str(tmp_path), "--name", "../x"]) == 2
    )
    assert "--name: must be 1 to 64 letters" in capsys.readouterr().err


def test_a_file_that_is_not_ours_is_refused_by_the_reader(tmp_path: Path) -> None:
    p = tmp_path / "x.npz"
    np.savez(p, format=np.array("something else"))
    with pytest.raises(ValueError, match="format: must be 'rbk-sym hydro 2'"):
        load_hydro(p)


def _drift(cells: list[float]) -> dict[str, object]:
    amp = np.empty((1, len(cells)), dtype=object)
    for d, c in enumerate(cells):
        amp[0, d] = np.full((5, 4, 1), c)
    return {"driftfrc": {"w": np.linspace(0.2, 2, 5)[None, :], "amp": amp}}


@pytest.mark.parametrize(
    "cells", [[1.0, 2.0, 3.0, 0.0, 0.0, 0.0], [1.0, 2.0, 3.0]], ids=["shipx", "wamit"]
)
def test_mss_drift_cells_are_surge_sway_and_yaw(cells: list[float], tmp_path: Path) -> None:
    """ShipX's six cells (the last three zero) and WAMIT's three: amp{3} is the yaw moment."""
    mat = _mat(tmp_path, **_drift(cells))
    assert main(["import-hydro", str(mat), "--out", str(tmp_path / "h")]) == 0
    d = load_hydro(tmp_path / "h" / "toy.npz").driftfrc
    assert d is not None
    assert [float(d.amp[i].max()) for i in range(6)] == [1.0, 2.0, 0.0, 0.0, 0.0, 3.0]


def test_drift_in_cells_mss_leaves_empty_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    mat = _mat(tmp_path, **_drift([1.0, 2.0, 3.0, 4.0, 0.0, 0.0]))
    assert main(["import-hydro", str(mat), "--out", str(tmp_path / "h")]) == 2
    assert "vessel.driftfrc.amp{4..6}: must be zero" in capsys.readouterr().err


def test_a_format_1_file_is_refused_with_a_word_to_import_again(tmp_path: Path) -> None:
    p = tmp_path / "old.npz"
    np.savez(p, format=np.array("rbk-sym hydro 1"))
    with pytest.raises(ValueError, match="yaw drift in heave; import the MAT file again"):
        load_hydro(p)
