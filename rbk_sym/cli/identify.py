"""``rbk-sym identify``: estimate m, r_bg, I_g (and hydrodynamic coefficients) from logged motion.

Least squares on the regressor form M nu_dot + C(nu) nu (+ hydrodynamics) = Y theta, physically
consistent by construction. The CSV needs a header with t, u v w p q r, X Y Z K M N; optionally
x y z phi theta psi and u_dot ... r_dot (else nu is differentiated by a Savitzky-Golay filter).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

import numpy as np

from rbk_sym.cli import identify_oe
from rbk_sym.cli.common import check_outputs, progress_stream
from rbk_sym.errors import NumericalError
from rbk_sym.io.jsonout import dumps as json_dumps
from rbk_sym.io.paths import check_output_file
from rbk_sym.names import NU_NAMES, TAU_NAMES
from rbk_sym.validation import check_text


def add_arguments(i: argparse.ArgumentParser) -> None:
    """The options of ``rbk-sym identify``."""
    i.add_argument("--data", metavar="FILE.csv", help="a log of the body velocities and forces "
                   "(the regressor fit; --log: the output-error fit of sensor logs)")  # fmt: skip
    i.add_argument(
        "--vessel",
        metavar="FILE|NAME",
        help="prior vessel (file or shipped name; default: none): its hydrodynamic terms "
        "(subtracted for --model rigid, their structure for --model full) and the "
        "values kept for parameters the data do not excite",
    )
    i.add_argument("--model", choices=("rigid", "full"), default="rigid",
                   help="with --data: rigid (default: the ten inertial parameters, the vessel's "
                   "hydrodynamic terms subtracted) or full (its added mass, damping and "
                   "restoring fitted too)")  # fmt: skip
    i.add_argument(
        "--constraint",
        choices=("triangle", "positive"),
        help="physical consistency: "
        "pseudo-inertia > 0 incl. the triangle inequality (default), or only m > 0 and "
        "I_g > 0 (default when the prior sets enforce_triangle_inequality = false)",
    )
    i.add_argument(
        "--half-width",
        type=int,
        metavar="K",
        help="Savitzky-Golay window 2K + 1 samples, degree 4 (default: the widest, 3 to 25, "
        "whose smoothing bias on the log's own motion is at most 0.5 %%)",
    )
    i.add_argument("--out", metavar="FITTED.toml", help="write the estimate as a vessel file")
    i.add_argument("--name", help="vessel name in --out (default: <prior or log name>_identified)")
    i.add_argument("--json", action="store_true", help="print one JSON object")
    identify_oe.add_arguments(i)


#: A move of the estimate, when the noise on nu is doubled, above which it is warned of
NOISE_BIAS_MAX = 0.05
#: A smoothing bias of the inertia (any DOF) above which it is warned of
SMOOTHING_BIAS_MAX = 0.02


def _regressor_only(args: argparse.Namespace) -> None:
    """Refuse the output-error fit's options with ``--data``."""
    oe_only = [f for f, v in (("--free", args.free), ("--validate", args.validate),
                              ("--out-vessel", args.out_vessel), ("--plot", args.plot)) if v]  # fmt: skip
    if oe_only:
        raise ValueError(f"{oe_only[0]}: with --log only")


def run(args: argparse.Namespace) -> int:
    """Fit, report, and write the estimate as a vessel file when asked."""
    from rbk_sym.identify.estimate import identify
    from rbk_sym.identify.noise_bias import noise_bias
    from rbk_sym.identify.smoothing_bias import MIN_HALF_WIDTH, SG_ORDER
    from rbk_sym.io.atomic import write_files_atomically
    from rbk_sym.io.logs import read_log
    from rbk_sym.io.vessel import load_vessel, parse_vessel, vessel_files
    from rbk_sym.io.writer import vessel_toml

    if args.log:
        if args.data is not None:
            raise ValueError("--data, --log: one fit at a time (the regressor's or the output "
                             "error's)")  # fmt: skip
        regressor = [f for f, v in (("--out", args.out), ("--half-width", args.half_width),
                                    ("--constraint", args.constraint), ("--name", args.name)) if v]  # fmt: skip
        if regressor:
            raise ValueError(f"{regressor[0]}: the regressor fit's (--data); with --log, the "
                             "fitted vessel is --out-vessel")  # fmt: skip
        return identify_oe.run(args)
    if args.data is None:
        raise ValueError("--data: give the log to fit (or --log for sensor logs)")
    _regressor_only(args)
    if args.half_width is not None and args.half_width < MIN_HALF_WIDTH:
        raise ValueError(
            f"half_width: must be >= {MIN_HALF_WIDTH} (got {args.half_width}): a narrower "
            f"window of degree {SG_ORDER} fits every sample exactly and smooths nothing"
        )
    if args.name is not None:  # before the work: it goes into the file written at the end
        check_text(args.name, "name")
    if args.out is not None:
        check_output_file(args.out, "out")
    check_outputs({"data": args.data, "vessel": args.vessel}, {"out": args.out})
    prior = load_vessel(args.vessel) if args.vessel else None
    if prior is not None:
        check_outputs({"data": args.data, **vessel_files(prior)}, {"out": args.out})
    log = read_log(args.data)
    constraint = args.constraint or (
        "positive" if prior is not None and not prior.triangle else "triangle"
    )
    options = {"model": args.model, "prior": prior.model if prior else None,
               "constraint": constraint, "half_width": args.half_width}  # fmt: skip
    try:
        est = identify(log, **options, progress=progress_stream(args))
        options["half_width"] = est.half_width or None  # the refits smooth as the fit did
        bias = noise_bias(log, est, **options)
    except np.linalg.LinAlgError as e:  # a ValueError, but not one of the user's values
        raise NumericalError(
            f"{log.source}: the least-squares fit failed ({e}); the log does not determine "
            "the parameters at double precision"
        ) from None
    if args.out:
        name = args.name or f"{prior.name if prior else Path(args.data).stem}_identified"
        text = vessel_toml(
            name,
            est.craft,
            triangle=est.constraint == "triangle",
            description=f"identified from {Path(args.data).name} ({args.model} model)",
            comments=(
                f"Identified by: rbk-sym identify --data {Path(args.data).name} "
                f"--model {args.model}"
                + (f" --vessel {Path(args.vessel).name}" if args.vessel else ""),
                f"{est.n_samples} samples, {est.derivative}; "
                f"condition number {est.condition_number:.3g}.",
                "Unexcited (kept from the prior or the consistent projection): "
                + (", ".join(est.unexcited) or "none"),
            ),
        )
        parse_vessel(text, args.out)  # the estimate must read back as a valid vessel
        p = Path(args.out)
        write_files_atomically(p.parent, {p.name: text})
    _warnings(est, bias, prior is not None)
    if args.json:
        print(json_dumps({**est.to_json(), "noise_bias": bias}))
        return 0
    print(_text(est, bias))
    if args.out:
        print(f"wrote {args.out}")
    return 0


def _warnings(est: Any, bias: float, has_prior: bool) -> None:
    """What the fit cannot vouch for, one warning line each on stderr."""
    smoothing = max(est.smoothing_bias)
    if est.unexcited:
        print(
            "rbk-sym identify: warning: the data do not excite "
            + ", ".join(est.unexcited)
            + (
                " (kept at the prior's values)"
                if has_prior
                else " (kept at the nearest consistent values; "
                "give --vessel PRIOR.toml to hold them)"
            ),
            file=sys.stderr,
        )
    if bias > NOISE_BIAS_MAX:
        print(
            f"rbk-sym identify: warning: noise on nu biases the estimate: doubling it moves the "
            f"inertial parameters by {bias:.0%} (errors in variables, not in the standard "
            f"errors); log u_dot ... r_dot, or widen --half-width (now {est.half_width}) while "
            "the window stays short against the motion (a wide one smooths the motion too)",
            file=sys.stderr,
        )
    if smoothing > SMOOTHING_BIAS_MAX:
        dof = NU_NAMES[int(np.argmax(est.smoothing_bias))]
        print(
            f"rbk-sym identify: warning: the {2 * est.half_width + 1}-sample window smooths the "
            f"motion: it biases the inertia by up to {smoothing:.1%} ({dof}_dot, estimated "
            "from the log's spectrum); log u_dot ... r_dot, narrow --half-width, or log faster",
            file=sys.stderr,
        )
    if not est.least_squares_consistent:
        print(
            "rbk-sym identify: note: the unconstrained least-squares fit is not physically "
            f"consistent ({est.constraint}); the estimate is the constrained fit",
            file=sys.stderr,
        )


def _text(est: Any, noise_bias: float) -> str:
    b = est.craft.body
    fmt = lambda v: " ".join(f"{x:.6g}" for x in np.asarray(v, dtype=float).ravel())  # noqa: E731
    lines = [
        f"{est.n_samples} samples, {est.structure.n_params} parameters; {est.derivative}",
        f"condition number {est.condition_number:.4g} (equilibrated, weighted regressor)",
        f"mass        {float(b.m):.6g} kg",
        f"r_bg        [{fmt(b.r_bg)}] m",
        "inertia_cg  [" + "; ".join(fmt(r) for r in np.asarray(b.I_g, dtype=float)) + "] kg m^2",
        "",
        f"{'parameter':12} {'estimate':>14} {'std error':>12}",
    ]
    for n, v, s in zip(est.names, est.theta, est.std_errors, strict=True):
        lines.append(f"{n:12} {v:14.6g} {('unexcited' if s is None else f'{s:.3g}'):>12}")
    lines.append(
        "residual RMS  "
        + "  ".join(f"{k} {v:.3g}" for k, v in zip(TAU_NAMES, est.residual_rms, strict=True))
        + "  (N, N m)"
    )
    dof = NU_NAMES[int(np.argmax(est.smoothing_bias))]
    lines.append(
        f"bias of the inertial parameters: smoothing up to {max(est.smoothing_bias):.2%} "
        f"({dof}_dot, from the log's spectrum), noise {noise_bias:.2%} (doubling it)"
    )
    return "\n".join(lines)
