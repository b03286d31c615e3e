"""The figures (PNG, matplotlib an optional dependency), above the domains they draw.

- :mod:`.common`: matplotlib loaded on first use, PNGs written atomically;
- :mod:`.trajectory`: ``rbk-sym simulate --plot``;
- :mod:`.closed_loop`: ``rbk-sym nmpc --plot``;
- :mod:`.identify`: ``rbk-sym identify --log --plot`` (the held-out validation);
- :mod:`.sea`: the row of the sea shared by the first two.
"""
