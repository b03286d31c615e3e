"""C code generation from the symbolic model: routines, the C99 printer, file assembly, trees.

``rbk-sym generate`` is the entry point; only :mod:`rbk_sym.cli` imports this package.
"""
