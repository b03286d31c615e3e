"""Identification of a vessel's parameters from logged motion.

Identification: mass properties and hydrodynamic coefficients from logged motion, with
physical consistency, smoothing and excitation signals.
"""
