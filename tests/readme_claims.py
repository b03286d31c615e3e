"""What the README says of its commands' output, checked on the README's own run of them.

Each claim names the README commands it reads (as the README writes them) and checks their
stdout; ``tests/test_readme_commands.py`` calls it when the block holding them has run, so a
figure the README quotes is measured once, by the command it quotes.
"""

from __future__ import annotations

import json
from collections.abc import Callable

OTTER_PATH = "rbk-sym nmpc --vessel otter --scenario path_following --json --plot scratch/nmpc_path_following.png"
OTTER_ALOS = "rbk-sym nmpc --vessel otter --scenario path_following --guidance alos --json"
REMUS_PATH = "rbk-sym nmpc --vessel remus100 --scenario path_3d --json"
DP_OSV = "rbk-sym nmpc --vessel osv --scenario dp_osv --plot scratch/nmpc_dp_osv.png"


def _otter_follows_simotters_path_better_than_alos(out: dict[str, str]) -> None:
    """Both reach the last waypoint, every step solved; the path-following NMPC with at most
    half ALOS's cross-track error; no final error against a reference the run never had; with
    ALOS, the heading and speed against the law's references (a fraction of a degree)."""
    nmpc, alos = json.loads(out[OTTER_PATH]), json.loads(out[OTTER_ALOS])
    for d in (nmpc, alos):
        assert d["reached"] and d["path"]["completed"] and d["status_counts"] == {"SUCCESS": 2200}
    p, a = nmpc["path"], alos["path"]
    assert (p["follow"], a["follow"]) == ("nmpc", "alos")
    assert nmpc["final_errors"] == {}
    assert set(alos["final_errors"]) == {"heading_deg", "speed"}
    assert alos["final_errors"]["heading_deg"] < 1 and alos["final_errors"]["speed"] < 0.05
    assert p["cross_track_rms_m"] <= 0.5 * a["cross_track_rms_m"], (p, a)
    assert p["along_track_speed_rms"] < 0.6


def _remus100_completes_the_3d_lawn_mower(out: dict[str, str]) -> None:
    """In 6 DOF, by the path-following NMPC: under 1 m rms and 3 m at most off the path."""
    d = json.loads(out[REMUS_PATH])
    assert d["reached"] and d["path"]["completed"] and d["path"]["follow"] == "nmpc"
    assert d["path"]["cross_track_rms_m"] < 1.0 and d["path"]["cross_track_max_m"] < 3.0


def _osv_holds_station_through_the_tunnel_s_failure(out: dict[str, str]) -> None:
    """The footprints the README quotes (1.71 m before, 2.11 m after) and no force lost."""
    import re

    m = re.search(r"before ([0-9.]+) m, after ([0-9.]+) m \(largest ([0-9.]+) m\); largest force "
                  r"not given: X (\S+), Y (\S+), N (\S+)", out[DP_OSV])  # fmt: skip
    assert m, out[DP_OSV]
    before, after, _, *res = (float(g.rstrip(",")) for g in m.groups())
    assert abs(before - 1.71) < 0.02 and abs(after - 2.11) < 0.02, (before, after)
    assert max(res) < 1.0


#: (the commands a claim reads, the claim)
CLAIMS: tuple[tuple[tuple[str, ...], Callable[[dict[str, str]], None]], ...] = (
    ((OTTER_PATH, OTTER_ALOS), _otter_follows_simotters_path_better_than_alos),
    ((REMUS_PATH,), _remus100_completes_the_3d_lawn_mower),
    ((DP_OSV,), _osv_holds_station_through_the_tunnel_s_failure),
)
