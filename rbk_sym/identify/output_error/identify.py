"""``rbk-sym identify --log``: a craft's coefficients fitted to sea-trial logs (output error).

The model of the start vessel with the chosen keys free (:mod:`rbk_sym.identify.free_keys`),
its sensors' biases and a constant current as nuisance parameters, is fitted to every sample
of the logs by multiple shooting (:mod:`rbk_sym.identify.output_error.fit`), in two steps:

1. identifiability, before fitting: the Cramer-Rao standard deviation of each key (relative
   to its start value, absolute where that is 0; the data alone, every other unknown
   marginalized) of the start model run open loop through the logs' inputs
   (:func:`_identifiable`); a key above ``crlb_max`` is not excited by these logs: held at the
   start value (``unexcited = "fix"``) or refused, naming the manoeuvre that would excite it;
2. the fit of the excited keys and the nuisances, from nodes guessed by the sensors alone
   (:func:`rbk_sym.marine.sensor_kinds.guess_states`), with the prior ``w (value / start - 1)``
   (``w`` the user's).

Adequacy, after fitting: the residuals of each output, in its sensor's std, are tested for
whiteness (:mod:`rbk_sym.identify.whiteness`): correlated residuals say the model is not the
log's (too few DOFs, a force left out), and that ``std`` understates the error.

Validation on held-out data: a second log, or the last ``holdout`` of the last one, simulated
open loop by each model from the state the fitted model estimates on the part's first 10 s
(:func:`_held_out`); the errors of the sensors it has (antenna position, heading, depth, DVL
velocity) against the samples. A craft unstable on a straight course (MSS's Otter is) turns
away from any error in that state: hold out a part that starts in a manoeuvre.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any, Literal

import numpy as np

from rbk_sym.errors import NumericalError
from rbk_sym.identify.free_keys import free_keys, with_values
from rbk_sym.identify.output_error.fit import Fit, Problem, covariance, solve
from rbk_sym.identify.output_error.model import DOF_WORDS, OEModel, oe_model
from rbk_sym.identify.output_error.shooting import Intervals
from rbk_sym.identify.whiteness import variance_factor, whiteness
from rbk_sym.io.sensor_log import SensorLog
from rbk_sym.marine.sensor_kinds import guess_states
from rbk_sym.marine.sensors import Sensor
from rbk_sym.marine.vessel import Vessel
from rbk_sym.names import Dofs

__all__ = ["OEResult", "OESettings", "identify_output_error"]

#: The held-out part's first intervals, where each model's initial state is fitted
HELD_OUT_START = 10
#: The manoeuvre that excites each DOF (0-based u..r)
EXCITES = ("speed_steps", "turning", "zigzag --plane vertical", "turning in 6dof at speed",
           "zigzag --plane vertical", "zigzag")  # fmt: skip


@dataclass(frozen=True)
class OESettings:
    """Interval (s), prior weight, held-out fraction, what to do with unexcited keys."""

    interval: float = 1.0
    prior_weight: float = 1.0
    holdout: float = 0.3
    unexcited: Literal["fix", "refuse"] = "fix"
    crlb_max: float = 0.1


@dataclass(kw_only=True, frozen=True)
class OEResult:
    """The fitted values (file units), their std and correlation, and the checks."""

    estimates: dict[str, float]
    std: dict[str, float]
    correlation: list[list[float]]
    identifiable: dict[str, bool]
    crlb_relative_std: dict[str, float]
    validation: dict[str, Any]
    nuisance: dict[str, float]
    vessel: Vessel
    samples: int
    iterations: int
    held_out: dict[str, np.ndarray]
    #: The residuals' whiteness by output column (:func:`~rbk_sym.identify.whiteness.whiteness`)
    whiteness: dict[str, dict[str, Any]] = field(default_factory=dict)
    #: ``std`` scaled by the residuals' variance factor (equal to ``std`` for white residuals)
    std_inflated: dict[str, float] = field(default_factory=dict)

    @property
    def adequate(self) -> bool:
        """Whether every output's residuals are white.

        True: the model may be the log's, and ``std`` then holds. False: ``std`` understates
        the error (``std_inflated`` corrects for the residuals' correlation, not for a model
        error's bias).
        """
        return all(w["white"] for w in self.whiteness.values())

    def to_json(self) -> dict[str, Any]:
        """The JSON of ``identify --log --json``."""
        return {"estimates": self.estimates, "std": self.std, "std_inflated": self.std_inflated,
                "correlation": self.correlation, "identifiable": self.identifiable,
                "crlb_relative_std": self.crlb_relative_std, "adequate": self.adequate,
                "whiteness": self.whiteness, "validation": self.validation,
                "nuisance": self.nuisance, "samples": self.samples,
                "iterations": self.iterations}  # fmt: skip


@dataclass
class _Segment:
    log: SensorLog
    lo: int
    hi: int
    #: Its log's number: the logs' biases and currents are their own
    group: int = 0


def _layout(model: OEModel, groups: int) -> tuple[np.ndarray, np.ndarray]:
    """``(Q0, qidx of each group)``: the keys, then each log's nuisances."""
    nk, nn = len(model.keys), model.nq - len(model.keys)
    Q0 = np.r_[model.q0[:nk], np.tile(model.q0[nk:], groups)]
    rows = np.array([np.r_[np.arange(nk), nk + g * nn + np.arange(nn)] for g in range(groups)])
    return Q0, rows


def _problem(model: OEModel, segs: list[_Segment], K: int, dt: float, free: np.ndarray,
             Q0: np.ndarray, prior: np.ndarray) -> tuple[Problem, np.ndarray]:  # fmt: skip
    """The fit's problem over the segments, and the nodes' first guesses."""
    U, Ym, mask, links, firsts, s_init, qidx = [], [], [], [], [], [], []
    _, rows = _layout(model, 1 + max(sg.group for sg in segs))
    j = 0
    for seg in segs:
        n = (seg.hi - seg.lo) // K
        sl = slice(seg.lo, seg.lo + n * K)
        lg = seg.log
        U.append(lg.u[sl])
        Ym.append(np.column_stack([lg.samples[c][sl] for c in model.y_columns]))
        mask.append(np.column_stack([lg.present[c][sl] for c in model.y_columns]))
        s_init.append(guess_states(model.state_names, model.sensors, lg.t, lg.samples,
                                    lg.present, seg.lo + K * np.arange(n)))  # fmt: skip
        qidx.append(np.repeat(rows[seg.group][None], n, axis=0))
        firsts.append(j)
        links += [(j + i, j + i + 1) for i in range(n - 1)]
        j += n
    iv = Intervals(model, K, dt, np.vstack(U))
    ny = len(model.y_std)
    Ym_all = np.nan_to_num(np.vstack(Ym)).reshape(iv.n, K, ny)
    p = Problem(
        iv=iv,
        Ym=Ym_all,
        mask=np.vstack(mask).reshape(iv.n, K, ny),
        w=1.0 / model.y_std,
        angle=model.y_angle,
        links=np.array(links, dtype=int).reshape(-1, 2),
        firsts=np.array(firsts),
        free=free,
        q0=Q0,
        prior=prior,
        qidx=np.vstack(qidx),
    )
    return p, np.vstack(s_init)


def _errors(model: OEModel, Y: np.ndarray, Ym: np.ndarray, mask: np.ndarray) -> dict[str, float]:
    """The simulation's errors against the samples, by what the sensors measure."""
    out: dict[str, float] = {}
    cols = list(model.y_columns)
    for s in model.sensors:
        i = [cols.index(c) for c in s.columns]
        m = mask[..., i[0]]
        if not m.any():
            continue
        e = Y[..., i][m] - Ym[..., i][m]
        figure = s.spec.held_out
        if figure is None:
            continue
        if s.spec.angular:
            e = np.mod(e + math.pi, 2 * math.pi) - math.pi
        rms = float(math.sqrt(np.mean(np.sum(e**2, axis=1))))  # of the vector's length
        out[figure] = math.degrees(rms) if s.spec.angular else rms
    return out


def _identifiable(model: OEModel, p: Problem, s_init: np.ndarray, settings: OESettings,
                  ) -> tuple[np.ndarray, dict[str, float]]:  # fmt: skip
    """Each key's relative Cramer-Rao std on the logs' inputs at the start, and if excited.

    The start model is run open loop through each log's inputs from its first guessed node
    (the nodes joined); the bound is the KKT inverse's block there, without the prior.
    """
    nk = len(model.keys)
    s = s_init.copy()
    q = p.local(p.q0)
    firsts = set(p.firsts.tolist())
    for j in range(p.iv.n):  # one pass per log: each interval from the last one's end
        if j not in firsts:
            s[j] = p.iv.x_end[j - 1]
        p.iv.evaluate_one(j, s[j], q[j])
    cov = covariance(p, s, p.q0, s, with_prior=False)
    crlb = np.sqrt(np.maximum(np.diag(cov)[:nk], 0.0))
    rel = {k.key: float(c) for k, c in zip(model.keys, crlb, strict=True)}
    ok = np.array([math.isfinite(c) and c <= settings.crlb_max for c in crlb])
    bad = [k for k, good in zip(model.keys, ok, strict=True) if not good]
    if bad and settings.unexcited == "refuse":
        k = bad[0]
        dof = next((d for d in k.dofs), 5)
        raise ValueError(
            f"free: {k.key}: the logs do not excite it (Cramer-Rao std {rel[k.key]:.3g} of its "
            f"value, more than {settings.crlb_max:g}); log a {EXCITES[dof]} manoeuvre "
            f"({DOF_WORDS[dof]}), or let it be held at the start's value"
        )
    return ok, rel


def identify_output_error(
    vessel: Vessel, keys: list[str], logs: list[SensorLog], sensors: tuple[Sensor, ...],
    dofs: Dofs, settings: OESettings = OESettings(), validation: SensorLog | None = None,
    progress: Callable[[str], None] | None = None,
) -> OEResult:  # fmt: skip
    """Fit ``keys`` of ``vessel`` to ``logs`` (see the module's docstring)."""
    model = oe_model(vessel, free_keys(vessel, keys), sensors, dofs)
    dts = {round(float(np.median(np.diff(lg.t))), 9) for lg in logs}
    if len(dts) != 1:
        raise ValueError(
            f"log: the logs' time steps differ ({sorted(dts)} s); give logs of one rate"
        )
    dt = dts.pop()
    if validation is not None and round(float(np.median(np.diff(validation.t))), 9) != dt:
        raise ValueError(f"validate: its time step is not the logs' ({dt:g} s); give a held-out "
                         "log of their rate")  # fmt: skip
    shortest = min(float(lg.t[-1] - lg.t[0]) for lg in logs)
    if not dt <= settings.interval <= shortest / 2:
        raise ValueError(f"interval: must be from the logs' step {dt:g} s to half the shortest "
                         f"log, {shortest / 2:g} s (got {settings.interval:g})")  # fmt: skip
    K = max(1, round(settings.interval / dt))
    segs = [_Segment(lg, 0, len(lg.t)) for lg in logs]
    if validation is None:
        last = segs[-1]
        cut = K * int((1 - settings.holdout) * len(last.log.t) // K)
        if cut < K or len(last.log.t) - cut < K:
            raise ValueError(f"log: too short to hold out {settings.holdout:.0%} "
                             f"(intervals of {K} samples)")  # fmt: skip
        held = _Segment(last.log, cut, len(last.log.t))
        segs[-1] = _Segment(last.log, 0, cut)
    else:
        held = _Segment(validation, 0, len(validation.t))
    nk = len(model.keys)
    for i, sg in enumerate(segs):
        sg.group = i
    Q0, _ = _layout(model, len(segs))
    prior = np.r_[np.full(nk, settings.prior_weight), np.zeros(len(Q0) - nk)]
    free = np.r_[np.ones(nk, bool), np.ones(len(Q0) - nk, bool)]
    p, s_init = _problem(model, segs, K, dt, free, Q0, prior)
    say = progress or (lambda _m: None)
    say(f"identify: {p.iv.n} intervals of {K} samples, {len(Q0)} parameters; identifiability")
    ok, crlb = _identifiable(model, p, s_init, settings)
    say("identify: the fit of " + (", ".join(k.key for k, g in zip(model.keys, ok, strict=True)
                                             if g) or "no key"))  # fmt: skip
    p1 = replace(p, free=np.r_[ok, free[nk:]])
    fit = solve(p1, s_init, Q0, progress)
    return _result(model, vessel, p1, fit, ok, crlb, held, segs, K, dt)


def _check_physical(model: OEModel, values: dict[str, float]) -> None:
    """``NumericalError`` for a fitted value outside its vessel-file range (negative damping).

    The fit is the data's, not the user's file's: the message names the key and the likely
    cause, not the start vessel.
    """
    from rbk_sym.io.schema import SCHEMA

    for k in model.keys:
        sec = SCHEMA.get(str(k.path[0]))
        key = sec.key(str(k.path[1])) if sec and str(k.path[1]) in sec.allowed() else None
        v = values[k.key]
        if key is not None and key.range and not key.holds(v):
            start = "0, a term the start vessel leaves out" if k.value == 0 else f"{k.value:g}"
            raise NumericalError(
                f"identify: {k.key} fitted to {v:.6g}, outside its range {key.range} {key.unit} "
                f"(start {start}): the logs pull it past what is physical, so the model lacks "
                "what it absorbs or the manoeuvres do not fix it; hold it (leave it out of --free)"
            )


def _held_out(
    model: OEModel, held: _Segment, K: int, dt: float, q_fit: np.ndarray, own_log: bool
) -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray, int]:
    """Each model's simulated outputs on the held-out part, its samples, mask and first row.

    The fitted model (``q_fit``: the keys and the last log's nuisances) estimates the state
    on the part's first :data:`HELD_OUT_START` intervals (at most a third of them): with the
    last log's nuisances where the part is the end of that log, else with its own sensor
    biases (a log of its own) in the last log's current. Both models run open loop from that
    window's end, where the estimate has seen the whole window, to the part's end.
    """
    nk = len(model.keys)
    one = replace(held, group=0)
    n = (held.hi - held.lo) // K
    m = max(1, min(HELD_OUT_START, n // 3))
    free = np.zeros(model.nq, bool)
    if own_log:
        free[nk:-2] = True  # the biases; not the current
    first = replace(one, hi=held.lo + m * K)
    fp, f_init = _problem(model, [first], K, dt, free, q_fit, np.zeros(model.nq))
    f = solve(fp, f_init, q_fit, strict=False)
    fp.iv.evaluate(f.s, fp.local(f.q))
    x0 = fp.iv.x_end[-1].copy()
    rest = replace(one, lo=held.lo + m * K)
    hp, _ = _problem(model, [rest], K, dt, np.zeros(model.nq, bool), f.q, np.zeros(model.nq))
    start = np.r_[model.q0[:nk], f.q[nk:]]
    return ({"start": hp.iv.simulate(x0, start), "fitted": hp.iv.simulate(x0, f.q)},
            hp.Ym, hp.mask, rest.lo)  # fmt: skip


def _result(model: OEModel, vessel: Vessel, p1: Problem, fit: Fit, ok: np.ndarray,
            crlb: dict[str, float], held: _Segment, segs: list[_Segment], K: int,
            dt: float) -> OEResult:  # fmt: skip
    nk = len(model.keys)
    val: dict[str, Any] = {"samples": held.hi - held.lo}
    nn = model.nq - nk
    last = fit.q[nk + (len(segs) - 1) * nn : nk + len(segs) * nn]
    own = held.log is not segs[-1].log
    sims, Ym, mask, lo = _held_out(model, held, K, dt, np.r_[fit.q[:nk], last], own)
    val["simulated_from_s"] = float(held.log.t[lo] - held.log.t[held.lo])
    for name, Y in sims.items():
        val[name] = _errors(model, Y, Ym, mask)
    val["ratio"] = {k: v / val["start"][k] for k, v in val["fitted"].items()
                    if val["start"].get(k)}  # fmt: skip
    values = model.values(fit.q)
    fi = np.flatnonzero(p1.free[:nk])
    sd = np.zeros(nk)
    sd[fi] = np.sqrt(np.maximum(np.diag(fit.cov)[: len(fi)], 0.0)) * model.key_scale[fi]
    C = fit.cov[: len(fi), : len(fi)]
    d = np.sqrt(np.maximum(np.diag(C), 1e-300))
    corr = np.eye(nk)
    corr[np.ix_(fi, fi)] = C / np.outer(d, d)
    _check_physical(model, values)
    fitted = with_values(vessel, {k.path: values[k.key] for k in model.keys})
    nuisance = {(f"log{g + 1}." if len(segs) > 1 else "") + n: float(fit.q[nk + g * nn + i])
                for g in range(len(segs)) for i, n in enumerate(model.q_names[nk:])}  # fmt: skip
    held_arrays = {"t": held.log.t[lo : lo + sims["fitted"].shape[0] * K],
                   "measured": Ym.reshape(-1, Ym.shape[-1]),
                   "mask": mask.reshape(-1, mask.shape[-1]),
                   **{n: y.reshape(-1, y.shape[-1]) for n, y in sims.items()}}  # fmt: skip
    white = whiteness(fit.residuals, model.y_columns)
    inflate = math.sqrt(variance_factor(white))
    return OEResult(
        estimates=values,
        std={k.key: float(sd[i]) for i, k in enumerate(model.keys)},
        correlation=corr.tolist(),
        identifiable={k.key: bool(g) for k, g in zip(model.keys, ok, strict=True)},
        crlb_relative_std=crlb,
        validation=val,
        nuisance=nuisance,
        vessel=fitted,
        samples=int(sum((s.hi - s.lo) // K * K for s in segs)),
        iterations=fit.iterations,
        held_out=held_arrays,
        whiteness=white,
        std_inflated={k.key: float(sd[i] * inflate) for i, k in enumerate(model.keys)},
    )
