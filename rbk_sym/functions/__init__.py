"""The catalogue: everything the tool exports for a craft, each quantity listed once.

Each :class:`Quantity` has a target-neutral name, the equation it implements, its arguments
(with shapes and units, :data:`ARGS`), a builder written against the backend layer, and the
targets that export it (:data:`TARGETS`). Every target *selects* its entries with
:func:`select`: the C library (``rbk_<name>(p, ...)``, parametric in the body, and
``<prefix>_<name>(...)``, the vessel's numbers and ``--U`` folded in), the MEX files, the FMU,
the C controller's model file, ``rbk-sym show`` and :func:`rbk_sym.casadi_model.functions`.
One name is one quantity in every target.

Scopes: ``body`` (the rigid body alone, Chapter 3, parametric in ``p``), ``craft`` (the whole
vessel: added mass, damping, restoring forces, current, actuators), ``state_space`` (a
target's state-space model ``f(x, u, theta)``), ``mss`` (MSS's own signatures). Matrices are
stored column-major in C.
"""

from __future__ import annotations

from rbk_sym.backend import backend_for
from rbk_sym.functions.builders import (
    body_of,
    cost_outputs,
    craft_of,
    est_h_of,
    est_h_outputs,
    est_step_of,
    est_step_outputs,
    f_jac_of,
    f_of,
    has_regressor,
    no_memory,
    nu_r_of,
    nudot_RB_jac_of,
    pose,
    regressor_detail,
    regressor_full_of,
    regressor_outputs,
    ss_outputs,
    stage_cost_of,
    x_outputs,
    xdot_jac_of,
    xdot_u_of,
    zeros_or,
)
from rbk_sym.functions.environment import ENVIRONMENT_LOADS, EnvironmentLoad
from rbk_sym.functions.quantity import (
    ARGS,
    TARGETS,
    Arg,
    EstimatorModel,
    Model,
    Quantity,
    Target,
    mat_arg,
    vec_arg,
)
from rbk_sym.marine.craft import C_A_of, damping_of
from rbk_sym.marine.linearize import trim_linear_model
from rbk_sym.rigid.mss import m2c, rbody
from rbk_sym.rigid.regressor import PI_NAMES, regressor

__all__ = [
    "ARGS",
    "QUANTITIES",
    "TARGETS",
    "TARGET_DOCS",
    "Arg",
    "EstimatorModel",
    "Model",
    "Quantity",
    "markdown_table",
    "quantity",
    "select",
]


def _T(*names: str) -> frozenset[str]:
    unknown = set(names) - set(TARGETS)
    assert not unknown, unknown
    return frozenset(names)


def _load_entry(load: EnvironmentLoad) -> Quantity:
    """An environment load as a catalogue entry: its C is ``<prefix>_sea.c`` (codegen/sea_c)."""
    return Quantity(
        load.name, load.doc, "environment", _T("c_vessel", "mex", "fmu", "show"),
        ("t", "eta", "nu", load.part), tuple(vec_arg(o.name, o.doc, o.rows) for o in load.outputs),
        lambda m, s: tuple(load.formula(load.of(m), s["t"], s["eta"], s["nu"], s[load.part])),
        title=load.doc, when=lambda m: load.of(m) is not None, body=load.body, load=load,
    )  # fmt: skip


C_UNITS = "C_RB: kg/s, kg m/s, kg m^2/s"
FORCE = "[X, Y, Z, K, M, N]: N, N m"
BODY_ALL = _T("c", "show", "casadi")
Q = Quantity
#: The catalogue: every quantity the tool exports, once, in the order of its table.
QUANTITIES: tuple[Quantity, ...] = (
    # --- the rigid body (Chapter 3), parametric in p -----------------------------------
    Q("M_RB", "Rigid-body inertia matrix about the CO, M_RB = H^T M_RB^CG H (Property 3.1).", "body",
      _T("c", "c_vessel", "mex", "show", "casadi"), (), (mat_arg("M_RB", "M_RB: kg, kg m, kg m^2"),),
      lambda m, s: (body_of(m).M_RB(),),
      title="rigid-body system inertia matrix about the CO, H^T M_RB^CG H (Property 3.1)"),
    Q("I_b", "Inertia dyadic about the CO, I_b = I_g - m S^2(r_bg) (3.36).", "body", _T("show", "casadi"),
      (), (mat_arg("I_b", "I_b: kg m^2", 3, 3),), lambda m, s: (body_of(m).I_b(),),
      title="inertia dyadic about the CO, I_g - m S^2(r_bg) (3.36)"),
    Q("C_RB_rbody", "C_RB = H^T C_RB^CG H, as MSS rbody returns it.", "body", BODY_ALL,
      ("nu",), (mat_arg("C_RB", C_UNITS),), lambda m, s: (body_of(m).C_RB_rbody(s["nu"]),),
      title="C_RB = H^T C_RB^CG H, as MSS rbody returns it"),
    Q("C_RB_co", "C_RB, linear-velocity-independent parametrization (3.63) with I_b.", "body", BODY_ALL,
      ("nu",), (mat_arg("C_RB", C_UNITS),), lambda m, s: (body_of(m).C_RB_co(s["nu"]),),
      title="C_RB, linear-velocity-independent parametrization with I_b (3.63)"),
    Q("C_RB_lagrangian", "C_RB from Theorem 3.2 with M_RB, as MSS m2c returns it.", "body",
      _T("c", "mex", "show", "casadi"), ("nu",), (mat_arg("C_RB", C_UNITS),),
      lambda m, s: (body_of(m).C_RB_lagrangian(s["nu"]),),
      title="C_RB, Lagrangian parametrization (Theorem 3.2), as MSS m2c"),
    Q("coriolis", "C_RB(nu) nu, the same for every parametrization.", "body",
      _T("c", "c_vessel", "show", "casadi"), ("nu",), (vec_arg("C_RB_nu", FORCE),),
      lambda m, s: (body_of(m).coriolis(s["nu"]),),
      title="C_RB(nu) nu, the same from every parametrization [X Y Z K M N]"),
    Q("tau_RB", "Inverse dynamics tau_RB = M_RB nu_dot + C_RB(nu) nu.", "body", _T("c", "casadi"),
      ("nu", "nu_dot"), (vec_arg("tau", "tau_RB: N, N m"),), lambda m, s: (body_of(m).tau_RB(s["nu"], s["nu_dot"]),)),
    Q("nudot_RB", "Forward dynamics nu_dot = M_RB^-1 (tau - C_RB(nu) nu), no 6x6 inverse.", "body",
      _T("c", "c_vessel", "casadi"), ("nu", "tau"), (vec_arg("nu_dot", "m/s^2, rad/s^2"),),
      lambda m, s: (body_of(m).nudot(s["nu"], s["tau"]),), differentiable=True),
    Q("nudot_RB_jac", "Jacobians of the forward dynamics, d nu_dot/d nu and d nu_dot/d tau.", "body",
      _T("c", "c_vessel", "casadi"), ("nu", "tau"), (mat_arg("dnudot_dnu", "1/s"), mat_arg("dnudot_dtau", "M_RB^-1")),
      nudot_RB_jac_of, derivative=True),
    Q("C_RB_lin", "Linearized C*_RB = M_RB L U (3.67).", "body", BODY_ALL,
      ("U",), (mat_arg("C_RB_lin", "C*_RB: kg/s, kg m/s"),), lambda m, s: (body_of(m).C_RB_lin(s["U"]),),
      title="linearized C*_RB = M_RB L U about nu_0 = [U 0 0 0 0 0] (3.67)"),
    Q("linss_RB", "Linear model about nu_0 = [U, 0, 0, 0, 0, 0]: A = -M_RB^-1 C*_RB, B = M_RB^-1.", "body",
      _T("c", "c_vessel", "casadi"), ("U",), (mat_arg("A", "1/s"), mat_arg("B", "M_RB^-1")),
      lambda m, s: tuple(body_of(m).linss(s["U"])), rational=True),
    Q("regressor_RB", "Regressor Y(nu, nu_dot) with M_RB nu_dot + C_RB(nu) nu = Y pi, pi = [" + ", ".join(PI_NAMES)
      + "] about the CO (kg, kg m, kg m^2; I_b with the book's sign convention).", "body", _T("c"),
      ("nu", "nu_dot"), (mat_arg("Y", "rows [X, Y, Z, K, M, N], columns in the order of pi", 6, 10),),
      lambda m, s: (regressor(s["nu"], s["nu_dot"]),), parametric=False, polynomial=True),
    # --- the whole craft -----------------------------------------------------------------
    Q("M", "System inertia matrix M = M_RB + M_A.", "craft", _T("show"), (), (mat_arg("M", "kg, kg m, kg m^2"),),
      lambda m, s: (craft_of(m).M(),), title="system inertia matrix M = M_RB + M_A"),
    Q("C_A", "Added-mass Coriolis matrix C_A(nu_r), Theorem 3.2 applied to M_A.", "craft", _T("show"),
      ("nu", "eta"), (mat_arg("C_A", "kg/s, kg m/s, kg m^2/s"),),
      lambda m, s: (C_A_of(craft_of(m), backend_for(s["nu"]), nu_r_of(m, s)),),
      title="added-mass Coriolis matrix C_A(nu_r), Theorem 3.2 applied to M_A"),
    Q("damping", "Damping force D(nu_r) nu_r.", "craft", _T("show"), ("nu", "eta"), (vec_arg("damping", FORCE),),
      lambda m, s: (damping_of(craft_of(m), backend_for(s["nu"]), s["nu"], nu_r_of(m, s)),),
      title="damping force D(nu_r) nu_r [X Y Z K M N]"),
    Q("crossflow", "Cross-flow drag by strip theory at nu_r (zero without it).", "craft", _T("show"),
      ("nu", "eta"), (vec_arg("crossflow", FORCE),),
      lambda m, s: (zeros_or(craft_of(m).crossflow, backend_for(s["nu"]), nu_r_of(m, s)),),
      title="cross-flow drag by strip theory at nu_r [X Y Z K M N] (zero without it)"),
    Q("lift_drag", "The hull's lift and drag at nu_r (zero without it).", "craft", _T("show"),
      ("nu", "eta"), (vec_arg("lift_drag", FORCE),),
      lambda m, s: (zeros_or(craft_of(m).lift_drag, backend_for(s["nu"]), nu_r_of(m, s)),),
      title="the hull's lift and drag at nu_r [X Y Z K M N] (zero without it)"),
    Q("g", "Restoring force g(eta).", "craft", _T("show"), ("eta",), (vec_arg("g", FORCE),),
      lambda m, s: (craft_of(m).restoring_force(*pose(s["eta"])),),
      title="restoring force g(eta) [X Y Z K M N]"),
    Q("nudot", "Forward dynamics of the whole craft, M nu_dot + C(nu_r) nu_r + D(nu_r) nu_r + g(eta) = tau, with its current.",
      "craft", _T("c_vessel", "mex", "show"), ("nu", "tau", "eta"), (vec_arg("nu_dot", "m/s^2, rad/s^2"),),
      lambda m, s: (craft_of(m).nudot(*pose(s["eta"], s["nu"]), s["nu"], s["tau"]),),
      title="nu_dot from the full model at eta, nu, tau", optional=1, when=no_memory),
    Q("xdot", "State-space model x_dot = f(x, tau) with x = [eta; nu] (Euler angles), then a fluid memory's states z.", "craft",
      _T("c_vessel", "mex", "show"), ("x", "tau"), x_outputs(("xdot",)),
      lambda m, s: (craft_of(m).xdot(s["x"], s["tau"], "euler"),), differentiable=True,
      title='x_dot = [J(eta) nu; nu_dot], x = [eta; nu] (J(eta - eta_0) nu where the vessel file says [model] kinematics = "trim_shifted")'),
    Q("xdot_jac", "Jacobians of the state-space model, df/dx (n x n) and df/dtau (n x 6), n = 12 + the memory's states.", "craft",
      _T("c_vessel"), ("x", "tau"), x_outputs(("A", "B")), xdot_jac_of,
      derivative=True),
    Q("xdot_u", "State-space model x_dot = f(x, u) with the actuators' inputs u (tau = T(alpha) f, fins, screws).",
      "craft", _T("c_vessel", "mex"), ("x", "u"), x_outputs(("xdot",)), xdot_u_of,
      when=lambda m: m.actuators is not None),
    Q("linss", "The whole craft linearized about eta = 0, nu = (U, 0, 0, 0, 0, 0) (a fluid memory at its steady state) with the trim force u0: x_dot = A (x - x0) + B (tau - u0).",
      "craft", _T("c_vessel", "mex"), ("U",),
      x_outputs(("A_trim", "B_trim", "u0")), lambda m, s: trim_linear_model(craft_of(m), s["U"]), derivative=True),
    Q("regressor_full", "Extended regressor: tau = Y_full theta for the model M nu_dot + C(nu) nu + D(nu) nu + g(eta).",
      "craft", _T("c_vessel"), ("nu", "nu_dot", "eta"), regressor_outputs, regressor_full_of, when=has_regressor, polynomial=True,
      detail=regressor_detail),
    # --- the vessel file's sea and wind (functions/environment.py) -----------------------
    *(_load_entry(load) for load in ENVIRONMENT_LOADS),
    # --- a target's state-space model f(x, u, theta) ------------------------------------
    Q("f", "x_dot = f(x, u, theta): the state-space model with its inputs and online parameters.", "state_space",
      _T("fmu", "mpc_c", "acados"), ("xs", "u", "theta"), ss_outputs(("f",)), lambda m, s: (f_of(m, s),)),
    Q("f_jac", "f and its Jacobians d f/d x and d f/d u.", "state_space", _T("fmu", "mpc_c"),
      ("xs", "u", "theta"), ss_outputs(("f", "jx", "ju")), f_jac_of, sparse=("jx", "ju"),
      derivative=True),
    # --- the controller's QP and the estimator's model ----------------------------------
    Q("qp_cost", "A stage's Gauss-Newton Hessian blocks, gradients and constraint rows about (z, v): RTI's QP (rbk_sym.mpc.rti_qp.stage_cost).",
      "ocp", _T("mpc_c"), ("z", "v", "r", "u_ref"), cost_outputs, stage_cost_of, when=lambda m: m.stage_cost is not None),
    Q("est_step", "The estimator's RK4 step over h and its Jacobian Phi = d z_next/d z (z: the model's state, biases, wave states).",
      "estimator", _T("est_c"), ("z_est", "u", "theta", "h"), est_step_outputs, est_step_of,
      when=lambda m: m.estimator is not None),
    Q("est_h", "A sensor's sample without noise (its bias and the wave motion it sees) and its Jacobian H = d y/d z, one per sensor.",
      "estimator", _T("est_c"), ("z_est", "u", "theta"), est_h_outputs, est_h_of,
      when=lambda m: m.estimator is not None, each=lambda m: tuple(m.estimator.h) if m.estimator else ()),
    # --- MSS's own signatures (MEX mss/) --------------------------------------------------
    Q("m2c", "MSS m2c: the Coriolis-centripetal matrix of the inertia M (Theorem 3.2), 6-DOF; 3-DOF with nu = [u v r].",
      "mss", _T("mex"), ("M", "nu"), (mat_arg("C", "C(nu)"),), lambda m, s: (m2c(backend_for(s["M"]).as_matrix(s["M"], 6, 6), s["nu"]),)),
    Q("m2c3", "MSS m2c, the 3-DOF case (surge, sway, yaw).", "mss", _T("mex"), ("M3", "nu3"),
      (mat_arg("C", "C(nu)", 3, 3),), lambda m, s: (m2c(backend_for(s["M3"]).as_matrix(s["M3"], 3, 3), s["nu3"]),)),
    Q("rbody", "MSS rbody: M_RB and C_RB = H^T C_CG H of a body given by its mass and radii of gyration.",
      "mss", _T("mex"), ("m", "R44", "R55", "R66", "nu2", "r_bg"), (mat_arg("MRB", "M_RB"), mat_arg("CRB", "C_RB")),
      lambda m, s: tuple(rbody(s["m"], s["R44"], s["R55"], s["R66"], s["nu2"], s["r_bg"]))),
)  # fmt: skip


def select(target: Target, model: Model | None = None) -> tuple[Quantity, ...]:
    """The entries ``target`` exports (for ``model``, those it has), in catalogue order."""
    if target not in TARGETS:
        raise KeyError(f"{target!r}: not a target ({', '.join(TARGETS)})")
    return tuple(q for q in QUANTITIES if target in q.targets and q.available(model))


def quantity(name: str) -> Quantity:
    """The catalogue entry called ``name`` (``KeyError`` naming the known ones)."""
    for q in QUANTITIES:
        if q.name == name:
            return q
    raise KeyError(f"{name!r}: not in the catalogue ({', '.join(q.name for q in QUANTITIES)})")


#: What each target is, for the catalogue's table.
TARGET_DOCS = {
    "c": "C library, parametric: `rbk_<name>(p, ...)`",
    "c_vessel": "C library, the vessel's numbers and `--U` folded in: `<prefix>_<name>(...)`",
    "mex": "MEX files: `<prefix>_<name>` (MSS's own names in `mss/`)",
    "fmu": "the FMU's model: `<id>_<name>`",
    "mpc_c": "the C controller's model: `<prefix>_<name>`",
    "est_c": "the estimator's C (`mpc-c --estimator ekf`): static `h_<k>` and the step",
    "acados": "`rbk_sym.mpc.export.acados_model` (the fields of an `AcadosModel`)",
    "show": "`rbk-sym show` (text and `--json` keys)",
    "casadi": "`rbk_sym.casadi_model.functions()`",
}


def markdown_table() -> str:
    """The catalogue as the site's Markdown table (``docs/reference/catalogue.md``)."""
    rows = [
        "| name | scope | what | inputs | outputs | targets |",
        "|---|---|---|---|---|---|",
    ]
    for q in QUANTITIES:
        ins = ", ".join(f"`{a}`" for a in q.inputs) or "none"
        try:
            outs = ", ".join(f"`{o.name}`" for o in q.output_args())
        except ValueError:  # sized by the model
            outs = "(sized by the model)"
        targets = ", ".join(t for t in TARGETS if t in q.targets)
        doc = q.doc.replace("|", "\\|")
        rows.append(f"| `{q.name}` | {q.scope} | {doc} | {ins} | {outs} | {targets} |")
    return "\n".join(rows)
