"""C of the vessel file's sea and wind: ``<prefix>_wave_loads`` and ``<prefix>_wind_loads``.

The sea's components (frequencies, directions, amplitudes, phases) and its RAO and drift tables
at those frequencies, by heading, are static arrays; each call interpolates the RAOs linearly
(extrapolated, as MSS's ``interp1``) at the relative heading of each direction and sums

    tau_i += A (Re H_i cos(w_e t + eps) - Im H_i sin(w_e t + eps))

which is ``|H_i| A cos(w_e t + arg H_i + eps)`` of ``waveForceRAO.m`` without its square root
and arctangent: one ``sin`` and one ``cos`` a component (the sums at the two tabulated
headings are blended once a direction, which is the same linear interpolation). The sea state
``[Hs, beta_wave]`` and the mean wind ``[speed, direction]`` are arguments, the vessel file's
as macros. The wind is :meth:`rbk_sym.marine.sea.Wind.loads` printed from its SX
(:mod:`rbk_sym.codegen.sx_kernel`).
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
from rbk_sym.io.schema import SCHEMA
from rbk_sym.io.templates import render
from rbk_sym.marine.sea import Sea, Wind
from rbk_sym.marine.vessel import Vessel

__all__ = ["hs_max", "sea_files", "wind_max"]


def _array(name: str, a: np.ndarray) -> str:
    vals = [float_literal(float(v)) for v in np.asarray(a, dtype=float).ravel()]
    rows = [", ".join(vals[i : i + 6]) for i in range(0, len(vals), 6)]
    return f"static const double {name}[{len(vals)}] = {{\n    " + ",\n    ".join(rows) + "\n};\n"


def _segments(re: np.ndarray, im: np.ndarray) -> np.ndarray:
    """[segment][frequency][24]: ``re``, ``im`` [heading][frequency][DOF] at both ends."""
    return np.concatenate([re[:-1], re[1:], -im[:-1], -im[1:]], axis=2)


#: The arguments' ranges in C: a time within 30 years, an angle within 1e6 rad (as the logs'
#: ranges), a speed within 1e3 m/s; Hs and the wind's speed within the vessel file's ranges
_T_MAX, _ANGLE_MAX, _SPEED_MAX = 1e9, 1e6, 1e3


def hs_max() -> float:
    """The largest ``Hs`` (m) a sea-state argument takes: the vessel file's range."""
    return SCHEMA["waves"].key("Hs").bounds()[1]


def wind_max() -> float:
    """The largest mean wind speed (m/s) a wind argument takes: the vessel file's range."""
    return SCHEMA["wind"].key("speed").bounds()[1]


#: The wave loads' argument checks (NULL first: the outputs are zeroed before a refusal)
_WAVE_GUARD = f"""    (void)nu;
    if (tau_wave1 == NULL || tau_drift == NULL || zeta == NULL) return 1;
    for (d = 0; d < 6; d++) tau_wave1[d] = tau_drift[d] = 0.0;
    *zeta = 0.0;
    if (eta == NULL || sea == NULL || !(fabs(t) <= {_T_MAX!r}) || !(fabs(eta[5]) <= {_ANGLE_MAX!r}) ||
        !(sea[0] >= 0.0 && sea[0] <= {hs_max()!r}) || !(fabs(sea[1]) <= {_ANGLE_MAX!r}))
        return 1;"""
#: Their last check: a load that is not finite is an error, never a result
_WAVE_TAIL = """    for (i = 0; i < 6; i++)
        if (!isfinite(tau_wave1[i]) || !isfinite(tau_drift[i])) break;
    if (i < 6 || !isfinite(*zeta)) {
        for (d = 0; d < 6; d++) tau_wave1[d] = tau_drift[d] = 0.0;
        *zeta = 0.0;
        return 1;
    }
    return 0;
}"""


def _wave_body(sea: Sea, P: str) -> tuple[str, str]:
    st = sea.rao_state
    h = np.asarray(sea.hydro.headings, dtype=float)
    nf, nd, nh = sea.Omega.size, sea.mu.size, h.size
    drift = sea.drift_table if sea.drift_table is not None else np.zeros((nh, 6))
    arrays = "".join([
        _array("OMEGA", sea.Omega), _array("MU", sea.mu), _array("AMP", sea.Amp),
        _array("PHASE", sea.phases), _array("HEADING", h),
        # [heading segment][frequency][Re at its 2 ends, -Im at its 2 ends] (24 = 4 x 6 DOFs):
        # one contiguous row a component, so the 12 sums of a direction are one axpy
        _array("RAO", _segments(st.re.transpose(2, 1, 0), st.im.transpose(2, 1, 0))),
        _array("DRIFT", drift),
    ])  # fmt: skip
    decl = (f"/* The sea of the vessel file: waves going {math.degrees(sea.beta_wave):g} deg in {{n}}, "
            f"Hs = {sea.Hs:g} m. */\n"
            f"#define {P.upper()}_WAVES_HS {float_literal(sea.Hs)}\n"
            f"#define {P.upper()}_WAVES_DIRECTION {float_literal(sea.beta_wave)}\n\n"
            f"/* 1st-order wave loads tau_wave1 and mean drift tau_drift ({{b}}) and the wave\n"
            f" * elevation zeta (m) at the CO at time t (s): MSS waveForceRAO.m's sea of {nf}\n"
            f" * frequencies and {nd} directions. sea = [Hs (m), beta_wave (rad, where the waves\n"
            f" * go in {{n}})]: the components scale by Hs / {P.upper()}_WAVES_HS, the drift by its\n"
            f" * square. Returns 1 (loads and zeta 0) for a NULL pointer, an argument out of its\n"
            f" * range (|t| <= {_T_MAX:g} s, |psi| and |beta_wave| <= {_ANGLE_MAX:g} rad, 0 <= Hs <=\n"
            f" * {hs_max():g} m; NaN never is) or a load that is not finite. */\n"
            f"int {P}_wave_loads(double t, const double eta[6], const double nu[6], "
            "const double sea[2],\n"
            "    double tau_wave1[6], double tau_drift[6], double *zeta);\n")  # fmt: skip
    code = f"""enum {{ NF = {nf}, ND = {nd}, NH = {nh} }};
static const double HS = {float_literal(sea.Hs)}, G = {float_literal(sea.hydro.g)};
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

int {P}_wave_loads(double t, const double eta[6], const double nu[6], const double sea[2],
                   double tau_wave1[6], double tau_drift[6], double *zeta) {{
    int i, j, k, d, m;
    double s, b, gain;
{_WAVE_GUARD}
    gain = sea[0] / HS;
    for (k = 0; k < ND; k++) {{
        /* the sums at the two ends of the heading segment, blended once: linear in the heading */
        double doppler, z = 0.0, cs[2 * NF], sum[12] = {{0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}};
        const double *row;
        b = wrap(sea[1] - eta[5] + MU[k]);
        m = segment(b, &s);
        doppler = U_ENCOUNTER * cos(b) / G;  /* w_e = |w - w^2 U cos(beta) / g|, U fixed */
        for (j = 0; j < NF; j++) {{  /* the trigonometry first: no call among the sums */
            const double w = OMEGA[j], A = AMP[j * ND + k];
            const double x = fabs(w - w * w * doppler) * t + PHASE[j * ND + k];
            cs[2 * j] = A * cos(x);
            cs[2 * j + 1] = A * sin(x);
            z += cs[2 * j];
        }}
        *zeta += z;
        row = &RAO[m * NF * 24];
        for (j = 0; j < NF; j++, row += 24)
            for (d = 0; d < 12; d++) sum[d] += cs[2 * j] * row[d] + cs[2 * j + 1] * row[12 + d];
        for (d = 0; d < 6; d++) tau_wave1[d] += gain * (sum[d] + s * (sum[6 + d] - sum[d]));
    }}
    *zeta *= gain;
    b = wrap(sea[1] - eta[5]);
    m = segment(b, &s);
    for (i = 0; i < 6; i++)
        tau_drift[i] = gain * gain * (DRIFT[m * 6 + i] + s * (DRIFT[(m + 1) * 6 + i] - DRIFT[m * 6 + i]));
{_WAVE_TAIL}
"""
    return decl, code


def _wind_body(wind: Wind, P: str) -> tuple[str, str]:
    """The wind's C: :meth:`rbk_sym.marine.sea.Wind.loads` printed from its SX."""
    t, eta, nu, w = ca.SX.sym("t"), ca.SX.sym("eta", 6), ca.SX.sym("nu", 6), ca.SX.sym("wind", 2)
    f = ca.Function("wind", [t, eta, nu, w], [wind.loads(t, eta[5], nu[0], nu[1], w[0], w[1])])
    kernel = sx_kernel(f, ["t_now", "eta", "nu", "wind"], ["tau_wind"])
    gusts = (f" plus {wind.gusts}'s gusts\n * ({len(wind.gust_f)} components drawn at the file's "
             "speed, scaled by the speed over it)" if wind.gusts else "")  # fmt: skip
    decl = (f"/* The wind of the vessel file: {wind.speed:g} m/s from "
            f"{math.degrees(wind.direction):g} deg in {{n}}. */\n"
            f"#define {P.upper()}_WIND_SPEED {float_literal(wind.speed)}\n"
            f"#define {P.upper()}_WIND_DIRECTION {float_literal(wind.direction)}\n\n"
            f"/* Blendermann's (1994) loads tau_wind = [X, Y, 0, K, 0, N] ({{b}}) at time t (s) of the\n"
            f" * wind relative to the vessel: wind = [mean speed (m/s), direction (rad, where it\n"
            f" * comes from in {{n}})]{gusts}. Returns 1 (loads 0) for a NULL pointer, an argument\n"
            f" * out of its range (|t| <= {_T_MAX:g} s, |psi| and the direction <= {_ANGLE_MAX:g} rad,\n"
            f" * |u| and |v| <= {_SPEED_MAX:g} m/s, 0 <= the speed <= {wind_max():g} m/s; NaN never\n"
            " * is) or a load that is not finite. */\n"
            f"int {P}_wind_loads(double t, const double eta[6], const double nu[6], "
            "const double wind[2],\n    double tau_wind[6]);\n")  # fmt: skip
    body = "\n".join(f"    {ln}" for ln in kernel.lines)
    code = f"""int {P}_wind_loads(double t, const double eta[6], const double nu[6], const double wind[2],
                   double tau_wind[6]) {{
    int d;
    if (tau_wind == NULL) return 1;
    for (d = 0; d < 6; d++) tau_wind[d] = 0.0;
    if (eta == NULL || nu == NULL || wind == NULL || !(fabs(t) <= {_T_MAX!r}) ||
        !(fabs(eta[5]) <= {_ANGLE_MAX!r}) || !(fabs(nu[0]) <= {_SPEED_MAX!r}) ||
        !(fabs(nu[1]) <= {_SPEED_MAX!r}) || !(wind[0] >= 0.0 && wind[0] <= {wind_max()!r}) ||
        !(fabs(wind[1]) <= {_ANGLE_MAX!r}))
        return 1;
    {{
        const double t_now[1] = {{t}};
{body}
    }}
    for (d = 0; d < 6; d++)
        if (!isfinite(tau_wind[d])) break;
    if (d < 6) {{
        for (d = 0; d < 6; d++) tau_wind[d] = 0.0;
        return 1;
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
