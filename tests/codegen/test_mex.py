"""``rbk-sym mex``: the MEX functions' C core (always) and the MEX files in GNU Octave (if any).

The core is compiled with -Werror and sanitizers and called through ctypes; Octave (Debian's
``octave`` with ``liboctave-dev``) builds the MEX files with the generated ``build.m`` and calls
each. Both are compared with the Python model (1e-12) and, for ``m2c`` and ``rbody``, with
MSS's m-files as stored by ``tests/fixtures/mss/make_fixtures.sh``.
"""

from __future__ import annotations

import ctypes
import json
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from rbk_sym.backend import NUMPY
from rbk_sym.cli import main
from rbk_sym.io.vessel import load_vessel
from rbk_sym.marine.kinematics import Rzyx
from rbk_sym.marine.linearize import linearize
from rbk_sym.rigid.body import RigidBody
from rbk_sym.rigid.mss import m2c, rbody

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures" / "mss"
GCC = shutil.which("gcc") or "gcc"
OCTAVE = shutil.which("octave") or "octave"
P = "rbk_otter"
NU = np.array([1.2, 0.1, -0.05, 0.02, -0.03, 0.1])
TAU = np.array([100.0, 5.0, -3.0, 1.0, -2.0, 10.0])
ETA = np.array([1.0, -2.0, 0.1, 0.05, -0.02, 0.7])
X = np.r_[ETA, NU]
U_IN = np.array([60.0, 40.0])
BODY_P = np.array([55.0, 0.2, 0.01, -0.2, 10.0, 13.0, 14.0, 0.3, -0.2, 0.1])


@pytest.fixture(scope="module")
def out(tmp_path_factory: pytest.TempPathFactory) -> Path:
    d = tmp_path_factory.mktemp("mex") / "mex"
    assert main(["mex", "--vessel", "otter", "--out", str(d)]) == 0
    return d


def _reference() -> dict[str, np.ndarray]:
    v = load_vessel("otter")
    craft = v.model
    ss = craft.state_space("SX", actuators=v.actuators)
    lin = linearize(craft, 1.5)
    body = RigidBody.from_p(BODY_P)
    MRB, CRB = rbody(10.0, 1.0, 2.0, 3.0, np.array([0.1, 0.2, 0.3]), np.array([0.0, 0.0, 0.1]))
    return {
        "nudot": np.asarray(craft.nudot(NUMPY, ETA[:3], np.asarray(Rzyx(*ETA[3:])), NU, TAU)),
        "xdot_u": np.asarray(ss.f(X, U_IN)).ravel(), "xdot": np.asarray(craft.xdot(X, TAU)).ravel(),
        "A": lin.A, "B": lin.B, "tau0": lin.u0,
        "M_RB": np.asarray(body.M_RB(), dtype=float), "C_RB": np.asarray(body.C_RB_lagrangian(NU), dtype=float),
        "m2c": np.asarray(m2c(np.arange(36.0).reshape(6, 6), NU), dtype=float), "MRB": MRB, "CRB": CRB,
    }  # fmt: skip


def _close(got: np.ndarray, want: np.ndarray, what: str) -> None:
    got, want = np.asarray(got, dtype=float), np.asarray(want, dtype=float)
    scale = max(1.0, float(np.abs(want).max()))
    assert got.shape == want.shape, (what, got.shape, want.shape)
    assert np.abs(got - want).max() <= 1e-12 * scale, (what, got, want)


@pytest.mark.needs_cc
def test_the_core_in_c_equals_the_model_and_mss(out: Path, tmp_path: Path) -> None:
    lib = tmp_path / "core.so"
    subprocess.run([GCC, "-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-O1", "-fPIC",
                    "-shared", "-fsanitize=undefined", "-fno-sanitize-recover",
                    str(out / f"{P}_core.c"), "-o", str(lib), "-lm"], check=True)  # fmt: skip
    so = ctypes.CDLL(str(lib))

    def call(name: str, *args: np.ndarray, outs: tuple[int, ...]) -> list[np.ndarray]:
        a = [np.ascontiguousarray(np.asarray(x, dtype=float).reshape(-1, order="F")) for x in args]
        o = [np.zeros(n) for n in outs]
        ptr = lambda v: v.ctypes.data_as(ctypes.POINTER(ctypes.c_double))  # noqa: E731
        getattr(so, name)(*[ptr(v) for v in a + o])
        return o

    ref = _reference()
    _close(call(f"{P}_nudot_core", NU, TAU, ETA, outs=(6,))[0], ref["nudot"].ravel(), "nudot")
    _close(call(f"{P}_xdot_u_core", X, U_IN, outs=(12,))[0], ref["xdot_u"], "xdot_u")
    _close(call(f"{P}_xdot_core", X, TAU, outs=(12,))[0], ref["xdot"], "xdot")
    A, B, t0 = call(f"{P}_linss_core", np.array([1.5]), outs=(144, 72, 6))
    _close(A.reshape(12, 12, order="F"), ref["A"], "A")
    _close(B.reshape(12, 6, order="F"), ref["B"], "B")
    _close(t0, ref["tau0"], "tau0")
    _close(
        call(f"{P}_M_RB_core", BODY_P, outs=(36,))[0].reshape(6, 6, order="F"), ref["M_RB"], "M_RB"
    )
    _close(
        call(f"{P}_C_RB_lagrangian_core", BODY_P, NU, outs=(36,))[0].reshape(6, 6, order="F"),
        ref["C_RB"],
        "C_RB",
    )
    mss = json.loads((FIXTURES / "functions.json").read_text())
    for case in mss["m2c6"]:
        C = call(f"{P}_m2c_core", np.asarray(case["M"]), np.asarray(case["nu"]), outs=(36,))[0]
        _close(C.reshape(6, 6, order="F"), case["C"], "m2c 6-DOF against MSS")
    for case in mss["m2c3"]:
        C = call(f"{P}_m2c3_core", np.asarray(case["M"]), np.asarray(case["nu"]), outs=(9,))[0]
        _close(C.reshape(3, 3, order="F"), case["C"], "m2c 3-DOF against MSS")
    for case in mss["rbody"]:
        args = [np.array([v]) for v in (case["m"], *case["R"])] + [np.asarray(case["nu2"]), np.asarray(case["r_bg"])]  # fmt: skip
        MRB, CRB = call(f"{P}_rbody_core", *args, outs=(36, 36))
        _close(MRB.reshape(6, 6, order="F"), case["MRB"], "rbody M_RB against MSS")
        _close(CRB.reshape(6, 6, order="F"), case["CRB"], "rbody C_RB against MSS")


def _vec(v: np.ndarray) -> str:
    return "[" + "; ".join(repr(float(x)) for x in np.asarray(v).ravel(order="F")) + "]"


@pytest.mark.needs_cc
@pytest.mark.needs_octave
@pytest.mark.slow
def test_octave_builds_and_calls_every_mex_function(out: Path, tmp_path: Path) -> None:
    res = tmp_path / "res.json"
    mss = json.loads((FIXTURES / "functions.json").read_text())
    c6, c3, rb = mss["m2c6"][0], mss["m2c3"][0], mss["rbody"][0]
    script = f"""
    run('{out}/build.m'); addpath('{out}'); addpath('{out}/mss');
    r.nudot = {P}_nudot({_vec(NU)}, {_vec(TAU)}, {_vec(ETA)});
    r.nudot0 = {P}_nudot({_vec(NU)}, {_vec(TAU)});
    r.xdot_u = {P}_xdot_u({_vec(X)}, {_vec(U_IN)});
    r.xdot = {P}_xdot({_vec(X)}, {_vec(TAU)});
    [r.A, r.B, r.tau0] = {P}_linss(1.5);
    r.M_RB = {P}_M_RB({_vec(BODY_P)}); r.C_RB = {P}_C_RB_lagrangian({_vec(BODY_P)}, {_vec(NU)});
    r.m2c = m2c(reshape(0:35, 6, 6)', {_vec(NU)});
    r.m2c6 = m2c(reshape({_vec(np.asarray(c6["M"]))}, 6, 6), {_vec(c6["nu"])});
    r.m2c3 = m2c(reshape({_vec(np.asarray(c3["M"]))}, 3, 3), {_vec(c3["nu"])});
    [r.MRB, r.CRB] = rbody(10, 1, 2, 3, [0.1 0.2 0.3], [0 0 0.1]);
    [r.rbM, r.rbC] = rbody({rb["m"]!r}, {rb["R"][0]!r}, {rb["R"][1]!r}, {rb["R"][2]!r}, {_vec(rb["nu2"])}, {_vec(rb["r_bg"])});
    bad = {{ @() {P}_nudot([1 2], zeros(6, 1)), @() {P}_nudot(complex(zeros(6, 1)), zeros(6, 1)), ...
            @() {P}_nudot(single(zeros(6, 1)), zeros(6, 1)), @() {P}_nudot(zeros(6, 1)), ...
            @() m2c(eye(4), zeros(6, 1)), @() {P}_linss('a'), @() {P}_M_RB(sparse(zeros(10, 1))) }};
    r.errors = {{}};
    for k = 1:numel(bad)
      try, bad{{k}}(); r.errors{{end + 1}} = 'no error'; catch e, r.errors{{end + 1}} = [e.identifier ' | ' e.message]; end
    end
    fid = fopen('{res}', 'w'); fputs(fid, jsonencode(r)); fclose(fid);
    """  # fmt: skip
    p = subprocess.run([OCTAVE, "--no-gui", "--quiet", "--norc", "--eval", script],
                       capture_output=True, text=True, timeout=300, check=False)  # fmt: skip
    assert res.exists(), p.stderr
    r = json.loads(res.read_text())
    ref = _reference()
    _close(np.ravel(r["nudot"]), ref["nudot"].ravel(), "nudot")
    v = load_vessel("otter").model
    _close(np.ravel(r["nudot0"]), np.asarray(v.nudot(NUMPY, np.zeros(3), np.eye(3), NU, TAU)).ravel(), "nudot at eta = 0")  # fmt: skip
    _close(np.ravel(r["xdot"]), ref["xdot"], "xdot")
    _close(np.ravel(r["xdot_u"]), ref["xdot_u"], "xdot_u")
    for k in ("A", "B", "M_RB", "C_RB", "m2c", "MRB", "CRB"):
        _close(np.asarray(r[k]), ref[k], k)
    _close(np.ravel(r["tau0"]), ref["tau0"], "tau0")
    _close(np.asarray(r["m2c6"]), c6["C"], "m2c 6-DOF against MSS")
    _close(np.asarray(r["m2c3"]), c3["C"], "m2c 3-DOF against MSS")
    _close(np.asarray(r["rbM"]), rb["MRB"], "rbody against MSS")
    _close(np.asarray(r["rbC"]), rb["CRB"], "rbody against MSS")
    ids = [e.split(" | ")[0] for e in r["errors"]]
    assert ids == [f"rbk:{P}_nudot:nu", f"rbk:{P}_nudot:nu", f"rbk:{P}_nudot:nu",
                   f"rbk:{P}_nudot:nargin", "rbk:m2c:M", f"rbk:{P}_linss:U", f"rbk:{P}_M_RB:p"], r["errors"]  # fmt: skip
    assert "nu must have 6 elements (got 2)" in r["errors"][0]
    assert "must be a real, full double array" in r["errors"][1]


def test_mex_files_say_how_to_regenerate_and_bad_arguments_exit_2(out: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    names = sorted(p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file() and p.suffix in (".c", ".h", ".m"))  # fmt: skip
    assert "build.m" in names and "mss/m2c.c" in names and "mss/rbody.m" in names
    for n in names:
        text = (out / n).read_text()
        assert "rbk-sym mex --vessel otter --out DIR" in text, n
    assert main(["mex", "--vessel", "nosuch", "--out", str(tmp_path / "m")]) == 2
    assert main(["mex", "--prefix", "1bad", "--out", str(tmp_path / "m")]) == 2
    assert not (tmp_path / "m").exists()


@pytest.mark.needs_cc
@pytest.mark.needs_octave
@pytest.mark.slow
def test_octave_calls_the_sea_s_and_the_wind_s_mex_functions(tmp_path: Path) -> None:
    """A vessel with [waves] and [wind]: build.m compiles <P>_wave_loads and <P>_wind_loads with
    the sea's C; with the file's sea state (left out) and another, their loads are the model's
    (rbk_sym.marine.sea, which equals MSS's waveForceRAO.m); a NaN time is an error."""
    import casadi as ca
    from support import supply_at_sea

    from rbk_sym.marine.sea import environment_loads

    vf = supply_at_sea(tmp_path / "supply_sea.toml")
    d = tmp_path / "mex"
    assert main(["mex", "--vessel", str(vf), "--out", str(d)]) == 0
    for n in ("rbk_supply_sea.c", "rbk_supply_wave_loads.c", "rbk_supply_wind_loads.m"):
        assert (d / n).exists(), n
    res = tmp_path / "res.json"
    t, sea, wind = 41.5, [3.5, 0.4], [14.0, -2.0]
    script = f"""
    run('{d}/build.m'); addpath('{d}');
    [r.w1, r.dr, r.z] = rbk_supply_wave_loads({t!r}, {_vec(ETA)}, {_vec(NU)});
    [r.w1s, r.drs, r.zs] = rbk_supply_wave_loads({t!r}, {_vec(ETA)}, {_vec(NU)}, {_vec(np.array(sea))});
    r.wi = rbk_supply_wind_loads({t!r}, {_vec(ETA)}, {_vec(NU)});
    r.wis = rbk_supply_wind_loads({t!r}, {_vec(ETA)}, {_vec(NU)}, {_vec(np.array(wind))});
    bad = {{ @() rbk_supply_wave_loads(NaN, zeros(6, 1), zeros(6, 1)), ...
            @() rbk_supply_wind_loads(0, zeros(6, 1), zeros(6, 1), [-1; 0]), ...
            @() rbk_supply_wave_loads(0, zeros(5, 1), zeros(6, 1)), ...
            @() rbk_supply_wave_loads(0, zeros(6, 1), zeros(6, 1), [-2; 0]), ...
            @() rbk_supply_wind_loads(0, zeros(6, 1), [NaN; zeros(5, 1)]) }};
    r.errors = {{}};
    for k = 1:numel(bad)
      try, bad{{k}}(); r.errors{{end + 1}} = 'no error'; catch e, r.errors{{end + 1}} = e.identifier; end
    end
    fid = fopen('{res}', 'w'); fputs(fid, jsonencode(r)); fclose(fid);
    """  # fmt: skip
    p = subprocess.run([OCTAVE, "--no-gui", "--quiet", "--norc", "--eval", script],
                       capture_output=True, text=True, timeout=600, check=False)  # fmt: skip
    assert res.exists(), p.stderr
    r = json.loads(res.read_text())
    v = load_vessel(str(vf))
    names = ("x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r")
    w1, dr, wi, z = (np.asarray(ca.DM(a)).ravel() for a in environment_loads(
        names, t, ca.DM(X), v.sea, v.wind))  # fmt: skip
    _close(np.ravel(r["w1"]), w1, "tau_wave1")
    _close(np.ravel(r["dr"]), dr, "tau_drift")
    _close(np.ravel(r["wi"]), wi, "tau_wind")
    _close(np.ravel(r["z"]), z, "zeta")
    tt, psi, uu, vv = (ca.SX.sym(n) for n in ("t", "psi", "u", "v"))
    w1s, drs, zs = v.sea.loads(tt, psi, v.sea.U, sea[0], sea[1])
    F = ca.Function("F", [tt, psi, uu, vv], [w1s, drs, zs, v.wind.loads(tt, psi, uu, vv, *wind)])
    want = [np.asarray(o).ravel() for o in F(t, ETA[5], NU[0], NU[1])]
    for k, w in zip(("w1s", "drs", "zs", "wis"), want, strict=True):
        _close(np.ravel(r[k]), w, k)
    assert r["errors"] == ["rbk:rbk_supply_wave_loads:t", "rbk:rbk_supply_wind_loads:wind",
                           "rbk:rbk_supply_wave_loads:eta", "rbk:rbk_supply_wave_loads:sea",
                           "rbk:rbk_supply_wind_loads:nu"]  # fmt: skip


def test_the_help_names_every_mex_function_as_it_is_called(capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    """``mex --help`` lists each function of the catalogue's ``mex`` target with its arguments
    (the Otter's: actuators too), and the sea's and wind's."""
    from rbk_sym.cli import main
    from rbk_sym.codegen.mex import mex_functions
    from rbk_sym.io.vessel import load_vessel

    with pytest.raises(SystemExit):
        main(["mex", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    for f in mex_functions(load_vessel("otter"), "<prefix>"):
        ins = [a.name for a in f.ins]
        req, opt = ins[: len(ins) - f.optional], ins[len(ins) - f.optional :]
        call = f"{f.name}({', '.join(req)}" + "".join(f"[, {a}]" for a in opt) + ")"
        outs = [a.name for a in f.outs]
        assert call in text, call
        if len(outs) > 1:
            assert f"[{', '.join(outs)}] = {call}" in text, call
    assert (
        "<prefix>_wave_loads(t, eta, nu[, sea])" in text
        and "<prefix>_wind_loads(t, eta, nu[, wind])" in text
    )
