"""``rbk-sym show``: text and JSON for the default vessel and a vessel file."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from support import SEED_CRB_LIN, SEED_CRB_M2C, SEED_CRB_RBODY, SEED_MRB

from rbk_sym.cli import main

KEYS = {"M_RB", "I_b", "C_RB_rbody", "C_RB_co", "C_RB_lagrangian", "coriolis", "C_RB_lin"}


def test_show_json_defaults_are_the_chapter(capsys) -> None:  # type: ignore[no-untyped-def]
    assert main(["show", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert KEYS <= set(d)
    assert d["nu"] == [8.0, 0.5, 0.1, 0.2, -0.3, 0.2] and d["U"] == 1.0
    np.testing.assert_allclose(d["M_RB"], SEED_MRB, atol=1e-9)
    np.testing.assert_allclose(d["C_RB_rbody"], SEED_CRB_RBODY, atol=1e-9)
    np.testing.assert_allclose(d["C_RB_lagrangian"], SEED_CRB_M2C, atol=1e-9)
    np.testing.assert_allclose(d["C_RB_lin"], SEED_CRB_LIN, atol=1e-9)
    nu = np.array(d["nu"])
    for k in ("C_RB_rbody", "C_RB_co", "C_RB_lagrangian"):
        np.testing.assert_allclose(np.array(d[k]) @ nu, d["coriolis"], atol=1e-9)
    np.testing.assert_allclose(d["I_b"], [[101000, 0, -10000], [0, 501000, 0], [-10000, 0, 125000]])


def test_show_text_reads_like_mss(capsys) -> None:  # type: ignore[no-untyped-def]
    assert main(["show"]) == 0
    out = capsys.readouterr().out
    block = out.split("M_RB =\n")[1].split("\n\n")[0].splitlines()
    assert [int(x) for x in block[3].split()] == [0, -1000, 0, 101000, 0, -10000]
    for k in KEYS:
        assert f"\n{k} =\n" in out


def test_show_options_and_console_script(tmp_path: Path) -> None:
    f = tmp_path / "v.toml"
    f.write_text(
        'name = "cube"\n[rigid_body]\nmass = 6.0\nr_bg = [0.0, 0.0, 0.0]\n'
        "inertia_cg = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]\n"
    )
    r = subprocess.run(
        [sys.executable, "-m", "rbk_sym", "show", "--vessel", str(f), "--json",
         "--nu", "1", "0", "0", "0", "0", "1", "--U", "2"],
        capture_output=True, text=True, check=True,
    )  # fmt: skip
    d = json.loads(r.stdout)
    assert d["vessel"] == "cube"
    # Hand value: nu2 x m nu1 = [0, 0, 1] x [6, 0, 0] = [0, 6, 0]; no moment for a CG at the CO.
    np.testing.assert_allclose(d["coriolis"], [0, 6, 0, 0, 0, 0], atol=1e-12)
    assert d["C_RB_lin"][1][5] == 12.0 and d["C_RB_lin"][2][4] == -12.0


MODEL_KEYS = {"M", "C_A", "damping", "crossflow", "lift_drag", "g", "nudot", "xdot"}


def test_show_json_has_the_model_terms(capsys) -> None:  # type: ignore[no-untyped-def]
    assert main(["show", "--vessel", "remus100", "--json", "--eta", "0", "0", "5", "0.1", "0.2", "0",
                 "--tau", "10", "0", "0", "0", "0", "1"]) == 0  # fmt: skip
    d = json.loads(capsys.readouterr().out)
    assert MODEL_KEYS <= set(d)
    M = np.array(d["M"])
    np.testing.assert_allclose(M, M.T)
    # nu_dot solves the model: M nu_dot = tau - C_RB nu - C_A nu - D + f_cf + f_ld - g (no
    # current here), the cross-flow drag and the hull's lift and drag as shown.
    nu, tau = np.array(d["nu"]), np.array(d["tau"])
    C_A = np.array(d["C_A"])
    from rbk_sym import load_vessel

    b = load_vessel("remus100").body
    rhs = tau - b.coriolis(nu) - C_A @ nu - np.array(d["damping"]) - np.array(d["g"])
    rhs = rhs + np.array(d["crossflow"]) + np.array(d["lift_drag"])
    assert np.any(d["crossflow"]) and np.any(d["lift_drag"])
    np.testing.assert_allclose(M @ np.array(d["nudot"]), rhs, rtol=1e-9, atol=1e-9)
    assert d["xdot"][6:] == d["nudot"]


@pytest.mark.slow
def test_simulate_json_csv_and_plot(tmp_path: Path) -> None:
    csv, png = tmp_path / "run.csv", tmp_path / "run.png"
    r = subprocess.run(
        [sys.executable, "-m", "rbk_sym", "simulate", "--vessel", "otter", "--tau", "50", "0", "0", "0", "0", "5",
         "--nu0", "0", "0", "0", "0", "0", "0", "--T", "10", "--dt", "0.1", "--csv", str(csv), "--plot", str(png), "--json"],
        capture_output=True, text=True, check=True,
    )  # fmt: skip
    d = json.loads(r.stdout)
    assert set(d) >= {"t_final", "eta", "nu", "kinetic_energy", "max_relative_energy_drift"}
    assert d["t_final"] == 10.0 and d["nu"][0] > 0.1 and d["kinetic_energy"][0] == 0.0
    rows = csv.read_text().splitlines()
    assert rows[0] == "t,x,y,z,phi,theta,psi,u,v,w,p,q,r" and len(rows) == 102
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_simulate_free_body_conserves_energy(capsys) -> None:  # type: ignore[no-untyped-def]
    assert main(["simulate", "--json", "--T", "30"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["max_relative_energy_drift"] < 1e-8
    assert abs(d["kinetic_energy"][1] / d["kinetic_energy"][0] - 1) < 1e-8


@pytest.mark.slow
def test_simulate_bad_options() -> None:
    for argv in (["--T", "-1"], ["--dt", "0"], ["--vessel", "nowhere.toml"], ["--attitude", "rpy"]):
        r = subprocess.run(
            [sys.executable, "-m", "rbk_sym", "simulate", *argv],
            capture_output=True,
            text=True,
            check=False,
        )
        assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1, (argv, r.stderr)


def test_every_option_of_every_subcommand_says_what_it_is() -> None:
    """No option without a help text (``--help`` shows each one's meaning and default)."""
    import argparse

    from rbk_sym.cli import build_parser

    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    bare = [f"{name} {a.option_strings[0]}" for name, p in sub.choices.items() for a in p._actions
            if a.option_strings and a.help in (None, "") and a.dest != "help"]  # fmt: skip
    assert bare == []


@pytest.mark.parametrize(
    ("argv", "package"),
    [
        (
            [
                "identify",
                "--vessel",
                "otter",
                "--log",
                "LOG",
                "--free",
                "damping.linear_diagonal[0]",
            ],
            "scipy",
        ),
        (["simulate", "--vessel", "otter", "--T", "1", "--plot", "x.png"], "matplotlib"),
        (["dp-capability", "--vessel", "osv", "--level", "1"], "scipy"),
    ],
)
def test_a_missing_optional_package_is_one_line_naming_its_extra(
    argv: list[str], package: str, tmp_path: Path
) -> None:
    """Without scipy or matplotlib, a command that needs it says so in one line and exits 2."""
    code = (f"import sys; sys.modules[{package!r}] = None; from rbk_sym.cli import main; "
            f"sys.exit(main({[a.replace('LOG', str(tmp_path / 'log.csv')) for a in argv]!r}))")  # fmt: skip
    (tmp_path / "log.csv").write_text("t,x\n0,0\n")
    r = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    assert "Traceback" not in r.stderr, r.stderr
    last = r.stderr.strip().splitlines()[-1]  # after any progress lines
    assert last.startswith(f"rbk-sym {argv[0]}: ") and package in last and "pip install" in last
