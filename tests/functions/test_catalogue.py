"""The catalogue: every target exports exactly its selection, and the README shows the catalogue.

One name is one quantity in every target: each target module selects entries of
:mod:`rbk_sym.functions`, none keeps a list of its own.
"""

from __future__ import annotations

from support import readme_section

from rbk_sym.functions import QUANTITIES, TARGETS, markdown_table


def test_every_entry_has_a_target_and_a_unique_name() -> None:
    names = [q.name for q in QUANTITIES]
    assert len(names) == len(set(names))
    assert all(q.targets and q.targets <= set(TARGETS) for q in QUANTITIES)


def test_the_readme_table_is_the_catalogue() -> None:
    assert readme_section("catalogue") == markdown_table(), (
        "README.md's catalogue table is stale: replace it with the output of "
        "python -c 'from rbk_sym.functions import markdown_table; print(markdown_table())'"
    )
