"""A rigid body from its parts (Theorem 3.1 on a sum): against Pinocchio, hand values, bad parts."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rbk_sym.cli import main
from rbk_sym.io.components_section import mass_budget
from rbk_sym.io.vessel import parse_vessel
from rbk_sym.marine.kinematics import Rzyx
from rbk_sym.rigid.composite import combine, shape_inertia
from rbk_sym.verify import run_verification
from rbk_sym.verify.claims import Model

pin = pytest.importorskip("pinocchio")

TWO_PARTS = """
name = "two_parts"
[rigid_body]
[[rigid_body.components]]
name = "hull"
shape = "given"
mass = 55.0
position = [0.2, 0.0, -0.2]
radii_of_gyration = [0.432, 0.5, 0.5]
[[rigid_body.components]]
name = "payload"
shape = "point"
mass = 25.0
position = [0.05, 0.0, -0.35]
"""


def _random_part(rng: np.random.Generator) -> tuple[float, np.ndarray, np.ndarray]:
    m = float(rng.uniform(0.1, 1e3))
    shape = rng.choice(["point", "box", "cylinder", "sphere", "ellipsoid"])
    dims = {"size": rng.uniform(0.1, 5, 3), "radius": rng.uniform(0.1, 3), "length": rng.uniform(0.1, 8),
            "semi_axes": rng.uniform(0.1, 4, 3)}  # fmt: skip
    R = np.asarray(Rzyx(*rng.uniform(-np.pi, np.pi, 3)), dtype=float)
    return m, rng.normal(scale=5, size=3), R @ shape_inertia(str(shape), m, dims) @ R.T


def test_parts_add_up_as_pinocchio_adds_spatial_inertias() -> None:
    rng = np.random.default_rng(11)
    for _ in range(200):
        parts = [_random_part(rng) for _ in range(int(rng.integers(1, 7)))]
        m, r, I_g = combine(*zip(*parts, strict=True))
        total = pin.Inertia.Zero()
        for mi, ri, Ii in parts:
            total = total + pin.Inertia(mi, ri, Ii)
        scale = max(1.0, np.abs(total.inertia).max())
        assert abs(m - total.mass) <= 1e-12 * total.mass
        np.testing.assert_allclose(
            r, total.lever, rtol=0, atol=1e-12 * max(1.0, np.abs(total.lever).max())
        )
        np.testing.assert_allclose(I_g, total.inertia, rtol=0, atol=1e-12 * scale)


def test_solid_shapes_have_their_textbook_inertias() -> None:
    m = 6.0
    np.testing.assert_allclose(
        shape_inertia("box", m, {"size": [2.0, 2.0, 2.0]}), m * 4 / 6 * np.eye(3)
    )
    np.testing.assert_allclose(
        shape_inertia("sphere", m, {"radius": 0.5}), 0.4 * m * 0.25 * np.eye(3)
    )
    np.testing.assert_allclose(
        shape_inertia("ellipsoid", m, {"semi_axes": [0.5] * 3}),
        shape_inertia("sphere", m, {"radius": 0.5}),
    )
    cyl = shape_inertia("cylinder", m, {"radius": 1.0, "length": 3.0})
    np.testing.assert_allclose(np.diag(cyl), [m / 2, m * (3 + 9) / 12, m * (3 + 9) / 12])
    # a slender box turned 90 deg in yaw swaps its x and y moments
    text = TWO_PARTS.replace(
        'shape = "point"',
        'shape = "box"\nsize = [2.0, 0.2, 0.1]\norientation_deg = [0.0, 0.0, 90.0]',
    )
    turned = parse_vessel(text).components[1].inertia  # type: ignore[index]
    np.testing.assert_allclose(
        turned, np.diag(np.diag(shape_inertia("box", 25.0, {"size": [0.2, 2.0, 0.1]}))), atol=1e-12
    )


def test_the_otters_hull_and_payload_give_the_cg_inertia_by_hand() -> None:
    v = parse_vessel(TWO_PARTS)
    r_z = (55 * -0.2 + 25 * -0.35) / 80
    Ixx = 55 * 0.432**2 + 55 * (-0.2 - r_z) ** 2 + 25 * (-0.35 - r_z) ** 2
    assert v.body.m == 80.0
    assert v.body.r_bg[2] == pytest.approx(r_z, abs=1e-15)
    assert v.body.I_g[0, 0] == pytest.approx(Ixx, rel=1e-14)
    assert v.body.I_g[0, 0] == pytest.approx(10.65103875, rel=1e-9)  # not 16.68, PVS's Ig
    b = mass_budget(v.components, v.body)
    np.testing.assert_allclose(
        sum(np.asarray(c["inertia_at_cg"]) for c in b["components"]), v.body.I_g, atol=1e-12
    )
    assert [c["name"] for c in b["components"]] == ["hull", "payload"]


def test_show_mass_budget_text_and_json(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "two.toml"
    f.write_text(TWO_PARTS)
    assert main(["show", "--vessel", str(f), "--mass-budget"]) == 0
    out = capsys.readouterr().out
    assert "hull" in out and "payload" in out and "total" in out and "68.8%" in out
    assert main(["show", "--vessel", str(f), "--mass-budget", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["total"]["mass"] == 80.0 and len(d["components"]) == 2
    assert main(["show", "--mass-budget", "--json"]) == 0  # a body given directly: one row
    assert json.loads(capsys.readouterr().out)["components"][0]["name"] == "body"


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (("mass = 25.0", "mass = -25.0"), r"rigid_body.components.payload.mass: must be a number in \[1e-6, 1e10\] kg \(got -25.0\)"),
        (('shape = "point"', 'shape = "box"\nsize = [1.0, -0.2, 0.1]'), r"rigid_body.components.payload.size\[1\]: must be a number in \[1e-4, 1e4\] m \(got -0.2\)"),
        (('shape = "point"', 'shape = "box"'), "rigid_body.components.payload.size: missing"),
        (('shape = "point"', 'shape = "cone"'), "rigid_body.components.payload.shape: must be one of"),
        (('name = "payload"', 'name = "hull"'), r"rigid_body.components\[1\].name: 'hull' is given twice"),
        (("[rigid_body]", "[rigid_body]\nmass = 80.0"), "rigid_body.mass: not with components"),
        (("radii_of_gyration = [0.432, 0.5, 0.5]", "radius = 1.0"), "rigid_body.components.hull.radius: unknown key for a given"),
        (("radii_of_gyration = [0.432, 0.5, 0.5]", ""), "rigid_body.components.hull: give exactly one of"),
    ],
)  # fmt: skip
def test_a_bad_part_exits_2_naming_it(edit: tuple[str, str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:  # fmt: skip
    f = tmp_path / "bad.toml"
    f.write_text(TWO_PARTS.replace(*edit, 1))
    assert main(["show", "--vessel", str(f), "--mass-budget"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and re.search(message, err[0]), err


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(1, 6))
def test_order_and_splitting_do_not_change_the_body(seed: int, n: int) -> None:
    rng = np.random.default_rng(seed)
    parts = [_random_part(rng) for _ in range(n)]
    m, r, I_g = combine(*zip(*parts, strict=True))
    m2, r2, I2 = combine(*zip(*parts[::-1], strict=True))
    mi, ri, Ii = parts[0]  # the first part as two halves at the same place
    split = [(mi / 2, ri, Ii / 2), (mi / 2, ri, Ii / 2), *parts[1:]]
    m3, r3, I3 = combine(*zip(*split, strict=True))
    scale = np.abs(I_g).max()
    for mm, rr, II in ((m2, r2, I2), (m3, r3, I3)):
        assert abs(mm - m) <= 1e-12 * m
        np.testing.assert_allclose(rr, r, atol=1e-11 * max(1.0, np.abs(r).max()))
        np.testing.assert_allclose(II, I_g, atol=1e-11 * scale)


@pytest.mark.slow
def test_the_verification_catches_a_composition_without_the_parallel_axis_term() -> None:
    def wrong(masses, positions, inertias):  # type: ignore[no-untyped-def]
        m, r, _ = combine(masses, positions, inertias)
        summed = inertias[0]
        for Ii in inertias[1:]:
            summed = summed + Ii
        return m, r, summed

    rep = run_verification(
        model=Model(combine=wrong), timings=False, progress=None, only={"composite_body"}
    )
    assert not rep.passed and all(not m.passed for c in rep.checks for m in c.methods)
    assert run_verification(timings=False, progress=None, only={"composite_body"}).passed
