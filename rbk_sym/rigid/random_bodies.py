"""Random physically valid rigid bodies, for tests and numeric verification.

A body is a cloud of point masses, so its inertia is symmetric positive definite, satisfies
the triangle inequality and has products of inertia, as a real body does.
"""

from __future__ import annotations

import numpy as np

from rbk_sym.rigid.body import RigidBody

__all__ = ["random_body", "random_nu"]


def random_body(rng: np.random.Generator, n_points: int = 8) -> RigidBody:
    """A validated :class:`RigidBody` with mass 1 kg ... 1e5 kg, size 0.5 m ... 50 m."""
    total = 10.0 ** rng.uniform(0.0, 5.0)
    size = 10.0 ** rng.uniform(-0.3, 1.7)
    w = rng.uniform(0.2, 1.0, n_points)
    w *= total / w.sum()
    x = rng.normal(size=(n_points, 3)) * size * rng.uniform(0.2, 1.0, 3)
    x -= (w[:, None] * x).sum(axis=0) / total  # about the CG
    I_g = sum(wi * (xi @ xi * np.eye(3) - np.outer(xi, xi)) for wi, xi in zip(w, x, strict=True))
    r_bg = rng.uniform(-1.0, 1.0, 3) * size
    return RigidBody.from_inertia(total, r_bg.tolist(), np.asarray(I_g).tolist())


def random_nu(rng: np.random.Generator, speed: float = 5.0) -> np.ndarray:
    """A velocity ``[u, v, w, p, q, r]``: m/s up to ``speed``, rad/s up to 1."""
    return np.concatenate([rng.uniform(-speed, speed, 3), rng.uniform(-1.0, 1.0, 3)])
