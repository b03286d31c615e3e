"""Identification of mass properties (and hydrodynamic coefficients) from logged motion.

The model is linear in its parameters, ``tau = Y(nu, nu_dot, eta) theta``
(:mod:`rbk_sym.rigid.regressor`), so the log gives a stacked least-squares problem. The steps:

1. ``nu_dot``: the logged one, or a Savitzky-Golay fit (local quartic over ``2k + 1`` samples,
   ``k = 5`` by default; ``nu`` is smoothed by the same fit and ``k`` samples are dropped at
   each end).
2. Rows are weighted per DOF by ``1 / (residual RMS)`` of a first unweighted fit (N and N m
   are not comparable); columns are equilibrated (unit norm).
3. Excitation: the noise of each ``nu`` channel is estimated from the residual of the smoothing
   fit; channels whose RMS is below 10 times their noise (or 1e-8 times the largest channel's)
   are treated as not excited and left out (set to zero), and the
   regressor built from the rest is analysed by SVD. A parameter is *unexcited* when more
   than 1 % of it lies in the directions whose singular value is below ``1e-6`` of the largest.
   ``condition_number`` is that regressor's (equilibrated; ~1e16 when rank deficient).
4. Estimate: the weighted least-squares fit in the excited directions, with the weak
   directions held at a target (the prior's values or, without a prior, the consistent
   projection of the minimum-norm fit), when that is physically consistent; else the
   constrained fit over a parametrization that is consistent by construction
   (:mod:`rbk_sym.identify.physical`, solved with CasADi and IPOPT) with a small penalty that
   pulls the unexcited parameters to the target. Damping coefficients (linear diagonal,
   quadratic) and added-mass diagonal entries are kept >= 0.
5. Standard errors from the weighted fit, ``s^2 (A^T A)^+`` over the excited directions with
   ``s^2`` the weighted residual variance (so, given the held values); ``None`` for unexcited
   parameters. They do not include the bias that noise on ``nu`` causes (errors in variables,
   growing as the noise squared).

``model="rigid"`` fits the ten inertial parameters; the prior's hydrodynamic and restoring
terms (if a prior is given) are subtracted from ``tau`` first. ``model="full"`` fits those
terms too, with the prior's structure (default: diagonal added mass, diagonal linear and
quadratic damping, no restoring). ``nu`` is taken relative to the water (no current).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any, TextIO

import casadi as ca
import numpy as np

from rbk_sym.backend.compiled import bind
from rbk_sym.errors import NumericalError
from rbk_sym.identify.lsq import CHUNK, Factors, WeightedSystem, accumulate, chunked
from rbk_sym.identify.physical import is_consistent, phi_from_pi, pi_from_phi, project
from rbk_sym.identify.preflight import check_log, structures
from rbk_sym.identify.smoothing_bias import SG_ORDER, default_half_width, prepare, smoothing_bias
from rbk_sym.io.logs import LogData
from rbk_sym.marine.craft import MarineCraft
from rbk_sym.marine.regressor import Structure, craft_from_theta, regressor_full, theta_from_craft
from rbk_sym.names import NU_NAMES, TAU_NAMES
from rbk_sym.rigid.regressor import pi_from_body

__all__ = ["Estimate", "identify"]

SNR_MIN = 10.0
ZERO_REL = 1e-8  # a channel this far below the largest is numerically zero
SV_REL = 1e-6
NULL_SHARE = 0.01


@dataclass(kw_only=True, frozen=True)
class Estimate:
    """The result of :func:`identify`; ``theta`` in the order of ``names``."""

    structure: Structure
    names: tuple[str, ...]
    theta: np.ndarray
    std_errors: list[float | None]
    condition_number: float
    residual_rms: np.ndarray
    unexcited: tuple[str, ...]
    craft: MarineCraft
    constraint: str
    least_squares_consistent: bool
    n_samples: int
    derivative: str
    #: Per nu channel: the RMS of its noise, from the smoothing residual (m/s, rad/s)
    nu_noise: tuple[float, ...] = (0.0,) * 6
    #: The Savitzky-Golay half-width used (given, or chosen from the log; 0: logged nu_dot)
    half_width: int = 0
    #: Per DOF: the inertia's relative bias from smoothing the motion (0 with a logged nu_dot;
    #: :func:`~rbk_sym.identify.smoothing_bias.smoothing_bias`)
    smoothing_bias: tuple[float, ...] = (0.0,) * 6

    def to_json(self) -> dict[str, Any]:
        """The estimate as plain JSON types (what ``identify --json`` prints)."""
        b = self.craft.body
        out: dict[str, Any] = {
            "mass": float(b.m),
            "r_bg": [float(x) + 0.0 for x in b.r_bg],
            "inertia_cg": (np.asarray(b.I_g, dtype=float) + 0.0).tolist(),
            "std_errors": dict(zip(self.names, self.std_errors, strict=True)),
            "condition_number": float(self.condition_number),
            "residual_rms": dict(
                zip(TAU_NAMES, (float(x) for x in self.residual_rms), strict=True)
            ),
            "unexcited": list(self.unexcited),
            "parameters": dict(zip(self.names, (float(x) for x in self.theta), strict=True)),
            "constraint": self.constraint,
            "least_squares_consistent": self.least_squares_consistent,
            "samples": self.n_samples,
            "derivative": self.derivative,
            "half_width": self.half_width,
            "smoothing_bias": max(self.smoothing_bias),
            "smoothing_bias_per_dof": dict(zip(NU_NAMES, self.smoothing_bias, strict=True)),
        }
        return out


class _Regressor:
    """``Y_full`` of a structure at up to ``CHUNK`` samples per call, into fixed buffers.

    Compiled once (CasADi's own evaluation when there is no C compiler).
    """

    def __init__(self, st: Structure) -> None:
        nu, nud, eta = ca.SX.sym("nu", 6), ca.SX.sym("nu_dot", 6), ca.SX.sym("eta", 6)
        Y = ca.densify(regressor_full(st, nu, nud, eta if st.needs_eta else None))
        f = ca.Function("Y", [nu, nud, eta], [Y]).map(CHUNK)
        self.n_params = st.n_params
        self.ins = [np.zeros(6 * CHUNK) for _ in range(3)]
        self.out = np.zeros(6 * CHUNK * st.n_params)
        self._eval = bind(f, self.ins, [self.out])

    def __call__(self, nu: np.ndarray, nud: np.ndarray, eta: np.ndarray) -> np.ndarray:
        """``Y_full`` at each of at most ``CHUNK`` samples: ``(k, 6, n_params)``."""
        k = len(nu)
        for buf, x in zip(self.ins, (nu, nud, eta), strict=True):
            buf[: 6 * k] = x.ravel()  # sample after sample: CasADi's column-major 6 x CHUNK
            buf[6 * k :] = 0.0
        self._eval()
        Y = self.out.reshape(6, CHUNK * self.n_params, order="F")[:, : k * self.n_params]
        return Y.reshape(6, k, self.n_params).transpose(1, 0, 2)  # column s * n_params + j


@functools.cache
def _regressor(st: Structure) -> _Regressor:
    return _Regressor(st)


def _block(st: Structure, nu: np.ndarray, nud: np.ndarray, eta: np.ndarray) -> np.ndarray:
    """``Y_full`` at each sample: ``(k, 6, n_params)`` (``k`` at most ``CHUNK``)."""
    return _regressor(st)(nu, nud, eta)


def _bounds(st: Structure) -> tuple[np.ndarray, np.ndarray]:
    lb, ub = np.full(st.n_params, -np.inf), np.full(st.n_params, np.inf)
    k = 10
    for ij in st.added_mass_entries():
        if ij[0] == ij[1]:
            lb[k] = 0.0
        k += 1
    for ij in st.damping_entries():
        if ij[0] == ij[1]:
            lb[k] = 0.0
        k += 1
    if st.quadratic_damping:
        lb[k : k + 6] = 0.0
    return lb, ub


def _dof_weights(F: Factors, tau: np.ndarray) -> np.ndarray:
    """Weights per DOF (N and N m are not comparable) from a first unweighted fit."""
    x0, _, _ = _lsq(F.weighted(np.ones(6)))
    rms0 = F.residual_rms(x0)
    scale = np.sqrt(np.mean(tau**2, axis=0))
    scale = np.where(scale > 0, scale, max(float(scale.max()), 1e-300))
    rms0 = np.maximum(rms0, 1e-6 * scale)  # an exact fit of a DOF must not swamp the others
    return 1.0 / rms0


def identify(
    log: LogData,
    model: str = "rigid",
    prior: MarineCraft | None = None,
    *,
    constraint: str | None = None,
    half_width: int | None = None,
    progress: TextIO | None = None,
) -> Estimate:
    """Estimate the parameters of ``model`` (``"rigid"`` or ``"full"``) from ``log``.

    ``constraint``: ``"triangle"`` (default) or ``"positive"`` (:mod:`rbk_sym.identify.physical`).
    ``half_width``: the Savitzky-Golay window (``2 K + 1`` samples); ``None`` chooses it from
    the log's own motion (:func:`~rbk_sym.identify.smoothing_bias.choose_half_width`).
    """
    check_log(log)  # before the window is chosen from it
    if half_width is None:
        half_width = default_half_width(log)
    st, known, constraint = structures(log, model, prior, constraint, half_width)
    nu, nud, eta, tau, noise = prepare(log, half_width)
    bias = (np.zeros(6) if log.nu_dot is not None
            else smoothing_bias(log.t, log.nu, noise, half_width, SG_ORDER))  # fmt: skip
    # channels below the noise floor carry only noise: leave them out of the regressor
    rms = np.sqrt(np.mean(nu**2, axis=0))
    quiet = rms <= SNR_MIN * np.maximum(noise, ZERO_REL * rms.max())
    nu, nud = np.where(quiet, 0.0, nu), np.where(quiet, 0.0, nud)
    if progress:
        print(f"identify: {len(nu)} samples, {st.n_params} parameters ({model})", file=progress)
    th_known = theta_from_craft(prior, known)[10:] if known and prior else None

    def block(rows: slice) -> tuple[np.ndarray, np.ndarray]:
        Y, y = _block(st, nu[rows], nud[rows], eta[rows]), tau[rows].copy()
        if known is not None and th_known is not None:  # the prior's terms, subtracted
            y -= _block(known, nu[rows], nud[rows], eta[rows])[:, :, 10:] @ th_known
        return Y, y

    F = accumulate(chunked(len(nu), block), st.n_params)
    if not np.any(F.column_norms()[:10]):
        raise ValueError(
            f"{log.source}: the log excites none of the inertial parameters (every nu channel "
            "is below its noise)"
        )
    theta, fit = _fit(st, F, _dof_weights(F, tau), constraint, prior, progress)
    try:
        craft = craft_from_theta(st, theta, prior, triangle=(constraint == "triangle"))
    except ValueError as e:  # the constrained fit stopped on the edge of consistency
        raise NumericalError(
            f"{log.source}: the fit ends at a body that is not physical ({e}): the log does not "
            "determine one (much noise on nu? a logged nu_dot or a wider half_width may help)"
        ) from None
    if known is not None and prior is not None:
        from dataclasses import replace

        craft = replace(prior, body=craft.body)
    names, unexcited_mask, std = st.names(), fit["unexcited"], fit["std"]
    return Estimate(
        structure=st,
        names=names,
        theta=theta,
        std_errors=[None if unexcited_mask[j] else float(std[j]) for j in range(st.n_params)],
        condition_number=fit["cond"],
        residual_rms=F.residual_rms(theta),
        unexcited=tuple(n for n, u in zip(names, unexcited_mask, strict=True) if u),
        craft=craft,
        constraint=constraint,
        least_squares_consistent=fit["ls_ok"],
        n_samples=len(nu),
        derivative="logged nu_dot"
        if log.nu_dot is not None
        else f"Savitzky-Golay, degree {SG_ORDER}, {2 * half_width + 1} samples",
        nu_noise=tuple(float(s) for s in noise),
        half_width=0 if log.nu_dot is not None else half_width,
        smoothing_bias=tuple(float(b) for b in bias),
    )


def _fit(
    st: Structure, F: Factors, w: np.ndarray, constraint: str,
    prior: MarineCraft | None, progress: TextIO | None,
) -> tuple[np.ndarray, dict[str, Any]]:  # fmt: skip
    """The weighted, physically consistent fit (steps 3 to 5 above).

    The weighted fit: least squares in the excited directions, the target in the others,
    and the constrained fit when that is not physically consistent (steps 3 to 5 above).
    """
    S = F.weighted(w)
    x_mn, (sv, Vt, c), keep = _lsq(S)
    dead = F.column_norms() == 0  # only sub-noise channels would move it
    share = (Vt[~keep] ** 2).sum(axis=0)
    unexcited_mask = dead | (share > NULL_SHARE)
    cond = float(sv[0] / max(sv[-1], np.finfo(float).eps * sv[0]))
    lb, ub = _bounds(st)
    target = _target(st, x_mn, lb, ub, constraint, prior)
    x_ls = target + _lsq(S, shift=target)[0] if (~keep).any() else x_mn
    dof = max(S.rows - int(keep.sum()), 1)
    s2 = S.residual_ss(x_ls) / dof
    cov_z = (Vt[keep].T / sv[keep] ** 2) @ Vt[keep]
    std = np.sqrt(np.maximum(np.diag(cov_z), 0.0) * s2) / c
    # a coefficient whose bound (>= 0) is active comes out a rounding or noise below it: put it
    # on the bound (an interior-point solve would leave it only near the bound)
    slack = 3 * std + 1e-12 * float(np.abs(x_ls).max())
    x_ls = np.where((x_ls < lb) & (x_ls >= lb - slack), lb, x_ls)
    ls_ok = is_consistent(x_ls[:10], constraint) and bool(np.all(x_ls >= lb))
    if progress:
        print(
            f"identify: condition number {cond:.3g}, {int(unexcited_mask.sum())} unexcited, "
            f"least squares {'consistent' if ls_ok else 'not consistent'}",
            file=progress,
        )
    theta = (
        x_ls if ls_ok else _constrained(st, S, c, x_ls, target, lb, ub, constraint, unexcited_mask)
    )
    return theta, {"unexcited": unexcited_mask, "std": std, "cond": cond, "ls_ok": ls_ok}


def _lsq(
    S: WeightedSystem, shift: np.ndarray | None = None
) -> tuple[np.ndarray, tuple[np.ndarray, np.ndarray, np.ndarray], np.ndarray]:
    """Minimum-norm least squares in equilibrated columns, directions below ``SV_REL`` dropped.

    Solves ``A_w x = y_w`` (or ``A_w x = y_w - A_w shift``) from the factor ``S``; returns
    ``x``, the SVD ``(sv, Vt, c)`` of ``A_w / c`` and the mask of the kept directions.
    """
    c = S.column_norms()
    c[c == 0] = 1.0
    rhs = S.r_y if shift is None else S.r_y - S.R_A @ shift
    U, sv, Vt = np.linalg.svd(S.R_A / c)
    keep = sv > SV_REL * sv[0]
    z = Vt[keep].T @ ((U[:, keep].T @ rhs) / sv[keep])
    return z / c, (sv, Vt, c), keep


def _natural_scale(st: Structure, m0: float, L0: float, target: np.ndarray) -> np.ndarray:
    """kg, kg m, kg m^2 for ``pi``; the prior's magnitudes for the hydrodynamic entries."""
    sc = np.r_[m0, np.full(3, m0 * L0), np.full(6, m0 * L0**2), np.abs(target[10:])]
    hyd = sc[10:]
    if hyd.size:
        sc[10:] = np.maximum(hyd, 1e-3 * max(float(hyd.max()), 1e-12))
    return sc


def _target(
    st: Structure,
    x_mn: np.ndarray,
    lb: np.ndarray,
    ub: np.ndarray,
    constraint: str,
    prior: MarineCraft | None,
) -> np.ndarray:
    """Target values of the parameters the data do not excite.

    Values for the directions the data do not determine: the prior's, else the consistent
    projection of the minimum-norm fit.
    """
    target = np.clip(x_mn, lb, ub)
    target[:10] = project(x_mn[:10], constraint)
    if prior is not None:
        b = prior.body
        target[:10] = np.asarray(pi_from_body(b.m, b.r_bg, b.I_g), dtype=float)
        try:
            target[10:] = theta_from_craft(prior, st)[10:]
        except ValueError:  # the prior's hydrodynamic terms have another structure
            pass
    return target


def _constrained(
    st: Structure,
    S: WeightedSystem,
    c: np.ndarray,
    x_ls: np.ndarray,
    target: np.ndarray,
    lb: np.ndarray,
    ub: np.ndarray,
    constraint: str,
    unexcited: np.ndarray,
) -> np.ndarray:
    """Minimize ``|A_w theta - y_w|^2`` over consistent ``theta``; unexcited ones to target."""
    m0 = float(target[0])
    L0 = float(np.sqrt(max(target[4] + target[5] + target[6], 1e-300) / (2 * m0)))
    phi, hyd = ca.SX.sym("phi", 10), ca.SX.sym("h", st.n_hydro)
    theta = ca.vertcat(pi_from_phi(phi, constraint, m0, L0), hyd)
    z = theta * ca.DM(c)
    G, g, y2 = S.gram()
    G, g, y2 = G / np.outer(c, c), g / c, max(y2, 1e-300)  # in the equilibrated columns
    f = (ca.dot(z, ca.mtimes(ca.DM(G), z)) - 2 * ca.dot(ca.DM(g), z) + y2) / y2
    sc = _natural_scale(st, m0, L0, target)
    dz = (theta - ca.DM(target)) / ca.DM(sc)
    f = f + 1e-6 * ca.sumsqr(dz * ca.DM(unexcited.astype(float)))
    x = ca.vertcat(phi, hyd)
    opts: dict[str, Any] = {
        "ipopt.print_level": 0,
        "print_time": False,
        "ipopt.sb": "yes",
        "ipopt.tol": 1e-14,
        "ipopt.max_iter": 1000,
        "show_eval_warnings": False,
    }
    solver = ca.nlpsol("fit", "ipopt", {"x": x, "f": f}, opts)
    start_pi = project(x_ls[:10], constraint, floor=1e-6)
    h0 = np.clip(np.where(unexcited[10:], target[10:], x_ls[10:]), lb[10:], ub[10:])
    x0 = np.r_[phi_from_pi(start_pi, constraint, m0, L0), h0]
    # keep the factor's diagonal above 1e-3 (scaled): the estimate stays strictly inside the set
    lphi = np.full(10, -np.inf)
    lphi[slice(0, 4) if constraint == "triangle" else slice(4, 7)] = np.log(1e-3)
    x0[:10] = np.maximum(x0[:10], lphi + 1e-9)
    sol = solver(x0=x0, lbx=np.r_[lphi, lb[10:]], ubx=np.r_[np.full(10, np.inf), ub[10:]])
    out = np.array(ca.Function("th", [x], [theta])(np.array(sol["x"]).ravel())).ravel()
    if not np.all(np.isfinite(out)):
        status = solver.stats().get("return_status", "?")
        raise NumericalError(f"the physically consistent fit failed (IPOPT: {status})")
    return out
