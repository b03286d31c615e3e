"""The sea's and the wind's loads: every target exports what ENVIRONMENT_LOADS lists, no more.

The C library declares ``<prefix>_<name>``, MEX writes a gateway of that name, the FMU has the
state entries as parameters (ranges: the table's, or the vessel file's) and the outputs; a
vessel without a sea or a wind exports none of them.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from support import supply_at_sea

from rbk_sym.codegen.fmu import fmu_files
from rbk_sym.codegen.mex import mex_files
from rbk_sym.codegen.sea_c import sea_files
from rbk_sym.functions.environment import ENVIRONMENT_LOADS
from rbk_sym.io.vessel import load_vessel


@pytest.fixture(scope="module")
def at_sea(tmp_path_factory: pytest.TempPathFactory):  # type: ignore[no-untyped-def]
    return load_vessel(str(supply_at_sea(tmp_path_factory.mktemp("sea") / "s.toml")))


def test_the_c_library_declares_each_load(at_sea) -> None:  # type: ignore[no-untyped-def]
    head = sea_files(at_sea, "rbk_s", "cmd")["include/rbk_s_sea.h"]
    declared = set(re.findall(r"^int (rbk_s_\w+)\(", head, re.M))
    assert declared == {f"rbk_s_{load.name}" for load in ENVIRONMENT_LOADS}
    for load in ENVIRONMENT_LOADS:
        assert all(f"#define RBK_S_{e.macro} " in head for e in load.state)


def test_mex_writes_a_gateway_of_each_load(at_sea) -> None:  # type: ignore[no-untyped-def]
    files = mex_files(at_sea, "rbk_s", "cmd")
    for load in ENVIRONMENT_LOADS:
        gateway, help_text = files[f"rbk_s_{load.name}.c"], files[f"rbk_s_{load.name}.m"]
        outs = ", ".join(f"out_{o.name}" for o in load.outputs)
        call = f"rbk_s_{load.name}(in_t[0], in_eta, in_nu, in_{load.part}, {outs}) != 0"
        assert call in gateway and load.rule in gateway
        assert all(f"out {o.name.upper()} ({o.rows}x1): {o.doc}" in help_text for o in load.outputs)
        # one writer: the loads' gateways read their inputs as the catalogue's do
        ins = ("t", "eta", "nu", load.part)
        assert all(f"const double *in_{n} = " in gateway for n in ins)


def test_a_vessel_without_sea_or_wind_exports_none(tmp_path: Path) -> None:
    otter = load_vessel("otter")
    assert sea_files(otter, "rbk_o", "cmd") == {}
    files = mex_files(otter, "rbk_o", "cmd")
    assert not any(f"rbk_o_{load.name}.c" in files for load in ENVIRONMENT_LOADS)
    xml = fmu_files(otter, "rbk_o", "cmd", "2")["modelDescription.xml"]
    assert not any(f'name="{e.key}"' in xml for load in ENVIRONMENT_LOADS for e in load.state)
