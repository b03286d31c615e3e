"""``rbk-sym dp-capability``: the JSON, the CSV, the plot, redundancy groups and bad input."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest
from support import refused, run_cli, strict_json

from rbk_sym.io.vessel import load_vessel

OSV = ["--vessel", "osv", "--scenario", "dp_osv"]
OSV_TOML = (Path(__file__).parents[2] / "rbk_sym" / "vessels" / "osv.toml").read_text()
DSV = Path(__file__).parents[1] / "fixtures" / "dpcap47" / "EXAMPLE.DPV"


def test_json_gives_each_case_s_limits_and_the_numbers(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:  # fmt: skip
    code, out, err = run_cli(capsys, "dp-capability", *OSV, "--headings-deg", "45", "--json",
                             "--out", str(tmp_path / "cap"), "--plot", str(tmp_path / "c.png"))  # fmt: skip
    assert code == 0 and "dp-capability: 40/40" in err  # progress on stderr, 8 headings x 5
    d = strict_json(out)
    assert d["level"] == 2 and d["dynamic_allowance"] == 1.25 and set(d["numbers"]) == set("ABCD")
    assert [c["failed"] for c in d["cases"]] == [None, *([a.name] for a in load_vessel("osv").actuators.items)]  # type: ignore[union-attr]  # fmt: skip
    for c in d["cases"]:
        assert [h["from_deg"] for h in c["headings"]] == [45.0 * k for k in range(8)]
        for h in c["headings"]:
            assert set(h["tau_limit"]) == set(h["tau_over"]) == {"X", "Y", "N"}
            assert 0.0 <= h["limiting_wind"] <= 32.6
    intact = {h["from_deg"]: h["limiting_wind"] for h in d["cases"][0]["headings"]}
    for c in d["cases"][1:]:  # a failure holds no more than the intact vessel
        assert all(h["limiting_wind"] <= intact[h["from_deg"]] + 0.01 for h in c["headings"])
    rows = list(csv.DictReader((tmp_path / "cap" / "capability.csv").open()))
    assert len(rows) == 40 and rows[0]["failed"] == "none" and rows[8]["failed"] == "bow_tunnel_1"
    assert float(rows[2]["limiting_wind_m_s"]) == pytest.approx(d["cases"][0]["headings"][2]["limiting_wind"], abs=1e-4)  # fmt: skip
    assert (tmp_path / "c.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_redundancy_group_is_lost_together(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:  # fmt: skip
    """osv's two bow tunnels in one group: --failures single loses them together."""
    text = OSV_TOML
    text = text.replace('name = "bow_tunnel_2"\n', 'name = "bow_tunnel_2"\ngroup = "bow"\n', 1)
    text = text.replace('name = "bow_tunnel_1"\n', 'name = "bow_tunnel_1"\ngroup = "bow"\n', 1)
    (tmp_path / "osv.toml").write_text(text)
    code, out, _ = run_cli(capsys, "dp-capability", "--vessel", str(tmp_path / "osv.toml"),
                           "--scenario", "dp_osv", "--headings-deg", "90", "--json")  # fmt: skip
    assert code == 0
    failed = [c["failed"] for c in strict_json(out)["cases"]]
    assert failed == [
        None,
        ["bow_tunnel_1", "bow_tunnel_2"],
        ["stern_azimuth_1"],
        ["stern_azimuth_2"],
    ]


@pytest.mark.parametrize(
    ("argv", "says"),
    [
        ([*OSV, "--level", "3", "--winds", "abc"], "--winds: must be speeds in m/s"),
        ([*OSV, "--level", "1"], "--scenario: level 1 takes the standard's weather"),
        ([*OSV, "--headings-deg", "7"], "--headings-deg: must divide 360"),
        ([*OSV, "--failures", "no_such"], "--failures: no thruster 'no_such'"),
        (["--vessel", "osv"], "wind: levels 2 and 3 need the vessel's wind model"),
        (["--vessel", "example", "--scenario", "dp_osv"], "has no [[actuators]] section"),
        ([*OSV, "--plot", "x.txt"], "--plot"),
        (["--vessel", "otter", "--scenario", "dp_seastate"], "its loads are another ship's"),
        (["--vessel", "example", "--level", "1"], "--vessel: example has no [dp_level1] section"),
        (["--vessel", "no_such.DPV", "--level", "1"], "no_such.DPV"),
        (["--vessel", str(DSV)], "--vessel: a .DPV file holds level 1's data only"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(argv: list[str], says: str, tmp_path: Path, capsys: pytest.CaptureFixture) -> None:  # fmt: skip
    refused(["dp-capability", *argv, "--out", str(tmp_path / "o")], says, capsys)
    assert not (tmp_path / "o").exists()


def test_a_bad_group_name_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    text = OSV_TOML
    (tmp_path / "v.toml").write_text(text.replace('name = "bow_tunnel_1"\n', 'name = "bow_tunnel_1"\ngroup = "a b"\n', 1))  # fmt: skip
    refused(["dp-capability", "--vessel", str(tmp_path / "v.toml"), "--scenario", "dp_osv"],
            "actuators.bow_tunnel_1.group: must be a name of ASCII letters, digits and _", capsys)  # fmt: skip


@pytest.mark.parametrize("vessel", ["osv", "supply", str(DSV)])
def test_level_1_on_the_shipped_vessels_and_a_dpv_file(vessel: str, tmp_path: Path, capsys: pytest.CaptureFixture) -> None:  # fmt: skip
    code, out, err = run_cli(capsys, "dp-capability", "--vessel", vessel, "--level", "1",
                             "--headings-deg", "45", "--json", "--out", str(tmp_path / "cap"))  # fmt: skip
    assert code == 0
    d = strict_json(out)
    assert d["level"] == 1 and d["wave_drift"] == "the standard's drift formulas (3.7)"
    groups = 4 if vessel == "osv" else 6 if vessel == "supply" else 3
    assert len(d["cases"]) == 1 + groups and all(len(c["headings"]) == 8 for c in d["cases"])
    n = d["numbers"]
    assert n["A"] >= n["C"] >= n["D"] and n["B"] >= n["D"] and n["A"] >= n["B"]
    if vessel == str(DSV):  # the file gives all level 1 needs: nothing assumed
        assert "assumed: " not in err
        assert [c["failed"] for c in d["cases"]][1] == ["BT1", "AZP"]  # group 1 together
    assert (tmp_path / "cap" / "capability.csv").exists()
