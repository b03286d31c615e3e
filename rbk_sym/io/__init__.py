"""Files in and out, written atomically.

Files in and out: vessel files (read, validate, write), logs, trajectories, plots, atomic
writes, the preamble and templates of generated files.
"""
