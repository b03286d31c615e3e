"""``rbk-sym nmpc --plot``'s figure (rbk_sym.plots.closed_loop): what each panel draws."""

from __future__ import annotations

from typing import Any

import pytest
from support import unsolved_loop

from rbk_sym.io.vessel import SHIPPED_VESSELS, load_vessel
from rbk_sym.plots import closed_loop
from rbk_sym.plots.closed_loop import _input_groups


def test_the_plot_draws_only_referenced_references(monkeypatch: pytest.MonkeyPatch) -> None:
    pytest.importorskip("matplotlib")
    seen: dict[str, Any] = {}
    monkeypatch.setattr(closed_loop, "finish", lambda fig, ax, title, path: seen.update(ax=ax))
    closed_loop.plot_closed_loop("unused.png", unsolved_loop("otter"), "t")
    ax = seen["ax"]
    dotted = lambda a: [ln for ln in a.get_lines() if ln.get_linestyle() == ":"]  # noqa: E731
    assert dotted(ax[0, 0]) == [] and dotted(ax[0, 1]) == []  # no position reference
    assert len(dotted(ax[0, 2])) == 1  # psi
    assert len(dotted(ax[1, 0])) == 3  # u, v, r (weighted)


def test_every_shipped_actuator_input_has_a_panel_in_the_plot() -> None:
    """Fins (deg) and shaft speeds (rev/s) too: REMUS 100's and the NPS AUV's inputs."""
    for name in SHIPPED_VESSELS:
        acts = load_vessel(name).actuators
        if acts is None:
            continue
        groups = _input_groups(acts.input_names)
        assert len(groups) <= 2, name  # the plot has two input panels
        assert sorted(i for _, _, idx in groups for i in idx) == list(range(len(acts.input_names)))
    units = [u for _, u, _ in _input_groups(load_vessel("remus100").actuators.input_names)]
    assert units == ["deg", "rev/s"]
