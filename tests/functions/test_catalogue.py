"""The catalogue: every target exports exactly its selection, and the README shows the catalogue.

One name is one quantity in every target: each target module selects entries of
:mod:`rbk_sym.functions`, none keeps a list of its own.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from support import ROOT, readme_section

from rbk_sym.casadi_model import functions
from rbk_sym.cli.show import show_data
from rbk_sym.codegen.fmu import fmu_files
from rbk_sym.codegen.mex import mex_files
from rbk_sym.codegen.mpc.controller import scenario_controller
from rbk_sym.functions import QUANTITIES, TARGETS, Model, markdown_table, select
from rbk_sym.io.vessel import SHIPPED_VESSELS, load_vessel
from rbk_sym.mpc.scenario import default_scenario

_EXPORT = re.compile(r"CASADI_SYMBOL_EXPORT int (\w+)\(const casadi_real\*\* arg")
_PLAIN = re.compile(r"^void (\w+)\(", re.M)


def _model(name: str) -> Model:
    v = load_vessel(name)
    return Model(v.body, v.model, v.actuators)


def test_every_entry_has_a_target_and_a_unique_name() -> None:
    names = [q.name for q in QUANTITIES]
    assert len(names) == len(set(names))
    assert all(q.targets and q.targets <= set(TARGETS) for q in QUANTITIES)


def test_the_c_library_exports_its_selection() -> None:
    """``generated/`` (the default vessel): ``rbk_*`` is target c, ``rbk_example_*`` c_vessel."""
    par = _EXPORT.findall((ROOT / "generated" / "include" / "rbk.h").read_text())
    assert par == [f"rbk_{q.name}" for q in select("c")]
    ves = _EXPORT.findall((ROOT / "generated" / "include" / "rbk_example.h").read_text())
    sel = select("c_vessel", _model("example"))
    jac = [f"jac_rbk_example_{q.name}" for q in sel if q.differentiable]
    assert ves == [f"rbk_example_{q.name}" for q in sel] + jac


@pytest.mark.parametrize("name", SHIPPED_VESSELS)
def test_the_mex_files_and_show_export_their_selection(name: str) -> None:
    v = load_vessel(name)
    model = _model(name)
    files = mex_files(v, "rbk_v", "rbk-sym mex --out DIR")
    m_files = sorted(Path(f).stem for f in files if f.endswith(".m") and f != "build.m")
    # m2c's gateway takes the 3-DOF case (m2c3) by the size of nu, as MSS's m2c does
    want = {q.name if q.scope == "mss" else f"rbk_v_{q.name}" for q in select("mex", model)}
    assert set(m_files) == want - {"m2c3"}
    core = _PLAIN.findall(files["rbk_v_core.c"])
    assert len(core) == len(select("mex", model))
    data = show_data(v, [1.0, 0.1, 0, 0, 0, 0.05], 1.0)
    inputs = {"vessel", "nu", "U", "eta", "tau", "nu_r"}
    assert set(data) - inputs == {q.name for q in select("show", model)}


def test_the_fmu_and_the_controller_model_export_their_selection() -> None:
    v = load_vessel("otter")
    files = fmu_files(v, "otter", "rbk-sym fmu --vessel otter")
    got = _PLAIN.findall(files["sources/otter_model.c"])
    assert got == [f"otter_{q.name}" for q in select("fmu")]
    _, files = scenario_controller(v, default_scenario(v), "rbk_mpc", "rbk-sym mpc-c --out DIR")
    got = _PLAIN.findall(files["rbk_mpc_model.c"])
    assert got == [f"rbk_mpc_{q.name}" for q in select("mpc_c")] + ["rbk_mpc_qp_cost"]


def test_the_casadi_functions_are_the_selection() -> None:
    assert list(functions("SX")) == [q.name for q in select("casadi")]


def test_the_readme_table_is_the_catalogue() -> None:
    assert readme_section("catalogue") == markdown_table(), (
        "README.md's catalogue table is stale: replace it with the output of "
        "python -c 'from rbk_sym.functions import markdown_table; print(markdown_table())'"
    )
