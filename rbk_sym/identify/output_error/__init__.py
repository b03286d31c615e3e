"""``rbk-sym identify --log``: a craft's coefficients fitted to sea-trial logs (output error).

- :mod:`.identify`: the run (identifiability, the fit, adequacy, held-out validation);
- :mod:`.model`: the model with the chosen keys free, biases and current as nuisances;
- :mod:`.shooting`: the logs cut into multiple-shooting intervals;
- :mod:`.fit`: the Gauss-Newton fit and the estimates' covariance.
"""

from rbk_sym.identify.output_error.identify import OEResult, OESettings, identify_output_error

__all__ = ["OEResult", "OESettings", "identify_output_error"]
