"""MSS's guidance laws (rbk_sym.guidance) against MSS run in GNU Octave at every step.

``tests/fixtures/mss/guidance.mat`` (``make_guidance_fixtures.sh``): each law in a closed loop of
its own for 400 s, through every waypoint switch, past the last waypoint (its leg continued) and
with headings across +-180 deg; here each law is replayed on the recorded positions, its state
carried, and every output equals MSS's to 1e-9 at every step (indices exactly).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
import scipy.io as sio

from rbk_sym import (
    ALOS3D,
    ALOSpsi,
    ALOSpsiHermite,
    ILOSpsi,
    LOSchi,
    LOSobserver,
    addIntermediateWaypoints,
    hermiteSpline,
)

F = sio.loadmat(Path(__file__).parents[1] / "fixtures" / "mss" / "guidance.mat", squeeze_me=True)
WPT = {"pos": {"x": F["wpt_x"], "y": F["wpt_y"]}}
WPT3 = {"pos": {"x": F["wpt_x"], "y": F["wpt_y"], "z": F["wpt_z"]}}
H, DH, RS = float(F["h"]), float(F["Delta_h"]), float(F["R_switch"])


def _replay(law: str, step: Any) -> np.ndarray:
    state, out = None, []
    for p in F[f"{law}_pos"]:
        *o, state = step(p, state)
        out.append(o)
    return np.array(out, dtype=float)


def _close(got: np.ndarray, want: np.ndarray) -> None:
    assert got.shape == want.shape
    assert np.abs(got - want).max() <= 1e-9 * max(1.0, np.abs(want).max())


def test_LOSchi() -> None:
    got = _replay("LOSchi", lambda p, s: LOSchi(p[0], p[1], DH, RS, WPT, state=s))
    _close(got, F["LOSchi_out"][:, :2])


def test_ILOSpsi() -> None:
    k = float(F["kappa"])
    got = _replay("ILOSpsi", lambda p, s: ILOSpsi(p[0], p[1], DH, k, H, RS, WPT, state=s))
    _close(got, F["ILOSpsi_out"][:, :2])


def test_ALOSpsi_and_its_waypoint_index() -> None:
    g = float(F["gamma_h"])
    got = _replay("ALOSpsi", lambda p, s: ALOSpsi(p[0], p[1], DH, g, H, RS, WPT, state=s))
    _close(got, F["ALOSpsi_out"])
    assert set(got[:, 3]) == {1, 2, 3, 4, 5}  # every switch, the last waypoint reached


def test_hermiteSpline_and_ALOSpsiHermite() -> None:
    dense = addIntermediateWaypoints(WPT, 2)
    np.testing.assert_array_equal(dense["pos"]["x"], F["dense_x"])
    np.testing.assert_array_equal(dense["pos"]["y"], F["dense_y"])
    w, xp, yp, dx, dy, pi_h, ppx, ppy, n_fwd, kap = hermiteSpline(dense, 1.5, H)
    assert n_fwd == F["N_forward"]
    for name, v in (("w_path", w), ("x_path", xp), ("y_path", yp), ("dx_path", dx),
                    ("dy_path", dy), ("pi_h", pi_h)):  # fmt: skip
        _close(v, F[name])
    finite = np.isfinite(F["kappa_path"])
    _close(kap[finite], F["kappa_path"][finite])
    g, idx = float(F["gamma_h"]), [1]

    def step(p: np.ndarray, s: Any) -> tuple[Any, ...]:
        a, idx[0], ye, s = ALOSpsiHermite(w, xp, yp, dx, dy, pi_h, p[0], p[1], H, DH, ppx, ppy,
                                          idx[0], n_fwd, g, state=s)  # fmt: skip
        return a, idx[0], ye, s

    _close(_replay("ALOSpsiHermite", step), F["ALOSpsiHermite_out"][:, :3])


def test_ALOS3D() -> None:
    dv, gv, M = float(F["Delta_v"]), float(F["gamma_v"]), float(F["M_theta"])
    g = float(F["gamma_h"])
    got = _replay("ALOS3D", lambda p, s: ALOS3D(p[0], p[1], p[2], DH, dv, g, gv, M, H, RS, WPT3,
                                                state=s))  # fmt: skip
    _close(got, F["ALOS3D_out"])


def test_LOSobserver() -> None:
    a = r = 0.0
    out = []
    for ref in F["LOSobserver_in"]:
        a, r = LOSobserver(a, r, float(ref), H, float(F["K_f"]))
        out.append((a, r))
    _close(np.array(out), F["LOSobserver_out"])


@pytest.mark.parametrize(
    ("wpt", "R", "says"),
    [({"pos": {"x": [0, 3], "y": [0, 4]}}, 6.0, "larger than R_switch"),
     ({"pos": {"x": [0, 30], "y": [0, 40]}}, -1.0, "R_switch must be larger than zero"),
     ({"pos": {"x": [0], "y": [0]}}, 1.0, "need the same number of waypoints, >= 2"),
     ({"pos": {"x": [0, float("nan")], "y": [0, 1]}}, 1.0, "must be finite"),
     ({"x": [0, 1]}, 1.0, "MSS's wpt")],
)  # fmt: skip
def test_mss_refusals(wpt: dict, R: float, says: str) -> None:  # type: ignore[type-arg]
    with pytest.raises(ValueError, match=says):
        LOSchi(0.0, 0.0, 10.0, R, wpt)
