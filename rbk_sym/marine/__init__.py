"""The marine craft around the rigid body (Fossen 2021, Chapters 2, 4, 6 and 10).

The marine craft around the rigid body: kinematics, added mass, damping, restoring forces,
current, the state-space model, simulation and the regressor's hydrodynamic extension.

Builds on :mod:`rbk_sym.rigid`.
"""
