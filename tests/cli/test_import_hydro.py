"""``rbk-sym import-hydro``: MSS's MAT vessel structures to rbk-sym's NPZ, and bad inputs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from support import ROOT, WAVES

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
    assert "vessel.forceRAO.amp: holds non-finite values" in capsys.readouterr().err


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


def _cells_of(value: float, shape: tuple[int, ...] = (5, 4, 1), n: int = 6) -> np.ndarray:
    c = np.empty((1, n), dtype=object)
    for d in range(n):
        c[0, d] = np.full(shape, value)
    return c


def _rao(w: object = None, amp: object = None) -> dict[str, object]:
    return {"forceRAO": {"w": np.linspace(0.2, 2, 5)[None, :] if w is None else w,
                         "amp": _cells_of(1.0) if amp is None else amp, "phase": _cells_of(0.1)}}  # fmt: skip


def _truncated(p: Path) -> None:
    full = p.with_name("full.mat")
    sio.savemat(str(full), {"vessel": {"main": {"g": 9.81}}})
    p.write_bytes(full.read_bytes()[:100])


def _bit_flipped(p: Path) -> None:
    full = p.with_name("full.mat")
    sio.savemat(str(full), {"vessel": {"main": {"g": 9.81}, "x": np.arange(5000.0)}},
                do_compression=True)  # fmt: skip
    b = bytearray(full.read_bytes())
    b[400] ^= 0xFF
    p.write_bytes(bytes(b))


#: Malformed MAT files: scipy's own exceptions (IndexError, zlib.error, ...) and structures that
#: are not MSS's, each one line naming the file and what is wrong
MALFORMED = [
    ("truncated header", _truncated, "not a MAT v5 file scipy can read"),
    ("bit-flipped compressed", _bit_flipped, "not a MAT v5 file scipy can read"),
    ("vessel an empty struct", lambda p: sio.savemat(str(p), {"vessel": {}}), "vessel"),
    ("vessel a string", lambda p: sio.savemat(str(p), {"vessel": "supply"}), "vessel: must be a struct (MSS's), not text"),
    ("main a number", lambda p: sio.savemat(str(p), {"vessel": {"main": 3.0, "headings": [0.0], "velocities": [0.0], **_rao()}}), "vessel.main: must be a struct"),
    ("forceRAO a number", lambda p: sio.savemat(str(p), {"vessel": {"main": {"g": 9.81}, "headings": [0.0], "velocities": [0.0], "forceRAO": 1.0}}), "vessel.forceRAO: must be a struct"),
    ("a struct inside main", lambda p: sio.savemat(str(p), {"vessel": {"main": {"g": 9.81, "sub": {"a": 1.0}}, "headings": [0.0], "velocities": [0.0], **_rao()}}), "vessel.main.sub: must be a number"),
]  # fmt: skip


@pytest.mark.parametrize(("what", "make", "says"), MALFORMED, ids=[m[0] for m in MALFORMED])
def test_a_malformed_mat_file_is_one_line_naming_the_file_and_field(what: str, make: object, says: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    p = tmp_path / "bad.mat"
    make(p)  # type: ignore[operator]
    assert main(["import-hydro", str(p), "--out", str(tmp_path / "h")]) == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert err.startswith("rbk-sym import-hydro: error:") and str(p) in err and says in err, err
    assert "Traceback" not in err and not (tmp_path / "h" / "bad.npz").exists()


H36 = np.deg2rad(np.arange(0, 360, 10))[None, :]

#: Data taken without checks before: each refused naming the field
BAD_DATA = [
    ("NaN frequencies", _rao(w=np.array([[0.2, np.nan, 1.0, 1.5, 2.0]])), "vessel.forceRAO.w: holds non-finite values"),
    ("empty frequencies", _rao(w=np.zeros((1, 0))), "vessel.forceRAO.w: needs at least 2 entries"),
    ("negative frequencies", _rao(w=np.array([[-0.2, 0.5, 1.0, 1.5, 2.0]])), "vessel.forceRAO.w: frequencies must be above 0"),
    ("zero frequency", _rao(w=np.array([[0.0, 0.5, 1.0, 1.5, 2.0]])), "vessel.forceRAO.w: frequencies must be above 0"),
    ("decreasing frequencies", _rao(w=np.array([[0.2, 1.0, 0.5, 1.5, 2.0]])), "vessel.forceRAO.w[2]: must increase"),
    ("NaN headings", {"headings": np.array([[0.0, np.nan, 3.0, 4.0]])}, "vessel.headings: holds non-finite values"),
    ("empty headings", {"headings": np.zeros((1, 0))}, "vessel.headings: needs at least 1 entries"),
    ("mismatched headings", {"headings": H36[:, :10]}, "vessel.forceRAO.amp: must be [6, 5 frequencies, 10 headings"),
    ("NaN velocities", {"velocities": np.array([[np.nan]])}, "vessel.velocities: holds non-finite values"),
    ("g NaN", {"main": {"g": np.nan, "Lpp": 50.0}}, "vessel.main.g: must be a finite number"),
    ("g zero", {"main": {"g": 0.0, "Lpp": 50.0}}, "vessel.main.g: must be within 9.7 to 9.9"),
    ("complex table", _rao(amp=_cells_of(1.0 + 2.0j)), "vessel.forceRAO.amp{1}: must be real"),
    ("amplitudes of 1e300", _rao(amp=_cells_of(1e300)), "vessel.forceRAO.amp: an entry of 1e+300 is beyond"),
]  # fmt: skip


@pytest.mark.parametrize(("what", "fields", "says"), BAD_DATA, ids=[b[0] for b in BAD_DATA])
def test_bad_hydro_data_is_refused_by_the_one_validator(what: str, fields: dict[str, object], says: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    """In MSS's MAT file (import-hydro), and in an .npz written without the checks (its readers)."""
    mat = _mat(tmp_path, **fields)
    assert main(["import-hydro", str(mat), "--out", str(tmp_path / "h")]) == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert says in err and str(mat) in err, err
    assert not (tmp_path / "h" / "toy.npz").exists()


def _npz(tmp_path: Path, **change: object) -> Path:
    good = tmp_path / "good"
    assert main(["import-hydro", str(_mat(tmp_path)), "--out", str(good)]) == 0
    with np.load(good / "toy.npz") as z:
        d = {k: z[k] for k in z.files}
    for k, v in change.items():
        if v is None:
            d.pop(k)
        else:
            d[k] = v
    p = tmp_path / "bad.npz"
    np.savez(p, **d)
    return p


@pytest.mark.parametrize(
    ("change", "says"),
    [({"meta": None}, "meta: missing"), ({"meta": np.array("{not json")}, "meta: not valid JSON"),
     ({"forceRAO_w": np.array([0.2, 0.1, 1.0, 1.5, 2.0])}, "forceRAO.w[1]: must increase"),
     ({"forceRAO_amp": np.full((6, 5, 4, 1), np.inf)}, "forceRAO.amp: holds non-finite values"),
     ({"headings": np.deg2rad(np.arange(0, 100, 10))}, "forceRAO.amp: must be [6, 5 frequencies, 10 headings"),
     ({"velocities": np.array([-1.0])}, "velocities: must be at least 0 m/s"),
     ({"meta": np.array('{"name": "toy", "main": {"g": []}}')}, "main.g: must be a finite number"),
     ({"forceRAO_phase": np.zeros((6, 5, 4, 2))}, "forceRAO.phase: must have amp's shape")],
)  # fmt: skip
def test_every_reader_of_the_npz_checks_it(change: dict[str, object], says: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    p = _npz(tmp_path, **change)
    capsys.readouterr()
    with pytest.raises(ValueError) as e:
        load_hydro(p)
    assert says in str(e.value) and str(p) in str(e.value)


@pytest.mark.parametrize("content", ["a text file\n", Path("/etc/passwd")], ids=["text", "passwd"])
def test_a_file_that_is_not_an_npz_is_named_plainly(content: object, tmp_path: Path) -> None:
    p = tmp_path / "x.npz"
    p.write_text(content if isinstance(content, str) else content.read_text())  # type: ignore[union-attr]
    with pytest.raises(ValueError, match="not an rbk-sym hydro file") as e:
        load_hydro(p)
    assert "pickled" not in str(e.value)


def test_a_mat_file_as_waves_hydro_says_to_convert_it(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="MSS's MAT file: convert it first"):
        load_hydro(tmp_path / "supply.mat")


def test_a_mat_file_beside_the_vessel_file_is_found_and_named_to_convert(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    """``[waves] hydro = "toy.mat"`` next to the vessel file: found there (not "missing"), and
    the one line says to convert it with import-hydro."""
    _mat(tmp_path)
    supply = (ROOT / "rbk_sym" / "vessels" / "supply.toml").read_text()
    (tmp_path / "v.toml").write_text(
        supply + WAVES.replace('hydro = "supply"', 'hydro = "toy.mat"')
    )
    assert main(["show", "--vessel", str(tmp_path / "v.toml")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert (
        len(err) == 1
        and "toy.mat: MSS's MAT file: convert it first (rbk-sym import-hydro" in err[0]
    )
