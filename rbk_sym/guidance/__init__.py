"""Guidance: MSS's line-of-sight laws under MSS's names, and paths to follow."""
