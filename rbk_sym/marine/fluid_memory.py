"""Fluid memory: Cummins' radiation force as a state-space model (Fossen 2021, ch. 5).

At zero speed, the radiation force of the frequency-dependent added mass ``A(w)`` and damping
``B(w)`` is (Cummins 1962; Fossen 2021, eqs. 5.56-5.60)

    tau_rad = -A_inf nu_dot - mu,     mu = int_0^t K(t - tau) nu(tau) d tau,

with ``K(jw) = B(w) + jw (A(w) - A_inf)`` the retardation function's transform. Each coupling
``K_ij(s) = P_ij(s) / Q_ij(s)`` (strictly proper, ``P_ij(0) = 0``) is realised as MSS's
``vessel2ss`` does (``tf2ss``: controllable canonical form), so that

    x_ij' = Ar_ij x_ij + Br_ij nu_j,     mu_i = sum_j Cr_ij x_ij + Dr_ij nu_j    (Dr_ij = 0).

:class:`FluidMemory` holds the couplings with MSS's ``vesselABC`` (``Ar``, ``Br``, ``Cr``,
``Dr``, ``MA`` = A_inf, ``MRB``, ``G``); :meth:`FluidMemory.state_space` stacks them into one
``(Ar, Br, Cr)`` from ``nu`` (m/s, rad/s; {b}; u, v, w, p, q, r) to ``mu`` (N, N m; X, Y, Z, K,
M, N). The fit from ``A(w)``, ``B(w)`` is :mod:`rbk_sym.marine.fluid_memory_fit`.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

__all__ = ["MEMORY_STATE_PREFIX", "PASSIVITY_TOLERANCE", "Coupling", "FluidMemory",
           "min_real_part", "radiation", "refuse_memory", "tf2ss", "zero_frequency"]  # fmt: skip

#: The names of a memory's states start so (``z_K33_1``: K_33's first), and no other state's
MEMORY_STATE_PREFIX = "z_K"

#: ``Re K(jw) >= -this times max |K(jw)|`` is passive (the rounding of the exact test)
PASSIVITY_TOLERANCE = 1e-9


def tf2ss(num: np.ndarray, den: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """MATLAB's ``tf2ss`` for a strictly proper SISO ``num / den``: ``(A, B, C)``.

    ``den`` monic of degree n, ``num`` of degree below n (highest power first); controllable
    canonical form: ``A``'s first row ``-den[1:]``, ones below the diagonal, ``B = e_1``.
    """
    den = np.asarray(den, float)
    num = np.asarray(num, float)
    n = den.size - 1
    a = np.zeros((n, n))
    a[0, :] = -den[1:] / den[0]
    a[1:, :-1] = np.eye(n - 1)
    b = np.zeros((n, 1))
    b[0, 0] = 1.0
    c = np.zeros((1, n))
    c[0, n - num.size :] = num / den[0]
    return a, b, c


def min_real_part(num: np.ndarray, den: np.ndarray) -> tuple[float, float]:
    """``(Re K(jw), w)`` at the ``w >= 0`` where ``Re K(jw) |Q(jw)|^2`` is least, exactly.

    ``Re K(jw) |Q(jw)|^2 = R(w^2)``, ``R`` the even part of ``P(s) Q(-s)`` with ``s^2 = -x``:
    a polynomial in ``x = w^2``, least on ``x >= 0`` at 0, at a real root of ``R'`` or, if its
    leading coefficient is negative, at infinity (then ``w`` is returned beyond every root).
    ``Re K >= 0`` for all ``w`` (passivity) if and only if the value returned is ``>= 0``.
    """
    num, den = np.asarray(num, float), np.asarray(den, float)
    sign = (-1.0) ** np.arange(den.size - 1, -1, -1)
    qm = den * sign  # Q(-s)
    pm = num * (-1.0) ** np.arange(num.size - 1, -1, -1)
    e = 0.5 * (np.polyadd(np.polymul(num, qm), np.polymul(pm, den)))[::-1]  # ascending in s
    r = e[0::2] * (-1.0) ** np.arange(e[0::2].size)  # ascending in x = w^2
    rx = np.trim_zeros(r[::-1], "f") if np.any(r) else np.zeros(1)
    xs = [0.0]
    if rx.size > 2:
        roots = np.roots(np.polyder(rx))
        xs += [float(z.real) for z in roots if abs(z.imag) <= 1e-9 * abs(z) and z.real > 0]
    if rx.size > 1 and rx[0] < 0:
        xs.append(4.0 * max([*xs, float(np.abs(np.roots(rx)).max())]) + 1.0)
    vals = [float(np.polyval(rx, x)) for x in xs]
    k = int(np.argmin(vals))
    w = float(np.sqrt(xs[k]))
    return float((np.polyval(num, 1j * w) / np.polyval(den, 1j * w)).real), w


@dataclass(frozen=True)
class Coupling:
    """One retardation function ``K_ij(s) = num(s) / den(s)`` and how well it fits the data.

    ``num``, ``den``: coefficients, highest power first, ``den`` monic of the model's order,
    ``num`` of lower degree with ``num(0) = 0``. ``r2_A``, ``r2_B``: the coefficient of
    determination of ``A_ij(w)`` and ``B_ij(w)`` at the data's frequencies (nan if imported).
    """

    num: np.ndarray
    den: np.ndarray
    r2_A: float = float("nan")
    r2_B: float = float("nan")
    #: ``(Ar, Br, Cr)`` as read from a file (MSS's ``*ABC.mat``); else ``tf2ss(num, den)``
    realization: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None

    @property
    def order(self) -> int:
        """The model's order (the number of its states)."""
        return int(self.den.size - 1)

    def K(self, w: np.ndarray) -> np.ndarray:
        """``K_ij(jw)`` at ``w`` (rad/s)."""
        s = 1j * np.asarray(w, float)
        return np.polyval(self.num, s) / np.polyval(self.den, s)

    def stable(self) -> bool:
        """Every pole in the open left half-plane."""
        return bool(np.all(np.roots(self.den).real < 0))

    def passive(self) -> bool:
        """``Re K(jw) >= 0`` for every ``w`` (exactly, to :data:`PASSIVITY_TOLERANCE`)."""
        poles = np.abs(np.roots(self.den))
        w = np.geomspace(poles.min() * 1e-3, poles.max() * 1e3, 2000)
        peak = float(np.abs(self.K(w)).max())
        return min_real_part(self.num, self.den)[0] >= -PASSIVITY_TOLERANCE * peak

    def state_space(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(Ar, Br, Cr)`` as read, or as MATLAB's ``tf2ss`` (``Dr = 0``)."""
        return self.realization or tf2ss(self.num, self.den)


@dataclass(frozen=True, kw_only=True)
class FluidMemory:
    """MSS's ``vesselABC``: the couplings ``(i, j)`` (0-based) and the matrices (6 x 6, SI).

    ``MA``: the infinite-frequency added mass A_inf; ``MRB``: the rigid-body mass matrix about
    the data's origin; ``G``: the restoring matrix. Couplings absent are zero.
    """

    couplings: dict[tuple[int, int], Coupling]
    MA: np.ndarray
    MRB: np.ndarray
    G: np.ndarray
    name: str = ""
    source: str = ""
    r_g: np.ndarray = field(default_factory=lambda: np.zeros(3))

    def K(self, w: np.ndarray) -> np.ndarray:
        """``K(jw)`` ``[6, 6, len(w)]``."""
        w = np.atleast_1d(np.asarray(w, float))
        out = np.zeros((6, 6, w.size), complex)
        for (i, j), c in self.couplings.items():
            out[i, j] = c.K(w)
        return out

    def restricted(self, dofs: tuple[int, ...]) -> FluidMemory:
        """The couplings among ``dofs`` (0-based) only: a reduced DOF model's memory."""
        kept = {ij: c for ij, c in self.couplings.items() if ij[0] in dofs and ij[1] in dofs}
        return FluidMemory(couplings=kept, MA=self.MA, MRB=self.MRB, G=self.G, name=self.name,
                           source=self.source, r_g=self.r_g)  # fmt: skip

    def state_names(self) -> tuple[str, ...]:
        """The states' names in :meth:`state_space`'s order: ``z_K33_1`` is K_33's first."""
        pairs = sorted(self.couplings.items())
        return tuple(f"{MEMORY_STATE_PREFIX}{i + 1}{j + 1}_{k + 1}"
                     for (i, j), c in pairs for k in range(c.order))  # fmt: skip

    @property
    def n_states(self) -> int:
        """The fluid memory's states: the sum of the couplings' orders."""
        return sum(c.order for c in self.couplings.values())

    def state_space(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(Ar, Br, Cr)``: ``x' = Ar x + Br nu``, ``mu = Cr x``, couplings in (i, j) order."""
        n = self.n_states
        a, b, c = np.zeros((n, n)), np.zeros((n, 6)), np.zeros((6, n))
        k = 0
        for (i, j), cp in sorted(self.couplings.items()):
            ai, bi, ci = cp.state_space()
            m = cp.order
            a[k : k + m, k : k + m], b[k : k + m, j], c[i, k : k + m] = ai, bi[:, 0], ci[0]
            k += m
        return a, b, c

    def steady_gain(self) -> np.ndarray:
        """``S`` (n x 6): the states ``z = S nu_r`` a constant ``nu_r`` holds (``z_dot = 0``).

        ``S = -Ar^-1 Br``; ``Ar`` is invertible, every coupling being stable.
        """
        ar, br, _ = self.state_space()
        return -np.linalg.solve(ar, br) if self.n_states else np.zeros((0, 6))

    def added_mass_at_rest(self) -> np.ndarray:
        """``A(0)`` of the model: ``A_inf + lim Im K(jw) / w = A_inf - Cr Ar^-2 Br`` (6 x 6, SI).

        The couplings ``(i, j)`` and ``(j, i)`` are fitted apart: the mean of the two is taken
        (the model's asymmetry is the fit's error, not physics).
        """
        a = np.array(self.MA, dtype=float)
        if self.n_states:
            ar, br, cr = self.state_space()
            a -= cr @ np.linalg.solve(ar, np.linalg.solve(ar, br))
        return 0.5 * (a + a.T)


def zero_frequency(craft: Any) -> Any:
    """``craft`` (a :class:`~rbk_sym.marine.craft.MarineCraft`) without its memory's states.

    ``M_A = A(0)`` of the memory (:meth:`FluidMemory.added_mass_at_rest`) and no radiation
    damping: the manoeuvring (low-frequency) model the memory tends to as ``w -> 0``, what a DP
    model without fluid memory takes. ``craft`` itself without a memory.
    """
    fm = craft.fluid_memory
    if fm is None:
        return craft
    return replace(craft, M_A=fm.added_mass_at_rest(), fluid_memory=None)


def radiation(b: Any, fm: FluidMemory, z: Any, nu_r: Any) -> tuple[Any, Any]:
    """``(mu, z_dot)`` of the memory's states ``z``: ``mu = Cr z``, ``z_dot = Ar z + Br nu_r``.

    In any backend ``b``; ``nu_r`` the motion relative to the water (6, {b}). The model's
    forces take ``-mu`` (Cummins' radiation force beyond ``-A_inf nu_dot``).
    """
    ar, br, cr = fm.state_space()
    return b.const(cr) @ z, b.const(ar) @ z + b.const(br) @ nu_r


def refuse_memory(fm: FluidMemory | None, what: str) -> None:
    """``ValueError`` (one line) if ``fm``: ``what`` takes ``eta`` and ``nu`` only.

    It would drop the memory's states silently.
    """
    if fm is not None:
        raise ValueError(f"{what}: not with a fluid memory yet ([added_mass] fluid_memory, "
                         f"{fm.n_states} more states); simulate runs it")  # fmt: skip
