"""The vessel-file schema, declared once: per section, each key's type, unit, default and doc.

The reader (:mod:`rbk_sym.io.vessel` and its section modules) takes each table's allowed and
required keys from here, the writer (:mod:`rbk_sym.io.writer`) orders and annotates what it
writes by it, and the README's vessel-file reference is :func:`markdown` (a test keeps it so).
A section with variants (``restoring.kind``, ``actuators.kind``, ``components.shape``) says
which keys each variant takes; ``default`` is ``"required"`` for a key that must be given.
"""

from __future__ import annotations

from dataclasses import replace
from typing import get_args

from rbk_sym.io.schema_dp import DP_LEVEL1_RANGES, DP_LEVEL1_SECTIONS
from rbk_sym.io.schema_ranges import SCENARIO_RANGES, VESSEL_RANGES
from rbk_sym.io.schema_types import REQUIRED, Key, Section
from rbk_sym.marine.actuators import KINDS
from rbk_sym.marine.coefficients import NAMES as COEFFICIENT_NAMES
from rbk_sym.marine.craft import CurrentForm
from rbk_sym.marine.hull import FADE_SPEEDS
from rbk_sym.marine.trim import KINEMATICS
from rbk_sym.rigid.composite import SHAPES

__all__ = ["CURRENT_FORMS", "SCENARIO", "SCHEMA", "Key", "Section", "markdown"]

CURRENT_FORMS: tuple[CurrentForm, ...] = get_args(CurrentForm)
#: The keys of a scenario's ``[path] lawn_mower`` table (rbk_sym.guidance.paths.lawn_mower)
LAWN_MOWER_KEYS = ("origin", "heading_deg", "length", "spacing", "lanes", "depth", "depth_step", "turn_points")  # fmt: skip
K = Key
_V3, _V6, _M6 = "array of 3 numbers", "array of 6 numbers", "6x6 array"
_ACT, _FIN, _SCREW = ("propeller", "tunnel", "azimuth"), ("fin",), ("screw",)
SCHEMA: dict[str, Section] = {s.name: s for s in (
    Section("", "the file", (
        K("name", "string", "", REQUIRED, "the vessel's name (C prefix rbk_<name>, FMU identifier); printable, at most 200 characters"),
        K("description", "string", "", '""', "one line shown by rbk-sym vessels and in the FMU; printable"),
        K("rigid_body", "table", "", REQUIRED, "the rigid body: mass properties, or components"),
        K("added_mass", "table", "", "none", "M_A"),
        K("damping", "table", "", "none", "D and the quadratic damping"),
        K("restoring", "table", "", "none", "g(eta)"),
        K("current", "table", "", "none", "a current constant in {n}"),
        K("actuators", "array of tables", "", "none", "thrusters, fins, screws"),
        K("sensors", "array of tables", "", "none", "GNSS, compass, gyro, accelerometer, DVL, depth (simulate, estimate)"),
        K("crossflow_drag", "table", "", "none", "strip-theory cross-flow drag"),
        K("hull_lift_drag", "table", "", "none", "a slender hull's lift and drag"),
        K("coefficients", "table", "", "none", "a derivative (coefficient) model"),
        K("waves", "table", "", "none", "a sea state (simulate)"),
        K("wind", "table", "", "none", "a mean wind (simulate)"),
        K("model", "table", "", "none", "model options"),
        K("dp_level1", "table", "", "none", "DNV-ST-0111 level 1's dimensions and thrusters (dp-capability)"),
    )),
    Section("rigid_body", "the rigid body (inertia about the CG)", (
        K("mass", "number", "kg", REQUIRED, "m (not with components)"),
        K("r_bg", _V3, "m", REQUIRED, "CG relative to the CO, in {b} (not with components)"),
        K("radii_of_gyration", _V3, "m", "", "R44, R55, R66 about the CG (or inertia_cg)"),
        K("inertia_cg", "3x3 array", "kg m^2", "", "[[Ix, -Ixy, -Ixz], [-Ixy, Iy, -Iyz], [-Ixz, -Iyz, Iz]]"),
        K("enforce_triangle_inequality", "bool", "", "true", "refuse inertias no real body has"),
        K("components", "array of tables", "", "none", "the body as a sum of parts, instead of the above"),
    )),
    Section("rigid_body.components", "one part of the body (Theorem 3.1)", (
        K("name", "string", "", REQUIRED, "unique; printable"),
        K("shape", "string", "", REQUIRED, f"one of {', '.join(('given', *SHAPES))}"),
        K("mass", "number", "kg", REQUIRED, "its mass"),
        K("position", _V3, "m", REQUIRED, "its CG in {b} from the CO"),
        K("orientation_deg", _V3, "deg", "[0, 0, 0]", "roll, pitch, yaw of its axes in {b}"),
        K("radii_of_gyration", _V3, "m", "", "about its CG (or inertia_cg)", ("given",)),
        K("inertia_cg", "3x3 array", "kg m^2", "", "about its CG", ("given",)),
        K("size", _V3, "m", REQUIRED, "side lengths along its x, y, z", ("box",)),
        K("radius", "number", "m", REQUIRED, "radius", ("cylinder", "sphere")),
        K("length", "number", "m", REQUIRED, "length along its x", ("cylinder",)),
        K("semi_axes", _V3, "m", REQUIRED, "along its x, y, z", ("ellipsoid",)),
    ), "shape"),
    Section("added_mass", "M_A (one of matrix, diagonal, derivatives, derivatives_diagonal, fluid_memory)", (
        K("matrix", _M6, "kg, kg m, kg m^2", "", "M_A, symmetric"),
        K("diagonal", _V6, "kg, kg m^2", "", "diag(M_A)"),
        K("derivatives", _M6, "kg, kg m, kg m^2", "", "SNAME derivatives, M_A = -it"),
        K("derivatives_diagonal", _V6, "kg, kg m^2", "", "X_udot, Y_vdot, ..., N_rdot"),
        K("fluid_memory", "string", "", "", "Cummins: M_A = A_inf of this file (rbk-sym fluid-memory's JSON or MSS's *ABC.mat, relative to this file), plus its states"),
        K("coriolis_zero", "array of [i, j]", "", "[]", "entries (1-based) of C_A(nu_r) taken as zero (MSS remus100.m)"),
        K("coriolis", "bool", "", "true", "false: no C_A(nu_r) nu_r"),
    )),
    Section("damping", "linear and quadratic damping", (
        K("linear", _M6, "kg/s, kg m/s, kg m^2/s", "0", "D; D + D^T positive semidefinite"),
        K("linear_diagonal", _V6, "kg/s, kg m^2/s", "0", "diag(D)"),
        K("quadratic_diagonal", _V6, "kg/m, kg m^2", "0", "|nu| nu coefficients, >= 0"),
        K("fade_surge_rate", "number", "s/m", "none", "the fade of D_11 with speed (MSS remus100.m)"),
        K("fade_speed", "string", "", '"horizontal"', f"one of {', '.join(FADE_SPEEDS)}"),
        K("surge_blend", "array of 2 numbers", "kg/s, kg/m", "none", "[Xu, Xuu] of MSS forceSurgeDamping.m: X = sigma Xu u_r + (1 - sigma) Xuu abs(u_r) u_r, sigma = 1 - tanh(u_r / surge_crossover); D_11 = 0"),
        K("surge_crossover", "number", "m/s", "2", "the blend's crossover speed (with surge_blend)"),
    )),
    Section("restoring", "g(eta): a submerged body, a floating one, or a linear spring", (
        K("kind", "string", "", REQUIRED, "submerged, surface or linear"),
        K("weight", "number", "N", REQUIRED, "W = m g", ("submerged",)),
        K("buoyancy", "number", "N", REQUIRED, "B", ("submerged",)),
        K("r_bb", _V3, "m", REQUIRED, "centre of buoyancy in {b}", ("submerged",)),
        K("displaced_volume", "number", "m^3", REQUIRED, "nabla", ("surface",)),
        K("waterplane_area", "number", "m^2", REQUIRED, "A_wp", ("surface",)),
        K("GM_T", "number", "m", REQUIRED, "transverse metacentric height", ("surface",)),
        K("GM_L", "number", "m", REQUIRED, "longitudinal metacentric height", ("surface",)),
        K("r_bf", "array of 2 or 3 numbers", "m", REQUIRED, "centre of flotation [x, y]", ("surface",)),
        K("rho", "number", "kg/m^3", "1025", "water density", ("surface",)),
        K("g", "number", "m/s^2", "9.81", "gravity", ("surface",)),
        K("G", _M6, "N/m, N, N m", REQUIRED, "g = G eta about the CO, symmetric", ("linear",)),
        K("payload_mass", "number", "kg", "none", "a payload's weight on the springs (MSS otter.m)", ("surface", "linear")),
        K("payload_position", _V3, "m", "none", "its position in {b}", ("surface", "linear")),
    ), "kind"),
    Section("current", "an irrotational current constant in {n}", (
        K("velocity_ned", _V3, "m/s", REQUIRED, "v_c in {n} (planar_yaw: its third entry is MSS's w_c along body z)"),
        K("form", "string", "", '"exact"', f"one of {', '.join(CURRENT_FORMS)} (planar: MSS otter.m, planar_yaw: remus100.m)"),
    )),
    Section("waves", "a sea state on the vessel's force RAOs (MSS waveForceRAO.m)", (
        K("hydro", "string", "", REQUIRED, "shipped hydro data (supply, s175, tanker, fpso, semisub, barge) or an .npz of import-hydro or bem"),
        K("spectrum", "string", "", REQUIRED, "Modified PM, JONSWAP or Torsethaugen"),
        K("Hs", "number", "m", REQUIRED, "significant wave height"),
        K("w0", "number", "rad/s", REQUIRED, "peak frequency"),
        K("gamma", "number", "", "", "JONSWAP's peak enhancement (JONSWAP only)"),
        K("direction_deg", "number", "deg", REQUIRED, "where the waves go, in {n} (MSS beta_wave)"),
        K("frequencies", "integer", "", "100", "components in frequency"),
        K("directions", "integer", "", "1", "1: long-crested; more: cos^2 spreading"),
        K("seed", "integer", "", "1", "the draw of frequencies and directions"),
        K("drift", "bool", "", "true", "the 2nd-order mean drift (driftfrc)"),
        K("speed", "number", "m/s", "0", "the vessel's speed for the encounter frequency (fixed, as MSS's U)"),
    )),
    Section("wind", "a mean wind, Blendermann's loads (MSS blendermann94.m)", (
        K("speed", "number", "m/s", REQUIRED, "wind speed"),
        K("direction_deg", "number", "deg", REQUIRED, "where it comes from, in {n}"),
        K("vessel_type", "integer", "", REQUIRED, "Blendermann's table (1..17; 11 offshore supply vessel)"),
        K("AFw", "number", "m^2", REQUIRED, "frontal projected area"),
        K("ALw", "number", "m^2", REQUIRED, "lateral projected area"),
        K("sH", "number", "m", REQUIRED, "horizontal distance of ALw's centroid from midships"),
        K("sL", "number", "m", REQUIRED, "height of ALw's centroid above the waterline"),
        K("Loa", "number", "m", REQUIRED, "length overall"),
        K("gusts", "string", "", "none", "gusts from a spectrum: Harris or NORSOK (Fossen Ch. 10.1)"),
        K("gust_frequencies", "integer", "", "100", "gust components, in bins of equal ratio from 0.001 to 1 Hz"),
        K("gust_seed", "integer", "", "1", "the draw of the gusts' phases"),
        K("height", "number", "m", "10", "NORSOK's height above the sea (Harris's is 10 m)"),
    )),
    Section("model", "model options", (
        K("coriolis", "bool", "", "true", "false: the linear DP model (no C_RB, C_A)"),
        K("kinematics", "string", "", '"exact"', f"one of {', '.join(KINEMATICS)} (trim_shifted: MSS otter.m)"),
    )),
    Section("crossflow_drag", "strip-theory cross-flow drag", (
        K("length", "number", "m", REQUIRED, "the hull's length"),
        K("draft", "number", "m", REQUIRED, "draft (or the cylinder's diameter)"),
        K("cd", "number", "", REQUIRED, "2-D cross-flow drag coefficient (a factor with diameter)"),
        K("beam", "number", "m", "none", "instead of cd: C_d from Hoerner's curve at B / 2T"),
        K("strips", "integer", "", "20", "strips (strips + 1 stations)"),
        K("rho", "number", "kg/m^3", "1025", "water density"),
        K("heave_pitch", "bool", "", "true", "also heave and pitch from w - x q"),
        K("diameter", "number", "m", "none", "a cylinder hull, C_d from its curve (MSS 'cylinder')"),
        K("integral", "string", "", '"strips"', "strips (MSS's sum) or exact (the integrals)"),
    )),
    Section("hull_lift_drag", "a slender hull's lift and drag", (
        K("span", "number", "m", REQUIRED, "the hull's diameter"),
        K("area", "number", "m^2", REQUIRED, "planform area"),
        K("cd0", "number", "", REQUIRED, "parasitic drag coefficient"),
        K("oswald", "number", "", "0.3", "Oswald's efficiency"),
        K("rho", "number", "kg/m^3", "1026", "water density"),
    )),
    Section("coefficients", "a derivative model (MSS npsauv.m)", (
        K("form", "string", "", REQUIRED, '"npsauv"'),
        K("rigid_body", "string", "", '"npsauv"', "npsauv (its C_RB terms as written) or chapter"),
        K("length", "number", "m", REQUIRED, "L"),
        K("rho", "number", "kg/m^3", REQUIRED, "water density"),
        *(K(n, "number", "", "none", "npsauv.m's own constant") for n in
          ("cdy", "cdz", "height", "width", "cd0", "delta_max_deg", "n_max")),
        *(K(n, "number", "", REQUIRED, "derivative of npsauv.m") for n in COEFFICIENT_NAMES),
    )),
    Section("sensors", "one sensor (rbk_sym.marine.sensors)", (
        K("kind", "string", "", REQUIRED, "gnss, compass, gyro, accelerometer, dvl or depth"),
        K("name", "string", "", "the kind", "unique, ASCII letters, digits and _ (its log columns <name>_<component>)"),
        K("rate", "number", "Hz", REQUIRED, "samples a second"),
        K("noise_std", "number", "", REQUIRED, "white noise a sample, standard deviation, in the sensor's SI unit (m, rad, rad/s, m/s^2, m/s)"),
        K("lever_arm", _V3, "m", "[0, 0, 0]", "in {b} from the CO (gnss, accelerometer, dvl, depth)"),
        K("bias_std", "number", "", "0", "the bias's initial standard deviation (gyro: rad/s, accelerometer: m/s^2)"),
        K("bias_walk", "number", "", "0", "the bias's random walk, per sqrt(s) (gyro, accelerometer)"),
        K("dropouts", "array of [start, end]", "s", "[]", "windows without samples"),
    )),
    Section("actuators", "one thruster, control surface or screw", (
        K("name", "string", "", REQUIRED, "unique, ASCII letters, digits and _"),
        K("kind", "string", "", REQUIRED, f"one of {', '.join(KINDS)}"),
        K("position", _V3, "m", REQUIRED, "in {b} from the CO"),
        K("angle_deg", "number", "deg", "0 (tunnel 90)", "thrust direction from x towards y (not an azimuth)", _ACT),
        K("thrust_min", "number", "N", "", "thrust limit (or k_pos, k_neg and n_max)", _ACT),
        K("thrust_max", "number", "N", "", "thrust limit", _ACT),
        K("k_pos", "number", "N/(unit of n)^2", "", "thrust = k n|n| forward", _ACT),
        K("k_neg", "number", "N/(unit of n)^2", "k_pos", "astern", _ACT),
        K("n_max", "number", "unit of n (screw: rev/s)", "", "shaft speed limit", (*_ACT, *_SCREW)),
        K("n_min", "number", "unit of n", "-n_max", "shaft speed limit", (*_ACT, *_SCREW)),
        K("thrust_rate", "number", "N/s", "none", "thrust rate limit", _ACT),
        K("alpha_min_deg", "number", "deg", "", "angle limit (azimuth only)", _ACT),
        K("alpha_max_deg", "number", "deg", "", "angle limit (azimuth only)", _ACT),
        K("alpha_rate_deg", "number", "deg/s", "none", "angle rate limit (azimuth only)", _ACT),
        K("forbidden_deg", "array of [from, to]", "deg", "[]", "sectors of the angle the allocation keeps out of (azimuth only)", _ACT),
        K("group", "string", "", "its name", "redundancy group: the thrusters a single failure loses together (DP capability)", _ACT),
        K("plane", "string", "", REQUIRED, "vertical (a rudder) or horizontal", _FIN),
        K("area", "number", "m^2", REQUIRED, "fin area", _FIN),
        K("cl_delta", "number", "1/rad", REQUIRED, "lift coefficient per rad", _FIN),
        K("delta_max_deg", "number", "deg", REQUIRED, "fin angle limit", _FIN),
        K("delta_rate_deg", "number", "deg/s", "none", "fin rate limit", _FIN),
        K("diameter", "number", "m", REQUIRED, "propeller diameter", _SCREW),
        K("kt", "array of 2 numbers", "", REQUIRED, "K_T at J_a = 0 and at j_max", _SCREW),
        K("kq", "array of 2 numbers", "", REQUIRED, "K_Q the same way", _SCREW),
        K("j_max", "number", "", REQUIRED, "advance ratio of the second point", _SCREW),
        K("wake_fraction", "number", "", "0", "V_a = (1 - w) U", _SCREW),
        K("thrust_deduction", "number", "", "0", "t", _SCREW),
        K("torque_scale", "number", "", "1", "the roll moment is torque_scale Q", _SCREW),
        K("n_rate", "number", "rev/s^2", "none", "shaft acceleration limit", _SCREW),
        K("rho", "number", "kg/m^3", "1026", "water density", (*_FIN, *_SCREW)),
    ), "kind"),
)}  # fmt: skip


#: The scenario file (:mod:`rbk_sym.mpc.scenario`), by the same machinery: states and inputs
#: are keys of their tables by name (``Q = {psi = 10.0}``), which these do not list.
SCENARIO: dict[str, Section] = {s.name: s for s in (
    Section("", "the scenario file", (
        K("name", "string", "", REQUIRED, "the scenario's name; printable"),
        K("description", "string", "", '""', "one line; printable"),
        K("dofs", "string", "", '"6dof"', "3dof, 4dof or 6dof (Euler)"),
        K("inputs", "string", "", '"tau"', "tau (generalized forces) or actuators"),
        K("N", "integer", "", "20", "horizon, intervals (1 to 500)"),
        K("dt", "number", "s", "0.1", "interval (0 to 60)"),
        K("steps", "integer", "", "", "closed-loop steps"),
        K("plant_substeps", "integer", "", "", "RK4 substeps of the simulated plant per step"),
        K("substeps", "integer", "", "1", "RK4 substeps of the controller's model per interval (1 to 100)"),
        K("solver_options", "table", "", "{}", "passed to the solver"),
        K("x0", "table", "", "rest at the origin", "initial state by name"),
        K("reference", "table", "", "required (without [path])", "what to reach"),
        K("path", "table", "", "none", "a path to follow, and how (path-following NMPC or an LOS law)"),
        K("weights", "table", "", "", "Q, R, P, S"),
        K("bounds", "table", "", "the actuators' limits", "u_min, u_max, du_max, xs_min, xs_max"),
        K("current", "table", "", "none", "an online parameter"),
        K("tolerance", "table", "", "position 0.1 m", '"reached" at the end'),
        K("sensors", "array of tables", "", "none", "the plant's sensors (as the vessel file's [[sensors]]); with estimator"),
        K("estimator", "string", "", '"none"', "none (the controller sees the true state), ekf or mhe (it sees the model's EKF or moving-horizon estimator on the sensors)"),
        K("estimation", "table", "", "the filter's defaults", "the estimator's tuning"),
        K("input_noise", "number", "", "0", "relative noise on the plant's inputs, a standard deviation a step"),
        K("seed", "integer", "", "1", "the draw of the sensors' and the inputs' noise"),
        K("wind_feedforward", "bool", "", "false", "the controller takes the wind's loads at the state it sees as a known parameter (an anemometer)"),
        K("waves", "table", "", "none", "a sea state the plant sees (as the vessel file's [waves])"),
        K("wind", "table", "", "none", "a mean wind the plant sees (as the vessel file's [wind])"),
        K("allocation", "table", "", "none", "the controller's tau (3dof) allocated over the vessel's thrusters, some failing"),
    )),
    Section("allocation", "thrust allocation after the controller (inputs = tau, 3dof)", (
        K("failed", "list of names", "", "[]", "thrusters that fail (the controller is not told)"), K("fail_at", "number", "s", "0", "when they fail"))),
    Section("weights", "the cost's weights", (
        K("Q", "table or number", "", "0", "state weight by name"),
        K("R", "table or number", "", "1e-6", "input weight"),
        K("P", "table or number", "", "10 Q", "terminal weight"),
        K("S", "table or number", "", "none", "input-change weight"),
    )),
    Section("bounds", "bounds by name", (
        K("u_min", "table", "", "the actuators'", "input lower bounds"),
        K("u_max", "table", "", "the actuators'", "input upper bounds"),
        K("du_max", "table", "1/s", "the actuators'", "input rate bounds, per second"),
        K("xs_min", "table", "", "none", "soft state lower bounds"),
        K("xs_max", "table", "", "none", "soft state upper bounds"),
    )),
    Section("current", "the current, told to the controller", (
        K("speed", "number", "m/s", "0", "0 to 10"),
        K("direction_deg", "number", "deg", "0", "where the current goes, in {n}"),
    )),
    Section("path", "a path to follow (the legs between waypoints)", (
        K("points", "array of [x, y] or [x, y, z]", "m", "", "waypoints in {n} (z down); or lawn_mower"),
        K("lawn_mower", "table", "m, deg", "", "origin = [x, y], " + ", ".join(LAWN_MOWER_KEYS[1:])),
        K("intermediate", "integer", "", "1", "MSS's addIntermediateWaypoints multiplier (2-D)"),
        K("R_switch", "number", "m", "5", "waypoint switch radius, under the shortest leg"),
        K("speed", "number", "m/s", "1", "speed along the path"),
        K("follow", "string", "", '"nmpc"', "nmpc (path-following NMPC), los, ilos or alos (MSS's law feeding the NMPC's heading and speed)"),
        K("w_path", "number", "1/m^2", "1", "the path-following NMPC's weight on the distance to the path"),
        K("w_speed", "number", "s^2/m^2", "10", "its weight on the speed along the path"),
        K("Delta_h", "number", "m", "10", "LOS look-ahead distance"),
        K("Delta_v", "number", "m", "20", "its look-ahead in depth (ALOS3D)"),
        K("gamma_h", "number", "", "0.001", "ALOS adaptive gain"),
        K("gamma_v", "number", "", "0.0005", "ALOS3D's adaptive gain in depth"),
        K("kappa", "number", "", "0.001", "ILOS integral gain"),
        K("M_theta_deg", "number", "deg", "20", "ALOS3D's bound on its estimates"),
    )),
    Section("estimation", "the estimator's tuning, by state name", (
        K("horizon", "integer", "", "20", "the MHE's window, intervals of dt (2 to 200)"),
        K("bounds", "table", "SI", "none", "the MHE's bounds, [lower, upper] by state (u, gyro_br, ...)"),
        K("wave_filter", "table", "rad/s, 1", "none", "[omega0, zeta] of a 2nd-order wave model by position or angle (x, y, psi): wave filtering"),
        K("gyro_bias", "bool", "", "true", "each gyro's bias is a state"),
        K("accelerometer_bias", "bool", "", "true", "each accelerometer's bias is a state"),
        K("q", "table", "SI^2/s", "1e-2 (velocities), 1e-6 (positions)", "process noise density by state"),
    )),
    Section("tolerance", "when the end counts as reached", (
        K("position", "number", "m", "", "over the position states"),
        K("heading_deg", "number", "deg", "", "heading error"),
        K("speed", "number", "m/s", "", "|u - u_ref|"),
        K("depth", "number", "m", "", "|z - z_ref| (6dof)"),
    )),
    Section("reference", 'what to reach (kind = "waypoints": points, speed)', (
        K("kind", "string", "", '"setpoint"', "setpoint, trajectory or waypoints"),
        K("t", "array of numbers", "s", "", "times of the trajectory's values", ("trajectory",)),
        K("points", "array of [x, y]", "m", "", "waypoints in {n}", ("waypoints",)),

        K("speed", "number", "m/s", "", "speed along the path", ("waypoints",)),
    ), "kind"),
)}  # fmt: skip


def _with_ranges(schema: dict[str, Section], ranges: dict[str, dict[str, str]]) -> None:
    for name, rs in ranges.items():
        sec = schema[name]
        keys = tuple(replace(k, range=rs.get(k.name, "")) for k in sec.keys)
        schema[name] = replace(sec, keys=keys)


SCHEMA.update({s.name: s for s in DP_LEVEL1_SECTIONS})
_with_ranges(SCHEMA, {**VESSEL_RANGES, **DP_LEVEL1_RANGES})
_with_ranges(SCENARIO, SCENARIO_RANGES)
for _k in ("waves", "wind", "sensors"):  # one definition
    SCENARIO[_k] = SCHEMA[_k]


def _cell(text: object) -> str:
    """A Markdown table cell: its ``|`` escaped (``|nu| nu`` is text, not three cells)."""
    return str(text).replace("|", "\\|")


def markdown(schema: dict[str, Section] | None = None) -> str:
    """The site's file reference of ``schema`` (the vessel file's by default): a table a section.

    The derivatives of a coefficient model are summed up in one row.
    """
    out = []
    for s in (SCHEMA if schema is None else schema).values():
        title = f"`[{s.name}]`" if s.name else "top level"
        if s.name in ("actuators", "sensors", "rigid_body.components"):
            title = f"`[[{s.name}]]`"
        out += [
            f"{title}: {s.doc}" + (f" (variants by `{s.variant_key}`)" if s.variant_key else ""),
            "",
            "| key | type | unit | range | default | what |"
            + (" variants |" if s.variant_key else ""),
            "|---|---|---|---|---|---|" + ("---|" if s.variant_key else ""),
        ]
        derivs = [k for k in s.keys if k.name in COEFFICIENT_NAMES]
        for k in s.keys:
            if k in derivs:
                continue
            cells = (k.type, k.unit, k.range, k.default, k.doc)
            row = f"| `{k.name}` | " + " | ".join(_cell(c) for c in cells) + " |"
            out.append(row + (f" {', '.join(k.variants) or 'all'} |" if s.variant_key else ""))
        if derivs:
            out.append(f"| `{derivs[0].name}` ... `{derivs[-1].name}` | number | | {derivs[0].range} | required | the {len(derivs)} derivatives of npsauv.m |")  # fmt: skip
        out.append("")
    return "\n".join(out).rstrip("\n")
