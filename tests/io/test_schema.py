"""The vessel-file schema, declared once: the reader, the writer and the site follow it.

Every shipped vessel round-trips through the writer (load, write, load: 0.0 difference in
x_dot and in the actuators' forces at random states), and the site's reference is the schema
(tests/test_docs_site.py holds the built page to it).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from rbk_sym.backend import NUMPY
from rbk_sym.io.schema import SCENARIO, SCHEMA, markdown
from rbk_sym.io.vessel import SHIPPED_VESSELS, load_vessel, parse_vessel
from rbk_sym.io.writer import vessel_file
from rbk_sym.validation import check_text


@pytest.mark.parametrize("name", SHIPPED_VESSELS)
def test_every_shipped_vessel_round_trips_through_the_writer(name: str) -> None:
    v = load_vessel(name)
    text = vessel_file(v)
    w = parse_vessel(text, f"<written {name}>")
    assert vessel_file(w) == text  # the writer is a fixed point
    assert w.name == v.name and w.description == v.description
    np.testing.assert_array_equal(w.body.to_p(), v.body.to_p())
    rng = np.random.default_rng(7)
    for _ in range(100):
        x = rng.normal(size=12) * np.r_[10, 10, 2, 0.2, 0.2, 3, 1, 0.5, 0.2, 0.1, 0.1, 0.2]
        x[6] += 1.5
        tau = rng.normal(size=6) * 50
        assert np.array_equal(np.asarray(w.model.xdot(x, tau)), np.asarray(v.model.xdot(x, tau)))
        if v.actuators is not None:
            assert w.actuators is not None
            u = rng.uniform(-1, 1, v.actuators.n_u)
            nu, nu_r = x[6:], x[6:] - 0.1
            a = (
                v.actuators.tau(NUMPY, u, nu, nu_r)
                if v.actuators.state_dependent
                else v.actuators.tau(NUMPY, u)
            )
            b = (
                w.actuators.tau(NUMPY, u, nu, nu_r)
                if w.actuators.state_dependent
                else w.actuators.tau(NUMPY, u)
            )
            assert np.array_equal(np.asarray(a), np.asarray(b))


@given(st.text(max_size=40))
def test_any_name_and_description_round_trip(text: str) -> None:
    """Every name the reader takes (control, format and unassigned characters it refuses)."""
    try:
        check_text("v" + text, "name")
    except ValueError:
        return
    v = load_vessel("example")
    data = {**(v.data or {}), "name": "v" + text, "description": text}
    w = parse_vessel(vessel_file(type(v)(**{**v.__dict__, "data": data})), "<t>")
    assert (w.name, w.description) == ("v" + text, text)


def test_the_reader_refuses_what_the_schema_does_not_hold() -> None:
    for section in ("damping", "current", "model", "hull_lift_drag"):
        assert "nonsense" not in SCHEMA[section].allowed()
    text = vessel_file(load_vessel("otter"))
    with pytest.raises(ValueError, match=r"damping\.nonsense"):
        parse_vessel(text.replace("[damping]\n", "[damping]\nnonsense = 1\n"), "<t>")


def test_a_vessel_built_in_code_is_written_as_its_model_not_as_a_file() -> None:
    from rbk_sym.marine.vessel import Vessel

    v = load_vessel()
    with pytest.raises(ValueError, match="not read from a file"):
        vessel_file(Vessel(name=v.name, body=v.body, source="<code>"))


def test_the_reference_escapes_pipes_in_its_cells() -> None:
    """A ``|`` inside a cell (``|nu| nu``) is escaped, so each row has its cells."""
    import re

    for schema in (SCHEMA, SCENARIO):
        for line in markdown(schema).splitlines():
            if line.startswith("| `"):
                assert len(re.split(r"(?<!\\)\|", line.strip()[1:-1])) in (6, 7), line
