"""The vessel model's EKF as C99 (``<prefix>_est.h``, ``<prefix>_est.c``): static memory.

The filter of :class:`rbk_sym.estimation.ekf.ModelEKF`, the same numbers: its RK4 step and
that step's Jacobian, each sensor's ``h`` and Jacobian are the catalogue's entries
``est_step`` and ``est_h`` (target ``est_c``) of the filter's own CasADi SX, printed by
:mod:`rbk_sym.codegen.sx_kernel`; the covariance algebra (``Phi P Phi^T + Q h``,
the gain by a Cholesky factor of the innovation covariance, the Joseph form) is
``templates/est.c.in``. A sample with a NaN or an inf, or beyond its sensor's physical range
(:data:`rbk_sym.marine.sensors.SENSOR_RANGES`), is refused and counted, never used; a null
pointer is ``<P>_EST_ERR_NULL``.
"""

from __future__ import annotations

from rbk_sym.codegen.printer import c_doubles, float_literal
from rbk_sym.codegen.routines import Routine, sx_routines
from rbk_sym.estimation.ekf import ModelEKF
from rbk_sym.functions import Model
from rbk_sym.io.preamble import COLUMN_MAJOR, preamble
from rbk_sym.io.templates import render

__all__ = ["estimator_files"]


def _body(r: Routine) -> str:
    return "\n".join("    " + ln for ln in r.kernel().lines)


def estimator_files(ekf: ModelEKF, P: str, command: str) -> dict[str, str]:
    """``<P>_est.h`` and ``<P>_est.c`` of the filter ``ekf`` (its model, sensors, tuning)."""
    ss, sensors, n = ekf.ss, ekf.sensors, ekf.n
    if not sensors:
        raise ValueError("estimator: needs sensors ([[sensors]] in the scenario or the vessel)")
    PU = P.upper()
    routines = {r.name: r for r in sx_routines("est_c", Model(estimator=ekf), lambda q: q.name)}
    h_funcs, cases = [], []
    for k, s in enumerate(sensors):
        name = f"h_{k}"
        body = _body(routines[f"est_h_{k}"])
        h_funcs.append(f"/* {s.kind} {s.name} */\nstatic void {name}(const double *z, const double *u, "
                       f"const double *theta, double *y, double *H) {{\n{body}\n}}\n")  # fmt: skip
        cases.append(f"    case {k}: {name}(z, u, theta, y, H); break;")
    m_max = max(s.size for s in sensors)
    values = {
        "P": P, "PU": PU, "n": n, "nx": ss.nx, "nu": ss.n_u, "nu1": max(1, ss.n_u),
        "n_p": ss.n_p, "n_p1": max(1, ss.n_p), "n_sensors": len(sensors), "m_max": m_max,
        "n_work": max(n + 3 * n * n, 3 * m_max * n + 3 * n * n + n),
        "state_names": ", ".join(ekf.state_names), "dt_max": float_literal(ekf.settings.dt_max),
        "sensor_list": ", ".join(f"{k} {s.name} ({s.kind}, {s.size})" for k, s in enumerate(sensors)),
        "sensor_defines": "\n".join(f"#define {PU}_EST_{s.name.upper()} {k}"
                                    for k, s in enumerate(sensors)),
        "q_c": c_doubles(ekf.Qc.diagonal()), "p_0": c_doubles(ekf.P0.diagonal()),
        "r_var": c_doubles([max(s.noise_std, 1e-12) ** 2 for s in sensors]),
        "compass": ", ".join("1" if s.spec.angular else "0" for s in sensors),
        "ranges": c_doubles([s.range for s in sensors]),
        "sizes": ", ".join(str(s.size) for s in sensors),
        "step_body": _body(routines["est_step"]),
        "h_functions": "\n".join(h_funcs), "h_switch": "\n".join(cases),
    }  # fmt: skip
    what = f"The EKF {P}_est of the vessel model: {len(sensors)} sensors, static memory."
    pre = preamble(what, command, notes=(COLUMN_MAJOR,)).rstrip("\n")
    return {
        f"{P}_est.h": render("rbk_sym.codegen", "est.h.in", preamble=pre, **values),
        f"{P}_est.c": render("rbk_sym.codegen", "est.c.in", preamble=pre, **values),
    }
