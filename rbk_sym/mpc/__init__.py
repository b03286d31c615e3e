"""Model predictive control of the marine craft.

Model predictive control: the problem description (:mod:`~rbk_sym.mpc.ocp`), its solvers,
the RTI QP, the HPIPM binding, linear MPC, exports and the closed-loop benchmark.
"""
