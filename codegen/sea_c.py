"""C of the vessel file's sea and wind: ``<prefix>_wave_loads`` and ``<prefix>_wind_loads``.

The sea's components (frequencies, directions, amplitudes, phases) and its RAO and drift tables
at those frequencies, by heading, are static arrays; each call interpolates the RAOs linearly
(extrapolated, as MSS's ``interp1``) at the relative heading of each direction and sums

    tau_i += A (Re H_i cos(w_e t + eps) - Im H_i sin(w_e t + eps))

which is ``|H_i| A cos(w_e t + arg H_i + eps)`` of ``waveForceRAO.m`` without its square root
and arctangent: one ``sin`` and one ``cos`` a component. The wind is
:meth:`rbk_sym.marine.sea.Wind.loads` printed from its SX (:mod:`rbk_sym.codegen.sx_kernel`).
Written by ``rbk-sym generate`` for a vessel with
``[waves]`` or ``[wind]``, as ``include/<prefix>_sea.h`` and ``src/<prefix>_sea.c``.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from rbk_sym.codegen.printer import float_literal
from rbk_sym.codegen.sx_kernel import sx_kernel
from rbk_sym.io.preamble import COLUMN_MAJOR, preamble
from rbk_sym.io.templates import render
from rbk_sym.marine.sea import Sea, Wind
from rbk_sym.marine.vessel import Vessel

__all__ = ["sea_files"]


def _array(name: str, a: np.ndarray) -> str:
    vals = [float_literal(float(v)) for v in np.asarray(a, dtype=float).ravel()]
    rows = [", ".join(vals[i : i + 6]) for i in range(0, len(vals), 6)]
    return f"static const double {name}[{len(vals)}] = {{\n    " + ",\n    ".join(rows) + "\n};\n"


def _wave_body(sea: Sea, P: str) -> tuple[str, str]:
    st = sea.rao_state
    h = np.asarray(sea.hydro.headings, dtype=float)
    nf, nd, nh = sea.Omega.size, sea.mu.size, h.size
    drift = sea.drift_table if sea.drift_table is not None else np.zeros((nh, 6))
    arrays = "".join([
        _array("OMEGA", sea.Omega), _array("MU", sea.mu), _array("AMP", sea.Amp),
        _array("PHASE", sea.phases), _array("HEADING", h),
        # [heading][frequency][Re of the 6 DOFs, Im of the 6 DOFs]: one contiguous row a term
        _array("RAO", np.concatenate([st.re.transpose(2, 1, 0), st.im.transpose(2, 1, 0)], axis=2)),
        _array("DRIFT", drift),
    ])  # fmt: skip
    decl = (f"/* 1st-order wave loads tau_wave1 and mean drift tau_drift ({{b}}) and the wave\n"
            f" * elevation zeta (m) at the CO at time t (s): MSS waveForceRAO.m's sea of {nf}\n"
            f" * frequencies and {nd} directions, waves going {math.degrees(sea.beta_wave):g} deg "
            "in {n}. */\n"
            f"int {P}_wave_loads(double t, const double eta[6], const double nu[6], "
            "double tau_wave1[6], double tau_drift[6], double *zeta);\n")  # fmt: skip
    code = f"""enum {{ NF = {nf}, ND = {nd}, NH = {nh} }};
static const double BETA_WAVE = {float_literal(sea.beta_wave)}, G = {float_literal(sea.hydro.g)};
static const double U_ENCOUNTER = {float_literal(sea.U)};
{arrays}
/* Heading a in [0, 2 pi) and the HEADING segment k (the last two beyond the last), weight s. */
static double wrap(double a) {{ return a - 6.283185307179586 * floor(a / 6.283185307179586); }}
static int segment(double b, double *s) {{
    int k = 0;
    while (k < NH - 2 && b >= HEADING[k + 1]) k++;
    *s = (b - HEADING[k]) / (HEADING[k + 1] - HEADING[k]);
    return k;
}}

int {P}_wave_loads(double t, const double eta[6], const double nu[6], double tau_wave1[6],
                   double tau_drift[6], double *zeta) {{
    int i, j, k, d, m;
    double s, b;
    for (d = 0; d < 6; d++) tau_wave1[d] = tau_drift[d] = 0.0;
    *zeta = 0.0;
    (void)nu;
    if (!isfinite(t) || !isfinite(eta[5])) return 1;
    for (k = 0; k < ND; k++) {{
        double doppler;
        b = wrap(BETA_WAVE - eta[5] + MU[k]);
        m = segment(b, &s);
        doppler = U_ENCOUNTER * cos(b) / G;  /* w_e = |w - w^2 U cos(beta) / g|, U fixed */
        for (j = 0; j < NF; j++) {{
            const double w = OMEGA[j], A = AMP[j * ND + k];
            const double x = fabs(w - w * w * doppler) * t + PHASE[j * ND + k];
            const double *h0 = &RAO[(m * NF + j) * 12], *h1 = h0 + NF * 12;
            const double ac = A * cos(x), as = A * sin(x);
            *zeta += ac;
            for (d = 0; d < 6; d++)  /* Re and Im of the RAO, linear in the heading */
                tau_wave1[d] += ac * (h0[d] + s * (h1[d] - h0[d])) - as * (h0[6 + d] + s * (h1[6 + d] - h0[6 + d]));
        }}
    }}
    b = wrap(BETA_WAVE - eta[5]);
    m = segment(b, &s);
    for (i = 0; i < 6; i++) tau_drift[i] = DRIFT[m * 6 + i] + s * (DRIFT[(m + 1) * 6 + i] - DRIFT[m * 6 + i]);
    return 0;
}}
"""
    return decl, code


def _wind_body(wind: Wind, P: str) -> tuple[str, str]:
    """The wind's C: :meth:`rbk_sym.marine.sea.Wind.loads` printed from its SX."""
    eta, nu = ca.SX.sym("eta", 6), ca.SX.sym("nu", 6)
    f = ca.Function("wind", [eta, nu], [wind.loads(eta[5], nu[0], nu[1])])
    kernel = sx_kernel(f, ["eta", "nu"], ["tau_wind"])
    decl = (f"/* Blendermann's (1994) loads of a {wind.speed:g} m/s wind from "
            f"{math.degrees(wind.direction):g} deg in {{n}}, relative to the vessel:\n"
            " * tau_wind = [X, Y, 0, K, 0, N]. */\n"
            f"int {P}_wind_loads(const double eta[6], const double nu[6], double tau_wind[6]);\n")  # fmt: skip
    body = "\n".join(f"    {ln}" for ln in kernel.lines)
    code = f"""int {P}_wind_loads(const double eta[6], const double nu[6], double tau_wind[6]) {{
    int d;
    if (!isfinite(eta[5]) || !isfinite(nu[0]) || !isfinite(nu[1])) {{
        for (d = 0; d < 6; d++) tau_wind[d] = 0.0;
        return 1;
    }}
    {{
{body}
    }}
    return 0;
}}
"""
    return decl, code


def sea_files(vessel: Vessel, P: str, command: str) -> dict[str, str]:
    """``include/<P>_sea.h`` and ``src/<P>_sea.c``, or nothing without a sea or a wind."""
    parts = []
    if vessel.sea is not None:
        parts.append(_wave_body(vessel.sea, P))
    if vessel.wind is not None:
        parts.append(_wind_body(vessel.wind, P))
    if not parts:
        return {}
    what = f"The sea and the wind of vessel {P}: loads for a simulator or a disturbance model."
    head = render("rbk_sym.codegen", "sea.h.in", preamble=preamble(what, command, notes=(COLUMN_MAJOR,)),
                  GUARD=f"{P.upper()}_SEA_H", declarations="\n".join(p[0] for p in parts))  # fmt: skip
    src = render("rbk_sym.codegen", "sea.c.in", preamble=preamble(what, command), P=P,
                 body="\n".join(p[1] for p in parts))  # fmt: skip
    return {f"include/{P}_sea.h": head, f"src/{P}_sea.c": src}
