"""``rbk-sym mpc-c``: the RTI controller of an :class:`~rbk_sym.mpc.ocp.Ocp` as standalone C.

- :mod:`.controller`: the files of one controller and their build (the entry point);
- :mod:`.model`: the model, its Jacobians and the stage cost printed from CasADi's SX graphs;
- :mod:`.qp`: the QP back ends' files (HPIPM, or the Riccati interior-point solver);
- :mod:`.memory`: the RAM the controller takes on a target;
- :mod:`.target`: cross-builds for the microcontrollers and their QEMU runs;
- :mod:`.choices`: the closed sets of the command's options (QP, real type, target).
"""
