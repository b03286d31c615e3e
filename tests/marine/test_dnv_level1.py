"""DNV-ST-0111 level 1: the standard's formulas worked by hand, the thrusters' sets, the exact
balance against an independent enumeration of LPs, DPCAP47's vessel files and the vessel
file's [dp_level1]."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import linprog

from rbk_sym.io.dpv import load_dpv, parse_dpv
from rbk_sym.io.vessel import load_vessel, parse_vessel
from rbk_sym.marine.dnv_balance import HELD, Level1
from rbk_sym.marine.dnv_loads import Hull, level1_loads
from rbk_sym.marine.dnv_thrusters import DnvThruster, pieces, ventilation
from rbk_sym.marine.dp_capability import capability, capability_numbers
from rbk_sym.marine.dp_weather import weather_at

DPCAP = Path(__file__).parents[1] / "fixtures" / "dpcap47"
DSV = DPCAP / "EXAMPLE.DPV"


@pytest.fixture(scope="module")
def dsv() -> Level1:
    return load_dpv(DSV)


def test_the_forces_of_3_5_to_3_7_by_hand(dsv: Level1) -> None:
    """DPCAP47's DSV (Lpp 110, B 22, T 7, A_F 420, A_L 1500 m^2 at 5 m, A_Lc 770, L_OS 114 at 1 m)
    in Beaufort 6 (13.8 m/s, Hs 3.1 m, Tp 8.5 s, 0.75 m/s), worked on paper."""
    w = weather_at(13.8)
    beam = level1_loads(dsv.hull, w, math.pi / 2)  # from starboard: pushed to port
    q_air = 0.5 * 1.226 * 13.8**2  # 116.74 Pa
    assert beam["wind"][1] == pytest.approx(-q_air * 1500 * 0.9, rel=1e-12)  # -157.60 kN
    assert beam["wind"][2] == pytest.approx(
        -157598.62 * 5.0, rel=1e-6
    )  # the lever is X_L at the beam
    assert beam["current"][1] == pytest.approx(-0.5 * 1026 * 0.75**2 * 770 * 0.6, rel=1e-12)
    # waves: q = rho g Hs^2 / 2 = 48.363 kN/m; Tz = 6.0503 s; T' = Tz / (0.75 sqrt(22)) = 1.7199;
    # f(T') = T'^-3 e^(1 - T'^-3) = 0.43896; Y = -q L_OS 0.09 f = -217.81 kN, lever 1 + (0.05 - 0.07) 114
    assert beam["waves"][1] == pytest.approx(-217.81e3, rel=2e-5)
    assert beam["waves"][2] == pytest.approx(beam["waves"][1] * (1 - 0.02 * 114), rel=1e-9)
    head = level1_loads(dsv.hull, w, 0.0)
    assert head["wind"][0] == pytest.approx(-q_air * 420 * 0.7, rel=1e-12)
    assert head["wind"][1] == head["wind"][2] == 0.0
    assert head["current"][0] == pytest.approx(-0.5 * 1026 * 0.5625 * 22 * 7 * 0.07, rel=1e-12)
    assert head["waves"][0] < 0  # h2 < 0 in head seas: pushed aft
    # the mirror image from port; the dynamic allowance on all three
    port = level1_loads(dsv.hull, w, 3 * math.pi / 2)
    for k in beam:
        assert port[k][1:] == pytest.approx(-beam[k][1:], abs=1e-6)
    assert dsv.tau(w, 1.0) == pytest.approx(1.25 * sum(level1_loads(dsv.hull, w, 1.0).values()))


def test_nominal_thrust_of_3_9_2_by_hand(dsv: Level1) -> None:
    t = {x.name: x for x in dsv.thrusters}
    # tunnel: eta1 900, sharp inlet 0.93, eta_M 0.93: 837 (2.4 x 1395 kW)^(2/3) = 187.3 kN
    assert t["BT1"].nominal == pytest.approx(900 * 0.93 * (2.4 * 1500 * 0.93) ** (2 / 3), rel=1e-12)
    assert t["BT1"].nominal == pytest.approx(187.3e3, rel=1e-3)
    assert t["BT1"].ahead == t["BT1"].astern == pytest.approx(0.9 * t["BT1"].nominal)
    assert t["AZP"].nominal == pytest.approx(1200 * (3.6 * 3000 * 0.93) ** (2 / 3), rel=1e-12)
    assert t["AZP"].astern == 0.0
    prop = DnvThruster(
        name="p",
        type="propeller",
        x=0,
        y=0,
        power_kw=2000,
        diameter=3.4,
        cpp=True,
        rudder=True,
        rudder_area=5.5,
    )
    assert prop.nominal == pytest.approx(800 * (3.4 * 2000 * 0.97) ** (2 / 3), rel=1e-12)
    assert prop.astern == pytest.approx(0.65 * prop.ahead)  # Table 3-3: CPP, open
    assert prop.c_y == pytest.approx(0.0126 * 1.1 * 5.5 / 3.4**2)
    given = DnvThruster(name="g", type="tunnel", x=0, y=0, thrust=2e5)
    assert given.nominal == 2e5  # a known thrust replaces the formula


def test_ventilation_is_worse_near_the_surface_and_in_higher_seas(dsv: Level1) -> None:
    t = {x.name: x for x in dsv.thrusters}["BAZ"]
    calm, rough = weather_at(5.0), weather_at(30.0)
    deep = ventilation(dsv.hull, t, rough, 0.0)
    shallow = ventilation(dsv.hull, DnvThruster(**{**t.__dict__, "z": 6.0}), rough, 0.0)
    assert 0 < shallow < deep <= 1.0
    assert ventilation(dsv.hull, t, calm, 0.0) > deep
    assert ventilation(dsv.hull, t, weather_at(0.0), 0.0) == 1.0


def _directions(V: np.ndarray) -> np.ndarray:
    return np.degrees(np.arctan2(V[:, 1], V[:, 0])) % 360.0


def test_the_azimuths_keep_out_of_their_zones_and_off_working_thrusters(dsv: Level1) -> None:
    """3.11.2: BAZ's zone 80..100 deg; 3.11.3: AZP and AZS (12 m apart, D 3.6 m) may not wash
    each other: a sector of half-width arctan(0.1 + 3.6 / 12) = 21.8 deg around 90 deg (AZP's
    jet to starboard onto AZS means thrust to port: AZP keeps out of 270 +- 21.8)."""
    t = {x.name: x for x in dsv.thrusters}
    alive = {x.name for x in dsv.thrusters}
    for V in pieces(t["BAZ"], list(dsv.thrusters), alive):
        d = _directions(V)
        assert not np.any((d > 80 + 1e-9) & (d < 100 - 1e-9))
    h = math.degrees(math.atan(0.1 + 3.6 / 12.0))
    for V in pieces(t["AZP"], list(dsv.thrusters), alive):
        d = _directions(V)
        assert not np.any(np.abs(d - 270.0) < h - 1e-9)
    # AZS dead: AZP may wash it, at a loss (3.11.4): the least thrust toward it is the tip's
    dead = pieces(t["AZP"], list(dsv.thrusters), alive - {"AZS"})
    r = np.hypot(*np.vstack(dead).T) / t["AZP"].ahead
    s = 12.0 / 3.6
    assert r.min() == pytest.approx(1 - 1 / (0.02 * s * s + 0.25 * s + 1.2), rel=1e-9)
    assert np.vstack(dead)[np.argmin(r)] @ [0, 1] < 0  # thrust to port


def test_the_skeg_costs_thrust_where_the_jet_washes_it(dsv: Level1) -> None:
    """3.11.5 for the DSV's skeg at (-38, 0) and AZS at (-50, 6), D 3.6 m ducted, worked on
    paper in the standard's axes (y to port): s = 13.42 m (< 8 D), a_j = atan(0.6 D / s) =
    0.1597, a_t = atan(12 / 6) = 1.1071; to starboard of the skeg a_f = 3 pi / 2 - a_t =
    3.6053, a_m = 3.4456, a_1 = pi, a_2 = 3.7650, the share left at a_m 3 - 2 a_m / pi = 0.8065:
    in {b}'s angles, full at 144.28 deg, 0.8065 at 162.58 deg (the jet forward, onto the skeg),
    full again at 180 deg. AZP is its mirror image."""
    t = {x.name: x for x in dsv.thrusters}
    alive = {x.name for x in dsv.thrusters}
    V = np.vstack(pieces(t["AZS"], list(dsv.thrusters), alive, dsv.hull.skegs))
    r, d = np.hypot(*V.T) / t["AZS"].ahead, _directions(V)
    at = np.argmin(np.where((d > 140) & (d < 185), r, 9.0))
    assert (d[at], r[at]) == pytest.approx((162.58, 0.8065), abs=2e-3)
    assert r[np.abs(d - 144.28) < 0.5].min() > 0.99 and r[np.abs(d - 180.0) < 0.01].min() > 0.999
    mirror = np.vstack(pieces(t["AZP"], list(dsv.thrusters), alive, dsv.hull.skegs))
    assert np.hypot(*mirror.T).min() / t["AZP"].ahead == pytest.approx(r.min(), abs=1e-9)
    bare = np.vstack(pieces(t["AZS"], list(dsv.thrusters), alive))  # no skeg: no loss there
    assert (
        np.hypot(*bare.T)[(_directions(bare) > 140) & (_directions(bare) < 185)].min()
        / t["AZS"].ahead
        > 0.999
    )


def _reference(L: Level1, demand: np.ndarray, weather, from_rad: float, failed=()) -> float:  # type: ignore[no-untyped-def]
    """The least weighted residual, one LP (scipy's linprog) per combination of pieces: no
    binaries, each thruster's set one convex piece at a time."""
    working = [t for t in L.thrusters if t.name not in failed]
    alive = {t.name for t in working}
    sets = [
        [
            ventilation(L.hull, t, weather, from_rad) * V
            for V in pieces(t, list(L.thrusters), alive, L.hull.skegs)
        ]
        for t in working
    ]
    w = np.array([1.0, 1.0, 2.0 / L.hull.lpp])
    best = np.inf
    for combo in itertools.product(*sets):
        cols = [
            np.array([[vx, vy, t.x * vy - t.y * vx] for vx, vy in V])
            for t, V in zip(working, combo, strict=True)
        ]
        n = sum(len(c) for c in cols)
        A_eq = np.c_[np.vstack(cols).T, np.eye(3), -np.eye(3)]
        A_ub, k = np.zeros((len(cols), n + 6)), 0
        for i, c in enumerate(cols):
            A_ub[i, k : k + len(c)], k = 1.0, k + len(c)
        r = linprog(
            np.r_[np.zeros(n), w, w], A_ub=A_ub, b_ub=np.ones(len(cols)), A_eq=A_eq, b_eq=demand
        )
        assert r.status == 0
        best = min(best, r.fun)
    return best


@pytest.mark.parametrize("failed", [(), ("BT1", "AZP")])
def test_the_milp_is_the_least_residual_of_every_combination(
    dsv: Level1, failed: tuple[str, ...]
) -> None:
    rng = np.random.default_rng(7)
    w = weather_at(20.0)
    for _ in range(12):
        demand = rng.normal(size=3) * np.array([6e5, 6e5, 3e7])
        got = dsv.residual(demand, w, 1.2, failed)
        want = _reference(dsv, demand, w, 1.2, failed)
        assert got == pytest.approx(want, rel=1e-6, abs=1.0)


def test_each_limit_is_held_and_the_force_at_105_percent_is_not(dsv: Level1) -> None:
    """For DPCAP47's DSV, intact and group 1 lost, by the enumeration of LPs (within 0.5 %:
    HELD is far tighter; over: a residual of at least 1e-4 of the demand)."""
    groups = dsv.groups()
    cases = capability(dsv, [(), groups["1"]], [0.0, 60.0, 90.0, 200.0, 270.0])
    for c in cases:
        for h in c.headings:
            rad = math.radians(h.from_deg)
            w_lim, w_over = weather_at(h.limiting_wind), weather_at(1.05 * h.limiting_wind)
            tol = HELD * np.abs(h.tau_limit).sum()
            assert _reference(dsv, -h.tau_limit, w_lim, rad, c.failed) <= max(tol, 1e-3)
            if h.beyond_table:  # held at the table's last step: no limit to be over
                continue
            over = _reference(dsv, -h.tau_over, w_over, rad, c.failed)
            assert over > 1e-4 * np.abs(np.array([1, 1, 2 / 110]) * h.tau_over).sum()


def test_dpcap47s_vessel_files_give_plausible_numbers() -> None:
    """DPCAP47 prints no A B C D for its examples in its repository; these are what a DSV of
    12 MW with two aft azimuths and a PSV with 2.2 MW of tunnels and rudders of no area give."""
    dsv = load_dpv(DSV)
    n = capability_numbers(
        capability(dsv, [(), *dsv.groups().values()], [10.0 * k for k in range(0, 36, 3)])
    )
    assert n["A"] >= n["B"] >= n["D"] and n["A"] >= n["C"] >= n["D"]
    assert 6 <= n["B"] <= 8 and 5 <= n["D"] <= 7  # the held winds: 15-20 m/s abeam
    psv = load_dpv(DPCAP / "PSV.DPV")
    assert any("MP: a rudder with no area" in x for x in psv.notes)
    p = capability_numbers(capability(psv, [()], [0.0, 90.0]))
    assert p["A"] >= 5 and p["B"] <= 3  # beam: 256 kN of tunnels against the side


def test_power_limits_shrink_the_envelope() -> None:
    """3.12.3: the DSV's groups draw up to 4.5 MW at full thrust; with 3.5 MW generated a group
    (90 % of it for the thrusters) the limits can only fall, and do abeam."""
    text = DSV.read_text()
    free = parse_dpv(text)
    limited = parse_dpv(text + "gen=1,3500\ngen=2,3500\ngen=3,3500\n")
    assert limited.generated_kw == {"1": 3500.0, "2": 3500.0, "3": 3500.0}
    heads = [0.0, 90.0, 180.0]
    a = capability(free, [()], heads)[0].headings
    b = capability(limited, [()], heads)[0].headings
    assert all(y.limiting_wind <= x.limiting_wind + 1e-9 for x, y in zip(a, b, strict=True))
    assert b[1].limiting_wind < a[1].limiting_wind - 0.3  # abeam: 20.31 -> 19.84 m/s
    # the PSV's own generator lines (3.2 and 3.8 MW) cover its groups' 2.8 and 3.4 MW
    psv = (DPCAP / "PSV.DPV").read_text()
    assert parse_dpv(psv.replace("# gen=", "gen=")).generated_kw == {"1": 3200.0, "2": 3800.0}


@pytest.mark.parametrize(
    ("text", "says"),
    [
        ("lpp=1\n", "b= is required"),
        (
            "lpp=100\nb=20\nt=5\nafw=1\nalw=1\nthr=X,FOO,0,0,100,0,1\n",
            "TYPE must be one of TUN, AZI, AZD, PROP (got 'FOO')",
        ),
        ("lpp=100\nb=20\nt=5\nafw=1\nalw=1\n", "no thr= line"),
        ("lpp=abc\n", "<s>:1 (lpp): must be a number"),
        ("lpp=nan\n", "must be finite"),
        (
            "lpp=-1\nb=20\nt=5\nafw=1\nalw=1\nthr=X,TUN,0,0,100,0,1\n",
            "lpp: must be a finite length > 0",
        ),
        ("colour=red\n", "unknown key 'colour'"),
        ("lpp\n", "must be key=value"),
        ("lpp=100\nb=20\nt=5\nafw=1\nalw=1\nthr=X,TUN,0,0,0,0,1\n", "kW or kN must be > 0"),
        (
            "lpp=100\nb=20\nt=5\nafw=1\nalw=1\nthr=X,TUN,0,0,100,0,1.5\n",
            "group must be a whole number",
        ),
        ("lpp=100\nb=20\nt=5\nafw=1\nalw=1\nthr=X,TUN,0,0,100,0,1,0,0,Q\n", "OPTS letters are"),
        (
            "lpp=100\nb=20\nt=5\nafw=1\nalw=1\nthr=X,TUN,0,0,100,0,1\nthr=X,TUN,1,0,100,0,1\n",
            "a second thruster called 'X'",
        ),
    ],
)
def test_a_bad_dpv_file_says_where_and_why(text: str, says: str) -> None:
    with pytest.raises(ValueError) as e:
        parse_dpv(text, "<s>")
    assert says in str(e.value) and "\n" not in str(e.value)


def test_the_vessel_files_level_1_section() -> None:
    """osv's: the actuators' positions and limits; each azimuth's +-60 deg, and its reverse."""
    osv = load_vessel("osv").dp_level1
    assert osv is not None and [t.name for t in osv.thrusters][:2] == [
        "bow_tunnel_1",
        "bow_tunnel_2",
    ]
    az = {t.name: t for t in osv.thrusters}["stern_azimuth_1"]
    assert (az.x, az.y) == (-41.5, 7.0)
    assert np.allclose(az.forbidden, ((240.0, 300.0), (420.0, 480.0)))  # 60..120 and 240..300 deg
    assert az.ahead == pytest.approx(0.9 * 420e3, rel=1e-9)  # the actuator's thrust, beta_misc


@pytest.mark.parametrize(
    ("edit", "says"),
    [
        (
            ('name = "bow_tunnel_1"\ntype = "tunnel"', 'name = "no_such"\ntype = "tunnel"'),
            "dp_level1.thrusters.no_such: no actuator 'no_such'",
        ),
        (
            ('name = "bow_tunnel_1"\ntype = "tunnel"', 'name = "bow_tunnel_1"\ntype = "propeller"'),
            "dp_level1.thrusters.bow_tunnel_1.type: actuator 'bow_tunnel_1' is a tunnel: must be tunnel",
        ),
        (("lpp = 83.0\n", ""), "dp_level1.lpp: missing required key"),
        (("lpp = 83.0\n", "lpp = -83.0\n"), "dp_level1.lpp"),
        (("lpp = 83.0\n", "lpp = 83.0\nbeam = 3.0\n"), "dp_level1.beam: unknown key"),
        (
            ("diameter = 2.6\n", 'diameter = 2.6\ninlet = "square"\n'),
            "inlet: must be one of sharp, rounded, broken",
        ),
    ],
)
def test_a_bad_level_1_section_is_named(edit: tuple[str, str], says: str) -> None:
    from rbk_sym.io.vessel import shipped_file

    text = shipped_file("osv").read_text()
    assert edit[0] in text
    with pytest.raises(ValueError) as e:
        parse_vessel(text.replace(edit[0], edit[1], 1), "v.toml")
    assert says in str(e.value), str(e.value)


def test_a_hull_no_ship_has_is_refused() -> None:
    with pytest.raises(ValueError, match="bow angle: must be between 0 and 90 deg"):
        Hull(
            name="x",
            lpp=1,
            breadth=1,
            draught=1,
            wind_area_front=1,
            wind_area_side=1,
            bow_angle=2.0,
        )
