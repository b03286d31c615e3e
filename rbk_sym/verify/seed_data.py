"""The chapter's MATLAB outputs, transcribed once from the seed (Fossen 2021, Chapter 3).

Used by the ``seed_example`` check of ``rbk-sym verify`` and by the tests. Rows are
``[X, Y, Z, K, M, N]``, columns ``[u, v, w, p, q, r]``.
"""

from __future__ import annotations

import numpy as np

from rbk_sym.names import CHAPTER_NU, CHAPTER_U

SEED_VESSEL = {"mass": 1000.0, "r_bg": [10.0, 0.0, 1.0], "radii_of_gyration": [10.0, 20.0, 5.0]}
SEED_U = CHAPTER_U
# Chapter 3, "Matlab:" listings (Fossen 2021): r_g = [10 0 1]', R44 = 10, R55 = 20, R66 = 5,
# m = 1000, nu = [8 0.5 0.1 0.2 -0.3 0.2]', U = 1.
SEED_NU = np.array(CHAPTER_NU)
SEED_MRB = np.array(
    [
        [1000, 0, 0, 0, 1000, 0],
        [0, 1000, 0, -1000, 0, 10000],
        [0, 0, 1000, 0, -10000, 0],
        [0, -1000, 0, 101000, 0, -10000],
        [1000, 0, -10000, 0, 501000, 0],
        [0, 10000, 0, -10000, 0, 125000],
    ],
    dtype=float,
)
SEED_CRB_RBODY = np.array(
    [
        [0, -200, -300, 200, 3000, -2000],
        [200, 0, -200, 0, 2200, 0],
        [300, 200, 0, -200, 300, 2000],
        [-200, 0, 200, 0, 2800, 120000],
        [-3000, -2200, -300, -2800, 0, -2000],
        [2000, 0, -2000, -120000, 2000, 0],
    ],
    dtype=float,
)
SEED_CRB_M2C = np.array(
    [
        [0, 0, 0, 0, 3100, -2300],
        [0, 0, 0, -3100, 0, 7700],
        [0, 0, 0, 2300, -7700, 0],
        [0, 3100, -2300, 0, 28000, 143300],
        [-3100, 0, 7700, -28000, 0, 17700],
        [2300, -7700, 0, -143300, -17700, 0],
    ],
    dtype=float,
)
SEED_CRB_LIN = np.zeros((6, 6))
SEED_CRB_LIN[1, 5], SEED_CRB_LIN[2, 4] = 1000, -1000
SEED_CRB_LIN[3, 5], SEED_CRB_LIN[4, 4], SEED_CRB_LIN[5, 5] = -1000, 10000, 10000
