"""The one hydro validator under random input (Hypothesis): any .npz of rbk-sym's layout with
arbitrary shapes and values either loads as data that hold every rule, or is refused with a
``ValueError`` naming the file; never another exception, never NaN data."""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from rbk_sym.io.hydro import FORMAT, load_hydro

values = st.sampled_from([0.0, -1.0, 0.5, 1.0, 2.0, np.nan, np.inf, 1e300, -1e-3, 7.0])
shapes = st.tuples(st.integers(0, 3), st.integers(0, 4), st.integers(0, 3))


@settings(max_examples=60, deadline=None)
@given(n_w=st.integers(0, 4), n_h=st.integers(0, 4), n_s=st.integers(0, 2), w=st.lists(values, max_size=4),
       h=st.lists(values, max_size=4), amp=values, ph=values, amp_shape=shapes, g=values)  # fmt: skip
def test_any_npz_loads_valid_or_is_refused_in_one_line(n_w: int, n_h: int, n_s: int, w: list[float], h: list[float],
                                                       amp: float, ph: float, amp_shape: tuple[int, int, int], g: float) -> None:  # fmt: skip
    meta = {"name": "x", "source": "", "main": {"g": g, "Lpp": 50.0}}
    d = {"format": np.array(FORMAT), "meta": np.array(json.dumps(meta)),
         "headings": np.array(h[:n_h]), "velocities": np.zeros(n_s),
         "forceRAO_w": np.array(w[:n_w]), "forceRAO_amp": np.full((6, *amp_shape), amp),
         "forceRAO_phase": np.full((6, *amp_shape), ph)}  # fmt: skip
    with tempfile.TemporaryDirectory() as tmp:
        p = Path(tmp) / "x.npz"
        np.savez(p, **d)
        try:
            data = load_hydro(p)
        except ValueError as e:
            assert str(p) in str(e) and "\n" not in str(e)
            return
    r = data.forceRAO
    assert np.all(np.isfinite(r.amp)) and np.all(np.isfinite(r.w)) and np.all(np.diff(r.w) > 0)
    assert np.all(r.w > 0) and np.all(np.diff(data.headings) > 0) and 9.7 <= data.g <= 9.9
    assert r.amp.shape[1:3] == (r.w.size, data.headings.size)
