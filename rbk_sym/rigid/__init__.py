"""Chapter 3, rigid-body kinetics about the CO: S, H, inertia, M_RB, every C_RB, the body.

Imports only the backend layer (:mod:`rbk_sym.backend`, :mod:`rbk_sym.names`,
:mod:`rbk_sym.validation`).
"""
