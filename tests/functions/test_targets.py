"""Every target exports exactly the catalogue's selection, with the catalogue's ranges.

For each target of :data:`rbk_sym.functions.TARGETS`, the names its files (or its API) export
are read back from what it writes and compared with :func:`rbk_sym.functions.select` for the
shipped vessels and for the supply vessel at sea (``[waves]`` and ``[wind]``); the FMU's
parameters of the sea and the wind carry the ranges of the catalogue's state entries.
"""

from __future__ import annotations

import re

import casadi as ca
import numpy as np
import pytest

from rbk_sym.codegen.est_c import estimator_files
from rbk_sym.codegen.mpc.scenario_c import scenario_controller
from rbk_sym.codegen.sea_c import state_bounds
from rbk_sym.estimation.ekf import ModelEKF
from rbk_sym.functions import TARGETS, Model, Quantity, select
from rbk_sym.io.vessel import SHIPPED_VESSELS, load_vessel
from rbk_sym.mpc.rti_qp import stage_cost
from rbk_sym.mpc.scenario import load_scenario

VESSELS = (*SHIPPED_VESSELS, "at_sea")
_EXPORT = re.compile(r"CASADI_SYMBOL_EXPORT int (\w+)\(const casadi_real\*\* arg")
_PLAIN = re.compile(r"^void (\w+)\(", re.M)
_INT = re.compile(r"^int (\w+)\(", re.M)


def _names(qs: tuple[Quantity, ...], model: Model, prefix: str = "rbk_v_") -> list[str]:
    return [prefix + name for q in qs for name, _ in q.members(model)]


def _env(qs: tuple[Quantity, ...]) -> tuple[Quantity, ...]:
    return tuple(q for q in qs if q.scope == "environment")


def _not_env(qs: tuple[Quantity, ...]) -> tuple[Quantity, ...]:
    return tuple(q for q in qs if q.scope != "environment")


def test_every_target_is_checked_here() -> None:
    checked = {n.removeprefix("test_target_").split("_exports")[0] for n in globals()
               if n.startswith("test_target_")}  # fmt: skip
    assert checked == set(TARGETS)


def test_target_c_exports_its_selection(exports) -> None:  # type: ignore[no-untyped-def]
    head = exports.generate("example")["include/rbk.h"]
    assert _EXPORT.findall(head) == _names(select("c"), Model(), "rbk_")


@pytest.mark.parametrize("name", VESSELS)
def test_target_c_vessel_exports_its_selection(exports, name: str) -> None:  # type: ignore[no-untyped-def]
    files, model = exports.generate(name), Model.of(exports.vessel(name))
    sel = select("c_vessel", model)
    lib = _not_env(sel)
    jac = ["jac_" + n for q, n in zip(lib, _names(lib, model), strict=True) if q.differentiable]
    assert _EXPORT.findall(files["include/rbk_v.h"]) == _names(lib, model) + jac
    sea = files.get("include/rbk_v_sea.h", "")
    assert _INT.findall(sea) == _names(_env(sel), model)


@pytest.mark.parametrize("name", VESSELS)
def test_target_mex_exports_its_selection(exports, name: str) -> None:  # type: ignore[no-untyped-def]
    files, model = exports.mex(name), Model.of(exports.vessel(name))
    sel = select("mex", model)
    m_files = sorted(
        f.rpartition("/")[2][:-2] for f in files if f.endswith(".m") and f != "build.m"
    )
    # m2c's gateway takes the 3-DOF case (m2c3) by the size of nu, as MSS's m2c does
    want = {q.name if q.scope == "mss" else f"rbk_v_{q.name}" for q in sel} - {"m2c3"}
    assert m_files == sorted(want)
    assert len(_PLAIN.findall(files["rbk_v_core.c"])) == len(_not_env(sel))


@pytest.mark.parametrize("name", VESSELS)
def test_target_fmu_exports_its_selection_and_ranges(exports, name: str) -> None:  # type: ignore[no-untyped-def]
    files, vessel = exports.fmu(name), exports.vessel(name)
    sel = select("fmu", Model.of(vessel, ss=vessel.model.state_space("SX")))
    assert _PLAIN.findall(files["sources/rbk_v_model.c"]) == _names(_not_env(sel), Model())
    core = files["sources/rbk_v_core.h"]
    called = re.findall(r"\(void\)(rbk_v_\w+)\(t, x, x \+ 6,", core)
    assert called == _names(_env(sel), Model())
    xml = files["modelDescription.xml"]
    declared = re.findall(
        r'<ScalarVariable name="((?:waves|wind)\.\w+)"[^>]*>\s*<Real([^>]*)/>', xml
    )
    entries = [e for q in _env(sel) if q.load is not None for e in q.load.state]
    assert [k for k, _ in declared] == [e.key for e in entries]
    for (_, attrs), e in zip(declared, entries, strict=True):
        bounds = dict(re.findall(r'(min|max)="([^"]+)"', attrs))
        lo, hi = state_bounds(e)
        assert float(bounds.get("min", "-inf")) == lo and float(bounds.get("max", "inf")) == hi
    outputs = [o for q in _env(sel) if q.load is not None for o in q.load.outputs]
    for o in outputs:
        assert f'name="{o.name if o.rows == 1 else o.name + ".X"}"' in xml


@pytest.fixture(scope="module")
def controller():  # type: ignore[no-untyped-def]
    v = load_vessel("otter")
    return scenario_controller(v, load_scenario("gnss_dropout"), "rbk_mpc", "cmd", "ekf")


def test_target_mpc_c_exports_its_selection(controller) -> None:  # type: ignore[no-untyped-def]
    ocp, files = controller
    model = Model(ss=ocp.model.ss, stage_cost=stage_cost(ocp))
    names = _names(select("mpc_c", model), model, "rbk_mpc_")
    assert _PLAIN.findall(files["rbk_mpc_model.c"]) == names
    assert names == ["rbk_mpc_f", "rbk_mpc_f_jac", "rbk_mpc_qp_cost"]


def test_target_est_c_exports_its_selection() -> None:
    """The step and one ``h_<k>`` a sensor (the C names them by the sensor's index)."""
    v = load_vessel("otter")
    ss = v.model.state_space("SX", dofs="3dof", actuators=v.actuators)
    sensors = load_scenario("gnss_dropout").sensors
    ekf = ModelEKF(ss, sensors, np.zeros(ss.nx))
    est = estimator_files(ekf, "rbk_e", "cmd")["rbk_e_est.c"]
    model = Model(estimator=ekf)
    members = _names(select("est_c", model), model, "")
    assert members == ["est_step", *(f"est_h_{k}" for k in range(len(sensors)))]
    assert re.findall(r"^static void (h_\d+)\(", est, re.M) == [
        n.removeprefix("est_") for n in members[1:]
    ]
    assert "step_body" not in est and "Phi[" in est


def test_target_acados_exports_its_selection() -> None:
    from rbk_sym.mpc.export import acados_model

    craft = load_vessel("otter").model
    ex = acados_model(craft, "otter", dofs="3dof")
    ss = craft.state_space("SX", dofs="3dof")
    model = Model(ss=ss)
    (q,) = select("acados", model)
    (f,) = q.build(model, {"xs": ex.x, "u": ex.u, "theta": ca.SX.sym("theta", 0)})
    F = ca.Function("f", [ex.x, ex.u], [f, ex.f_expl_expr])
    rng = np.random.default_rng(3)
    a, b = F(rng.normal(size=ss.nx), rng.normal(size=ss.n_u))
    assert q.name == "f" and np.array_equal(np.asarray(a), np.asarray(b))


@pytest.mark.parametrize("name", VESSELS)
def test_target_show_exports_its_selection(exports, name: str) -> None:  # type: ignore[no-untyped-def]
    from rbk_sym.cli.show import show_data

    v = exports.vessel(name)
    model = Model.of(v)
    sel = select("show", model)
    data = show_data(v, [1.0, 0.1, 0, 0, 0, 0.05], 1.0, t=1.0)
    env = data.pop("environment", {})
    shown = set(data) - {"vessel", "nu", "U", "eta", "tau", "nu_r"}
    assert shown == {q.name for q in _not_env(sel)}
    loads = [q.load for q in _env(sel) if q.load is not None]
    assert sorted(set(env) - {"t"}) == sorted(load.section for load in loads)
    for load in loads:
        assert {o.name for o in load.outputs} <= set(env[load.section])


def test_target_casadi_exports_its_selection() -> None:
    from rbk_sym.casadi_model import functions

    assert list(functions("SX")) == [q.name for q in select("casadi")]


def test_the_loads_c_refuses_arguments_beyond_the_catalogue_s_bounds(exports) -> None:  # type: ignore[no-untyped-def]
    """``<prefix>_sea.c`` checks t, psi, u, v and each state entry against the catalogue's
    arguments (:data:`ARGS`' bounds, the state entries' ranges), the logs' reader too."""
    from rbk_sym.functions import ARGS
    from rbk_sym.io.logs import LOG_RANGES

    src = exports.generate("at_sea")["src/rbk_v_sea.c"]
    t, psi, u = ARGS["t"].bounds[0], ARGS["eta"].bounds[5], ARGS["nu"].bounds[0]
    for check in (f"fabs(t) <= {t!r}", f"fabs(eta[5]) <= {psi!r}", f"fabs(nu[0]) <= {u!r}"):
        assert check in src, check
    for q in _env(select("c_vessel", Model.of(exports.vessel("at_sea")))):
        assert q.load is not None
        for i, e in enumerate(q.load.state):
            lo, hi = state_bounds(e)
            want = (
                f"{q.load.part}[{i}] <= {hi!r}"
                if lo == 0
                else f"fabs({q.load.part}[{i}]) <= {hi!r}"
            )
            assert want in src and (lo == 0 or lo == -hi), want
    assert LOG_RANGES["psi"][0] == psi and LOG_RANGES["u"][0] == u
