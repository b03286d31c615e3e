"""The catalogue: every target exports exactly its selection, and the site shows it
(tests/test_docs_site.py).

One name is one quantity in every target: each target module selects entries of
:mod:`rbk_sym.functions`, none keeps a list of its own.
"""

from __future__ import annotations

from rbk_sym.functions import QUANTITIES, TARGETS


def test_every_entry_has_a_target_and_a_unique_name() -> None:
    names = [q.name for q in QUANTITIES]
    assert len(names) == len(set(names))
    assert all(q.targets and q.targets <= set(TARGETS) for q in QUANTITIES)
